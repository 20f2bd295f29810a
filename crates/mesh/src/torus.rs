use std::f32::consts::TAU;

use glam::Vec3;

use crate::error::{at_least, positive};
use crate::mesh::grid_indices;
use crate::{Mesh, MeshError, Vertex};

/// A torus lying in the xz plane around the y axis: `major` is the distance from the
/// centre to the middle of the tube, `minor` the tube's radius; `rings` vertices go
/// around the y axis and `sides` around the tube.
pub fn torus(major: f32, minor: f32, rings: u32, sides: u32) -> Result<Mesh, MeshError> {
    positive("major radius", major)?;
    positive("minor radius", minor)?;
    at_least("rings", 3, rings)?;
    at_least("sides", 3, sides)?;
    let mut vertices = Vec::with_capacity((rings * sides) as usize);
    // Column-major grid: columns go around the tube, rows around the y axis.
    for s in 0..sides {
        let v = TAU * s as f32 / sides as f32;
        for r in 0..rings {
            let u = TAU * r as f32 / rings as f32;
            let normal = Vec3::new(v.cos() * u.cos(), v.sin(), v.cos() * u.sin());
            let centre = Vec3::new(major * u.cos(), 0.0, major * u.sin());
            vertices.push(Vertex::new(centre + minor * normal, normal));
        }
    }
    Ok(Mesh {
        vertices,
        indices: grid_indices(sides, rings, true, true),
    })
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::mesh::checks::*;

    #[test]
    fn counts() {
        let m = torus(1.0, 0.25, 24, 12).unwrap();
        assert_eq!(m.vertices.len(), 24 * 12);
        assert_eq!(m.triangle_count(), 2 * 24 * 12);
    }

    #[test]
    fn normals_point_away_from_the_tube_centre() {
        let m = torus(1.0, 0.25, 24, 12).unwrap();
        assert_unit_normals(&m);
        assert_wound_outward(&m);
        for v in &m.vertices {
            let p = Vec3::from(v.position);
            let centre = Vec3::new(p.x, 0.0, p.z).normalize();
            let out = p - centre;
            assert!((out.length() - 0.25).abs() < 1e-4);
            assert!(out.normalize().dot(Vec3::from(v.normal)) > 0.999);
        }
    }

    #[test]
    fn closed_and_not_degenerate() {
        let m = torus(0.6, 0.2, 40, 16).unwrap();
        assert!(m.is_watertight());
        assert_no_degenerate(&m);
    }

    #[test]
    fn bad_parameters() {
        assert!(matches!(
            torus(0.0, 0.2, 8, 8),
            Err(MeshError::NotPositive { .. })
        ));
        assert!(matches!(
            torus(1.0, f32::NAN, 8, 8),
            Err(MeshError::NotPositive { .. })
        ));
        assert!(matches!(
            torus(1.0, 0.2, 2, 8),
            Err(MeshError::TooFew { .. })
        ));
    }
}
