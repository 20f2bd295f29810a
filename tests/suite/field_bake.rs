//! The clouds' field baked by a compute pass (`render::FieldBake`) against the CPU
//! reference's densities (`Volume::densities`, the coarse shape: the march erodes it
//! at each sample): every field function, several clouds, a whole grid and a box of
//! it, and a re-bake after an edit equal to a whole bake, whatever the erosion. The
//! GPU sums the same balls in the same order: it measured 0 apart, against 1e-5
//! allowed.

use clouds::volume::{Grid, Volume, VolumeParams};
use clouds::{Cloud, FieldFunction, Metaball};
use frankenlab::render::field_bake::FieldBake;
use frankenlab::shell::context::{Validation, create_instance};
use glam::Vec3;

use crate::support;

/// Three clouds, one of each field function, side by side and overlapping.
fn clouds() -> Vec<Cloud> {
    [
        FieldFunction::Wyvill,
        FieldFunction::InverseSquare,
        FieldFunction::ModifiedWyvill,
    ]
    .into_iter()
    .enumerate()
    .map(|(c, function)| {
        let mut cloud = Cloud::new(function);
        for k in 0..20 {
            let t = k as f32 + 7.0 * c as f32;
            cloud.balls.push(Metaball {
                center: Vec3::new(
                    1.4 * c as f32 + 0.8 * (t * 0.9).sin(),
                    0.5 * (t * 1.7).cos(),
                    0.6 * (t * 0.4).sin(),
                ),
                radius: 0.35 + 0.1 * (k % 3) as f32,
            });
        }
        cloud
    })
    .collect()
}

fn largest_difference(a: &[f32], b: &[f32]) -> f32 {
    assert_eq!(a.len(), b.len());
    a.iter()
        .zip(b)
        .map(|(x, y)| (x - y).abs())
        .fold(0.0, f32::max)
}

#[test]
fn the_gpu_field_bake_agrees_with_the_cpu_reference() {
    if !support::vulkan_available() {
        return;
    }
    let instance = create_instance(Vec::new(), Validation::Required).unwrap();
    let device = gpu::Device::new(
        &instance,
        None,
        &gpu::DeviceChoice::Best,
        &gpu::Requirements::NONE,
    )
    .unwrap();
    let mut bake = FieldBake::new(&device).unwrap();
    let clouds = clouds();
    for erosion in [0.0, 0.7] {
        let params = VolumeParams {
            erosion,
            seed: 0xDEAD_BEEF_1234_5678,
            ..VolumeParams::default()
        };
        let volume = Volume::new(&clouds, params);
        let grid: Grid = volume.grid(40).unwrap();
        let cpu = volume.densities(&grid, grid.whole());
        let gpu = bake
            .densities(&clouds, &params, &grid, grid.whole())
            .unwrap();
        let inside = cpu.iter().filter(|&&d| d > 0.0).count();
        assert!(
            inside > grid.len() / 10,
            "the clouds fill the grid: {inside}"
        );
        let worst = largest_difference(&cpu, &gpu);
        assert!(
            worst < 1e-5,
            "erosion {erosion}: the largest difference is {worst}"
        );
        let zeros = cpu
            .iter()
            .zip(&gpu)
            .filter(|(c, g)| (**c == 0.0) != (**g == 0.0));
        assert!(
            zeros.count() < grid.len() / 1000,
            "zero where the reference is zero"
        );

        // A box of the grid is the same voxels.
        let (lo, hi) = volume.bounds();
        let part = grid
            .within(lo + 0.3 * (hi - lo), lo + 0.6 * (hi - lo))
            .unwrap();
        let gpu_part = bake.densities(&clouds, &params, &grid, part).unwrap();
        let cpu_part = volume.densities(&grid, part);
        assert!(largest_difference(&cpu_part, &gpu_part) < 1e-5);
        for i in (0..part.len()).step_by(13) {
            let v = part.at(i);
            let whole = v[0] + grid.dims[0] * (v[1] + grid.dims[1] * v[2]);
            assert_eq!(gpu_part[i], gpu[whole as usize], "voxel {v:?}");
        }

        // A re-bake after an edit equals a whole bake, on the GPU too.
        let baked = volume
            .bake_by(40, |g, v| bake.densities(&clouds, &params, g, v))
            .unwrap()
            .unwrap();
        let mut edited = clouds.clone();
        let ball = &mut edited[1].balls[4];
        let before = ball.center;
        ball.center += Vec3::new(0.1, -0.05, 0.05);
        let reach = Vec3::splat(FieldFunction::InverseSquare.support(ball.radius) + 0.2);
        let after = Volume::new(&edited, params);
        assert_eq!(after.grid(40), Some(grid), "the edit keeps the grid");
        let mut densities = |g: &Grid, v| bake.densities(&edited, &params, g, v);
        let partial = after
            .rebake_by(&baked, (before - reach, before + reach), 40, &mut densities)
            .unwrap()
            .unwrap();
        let whole = after.bake_by(40, &mut densities).unwrap().unwrap();
        assert_eq!(partial, whole, "erosion {erosion}");
        assert_ne!(partial.density, baked.density, "the edit changed voxels");
    }
    let log = device.instance().validation_log().clone();
    drop(bake);
    drop(device);
    assert_eq!(log.count(), 0, "{:#?}", log.messages());
}
