//! A bolt as a light source: its segments (or chords through runs of them), each
//! emitting its power evenly along its length.
//!
//! At a point p, a segment of length L and power I gives I times the mean over the
//! segment of 1 / (d^2 + r0^2), d the distance from p to the segment's point and r0 a
//! softening radius (no infinity on the channel). With h^2 = p's squared distance
//! from the segment's line plus r0^2, and a the distance along the line from the start
//! to p's foot, the integral has a closed form:
//!
//! (1 / L) x [atan((L - a) / h) + atan(a / h)] / h.
//!
//! A segment of length 0 is a point light, I / (d^2 + r0^2).

use glam::Vec3;

/// The most emitters a storm's light bake takes (its cost is voxels x emitters).
pub const MAX_EMITTERS: usize = 24;

/// A straight piece of a bolt that gives light.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Emitter {
    pub start: Vec3,
    pub end: Vec3,
    /// The power spread along it, per colour channel.
    pub intensity: Vec3,
}

impl Emitter {
    /// A point light at `at`.
    pub fn point(at: Vec3, intensity: Vec3) -> Self {
        Self {
            start: at,
            end: at,
            intensity,
        }
    }

    /// The mean of 1 / (d^2 + r0^2) over the emitter, seen from `p` (the closed form
    /// of the module's header).
    pub fn falloff(&self, p: Vec3, r0: f32) -> f32 {
        let axis = self.end - self.start;
        let length = axis.length();
        let r2 = r0 * r0;
        let from = p - self.start;
        if length < 1e-6 {
            return 1.0 / (from.length_squared() + r2);
        }
        let along = from.dot(axis) / length;
        let h = ((from.length_squared() - along * along).max(0.0) + r2).sqrt();
        (((length - along) / h).atan() + (along / h).atan()) / (h * length)
    }

    /// The emitter's point nearest `p` (where the transmittance to it is measured).
    pub fn nearest(&self, p: Vec3) -> Vec3 {
        let axis = self.end - self.start;
        let l2 = axis.length_squared();
        if l2 < 1e-12 {
            return self.start;
        }
        self.start + axis * ((p - self.start).dot(axis) / l2).clamp(0.0, 1.0)
    }
}

/// A polyline's emitters: runs of joined segments (each segment's start the last
/// one's end) cut into chords of about equal numbers of segments, `budget` in all at
/// most (at least one a run), each with `power` times its segments' total length.
/// `segments` are (start, end, power per unit length) triples.
pub fn chords(segments: &[(Vec3, Vec3, Vec3)], budget: usize) -> Vec<Emitter> {
    let mut runs: Vec<&[(Vec3, Vec3, Vec3)]> = Vec::new();
    let mut begin = 0;
    for k in 1..=segments.len() {
        if k == segments.len() || segments[k].0 != segments[k - 1].1 {
            if k > begin {
                runs.push(&segments[begin..k]);
            }
            begin = k;
        }
    }
    let total = segments.len().max(1);
    let budget = budget.max(runs.len());
    let mut emitters = Vec::new();
    for run in runs {
        let pieces = (run.len() * budget / total).clamp(1, run.len());
        let per = run.len().div_ceil(pieces);
        for chunk in run.chunks(per) {
            let power = chunk
                .iter()
                .map(|(a, b, p)| *p * a.distance(*b))
                .sum::<Vec3>();
            emitters.push(Emitter {
                start: chunk[0].0,
                end: chunk[chunk.len() - 1].1,
                intensity: power,
            });
        }
    }
    emitters
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_closed_form_is_the_mean_over_the_segment() {
        let e = Emitter {
            start: Vec3::new(-1.0, 0.0, 0.0),
            end: Vec3::new(2.0, 0.5, 0.0),
            intensity: Vec3::ONE,
        };
        for p in [Vec3::new(0.3, 0.7, 0.2), Vec3::new(3.0, -1.0, 1.0), e.start] {
            let n = 20_000;
            let mean = (0..n)
                .map(|k| {
                    let x = e.start.lerp(e.end, (k as f32 + 0.5) / n as f32);
                    1.0 / (p.distance_squared(x) + 0.01)
                })
                .sum::<f32>()
                / n as f32;
            let closed = e.falloff(p, 0.1);
            assert!((closed - mean).abs() < 1e-3 * mean, "{p}: {closed} {mean}");
        }
        let point = Emitter::point(Vec3::ZERO, Vec3::ONE);
        assert_eq!(point.falloff(Vec3::new(0.0, 2.0, 0.0), 0.0), 0.25);
        assert_eq!(e.nearest(Vec3::new(-5.0, 0.0, 0.0)), e.start);
    }

    #[test]
    fn chords_follow_runs_and_keep_the_power() {
        let p = Vec3::new(1.0, 2.0, 3.0);
        let mut segments: Vec<(Vec3, Vec3, Vec3)> = (0..10)
            .map(|k| (Vec3::X * k as f32, Vec3::X * (k + 1) as f32, p))
            .collect();
        // A branch off the run: a new chord starts.
        segments.push((Vec3::Y, Vec3::new(0.0, 2.0, 0.0), p));
        let emitters = chords(&segments, 4);
        assert!(emitters.len() <= 5 && emitters.len() >= 2, "{emitters:?}");
        let power: Vec3 = emitters.iter().map(|e| e.intensity).sum();
        assert!(power.abs_diff_eq(p * 11.0, 1e-4), "{power}");
        assert_eq!(emitters[0].start, Vec3::ZERO);
        assert_eq!(emitters.last().unwrap().start, Vec3::Y);
        assert!(chords(&[], 4).is_empty());
    }
}
