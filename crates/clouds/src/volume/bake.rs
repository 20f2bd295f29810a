//! The medium sampled on grids for the GPU march, each baked when what it depends on
//! changes:
//! - `Baked`: the density at each voxel and the optical depth from there to the sun
//!   (after an edit of the clouds or of the medium; an edit re-bakes only the voxels
//!   its balls reach, `Volume::rebake`);
//! - `BoltLight`: the bolts' in-scattered light at each voxel of a coarser grid over
//!   the same box, through the clouds' own transmittance (after an edit of a bolt);
//! - `GroundMap`: on the ground under the clouds, the bolts' light reaching it through
//!   the clouds (the march takes the clouds' shadows from the sun's depth at the
//!   point where the sun's ray enters the box, sharper than a map).
//!
//! The transmittances are marched through the baked density (nearest voxel), so a
//! light bake costs voxels x emitters x shadow steps lookups and no field sums.

use glam::{UVec3, Vec2, Vec3};
use rayon::prelude::*;

use super::emitter::Emitter;
use super::{ISOTROPIC, VolumeParams, ray_box};

/// The most voxels along a baked volume's longest side.
pub const MAX_BAKE: u32 = 16384;

/// Voxels along the bolt light's longest side (it is smoother than the density).
pub const LIGHT_VOXELS: u32 = 40;

/// Texels along the ground map's side.
pub const GROUND_TEXELS: u32 = 128;

/// The side, in voxels, of the bricks a march skips when they are empty.
pub const BRICK: u32 = 8;

/// A box cut into `dims` voxels.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Grid {
    pub lo: Vec3,
    pub hi: Vec3,
    pub dims: [u32; 3],
}

impl Grid {
    /// The grid of `longest` voxels (2 to `MAX_BAKE`) along the longest side of the
    /// box from `lo` spanning `span`, cubic voxels, the box grown to whole voxels.
    pub fn cubic(lo: Vec3, span: Vec3, longest: u32) -> Self {
        let span = span.max(Vec3::splat(1e-3));
        let voxel = span.max_element() / longest.clamp(2, MAX_BAKE) as f32;
        let dims = (span / voxel).ceil().as_uvec3().max(UVec3::ONE);
        Self {
            lo,
            hi: lo + dims.as_vec3() * voxel,
            dims: dims.to_array(),
        }
    }

    /// `longest` voxels along this grid's box's longest side, the same box (voxels
    /// need not be cubic).
    pub fn coarser(&self, longest: u32) -> Self {
        let span = self.hi - self.lo;
        let per = span.max_element() / longest.max(1) as f32;
        let dims = (span / per).round().as_uvec3().max(UVec3::ONE);
        Self {
            dims: dims.to_array(),
            ..*self
        }
    }

    pub fn len(&self) -> usize {
        self.dims.iter().map(|&d| d as usize).product()
    }

    pub fn is_empty(&self) -> bool {
        self.len() == 0
    }

    fn voxel(&self) -> Vec3 {
        (self.hi - self.lo) / UVec3::from(self.dims).as_vec3()
    }

    /// The voxel `[x, y, z]`'s centre.
    pub fn centre(&self, v: [u32; 3]) -> Vec3 {
        self.lo + (UVec3::from(v).as_vec3() + 0.5) * self.voxel()
    }

    /// The voxel of linear index `i` (x fastest, then y, then z).
    pub fn at(&self, i: usize) -> [u32; 3] {
        let [w, h, _] = self.dims.map(|d| d as usize);
        [(i % w) as u32, ((i / w) % h) as u32, (i / (w * h)) as u32]
    }

    /// `f` at every voxel's centre, in order, planes in parallel.
    pub fn fill<T: Send>(&self, f: impl Fn(usize, Vec3) -> T + Sync) -> Vec<T> {
        (0..self.len())
            .into_par_iter()
            .with_min_len(self.dims[0] as usize * self.dims[1] as usize)
            .map(|i| f(i, self.centre(self.at(i))))
            .collect()
    }

    /// Every voxel.
    pub fn whole(&self) -> VoxelBox {
        VoxelBox {
            lo: [0; 3],
            hi: self.dims,
        }
    }

    /// The voxels whose centres lie in the box `lo` to `hi`, and one more on each
    /// side (a bake of them re-bakes at least every voxel the box holds), within the
    /// grid; `None` when none are.
    pub fn within(&self, lo: Vec3, hi: Vec3) -> Option<VoxelBox> {
        let voxel = self.voxel();
        let from = ((lo - self.lo) / voxel - 0.5).floor() - 1.0;
        let to = ((hi - self.lo) / voxel - 0.5).ceil() + 2.0;
        let dims = UVec3::from(self.dims).as_vec3();
        let from = from.clamp(Vec3::ZERO, dims).as_uvec3();
        let to = to.clamp(Vec3::ZERO, dims).as_uvec3();
        from.cmplt(to).all().then(|| VoxelBox {
            lo: from.to_array(),
            hi: to.to_array(),
        })
    }
}

/// The voxels from `lo` up to, not including, `hi` of a grid.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct VoxelBox {
    pub lo: [u32; 3],
    pub hi: [u32; 3],
}

impl VoxelBox {
    /// The voxels along each axis.
    pub fn dims(&self) -> [u32; 3] {
        [0, 1, 2].map(|a| self.hi[a] - self.lo[a])
    }

    pub fn len(&self) -> usize {
        self.dims().iter().map(|&d| d as usize).product()
    }

    pub fn is_empty(&self) -> bool {
        self.len() == 0
    }

    /// The voxel of linear index `i` of the box (x fastest), in the grid's voxels.
    pub fn at(&self, i: usize) -> [u32; 3] {
        let [w, h, _] = self.dims().map(|d| d as usize);
        let local = [i % w, (i / w) % h, i / (w * h)];
        [0, 1, 2].map(|a| self.lo[a] + local[a] as u32)
    }

    /// `f` at each voxel of the box, in order, in parallel.
    pub fn fill<T: Send>(&self, grid: &Grid, f: impl Fn(Vec3) -> T + Sync) -> Vec<T> {
        let [w, h, _] = self.dims().map(|d| d as usize);
        (0..self.len())
            .into_par_iter()
            .with_min_len(w * h)
            .map(|i| f(grid.centre(self.at(i))))
            .collect()
    }
}

/// The medium sampled on a grid for a GPU march: the density at each voxel's centre
/// and the optical depth from there to the sun, x fastest, then y, then z.
#[derive(Clone, Debug, PartialEq)]
pub struct Baked {
    pub grid: Grid,
    pub density: Vec<f32>,
    pub sun_depth: Vec<f32>,
}

impl Baked {
    /// The medium of `density` on `grid` (x fastest, then y, then z), its depth
    /// towards the sun swept through it.
    pub fn new(grid: Grid, density: Vec<f32>, params: &VolumeParams) -> Self {
        assert_eq!(density.len(), grid.len(), "a density a voxel");
        let mut baked = Self {
            grid,
            density,
            sun_depth: Vec::new(),
        };
        baked.march_sun(params);
        baked
    }

    /// This medium with the density of the voxels of `voxels` replaced by `values`
    /// (x fastest), the depth towards the sun swept again.
    pub fn replaced(&self, voxels: VoxelBox, values: &[f32], params: &VolumeParams) -> Self {
        assert_eq!(values.len(), voxels.len(), "a density a voxel of the box");
        let mut density = self.density.clone();
        let [w, h, _] = self.grid.dims.map(|d| d as usize);
        for (i, &value) in values.iter().enumerate() {
            let [x, y, z] = voxels.at(i).map(|c| c as usize);
            density[x + w * (y + h * z)] = value;
        }
        Self::new(self.grid, density, params)
    }

    /// The optical depth (density x length) from `from` to `to`, in `steps` midpoint
    /// steps of the part inside the box, each the density of the voxel holding it.
    pub fn optical_depth(&self, from: Vec3, to: Vec3, steps: u32) -> f32 {
        let length = from.distance(to);
        if length < 1e-6 {
            return 0.0;
        }
        let direction = (to - from) / length;
        let Some((near, far)) = ray_box(from, direction, self.grid.lo, self.grid.hi) else {
            return 0.0;
        };
        let far = far.min(length);
        if far <= near {
            return 0.0;
        }
        let steps = steps.max(1);
        let dt = (far - near) / steps as f32;
        // Marched in voxel coordinates: the first step's middle, then a step's length.
        let scale = UVec3::from(self.grid.dims).as_vec3() / (self.grid.hi - self.grid.lo);
        let mut at = (from + direction * (near + 0.5 * dt) - self.grid.lo) * scale;
        let step = direction * dt * scale;
        let [w, h, d] = self.grid.dims.map(|n| n as f32);
        let (wi, hi) = (self.grid.dims[0] as usize, self.grid.dims[1] as usize);
        let mut sum = 0.0;
        for _ in 0..steps {
            // Truncation floors the non-negative coordinates kept here.
            if at.x >= 0.0 && at.y >= 0.0 && at.z >= 0.0 && at.x < w && at.y < h && at.z < d {
                let (x, y, z) = (at.x as usize, at.y as usize, at.z as usize);
                sum += self.density[x + wi * (y + hi * z)];
            }
            at += step;
        }
        sum * dt
    }

    /// The depth towards the sun of every voxel, swept layer by layer from the sun's
    /// side of the box along the axis the sun's direction is most along: a voxel's
    /// depth is the depth one layer nearer the sun, where the sun's ray from the
    /// voxel's centre crosses that layer (interpolated bilinearly there), plus the
    /// trapezoid of the two densities over the path between. Every voxel costs the
    /// same few lookups, and the depth varies smoothly from voxel to voxel (a march of
    /// a few nearest-voxel samples from each voxel left contour rings on the clouds).
    fn march_sun(&mut self, params: &VolumeParams) {
        let sun = params.sun_direction;
        let dims = self.grid.dims.map(|d| d as usize);
        let voxel = (self.grid.hi - self.grid.lo) / UVec3::from(self.grid.dims).as_vec3();
        // The sweep's axis and the two across it.
        let a = (0..3)
            .max_by(|&i, &j| sun[i].abs().total_cmp(&sun[j].abs()))
            .expect("three axes");
        let (b, c) = ((a + 1) % 3, (a + 2) % 3);
        // One layer along `a` towards the sun: the path's length, and the shift in
        // voxels across.
        let path = voxel[a] / sun[a].abs().max(1e-6);
        let shift = (sun[b] * path / voxel[b], sun[c] * path / voxel[c]);
        let index = |v: [usize; 3]| v[0] + dims[0] * (v[1] + dims[1] * v[2]);
        let at = |layer: usize, u: usize, w: usize| {
            let mut v = [0; 3];
            (v[a], v[b], v[c]) = (layer, u, w);
            index(v)
        };
        let mut depth = vec![0.0f32; self.density.len()];
        let layers: Vec<usize> = if sun[a] > 0.0 {
            (0..dims[a]).rev().collect()
        } else {
            (0..dims[a]).collect()
        };
        // The layer nearest the sun: half a layer of its own density to the box.
        for u in 0..dims[b] {
            for w in 0..dims[c] {
                let i = at(layers[0], u, w);
                depth[i] = self.density[i] * path * 0.5;
            }
        }
        for pair in layers.windows(2) {
            let (nearer, layer) = (pair[0], pair[1]);
            let row: Vec<f32> = (0..dims[b] * dims[c])
                .into_par_iter()
                .map(|k| {
                    let (u, w) = (k / dims[c], k % dims[c]);
                    let here = self.density[at(layer, u, w)];
                    let (qu, qw) = (u as f32 + shift.0, w as f32 + shift.1);
                    let inside = |q: f32, n: usize| q >= 0.0 && q <= (n - 1) as f32;
                    if !(inside(qu, dims[b]) && inside(qw, dims[c])) {
                        // The ray leaves the box through a side before that layer.
                        return here * path * 0.5;
                    }
                    let (u0, w0) = (qu.floor() as usize, qw.floor() as usize);
                    let (u1, w1) = ((u0 + 1).min(dims[b] - 1), (w0 + 1).min(dims[c] - 1));
                    let (fu, fw) = (qu - u0 as f32, qw - w0 as f32);
                    let bilinear = |values: &[f32]| {
                        let v = |u, w| values[at(nearer, u, w)];
                        let top = v(u0, w0) + (v(u1, w0) - v(u0, w0)) * fu;
                        let bottom = v(u0, w1) + (v(u1, w1) - v(u0, w1)) * fu;
                        top + (bottom - top) * fw
                    };
                    bilinear(&depth) + (bilinear(&self.density) + here) * path * 0.5
                })
                .collect();
            for (k, d) in row.into_iter().enumerate() {
                depth[at(layer, k / dims[c], k % dims[c])] = d;
            }
        }
        self.sun_depth = depth;
    }

    /// Which bricks of `BRICK`^3 voxels may give density to a trilinear sample inside
    /// them: 1 where a voxel of the brick or of the one-voxel border about it has
    /// density, else 0 (a march may step over them), x fastest; and the bricks along
    /// each axis.
    pub fn occupancy(&self) -> ([u32; 3], Vec<u8>) {
        let dims = self.grid.dims;
        let bricks = dims.map(|d| d.div_ceil(BRICK));
        let mut cells = vec![0u8; bricks.iter().map(|&b| b as usize).product()];
        let [w, h, _] = dims.map(|d| d as usize);
        let [bw, bh, _] = bricks.map(|b| b as usize);
        for (i, _) in self.density.iter().enumerate().filter(|(_, d)| **d > 0.0) {
            let v = [i % w, (i / w) % h, i / (w * h)];
            // The bricks whose samples this voxel reaches: its own and, at a brick's
            // edge, the neighbour's.
            let range = |a: usize| {
                let lo = v[a].saturating_sub(1) / BRICK as usize;
                let hi = ((v[a] + 1) / BRICK as usize).min(bricks[a] as usize - 1);
                lo..=hi
            };
            for z in range(2) {
                for y in range(1) {
                    for x in range(0) {
                        cells[x + bw * (y + bh * z)] = 1;
                    }
                }
            }
        }
        (bricks, cells)
    }

    /// The bolts' light on a grid of `longest` voxels over the same box.
    pub fn bolt_light(
        &self,
        params: &VolumeParams,
        emitters: &[Emitter],
        longest: u32,
    ) -> BoltLight {
        let grid = self.grid.coarser(longest);
        let light = if emitters.is_empty() {
            vec![[0.0; 4]; grid.len()]
        } else {
            grid.fill(|_, p| {
                let l = emitted(params, emitters, p, |to| {
                    self.optical_depth(p, to, params.shadow_steps)
                });
                [l.x, l.y, l.z, 0.0]
            })
        };
        BoltLight { grid, light }
    }

    /// The ground at height `y` under the clouds: the bolts' light reaching it, over a
    /// square about the box wide enough for the light to have faded at its edge.
    pub fn ground(&self, params: &VolumeParams, emitters: &[Emitter], y: f32) -> GroundMap {
        let (lo, hi) = (self.grid.lo, self.grid.hi);
        let reach = (hi - lo).max_element() + (lo.y - y).max(0.0) * 2.0;
        let centre = Vec2::new(lo.x + hi.x, lo.z + hi.z) * 0.5;
        let half = (Vec2::new(hi.x - lo.x, hi.z - lo.z) * 0.5).max_element() + reach;
        let (from, to) = (centre - Vec2::splat(half), centre + Vec2::splat(half));
        let n = GROUND_TEXELS;
        let texels = (0..n * n)
            .into_par_iter()
            .map(|i| {
                let uv = (Vec2::new((i % n) as f32, (i / n) as f32) + 0.5) / n as f32;
                let xz = from + (to - from) * uv;
                let q = Vec3::new(xz.x, y, xz.y);
                let bolt = ground_bolt_light(params, emitters, q, |a, b| {
                    self.optical_depth(a, b, params.shadow_steps)
                });
                [bolt.x, bolt.y, bolt.z, 0.0]
            })
            .collect();
        GroundMap {
            lo: from,
            hi: to,
            size: n,
            texels,
        }
    }
}

/// The bolts' light scattered at each voxel (per unit scattering, isotropic), rgb and
/// an unused a.
#[derive(Clone, Debug, PartialEq)]
pub struct BoltLight {
    pub grid: Grid,
    pub light: Vec<[f32; 4]>,
}

/// The ground under the clouds, `size` x `size` texels over x in [lo.x, hi.x] and z in
/// [lo.y, hi.y]: rgb the bolts' irradiance, an unused a.
#[derive(Clone, Debug, PartialEq)]
pub struct GroundMap {
    pub lo: Vec2,
    pub hi: Vec2,
    pub size: u32,
    pub texels: Vec<[f32; 4]>,
}

/// The emitters' light scattered at `p` per unit scattering (isotropic phase), with
/// `depth(to)` the optical depth from `p` to the emitter's nearest point `to`.
pub(super) fn emitted(
    params: &VolumeParams,
    emitters: &[Emitter],
    p: Vec3,
    depth: impl Fn(Vec3) -> f32,
) -> Vec3 {
    let mut light = Vec3::ZERO;
    for e in emitters {
        let t = (-params.extinction() * depth(e.nearest(p))).exp();
        light += e.intensity * (ISOTROPIC * t * e.falloff(p, params.light_radius));
    }
    light
}

/// At the ground point `q` (facing up): the emitters' irradiance, with `depth(a, b)`
/// the optical depth between two points.
pub(super) fn ground_bolt_light(
    params: &VolumeParams,
    emitters: &[Emitter],
    q: Vec3,
    depth: impl Fn(Vec3, Vec3) -> f32,
) -> Vec3 {
    let mut bolt = Vec3::ZERO;
    for e in emitters {
        let to = e.nearest(q);
        let cos = (to - q).normalize_or_zero().y.max(0.0);
        if cos > 0.0 {
            let t = (-params.extinction() * depth(q, to)).exp();
            bolt += e.intensity * (cos * t * e.falloff(q, params.light_radius));
        }
    }
    bolt
}
