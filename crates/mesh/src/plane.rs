use glam::Vec3;

use crate::error::{at_least, positive};
use crate::mesh::grid_indices;
use crate::{Mesh, MeshError, Vertex};

/// A square in the xz plane centred on the origin, facing +y, `size` on a side and
/// split into `divisions` x `divisions` cells (more cells, better per-vertex lighting
/// on hardware that interpolates; here they also make line mode readable).
pub fn plane(size: f32, divisions: u32) -> Result<Mesh, MeshError> {
    positive("size", size)?;
    at_least("divisions", 1, divisions)?;
    let n = divisions + 1;
    let mut vertices = Vec::with_capacity((n * n) as usize);
    // Column-major grid: columns along z, rows along x; dz x dx = +y.
    for c in 0..n {
        let z = size * (c as f32 / divisions as f32 - 0.5);
        for r in 0..n {
            let x = size * (r as f32 / divisions as f32 - 0.5);
            vertices.push(Vertex::new(Vec3::new(x, 0.0, z), Vec3::Y));
        }
    }
    Ok(Mesh {
        vertices,
        indices: grid_indices(n, n, false, false),
    })
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::mesh::checks::*;

    #[test]
    fn faces_up_with_the_right_counts() {
        let m = plane(10.0, 4).unwrap();
        assert_eq!(m.vertices.len(), 25);
        assert_eq!(m.triangle_count(), 32);
        assert_unit_normals(&m);
        assert_wound_outward(&m);
        assert_no_degenerate(&m);
        assert!(!m.is_watertight());
        let xs: Vec<f32> = m.vertices.iter().map(|v| v.position[0]).collect();
        assert_eq!(xs.iter().copied().fold(f32::MAX, f32::min), -5.0);
        assert_eq!(xs.iter().copied().fold(f32::MIN, f32::max), 5.0);
    }
}
