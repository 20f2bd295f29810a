//! Rotations and random directions with libm's trigonometry, so a bolt is the same
//! bit for bit wherever it is generated. Sine and cosine of one angle come from one
//! `sincosf`, which gives libm's `sinf` and `cosf` bit for bit with one reduction.

use glam::Vec3;
use rand::RngExt;

use crate::Rng;

/// `v` rotated by `angle` radians about the unit `axis` (Rodrigues' formula).
pub fn rotate(v: Vec3, axis: Vec3, angle: f32) -> Vec3 {
    let (sin, cos) = libm::sincosf(angle);
    v * cos + axis.cross(v) * sin + axis * axis.dot(v) * (1.0 - cos)
}

/// A direction uniform on the unit sphere.
pub fn random_unit(rng: &mut Rng) -> Vec3 {
    let z: f32 = rng.random_range(-1.0..=1.0);
    let phi: f32 = rng.random_range(0.0..std::f32::consts::TAU);
    let r = libm::sqrtf((1.0 - z * z).max(0.0));
    let (sin, cos) = libm::sincosf(phi);
    Vec3::new(r * cos, r * sin, z)
}

/// Some unit vector perpendicular to the unit `v`.
pub fn perpendicular(v: Vec3) -> Vec3 {
    let other = if v.x.abs() < 0.9 { Vec3::X } else { Vec3::Y };
    v.cross(other).normalize()
}

/// The angle between two non-zero vectors, in radians.
pub fn angle_between(a: Vec3, b: Vec3) -> f32 {
    let c = a.dot(b) / (a.length() * b.length());
    libm::acosf(c.clamp(-1.0, 1.0))
}

/// A standard normal sample (Box-Muller).
pub fn standard_normal(rng: &mut Rng) -> f32 {
    let u1: f32 = 1.0 - rng.random::<f32>();
    let u2: f32 = rng.random();
    libm::sqrtf(-2.0 * libm::logf(u1)) * libm::cosf(std::f32::consts::TAU * u2)
}

#[cfg(test)]
mod tests {
    use super::*;
    use rand::SeedableRng;

    #[test]
    fn rotation_keeps_length_and_turns_by_the_angle() {
        let v = Vec3::new(1.0, 2.0, 3.0);
        let axis = perpendicular(v.normalize());
        let r = rotate(v, axis, 0.5);
        assert!((r.length() - v.length()).abs() < 1e-5);
        assert!((angle_between(v, r) - 0.5).abs() < 1e-5);
    }

    #[test]
    fn random_units_are_unit_and_spread() {
        let mut rng = Rng::seed_from_u64(3);
        let mean: Vec3 = (0..4000)
            .map(|_| random_unit(&mut rng))
            .inspect(|u| assert!((u.length() - 1.0).abs() < 1e-5))
            .sum::<Vec3>()
            / 4000.0;
        assert!(mean.length() < 0.05);
    }

    #[test]
    fn normal_samples_have_mean_zero_and_unit_spread() {
        let mut rng = Rng::seed_from_u64(9);
        let xs: Vec<f32> = (0..20000).map(|_| standard_normal(&mut rng)).collect();
        let mean = xs.iter().sum::<f32>() / xs.len() as f32;
        let var = xs.iter().map(|x| (x - mean).powi(2)).sum::<f32>() / xs.len() as f32;
        assert!(
            mean.abs() < 0.03 && (var - 1.0).abs() < 0.05,
            "{mean} {var}"
        );
    }
}
