//! The bolt as a light: points drawn along it in proportion to segment length, from
//! a hash that the compute shader computes the same way, bit for bit.

use glam::Vec3;

use crate::kd_order::kd_order;
use crate::packed_pool::PackedPool;
use crate::segments::TraceSegment;

/// PCG's output hash of `v` (the shader's `hash`).
pub fn hash(v: u32) -> u32 {
    let state = v.wrapping_mul(747_796_405).wrapping_add(2_891_336_453);
    let word = ((state >> ((state >> 28) + 4)) ^ state).wrapping_mul(277_803_737);
    (word >> 22) ^ word
}

/// A float in [0, 1) from the top 24 bits of `h`.
pub fn unit_float(h: u32) -> f32 {
    (h >> 8) as f32 * (1.0 / 16_777_216.0)
}

/// Points drawn along the bolt, stratified in proportion to length, and put in k-d
/// order (crate::kd_order); each pixel picks its light samples among them from a hash
/// of (seed, pixel).
pub const POOL: usize = 1024;

/// 2^32 over the golden ratio: the step of a pixel's Weyl sequence of places.
const GOLDEN: u32 = 2_654_435_769;

/// The cumulative lengths of the segments and the pool of points drawn from them.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct LightSampler {
    /// `cdf[i]` is the length of segments `0..=i` divided by the total.
    pub cdf: Vec<f32>,
    pub total_length: f32,
    /// `POOL` points on the bolt (none for a bolt of no length) in k-d order, a word
    /// each as the shader reads them: each within half a packing step of the bolt.
    pub pool: PackedPool,
}

impl LightSampler {
    /// The sampler of `segments`, its pool drawn with `seed`.
    pub fn new(segments: &[TraceSegment], seed: u32) -> Self {
        let mut running = 0.0f32;
        let mut sums: Vec<f32> = segments
            .iter()
            .map(|s| {
                running += s.length();
                running
            })
            .collect();
        let total_length = running;
        if total_length > 0.0 {
            for c in &mut sums {
                *c /= total_length;
            }
        }
        let mut sampler = Self {
            cdf: sums,
            total_length,
            pool: PackedPool::default(),
        };
        if total_length > 0.0 {
            let mut drawn: Vec<Vec3> = (0..POOL as u32)
                .map(|j| {
                    let h = hash(seed ^ hash(j ^ 0x51ED_270B));
                    let u = (j as f32 + unit_float(h)) / POOL as f32;
                    let s = &segments[sampler.pick(u)];
                    s.a + (s.b - s.a) * unit_float(hash(h))
                })
                .collect();
            kd_order(&mut drawn);
            sampler.pool = PackedPool::pack(&drawn);
        }
        sampler
    }

    /// The first segment whose cumulative share exceeds `u` (a binary search the
    /// shader repeats exactly).
    pub fn pick(&self, u: f32) -> usize {
        let (mut lo, mut hi) = (0usize, self.cdf.len());
        while lo < hi {
            let mid = (lo + hi) / 2;
            if self.cdf[mid] <= u {
                lo = mid + 1;
            } else {
                hi = mid;
            }
        }
        lo.min(self.cdf.len().saturating_sub(1))
    }

    /// The pool index of sample `k` of `samples` for the pixel in `slot` of `quad`
    /// (crate::quad), for `seed`, stratified: the pool is in k-d order, so that its
    /// runs are compact cells of space (crate::kd_order), and sample k takes a place
    /// in the k-th of `samples` equal runs of it, at the fraction h + (4k + slot) x
    /// 2^32 / golden ratio of the run, for the hash h of (seed, quad): a Weyl
    /// sequence, whose places spread evenly, so that the four pixels of a quad put
    /// their samples of a run at four well-spread places, and each alone still has
    /// samples anywhere in every run. Against picks from the whole pool this more than
    /// halves the noise's variance at 16 samples (docs/RAYTRACE.md); 1024 samples (the most;
    /// `k < samples`) take each point once. The shader computes the same index bit for
    /// bit from the host's `1 / samples`: a product and a truncation are exact in
    /// Vulkan, a division need not be.
    pub fn index(seed: u32, quad: u32, slot: u32, k: u32, samples: u32) -> usize {
        let base = hash(seed ^ hash(quad));
        let step = (4 * k + slot).wrapping_mul(GOLDEN);
        let place = k * POOL as u32 + (base.wrapping_add(step) >> 22);
        ((place as f32 * (1.0 / samples as f32)) as usize).min(POOL - 1)
    }

    /// Sample `k` of `samples` for the pixel in `slot` of `quad`: a point on the bolt.
    pub fn sample(&self, seed: u32, quad: u32, slot: u32, k: u32, samples: u32) -> Vec3 {
        self.pool.point(Self::index(seed, quad, slot, k, samples))
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn picks_follow_length() {
        let segments = [
            TraceSegment::new(Vec3::ZERO, Vec3::X, 0.01),
            TraceSegment::new(Vec3::X, Vec3::X * 4.0, 0.01),
        ];
        let sampler = LightSampler::new(&segments, 0);
        assert_eq!(sampler.total_length, 4.0);
        assert_eq!(sampler.pick(0.1), 0);
        assert_eq!(sampler.pick(0.3), 1);
        assert_eq!(sampler.pick(0.999), 1);
        let long = (0..4000)
            .filter(|&i| sampler.pick(unit_float(hash(i))) == 1)
            .count();
        assert!((2800..3200).contains(&long), "{long}");
        let beyond = (0..POOL).filter(|&i| sampler.pool.point(i).x > 1.0).count();
        assert!(
            (700..840).contains(&beyond),
            "the pool follows length: {beyond}"
        );
    }

    #[test]
    fn samples_are_stratified_along_the_pool() {
        for samples in [1u32, 3, 4, 16, 1000, 1024] {
            for (quad, slot) in [(0, 0), (7, 3), (123_456, 1)] {
                for k in 0..samples {
                    let i = LightSampler::index(5, quad, slot, k, samples);
                    let run = k as usize * POOL / samples as usize;
                    let next = ((k as usize + 1) * POOL).div_ceil(samples as usize);
                    assert!(
                        (run.saturating_sub(1)..next).contains(&i),
                        "{samples} samples, sample {k}: {i} outside {run}..{next}"
                    );
                }
            }
        }
        let all: Vec<usize> = (0..POOL as u32)
            .map(|k| LightSampler::index(0, 9, 2, k, POOL as u32))
            .collect();
        assert_eq!(all, (0..POOL).collect::<Vec<_>>());
    }

    #[test]
    fn the_hash_is_pcg() {
        assert_eq!(hash(0), 129_708_002);
        assert!(unit_float(u32::MAX) < 1.0);
    }
}
