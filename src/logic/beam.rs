//! Laser beams: one unit cylinder mesh (radius 1, length 1, along +y from the origin),
//! placed on a segment by a model matrix alone.

use glam::{Mat4, Quat, Vec3};

/// The model matrix that maps the unit cylinder onto the segment `a`..`b` with the
/// given radius: scale (radius, length, radius), rotate +y onto the segment's
/// direction, translate to `a`. `None` for a zero-length segment.
pub fn beam_transform(a: Vec3, b: Vec3, radius: f32) -> Option<Mat4> {
    let along = b - a;
    let length = along.length();
    if length.is_nan() || length <= 1e-6 {
        return None;
    }
    let rotation = Quat::from_rotation_arc(Vec3::Y, along / length);
    Some(Mat4::from_scale_rotation_translation(
        Vec3::new(radius, length, radius),
        rotation,
        a,
    ))
}

#[cfg(test)]
mod tests {
    use super::*;

    fn lands(a: Vec3, b: Vec3) {
        let m = beam_transform(a, b, 0.05).unwrap();
        let tol = 1e-4 * (1.0 + a.length() + b.length());
        assert!(
            m.transform_point3(Vec3::ZERO).abs_diff_eq(a, tol),
            "{a} {b}"
        );
        assert!(m.transform_point3(Vec3::Y).abs_diff_eq(b, tol), "{a} {b}");
        let rim = m.transform_point3(Vec3::X) - a;
        assert!((rim.length() - 0.05).abs() < 1e-4, "the radius is kept");
        assert!(
            rim.dot(b - a).abs() < 1e-3,
            "the rim stays perpendicular to the beam"
        );
    }

    #[test]
    fn cylinder_ends_land_on_the_points() {
        let mut state = 12345u64;
        let mut next = || {
            state ^= state << 13;
            state ^= state >> 7;
            state ^= state << 17;
            (state % 20_000) as f32 / 1000.0 - 10.0
        };
        for _ in 0..500 {
            let a = Vec3::new(next(), next(), next());
            let b = Vec3::new(next(), next(), next());
            lands(a, b);
        }
    }

    #[test]
    fn vertical_and_near_parallel_segments() {
        lands(Vec3::ZERO, Vec3::new(0.0, 3.0, 0.0));
        lands(Vec3::new(1.0, 5.0, 2.0), Vec3::new(1.0, -2.0, 2.0));
        lands(Vec3::ZERO, Vec3::new(1e-4, 4.0, 0.0));
        lands(Vec3::ZERO, Vec3::new(1e-4, -4.0, 1e-5));
    }

    #[test]
    fn zero_length_has_no_transform() {
        assert!(beam_transform(Vec3::ONE, Vec3::ONE, 0.1).is_none());
    }
}
