//! The CPU reference: every pixel shaded by the formulas of the crate docs, rows in
//! parallel with rayon.

use glam::Vec3;
use rayon::prelude::*;

use crate::camera::Basis;
use crate::formulas::{channel, glow, glow_width, ray_segment};
use crate::light::LightSampler;
use crate::params::{RenderParams, TraceError};
use crate::quad::{quad_slot, shared_light};
use crate::scene::{Hit, Scene};
use crate::segments::TraceSegment;
use crate::tiles::{TILE, TileLists, bin, bin_tile_row, count_entries};
use crate::tone::encode;

/// Which segments a pixel visits.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Method {
    /// Every segment (the paper's way).
    BruteForce,
    /// Only those binned into the pixel's tile.
    Tiled,
}

struct Frame<'a> {
    params: &'a RenderParams,
    basis: Basis,
    segments: &'a [TraceSegment],
    sampler: LightSampler,
}

/// A pixel's part of the image before its quad shares the light: the channel and
/// glow, and the surface it sees with its sum of light samples.
struct Part {
    colour: Vec3,
    lit: Option<(Hit, f32)>,
}

impl Frame<'_> {
    /// Pixel (i, j)'s part, visiting the segments `visit`.
    fn shade(&self, i: u32, j: u32, visit: impl Iterator<Item = usize>) -> Part {
        let p = self.params;
        let origin = p.camera.eye;
        let dir = self.basis.ray(i, j, p.width, p.height);
        let hit = p.scene.as_ref().and_then(|s| s.hit(origin, dir));
        let limit = hit.map_or(f32::INFINITY, |h| h.t);
        let (mut channel_sum, mut glow_sum) = (0.0f32, 0.0f32);
        for index in visit {
            let s = &self.segments[index];
            let (d, t) = ray_segment(origin, dir, s.a, s.b);
            if d > s.reach || t > limit {
                continue;
            }
            channel_sum += channel(d, s.w);
            glow_sum += glow(d, glow_width(s.w));
        }
        let lit = hit.zip(p.scene.as_ref()).map(|(hit, scene)| {
            let (quad, slot) = quad_slot(i, j, p.width, p.shared_light);
            (hit, self.light_sum(scene, &hit, quad, slot))
        });
        Part {
            colour: p.channel_color * channel_sum + p.glow_color * glow_sum,
            lit,
        }
    }

    /// The sum of cos / (1 + distance^2) over the pixel's light samples that nothing
    /// shadows.
    fn light_sum(&self, scene: &Scene, hit: &Hit, quad: u32, slot: u32) -> f32 {
        let p = self.params;
        let mut sum = 0.0f32;
        if self.sampler.total_length > 0.0 {
            let from = hit.point + hit.normal * 1e-3;
            for k in 0..p.light_samples {
                let q = self.sampler.sample(p.seed, quad, slot, k, p.light_samples);
                let to = q - from;
                let d2 = to.dot(to);
                let cos = hit.normal.dot(to) / d2.sqrt().max(1e-6);
                if cos <= 0.0 || scene.occluded(from, q) {
                    continue;
                }
                sum += cos / (1.0 + d2);
            }
        }
        sum
    }

    /// The surface colour of `hit`, whose quad's lit pixels are `mates` (in slot
    /// order, itself among them): ambient plus the bolt's light.
    fn surface<'a>(
        &self,
        scene: &Scene,
        hit: &Hit,
        mates: impl IntoIterator<Item = &'a (Hit, f32)>,
    ) -> Vec3 {
        let p = self.params;
        let mean = shared_light(hit, mates, p.light_samples);
        let energy = mean * p.light_power * self.sampler.total_length;
        hit.albedo * (scene.ambient + p.light_color * energy)
    }

    /// The colours of a row of quads (two rows of pixels, or the last one), from their
    /// parts.
    fn finish(&self, parts: &[Vec<Part>]) -> Vec<Vec3> {
        let p = self.params;
        let mut colours = Vec::with_capacity(parts.len() * p.width as usize);
        for row in parts {
            for (i, part) in row.iter().enumerate() {
                let mut colour = part.colour;
                if let (Some((hit, _)), Some(scene)) = (&part.lit, &p.scene) {
                    let x = i & !1;
                    let quad = parts
                        .iter()
                        .flat_map(|r| r[x..(x + 2).min(r.len())].iter())
                        .filter_map(|m| m.lit.as_ref());
                    colour += if p.shared_light {
                        self.surface(scene, hit, quad)
                    } else {
                        self.surface(scene, hit, part.lit.as_ref())
                    };
                }
                colours.push(colour);
            }
        }
        colours
    }
}

/// The most tile-segment entries the CPU renderer lists at once (4 bytes each, 256
/// MiB): past it, it bins and renders one row of tiles at a time, so that many
/// segments near the eye cost time, not an allocation the machine cannot make.
pub const CPU_ENTRY_BUDGET: u64 = 1 << 26;

/// What the pixels of a render visit.
enum Lists {
    /// Every segment (brute force).
    All,
    /// Each tile's list.
    Tiles(TileLists),
    /// Too many entries for `Tiles`: each row of tiles' lists, binned in turn.
    Rows,
}

/// Renders `segments` as `params` says into tightly packed RGB8, on `threads` threads
/// (all when `None`).
pub fn render(
    params: &RenderParams,
    segments: &[TraceSegment],
    method: Method,
    threads: Option<usize>,
) -> Result<Vec<u8>, TraceError> {
    render_within(params, segments, method, threads, CPU_ENTRY_BUDGET)
}

/// `render`, binning a row of tiles at a time past `budget` entries.
fn render_within(
    params: &RenderParams,
    segments: &[TraceSegment],
    method: Method,
    threads: Option<usize>,
    budget: u64,
) -> Result<Vec<u8>, TraceError> {
    params.validate(segments)?;
    let frame = Frame {
        params,
        basis: params.camera.basis()?,
        segments,
        sampler: LightSampler::new(segments, params.seed),
    };
    let (eye, width, height) = (params.camera.eye, params.width, params.height);
    let lists = match method {
        Method::BruteForce => Lists::All,
        Method::Tiled
            if count_entries(segments, eye, &frame.basis, width, height, TILE) > budget =>
        {
            Lists::Rows
        }
        Method::Tiled => Lists::Tiles(bin(segments, eye, &frame.basis, width, height)),
    };
    // A row of quads at a time: two rows of pixels, the last maybe one. `tiles`
    // holds its tile row's lists (as row `row` of them).
    let band = |r: u32, tiles: Option<(&TileLists, u32)>| -> Vec<u8> {
        let parts: Vec<Vec<Part>> = (2 * r..(2 * r + 2).min(height))
            .map(|j| {
                (0..width)
                    .map(|i| match tiles {
                        Some((t, row)) => {
                            let list = t.tile(i / TILE, row);
                            frame.shade(i, j, list.iter().map(|&k| k as usize))
                        }
                        None => frame.shade(i, j, 0..segments.len()),
                    })
                    .collect()
            })
            .collect();
        frame
            .finish(&parts)
            .into_iter()
            .flat_map(|c| encode(c, params.exposure, params.srgb))
            .collect()
    };
    let quad_rows = height.div_ceil(2);
    let rows = |pool: &rayon::ThreadPool| -> Vec<Vec<u8>> {
        pool.install(|| match &lists {
            Lists::All => (0..quad_rows)
                .into_par_iter()
                .map(|r| band(r, None))
                .collect(),
            Lists::Tiles(t) => (0..quad_rows)
                .into_par_iter()
                .map(|r| band(r, Some((t, 2 * r / TILE))))
                .collect(),
            Lists::Rows => (0..height.div_ceil(TILE))
                .flat_map(|ty| {
                    let row = bin_tile_row(segments, eye, &frame.basis, width, height, ty);
                    let first = ty * TILE / 2;
                    (first..(first + TILE / 2).min(quad_rows))
                        .into_par_iter()
                        .map(|r| band(r, Some((&row, 0))))
                        .collect::<Vec<_>>()
                })
                .collect(),
        })
    };
    let pool = rayon::ThreadPoolBuilder::new()
        .num_threads(threads.unwrap_or(0))
        .build()
        .expect("a rayon pool");
    Ok(rows(&pool).concat())
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::camera::Camera;

    fn params(width: u32, height: u32) -> RenderParams {
        RenderParams::new(
            width,
            height,
            Camera {
                eye: Vec3::new(0.0, 1.0, 6.0),
                target: Vec3::new(0.0, 1.0, 0.0),
                up: Vec3::Y,
                fovy_deg: 45.0,
            },
        )
    }

    fn vertical() -> Vec<TraceSegment> {
        vec![TraceSegment::new(
            Vec3::new(0.0, 0.0, 0.0),
            Vec3::new(0.0, 2.0, 0.0),
            0.1,
        )]
    }

    #[test]
    fn a_segment_shows_its_channel_and_glow() {
        let p = params(64, 48);
        let image = render(&p, &vertical(), Method::BruteForce, Some(1)).unwrap();
        let at = |i: usize, j: usize| image[(j * 64 + i) * 3..(j * 64 + i) * 3 + 3].to_vec();
        let centre = at(31, 24);
        assert!(
            centre.iter().all(|&c| c > 200),
            "the channel is white: {centre:?}"
        );
        let side = at(36, 24);
        assert!(side[2] > side[0] && side[2] > 0, "glow beside it: {side:?}");
        assert_eq!(at(2, 24), vec![0, 0, 0], "black far away");
    }

    #[test]
    fn tiled_equals_brute_force() {
        let mut p = params(80, 50);
        p.scene = Some(Scene::paper());
        let segments: Vec<_> = (0..30)
            .map(|k| {
                let x = k as f32 * 0.1 - 1.5;
                TraceSegment::new(Vec3::new(x, 3.0, 0.0), Vec3::new(x + 0.05, 0.5, 0.2), 0.01)
            })
            .collect();
        let brute = render(&p, &segments, Method::BruteForce, None).unwrap();
        let tiled = render(&p, &segments, Method::Tiled, None).unwrap();
        assert_eq!(brute, tiled);
        // Past the entry budget, a row of tiles at a time: the same image.
        let rows = render_within(&p, &segments, Method::Tiled, None, 0).unwrap();
        assert_eq!(rows, tiled);
    }

    /// Shared in quads, four samples a pixel come clearly closer to a converged render
    /// than four of its own, for a jagged, branching bolt (at 700 x 700 the paper's
    /// figure comes about as close as with sixteen of its own). Not in a much smaller
    /// image, where a quad spans more of the scene and its spread of light shows.
    #[test]
    fn shared_light_has_the_noise_of_four_times_the_samples() {
        let mut p = params(240, 160);
        p.scene = Some(Scene::paper());
        // A jagged bolt down to the left sphere, with a branch towards the box.
        let zigzag = |from: Vec3, step: Vec3, n: usize| -> Vec<TraceSegment> {
            (0..n)
                .map(|k| {
                    let jag = |k: usize| {
                        Vec3::new(0.15 * (k % 3) as f32 - 0.15, 0.0, 0.1 * (k % 2) as f32)
                    };
                    let a = from + step * k as f32 + jag(k);
                    TraceSegment::new(a, from + step * (k + 1) as f32 + jag(k + 1), 0.02)
                })
                .collect()
        };
        let mut segments = zigzag(Vec3::new(-1.3, 4.0, 0.0), Vec3::new(-0.02, -0.2, 0.0), 14);
        segments.extend(zigzag(
            Vec3::new(-1.4, 2.4, 0.0),
            Vec3::new(0.15, -0.12, 0.1),
            10,
        ));
        let render_with = |samples: u32, shared: bool| {
            let mut q = p.clone();
            (q.light_samples, q.shared_light) = (samples, shared);
            render(&q, &segments, Method::Tiled, None).unwrap()
        };
        let reference = render_with(1024, false);
        let rms = |image: &[u8]| {
            let sum: f64 = image
                .iter()
                .zip(&reference)
                .map(|(&a, &b)| (f64::from(a) - f64::from(b)).powi(2))
                .sum();
            (sum / image.len() as f64).sqrt()
        };
        let (own_4, shared_4, own_16) = (
            rms(&render_with(4, false)),
            rms(&render_with(4, true)),
            rms(&render_with(16, false)),
        );
        assert!(
            shared_4 < own_4 * 0.8 && own_16 < shared_4,
            "RMS error: 4 own {own_4:.2}, 4 shared {shared_4:.2}, 16 own {own_16:.2}"
        );
    }

    #[test]
    fn bad_parameters_are_errors() {
        let mut p = params(0, 10);
        assert!(render(&p, &vertical(), Method::Tiled, None).is_err());
        p.width = 10;
        let nan = vec![TraceSegment::new(Vec3::NAN, Vec3::ONE, 0.1)];
        assert_eq!(
            render(&p, &nan, Method::Tiled, None),
            Err(TraceError::Segment { index: 0 })
        );
    }
}
