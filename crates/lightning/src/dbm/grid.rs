//! The lattice the pattern grows on: a box of cubic cells, each free, in the
//! pattern, a candidate, inside an obstacle or inside a target.

use glam::{IVec3, Vec3};

use crate::LightningError;

/// What a cell holds.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
#[repr(u8)]
pub enum State {
    Free,
    Pattern,
    Candidate,
    Obstacle,
    Target,
}

/// A box of `dims` cells of side `h` from `origin` (the corner of cell 0).
#[derive(Clone, Debug)]
pub struct Grid {
    pub origin: Vec3,
    pub h: f32,
    pub dims: IVec3,
    pub state: Vec<State>,
}

/// The 26 neighbours of a cell.
pub const NEIGHBOURS: [IVec3; 26] = {
    let mut out = [IVec3::ZERO; 26];
    let mut k = 0;
    let mut i = 0;
    while i < 27 {
        let d = IVec3::new(i % 3 - 1, (i / 3) % 3 - 1, i / 9 - 1);
        if !(d.x == 0 && d.y == 0 && d.z == 0) {
            out[k] = d;
            k += 1;
        }
        i += 1;
    }
    out
};

/// The 6 face neighbours of a cell (the Laplace stencil).
pub const FACES: [IVec3; 6] = [
    IVec3::X,
    IVec3::NEG_X,
    IVec3::Y,
    IVec3::NEG_Y,
    IVec3::Z,
    IVec3::NEG_Z,
];

impl Grid {
    /// The box from `min` to `max` with `cells` cells along its longest side; every
    /// side at least 3 cells.
    pub fn new(min: Vec3, max: Vec3, cells: u32) -> Result<Self, LightningError> {
        let extent = max - min;
        let h = extent.max_element() / cells as f32;
        if !(h.is_finite() && h > 0.0) {
            return Err(LightningError::NotPositive {
                name: "the grid's cell size",
                value: h,
            });
        }
        let dims = (extent / h).ceil().as_ivec3().max(IVec3::splat(3));
        let count = dims.x as usize * dims.y as usize * dims.z as usize;
        Ok(Self {
            origin: min,
            h,
            dims,
            state: vec![State::Free; count],
        })
    }

    /// The number of cells (at least 27).
    pub fn len(&self) -> usize {
        self.state.len()
    }

    pub fn is_empty(&self) -> bool {
        self.state.is_empty()
    }

    pub fn index(&self, c: IVec3) -> usize {
        (c.x as usize) + self.dims.x as usize * (c.y as usize + self.dims.y as usize * c.z as usize)
    }

    pub fn coord(&self, i: usize) -> IVec3 {
        let (nx, ny) = (self.dims.x as usize, self.dims.y as usize);
        IVec3::new(
            (i % nx) as i32,
            ((i / nx) % ny) as i32,
            (i / (nx * ny)) as i32,
        )
    }

    pub fn inside(&self, c: IVec3) -> bool {
        c.cmpge(IVec3::ZERO).all() && c.cmplt(self.dims).all()
    }

    /// The centre of cell `i`.
    pub fn centre(&self, i: usize) -> Vec3 {
        self.origin + (self.coord(i).as_vec3() + 0.5) * self.h
    }

    /// The cell that holds `p`, if the box does.
    pub fn cell_of(&self, p: Vec3) -> Option<usize> {
        let c = ((p - self.origin) / self.h).floor().as_ivec3();
        self.inside(c).then(|| self.index(c))
    }

    /// The cells in the box next to `i` (26-connected).
    pub fn neighbours(&self, i: usize) -> impl Iterator<Item = usize> + '_ {
        let c = self.coord(i);
        NEIGHBOURS
            .iter()
            .map(move |d| c + *d)
            .filter(|n| self.inside(*n))
            .map(|n| self.index(n))
    }

    /// Marks every cell whose centre `test` accepts, as `state`, unless it already
    /// holds `keep`.
    pub fn mark(&mut self, state: State, keep: Option<State>, test: impl Fn(Vec3) -> bool) {
        for i in 0..self.len() {
            if Some(self.state[i]) != keep && test(self.centre(i)) {
                self.state[i] = state;
            }
        }
    }

    /// Whether a cell of `state` is reachable from `from` through cells that are not
    /// obstacles (26-connected).
    pub fn reaches(&self, from: &[usize], state: State) -> bool {
        let mut seen = vec![false; self.len()];
        let mut stack: Vec<usize> = from.to_vec();
        for &i in from {
            seen[i] = true;
        }
        while let Some(i) = stack.pop() {
            for n in self.neighbours(i) {
                if seen[n] || self.state[n] == State::Obstacle {
                    continue;
                }
                if self.state[n] == state {
                    return true;
                }
                seen[n] = true;
                stack.push(n);
            }
        }
        false
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn cells_and_neighbours() {
        let g = Grid::new(Vec3::ZERO, Vec3::new(4.0, 2.0, 1.0), 4).unwrap();
        assert_eq!(g.dims, IVec3::new(4, 3, 3));
        assert_eq!(g.h, 1.0);
        let i = g.index(IVec3::new(1, 1, 1));
        assert_eq!(g.coord(i), IVec3::new(1, 1, 1));
        assert_eq!(g.centre(i), Vec3::splat(1.5));
        assert_eq!(g.cell_of(Vec3::splat(1.2)), Some(i));
        assert_eq!(g.cell_of(Vec3::splat(-0.1)), None);
        assert_eq!(g.neighbours(i).count(), 26);
        assert_eq!(g.neighbours(0).count(), 7);
        assert_eq!(NEIGHBOURS.len(), 26);
    }

    #[test]
    fn a_wall_of_obstacles_cuts_reach() {
        let mut g = Grid::new(Vec3::ZERO, Vec3::splat(6.0), 6).unwrap();
        g.mark(State::Target, None, |p| p.y < 1.0);
        let top = g.cell_of(Vec3::new(3.0, 5.5, 3.0)).unwrap();
        assert!(g.reaches(&[top], State::Target));
        g.mark(State::Obstacle, None, |p| (p.y - 3.0).abs() < 0.6);
        assert!(!g.reaches(&[top], State::Target));
    }
}
