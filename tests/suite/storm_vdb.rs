//! `storm --export-vdb`: the medium as OpenVDB, read back with `vdb-rs` (a reader; the
//! writer is ours, `clouds::vdb`): every voxel of the CPU bake round-trips, at its
//! place in the world, and `--vdb-light` adds the bolts' light; a bad path writes
//! nothing.

use std::collections::HashMap;
use std::io::Cursor;

use clouds::volume::{Volume, VolumeParams};
use frankenlab::programs::storm::default_cloud;
use vdb_rs::{Map, VdbReader};

use crate::support;

/// The voxels above 0 of grid `name` of the file at `path`, by index, and its
/// translation and scale.
fn grid(path: &std::path::Path, name: &str) -> (HashMap<[i32; 3], f32>, [f64; 3], [f64; 3]) {
    let bytes = std::fs::read(path).unwrap();
    let mut reader = VdbReader::new(Cursor::new(bytes)).unwrap();
    let grid = reader.read_grid::<f32>(name).unwrap();
    let voxels = grid
        .iter()
        .map(|(at, value, _)| (at.as_ivec3().to_array(), value))
        .collect();
    let Map::ScaleTranslateMap {
        translation,
        scale_values,
        ..
    } = grid.transform
    else {
        panic!("a scale and translation");
    };
    (voxels, translation.to_array(), scale_values.to_array())
}

#[test]
fn the_medium_leaves_as_openvdb_and_every_voxel_round_trips() {
    if !support::vulkan_available() {
        return;
    }
    let dir = support::temp_dir("storm-vdb");
    let path = dir.join("cumulus.vdb");
    let out = support::bin::run(
        "storm",
        &[
            "--headless",
            "--size",
            "64x48",
            "--strike",
            "ground",
            "--vdb-light",
            "--export-vdb",
            path.to_str().unwrap(),
            "--out",
            dir.to_str().unwrap(),
        ],
    );
    support::bin::assert_success(&out);
    let baked = Volume::new(&[default_cloud(0)], VolumeParams::default())
        .bake(96)
        .unwrap();
    let (voxels, translation, scale) = grid(&path, "density");
    let expected: HashMap<[i32; 3], f32> = (0..baked.grid.len())
        .filter(|&i| baked.density[i] > 0.0)
        .map(|i| (baked.grid.at(i).map(|c| c as i32), baked.density[i]))
        .collect();
    assert!(
        expected.len() > 10_000,
        "{} voxels of cloud",
        expected.len()
    );
    assert_eq!(voxels, expected, "every voxel of the CPU bake");
    let centre = baked.grid.centre([3, 4, 5]);
    for axis in 0..3 {
        let world = translation[axis] + [3.0, 4.0, 5.0][axis] * scale[axis];
        assert!(
            (world - f64::from(centre[axis])).abs() < 1e-5,
            "axis {axis}"
        );
    }
    let (light, _, _) = grid(&path, "light");
    assert!(
        light.len() > 100,
        "the strike lights {} voxels",
        light.len()
    );
    let size = std::fs::metadata(&path).unwrap().len();
    assert!(
        size < (baked.grid.len() * 4) as u64,
        "sparse: {size} bytes for {} voxels",
        baked.grid.len()
    );
    std::fs::remove_dir_all(&dir).unwrap();
}

#[test]
fn a_bad_vdb_path_is_refused_and_writes_nothing() {
    let dir = support::temp_dir("storm-vdb-bad");
    let path = dir.join("missing").join("x.vdb");
    let out = support::bin::run(
        "storm",
        &[
            "--headless",
            "--size",
            "32x24",
            "--export-vdb",
            path.to_str().unwrap(),
            "--out",
            dir.to_str().unwrap(),
        ],
    );
    assert_ne!(out.status.code(), Some(0), "{}", support::bin::stderr(&out));
    assert!(
        support::bin::stderr(&out).contains("x.vdb"),
        "{}",
        support::bin::stderr(&out)
    );
    assert!(!path.exists());
    std::fs::remove_dir_all(&dir).unwrap();
}
