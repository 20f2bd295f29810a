//! The clouds' balls binned by the bricks of a bake's grid, for a field bake that
//! sums only the balls near each voxel (`shaders/field_bake.comp`): every cloud's
//! balls in one list, cloud by cloud, and for each brick of `BRICK`^3 voxels the
//! balls whose support reaches one of its voxels' centres, in that list's order (so
//! cloud by cloud too, and a brick's sum of a cloud's balls adds what a sum over all
//! of them adds, in the same order).

use glam::{UVec3, Vec3};

use super::bake::{BRICK, Grid, VoxelBox};
use crate::{Cloud, FieldFunction};

/// A ball as a field bake sums it.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct BinnedBall {
    pub center: Vec3,
    /// Its support radius, squared (the field is 0 from there on).
    pub support2: f32,
    /// The cloud it is of (its index among the clouds given), and that cloud's
    /// function and threshold.
    pub cloud: u32,
    pub function: FieldFunction,
    pub threshold: f32,
}

impl BinnedBall {
    /// Its field at distance squared `r2` from its centre (`FieldFunction::value`).
    pub fn value(&self, r2: f32) -> f32 {
        self.function.profile(r2 / self.support2)
    }
}

/// The balls of a bake's bricks.
#[derive(Clone, Debug, PartialEq)]
pub struct FieldBins {
    /// The grid's bricks along each axis.
    pub bricks: [u32; 3],
    pub balls: Vec<BinnedBall>,
    /// Brick `b`'s balls are `indices[offsets[b]..offsets[b + 1]]` (x fastest, then
    /// y, then z); the bricks outside the voxels binned have none.
    pub offsets: Vec<u32>,
    pub indices: Vec<u32>,
}

impl FieldBins {
    /// The balls of `clouds` binned by the bricks of `grid` that `voxels` reach.
    pub fn new(clouds: &[Cloud], grid: &Grid, voxels: VoxelBox) -> Self {
        let bricks = grid.dims.map(|d| d.div_ceil(BRICK));
        let count: usize = bricks.iter().map(|&b| b as usize).product();
        let mut balls = Vec::new();
        for (c, cloud) in clouds.iter().enumerate() {
            balls.extend(cloud.balls.iter().map(|b| {
                let support = cloud.function.support(b.radius);
                BinnedBall {
                    center: b.center,
                    support2: support * support,
                    cloud: c as u32,
                    function: cloud.function,
                    threshold: cloud.threshold(),
                }
            }));
        }
        let voxel = (grid.hi - grid.lo) / UVec3::from(grid.dims).as_vec3();
        let (lo, hi) = (UVec3::from(voxels.lo), UVec3::from(voxels.hi));
        let mut lists: Vec<Vec<u32>> = vec![Vec::new(); count];
        for (i, ball) in balls.iter().enumerate() {
            let reach = Vec3::splat(ball.support2.sqrt());
            // The voxels whose centres the support's box holds, a voxel more each way.
            let first = ((ball.center - reach - grid.lo) / voxel - 0.5).floor() - 1.0;
            let last = ((ball.center + reach - grid.lo) / voxel - 0.5).ceil() + 1.0;
            let first = first.max(lo.as_vec3()).as_uvec3();
            let last = last.min(hi.as_vec3() - 1.0);
            if last.cmplt(first.as_vec3()).any() {
                continue;
            }
            let (from, to) = (first / BRICK, last.as_uvec3() / BRICK);
            for z in from.z..=to.z {
                for y in from.y..=to.y {
                    for x in from.x..=to.x {
                        let b = x + bricks[0] * (y + bricks[1] * z);
                        lists[b as usize].push(i as u32);
                    }
                }
            }
        }
        let mut offsets = Vec::with_capacity(count + 1);
        let mut indices = Vec::new();
        offsets.push(0);
        for list in lists {
            indices.extend(list);
            offsets.push(indices.len() as u32);
        }
        Self {
            bricks,
            balls,
            offsets,
            indices,
        }
    }

    /// The balls of the brick holding voxel `v`.
    pub fn near(&self, v: [u32; 3]) -> impl Iterator<Item = &BinnedBall> {
        let [x, y, z] = v.map(|c| c / BRICK);
        let b = (x + self.bricks[0] * (y + self.bricks[1] * z)) as usize;
        let (from, to) = (self.offsets[b] as usize, self.offsets[b + 1] as usize);
        self.indices[from..to]
            .iter()
            .map(|&i| &self.balls[i as usize])
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::Metaball;

    fn clouds() -> Vec<Cloud> {
        let mut a = Cloud::new(FieldFunction::Wyvill);
        let mut b = Cloud::new(FieldFunction::InverseSquare);
        for k in 0..12 {
            let t = k as f32;
            a.balls.push(Metaball {
                center: Vec3::new(t * 0.4 - 2.0, (t * 1.3).sin() * 0.5, (t * 0.7).cos()),
                radius: 0.3 + 0.05 * (k % 4) as f32,
            });
            b.balls.push(Metaball {
                center: Vec3::new(t * 0.3, 1.5 + (t * 0.9).cos() * 0.3, -1.0),
                radius: 0.2 + 0.04 * (k % 3) as f32,
            });
        }
        vec![a, b]
    }

    #[test]
    fn a_bricks_balls_sum_to_each_clouds_whole_field_at_its_voxels() {
        let clouds = clouds();
        let (mut lo, mut hi) = (Vec3::splat(f32::MAX), Vec3::splat(f32::MIN));
        for c in &clouds {
            let (l, h) = c.bounds();
            (lo, hi) = (lo.min(l), hi.max(h));
        }
        let grid = Grid::cubic(lo, hi - lo, 40);
        let [w, h, d] = grid.dims;
        let voxels = VoxelBox {
            lo: [3, 0, d / 5],
            hi: [w - 3, h, d - d / 5],
        };
        let bins = FieldBins::new(&clouds, &grid, voxels);
        let mut inside = 0;
        for i in (0..voxels.len()).step_by(7) {
            let v = voxels.at(i);
            let p = grid.centre(v);
            for (c, cloud) in clouds.iter().enumerate() {
                let sum = bins
                    .near(v)
                    .filter(|b| b.cloud == c as u32)
                    .map(|b| b.value((p - b.center).length_squared()))
                    .sum::<f32>();
                assert_eq!(sum, cloud.field(p), "cloud {c} at voxel {v:?}");
                inside += usize::from(sum > 0.0);
            }
        }
        assert!(inside > 100, "the voxels tested reach the clouds: {inside}");
        let counts: Vec<u32> = bins.offsets.windows(2).map(|w| w[1] - w[0]).collect();
        let all = bins.balls.len() as u32;
        assert!(
            counts.iter().any(|&n| 0 < n && n < all / 2),
            "a brick lists the balls near it, not all: {counts:?}"
        );
    }

    #[test]
    fn a_box_of_voxels_holds_every_centre_within_it() {
        let grid = Grid::cubic(Vec3::ZERO, Vec3::new(4.0, 2.0, 1.0), 40);
        let (lo, hi) = (Vec3::new(1.0, 0.5, 0.2), Vec3::new(2.0, 1.5, 0.6));
        let voxels = grid.within(lo, hi).unwrap();
        for i in 0..grid.len() {
            let v = grid.at(i);
            let p = grid.centre(v);
            if p.cmpge(lo).all() && p.cmple(hi).all() {
                assert!((0..3).all(|a| voxels.lo[a] <= v[a] && v[a] < voxels.hi[a]));
            }
        }
        assert!(voxels.len() < grid.len() / 4);
        assert_eq!(grid.within(Vec3::splat(9.0), Vec3::splat(10.0)), None);
        assert_eq!(grid.whole().len(), grid.len());
    }
}
