use std::collections::HashMap;
use std::fmt::Write as _;

use glam::Vec3;

/// A triangle mesh with a unit normal per vertex; triangles wind counter-clockwise
/// seen from outside.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct CloudMesh {
    pub positions: Vec<Vec3>,
    pub normals: Vec<Vec3>,
    pub indices: Vec<u32>,
}

impl CloudMesh {
    /// The mesh crate's indexed vertex list (for renderers and exporters).
    pub fn to_mesh(&self) -> ::mesh::Mesh {
        ::mesh::Mesh {
            vertices: self
                .positions
                .iter()
                .zip(&self.normals)
                .map(|(p, n)| ::mesh::Vertex::new(*p, *n))
                .collect(),
            indices: self.indices.clone(),
        }
    }

    pub fn triangle_count(&self) -> usize {
        self.indices.len() / 3
    }

    pub fn triangle(&self, t: usize) -> [Vec3; 3] {
        let i = &self.indices[3 * t..3 * t + 3];
        [0, 1, 2].map(|k| self.positions[i[k] as usize])
    }

    /// Every edge is shared by exactly two triangles, which run along it in opposite
    /// directions (closed, consistently wound).
    pub fn is_closed(&self) -> bool {
        let mut directed: HashMap<(u32, u32), u32> = HashMap::new();
        for t in self.indices.chunks_exact(3) {
            for k in 0..3 {
                *directed.entry((t[k], t[(k + 1) % 3])).or_default() += 1;
            }
        }
        directed
            .iter()
            .all(|(&(a, b), &n)| n == 1 && directed.get(&(b, a)) == Some(&1))
    }

    /// The enclosed volume (positive for outward winding).
    pub fn volume(&self) -> f32 {
        (0..self.triangle_count())
            .map(|t| {
                let [a, b, c] = self.triangle(t);
                a.dot(b.cross(c)) / 6.0
            })
            .sum()
    }

    /// How many separate pieces the mesh has (by shared vertices).
    pub fn components(&self) -> usize {
        let mut parent: Vec<u32> = (0..self.positions.len() as u32).collect();
        fn root(parent: &mut [u32], mut v: u32) -> u32 {
            while parent[v as usize] != v {
                parent[v as usize] = parent[parent[v as usize] as usize];
                v = parent[v as usize];
            }
            v
        }
        for t in self.indices.chunks_exact(3) {
            for k in 1..3 {
                let (a, b) = (root(&mut parent, t[0]), root(&mut parent, t[k]));
                parent[a as usize] = b;
            }
        }
        let used: std::collections::HashSet<u32> = self.indices.iter().copied().collect();
        let roots: std::collections::HashSet<u32> =
            used.into_iter().map(|v| root(&mut parent, v)).collect();
        roots.len()
    }

    /// Wavefront OBJ with normals: `v`, `vn` and `f a//a b//b c//c` lines.
    pub fn to_obj(&self) -> String {
        let mut out = String::from("# frankenlab metaball cloud\n");
        for p in &self.positions {
            let _ = writeln!(out, "v {} {} {}", p.x, p.y, p.z);
        }
        for n in &self.normals {
            let _ = writeln!(out, "vn {} {} {}", n.x, n.y, n.z);
        }
        for t in self.indices.chunks_exact(3) {
            let [a, b, c] = [t[0] + 1, t[1] + 1, t[2] + 1];
            let _ = writeln!(out, "f {a}//{a} {b}//{b} {c}//{c}");
        }
        out
    }
}
