use std::f32::consts::{PI, TAU};

use glam::Vec3;

use crate::error::{at_least, positive};
use crate::mesh::grid_indices;
use crate::{Mesh, MeshError, Vertex};

/// A UV sphere about the origin with `slices` around the y axis and `stacks` from
/// pole to pole. Each pole is one vertex with a fan of triangles, so no triangle is
/// degenerate and the mesh is watertight.
pub fn uv_sphere(radius: f32, slices: u32, stacks: u32) -> Result<Mesh, MeshError> {
    positive("radius", radius)?;
    at_least("slices", 3, slices)?;
    at_least("stacks", 2, stacks)?;
    let rings = stacks - 1;
    let mut vertices = Vec::with_capacity((slices * rings + 2) as usize);
    // Column-major grid: columns around the y axis, rows from north to south.
    for s in 0..slices {
        let theta = TAU * s as f32 / slices as f32;
        for k in 1..stacks {
            let phi = PI * k as f32 / stacks as f32;
            let n = Vec3::new(phi.sin() * theta.cos(), phi.cos(), phi.sin() * theta.sin());
            vertices.push(Vertex::new(radius * n, n));
        }
    }
    let mut indices = if rings > 1 {
        grid_indices(slices, rings, true, false)
    } else {
        Vec::new()
    };
    let north = vertices.len() as u32;
    vertices.push(Vertex::new(Vec3::Y * radius, Vec3::Y));
    let south = north + 1;
    vertices.push(Vertex::new(-Vec3::Y * radius, -Vec3::Y));
    for s in 0..slices {
        let next = (s + 1) % slices;
        indices.extend_from_slice(&[north, next * rings, s * rings]);
        let last = rings - 1;
        indices.extend_from_slice(&[south, s * rings + last, next * rings + last]);
    }
    Ok(Mesh { vertices, indices })
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::mesh::checks::*;

    #[test]
    fn counts() {
        let m = uv_sphere(1.0, 16, 8).unwrap();
        assert_eq!(m.vertices.len(), 16 * 7 + 2);
        assert_eq!(m.triangle_count(), 2 * 16 * 6 + 2 * 16);
    }

    #[test]
    fn outward_unit_normals_on_the_surface() {
        let m = uv_sphere(0.5, 16, 8).unwrap();
        assert_unit_normals(&m);
        assert_wound_outward(&m);
        for v in &m.vertices {
            let p = Vec3::from(v.position);
            assert!((p.length() - 0.5).abs() < 1e-5);
            assert!(p.normalize().dot(Vec3::from(v.normal)) > 0.9999);
        }
    }

    #[test]
    fn closed_and_not_degenerate() {
        for (slices, stacks) in [(3, 2), (16, 8), (48, 24)] {
            let m = uv_sphere(1.0, slices, stacks).unwrap();
            assert!(m.is_watertight(), "{slices}x{stacks}");
            assert_no_degenerate(&m);
        }
    }

    #[test]
    fn bad_parameters() {
        assert!(uv_sphere(-1.0, 8, 8).is_err());
        assert!(uv_sphere(1.0, 8, 1).is_err());
    }
}
