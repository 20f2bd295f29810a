//! Detail finer than the bake's voxels, as Nubis makes it: the baked field is the
//! clouds' coarse shape, and each sample of a march erodes it with two tiling 3-D
//! noises in world space, whose sizes do not depend on the voxels.
//!
//! - **The base**, Perlin-Worley (`noise::DetailNoise::sample`) over a tile of
//!   `TILE_CELLS` cells `base_span` long, remaps the coarse density from [erosion x
//!   noise, 1] to [0, 1]: the billows of the outline.
//! - **The detail**, Worley's inverted cellular noise over a tile `DETAIL_SHARE` of
//!   the base's size, its coordinates pushed about by the base noise (a cheap stand-in
//!   for Nubis's curl distortion), remaps it again by `DETAIL` x erosion: near the
//!   base it eats the billows into wisps (the noise inverted), higher up it rounds
//!   them.
//! - **A height profile**: the density is cut over `BASE_FADE` above the clouds' lowest
//!   point, so that the base is flat, and the detail turns from wisps to billows over
//!   `BILLOW_HEIGHT` above it.
//!
//! The noises are tiles of `TILE` texels a side, made here and sampled here as the GPU
//! samples the textures uploaded from them (trilinear, repeating, at texel centres,
//! 8-bit values), so the CPU reference and the GPU march erode alike.

use glam::Vec3;
use rayon::prelude::*;

use super::VolumeParams;
use crate::noise::{DetailNoise, remap, trilinear};

/// Texels along each side of a noise tile.
pub const TILE: u32 = 32;
/// Cells of each noise's lowest octave along a tile.
const TILE_CELLS: i32 = 4;
/// The detail's tile, as a share of the base's.
pub const DETAIL_SHARE: f32 = 0.2;
/// The detail's erosion, as a share of the base's.
pub const DETAIL: f32 = 1.0;
/// How far the base noise pushes the detail's coordinates, in detail tiles.
pub const DISTORTION: f32 = 0.15;
/// The height over which the clouds' lowest part fades in: a flat base.
pub const BASE_FADE: f32 = 0.12;
/// The height over which the detail turns from wisps to billows.
pub const BILLOW_HEIGHT: f32 = 0.6;

/// A tiling 3-D noise: `TILE`^3 texels, x fastest, each an 8-bit value as a float.
#[derive(Clone, Debug, PartialEq)]
pub struct NoiseTile {
    pub texels: Vec<f32>,
}

impl NoiseTile {
    /// The tile of `noise` (a function of the point in cells, periodic over
    /// `TILE_CELLS`) at texel centres, stretched so that its 2nd to 98th percentiles
    /// span [0, 1] (the octaves' sum keeps to a narrow middle, which would erode
    /// evenly), rounded to 8 bits.
    fn of(noise: impl Fn(Vec3) -> f32 + Sync) -> Self {
        let n = TILE as usize;
        let cells = TILE_CELLS as f32 / TILE as f32;
        let values: Vec<f32> = (0..n * n * n)
            .into_par_iter()
            .map(|i| {
                let (x, y, z) = (i % n, (i / n) % n, i / (n * n));
                noise((Vec3::new(x as f32, y as f32, z as f32) + 0.5) * cells)
            })
            .collect();
        let mut sorted = values.clone();
        sorted.sort_by(f32::total_cmp);
        let at = |share: f32| sorted[((sorted.len() - 1) as f32 * share) as usize];
        let (lo, hi) = (at(0.02), at(0.98));
        let texels = values
            .iter()
            .map(|&v| (remap(v, lo, hi, 0.0, 1.0).clamp(0.0, 1.0) * 255.0).round() / 255.0)
            .collect();
        Self { texels }
    }

    /// The 8-bit texels, for the GPU.
    pub fn bytes(&self) -> Vec<u8> {
        self.texels
            .iter()
            .map(|&v| (v * 255.0).round() as u8)
            .collect()
    }

    /// The tile at `p` (in tiles: 1 is a whole tile), trilinear between texel centres,
    /// repeating: a sampler's linear filter with repeat addressing.
    pub fn sample(&self, p: Vec3) -> f32 {
        let n = TILE as i32;
        let q = p * TILE as f32 - 0.5;
        let base = q.floor();
        let f = q - base;
        let b = base.as_ivec3();
        let at = |dx: u32, dy: u32, dz: u32| {
            let w = |v: i32, d: u32| (v + d as i32).rem_euclid(n) as usize;
            let (x, y, z) = (w(b.x, dx), w(b.y, dy), w(b.z, dz));
            self.texels[x + TILE as usize * (y + TILE as usize * z)]
        };
        trilinear(at, f)
    }
}

/// The erosion's two tiles, of a seed.
#[derive(Clone, Debug, PartialEq)]
pub struct Erosion {
    pub base: NoiseTile,
    pub detail: NoiseTile,
}

impl Erosion {
    pub fn new(seed: u64) -> Self {
        let base = DetailNoise::new(seed, TILE_CELLS);
        let detail = DetailNoise::new(seed ^ 0xD37A_11ED, TILE_CELLS);
        Self {
            base: NoiseTile::of(|p| base.sample(p)),
            detail: NoiseTile::of(|p| detail.cellular(p)),
        }
    }

    /// The coarse density `coarse` at `p` eroded, for clouds whose lowest point is
    /// at height `bottom`.
    pub fn erode(&self, params: &VolumeParams, coarse: f32, p: Vec3, bottom: f32) -> f32 {
        if coarse <= 0.0 || params.erosion <= 0.0 {
            return coarse;
        }
        let span = base_span(params);
        let height = p.y - bottom;
        let fade = (height / BASE_FADE).clamp(0.0, 1.0);
        let n = self.base.sample(p / span);
        let d = remap(coarse * fade, params.erosion * n, 1.0, 0.0, 1.0).clamp(0.0, 1.0);
        if d <= 0.0 {
            return 0.0;
        }
        let q = p / (span * DETAIL_SHARE) + Vec3::splat((n - 0.5) * DISTORTION * 2.0);
        let cellular = self.detail.sample(q);
        let billows = (height / BILLOW_HEIGHT).clamp(0.0, 1.0);
        let detail = cellular + (1.0 - 2.0 * cellular) * (1.0 - billows);
        remap(d, params.erosion * DETAIL * detail, 1.0, 0.0, 1.0).clamp(0.0, 1.0)
    }
}

/// The base noise's tile length: `TILE_CELLS` cells at the params' noise frequency.
pub fn base_span(params: &VolumeParams) -> f32 {
    TILE_CELLS as f32 / params.noise_frequency.max(1e-3)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_tile_repeats_and_is_its_texels_at_their_centres() {
        let e = Erosion::new(3);
        let tile = &e.base;
        let texel = 1.0 / TILE as f32;
        let p = Vec3::new(5.5, 7.5, 2.5) * texel;
        let exact = tile.texels[5 + 32 * (7 + 32 * 2)];
        assert!((tile.sample(p) - exact).abs() < 1e-6);
        for k in 0..50 {
            let q = Vec3::new(k as f32 * 0.037, k as f32 * 0.11, 0.3);
            let v = tile.sample(q);
            assert!((v - tile.sample(q + Vec3::new(1.0, -2.0, 3.0))).abs() < 1e-5);
            assert!((0.0..=1.0).contains(&v));
        }
        assert_eq!(e, Erosion::new(3), "seeded");
        assert_ne!(e.detail, Erosion::new(4).detail);
        let spread = |t: &NoiseTile| {
            let (lo, hi) = t
                .texels
                .iter()
                .fold((1.0f32, 0.0f32), |(a, b), &v| (a.min(v), b.max(v)));
            hi - lo
        };
        assert!(spread(&e.base) > 0.3 && spread(&e.detail) > 0.3);
    }

    #[test]
    fn erosion_only_removes_density_and_flattens_the_base() {
        let e = Erosion::new(1);
        let params = VolumeParams::default();
        let mut eroded = 0;
        for k in 0..400 {
            let p = Vec3::new(
                k as f32 * 0.013,
                0.3 + (k % 7) as f32 * 0.1,
                k as f32 * 0.029,
            );
            for coarse in [0.2, 0.6, 1.0] {
                let d = e.erode(&params, coarse, p, 0.0);
                assert!((0.0..=coarse + 1e-6).contains(&d), "{d} from {coarse}");
                eroded += usize::from(d < coarse);
            }
            assert_eq!(e.erode(&params, 0.0, p, 0.0), 0.0, "nothing from nothing");
        }
        assert!(eroded > 600, "{eroded} of 1200 eroded");
        assert_eq!(e.erode(&params, 1.0, Vec3::new(0.3, -0.01, 0.2), 0.0), 0.0);
        let none = VolumeParams {
            erosion: 0.0,
            ..params
        };
        assert_eq!(e.erode(&none, 0.4, Vec3::ONE, 0.0), 0.4, "no erosion");
    }
}
