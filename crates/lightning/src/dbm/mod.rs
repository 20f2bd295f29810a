//! Physically based lightning: the dielectric breakdown model (Niemeyer, Pietronero
//! and Wiesmann 1984; for graphics Kim and Lin 2004), grown on a 3-D grid around
//! obstacles towards any target.
//!
//! The pattern starts at potential 0 (a point, or a region such as a cloud's inside),
//! the target is at potential 1. Each step adds one of the pattern's empty
//! neighbours (26 in 3-D), candidate i with probability phi_i^eta / sum phi^eta,
//! until the pattern touches the target. Two ways to get phi:
//!
//! - [`Solver::Fslg`], no linear solve (Kim, Sewall, Sud and Lin 2007): the pattern's
//!   cells are point charges, each candidate's potential is updated by one term a new
//!   cell (see `fslg.rs` for the target's pull and the ground's images);
//! - [`Solver::Laplace`], the exact potential: Laplace's equation solved by conjugate
//!   gradients, warm-started, every [`DbmParams::solve_every`] steps, with obstacles
//!   and the box's walls as insulating boundaries.
//!
//! Obstacles are never entered: cells within [`OBSTACLE_MARGIN`] cells of one are
//! closed to growth, which keeps the jittered segments outside it. Attractors raise
//! the potential near a point (a rod on a tower). A target that the obstacles wall off
//! is found before growing (a flood fill), and growth stops with an error at
//! [`DbmParams::max_cells`].
//!
//! The result is a [`Bolt`]: the main channel is the path from the start to the cell
//! that reached the target, and on to the target's nearest point; the branches follow
//! breadth first, those shorter than [`DbmParams::min_branch_cells`] pruned; each
//! cell's point is jittered within its cell so the bolt is not a staircase; a
//! branch's radius follows the current it carries (see [`tree::Shaping`]).
//!
//! ```
//! use glam::Vec3;
//! use lightning::dbm::{DbmParams, Shape, Start, dbm};
//!
//! let params = DbmParams {
//!     start: Start::Point(Vec3::new(0.0, 2.0, 0.0)),
//!     target: Shape::Ground { y: 0.0 },
//!     obstacles: vec![Shape::Sphere { centre: Vec3::new(0.0, 1.0, 0.0), radius: 0.4 }],
//!     grid: 32,
//!     ..DbmParams::default()
//! };
//! let grown = dbm(&params, 7)?;
//! let end = grown.bolt.main_channel().last().unwrap().end;
//! assert!(end.y.abs() < 1e-5, "it strikes the ground");
//! assert_eq!(grown.bolt, dbm(&params, 7)?.bolt); // same seed, same bolt
//! # Ok::<(), lightning::LightningError>(())
//! ```

mod fslg;
pub mod grid;
mod laplace;
mod shape;
pub mod tree;

use std::collections::HashMap;

use glam::Vec3;
use rand::{RngExt, SeedableRng};

use crate::error::{finite, positive};
use crate::{Bolt, LightningError, Result, Rng};
use grid::{Grid, State};
pub use shape::{Field, Shape};

/// Cells within this many cell sizes of an obstacle are closed to growth.
pub const OBSTACLE_MARGIN: f32 = 1.5;
/// The most cells along the grid's longest side.
pub const MAX_GRID: u32 = 256;
/// The most for the Laplace solve, whose every solve visits every cell: at 128 a
/// strike takes up to minutes (docs/DBM.md).
pub const MAX_LAPLACE_GRID: u32 = 128;
/// The largest eta.
pub const MAX_ETA: f32 = 10.0;
/// The pattern's cells at which growth gives up unless told otherwise. FSLG's cost
/// grows as the square of the pattern: 20,000 cells take about a minute on one core.
pub const MAX_CELLS: usize = 20_000;

/// How the potential is found.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
#[cfg_attr(feature = "serde", serde(rename_all = "lowercase"))]
pub enum Solver {
    Fslg,
    Laplace,
}

/// Where the pattern starts.
#[derive(Clone, Debug, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
#[cfg_attr(feature = "serde", serde(rename_all = "lowercase"))]
pub enum Start {
    Point(Vec3),
    /// Every cell inside the shape (a cloud's inside: the bolt leaves it where the
    /// field pulls hardest, usually its lower side).
    Inside(Shape),
}

/// A point of raised potential: it adds `strength` times the potential of a sphere of
/// `radius` there, strength x rho / (rho + d) with rho the radius (at least a cell),
/// to the target's potential (in the Laplace solve its cells are held at that raised
/// value). A strike that reaches it ends there.
#[derive(Clone, Copy, Debug, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
pub struct Attractor {
    pub at: Vec3,
    pub radius: f32,
    pub strength: f32,
}

#[derive(Clone, Debug, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
pub struct DbmParams {
    pub start: Start,
    pub target: Shape,
    pub obstacles: Vec<Shape>,
    pub attractors: Vec<Attractor>,
    /// The grid's box; by default the start, the target's nearest point and the
    /// attractors, with room around them (half their span, at least 4 cells).
    pub bounds: Option<(Vec3, Vec3)>,
    /// Cells along the box's longest side (4 to [`MAX_GRID`]).
    pub grid: u32,
    /// The growth exponent (0 to [`MAX_ETA`]; 2 by default): higher, straighter.
    pub eta: f32,
    pub solver: Solver,
    /// Laplace: growth steps between solves.
    pub solve_every: u32,
    /// The main channel's radius.
    pub radius: f32,
    /// Branches of fewer cells are pruned.
    pub min_branch_cells: usize,
    /// How far a cell's point moves within its cell, as a share of the cell (0 to 0.45).
    pub jitter: f32,
    /// The most cells the pattern may grow to before giving up ([`MAX_CELLS`] by
    /// default).
    pub max_cells: usize,
}

impl Default for DbmParams {
    fn default() -> Self {
        Self {
            start: Start::Point(Vec3::new(0.0, 4.0, 0.0)),
            target: Shape::Ground { y: 0.0 },
            obstacles: Vec::new(),
            attractors: Vec::new(),
            bounds: None,
            grid: 64,
            eta: 2.0,
            solver: Solver::Fslg,
            solve_every: 8,
            radius: 0.02,
            min_branch_cells: 3,
            jitter: 0.3,
            max_cells: MAX_CELLS,
        }
    }
}

/// A grown bolt and what growing it took.
#[derive(Clone, Debug, PartialEq)]
pub struct Grown {
    pub bolt: Bolt,
    /// The pattern's cells, the start's included.
    pub cells: usize,
    /// The cells added by growth.
    pub steps: usize,
    /// The grid's size in cells, and the cell's side.
    pub dims: [u32; 3],
    pub h: f32,
    /// Laplace: the iterations of each solve.
    pub solves: Vec<usize>,
    /// The box-counting dimension of the grown pattern (see [`box_dimension`]).
    pub dimension: f32,
}

/// What a potential model keeps in step with the growth.
pub(crate) trait Model {
    fn push_candidate(&mut self, grid: &Grid, cell: usize);
    fn swap_remove_candidate(&mut self, slot: usize);
    fn add_pattern(&mut self, grid: &Grid, cell: usize);
    /// The candidates' growth weights, in the order they were pushed (after removals).
    fn weights(&mut self, grid: &Grid, eta: f32, out: &mut Vec<f64>);
}

impl DbmParams {
    pub fn validate(&self) -> Result<()> {
        if self.grid < 4 {
            return Err(LightningError::TooSmall {
                name: "grid",
                min: 4,
                value: self.grid as usize,
            });
        }
        if self.grid > MAX_GRID {
            return Err(LightningError::TooMany {
                name: "grid",
                max: MAX_GRID as usize,
                value: self.grid as usize,
            });
        }
        if self.solver == Solver::Laplace && self.grid > MAX_LAPLACE_GRID {
            return Err(LightningError::TooMany {
                name: "grid with the Laplace solve",
                max: MAX_LAPLACE_GRID as usize,
                value: self.grid as usize,
            });
        }
        if !(finite("eta", self.eta)? >= 0.0 && self.eta <= MAX_ETA) {
            return Err(LightningError::TooLarge {
                name: "eta (0 to 10)",
                max: MAX_ETA,
                value: self.eta,
            });
        }
        positive("radius", self.radius)?;
        if !(finite("jitter", self.jitter)? >= 0.0 && self.jitter <= 0.45) {
            return Err(LightningError::TooLarge {
                name: "jitter (0 to 0.45)",
                max: 0.45,
                value: self.jitter,
            });
        }
        match &self.start {
            Start::Point(p) => {
                for c in p.to_array() {
                    finite("the start", c)?;
                }
            }
            Start::Inside(s) => s.check("the start region")?,
        }
        self.target.check("the target")?;
        for o in &self.obstacles {
            o.check("an obstacle")?;
        }
        for a in &self.attractors {
            for c in a.at.to_array() {
                finite("an attractor", c)?;
            }
            positive("an attractor's radius", a.radius)?;
            positive("an attractor's strength", a.strength)?;
        }
        if let Some((lo, hi)) = self.bounds {
            for c in lo.to_array().into_iter().chain(hi.to_array()) {
                finite("the bounds", c)?;
            }
            positive("the bounds' size", (hi - lo).min_element())?;
        }
        if self.max_cells < 1 {
            return Err(LightningError::TooSmall {
                name: "max cells",
                min: 1,
                value: 0,
            });
        }
        Ok(())
    }

    /// A point the start holds, for the default box.
    fn start_point(&self) -> Vec3 {
        match &self.start {
            Start::Point(p) => *p,
            Start::Inside(s) => s.bounds().map_or(Vec3::ZERO, |(lo, hi)| 0.5 * (lo + hi)),
        }
    }

    /// The grid's box.
    pub fn box_bounds(&self) -> (Vec3, Vec3) {
        if let Some(b) = self.bounds {
            return b;
        }
        let start = self.start_point();
        let aim = self.target.closest_point(start);
        let mut lo = start.min(aim);
        let mut hi = start.max(aim);
        if let Start::Inside(s) = &self.start
            && let Some((a, b)) = s.bounds()
        {
            lo = lo.min(a);
            hi = hi.max(b);
        }
        for a in &self.attractors {
            lo = lo.min(a.at);
            hi = hi.max(a.at);
        }
        let span = (hi - lo).max_element().max(1e-3);
        let room = 0.5 * span;
        let cell = (span + 2.0 * room) / self.grid as f32;
        let mut lo = lo - Vec3::splat(room.max(4.0 * cell));
        let hi = hi + Vec3::splat(room.max(4.0 * cell));
        if let Shape::Ground { y } = self.target {
            // A layer of target cells under the ground, and no room wasted below.
            lo.y = y - 1.5 * cell;
        }
        (lo, hi)
    }
}

/// Grows a bolt (the same parameters and seed give the same bolt, bit for bit).
pub fn dbm(params: &DbmParams, seed: u64) -> Result<Grown> {
    params.validate()?;
    let (lo, hi) = params.box_bounds();
    let mut grid = Grid::new(lo, hi, params.grid)?;
    let h = grid.h;
    let margin = OBSTACLE_MARGIN * h;
    for o in &params.obstacles {
        grid.mark(State::Obstacle, None, |p| o.distance(p) <= margin);
    }
    let target = &params.target;
    grid.mark(State::Target, None, |p| target.contains(p));
    if let Shape::Point { at } = target {
        let cell = grid
            .cell_of(*at)
            .ok_or(LightningError::DbmOutside { what: "the target" })?;
        grid.state[cell] = State::Target;
    }
    for a in &params.attractors {
        grid.mark(State::Target, None, |p| p.distance(a.at) <= a.radius);
    }
    let start_cells: Vec<usize> = match &params.start {
        Start::Point(p) => {
            let cell = grid
                .cell_of(*p)
                .ok_or(LightningError::DbmOutside { what: "the start" })?;
            vec![cell]
        }
        Start::Inside(s) => (0..grid.len())
            .filter(|&i| s.contains(grid.centre(i)))
            .collect(),
    };
    if start_cells.is_empty() {
        return Err(LightningError::DbmStart(
            "the start region holds no cell of the grid".into(),
        ));
    }
    for &c in &start_cells {
        match grid.state[c] {
            State::Obstacle => {
                return Err(LightningError::DbmStart(
                    "the start is inside an obstacle (or within 1.5 cells of one)".into(),
                ));
            }
            State::Target => {
                return Err(LightningError::DbmStart(
                    "the start is inside the target".into(),
                ));
            }
            _ => grid.state[c] = State::Pattern,
        }
    }
    if !grid.state.contains(&State::Target) {
        return Err(LightningError::DbmOutside { what: "the target" });
    }
    if !grid.reaches(&start_cells, State::Target) {
        return Err(LightningError::DbmUnreachable);
    }
    let potential = |p: Vec3| -> f32 {
        let own = target.potential(p, h);
        params
            .attractors
            .iter()
            .map(|a| {
                a.strength * a.radius.max(h)
                    / (a.radius.max(h) + (p.distance(a.at) - a.radius).max(0.0))
            })
            .fold(own, |t, a| t + a)
    };
    let ground = match target {
        Shape::Ground { y } => Some(*y),
        _ => None,
    };
    let mut rng = Rng::seed_from_u64(seed);
    let grown = match params.solver {
        Solver::Fslg => {
            let walls = (grid.origin, grid.origin + grid.dims.as_vec3() * h);
            let mut model = fslg::Fslg::new(h, ground, walls, &potential);
            grow(&mut grid, &start_cells, params, &mut model, &mut rng)?
        }
        Solver::Laplace => {
            let phi: Vec<f32> = (0..grid.len())
                .map(|i| match grid.state[i] {
                    State::Pattern => 0.0,
                    State::Target => potential(grid.centre(i)).max(1.0),
                    _ => potential(grid.centre(i)),
                })
                .collect();
            let mut model = laplace::Laplace::new(phi, params.solve_every);
            let mut grown = grow(&mut grid, &start_cells, params, &mut model, &mut rng)?;
            grown.solves = model.iterations;
            grown
        }
    };
    Ok(grown)
}

/// The growth loop, the same for both models.
fn grow(
    grid: &mut Grid,
    start_cells: &[usize],
    params: &DbmParams,
    model: &mut dyn Model,
    rng: &mut Rng,
) -> Result<Grown> {
    let mut pattern: Vec<usize> = Vec::new();
    let mut place: HashMap<usize, usize> = HashMap::new();
    let mut parent: Vec<Option<usize>> = Vec::new();
    let mut candidates: Vec<usize> = Vec::new();
    let mut slot: HashMap<usize, usize> = HashMap::new();
    let touches_target = |grid: &Grid, cell: usize| {
        grid.neighbours(cell)
            .any(|n| grid.state[n] == State::Target)
    };
    let mut tip = None;
    for &c in start_cells {
        place.insert(c, pattern.len());
        pattern.push(c);
        parent.push(None);
        model.add_pattern(grid, c);
        if tip.is_none() && touches_target(grid, c) {
            tip = Some(c);
        }
    }
    for &c in start_cells {
        add_candidates(grid, model, &mut candidates, &mut slot, c);
    }
    let mut weights = Vec::new();
    let mut steps = 0;
    while tip.is_none() {
        if pattern.len() >= params.max_cells || candidates.is_empty() {
            return Err(LightningError::DbmCap {
                cells: params.max_cells,
            });
        }
        model.weights(grid, params.eta, &mut weights);
        let total: f64 = weights.iter().sum();
        let mut pick = rng.random::<f64>() * total;
        let mut chosen = candidates.len() - 1;
        for (k, w) in weights.iter().enumerate() {
            if pick < *w {
                chosen = k;
                break;
            }
            pick -= w;
        }
        let cell = candidates[chosen];
        // Out of the candidates (a swap with the last).
        candidates.swap_remove(chosen);
        model.swap_remove_candidate(chosen);
        slot.remove(&cell);
        if let Some(&moved) = candidates.get(chosen) {
            slot.insert(moved, chosen);
        }
        // Into the pattern, grown from its nearest pattern neighbour (the oldest of
        // the nearest).
        let centre = grid.centre(cell);
        let from = grid
            .neighbours(cell)
            .filter_map(|n| place.get(&n).map(|&k| (n, k)))
            .min_by(|a, b| {
                let da = grid.centre(a.0).distance_squared(centre);
                let db = grid.centre(b.0).distance_squared(centre);
                da.total_cmp(&db).then(a.1.cmp(&b.1))
            })
            .map(|(_, k)| k);
        grid.state[cell] = State::Pattern;
        place.insert(cell, pattern.len());
        pattern.push(cell);
        parent.push(from);
        model.add_pattern(grid, cell);
        add_candidates(grid, model, &mut candidates, &mut slot, cell);
        steps += 1;
        if touches_target(grid, cell) {
            tip = Some(cell);
        }
    }
    let tip = tip.expect("the loop ends at the target");
    let h = grid.h;
    let jitter = params.jitter * h;
    let points: Vec<Vec3> = pattern
        .iter()
        .enumerate()
        .map(|(k, &c)| match (&params.start, k) {
            (Start::Point(p), 0) => *p,
            _ => {
                let offset = Vec3::new(
                    rng.random_range(-1.0f32..=1.0),
                    rng.random_range(-1.0f32..=1.0),
                    rng.random_range(-1.0f32..=1.0),
                );
                grid.centre(c) + offset * jitter
            }
        })
        .collect();
    let tip_index = place[&tip];
    let end = params.target.closest_point(points[tip_index]);
    let end = params
        .attractors
        .iter()
        .map(|a| a.at)
        .chain(std::iter::once(end))
        .min_by(|a, b| {
            a.distance(points[tip_index])
                .total_cmp(&b.distance(points[tip_index]))
        })
        .unwrap_or(end);
    let tree = tree::Tree { points, parent };
    let bolt = tree.bolt(
        tip_index,
        end,
        &tree::Shaping {
            radius: params.radius,
            min_branch_cells: params.min_branch_cells,
        },
    );
    let cells: Vec<glam::IVec3> = pattern.iter().map(|&c| grid.coord(c)).collect();
    Ok(Grown {
        bolt,
        cells: pattern.len(),
        steps,
        dims: grid.dims.as_uvec3().to_array(),
        h,
        solves: Vec::new(),
        dimension: box_dimension(&cells),
    })
}

/// Makes the free neighbours of `cell` candidates.
fn add_candidates(
    grid: &mut Grid,
    model: &mut dyn Model,
    candidates: &mut Vec<usize>,
    slot: &mut HashMap<usize, usize>,
    cell: usize,
) {
    let fresh: Vec<usize> = grid
        .neighbours(cell)
        .filter(|&n| grid.state[n] == State::Free)
        .collect();
    for n in fresh {
        grid.state[n] = State::Candidate;
        slot.insert(n, candidates.len());
        candidates.push(n);
        model.push_candidate(grid, n);
    }
}

/// The box-counting dimension of a set of cells: the slope of log N(s) against
/// log(1 / s) over boxes of s = 1, 2, 4 and 8 cells (least squares).
pub fn box_dimension(cells: &[glam::IVec3]) -> f32 {
    let sizes = [1, 2, 4, 8];
    let points: Vec<(f32, f32)> = sizes
        .iter()
        .map(|&s| {
            let boxes: std::collections::HashSet<glam::IVec3> = cells
                .iter()
                .map(|c| c.div_euclid(glam::IVec3::splat(s)))
                .collect();
            (-(s as f32).ln(), (boxes.len().max(1) as f32).ln())
        })
        .collect();
    let n = points.len() as f32;
    let (mx, my) = points
        .iter()
        .fold((0.0, 0.0), |(a, b), p| (a + p.0 / n, b + p.1 / n));
    let (sxy, sxx) = points.iter().fold((0.0, 0.0), |(a, b), p| {
        (a + (p.0 - mx) * (p.1 - my), b + (p.0 - mx) * (p.0 - mx))
    });
    sxy / sxx
}
