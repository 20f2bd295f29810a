use std::f32::consts::TAU;

use glam::Vec3;

use crate::error::{at_least, positive};
use crate::mesh::grid_indices;
use crate::{Mesh, MeshError, Vertex};

/// The axis a [`PartialCylinder`] runs along.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub enum Axis {
    X,
    Y,
    Z,
}

impl Axis {
    /// `(e1, axis, e2)` with `e1 x axis = e2`: angles are measured from `e1` towards `e2`
    /// (for Y: from +x towards +z; for Z: from +y towards +x; for X: from +z towards +y).
    pub fn frame(self) -> (Vec3, Vec3, Vec3) {
        match self {
            Axis::X => (Vec3::Z, Vec3::X, Vec3::Y),
            Axis::Y => (Vec3::X, Vec3::Y, Vec3::Z),
            Axis::Z => (Vec3::Y, Vec3::Z, Vec3::X),
        }
    }

    pub fn unit(self) -> Vec3 {
        self.frame().1
    }
}

/// A cylinder, or a wedge of one: one end at the origin, running `length` along
/// `axis`, covering the angles `start_angle..end_angle` (radians; a full turn gives a
/// closed tube). `slices` cells go around, `stacks` along. `caps` closes the ends with
/// discs (or pie slices).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct PartialCylinder {
    pub radius: f32,
    pub length: f32,
    pub slices: u32,
    pub stacks: u32,
    pub start_angle: f32,
    pub end_angle: f32,
    pub axis: Axis,
    pub caps: bool,
}

impl PartialCylinder {
    /// A full, capped cylinder along `axis`.
    pub fn full(radius: f32, length: f32, slices: u32, stacks: u32, axis: Axis) -> Self {
        Self {
            radius,
            length,
            slices,
            stacks,
            start_angle: 0.0,
            end_angle: TAU,
            axis,
            caps: true,
        }
    }

    fn sweep(&self) -> f32 {
        self.end_angle - self.start_angle
    }

    /// Whether the angle range is a whole turn (the side wraps around).
    pub fn is_full_turn(&self) -> bool {
        (self.sweep() - TAU).abs() < 1e-5
    }

    pub fn validate(&self) -> Result<(), MeshError> {
        positive("radius", self.radius)?;
        positive("length", self.length)?;
        at_least("slices", 1, self.slices)?;
        at_least("stacks", 1, self.stacks)?;
        let sweep = self.sweep();
        if !(self.start_angle.is_finite()
            && self.end_angle.is_finite()
            && sweep > 0.0
            && sweep <= TAU + 1e-5)
        {
            return Err(MeshError::AngleRange {
                start: self.start_angle,
                end: self.end_angle,
            });
        }
        if self.is_full_turn() {
            at_least("slices of a full cylinder", 3, self.slices)?;
        }
        Ok(())
    }

    pub fn build(&self) -> Result<Mesh, MeshError> {
        self.validate()?;
        let (e1, axis, e2) = self.axis.frame();
        let full = self.is_full_turn();
        let around = if full { self.slices } else { self.slices + 1 };
        let along = self.stacks + 1;
        let angle = |k: u32| self.start_angle + self.sweep() * k as f32 / self.slices as f32;
        let radial = |a: f32| a.cos() * e1 + a.sin() * e2;

        let mut mesh = Mesh::default();
        // Column-major grid: columns along the axis, rows around it; d(along) x d(angle)
        // faces out.
        for h in 0..along {
            let offset = axis * self.length * h as f32 / self.stacks as f32;
            for k in 0..around {
                let n = radial(angle(k));
                mesh.vertices.push(Vertex::new(offset + self.radius * n, n));
            }
        }
        mesh.indices = grid_indices(along, around, false, full);

        if self.caps {
            for (height, normal) in [(0.0, -axis), (self.length, axis)] {
                mesh.append(self.cap(height, normal, around, radial, angle));
            }
        }
        Ok(mesh)
    }

    fn cap(
        &self,
        height: f32,
        normal: Vec3,
        around: u32,
        radial: impl Fn(f32) -> Vec3,
        angle: impl Fn(u32) -> f32,
    ) -> Mesh {
        let centre = self.axis.unit() * height;
        let mut cap = Mesh::default();
        cap.vertices.push(Vertex::new(centre, normal));
        for k in 0..around {
            cap.vertices
                .push(Vertex::new(centre + self.radius * radial(angle(k)), normal));
        }
        let wedges = self.slices;
        for k in 0..wedges {
            let a = 1 + k;
            let b = 1 + (k + 1) % around;
            // The far cap faces +axis: counter-clockwise seen from there is e1 -> e2.
            if normal.dot(self.axis.unit()) > 0.0 {
                cap.indices.extend_from_slice(&[0, b, a]);
            } else {
                cap.indices.extend_from_slice(&[0, a, b]);
            }
        }
        cap
    }
}

#[cfg(test)]
mod tests {
    use std::f32::consts::{FRAC_PI_2, PI};

    use super::*;
    use crate::mesh::checks::*;

    fn wedge(axis: Axis, caps: bool) -> PartialCylinder {
        PartialCylinder {
            radius: 0.5,
            length: 2.0,
            slices: 12,
            stacks: 3,
            start_angle: 0.25 * PI,
            end_angle: 1.25 * PI,
            axis,
            caps,
        }
    }

    #[test]
    fn counts() {
        let open = wedge(Axis::Y, false).build().unwrap();
        assert_eq!(open.vertices.len(), 13 * 4);
        assert_eq!(open.triangle_count(), 2 * 12 * 3);
        let full = PartialCylinder::full(0.5, 2.0, 12, 3, Axis::Y)
            .build()
            .unwrap();
        assert_eq!(full.vertices.len(), 12 * 4 + 2 * 13);
        assert_eq!(full.triangle_count(), 2 * 12 * 3 + 2 * 12);
    }

    #[test]
    fn one_end_at_the_origin_along_the_axis() {
        for axis in [Axis::X, Axis::Y, Axis::Z] {
            let m = PartialCylinder::full(0.5, 2.0, 16, 2, axis)
                .build()
                .unwrap();
            let along: Vec<f32> = m
                .vertices
                .iter()
                .map(|v| Vec3::from(v.position).dot(axis.unit()))
                .collect();
            assert_eq!(along.iter().copied().fold(f32::MAX, f32::min), 0.0);
            assert!((along.iter().copied().fold(f32::MIN, f32::max) - 2.0).abs() < 1e-6);
            for v in &m.vertices {
                let p = Vec3::from(v.position);
                let off_axis = p - p.dot(axis.unit()) * axis.unit();
                assert!(off_axis.length() <= 0.5 + 1e-5);
            }
        }
    }

    #[test]
    fn side_normals_are_radial_and_outward() {
        for axis in [Axis::X, Axis::Y, Axis::Z] {
            let m = wedge(axis, true).build().unwrap();
            assert_unit_normals(&m);
            assert_wound_outward(&m);
            assert_no_degenerate(&m);
        }
    }

    #[test]
    fn angular_extent_matches_the_parameters() {
        let c = wedge(Axis::Y, false);
        let m = c.build().unwrap();
        let (e1, _, e2) = Axis::Y.frame();
        let angles: Vec<f32> = m
            .vertices
            .iter()
            .map(|v| {
                let p = Vec3::from(v.position);
                let a = p.dot(e2).atan2(p.dot(e1));
                if a < 0.0 { a + TAU } else { a }
            })
            .collect();
        let min = angles.iter().copied().fold(f32::MAX, f32::min);
        let max = angles.iter().copied().fold(f32::MIN, f32::max);
        assert!((min - c.start_angle).abs() < 1e-4, "{min}");
        assert!((max - c.end_angle).abs() < 1e-4, "{max}");
    }

    #[test]
    fn quarter_turn_about_y_starts_at_x_and_ends_at_z() {
        let c = PartialCylinder {
            start_angle: 0.0,
            end_angle: FRAC_PI_2,
            ..wedge(Axis::Y, false)
        };
        let m = c.build().unwrap();
        let first = Vec3::from(m.vertices[0].position);
        let last = Vec3::from(m.vertices[c.slices as usize].position);
        assert!(first.abs_diff_eq(Vec3::new(0.5, 0.0, 0.0), 1e-6));
        assert!(last.abs_diff_eq(Vec3::new(0.0, 0.0, 0.5), 1e-6));
    }

    #[test]
    fn full_capped_cylinder_is_watertight() {
        for axis in [Axis::X, Axis::Y, Axis::Z] {
            let m = PartialCylinder::full(0.3, 1.0, 24, 4, axis)
                .build()
                .unwrap();
            assert!(m.is_watertight());
            assert_wound_outward(&m);
        }
        assert!(
            !PartialCylinder {
                caps: false,
                ..PartialCylinder::full(0.3, 1.0, 24, 4, Axis::Y)
            }
            .build()
            .unwrap()
            .is_watertight()
        );
    }

    #[test]
    fn bad_parameters() {
        let ok = wedge(Axis::Y, true);
        assert!(PartialCylinder { radius: 0.0, ..ok }.build().is_err());
        assert!(
            PartialCylinder {
                length: f32::INFINITY,
                ..ok
            }
            .build()
            .is_err()
        );
        assert!(PartialCylinder { stacks: 0, ..ok }.build().is_err());
        assert!(matches!(
            PartialCylinder {
                end_angle: ok.start_angle,
                ..ok
            }
            .build(),
            Err(MeshError::AngleRange { .. })
        ));
        assert!(
            PartialCylinder {
                end_angle: ok.start_angle + 7.0,
                ..ok
            }
            .build()
            .is_err()
        );
    }
}
