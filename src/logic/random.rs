//! Random choices that are a function of (seed, simulated time), so a frame at time
//! t is the same whatever the frame rate.

/// SplitMix64: small, fast and the same on every platform.
#[derive(Clone, Debug)]
pub struct SplitMix64(u64);

impl SplitMix64 {
    pub fn new(seed: u64) -> Self {
        Self(seed)
    }

    /// A generator for one moment of one run.
    pub fn at_time(seed: u64, time: f64) -> Self {
        let mut mixer = Self(seed ^ 0x9E37_79B9_7F4A_7C15);
        let salt = mixer.next_u64();
        Self(salt ^ time.to_bits())
    }

    pub fn next_u64(&mut self) -> u64 {
        self.0 = self.0.wrapping_add(0x9E37_79B9_7F4A_7C15);
        let mut z = self.0;
        z = (z ^ (z >> 30)).wrapping_mul(0xBF58_476D_1CE4_E5B9);
        z = (z ^ (z >> 27)).wrapping_mul(0x94D0_49BB_1331_11EB);
        z ^ (z >> 31)
    }

    /// Uniform in `0..n` (n > 0).
    pub fn below(&mut self, n: usize) -> usize {
        ((u128::from(self.next_u64()) * n as u128) >> 64) as usize
    }

    /// Uniform in [lo, hi).
    pub fn between(&mut self, lo: f32, hi: f32) -> f32 {
        let unit = (self.next_u64() >> 40) as f32 / (1u64 << 24) as f32;
        lo + (hi - lo) * unit
    }

    /// Two distinct indices in `0..n` (n >= 2), in random order.
    pub fn distinct_pair(&mut self, n: usize) -> (usize, usize) {
        let a = self.below(n);
        let b = (a + 1 + self.below(n - 1)) % n;
        (a, b)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn pairs_are_distinct_and_cover_every_choice() {
        let mut rng = SplitMix64::new(7);
        let mut seen = std::collections::HashSet::new();
        for _ in 0..1000 {
            let (a, b) = rng.distinct_pair(4);
            assert!(a != b && a < 4 && b < 4);
            seen.insert((a, b));
        }
        assert_eq!(seen.len(), 12);
    }

    #[test]
    fn the_same_seed_and_time_give_the_same_choice() {
        let pick = |seed, t| SplitMix64::at_time(seed, t).distinct_pair(4);
        assert_eq!(pick(1, 7.5), pick(1, 7.5));
        let differs = (0..50)
            .any(|i| pick(1, 7.0 + f64::from(i) / 50.0) != pick(2, 7.0 + f64::from(i) / 50.0));
        assert!(differs);
    }
}
