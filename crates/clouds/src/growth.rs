//! Growth rounds, as the seed describes them: on a random share of the mesh's
//! triangles, a smaller metaball at a random point of the triangle. Seeded: the same
//! cloud, mesh, parameters and round give the same balls.

use glam::Vec3;
use rand::{RngExt, SeedableRng};
use rayon::prelude::*;
use rustc_hash::FxHashMap;

use crate::cloud::{Cloud, CloudError, Metaball};
use crate::mesh::CloudMesh;
use crate::progress::Progress;

/// Triangles between two looks at the stop flag.
const TRIANGLES_PER_UNIT: usize = 1024;

#[derive(Clone, Copy, Debug, PartialEq)]
pub struct GrowthParams {
    /// The share of triangles that grow a ball, 0 to 1.
    pub share: f32,
    /// A new ball's radius is this times the radius of the ball nearest to it (below 1).
    pub factor: f32,
}

impl Default for GrowthParams {
    fn default() -> Self {
        Self {
            share: 0.02,
            factor: 0.6,
        }
    }
}

/// The balls growth round `round` adds to `cloud` whose mesh is `mesh`, counting
/// the triangles in `progress` (`CloudError::Stopped` when it is stopped). The
/// points are drawn in triangle order from the round's seed; each new ball then
/// takes its size from the ball nearest to it (`Nearest`), found in parallel.
pub fn grow(
    cloud: &Cloud,
    mesh: &CloudMesh,
    params: GrowthParams,
    round: u64,
    progress: &Progress,
) -> Result<Vec<Metaball>, CloudError> {
    let mut rng =
        rand_pcg::Pcg64Mcg::seed_from_u64(cloud.seed ^ round.wrapping_mul(0x9E37_79B9_7F4A_7C15));
    let mut points = Vec::new();
    let triangles = mesh.triangle_count();
    progress.expect(2 * triangles.div_ceil(TRIANGLES_PER_UNIT) as u64);
    for t in 0..triangles {
        if t % TRIANGLES_PER_UNIT == 0 {
            if progress.stopped() {
                return Err(CloudError::Stopped);
            }
            progress.advance(1);
        }
        if rng.random::<f32>() >= params.share {
            continue;
        }
        let [a, b, c] = mesh.triangle(t);
        let (u, v): (f32, f32) = (rng.random(), rng.random());
        let su = u.sqrt();
        points.push(a * (1.0 - su) + b * (su * (1.0 - v)) + c * (su * v));
    }
    let nearest = Nearest::new(&cloud.balls);
    let added: Vec<Vec<Metaball>> = points
        .par_chunks(TRIANGLES_PER_UNIT)
        .map(|chunk| {
            if progress.stopped() {
                return Vec::new();
            }
            chunk
                .iter()
                .map(|&point| Metaball {
                    center: point,
                    radius: nearest.radius_at(point).unwrap_or(1.0) * params.factor,
                })
                .collect()
        })
        .collect();
    if progress.stopped() {
        return Err(CloudError::Stopped);
    }
    // The second half of the units: the triangles' share of the search.
    progress.advance(triangles.div_ceil(TRIANGLES_PER_UNIT) as u64);
    Ok(added.concat())
}

/// The ball nearest a point (the least distance from its centre less its radius;
/// the first such ball on a tie), through a grid of the balls' centres searched ring
/// by ring outwards, so that a round costs its new balls times the balls near each,
/// not times every ball.
struct Nearest<'a> {
    balls: &'a [Metaball],
    cell: f32,
    cells: FxHashMap<[i32; 3], Vec<u32>>,
    lo: [i32; 3],
    hi: [i32; 3],
    max_radius: f32,
}

/// The most cells along each side of the box the balls' centres span: the cells
/// are never smaller than that box (and the largest radius) over this, so a cell's
/// coordinates stay small whatever the balls are (all on one plane, or tiny).
const MAX_CELLS_A_SIDE: f32 = 1024.0;

impl<'a> Nearest<'a> {
    fn new(balls: &'a [Metaball]) -> Self {
        let mean = balls.iter().map(|b| b.radius).sum::<f32>() / balls.len().max(1) as f32;
        let max_radius = balls.iter().map(|b| b.radius).fold(0.0, f32::max);
        let (lo, hi) = balls.iter().fold(
            (Vec3::splat(f32::INFINITY), Vec3::splat(f32::NEG_INFINITY)),
            |(lo, hi), b| (lo.min(b.center), hi.max(b.center)),
        );
        // Cells about two mean radii a side, but no more of them than a few a ball.
        let extent = (hi - lo).max(Vec3::ZERO);
        let volume_cell =
            (extent.x * extent.y * extent.z / (4.0 * balls.len().max(1) as f32)).cbrt();
        let cell = (2.0 * mean)
            .max(volume_cell)
            .max((extent.max_element() + max_radius) / MAX_CELLS_A_SIDE)
            .max(1e-6);
        let key = |p: Vec3| (p / cell).floor().to_array().map(|v| v as i32);
        let mut cells: FxHashMap<[i32; 3], Vec<u32>> = FxHashMap::default();
        for (i, b) in balls.iter().enumerate() {
            cells.entry(key(b.center)).or_default().push(i as u32);
        }
        Self {
            balls,
            cell,
            cells,
            lo: if balls.is_empty() { [0; 3] } else { key(lo) },
            hi: if balls.is_empty() { [0; 3] } else { key(hi) },
            max_radius,
        }
    }

    /// The nearest ball's radius; `None` without balls. Rings of cells about the
    /// point's cell are searched outwards, from the first that meets the box of
    /// occupied cells, until no ball farther out can be nearer.
    fn radius_at(&self, point: Vec3) -> Option<f32> {
        let at = (point / self.cell).floor().to_array().map(|v| v as i32);
        let first = (0..3)
            .map(|a| (self.lo[a] - at[a]).max(at[a] - self.hi[a]).max(0))
            .max()
            .unwrap_or(0);
        let mut best: Option<(f32, u32)> = None;
        for ring in first.. {
            // A ball not yet seen is in this ring or past it: its centre is at least
            // `ring - 1` whole cells away.
            let beyond = (ring - 1) as f32 * self.cell - self.max_radius;
            if best.is_some_and(|(d, _)| beyond > d) {
                break;
            }
            for cell in self.ring(at, ring) {
                for &i in self.cells.get(&cell).into_iter().flatten() {
                    let m = &self.balls[i as usize];
                    let d = (m.center - point).length() - m.radius;
                    if best.is_none_or(|(bd, bi)| d.total_cmp(&bd).then(i.cmp(&bi)).is_lt()) {
                        best = Some((d, i));
                    }
                }
            }
            // The ring covered the whole box: every ball was seen.
            if (0..3).all(|a| at[a] - ring <= self.lo[a] && at[a] + ring >= self.hi[a]) {
                break;
            }
        }
        best.map(|(_, i)| self.balls[i as usize].radius)
    }

    /// The cells `ring` cells from `at` (the surface of a cube of them) that lie in
    /// the box of occupied cells.
    fn ring(&self, at: [i32; 3], ring: i32) -> impl Iterator<Item = [i32; 3]> + '_ {
        let span = move |a: usize| (at[a] - ring).max(self.lo[a])..=(at[a] + ring).min(self.hi[a]);
        span(2).flat_map(move |z| {
            span(1).flat_map(move |y| {
                span(0)
                    .filter(move |x| {
                        [*x - at[0], y - at[1], z - at[2]]
                            .iter()
                            .any(|d| d.abs() == ring)
                    })
                    .map(move |x| [x, y, z])
            })
        })
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The first ball of least distance less radius, by looking at every ball.
    fn brute(balls: &[Metaball], point: Vec3) -> Option<f32> {
        balls
            .iter()
            .min_by(|p, q| {
                let d = |m: &Metaball| (m.center - point).length() - m.radius;
                d(p).total_cmp(&d(q))
            })
            .map(|m| m.radius)
    }

    #[test]
    fn the_grid_finds_the_ball_every_ball_would() {
        let mut state = 9u64;
        let mut unit = || {
            state = state
                .wrapping_mul(6364136223846793005)
                .wrapping_add(1442695040888963407);
            (state >> 40) as f32 / (1u64 << 24) as f32
        };
        let mut balls: Vec<Metaball> = (0..500)
            .map(|_| Metaball {
                center: Vec3::new(unit(), unit(), unit()) * 30.0,
                radius: 0.1 + unit() * 2.0,
            })
            .collect();
        balls.push(balls[7]);
        let nearest = Nearest::new(&balls);
        for _ in 0..2000 {
            let p = Vec3::new(unit(), unit(), unit()) * 50.0 - Vec3::splat(10.0);
            assert_eq!(nearest.radius_at(p), brute(&balls, p), "{p}");
        }
        assert_eq!(Nearest::new(&[]).radius_at(Vec3::ZERO), None);
        let one = [balls[0]];
        assert_eq!(
            Nearest::new(&one).radius_at(Vec3::splat(1e4)),
            Some(balls[0].radius)
        );
        // Tiny balls on one plane across 1e5: cells stay a thousandth of the span,
        // not a fraction of the tiny mean radius (whose cell coordinates overflowed).
        let flat: Vec<Metaball> = (0..300)
            .map(|_| Metaball {
                center: Vec3::new(unit() * 1e5, unit() * 1e5, 0.0),
                radius: 1e-6 + unit() * 1e-5,
            })
            .collect();
        let nearest = Nearest::new(&flat);
        for _ in 0..200 {
            let p = Vec3::new(unit() * 1e5, unit() * 1e5, unit() - 0.5);
            assert_eq!(nearest.radius_at(p), brute(&flat, p), "{p}");
        }
    }
}
