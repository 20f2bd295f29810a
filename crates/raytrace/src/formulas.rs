//! The paper's channel and glow terms, and the distance between a ray and a segment.

use glam::Vec3;

/// Below this a segment's channel or glow is not added: a quarter of one 8-bit step.
pub const CUTOFF: f32 = 1.0 / 1020.0;
/// The glow's peak (the paper's g x l).
pub const GLOW_PEAK: f32 = 0.08;
/// The narrowest glow half-width.
pub const MIN_GLOW_WIDTH: f32 = 0.08;

/// W = max(3w, 0.08).
pub fn glow_width(w: f32) -> f32 {
    (3.0 * w).max(MIN_GLOW_WIDTH)
}

/// exp(-(d/w)^6).
pub fn channel(d: f32, w: f32) -> f32 {
    let x = d / w;
    let x2 = x * x;
    (-(x2 * x2 * x2)).exp()
}

/// 0.08 exp(-(d/W)^2).
pub fn glow(d: f32, big_w: f32) -> f32 {
    let x = d / big_w;
    GLOW_PEAK * (-(x * x)).exp()
}

/// The distance past which a segment of radius `w` adds less than `CUTOFF` to both
/// terms: w (ln 1/CUTOFF)^(1/6) for the channel, W sqrt(ln(g / CUTOFF)) for the glow.
pub fn reach(w: f32) -> f32 {
    let channel = w * (1.0 / CUTOFF).ln().powf(1.0 / 6.0);
    let glow = glow_width(w) * (GLOW_PEAK / CUTOFF).ln().sqrt();
    channel.max(glow)
}

/// The shortest distance between the ray `origin + t dir` (t >= 0, `dir` of unit
/// length) and the segment from `a` to `b`, and the ray's t there. A zero-length
/// segment is a point.
pub fn ray_segment(origin: Vec3, dir: Vec3, a: Vec3, b: Vec3) -> (f32, f32) {
    let e = b - a;
    let w0 = origin - a;
    let de = dir.dot(e);
    let ee = e.dot(e);
    let dw = dir.dot(w0);
    let ew = e.dot(w0);
    let (s, t) = if ee <= 1e-20 {
        (0.0, (-dw).max(0.0))
    } else {
        let den = ee - de * de;
        let mut t = if den > 1e-12 * ee {
            ((de * ew - ee * dw) / den).max(0.0)
        } else {
            0.0
        };
        let mut s = (t * de + ew) / ee;
        if s < 0.0 {
            s = 0.0;
            t = (-dw).max(0.0);
        } else if s > 1.0 {
            s = 1.0;
            t = (de - dw).max(0.0);
        }
        (s, t)
    };
    let closest_ray = origin + dir * t;
    let closest_segment = a + e * s;
    ((closest_ray - closest_segment).length(), t)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn distances_to_segments() {
        let o = Vec3::ZERO;
        let d = Vec3::Z;
        // Crossing the ray at z = 5, one unit to the side.
        let (dist, t) = ray_segment(o, d, Vec3::new(1.0, -1.0, 5.0), Vec3::new(1.0, 1.0, 5.0));
        assert!((dist - 1.0).abs() < 1e-6 && (t - 5.0).abs() < 1e-6);
        // Behind the camera: the closest ray point is the eye.
        let (dist, t) = ray_segment(o, d, Vec3::new(0.0, 1.0, -3.0), Vec3::new(0.0, -1.0, -3.0));
        assert!((dist - 3.0).abs() < 1e-6 && t == 0.0);
        // A point.
        let p = Vec3::new(0.0, 2.0, 4.0);
        let (dist, t) = ray_segment(o, d, p, p);
        assert!((dist - 2.0).abs() < 1e-6 && (t - 4.0).abs() < 1e-6);
        // Parallel to the ray.
        let (dist, _) = ray_segment(o, d, Vec3::new(0.5, 0.0, 1.0), Vec3::new(0.5, 0.0, 9.0));
        assert!((dist - 0.5).abs() < 1e-6);
        // Past the segment's end.
        let (dist, _) = ray_segment(o, d, Vec3::new(3.0, 0.0, 2.0), Vec3::new(5.0, 0.0, 2.0));
        assert!((dist - 3.0).abs() < 1e-6);
    }

    #[test]
    fn both_terms_are_under_the_cutoff_past_the_reach() {
        for w in [0.001, 0.01, 0.05, 0.3] {
            let r = reach(w);
            assert!(channel(r, w) <= CUTOFF * 1.001, "channel at w {w}");
            assert!(glow(r, glow_width(w)) <= CUTOFF * 1.001, "glow at w {w}");
            assert!(glow(0.9 * r, glow_width(w)) > CUTOFF);
        }
        assert!((channel(0.0, 0.1) - 1.0).abs() < 1e-6);
        assert!((glow(0.0, 0.3) - GLOW_PEAK).abs() < 1e-6);
    }
}
