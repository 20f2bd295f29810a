//! The potential without a solve (FSLG, Kim, Sewall, Sud and Lin 2007): every pattern
//! cell is a point charge, and a candidate's potential is updated by one term a new
//! charge, phi_i = sum_j (1 - R1 / r_ij), here written as the target's own potential
//! T minus the pattern's charges, phi_i = T_i - q sum_j R1 / r_ij, with R1 half a cell.
//!
//! - The charge q is the one that holds the pattern at potential 0 on average (the
//!   mean of T over the pattern cells over the mean of their sums), so the target's
//!   pull and the pattern's screening keep their balance as the pattern grows.
//! - The ground (a plane at potential 1) is held by images: each charge has a mirror
//!   image of opposite sign below the plane, so the pattern's potential vanishes on it.
//! - As in FSLG, the candidates' potentials are normalized to [0, 1] before the
//!   power eta.

use glam::Vec3;

use super::Model;
use super::grid::Grid;

pub struct Fslg<'a> {
    r1: f32,
    /// The ground's height, for the images.
    ground: Option<f32>,
    /// The box's top and sides, insulating walls: their images have the charge's own
    /// sign (one image each, the first term of the series).
    walls: (Vec3, Vec3),
    target: &'a dyn Fn(Vec3) -> f32,
    pattern: Blocks,
    /// The sum of the candidate that last left the candidates (it joins the pattern).
    removed: Option<f64>,
    pattern_target: f64,
    pattern_sums: f64,
    candidates: Points,
    sums: Vec<f64>,
    targets: Vec<f64>,
}

/// Points as three arrays, so that the sums over them vectorize.
#[derive(Default)]
struct Points {
    x: Vec<f32>,
    y: Vec<f32>,
    z: Vec<f32>,
}

impl Points {
    fn push(&mut self, p: Vec3) {
        self.x.push(p.x);
        self.y.push(p.y);
        self.z.push(p.z);
    }

    fn swap_remove(&mut self, k: usize) {
        self.x.swap_remove(k);
        self.y.swap_remove(k);
        self.z.swap_remove(k);
    }

    /// `out[k] += sum over the charges of sign r1 / max(|point k - q|, r1)` for
    /// every point, in one pass.
    fn add_charges(&self, charges: &[(Vec3, f32); 7], r1: f32, out: &mut [f64]) {
        let n = out.len();
        let (xs, ys, zs) = (&self.x[..n], &self.y[..n], &self.z[..n]);
        for k in 0..n {
            let mut sum = 0.0f32;
            for &(q, sign) in charges {
                let (dx, dy, dz) = (xs[k] - q.x, ys[k] - q.y, zs[k] - q.z);
                sum += sign * r1 / (dx * dx + dy * dy + dz * dz).sqrt().max(r1);
            }
            out[k] += f64::from(sum);
        }
    }

    /// `sum over points of r1 / max(|point - q|, r1)`.
    fn charge_sum(&self, q: Vec3, r1: f32) -> f32 {
        let mut total = 0.0f32;
        for k in 0..self.x.len() {
            let (dx, dy, dz) = (self.x[k] - q.x, self.y[k] - q.y, self.z[k] - q.z);
            total += r1 / (dx * dx + dy * dy + dz * dz).sqrt().max(r1);
        }
        total
    }
}

/// Pattern cells are gathered in blocks of this many cells a side.
pub const BLOCK_CELLS: u32 = 8;

/// The pattern's charges in cubic blocks: a block farther than two of its sides
/// counts as one charge of its cells' number at their centroid (its monopole; the
/// error falls as the square of size over distance), a nearer one cell by cell.
struct Blocks {
    side: f32,
    blocks: std::collections::HashMap<glam::IVec3, usize>,
    members: Vec<Points>,
    centroids: Vec<(Vec3, f32)>,
}

impl Blocks {
    fn new(side: f32) -> Self {
        Self {
            side,
            blocks: std::collections::HashMap::new(),
            members: Vec::new(),
            centroids: Vec::new(),
        }
    }

    fn push(&mut self, p: Vec3) {
        let key = (p / self.side).floor().as_ivec3();
        let next = self.members.len();
        let k = *self.blocks.entry(key).or_insert(next);
        if k == next {
            self.members.push(Points::default());
            self.centroids.push((Vec3::ZERO, 0.0));
        }
        self.members[k].push(p);
        let (sum, n) = &mut self.centroids[k];
        *sum += p;
        *n += 1.0;
    }

    /// The pattern's potential at `q`: sum over cells of r1 / max(|cell - q|, r1).
    fn potential(&self, q: Vec3, r1: f32) -> f64 {
        let far = 2.0 * self.side;
        self.members
            .iter()
            .zip(&self.centroids)
            .map(|(points, &(sum, n))| {
                let centroid = sum / n;
                let d = centroid.distance(q);
                f64::from(if d > far {
                    n * r1 / d
                } else {
                    points.charge_sum(q, r1)
                })
            })
            .sum()
    }
}

impl<'a> Fslg<'a> {
    pub fn new(
        h: f32,
        ground: Option<f32>,
        walls: (Vec3, Vec3),
        target: &'a dyn Fn(Vec3) -> f32,
    ) -> Self {
        Self {
            r1: 0.5 * h,
            ground,
            walls,
            target,
            pattern: Blocks::new(BLOCK_CELLS as f32 * h),
            removed: None,
            pattern_target: 0.0,
            pattern_sums: 0.0,
            candidates: Points::default(),
            sums: Vec::new(),
            targets: Vec::new(),
        }
    }

    /// A charge at `q` and its images: itself, the walls' (the same sign) and the
    /// ground's (the opposite sign).
    fn charges(&self, q: Vec3) -> impl Iterator<Item = (Vec3, f32)> + use<> {
        let (lo, hi) = self.walls;
        let mirrors = [
            (q, 1.0),
            (Vec3::new(q.x, 2.0 * hi.y - q.y, q.z), 1.0),
            (Vec3::new(2.0 * lo.x - q.x, q.y, q.z), 1.0),
            (Vec3::new(2.0 * hi.x - q.x, q.y, q.z), 1.0),
            (Vec3::new(q.x, q.y, 2.0 * lo.z - q.z), 1.0),
            (Vec3::new(q.x, q.y, 2.0 * hi.z - q.z), 1.0),
        ];
        let ground = self
            .ground
            .map(|y| (Vec3::new(q.x, 2.0 * y - q.y, q.z), -1.0));
        mirrors.into_iter().chain(ground)
    }
}

impl Fslg<'_> {
    /// The pattern's potential at `p`, its images' included.
    fn field(&self, p: Vec3) -> f64 {
        self.charges(p)
            .map(|(q, sign)| f64::from(sign) * self.pattern.potential(q, self.r1))
            .sum()
    }
}

impl Model for Fslg<'_> {
    fn push_candidate(&mut self, grid: &Grid, cell: usize) {
        let p = grid.centre(cell);
        // The pattern's charges at p are p's images' charges at the pattern (the
        // images are symmetric).
        let sum = self.field(p);
        self.candidates.push(p);
        self.sums.push(sum);
        self.targets.push(f64::from((self.target)(p)));
    }

    fn swap_remove_candidate(&mut self, slot: usize) {
        self.removed = Some(self.sums[slot]);
        self.candidates.swap_remove(slot);
        self.sums.swap_remove(slot);
        self.targets.swap_remove(slot);
    }

    fn add_pattern(&mut self, grid: &Grid, cell: usize) {
        let p = grid.centre(cell);
        let mut charges = [(p, 0.0); 7];
        for (slot, charge) in charges.iter_mut().zip(self.charges(p)) {
            *slot = charge;
        }
        self.candidates
            .add_charges(&charges, self.r1, &mut self.sums);
        // Every pattern cell's sum gains the new charge, and the new cell's sum is
        // the same terms and its own (1 at its own cell): the total gains both.
        let shared = self.removed.take().unwrap_or_else(|| self.field(p));
        let own: f64 = self
            .charges(p)
            .map(|(q, sign)| f64::from(sign * self.r1 / p.distance(q).max(self.r1)))
            .sum();
        self.pattern_sums += 2.0 * shared + own;
        self.pattern.push(p);
        self.pattern_target += f64::from((self.target)(p));
    }

    fn weights(&mut self, _grid: &Grid, eta: f32, out: &mut Vec<f64>) {
        let q = if self.pattern_sums > 0.0 {
            self.pattern_target / self.pattern_sums
        } else {
            0.0
        };
        out.clear();
        out.extend(self.targets.iter().zip(&self.sums).map(|(t, s)| t - q * s));
        if out.iter().any(|&v| v > 0.0) {
            for v in out.iter_mut() {
                *v = power(v.max(0.0), eta);
            }
        } else {
            normalize_power(out, eta);
        }
    }
}

/// Maps `values` onto [0, 1] (the smallest to 0, the largest to 1; all 1 when they
/// are equal) and raises them to `eta`.
pub fn normalize_power(values: &mut [f64], eta: f32) {
    let (lo, hi) = values
        .iter()
        .fold((f64::INFINITY, f64::NEG_INFINITY), |(a, b), &v| {
            (a.min(v), b.max(v))
        });
    let span = hi - lo;
    for v in values.iter_mut() {
        let x = if span > 1e-12 { (*v - lo) / span } else { 1.0 };
        *v = power(x, eta);
    }
}

/// x^eta for x in [0, 1]: integer and half-integer powers up to 10 by
/// multiplication (and one square root), others by libm's pow (the same bits on
/// every platform). The growth loop takes this once a candidate a step.
pub fn power(x: f64, eta: f32) -> f64 {
    let twice = 2.0 * eta;
    if twice == twice.round() && (0.0..=20.0).contains(&twice) {
        let whole = eta.floor() as u32;
        let mut out = if twice as u32 % 2 == 1 { x.sqrt() } else { 1.0 };
        for _ in 0..whole {
            out *= x;
        }
        out
    } else {
        libm::pow(x, f64::from(eta))
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn powers_by_multiplication_match_pow() {
        for eta in [0.0, 0.5, 1.0, 1.5, 2.0, 2.5, 3.0, 4.0, 3.7, 10.0] {
            for x in [0.0, 0.1, 0.5, 0.93, 1.0] {
                let want = libm::pow(x, f64::from(eta));
                assert!((power(x, eta) - want).abs() < 1e-12, "{x}^{eta}");
            }
        }
    }
}
