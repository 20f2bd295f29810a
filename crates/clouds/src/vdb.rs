//! An OpenVDB writer: float grids on a `Grid`'s voxels, as the files Blender's volume
//! object, Houdini and EmberGen read.
//!
//! Written by hand, from the format as OpenVDB's own `io` code documents it (file
//! version 224), because no well-kept Rust crate writes VDB: `vdb-rs` only reads it
//! (the tests read every file back with it). What is written:
//! - the header: the magic number, file version 224, library version 8.1, grid
//!   offsets on, a UUID (from the content, so that the same grids make the same file)
//!   and no file metadata;
//! - each grid: its descriptor (name, `Tree_float_5_4_3`, no instance parent, the
//!   grid's, its buffers' and its end's offsets), no compression, its metadata
//!   (`class`, `name`, the active voxels' bounding box and count), a
//!   `ScaleTranslateMap` taking index (i, j, k) to the centre of voxel (i, j, k), and
//!   the tree: a root of background 0 with no tiles, its 5-4-3 internal nodes, and
//!   only the leaves (8^3 voxels) that hold a value above 0. A voxel above 0 is
//!   active; the rest of a leaf is 0 and inactive.
//!
//! Every number is little-endian; a node's values are written whole (the metadata
//! byte 6, "no mask and all values"), as OpenVDB does without compression.

use std::collections::BTreeMap;

use crate::volume::Grid;

const MAGIC: i64 = 0x5644_4220;
const FILE_VERSION: u32 = 224;
const LIBRARY_VERSION: (u32, u32) = (8, 1);
/// A node's values follow whole: no selection mask, no inactive values apart.
const ALL_VALUES: u8 = 6;
/// The tree of float voxels in leaves of 8^3, under nodes of 16^3 and 32^3.
const TREE_TYPE: &str = "Tree_float_5_4_3";

/// One grid to write: its name, the voxels it covers and a value a voxel (x fastest,
/// then y, then z, as `Baked` holds them).
pub struct VdbGrid<'a> {
    pub name: &'a str,
    pub grid: Grid,
    pub values: &'a [f32],
}

/// A leaf: which of its 512 voxels are active, and their values (z fastest).
struct Leaf {
    mask: [u64; 8],
    values: Box<[f32; 512]>,
}

/// The tree's nodes by origin: the 32^3 nodes (4096 voxels a side), their 16^3
/// children by offset, and those children's leaves by offset.
type Tree = BTreeMap<[i32; 3], BTreeMap<u32, BTreeMap<u32, Leaf>>>;

/// The offset of `coord` in a node of `log2` children a side, each `child` voxels
/// a side (log2): x most significant, then y, then z.
fn offset(coord: [i32; 3], log2: u32, child: u32) -> u32 {
    let local = |c: i32| ((c as u32) & ((1 << (log2 + child)) - 1)) >> child;
    (local(coord[0]) << (2 * log2)) | (local(coord[1]) << log2) | local(coord[2])
}

fn origin(coord: [i32; 3], log2_total: u32) -> [i32; 3] {
    coord.map(|c| c & !((1 << log2_total) - 1))
}

/// The tree of `grid`'s voxels above 0.
fn tree(grid: &VdbGrid<'_>) -> Tree {
    let mut tree = Tree::new();
    let [w, h, _] = grid.grid.dims.map(|d| d as usize);
    for (i, &value) in grid.values.iter().enumerate() {
        if value.is_nan() || value <= 0.0 {
            continue;
        }
        let coord = [i % w, (i / w) % h, i / (w * h)].map(|c| c as i32);
        let leaf = tree
            .entry(origin(coord, 12))
            .or_default()
            .entry(offset(coord, 5, 7))
            .or_default()
            .entry(offset(coord, 4, 3))
            .or_insert_with(|| Leaf {
                mask: [0; 8],
                values: Box::new([0.0; 512]),
            });
        let at = offset(coord, 3, 0) as usize;
        leaf.mask[at / 64] |= 1 << (at % 64);
        leaf.values[at] = value;
    }
    tree
}

/// A little-endian byte sink that knows its length.
#[derive(Default)]
struct Out(Vec<u8>);

impl Out {
    fn u8(&mut self, v: u8) {
        self.0.push(v);
    }
    fn u32(&mut self, v: u32) {
        self.0.extend_from_slice(&v.to_le_bytes());
    }
    fn i32(&mut self, v: i32) {
        self.0.extend_from_slice(&v.to_le_bytes());
    }
    fn i64(&mut self, v: i64) {
        self.0.extend_from_slice(&v.to_le_bytes());
    }
    fn f32s(&mut self, values: &[f32]) {
        values
            .iter()
            .for_each(|v| self.0.extend_from_slice(&v.to_le_bytes()));
    }
    fn f64s(&mut self, values: [f64; 3]) {
        values
            .iter()
            .for_each(|v| self.0.extend_from_slice(&v.to_le_bytes()));
    }
    fn words(&mut self, words: &[u64]) {
        words
            .iter()
            .for_each(|v| self.0.extend_from_slice(&v.to_le_bytes()));
    }
    fn string(&mut self, s: &str) {
        self.u32(s.len() as u32);
        self.0.extend_from_slice(s.as_bytes());
    }
    /// A metadata entry: its name, type name, size and value.
    fn meta(&mut self, name: &str, kind: &str, value: &[u8]) {
        self.string(name);
        self.string(kind);
        self.u32(value.len() as u32);
        self.0.extend_from_slice(value);
    }
    /// Patches the i64 at `at`.
    fn set_i64(&mut self, at: usize, v: i64) {
        self.0[at..at + 8].copy_from_slice(&v.to_le_bytes());
    }
    fn len(&self) -> i64 {
        self.0.len() as i64
    }
}

/// An internal node's masks and (all background) values: `children` set in the
/// child mask, none active.
fn internal(out: &mut Out, log2: u32, children: impl Iterator<Item = u32>) {
    let count = 1usize << (3 * log2);
    let mut child_mask = vec![0u64; count / 64];
    for c in children {
        child_mask[c as usize / 64] |= 1 << (c % 64);
    }
    out.words(&child_mask);
    out.words(&vec![0; count / 64]);
    out.u8(ALL_VALUES);
    out.f32s(&vec![0.0; count]);
}

fn metadata(out: &mut Out, grid: &VdbGrid<'_>, tree: &Tree) {
    let active: u32 = leaves(tree)
        .map(|leaf| leaf.mask.iter().map(|w| w.count_ones()).sum::<u32>())
        .sum();
    let (lo, hi) = active_box(grid);
    let vec3i = |v: [i32; 3]| v.iter().flat_map(|c| c.to_le_bytes()).collect::<Vec<u8>>();
    out.u32(5);
    out.meta("class", "string", b"fog volume");
    out.meta("file_bbox_max", "vec3i", &vec3i(hi));
    out.meta("file_bbox_min", "vec3i", &vec3i(lo));
    out.meta(
        "file_voxel_count",
        "int64",
        &i64::from(active).to_le_bytes(),
    );
    out.meta("name", "string", grid.name.as_bytes());
}

/// The tree's leaves in the order they are written.
fn leaves(tree: &Tree) -> impl Iterator<Item = &Leaf> {
    tree.values()
        .flat_map(|n5| n5.values().flat_map(|n4| n4.values()))
}

/// The index box of the voxels above 0 (0 to 0 when there are none).
fn active_box(grid: &VdbGrid<'_>) -> ([i32; 3], [i32; 3]) {
    let [w, h, _] = grid.grid.dims.map(|d| d as usize);
    let mut lo = [i32::MAX; 3];
    let mut hi = [i32::MIN; 3];
    for (i, _) in grid.values.iter().enumerate().filter(|(_, v)| **v > 0.0) {
        let c = [i % w, (i / w) % h, i / (w * h)].map(|c| c as i32);
        for a in 0..3 {
            lo[a] = lo[a].min(c[a]);
            hi[a] = hi[a].max(c[a]);
        }
    }
    if lo[0] > hi[0] {
        return ([0; 3], [0; 3]);
    }
    (lo, hi)
}

/// Index (i, j, k) to the centre of voxel (i, j, k) of `grid`.
fn transform(out: &mut Out, grid: &Grid) {
    let dims = glam::UVec3::from(grid.dims).as_dvec3();
    let scale = (grid.hi - grid.lo).as_dvec3() / dims;
    let translation = grid.lo.as_dvec3() + scale * 0.5;
    out.string("ScaleTranslateMap");
    out.f64s(translation.to_array());
    out.f64s(scale.to_array());
    out.f64s(scale.to_array());
    out.f64s((1.0 / scale).to_array());
    out.f64s((1.0 / (scale * scale)).to_array());
    out.f64s((0.5 / scale).to_array());
}

fn write_grid(out: &mut Out, grid: &VdbGrid<'_>) {
    let tree = tree(grid);
    out.string(grid.name);
    out.string(TREE_TYPE);
    out.string("");
    let positions = out.0.len();
    out.words(&[0; 3]);
    let grid_pos = out.len();
    out.u32(0);
    metadata(out, grid, &tree);
    transform(out, &grid.grid);
    out.i32(1);
    out.f32s(&[0.0]);
    out.u32(0);
    out.u32(tree.len() as u32);
    for (origin, node5) in &tree {
        origin.iter().for_each(|&c| out.i32(c));
        internal(out, 5, node5.keys().copied());
        for node4 in node5.values() {
            internal(out, 4, node4.keys().copied());
            node4.values().for_each(|leaf| out.words(&leaf.mask));
        }
    }
    let block_pos = out.len();
    for leaf in leaves(&tree) {
        out.words(&leaf.mask);
        out.u8(ALL_VALUES);
        out.f32s(&leaf.values[..]);
    }
    let end_pos = out.len();
    out.set_i64(positions, grid_pos);
    out.set_i64(positions + 8, block_pos);
    out.set_i64(positions + 16, end_pos);
}

/// A UUID's 36 characters from two FNV-1a hashes of `grids` (the same grids, the
/// same file).
fn uuid(grids: &[VdbGrid<'_>]) -> String {
    let bytes = grids.iter().flat_map(|g| {
        let head = g
            .name
            .bytes()
            .chain(g.grid.dims.into_iter().flat_map(u32::to_le_bytes));
        head.chain(g.values.iter().flat_map(|v| v.to_le_bytes()))
    });
    let (a, b) = bytes.fold(
        (0xcbf2_9ce4_8422_2325u64, 0x8422_2325_cbf2_9ce4u64),
        |(a, b), x| {
            let x = u64::from(x);
            (
                (a ^ x).wrapping_mul(0x0100_0000_01b3),
                (b ^ x).wrapping_mul(0x0000_0100_0000_01b3 ^ 0x2a),
            )
        },
    );
    let hex = format!("{a:016x}{b:016x}");
    format!(
        "{}-{}-{}-{}-{}",
        &hex[..8],
        &hex[8..12],
        &hex[12..16],
        &hex[16..20],
        &hex[20..]
    )
}

/// The OpenVDB file of `grids`, whole.
///
/// # Panics
/// If a grid's values are not one a voxel of its grid.
pub fn to_vdb(grids: &[VdbGrid<'_>]) -> Vec<u8> {
    for grid in grids {
        assert_eq!(grid.values.len(), grid.grid.len(), "a value a voxel");
    }
    let mut out = Out::default();
    out.i64(MAGIC);
    out.u32(FILE_VERSION);
    out.u32(LIBRARY_VERSION.0);
    out.u32(LIBRARY_VERSION.1);
    out.u8(1);
    out.0.extend_from_slice(uuid(grids).as_bytes());
    out.u32(0);
    out.u32(grids.len() as u32);
    for grid in grids {
        write_grid(&mut out, grid);
    }
    out.0
}

#[cfg(test)]
mod tests {
    use std::collections::HashMap;
    use std::io::Cursor;

    use glam::Vec3;
    use vdb_rs::{Map, VdbLevel, VdbReader};

    use super::*;

    /// Every voxel above 0 that `vdb-rs` reads back from `bytes`' grid `name`.
    fn read_back(bytes: &[u8], name: &str) -> (HashMap<[i32; 3], f32>, Map) {
        let mut reader = VdbReader::new(Cursor::new(bytes)).unwrap();
        let grid = reader.read_grid::<f32>(name).unwrap();
        let voxels = grid
            .iter()
            .map(|(at, value, level)| {
                assert!(level == VdbLevel::Voxel, "no tiles are written");
                (at.as_ivec3().to_array(), value)
            })
            .collect();
        (voxels, grid.transform)
    }

    /// A value a voxel of `grid`: above 0 at a scattered third of them.
    fn scattered(grid: &Grid) -> Vec<f32> {
        (0..grid.len())
            .map(|i| {
                if i % 3 == 0 {
                    0.25 + (i % 17) as f32
                } else {
                    0.0
                }
            })
            .collect()
    }

    fn expected(grid: &Grid, values: &[f32]) -> HashMap<[i32; 3], f32> {
        (0..grid.len())
            .filter(|&i| values[i] > 0.0)
            .map(|i| (grid.at(i).map(|c| c as i32), values[i]))
            .collect()
    }

    #[test]
    fn every_voxel_round_trips_through_vdb_rs_across_nodes() {
        // 150 voxels along x cross a 16^3 node's edge (128); 4100 along z a 32^3
        // node's (4096).
        for dims in [[20, 13, 9], [150, 3, 2], [2, 1, 4100]] {
            let grid = Grid {
                lo: Vec3::new(-1.0, 0.5, 2.0),
                hi: Vec3::new(1.0, 2.0, 3.0),
                dims,
            };
            let values = scattered(&grid);
            let bytes = to_vdb(&[VdbGrid {
                name: "density",
                grid,
                values: &values,
            }]);
            let (voxels, _) = read_back(&bytes, "density");
            assert_eq!(voxels, expected(&grid, &values), "{dims:?}");
        }
    }

    #[test]
    fn the_transform_takes_an_index_to_its_voxels_centre() {
        let grid = Grid {
            lo: Vec3::new(-1.0, 0.0, 2.0),
            hi: Vec3::new(1.0, 1.0, 3.0),
            dims: [4, 2, 8],
        };
        let values = vec![1.0; grid.len()];
        let bytes = to_vdb(&[VdbGrid {
            name: "density",
            grid,
            values: &values,
        }]);
        let Map::ScaleTranslateMap {
            translation,
            scale_values,
            ..
        } = read_back(&bytes, "density").1
        else {
            panic!("a scale and translation");
        };
        for v in [[0, 0, 0], [3, 1, 7], [2, 0, 5]] {
            let (t, s) = (translation.to_array(), scale_values.to_array());
            let world =
                glam::DVec3::from(t) + glam::UVec3::from(v).as_dvec3() * glam::DVec3::from(s);
            assert!((world - grid.centre(v).as_dvec3()).length() < 1e-6, "{v:?}");
        }
    }

    #[test]
    fn only_leaves_that_hold_density_are_written_and_two_grids_share_a_file() {
        let grid = Grid {
            lo: Vec3::ZERO,
            hi: Vec3::splat(1.0),
            dims: [64, 64, 64],
        };
        let mut one = vec![0.0; grid.len()];
        one[5 + 64 * (9 + 64 * 40)] = 0.5;
        let single = to_vdb(&[VdbGrid {
            name: "density",
            grid,
            values: &one,
        }]);
        let mut same_leaf = one.clone();
        same_leaf[6 + 64 * (9 + 64 * 40)] = 0.5;
        let mut next_leaf = one.clone();
        next_leaf[5 + 64 * (17 + 64 * 40)] = 0.5;
        let size = |values: &[f32]| {
            to_vdb(&[VdbGrid {
                name: "density",
                grid,
                values,
            }])
            .len()
        };
        assert_eq!(size(&same_leaf), single.len(), "a voxel in the same leaf");
        // A leaf more: its mask twice (topology and buffers), the metadata byte and
        // its 512 values.
        assert_eq!(
            size(&next_leaf) - single.len(),
            64 + 64 + 1 + 512 * 4,
            "a leaf more"
        );
        assert!(
            single.len() < 200_000,
            "{} bytes for one voxel",
            single.len()
        );
        let light = scattered(&grid.coarser(16));
        let both = to_vdb(&[
            VdbGrid {
                name: "density",
                grid,
                values: &one,
            },
            VdbGrid {
                name: "light",
                grid: grid.coarser(16),
                values: &light,
            },
        ]);
        assert_eq!(read_back(&both, "density").0, expected(&grid, &one));
        assert_eq!(
            read_back(&both, "light").0,
            expected(&grid.coarser(16), &light)
        );
        assert_eq!(
            to_vdb(&[VdbGrid {
                name: "density",
                grid,
                values: &one
            }]),
            single,
            "the same file"
        );
    }
}
