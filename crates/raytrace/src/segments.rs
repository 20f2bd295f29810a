use glam::Vec3;

use crate::formulas::reach;

/// A bolt segment as the renderer sees it: its ends, its radius w and its reach.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct TraceSegment {
    pub a: Vec3,
    pub b: Vec3,
    pub w: f32,
    pub reach: f32,
}

impl TraceSegment {
    pub fn new(a: Vec3, b: Vec3, w: f32) -> Self {
        Self {
            a,
            b,
            w,
            reach: reach(w),
        }
    }

    pub fn length(&self) -> f32 {
        (self.b - self.a).length()
    }
}

/// The segments of `bolts`, with ends raised to `floor` when given (no segment goes
/// below the ground plane).
pub fn segments_of<'a>(
    bolts: impl IntoIterator<Item = &'a lightning::Bolt>,
    floor: Option<f32>,
) -> Vec<TraceSegment> {
    let lift = |p: Vec3| match floor {
        Some(y) => Vec3::new(p.x, p.y.max(y), p.z),
        None => p,
    };
    bolts
        .into_iter()
        .flat_map(|bolt| &bolt.segments)
        .map(|s| TraceSegment::new(lift(s.start), lift(s.end), s.radius))
        .collect()
}

/// How far from the eye, along each axis, segments are kept: `clip_around` cuts the
/// parts past it. Their glow and light there are far below a pixel's step, and f32
/// keeps about a thousandth of a unit at this distance, a twentieth of the default
/// channel radius; the distance to a segment running to 1e5 or 1e6 lost the channel
/// entirely (and the GPU and the CPU lost it differently).
pub const CLIP_REACH: f32 = 1.0e4;

/// The segments cut to the box of half-side `CLIP_REACH` about `eye` (computed in
/// f64; a segment wholly outside is dropped). Segments inside are kept as they are.
pub fn clip_around(segments: Vec<TraceSegment>, eye: Vec3) -> Vec<TraceSegment> {
    let lo = eye.as_dvec3() - glam::DVec3::splat(f64::from(CLIP_REACH));
    let hi = eye.as_dvec3() + glam::DVec3::splat(f64::from(CLIP_REACH));
    segments
        .into_iter()
        .filter_map(|s| {
            let (a, b) = (s.a.as_dvec3(), s.b.as_dvec3());
            if a.cmpge(lo).all() && a.cmple(hi).all() && b.cmpge(lo).all() && b.cmple(hi).all() {
                return Some(s);
            }
            // Liang-Barsky: the part of a + t (b - a), t in [0, 1], inside the box.
            let d = b - a;
            let (mut t0, mut t1) = (0.0f64, 1.0f64);
            for axis in 0..3 {
                if d[axis] == 0.0 {
                    if a[axis] < lo[axis] || a[axis] > hi[axis] {
                        return None;
                    }
                    continue;
                }
                let (near, far) = {
                    let u = (lo[axis] - a[axis]) / d[axis];
                    let v = (hi[axis] - a[axis]) / d[axis];
                    (u.min(v), u.max(v))
                };
                t0 = t0.max(near);
                t1 = t1.min(far);
            }
            (t0 < t1).then(|| {
                let at = |t: f64| (a + d * t).as_vec3();
                TraceSegment::new(at(t0), at(t1), s.w)
            })
        })
        .collect()
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn long_segments_are_cut_to_the_box_about_the_eye() {
        let eye = Vec3::new(0.0, 0.5, 7.0);
        let inside = TraceSegment::new(Vec3::ZERO, Vec3::Y, 0.02);
        let long = TraceSegment::new(Vec3::new(-1e10, 0.0, 0.0), Vec3::new(1e10, 0.0, 0.0), 0.02);
        let outside = TraceSegment::new(Vec3::splat(2e4), Vec3::splat(3e4), 0.02);
        let clipped = clip_around(vec![inside, long, outside], eye);
        assert_eq!(clipped.len(), 2, "the segment wholly outside is dropped");
        assert_eq!(clipped[0], inside, "a segment inside is kept as it is");
        let cut = clipped[1];
        assert_eq!(cut.a, Vec3::new(-CLIP_REACH, 0.0, 0.0));
        assert_eq!(cut.b, Vec3::new(CLIP_REACH, 0.0, 0.0));
        assert_eq!(cut.w, 0.02);
    }
}
