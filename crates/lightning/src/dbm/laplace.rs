//! The exact potential: Laplace's equation on the grid's cells, solved by conjugate
//! gradients warm-started from the last solve, every `every` growth steps.
//!
//! Boundary conditions: the pattern at potential 0 and the targets at 1 (an
//! attractor's cells at its raised potential) are fixed; obstacles and the box's
//! walls are insulators (no flux through them: the 6-cell stencil leaves them out).
//! A candidate's weight is its potential to the power eta, as in the DBM of
//! Niemeyer, Pietronero and Wiesmann.

use super::Model;
use super::grid::{FACES, Grid, State};

/// The residual (largest over cells) at which a solve stops.
pub const TOLERANCE: f32 = 1e-4;
/// The most iterations one solve takes.
pub const MAX_ITERATIONS: usize = 2000;

pub struct Laplace {
    phi: Vec<f32>,
    every: u32,
    since: u32,
    solved: bool,
    candidates: Vec<usize>,
    /// Iterations of every solve so far (for the benchmark's report).
    pub iterations: Vec<usize>,
}

impl Laplace {
    /// `phi` is the first guess for every cell, the fixed ones included.
    pub fn new(phi: Vec<f32>, every: u32) -> Self {
        Self {
            phi,
            every: every.max(1),
            since: 0,
            solved: false,
            candidates: Vec::new(),
            iterations: Vec::new(),
        }
    }

    fn unknown(state: State) -> bool {
        matches!(state, State::Free | State::Candidate)
    }

    /// Conjugate gradients on the unknown cells, in a compact numbering with each
    /// cell's stencil listed once.
    pub fn solve(&mut self, grid: &Grid) {
        let n = grid.len();
        let mut number = vec![u32::MAX; n];
        let unknowns: Vec<usize> = (0..n).filter(|&i| Self::unknown(grid.state[i])).collect();
        for (k, &i) in unknowns.iter().enumerate() {
            number[i] = k as u32;
        }
        // Each unknown's open faces: the count, and the unknown neighbours (the fixed
        // ones go into the right-hand side).
        let mut degree = vec![0f32; unknowns.len()];
        let mut rhs = vec![0f32; unknowns.len()];
        let mut links: Vec<[u32; 6]> = vec![[u32::MAX; 6]; unknowns.len()];
        for (k, &i) in unknowns.iter().enumerate() {
            let c = grid.coord(i);
            let mut slot = 0;
            for d in FACES {
                let m = c + d;
                if !grid.inside(m) {
                    continue;
                }
                let m = grid.index(m);
                match grid.state[m] {
                    State::Obstacle => continue,
                    _ if number[m] != u32::MAX => {
                        links[k][slot] = number[m];
                        slot += 1;
                    }
                    _ => rhs[k] += self.phi[m],
                }
                degree[k] += 1.0;
            }
        }
        let apply = |x: &[f32], out: &mut [f32]| {
            for k in 0..x.len() {
                let mut sum = degree[k] * x[k];
                for &m in &links[k] {
                    if m == u32::MAX {
                        break;
                    }
                    sum -= x[m as usize];
                }
                out[k] = sum;
            }
        };
        let mut x: Vec<f32> = unknowns.iter().map(|&i| self.phi[i]).collect();
        let mut r = vec![0f32; x.len()];
        apply(&x, &mut r);
        for (rk, bk) in r.iter_mut().zip(&rhs) {
            *rk = bk - *rk;
        }
        let mut p = r.clone();
        let mut ap = vec![0f32; x.len()];
        let dot = |a: &[f32], b: &[f32]| -> f64 {
            a.iter()
                .zip(b)
                .map(|(x, y)| f64::from(*x) * f64::from(*y))
                .sum()
        };
        let mut rr = dot(&r, &r);
        let mut iterations = 0;
        while iterations < MAX_ITERATIONS {
            if r.iter().fold(0.0f32, |m, v| m.max(v.abs())) < TOLERANCE {
                break;
            }
            apply(&p, &mut ap);
            let pap = dot(&p, &ap);
            if pap <= 0.0 {
                break;
            }
            let alpha = (rr / pap) as f32;
            for k in 0..x.len() {
                x[k] += alpha * p[k];
                r[k] -= alpha * ap[k];
            }
            let next = dot(&r, &r);
            let beta = (next / rr) as f32;
            rr = next;
            for k in 0..x.len() {
                p[k] = r[k] + beta * p[k];
            }
            iterations += 1;
        }
        for (k, &i) in unknowns.iter().enumerate() {
            self.phi[i] = x[k];
        }
        self.iterations.push(iterations);
        self.solved = true;
        self.since = 0;
    }
}

impl Model for Laplace {
    fn push_candidate(&mut self, _grid: &Grid, cell: usize) {
        self.candidates.push(cell);
    }

    fn swap_remove_candidate(&mut self, slot: usize) {
        self.candidates.swap_remove(slot);
    }

    fn add_pattern(&mut self, _grid: &Grid, cell: usize) {
        self.phi[cell] = 0.0;
        self.since += 1;
    }

    fn weights(&mut self, grid: &Grid, eta: f32, out: &mut Vec<f64>) {
        if !self.solved || self.since >= self.every {
            self.solve(grid);
        }
        out.clear();
        out.extend(
            self.candidates
                .iter()
                .map(|&c| super::fslg::power(f64::from(self.phi[c].max(0.0)), eta)),
        );
        if out.iter().all(|&w| w <= 0.0) {
            out.iter_mut().for_each(|w| *w = 1.0);
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use glam::Vec3;

    #[test]
    fn between_two_plates_the_potential_is_linear() {
        let mut g = Grid::new(Vec3::ZERO, Vec3::new(8.0, 8.0, 2.0), 8).unwrap();
        g.mark(State::Pattern, None, |p| p.y < 1.0);
        g.mark(State::Target, None, |p| p.y > 7.0);
        let phi: Vec<f32> = (0..g.len())
            .map(|i| {
                if g.state[i] == State::Target {
                    1.0
                } else {
                    0.0
                }
            })
            .collect();
        let mut solver = Laplace::new(phi, 1);
        solver.solve(&g);
        for i in 0..g.len() {
            let y = g.coord(i).y;
            let want = y as f32 / 7.0;
            assert!((solver.phi[i] - want).abs() < 1e-3, "row {y}");
        }
    }
}
