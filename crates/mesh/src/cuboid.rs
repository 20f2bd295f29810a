use glam::Vec3;

use crate::{Mesh, MeshError, Vertex};

/// The box from `min` to `max` (each coordinate of `min` below `max`'s): six faces of
/// four vertices each, with flat normals.
pub fn cuboid(min: Vec3, max: Vec3) -> Result<Mesh, MeshError> {
    for (name, v) in [("box width", max.x - min.x), ("box height", max.y - min.y)]
        .into_iter()
        .chain([("box depth", max.z - min.z)])
    {
        crate::error::positive(name, v)?;
    }
    let mut mesh = Mesh::default();
    for axis in [Vec3::X, Vec3::Y, Vec3::Z] {
        for normal in [axis, -axis] {
            // Two edges of the face with (a x b) along its normal.
            let a = Vec3::new(axis.y, axis.z, axis.x);
            let b = normal.cross(a);
            let base = mesh.vertices.len() as u32;
            for (s, t) in [(-1.0, -1.0), (1.0, -1.0), (1.0, 1.0), (-1.0, 1.0)] {
                // Each coordinate of a corner is exactly min's or max's.
                let towards = normal + s * a + t * b;
                let p = Vec3::select(towards.cmpgt(Vec3::ZERO), max, min);
                mesh.vertices.push(Vertex::new(p, normal));
            }
            mesh.indices
                .extend_from_slice(&[base, base + 1, base + 2, base, base + 2, base + 3]);
        }
    }
    Ok(mesh)
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::mesh::checks::*;

    #[test]
    fn a_box_is_closed_and_faces_out() {
        let m = cuboid(Vec3::new(-0.2, 0.0, 1.0), Vec3::new(0.6, 0.5, 1.8)).unwrap();
        assert_eq!((m.vertices.len(), m.triangle_count()), (24, 12));
        assert!(m.is_watertight());
        assert_wound_outward(&m);
        assert_unit_normals(&m);
        assert_eq!(
            m.bounds(),
            Some((Vec3::new(-0.2, 0.0, 1.0), Vec3::new(0.6, 0.5, 1.8)))
        );
        assert!(cuboid(Vec3::ONE, Vec3::ZERO).is_err());
    }

    #[test]
    fn a_submesh_keeps_only_its_vertices() {
        let m = cuboid(Vec3::ZERO, Vec3::ONE).unwrap();
        let face = m.submesh(2..4);
        assert_eq!(
            (face.vertices.len(), face.indices),
            (4, vec![0, 1, 2, 0, 2, 3])
        );
        assert!(m.submesh(0..0).vertices.is_empty());
    }
}
