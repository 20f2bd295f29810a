use std::collections::HashMap;

use glam::Vec3;

/// A mesh vertex: position and unit normal, laid out for a vertex buffer.
#[repr(C)]
#[derive(Clone, Copy, Debug, Default, PartialEq, bytemuck::Pod, bytemuck::Zeroable)]
pub struct Vertex {
    pub position: [f32; 3],
    pub normal: [f32; 3],
}

impl Vertex {
    pub fn new(position: Vec3, normal: Vec3) -> Self {
        Self {
            position: position.to_array(),
            normal: normal.normalize().to_array(),
        }
    }
}

/// An indexed triangle list.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct Mesh {
    pub vertices: Vec<Vertex>,
    pub indices: Vec<u32>,
}

impl Mesh {
    pub fn triangle_count(&self) -> usize {
        self.indices.len() / 3
    }

    /// The corners of triangle `t`.
    pub fn triangle(&self, t: usize) -> [Vec3; 3] {
        let corner =
            |k: usize| Vec3::from(self.vertices[self.indices[3 * t + k] as usize].position);
        [corner(0), corner(1), corner(2)]
    }

    /// The smallest triangle area (0 for an empty mesh).
    pub fn min_triangle_area(&self) -> f32 {
        (0..self.triangle_count())
            .map(|t| {
                let [a, b, c] = self.triangle(t);
                0.5 * (b - a).cross(c - a).length()
            })
            .reduce(f32::min)
            .unwrap_or(0.0)
    }

    /// Whether the surface is closed and consistently wound: after welding vertices
    /// at exactly the same position (normals may differ across a crease; a mesh's
    /// builders copy a shared position, never compute it twice), every directed edge
    /// appears exactly once and its reverse exactly once.
    pub fn is_watertight(&self) -> bool {
        let mut ids = HashMap::new();
        let weld: Vec<usize> = self
            .vertices
            .iter()
            .map(|v| {
                let key = v.position.map(|c| (c + 0.0).to_bits());
                let next = ids.len();
                *ids.entry(key).or_insert(next)
            })
            .collect();
        let mut edges: HashMap<(usize, usize), u32> = HashMap::new();
        for tri in self.indices.chunks_exact(3) {
            for k in 0..3 {
                let a = weld[tri[k] as usize];
                let b = weld[tri[(k + 1) % 3] as usize];
                *edges.entry((a, b)).or_default() += 1;
            }
        }
        !edges.is_empty()
            && edges
                .iter()
                .all(|(&(a, b), &n)| n == 1 && edges.get(&(b, a)) == Some(&1))
    }

    /// The triangles `triangles` as a mesh of their own, with only the vertices they
    /// use (in order of first use).
    pub fn submesh(&self, triangles: std::ops::Range<usize>) -> Mesh {
        let mut place: HashMap<u32, u32> = HashMap::new();
        let mut out = Mesh::default();
        for &i in &self.indices[3 * triangles.start..3 * triangles.end] {
            let j = *place.entry(i).or_insert_with(|| {
                out.vertices.push(self.vertices[i as usize]);
                out.vertices.len() as u32 - 1
            });
            out.indices.push(j);
        }
        out
    }

    /// The smallest box that holds every vertex, as (min, max); `None` when empty.
    pub fn bounds(&self) -> Option<(Vec3, Vec3)> {
        let mut points = self.vertices.iter().map(|v| Vec3::from(v.position));
        let first = points.next()?;
        Some(points.fold((first, first), |(lo, hi), p| (lo.min(p), hi.max(p))))
    }

    /// Appends `other`, shifting its indices.
    pub fn append(&mut self, other: Mesh) {
        let base = self.vertices.len() as u32;
        self.vertices.extend(other.vertices);
        self.indices
            .extend(other.indices.into_iter().map(|i| i + base));
    }
}

/// Indices for a grid of `columns` x `rows` vertices (column-major: vertex
/// `c * rows + r`), two triangles a cell, wound so that d(column) x d(row) faces out.
/// `wrap_columns` / `wrap_rows` join the last column / row to the first.
pub(crate) fn grid_indices(
    columns: u32,
    rows: u32,
    wrap_columns: bool,
    wrap_rows: bool,
) -> Vec<u32> {
    let cells_c = if wrap_columns { columns } else { columns - 1 };
    let cells_r = if wrap_rows { rows } else { rows - 1 };
    let at = |c: u32, r: u32| (c % columns) * rows + (r % rows);
    let mut indices = Vec::with_capacity((cells_c * cells_r * 6) as usize);
    for c in 0..cells_c {
        for r in 0..cells_r {
            let (a, b, d, e) = (at(c, r), at(c + 1, r), at(c, r + 1), at(c + 1, r + 1));
            indices.extend_from_slice(&[a, b, d, b, e, d]);
        }
    }
    indices
}

#[cfg(test)]
pub(crate) mod checks {
    use super::*;

    /// Every normal is unit length.
    pub fn assert_unit_normals(mesh: &Mesh) {
        for v in &mesh.vertices {
            let n = Vec3::from(v.normal);
            assert!((n.length() - 1.0).abs() < 1e-4, "normal {n} is not unit");
        }
    }

    /// Every triangle's geometric normal agrees with its vertex normals (CCW outside).
    pub fn assert_wound_outward(mesh: &Mesh) {
        for t in 0..mesh.triangle_count() {
            let [a, b, c] = mesh.triangle(t);
            let face = (b - a).cross(c - a);
            let n: Vec3 = (0..3)
                .map(|k| Vec3::from(mesh.vertices[mesh.indices[3 * t + k] as usize].normal))
                .sum();
            assert!(face.dot(n) > 0.0, "triangle {t} is wound inward");
        }
    }

    pub fn assert_no_degenerate(mesh: &Mesh) {
        assert!(
            mesh.min_triangle_area() > 1e-7,
            "degenerate triangle: {}",
            mesh.min_triangle_area()
        );
    }
}
