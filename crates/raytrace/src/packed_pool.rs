//! The light pool in one 32-bit word a point: x and y in 11 bits and z in 10, steps
//! across the pool's bounding box. The compute shader reads a pixel's pool points one
//! lane at a time, a load for each word, so one word beats three floats
//! (docs/PERFORMANCE.md has the figures). The CPU renders from the
//! same unpacked points, so its image matches.

use glam::{UVec3, Vec3};

/// Bits of x, y and z in a packed point.
const BITS: UVec3 = UVec3::new(11, 11, 10);

/// Points packed into words, and how to unpack them: `origin + step * (x, y, z)`.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct PackedPool {
    pub origin: Vec3,
    pub step: Vec3,
    pub words: Vec<u32>,
}

impl PackedPool {
    /// `points` to the nearest step of their bounding box (none for no points).
    pub fn pack(points: &[Vec3]) -> Self {
        let Some(&first) = points.first() else {
            return Self::default();
        };
        let (lo, hi) = points
            .iter()
            .fold((first, first), |(lo, hi), &p| (lo.min(p), hi.max(p)));
        let top = (UVec3::ONE << BITS) - UVec3::ONE;
        let step = (hi - lo) / top.as_vec3();
        let words = points
            .iter()
            .map(|&p| {
                let at = ((p - lo) / step.max(Vec3::splat(f32::MIN_POSITIVE)))
                    .round()
                    .as_uvec3()
                    .min(top);
                at.x | (at.y << BITS.x) | (at.z << (BITS.x + BITS.y))
            })
            .collect();
        Self {
            origin: lo,
            step,
            words,
        }
    }

    /// Point `i` (what the shader's `pool_point` computes).
    pub fn point(&self, i: usize) -> Vec3 {
        let w = self.words[i];
        let at = UVec3::new(
            w & ((1 << BITS.x) - 1),
            (w >> BITS.x) & ((1 << BITS.y) - 1),
            w >> (BITS.x + BITS.y),
        );
        self.origin + self.step * at.as_vec3()
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn points_come_back_within_half_a_step() {
        let points: Vec<Vec3> = (0..500)
            .map(|i| {
                let t = i as f32 * 0.37;
                Vec3::new(t.sin() * 3.0, i as f32 * 0.02 - 1.0, (t * 1.3).cos() + 5.0)
            })
            .collect();
        let pool = PackedPool::pack(&points);
        for (i, &p) in points.iter().enumerate() {
            let error = (pool.point(i) - p).abs();
            assert!(
                error.cmple(pool.step * 0.5 + Vec3::splat(1e-5)).all(),
                "{i}: {p} came back as {}",
                pool.point(i)
            );
        }
    }

    #[test]
    fn a_flat_or_empty_pool_packs() {
        let flat = PackedPool::pack(&[Vec3::ONE, Vec3::new(1.0, 2.0, 1.0)]);
        assert_eq!(flat.point(0), Vec3::ONE);
        assert_eq!(flat.point(1), Vec3::new(1.0, 2.0, 1.0));
        assert!(PackedPool::pack(&[]).words.is_empty());
    }
}
