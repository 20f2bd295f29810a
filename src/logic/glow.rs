//! ex2's glow that climbs the towers: level 0 is the bottom ring of tori, level 6 the
//! top ring, level 7 the spheres. Level k glows over [k, k + 1) x `level_seconds`,
//! its intensity rising from 0 to 1 and back to 0; then the next level; the cycle of
//! eight levels repeats.

use std::f64::consts::PI;

pub const LEVELS: u32 = 8;

#[derive(Clone, Copy, Debug, PartialEq)]
pub struct GlowSchedule {
    pub level_seconds: f64,
}

impl Default for GlowSchedule {
    fn default() -> Self {
        Self { level_seconds: 1.0 }
    }
}

impl GlowSchedule {
    pub fn period(&self) -> f64 {
        self.level_seconds * f64::from(LEVELS)
    }

    /// The level glowing at simulated time `t` (seconds, 0 or more).
    pub fn level_at(&self, t: f64) -> u32 {
        ((t.max(0.0) / self.level_seconds).floor() as u64 % u64::from(LEVELS)) as u32
    }

    /// How far through its glow the current level is, 0 to 1.
    fn phase(&self, t: f64) -> f64 {
        (t.max(0.0) / self.level_seconds).fract()
    }

    /// Glow intensity of `level` at `t`: 0 unless it is the glowing level; then
    /// sin(pi x phase), 0 at the level's boundaries and 1 half-way.
    pub fn intensity(&self, level: u32, t: f64) -> f32 {
        if level != self.level_at(t) {
            return 0.0;
        }
        (PI * self.phase(t)).sin().max(0.0) as f32
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn levels_follow_time_and_repeat() {
        let s = GlowSchedule::default();
        assert_eq!(s.level_at(0.0), 0);
        assert_eq!(s.level_at(0.99), 0);
        assert_eq!(s.level_at(1.0), 1);
        assert_eq!(s.level_at(7.5), 7);
        assert_eq!(s.level_at(8.0), 0);
        assert_eq!(s.period(), 8.0);
        let slow = GlowSchedule { level_seconds: 2.5 };
        assert_eq!(slow.level_at(5.1), 2);
        assert_eq!(slow.period(), 20.0);
    }

    #[test]
    fn intensity_is_zero_at_boundaries_and_one_at_mid_level() {
        let s = GlowSchedule::default();
        for k in 0..LEVELS {
            let start = f64::from(k);
            assert!(s.intensity(k, start) < 1e-6);
            assert!((s.intensity(k, start + 0.5) - 1.0).abs() < 1e-6);
            assert!(s.intensity(k, start + 0.999_999) < 1e-4);
            assert_eq!(
                s.intensity((k + 1) % LEVELS, start + 0.5),
                0.0,
                "only one level glows"
            );
        }
        assert!(
            (s.intensity(3, 3.5 + 8.0 * 5.0) - 1.0).abs() < 1e-6,
            "periodic"
        );
        assert!(s.intensity(0, 0.25) > 0.0 && s.intensity(0, 0.25) < 1.0);
    }
}
