//! The CPU reference: every pixel shaded by the formulas of the crate docs, rows in
//! parallel with rayon.

use glam::Vec3;
use rayon::prelude::*;

use crate::camera::Basis;
use crate::formulas::{channel, glow, glow_width, ray_segment};
use crate::light::LightSampler;
use crate::params::{RenderParams, TraceError};
use crate::scene::{Hit, Scene};
use crate::segments::TraceSegment;
use crate::tiles::{TILE, TileLists, bin};
use crate::tone::encode;

/// Which segments a pixel visits.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Method {
    /// Every segment (the paper's way).
    BruteForce,
    /// Only those binned into the pixel's tile.
    Tiled,
}

struct Frame<'a> {
    params: &'a RenderParams,
    basis: Basis,
    segments: &'a [TraceSegment],
    sampler: LightSampler,
}

impl Frame<'_> {
    /// The linear colour of pixel (i, j), visiting the segments `visit`.
    fn shade(&self, i: u32, j: u32, visit: impl Iterator<Item = usize>) -> Vec3 {
        let p = self.params;
        let origin = p.camera.eye;
        let dir = self.basis.ray(i, j, p.width, p.height);
        let hit = p.scene.as_ref().and_then(|s| s.hit(origin, dir));
        let limit = hit.map_or(f32::INFINITY, |h| h.t);
        let (mut channel_sum, mut glow_sum) = (0.0f32, 0.0f32);
        for index in visit {
            let s = &self.segments[index];
            let (d, t) = ray_segment(origin, dir, s.a, s.b);
            if d > s.reach || t > limit {
                continue;
            }
            channel_sum += channel(d, s.w);
            glow_sum += glow(d, glow_width(s.w));
        }
        let mut colour = p.channel_color * channel_sum + p.glow_color * glow_sum;
        if let (Some(hit), Some(scene)) = (hit, &p.scene) {
            colour += self.light(scene, &hit, j * p.width + i);
        }
        colour
    }

    /// The surface colour at `hit`: ambient plus the bolt's light, sampled.
    fn light(&self, scene: &Scene, hit: &Hit, pixel: u32) -> Vec3 {
        let p = self.params;
        let mut sum = 0.0f32;
        if self.sampler.total_length > 0.0 {
            let from = hit.point + hit.normal * 1e-3;
            for k in 0..p.light_samples {
                let q = self.sampler.sample(p.seed, pixel, k, p.light_samples);
                let to = q - from;
                let d2 = to.dot(to);
                let cos = hit.normal.dot(to) / d2.sqrt().max(1e-6);
                if cos <= 0.0 || scene.occluded(from, q) {
                    continue;
                }
                sum += cos / (1.0 + d2);
            }
        }
        let energy = sum * p.light_power * self.sampler.total_length / p.light_samples as f32;
        hit.albedo * (scene.ambient + p.light_color * energy)
    }
}

/// Renders `segments` as `params` says into tightly packed RGB8, on `threads` threads
/// (all when `None`).
pub fn render(
    params: &RenderParams,
    segments: &[TraceSegment],
    method: Method,
    threads: Option<usize>,
) -> Result<Vec<u8>, TraceError> {
    params.validate(segments)?;
    let frame = Frame {
        params,
        basis: params.camera.basis()?,
        segments,
        sampler: LightSampler::new(segments, params.seed),
    };
    let tiles: Option<TileLists> = (method == Method::Tiled).then(|| {
        bin(
            segments,
            params.camera.eye,
            &frame.basis,
            params.width,
            params.height,
        )
    });
    let row = |j: u32| -> Vec<u8> {
        let mut out = Vec::with_capacity(params.width as usize * 3);
        for i in 0..params.width {
            let colour = match &tiles {
                Some(t) => {
                    let list = t.tile(i / TILE, j / TILE);
                    frame.shade(i, j, list.iter().map(|&k| k as usize))
                }
                None => frame.shade(i, j, 0..segments.len()),
            };
            out.extend(encode(colour, params.exposure, params.srgb));
        }
        out
    };
    let rows = |pool: &rayon::ThreadPool| -> Vec<Vec<u8>> {
        pool.install(|| (0..params.height).into_par_iter().map(row).collect())
    };
    let pool = rayon::ThreadPoolBuilder::new()
        .num_threads(threads.unwrap_or(0))
        .build()
        .expect("a rayon pool");
    Ok(rows(&pool).concat())
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::camera::Camera;

    fn params(width: u32, height: u32) -> RenderParams {
        RenderParams::new(
            width,
            height,
            Camera {
                eye: Vec3::new(0.0, 1.0, 6.0),
                target: Vec3::new(0.0, 1.0, 0.0),
                up: Vec3::Y,
                fovy_deg: 45.0,
            },
        )
    }

    fn vertical() -> Vec<TraceSegment> {
        vec![TraceSegment::new(
            Vec3::new(0.0, 0.0, 0.0),
            Vec3::new(0.0, 2.0, 0.0),
            0.1,
        )]
    }

    #[test]
    fn a_segment_shows_its_channel_and_glow() {
        let p = params(64, 48);
        let image = render(&p, &vertical(), Method::BruteForce, Some(1)).unwrap();
        let at = |i: usize, j: usize| image[(j * 64 + i) * 3..(j * 64 + i) * 3 + 3].to_vec();
        let centre = at(31, 24);
        assert!(
            centre.iter().all(|&c| c > 200),
            "the channel is white: {centre:?}"
        );
        let side = at(36, 24);
        assert!(side[2] > side[0] && side[2] > 0, "glow beside it: {side:?}");
        assert_eq!(at(2, 24), vec![0, 0, 0], "black far away");
    }

    #[test]
    fn tiled_equals_brute_force() {
        let mut p = params(80, 50);
        p.scene = Some(Scene::paper());
        let segments: Vec<_> = (0..30)
            .map(|k| {
                let x = k as f32 * 0.1 - 1.5;
                TraceSegment::new(Vec3::new(x, 3.0, 0.0), Vec3::new(x + 0.05, 0.5, 0.2), 0.01)
            })
            .collect();
        let brute = render(&p, &segments, Method::BruteForce, None).unwrap();
        let tiled = render(&p, &segments, Method::Tiled, None).unwrap();
        assert_eq!(brute, tiled);
    }

    #[test]
    fn bad_parameters_are_errors() {
        let mut p = params(0, 10);
        assert!(render(&p, &vertical(), Method::Tiled, None).is_err());
        p.width = 10;
        let nan = vec![TraceSegment::new(Vec3::NAN, Vec3::ONE, 0.1)];
        assert_eq!(
            render(&p, &nan, Method::Tiled, None),
            Err(TraceError::Segment { index: 0 })
        );
    }
}
