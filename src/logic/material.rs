use glam::Vec3;

/// A Blinn-Phong material in linear colour. `ambient`, `diffuse` and `specular` are
/// reflectances (multiplied by each light's colour); `emission` is added as is.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Material {
    pub ambient: Vec3,
    pub diffuse: Vec3,
    pub specular: Vec3,
    pub shininess: f32,
    pub emission: Vec3,
}

impl Material {
    pub const fn new(ambient: Vec3, diffuse: Vec3, specular: Vec3, shininess: f32) -> Self {
        Self {
            ambient,
            diffuse,
            specular,
            shininess,
            emission: Vec3::ZERO,
        }
    }

    /// Only emission: unlit objects such as light markers.
    pub const fn emissive(color: Vec3) -> Self {
        Self {
            ambient: Vec3::ZERO,
            diffuse: Vec3::ZERO,
            specular: Vec3::ZERO,
            shininess: 1.0,
            emission: color,
        }
    }
}

/// The exercises' materials; none of these colours is predefined anywhere, so these are
/// frankenlab's own values.
pub mod palette {
    use super::*;

    pub const DULL_GREEN: Material = Material::new(
        Vec3::new(0.010, 0.030, 0.010),
        Vec3::new(0.080, 0.260, 0.060),
        Vec3::new(0.020, 0.030, 0.020),
        8.0,
    );
    pub const DULL_BLUE: Material = Material::new(
        Vec3::new(0.010, 0.015, 0.050),
        Vec3::new(0.060, 0.100, 0.420),
        Vec3::new(0.150, 0.150, 0.200),
        24.0,
    );
    pub const DULL_DARK_GREY: Material = Material::new(
        Vec3::new(0.020, 0.020, 0.020),
        Vec3::new(0.110, 0.110, 0.110),
        Vec3::new(0.250, 0.250, 0.250),
        32.0,
    );

    /// Pewter, lighter than the towers' spheres.
    pub const PEWTER: Material = Material::new(
        Vec3::new(0.040, 0.040, 0.045),
        Vec3::new(0.300, 0.320, 0.360),
        Vec3::new(0.330, 0.330, 0.520),
        10.0,
    );
    pub const BLUE_PLASTIC: Material = Material::new(
        Vec3::new(0.005, 0.005, 0.030),
        Vec3::new(0.020, 0.040, 0.300),
        Vec3::new(0.500, 0.500, 0.500),
        32.0,
    );
}
