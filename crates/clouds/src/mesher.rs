//! Marching cubes over a grid of the field, cut into chunks of `CHUNK` cells a side.
//! Each ball adds only to the grid points within its support; an edit recomputes the
//! field where the changed balls reach and re-meshes only the chunks there, and the
//! result is the mesh meshing from scratch gives (the same sums in the same order,
//! the same cells in the same order). Field planes and chunks are worked on in
//! parallel with rayon.

use glam::Vec3;
use rayon::prelude::*;
use rustc_hash::FxHashMap;

use crate::cloud::{Cloud, CloudError, MAX_GRID, MAX_POINTS, Metaball};
use crate::field::FieldFunction;
use crate::mesh::CloudMesh;
use crate::progress::Progress;
use crate::tables::{EDGES, edge_axis, table};

/// Cells along each side of a chunk.
pub const CHUNK: u32 = 16;

/// A grid edge: its lower point's x, y and z (16 bits each) and its axis, packed, so
/// that the point comes back without dividing.
type EdgeKey = u64;

// A grid has at most MAX_GRID + 3 points along an axis.
const _: () = assert!(MAX_GRID + 3 < 1 << 16);

fn edge_key(p: [u32; 3], axis: usize) -> EdgeKey {
    u64::from(p[0]) | u64::from(p[1]) << 16 | u64::from(p[2]) << 32 | (axis as u64) << 48
}

fn edge_of(key: EdgeKey) -> ([u32; 3], usize) {
    let coordinate = |shift: u32| (key >> shift & 0xFFFF) as u32;
    (
        [coordinate(0), coordinate(16), coordinate(32)],
        (key >> 48) as usize,
    )
}

/// One chunk's share of the mesh: the crossed edges its triangles use, in order of
/// first use, and the triangles as indices into them.
#[derive(Clone, Debug, Default)]
struct ChunkPart {
    keys: Vec<EdgeKey>,
    triangles: Vec<[u32; 3]>,
}

/// Entries of a chunk's table of edge numbers: 3 edges for each of its (CHUNK + 1)^3
/// points.
const PART_TABLE: usize = 3 * ((CHUNK + 1) * (CHUNK + 1) * (CHUNK + 1)) as usize;
const NO_NUMBER: u32 = u32::MAX;

/// The grid, the field on it, and each chunk's part of the mesh.
#[derive(Clone)]
pub struct Mesher {
    cloud: Cloud,
    threshold: f32,
    origin: Vec3,
    cell: f32,
    /// Grid points along x, y and z.
    dims: [u32; 3],
    values: Vec<f32>,
    chunks: [u32; 3],
    parts: Vec<ChunkPart>,
    changes: Changes,
}

/// What was re-meshed since the last `Mesher::take_changes`: every chunk (a new grid,
/// whose chunk count may differ), or these.
#[derive(Clone, Debug, PartialEq, Eq)]
pub enum Changes {
    All,
    Chunks(Vec<usize>),
}

/// Runs `$body` with `$profile` bound to the profile of field function `$function`,
/// known at compile time, so that the inner loops are one straight run of arithmetic.
macro_rules! with_profile {
    ($function:expr, |$profile:ident| $body:expr) => {
        match $function {
            FieldFunction::InverseSquare => {
                let $profile = |a2| FieldFunction::InverseSquare.profile(a2);
                $body
            }
            FieldFunction::Wyvill => {
                let $profile = |a2| FieldFunction::Wyvill.profile(a2);
                $body
            }
            FieldFunction::ModifiedWyvill => {
                let $profile = |a2| FieldFunction::ModifiedWyvill.profile(a2);
                $body
            }
        }
    };
}

/// Grid points `lo..hi` along each axis.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
struct Region {
    lo: [u32; 3],
    hi: [u32; 3],
}

impl Region {
    fn points(&self) -> usize {
        (0..3).map(|a| (self.hi[a] - self.lo[a]) as usize).product()
    }
}

/// A ball the grid holds: the ball, its support squared and the grid points its
/// support covers.
#[derive(Clone, Copy, Debug)]
struct Reach {
    ball: Metaball,
    s2: f32,
    region: Region,
}

/// Where grid points are: the grid's origin and cell size.
#[derive(Clone, Copy, Debug)]
struct Grid {
    origin: Vec3,
    cell: f32,
}

impl Grid {
    /// Adds `reach`'s ball to the points of `target` within its support, in `out`,
    /// which holds the points of `window` (x fastest, then y, then z). Every point
    /// gets the same arithmetic wherever its window is, so blocks and planes sum
    /// alike.
    fn add_ball(
        &self,
        out: &mut [f32],
        window: Region,
        target: Region,
        reach: &Reach,
        profile: &impl Fn(f32) -> f32,
    ) {
        let (origin, cell, ball, s2) = (self.origin, self.cell, reach.ball, reach.s2);
        let inverse_cell = 1.0 / cell;
        let inverse_s2 = 1.0 / s2;
        let centre = (ball.center.x - origin.x) * inverse_cell;
        let x_offset = origin.x - ball.center.x;
        let lo = [0, 1, 2].map(|a| reach.region.lo[a].max(target.lo[a]));
        let hi = [0, 1, 2].map(|a| reach.region.hi[a].min(target.hi[a]));
        let width = (window.hi[0] - window.lo[0]) as usize;
        let height = (window.hi[1] - window.lo[1]) as usize;
        for z in lo[2]..hi[2] {
            let dz = origin.z + z as f32 * cell - ball.center.z;
            for y in lo[1]..hi[1] {
                let dy = origin.y + y as f32 * cell - ball.center.y;
                let rest = dy * dy + dz * dz;
                if rest >= s2 {
                    continue;
                }
                // The points of the row inside the support sphere, one more each side
                // for rounding (the profile is 0 past it anyway).
                let half = (s2 - rest).sqrt() * inverse_cell + 1.0;
                // Truncating a non-negative float floors it (and `as` saturates).
                let x0 = (centre - half).max(lo[0] as f32) as u32;
                let x1 = ((centre + half).max(0.0) as u32 + 1).min(hi[0]);
                let row =
                    ((z - window.lo[2]) as usize * height + (y - window.lo[1]) as usize) * width;
                for x in x0..x1 {
                    let dx = x_offset + x as f32 * cell;
                    out[row + (x - window.lo[0]) as usize] +=
                        profile((dx * dx + rest) * inverse_s2);
                }
            }
        }
    }
}

/// The grid a cloud is meshed on: origin, cell size and points along each axis.
fn grid_of(cloud: &Cloud) -> (Vec3, f32, [u32; 3]) {
    let (lo, hi) = cloud.bounds();
    let extent = hi - lo;
    let cell = (extent.max_element() / cloud.grid as f32).max(1e-6);
    // One cell of margin on every side, so the surface never touches the border.
    let origin = lo - Vec3::splat(cell);
    let dims = ((extent / cell).ceil() + Vec3::splat(3.0))
        .to_array()
        .map(|d| d as u32);
    (origin, cell, dims)
}

impl Mesher {
    /// The field points meshing `cloud` takes (its grid's), before any is made.
    pub fn points_of(cloud: &Cloud) -> u64 {
        grid_of(cloud).2.iter().map(|&d| u64::from(d)).product()
    }

    /// The field and mesh of `cloud`, from scratch.
    pub fn new(cloud: &Cloud) -> Result<Self, CloudError> {
        Self::with_progress(cloud, &Progress::new())
    }

    /// `new`, counting its planes and chunks in `progress` and stopping with
    /// `CloudError::Stopped` when `progress` is stopped.
    pub fn with_progress(cloud: &Cloud, progress: &Progress) -> Result<Self, CloudError> {
        cloud.validate()?;
        let (origin, cell, dims) = grid_of(cloud);
        let points = Self::points_of(cloud);
        if points > MAX_POINTS {
            return Err(CloudError::Invalid(format!(
                "the grid would need {points} points; at most {MAX_POINTS}"
            )));
        }
        let chunks = dims.map(|d| (d - 1).div_ceil(CHUNK));
        let count = chunks.iter().product::<u32>() as usize;
        progress.expect(u64::from(dims[2]) + count as u64);
        let mut mesher = Self {
            cloud: cloud.clone(),
            threshold: cloud.threshold(),
            origin,
            cell,
            dims,
            values: vec![0.0; points as usize],
            chunks,
            parts: vec![ChunkPart::default(); count],
            changes: Changes::All,
        };
        mesher.fill(mesher.whole(), progress)?;
        mesher.mesh_chunks(&(0..count).collect::<Vec<_>>(), progress)?;
        Ok(mesher)
    }

    /// Every grid point.
    fn whole(&self) -> Region {
        Region {
            lo: [0; 3],
            hi: self.dims,
        }
    }

    pub fn cloud(&self) -> &Cloud {
        &self.cloud
    }

    /// The sampled field, x fastest then y then z, and the grid points along each
    /// axis (cells are one fewer).
    pub fn field(&self) -> (&[f32], [u32; 3]) {
        (&self.values, self.dims)
    }

    /// The sampled field at `p`, interpolated trilinearly between grid points (0
    /// outside the grid): the field as the mesh sees it, with no sum over balls.
    pub fn field_at(&self, p: Vec3) -> f32 {
        let g = (p - self.origin) / self.cell;
        let top = Vec3::new(
            (self.dims[0] - 1) as f32,
            (self.dims[1] - 1) as f32,
            (self.dims[2] - 1) as f32,
        );
        if !(g.cmpge(Vec3::ZERO).all() && g.cmple(top).all()) {
            return 0.0;
        }
        let base = g.floor().min(top - 1.0).max(Vec3::ZERO);
        let f = g - base;
        let [x, y, z] = base.to_array().map(|v| v as u32);
        let at = |dx: u32, dy: u32, dz: u32| self.values[self.index([x + dx, y + dy, z + dz])];
        crate::noise::trilinear(at, f)
    }

    /// The threshold the mesh is at.
    pub fn threshold(&self) -> f32 {
        self.threshold
    }

    /// The chunks of `CHUNK`^3 cells the grid is cut into.
    pub fn chunk_count(&self) -> usize {
        self.parts.len()
    }

    /// The box chunk `c` covers (its cells' corners).
    pub fn chunk_bounds(&self, c: usize) -> (Vec3, Vec3) {
        let at = self.chunk_coordinates(c);
        let lo = at.map(|a| a * CHUNK);
        let hi = [0, 1, 2].map(|k| ((at[k] + 1) * CHUNK).min(self.dims[k] - 1));
        (self.position(lo), self.position(hi))
    }

    /// What was re-meshed since the last call (or since `new`: everything).
    pub fn take_changes(&mut self) -> Changes {
        std::mem::replace(&mut self.changes, Changes::Chunks(Vec::new()))
    }

    fn changed(&mut self, chunks: &[usize]) {
        if let Changes::Chunks(list) = &mut self.changes {
            list.extend_from_slice(chunks);
            list.sort_unstable();
            list.dedup();
        }
    }

    /// The grid's cell size.
    pub fn cell(&self) -> f32 {
        self.cell
    }

    fn index(&self, p: [u32; 3]) -> usize {
        (p[0] + self.dims[0] * (p[1] + self.dims[1] * p[2])) as usize
    }

    fn position(&self, p: [u32; 3]) -> Vec3 {
        self.origin + Vec3::new(p[0] as f32, p[1] as f32, p[2] as f32) * self.cell
    }

    /// The grid points a ball's support covers, or `None` past the grid.
    fn reach(&self, ball: &Metaball) -> Option<Region> {
        let s = self.cloud.function.support(ball.radius);
        let lo = ((ball.center - Vec3::splat(s) - self.origin) / self.cell).floor();
        let hi = ((ball.center + Vec3::splat(s) - self.origin) / self.cell).ceil() + Vec3::ONE;
        let max = Vec3::new(
            self.dims[0] as f32,
            self.dims[1] as f32,
            self.dims[2] as f32,
        );
        if lo.cmplt(Vec3::ZERO).any() || hi.cmpgt(max).any() {
            return None;
        }
        Some(Region {
            lo: lo.to_array().map(|v| v as u32),
            hi: hi.to_array().map(|v| v as u32),
        })
    }

    /// Every ball the grid holds, with its support squared and its reach, in order.
    fn reaches(&self) -> Vec<Reach> {
        let function = self.cloud.function;
        self.cloud
            .balls
            .iter()
            .filter_map(|b| {
                let support = function.support(b.radius);
                self.reach(b).map(|region| Reach {
                    ball: *b,
                    s2: support * support,
                    region,
                })
            })
            .collect()
    }

    /// Recomputes the field on `region`: zero, then each ball in order adds to the
    /// points of the region inside its support sphere. Planes of constant z are filled
    /// in parallel; within a point the balls still add in order, so the sums are the
    /// same however the work is split.
    fn fill(&mut self, region: Region, progress: &Progress) -> Result<(), CloudError> {
        let reaches = self.reaches();
        let plane = (self.dims[0] * self.dims[1]) as usize;
        let (dims, grid) = (self.dims, self.grid());
        let mut values = std::mem::take(&mut self.values);
        with_profile!(self.cloud.function, |profile| {
            values
                .par_chunks_mut(plane)
                .enumerate()
                .for_each(|(z, values)| {
                    let z = z as u32;
                    if !(region.lo[2]..region.hi[2]).contains(&z) || progress.stopped() {
                        return;
                    }
                    let window = Region {
                        lo: [0, 0, z],
                        hi: [dims[0], dims[1], z + 1],
                    };
                    let target = Region {
                        lo: [region.lo[0], region.lo[1], z],
                        hi: [region.hi[0], region.hi[1], z + 1],
                    };
                    let width = dims[0] as usize;
                    for y in target.lo[1]..target.hi[1] {
                        let row = y as usize * width;
                        values[row + target.lo[0] as usize..row + target.hi[0] as usize].fill(0.0);
                    }
                    for reach in &reaches {
                        if (reach.region.lo[2]..reach.region.hi[2]).contains(&z) {
                            grid.add_ball(values, window, target, reach, &profile);
                        }
                    }
                    progress.advance(1);
                });
        });
        self.values = values;
        if progress.stopped() {
            return Err(CloudError::Stopped);
        }
        Ok(())
    }

    /// The grid points chunk `c` owns: `CHUNK` along each axis from its corner, and
    /// the grid's last points for the last chunk along an axis. The blocks of all
    /// chunks tile the grid.
    fn block(&self, c: usize) -> Region {
        let at = self.chunk_coordinates(c);
        let lo = at.map(|v| v * CHUNK);
        let hi = [0, 1, 2].map(|a| {
            if at[a] + 1 == self.chunks[a] {
                self.dims[a]
            } else {
                lo[a] + CHUNK
            }
        });
        Region { lo, hi }
    }

    /// Recomputes the field on the blocks of `chunks`: each block in parallel from the
    /// balls that reach it, in order, so each point gets the sums `fill` gives it.
    fn refill(&mut self, chunks: &[usize], progress: &Progress) -> Result<(), CloudError> {
        progress.expect(chunks.len() as u64);
        let mut slot = vec![u32::MAX; self.parts.len()];
        for (i, &c) in chunks.iter().enumerate() {
            slot[c] = i as u32;
        }
        // Which balls reach each block, in ball order.
        let reaches = self.reaches();
        let mut lists: Vec<Vec<u32>> = vec![Vec::new(); chunks.len()];
        let last = self.chunks.map(|c| c - 1);
        for (r, reach) in reaches.iter().enumerate() {
            let lo = [0, 1, 2].map(|a| (reach.region.lo[a] / CHUNK).min(last[a]));
            let hi = [0, 1, 2].map(|a| ((reach.region.hi[a] - 1) / CHUNK).min(last[a]));
            for z in lo[2]..=hi[2] {
                for y in lo[1]..=hi[1] {
                    for x in lo[0]..=hi[0] {
                        let s = slot[self.chunk_index([x, y, z])];
                        if s != u32::MAX {
                            lists[s as usize].push(r as u32);
                        }
                    }
                }
            }
        }
        let grid = self.grid();
        let blocks: Vec<(Region, Vec<f32>)> = with_profile!(self.cloud.function, |profile| {
            chunks
                .par_iter()
                .zip(&lists)
                .map(|(&c, list)| {
                    let block = self.block(c);
                    let mut out = vec![0.0; block.points()];
                    if !progress.stopped() {
                        for &r in list {
                            grid.add_ball(&mut out, block, block, &reaches[r as usize], &profile);
                        }
                        progress.advance(1);
                    }
                    (block, out)
                })
                .collect()
        });
        if progress.stopped() {
            return Err(CloudError::Stopped);
        }
        for (block, out) in blocks {
            let width = (block.hi[0] - block.lo[0]) as usize;
            let mut rows = out.chunks_exact(width);
            for z in block.lo[2]..block.hi[2] {
                for y in block.lo[1]..block.hi[1] {
                    let start = self.index([block.lo[0], y, z]);
                    let row = rows.next().expect("a block has a row per y and z");
                    self.values[start..start + width].copy_from_slice(row);
                }
            }
        }
        Ok(())
    }

    fn grid(&self) -> Grid {
        Grid {
            origin: self.origin,
            cell: self.cell,
        }
    }

    fn chunk_coordinates(&self, c: usize) -> [u32; 3] {
        let c = c as u32;
        [
            c % self.chunks[0],
            c / self.chunks[0] % self.chunks[1],
            c / (self.chunks[0] * self.chunks[1]),
        ]
    }

    fn chunk_index(&self, c: [u32; 3]) -> usize {
        (c[0] + self.chunks[0] * (c[1] + self.chunks[1] * c[2])) as usize
    }

    /// Re-meshes `chunks`, in parallel, each into its old part's buffers.
    fn mesh_chunks(&mut self, chunks: &[usize], progress: &Progress) -> Result<(), CloudError> {
        let old: Vec<ChunkPart> = chunks
            .iter()
            .map(|&c| std::mem::take(&mut self.parts[c]))
            .collect();
        let meshed: Vec<ChunkPart> = chunks
            .par_iter()
            .zip(old)
            .map_init(
                || vec![NO_NUMBER; PART_TABLE],
                |table, (&c, part)| {
                    if progress.stopped() {
                        return part;
                    }
                    progress.advance(1);
                    self.chunk_part(c, table, part)
                },
            )
            .collect();
        for (&c, part) in chunks.iter().zip(meshed) {
            self.parts[c] = part;
        }
        if progress.stopped() {
            return Err(CloudError::Stopped);
        }
        Ok(())
    }

    /// Marches chunk `chunk`'s cells into `part` (emptied first, its buffers kept),
    /// numbering its crossed edges in `numbers` (all `NO_NUMBER` on entry, and again
    /// on return).
    fn chunk_part(&self, chunk: usize, numbers: &mut [u32], mut part: ChunkPart) -> ChunkPart {
        let [cx, cy, cz] = self.chunk_coordinates(chunk);
        let cells = self.dims.map(|d| d - 1);
        let lo = [cx * CHUNK, cy * CHUNK, cz * CHUNK];
        let hi = [0, 1, 2].map(|a| (lo[a] + CHUNK).min(cells[a]));
        let cases = table();
        part.keys.clear();
        part.triangles.clear();
        let side = (CHUNK + 1) as usize;
        let slot = |p: [u32; 3], axis: usize| {
            let local = [0, 1, 2].map(|a| (p[a] - lo[a]) as usize);
            3 * (local[0] + side * (local[1] + side * local[2])) + axis
        };
        // Each edge's slot from the slot of its cell's corner 0.
        let edge_slots: [usize; 12] = std::array::from_fn(|e| {
            let c = EDGES[e].0;
            3 * ((c & 1) + side * ((c >> 1 & 1) + side * (c >> 2 & 1))) + edge_axis(e)
        });
        let inside = |i: usize| u8::from(self.values[i] >= self.threshold);
        // For each of the chunk's rows of points along x (x from lo to hi inclusive):
        // bit 0 if a point is inside, bit 1 if one is outside. A row of cells whose
        // four point rows are all outside (or all inside) has no surface: most rows of
        // a cloud's grid are empty sky.
        let (ny, nz) = ((hi[1] - lo[1] + 1) as usize, (hi[2] - lo[2] + 1) as usize);
        let mut kinds = vec![0u8; ny * nz];
        for (r, kind) in kinds.iter_mut().enumerate() {
            let (y, z) = (lo[1] + (r % ny) as u32, lo[2] + (r / ny) as u32);
            let start = self.index([lo[0], y, z]);
            let row = &self.values[start..=start + (hi[0] - lo[0]) as usize];
            *kind = row
                .iter()
                .fold(0, |k, &v| k | if v >= self.threshold { 1 } else { 2 });
        }
        for z in lo[2]..hi[2] {
            for y in lo[1]..hi[1] {
                let (ry, rz) = ((y - lo[1]) as usize, (z - lo[2]) as usize);
                let spanned = kinds[ry + ny * rz]
                    | kinds[ry + 1 + ny * rz]
                    | kinds[ry + ny * (rz + 1)]
                    | kinds[ry + 1 + ny * (rz + 1)];
                if spanned != 3 {
                    continue;
                }
                // The four rows of points along x that this row of cells spans, in the
                // order of corner bits 1 (y) and 2 (z): corner c of the cell at x is
                // point `rows[c >> 1] + x + (c & 1)`.
                let rows = [(0, 0), (1, 0), (0, 1), (1, 1)]
                    .map(|(dy, dz)| self.index([0, y + dy, z + dz]));
                // The corner bits of the cell's low-x face (corners 0, 2, 4, 6), carried
                // over from the previous cell's high-x face.
                let face = |x: u32| {
                    rows.iter().enumerate().fold(0u8, |bits, (r, &row)| {
                        bits | inside(row + x as usize) << (2 * r)
                    })
                };
                let mut low = face(lo[0]);
                let row_slot = slot([lo[0], y, z], 0);
                for x in lo[0]..hi[0] {
                    let cell_slot = row_slot + 3 * (x - lo[0]) as usize;
                    let high = face(x + 1);
                    let case = (low | high << 1) as usize;
                    low = high;
                    if case == 0 || case == 255 {
                        continue;
                    }
                    for tri in &cases[case] {
                        part.triangles.push(tri.map(|e| {
                            let e = e as usize;
                            let number = &mut numbers[cell_slot + edge_slots[e]];
                            if *number == NO_NUMBER {
                                *number = part.keys.len() as u32;
                                let c = EDGES[e].0 as u32;
                                let point = [x + (c & 1), y + (c >> 1 & 1), z + (c >> 2 & 1)];
                                part.keys.push(edge_key(point, edge_axis(e)));
                            }
                            *number
                        }));
                    }
                }
            }
        }
        for &key in &part.keys {
            let (point, axis) = edge_of(key);
            numbers[slot(point, axis)] = NO_NUMBER;
        }
        part
    }

    /// The chunks holding a cell that touches a point of `region`.
    fn chunks_of(&self, region: Region) -> Vec<usize> {
        let lo = region.lo.map(|v| v.saturating_sub(1) / CHUNK);
        let hi = [0, 1, 2].map(|a| ((region.hi[a]) / CHUNK).min(self.chunks[a] - 1));
        let mut out = Vec::new();
        for z in lo[2]..=hi[2] {
            for y in lo[1]..=hi[1] {
                for x in lo[0]..=hi[0] {
                    out.push(self.chunk_index([x, y, z]));
                }
            }
        }
        out
    }

    /// Replaces the balls with `balls` after an edit touching `changed` (the old and
    /// new versions of every changed ball): re-meshes only where they reach, or from
    /// scratch when one reaches past the grid. However many balls changed, the field
    /// is recomputed once on the blocks of the chunks they reach, and all of it when
    /// that is most of the grid, so an edit costs at most meshing from scratch.
    /// Returns the chunks re-meshed.
    fn edit(
        &mut self,
        balls: Vec<Metaball>,
        changed: &[Metaball],
        progress: &Progress,
    ) -> Result<usize, CloudError> {
        let mut next = self.cloud.clone();
        next.balls = balls;
        next.validate()?;
        let reaches: Option<Vec<Region>> = changed.iter().map(|b| self.reach(b)).collect();
        // A change of the bounds (a ball past them, or the outermost one gone) changes
        // the grid: mesh from scratch, as a fresh mesher would.
        let same_grid = grid_of(&next) == (self.origin, self.cell, self.dims);
        let (Some(reaches), true) = (reaches, same_grid) else {
            *self = Self::with_progress(&next, progress)?;
            return Ok(self.parts.len());
        };
        self.cloud = next;
        let mut marked = vec![false; self.parts.len()];
        for region in reaches {
            for c in self.chunks_of(region) {
                marked[c] = true;
            }
        }
        let dirty: Vec<usize> = (0..marked.len()).filter(|&c| marked[c]).collect();
        if 2 * dirty.len() > self.parts.len() {
            progress.expect(u64::from(self.dims[2]));
            self.fill(self.whole(), progress)?;
        } else {
            self.refill(&dirty, progress)?;
        }
        progress.expect(dirty.len() as u64);
        self.mesh_chunks(&dirty, progress)?;
        self.changed(&dirty);
        Ok(dirty.len())
    }

    /// Adds balls; returns the chunks re-meshed.
    pub fn add(&mut self, added: &[Metaball]) -> Result<usize, CloudError> {
        self.add_with(added, &Progress::new())
    }

    /// The mesher with `added` balls, counting its work in `progress`. A stop
    /// (`CloudError::Stopped`) drops the half-edited mesher; the caller keeps its
    /// cloud as it was by keeping the mesher it cloned this one from.
    pub fn with_added(
        mut self,
        added: &[Metaball],
        progress: &Progress,
    ) -> Result<Self, CloudError> {
        self.add_with(added, progress)?;
        Ok(self)
    }

    fn add_with(&mut self, added: &[Metaball], progress: &Progress) -> Result<usize, CloudError> {
        let mut balls = self.cloud.balls.clone();
        balls.extend_from_slice(added);
        self.edit(balls, added, progress)
    }

    /// Moves or resizes ball `index`.
    pub fn replace(&mut self, index: usize, ball: Metaball) -> Result<usize, CloudError> {
        let old = *self
            .cloud
            .balls
            .get(index)
            .ok_or_else(|| CloudError::Invalid(format!("no ball {index}")))?;
        let mut balls = self.cloud.balls.clone();
        balls[index] = ball;
        self.edit(balls, &[old, ball], &Progress::new())
    }

    /// Removes ball `index`.
    pub fn remove(&mut self, index: usize) -> Result<usize, CloudError> {
        if index >= self.cloud.balls.len() {
            return Err(CloudError::Invalid(format!("no ball {index}")));
        }
        let mut balls = self.cloud.balls.clone();
        let old = balls.remove(index);
        self.edit(balls, &[old], &Progress::new())
    }

    /// Changes the threshold: every chunk is re-meshed (the field stays).
    pub fn set_threshold(&mut self, threshold: f32) -> Result<(), CloudError> {
        self.threshold_with(threshold, &Progress::new())
    }

    /// The mesher at `threshold`, counting its chunks in `progress`; a stop drops it,
    /// as `with_added` does.
    pub fn with_threshold(
        mut self,
        threshold: f32,
        progress: &Progress,
    ) -> Result<Self, CloudError> {
        self.threshold_with(threshold, progress)?;
        Ok(self)
    }

    fn threshold_with(&mut self, threshold: f32, progress: &Progress) -> Result<(), CloudError> {
        let mut next = self.cloud.clone();
        next.threshold = Some(threshold);
        next.validate()?;
        self.cloud = next;
        self.threshold = threshold;
        progress.expect(self.parts.len() as u64);
        self.mesh_chunks(&(0..self.parts.len()).collect::<Vec<_>>(), progress)?;
        self.changes = Changes::All;
        Ok(())
    }

    /// The field's gradient at grid point `p` (index `i`) by central differences,
    /// times twice the cell size (only its direction is used): one-sided at the grid's
    /// border, where the neighbour is the point itself.
    fn gradient(&self, p: [u32; 3], i: usize) -> Vec3 {
        let strides = [1, self.dims[0], self.dims[0] * self.dims[1]].map(|s| s as usize);
        let diff = |a: usize| {
            let lo = if p[a] > 0 { i - strides[a] } else { i };
            let hi = if p[a] + 1 < self.dims[a] {
                i + strides[a]
            } else {
                i
            };
            self.values[hi] - self.values[lo]
        };
        Vec3::new(diff(0), diff(1), diff(2))
    }

    /// The mesh: one vertex per crossed grid edge, placed where the field crosses the
    /// threshold along it, its normal against the interpolated gradient.
    pub fn mesh(&self) -> CloudMesh {
        // The chunks' parts one after the other. An edge inside a chunk is in that
        // chunk's part only; one on a face between chunks is in both parts, and is
        // numbered once, through a map (FxHash: plain integer keys nobody hostile
        // chooses).
        let on_face = |key: EdgeKey| {
            let (p, axis) = edge_of(key);
            (0..3).any(|b| b != axis && p[b] % CHUNK == 0)
        };
        let vertices: usize = self.parts.iter().map(|p| p.keys.len()).sum();
        let mut shared: FxHashMap<EdgeKey, u32> = FxHashMap::default();
        shared.reserve(vertices / 4);
        let mut keys = Vec::with_capacity(vertices);
        let mut indices =
            Vec::with_capacity(self.parts.iter().map(|p| 3 * p.triangles.len()).sum());
        let mut numbers = Vec::new();
        for part in &self.parts {
            numbers.clear();
            for &key in &part.keys {
                let next = keys.len() as u32;
                let number = if on_face(key) {
                    *shared.entry(key).or_insert(next)
                } else {
                    next
                };
                if number == next {
                    keys.push(key);
                }
                numbers.push(number);
            }
            indices.extend(
                part.triangles
                    .iter()
                    .flatten()
                    .map(|&i| numbers[i as usize]),
            );
        }
        self.place(&keys, indices)
    }

    /// Chunk `c`'s part of the mesh on its own: its vertices on the chunk's faces are
    /// also in the neighbours' parts, at the same positions with the same normals, so
    /// the parts drawn together show no seam. An edit changes only the parts of the
    /// chunks it re-meshed (`take_changes`).
    pub fn chunk_mesh(&self, c: usize) -> CloudMesh {
        let part = &self.parts[c];
        self.place(
            &part.keys,
            part.triangles.iter().flatten().copied().collect(),
        )
    }

    /// The mesh of these vertices (placed in parallel) and triangles.
    fn place(&self, keys: &[EdgeKey], indices: Vec<u32>) -> CloudMesh {
        let (positions, normals) = keys
            .par_iter()
            .with_min_len(4096)
            .map(|&key| self.vertex(key))
            .unzip();
        CloudMesh {
            positions,
            normals,
            indices,
        }
    }

    /// The vertex on grid edge `key`: where the field crosses the threshold along it,
    /// and the normal against the gradient interpolated there.
    fn vertex(&self, key: EdgeKey) -> (Vec3, Vec3) {
        let (a, axis) = edge_of(key);
        // The edge's upper point, without indexing an array by `axis` (which kept the
        // point in memory, and each vertex waited on reloading it).
        let b = [0, 1, 2].map(|k| a[k] + u32::from(axis == k));
        let (ia, ib) = (self.index(a), self.index(b));
        let (va, vb) = (self.values[ia], self.values[ib]);
        let t = ((self.threshold - va) / (vb - va)).clamp(0.0, 1.0);
        let position = self.position(a).lerp(self.position(b), t);
        let gradient = self.gradient(a, ia).lerp(self.gradient(b, ib), t);
        (position, -gradient.normalize_or(Vec3::Y))
    }
}
