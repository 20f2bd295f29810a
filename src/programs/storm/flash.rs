//! A strike in time, seeded (`--animate`): the stepped leader grows the bolts from
//! their starts to their ends over `LEADER` seconds, dimly; then two to four return
//! strokes, each a flash that is at its peak at once and fades over a few tens of
//! milliseconds, the first the brightest, 40 to 120 ms apart (return strokes are tens
//! of milliseconds apart, a flash about half a second in all); between them the
//! channel keeps a faint glow. In a window the flash comes again every `PERIOD`. The
//! render mode scales its bolts' light by the moment's brightness without marching
//! the clouds again; the leader's glow grows there, but its light reaches the clouds
//! only with the first stroke (`World::set_flash`).

use crate::logic::random::SplitMix64;

/// The flash's length, seconds: the leader and every stroke.
pub const DURATION: f32 = 0.6;
/// A window's flashes come this many seconds apart.
pub const PERIOD: f32 = 2.0;
/// The leader's time to reach the bolts' ends.
pub const LEADER: f32 = 0.12;
const LEADER_BRIGHTNESS: f32 = 0.12;
/// A stroke's light falls by e in this many seconds.
const STROKE_DECAY: f32 = 0.025;
/// The channel's glow between strokes.
const AFTERGLOW: f32 = 0.04;

/// The bolts at one moment of a flash.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct FlashState {
    /// How much of the bolts has grown, 0 to 1 (of the longest path in them).
    pub grown: f32,
    /// Their light, 0 to 1 of the first stroke's.
    pub brightness: f32,
}

/// One flash: its strokes' times and peaks.
#[derive(Clone, Debug, PartialEq)]
pub struct Flash {
    strokes: Vec<(f32, f32)>,
}

impl Flash {
    /// The flash of `seed`.
    pub fn new(seed: u64) -> Self {
        let mut rng = SplitMix64::new(seed ^ 0x5f1a_5b01_7e2c_44d3);
        let count = 2 + rng.below(3);
        let mut strokes = vec![(LEADER, 1.0)];
        let mut t = LEADER;
        for _ in 1..count {
            t += rng.between(0.04, 0.12);
            strokes.push((t, rng.between(0.4, 0.85)));
        }
        Self { strokes }
    }

    /// The strokes' times (seconds from the start) and peaks.
    pub fn strokes(&self) -> &[(f32, f32)] {
        &self.strokes
    }

    /// The bolts at `t` seconds from the flash's start: dark once it is over.
    pub fn at(&self, t: f32) -> FlashState {
        if t < LEADER {
            return FlashState {
                grown: (t / LEADER).max(0.0),
                brightness: LEADER_BRIGHTNESS,
            };
        }
        if t > DURATION {
            return FlashState {
                grown: 1.0,
                brightness: 0.0,
            };
        }
        let stroke = self
            .strokes
            .iter()
            .filter(|(start, _)| t >= *start)
            .map(|(start, peak)| peak * (-(t - start) / STROKE_DECAY).exp())
            .fold(0.0f32, f32::max);
        FlashState {
            grown: 1.0,
            brightness: stroke.max(AFTERGLOW),
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn two_to_four_strokes_after_the_leader_within_the_flash() {
        for seed in 0..50 {
            let flash = Flash::new(seed);
            let n = flash.strokes().len();
            assert!((2..=4).contains(&n), "{seed}: {n}");
            assert_eq!(
                flash.strokes()[0],
                (LEADER, 1.0),
                "the first is the brightest"
            );
            assert!(flash.strokes().iter().all(|&(t, _)| t < DURATION - 0.05));
            assert_eq!(flash, Flash::new(seed), "seeded");
        }
        assert_ne!(Flash::new(1), Flash::new(2));
    }

    #[test]
    fn the_leader_grows_then_each_stroke_flashes_and_fades() {
        let flash = Flash::new(7);
        assert_eq!(flash.at(0.0).grown, 0.0);
        assert!((flash.at(LEADER / 2.0).grown - 0.5).abs() < 1e-6);
        assert!(flash.at(LEADER / 2.0).brightness < 0.2, "a dim leader");
        // Sampled at 1 ms, the brightness rises once a stroke.
        let samples: Vec<f32> = (0..600)
            .map(|k| flash.at(k as f32 * 0.001).brightness)
            .collect();
        let rises = samples.windows(2).filter(|w| w[1] > w[0] + 0.1).count();
        assert_eq!(rises, flash.strokes().len(), "{:?}", flash.strokes());
        assert_eq!(flash.at(DURATION + 0.1).brightness, 0.0, "over");
    }
}
