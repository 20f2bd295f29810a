use glam::Vec3;

use crate::logic::camera::SphericalCamera;

/// A point light: position and colour (linear intensity).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct PointLight {
    pub position: Vec3,
    pub color: Vec3,
}

/// The three point lights every exercise has. The third is movable: its position is
/// its own spherical camera's eye.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Lights {
    pub fixed: [PointLight; 2],
    pub movable_color: Vec3,
    pub movable: SphericalCamera,
}

impl Lights {
    pub fn all(&self) -> [PointLight; 3] {
        [
            self.fixed[0],
            self.fixed[1],
            PointLight {
                position: self.movable.eye(),
                color: self.movable_color,
            },
        ]
    }
}

impl Default for Lights {
    fn default() -> Self {
        Self {
            fixed: [
                PointLight {
                    position: Vec3::new(-5.0, 5.0, 3.5),
                    color: Vec3::splat(0.55),
                },
                PointLight {
                    position: Vec3::new(5.5, 4.0, -3.5),
                    color: Vec3::new(0.40, 0.40, 0.45),
                },
            ],
            movable_color: Vec3::new(0.60, 0.58, 0.52),
            movable: SphericalCamera::new(0.9, 0.55, 6.5),
        }
    }
}
