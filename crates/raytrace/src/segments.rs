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
