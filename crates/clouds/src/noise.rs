//! Seeded 3-D detail noise for eroding cloud edges: Perlin-Worley, as Schneider's
//! Nubis builds it (gradient noise remapped by the inverse of cellular noise, so that
//! its billows are round), and Worley's cellular noise, each summed over octaves.
//! Pure functions of the point and the seed, periodic over a number of cells of the
//! lowest octave, with values in [0, 1]. The erosion's tiles (`volume::erosion`) are
//! made from them.

use glam::{IVec3, UVec3, Vec3};

/// Octaves summed, each of twice the frequency and half the weight.
const OCTAVES: u32 = 3;

/// A seeded Perlin-Worley noise.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct DetailNoise {
    seed: u64,
    period: i32,
}

/// Salts that keep the gradients and the feature points apart.
const GRADIENTS: u64 = 0x4752_4144;
const FEATURES: u64 = 0x4645_4154;

/// A 64-bit mix of a lattice point (wrapped to the octave's period), an octave, a salt
/// and the seed (SplitMix64's finaliser).
fn hash(c: IVec3, octave: u32, salt: u64, (seed, period): (u64, i32)) -> u64 {
    let wrap = |v: i32, period: i32| v.rem_euclid(period) as u64;
    let period = period << octave;
    let mut z = seed
        ^ wrap(c.x, period).wrapping_mul(0x9E37_79B9_7F4A_7C15)
        ^ wrap(c.y, period).wrapping_mul(0xC2B2_AE3D_27D4_EB4F)
        ^ wrap(c.z, period).wrapping_mul(0x1656_67B1_9E37_79F9)
        ^ u64::from(octave).wrapping_mul(0x27D4_EB2F_1656_67C5)
        ^ salt.wrapping_mul(0x85EB_CA77_C2B2_AE63);
    z = (z ^ (z >> 30)).wrapping_mul(0xBF58_476D_1CE4_E5B9);
    z = (z ^ (z >> 27)).wrapping_mul(0x94D0_49BB_1331_11EB);
    z ^ (z >> 31)
}

/// Three numbers in [0, 1) from a hash.
fn unit3(h: u64) -> Vec3 {
    let part = |shift: u32| ((h >> shift) & 0x1F_FFFF) as f32 / (1u64 << 21) as f32;
    Vec3::new(part(0), part(21), part(42))
}

/// Quintic fade (Perlin's improved noise).
fn fade(t: Vec3) -> Vec3 {
    t * t * t * (t * (t * 6.0 - 15.0) + 10.0)
}

impl DetailNoise {
    /// The noise of `seed`, periodic over `period` cells of its lowest octave.
    pub fn new(seed: u64, period: i32) -> Self {
        Self {
            seed,
            period: period.max(1),
        }
    }

    fn key(&self) -> (u64, i32) {
        (self.seed, self.period)
    }

    /// Gradient noise at `p` (in cells) for `octave`, in about [-1, 1].
    fn perlin(&self, p: Vec3, octave: u32) -> f32 {
        let cell = p.floor();
        let f = p - cell;
        let c = cell.as_ivec3();
        let w = fade(f);
        let corner = |dx: u32, dy: u32, dz: u32| {
            let o = UVec3::new(dx, dy, dz).as_ivec3();
            let g = unit3(hash(c + o, octave, GRADIENTS, self.key())) * 2.0 - 1.0;
            g.dot(f - o.as_vec3())
        };
        trilinear(corner, w) * 1.6
    }

    /// Cellular (Worley) noise at `p` for `octave`: the distance to the nearest of one
    /// seeded feature point a cell, in [0, 1].
    fn worley(&self, p: Vec3, octave: u32) -> f32 {
        let cell = p.floor();
        let c = cell.as_ivec3();
        let mut nearest = f32::MAX;
        for dz in -1..=1 {
            for dy in -1..=1 {
                for dx in -1..=1 {
                    let o = IVec3::new(dx, dy, dz);
                    let jitter = unit3(hash(c + o, octave, FEATURES, self.key()));
                    let feature = cell + o.as_vec3() + jitter;
                    nearest = nearest.min(feature.distance_squared(p));
                }
            }
        }
        nearest.sqrt().min(1.0)
    }

    /// The noise at `p` (in cells of its lowest octave), in [0, 1]: each octave's
    /// gradient noise remapped from [inverse Worley - 1, 1] to [0, 1], summed with
    /// halving weights.
    pub fn sample(&self, p: Vec3) -> f32 {
        let (mut sum, mut weight, mut total) = (0.0, 1.0, 0.0);
        for octave in 0..OCTAVES {
            let q = p * (1 << octave) as f32;
            let perlin = (self.perlin(q, octave) * 0.5 + 0.5).clamp(0.0, 1.0);
            let worley = 1.0 - self.worley(q, octave);
            sum += weight * remap(perlin, worley - 1.0, 1.0, 0.0, 1.0).clamp(0.0, 1.0);
            total += weight;
            weight *= 0.5;
        }
        sum / total
    }

    /// Worley's cellular noise inverted (1 at the feature points, round billows), its
    /// octaves summed with halving weights, in [0, 1].
    pub fn cellular(&self, p: Vec3) -> f32 {
        let (mut sum, mut weight, mut total) = (0.0, 1.0, 0.0);
        for octave in 0..OCTAVES {
            let q = p * (1 << octave) as f32;
            sum += weight * (1.0 - self.worley(q, octave));
            total += weight;
            weight *= 0.5;
        }
        sum / total
    }
}

/// The trilinear blend of a cell's eight corners (`corner(dx, dy, dz)`, each 0 or 1)
/// at fractions `f` along each axis.
pub(crate) fn trilinear(c: impl Fn(u32, u32, u32) -> f32, f: Vec3) -> f32 {
    let lerp = |a: f32, b: f32, t: f32| a + (b - a) * t;
    let x00 = lerp(c(0, 0, 0), c(1, 0, 0), f.x);
    let x10 = lerp(c(0, 1, 0), c(1, 1, 0), f.x);
    let x01 = lerp(c(0, 0, 1), c(1, 0, 1), f.x);
    let x11 = lerp(c(0, 1, 1), c(1, 1, 1), f.x);
    lerp(lerp(x00, x10, f.y), lerp(x01, x11, f.y), f.z)
}

/// `value` moved from [lo, hi] to [new_lo, new_hi], linearly (Nubis's remap).
pub fn remap(value: f32, lo: f32, hi: f32, new_lo: f32, new_hi: f32) -> f32 {
    let span = (hi - lo).max(1e-6);
    new_lo + (value - lo) / span * (new_hi - new_lo)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn seeded_periodic_and_within_zero_and_one() {
        const PERIOD: i32 = 32;
        let (a, b) = (DetailNoise::new(1, PERIOD), DetailNoise::new(2, PERIOD));
        let mut differs = 0;
        let mut spread = (1.0f32, 0.0f32);
        for k in 0..500 {
            let p = Vec3::new(
                k as f32 * 0.37,
                k as f32 * 0.11 + 0.5,
                (k % 17) as f32 * 0.73,
            );
            let v = a.sample(p);
            assert!((0.0..=1.0).contains(&v), "{v} at {p}");
            assert_eq!(
                v,
                DetailNoise::new(1, PERIOD).sample(p),
                "the same seed, the same value"
            );
            let shifted = a.sample(p + Vec3::splat(PERIOD as f32));
            assert!(
                (v - shifted).abs() < 1e-4,
                "periodic: {v} against {shifted}"
            );
            if (v - b.sample(p)).abs() > 1e-3 {
                differs += 1;
            }
            spread = (spread.0.min(v), spread.1.max(v));
        }
        assert!(
            differs > 400,
            "another seed, other values: {differs} of 500"
        );
        assert!(spread.1 - spread.0 > 0.3, "it varies: {spread:?}");
    }
}
