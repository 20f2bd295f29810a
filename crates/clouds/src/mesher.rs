//! Marching cubes over a grid of the field, cut into chunks of `CHUNK` cells a side.
//! Each ball adds only to the grid points within its support; an edit recomputes the
//! field where the changed balls reach and re-meshes only the chunks there, and the
//! result is the mesh meshing from scratch gives (the same sums in the same order,
//! the same cells in the same order). Field planes and chunks are worked on in
//! parallel with rayon.

use std::collections::HashMap;

use glam::Vec3;
use rayon::prelude::*;

use crate::cloud::{Cloud, CloudError, MAX_POINTS, Metaball};
use crate::mesh::CloudMesh;
use crate::tables::{EDGES, edge_axis, table};

/// Cells along each side of a chunk.
pub const CHUNK: u32 = 16;

/// A grid edge: its lower point's index times 3 plus its axis.
type EdgeKey = u64;

/// The grid, the field on it, and each chunk's triangles as grid-edge triples.
pub struct Mesher {
    cloud: Cloud,
    threshold: f32,
    origin: Vec3,
    cell: f32,
    /// Grid points along x, y and z.
    dims: [u32; 3],
    values: Vec<f32>,
    chunks: [u32; 3],
    triangles: Vec<Vec<[EdgeKey; 3]>>,
}

/// Grid points `lo..hi` along each axis.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
struct Region {
    lo: [u32; 3],
    hi: [u32; 3],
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
    /// The field and mesh of `cloud`, from scratch.
    pub fn new(cloud: &Cloud) -> Result<Self, CloudError> {
        cloud.validate()?;
        let (origin, cell, dims) = grid_of(cloud);
        let points: u64 = dims.iter().map(|&d| u64::from(d)).product();
        if points > MAX_POINTS {
            return Err(CloudError::Invalid(format!(
                "the grid would need {points} points; at most {MAX_POINTS}"
            )));
        }
        let chunks = dims.map(|d| (d - 1).div_ceil(CHUNK));
        let count = chunks.iter().product::<u32>() as usize;
        let mut mesher = Self {
            cloud: cloud.clone(),
            threshold: cloud.threshold(),
            origin,
            cell,
            dims,
            values: vec![0.0; points as usize],
            chunks,
            triangles: vec![Vec::new(); count],
        };
        mesher.fill(Region {
            lo: [0; 3],
            hi: dims,
        });
        mesher.mesh_chunks(&(0..count).collect::<Vec<_>>());
        Ok(mesher)
    }

    pub fn cloud(&self) -> &Cloud {
        &self.cloud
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

    /// Recomputes the field on `region`: zero, then each ball in order adds to the
    /// points of the region within its support box. Planes of constant z are filled
    /// in parallel; within a point the balls still add in order, so the sums are the
    /// same however the work is split.
    fn fill(&mut self, region: Region) {
        let function = self.cloud.function;
        let reaches: Vec<(Metaball, Region)> = self
            .cloud
            .balls
            .iter()
            .filter_map(|b| self.reach(b).map(|r| (*b, r)))
            .collect();
        let plane = (self.dims[0] * self.dims[1]) as usize;
        let (dims, origin, cell) = (self.dims, self.origin, self.cell);
        self.values
            .par_chunks_mut(plane)
            .enumerate()
            .filter(|(z, _)| (region.lo[2]..region.hi[2]).contains(&(*z as u32)))
            .for_each(|(z, values)| {
                let z = z as u32;
                let index = |x: u32, y: u32| (x + dims[0] * y) as usize;
                for y in region.lo[1]..region.hi[1] {
                    for x in region.lo[0]..region.hi[0] {
                        values[index(x, y)] = 0.0;
                    }
                }
                for (ball, reach) in &reaches {
                    if !(reach.lo[2]..reach.hi[2]).contains(&z) {
                        continue;
                    }
                    let lo = [0, 1].map(|a| reach.lo[a].max(region.lo[a]));
                    let hi = [0, 1].map(|a| reach.hi[a].min(region.hi[a]));
                    for y in lo[1]..hi[1] {
                        for x in lo[0]..hi[0] {
                            let p = origin + Vec3::new(x as f32, y as f32, z as f32) * cell;
                            let r2 = (p - ball.center).length_squared();
                            values[index(x, y)] += function.value(ball.radius, r2);
                        }
                    }
                }
            });
    }

    fn chunk_index(&self, c: [u32; 3]) -> usize {
        (c[0] + self.chunks[0] * (c[1] + self.chunks[1] * c[2])) as usize
    }

    /// Re-meshes `chunks`, in parallel.
    fn mesh_chunks(&mut self, chunks: &[usize]) {
        let meshed: Vec<Vec<[EdgeKey; 3]>> = chunks
            .par_iter()
            .map(|&c| self.chunk_triangles(c))
            .collect();
        for (&c, triangles) in chunks.iter().zip(meshed) {
            self.triangles[c] = triangles;
        }
    }

    fn chunk_triangles(&self, chunk: usize) -> Vec<[EdgeKey; 3]> {
        let cx = chunk as u32 % self.chunks[0];
        let cy = chunk as u32 / self.chunks[0] % self.chunks[1];
        let cz = chunk as u32 / (self.chunks[0] * self.chunks[1]);
        let cells = self.dims.map(|d| d - 1);
        let lo = [cx * CHUNK, cy * CHUNK, cz * CHUNK];
        let hi = [0, 1, 2].map(|a| (lo[a] + CHUNK).min(cells[a]));
        let table = table();
        let mut out = Vec::new();
        for z in lo[2]..hi[2] {
            for y in lo[1]..hi[1] {
                for x in lo[0]..hi[0] {
                    let at = |c: usize| {
                        [
                            x + (c as u32 & 1),
                            y + (c as u32 >> 1 & 1),
                            z + (c as u32 >> 2 & 1),
                        ]
                    };
                    let mut case = 0usize;
                    for c in 0..8 {
                        if self.values[self.index(at(c))] >= self.threshold {
                            case |= 1 << c;
                        }
                    }
                    for tri in &table[case] {
                        out.push(tri.map(|e| {
                            let e = e as usize;
                            self.index(at(EDGES[e].0)) as u64 * 3 + edge_axis(e) as u64
                        }));
                    }
                }
            }
        }
        out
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
    /// scratch when one reaches past the grid. Returns the chunks re-meshed.
    fn edit(&mut self, balls: Vec<Metaball>, changed: &[Metaball]) -> Result<usize, CloudError> {
        let mut next = self.cloud.clone();
        next.balls = balls;
        next.validate()?;
        let reaches: Option<Vec<Region>> = changed.iter().map(|b| self.reach(b)).collect();
        // A change of the bounds (a ball past them, or the outermost one gone) changes
        // the grid: mesh from scratch, as a fresh mesher would.
        let same_grid = grid_of(&next) == (self.origin, self.cell, self.dims);
        let (Some(reaches), true) = (reaches, same_grid) else {
            *self = Self::new(&next)?;
            return Ok(self.triangles.len());
        };
        self.cloud = next;
        let mut dirty: Vec<usize> = Vec::new();
        for region in reaches {
            self.fill(region);
            dirty.extend(self.chunks_of(region));
        }
        dirty.sort_unstable();
        dirty.dedup();
        self.mesh_chunks(&dirty);
        Ok(dirty.len())
    }

    /// Adds balls; returns the chunks re-meshed.
    pub fn add(&mut self, added: &[Metaball]) -> Result<usize, CloudError> {
        let mut balls = self.cloud.balls.clone();
        balls.extend_from_slice(added);
        self.edit(balls, added)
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
        self.edit(balls, &[old, ball])
    }

    /// Removes ball `index`.
    pub fn remove(&mut self, index: usize) -> Result<usize, CloudError> {
        if index >= self.cloud.balls.len() {
            return Err(CloudError::Invalid(format!("no ball {index}")));
        }
        let mut balls = self.cloud.balls.clone();
        let old = balls.remove(index);
        self.edit(balls, &[old])
    }

    /// Changes the threshold: every chunk is re-meshed (the field stays).
    pub fn set_threshold(&mut self, threshold: f32) -> Result<(), CloudError> {
        let mut next = self.cloud.clone();
        next.threshold = Some(threshold);
        next.validate()?;
        self.cloud = next;
        self.threshold = threshold;
        self.mesh_chunks(&(0..self.triangles.len()).collect::<Vec<_>>());
        Ok(())
    }

    fn value(&self, p: [i64; 3]) -> f32 {
        let clamped = [0, 1, 2].map(|a| p[a].clamp(0, i64::from(self.dims[a]) - 1) as u32);
        self.values[self.index(clamped)]
    }

    /// The field's gradient at grid point `p` by central differences.
    fn gradient(&self, p: [u32; 3]) -> Vec3 {
        let p = p.map(i64::from);
        let diff = |a: usize| {
            let mut lo = p;
            let mut hi = p;
            lo[a] -= 1;
            hi[a] += 1;
            (self.value(hi) - self.value(lo)) / (2.0 * self.cell)
        };
        Vec3::new(diff(0), diff(1), diff(2))
    }

    /// The mesh: one vertex per crossed grid edge, placed where the field crosses the
    /// threshold along it, its normal against the interpolated gradient.
    pub fn mesh(&self) -> CloudMesh {
        let mut mesh = CloudMesh::default();
        let mut vertices: HashMap<EdgeKey, u32> = HashMap::new();
        let [dx, dy, _] = self.dims;
        let point = |i: u64| {
            let i = i as u32;
            [i % dx, i / dx % dy, i / (dx * dy)]
        };
        for chunk in &self.triangles {
            for tri in chunk {
                for &key in tri {
                    let index = *vertices.entry(key).or_insert_with(|| {
                        let a = point(key / 3);
                        let mut b = a;
                        b[(key % 3) as usize] += 1;
                        let (va, vb) = (self.values[self.index(a)], self.values[self.index(b)]);
                        let t = ((self.threshold - va) / (vb - va)).clamp(0.0, 1.0);
                        let position = self.position(a).lerp(self.position(b), t);
                        let gradient = self.gradient(a).lerp(self.gradient(b), t);
                        mesh.positions.push(position);
                        mesh.normals.push(-gradient.normalize_or(Vec3::Y));
                        mesh.positions.len() as u32 - 1
                    });
                    mesh.indices.push(index);
                }
            }
        }
        mesh
    }
}
