//! Clouds as a participating medium, the CPU reference (no Vulkan): the density a
//! metaball field makes, and the light that reaches the eye through it from the sun,
//! the sky and point lights (a bolt's sampled points), by a ray march.
//!
//! - **Density** is 0 wherever the field is at most the threshold (outside the
//!   surface, so none of the seed's "positive lip" outside it) and rises smoothly and
//!   monotonically inside: a smoothstep of how far the field is past the threshold,
//!   over `VolumeParams::edge` times the threshold. Seeded Perlin-Worley noise
//!   (`noise`) erodes the edges: the density is remapped from [erosion x noise, 1] to
//!   [0, 1], which leaves it 0 where it was and keeps it monotone in the field.
//! - **Extinction** is Beer-Lambert, sigma_t = (scattering + absorption) x density.
//! - **Phase**: two Henyey-Greenstein lobes, forward and back, mixed.
//! - **Light from the sun** is marched towards it (`shadow_steps`); **multiple
//!   scattering** is Wrenninge's octaves: octave i scatters b^i as much, with an
//!   extinction a^i as strong and a phase c^i as eccentric. The **sky** adds an
//!   ambient term, dimmed by the same transmittance towards the sun.
//! - **Point lights** (the bolt's sampled points, each an intensity at a position)
//!   add I / (d^2 + r0^2) times the transmittance between the point and the light,
//!   with an isotropic phase: a light inside a cloud lights it from inside.
//! - Each step is integrated as Hillaire does (energy conserving: the in-scattered
//!   light of a step times (1 - exp(-sigma_t dt)) / sigma_t), from a start jittered
//!   within the first step.

use glam::Vec3;
use rayon::prelude::*;

use crate::noise::{DetailNoise, remap};
use crate::{Cloud, Mesher};

/// The most steps a view ray may take.
pub const MAX_STEPS: u32 = 1024;

/// How the clouds' medium looks.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct VolumeParams {
    /// The field past the threshold, as a share of it, over which density rises from
    /// 0 to 1.
    pub edge: f32,
    /// Scattering and absorption per unit length at density 1.
    pub scattering: f32,
    pub absorption: f32,
    /// The two lobes' eccentricities and the forward lobe's weight.
    pub g_forward: f32,
    pub g_back: f32,
    pub forward_share: f32,
    /// Towards the sun (unit), the sun's and the sky's light.
    pub sun_direction: Vec3,
    pub sun: Vec3,
    pub sky: Vec3,
    /// Wrenninge's octaves: count and a, b, c.
    pub octaves: u32,
    pub octave_extinction: f32,
    pub octave_scattering: f32,
    pub octave_phase: f32,
    /// The erosion's strength (0: none) and the noise's cells per unit length.
    pub erosion: f32,
    pub noise_frequency: f32,
    pub seed: u64,
    /// Steps along a view ray and towards the sun.
    pub steps: u32,
    pub shadow_steps: u32,
    /// Point lights' softening radius (no infinity at the light).
    pub light_radius: f32,
}

impl Default for VolumeParams {
    fn default() -> Self {
        Self {
            edge: 0.8,
            scattering: 2.5,
            absorption: 0.05,
            g_forward: 0.6,
            g_back: -0.3,
            forward_share: 0.7,
            sun_direction: Vec3::new(0.4, 0.8, 0.3).normalize(),
            sun: Vec3::splat(8.0),
            sky: Vec3::new(1.2, 1.5, 2.2),
            octaves: 4,
            octave_extinction: 0.3,
            octave_scattering: 0.7,
            octave_phase: 0.5,
            erosion: 0.7,
            noise_frequency: 2.0,
            seed: 0,
            steps: 96,
            shadow_steps: 12,
            light_radius: 0.15,
        }
    }
}

/// A point light inside or near the clouds: a sampled point of a bolt.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct PointLight {
    pub position: Vec3,
    pub intensity: Vec3,
}

/// What a view ray brings back: the light scattered towards the eye and the
/// transmittance of the clouds along it (what shows through of the background).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Radiance {
    pub light: Vec3,
    pub transmittance: f32,
}

/// The most voxels along a baked volume's longest side.
pub const MAX_BAKE: u32 = 256;

/// The medium sampled on a grid for a GPU march: the density at each voxel's centre
/// and the optical depth from there to the sun, x fastest, then y, then z.
#[derive(Clone, Debug, PartialEq)]
pub struct Baked {
    pub lo: Vec3,
    pub hi: Vec3,
    pub dims: [u32; 3],
    pub density: Vec<f32>,
    pub sun_depth: Vec<f32>,
}

impl Baked {
    /// The voxel `[x, y, z]`'s centre.
    pub fn centre(&self, v: [u32; 3]) -> Vec3 {
        let size = (self.hi - self.lo)
            / Vec3::new(
                self.dims[0] as f32,
                self.dims[1] as f32,
                self.dims[2] as f32,
            );
        self.lo + (Vec3::new(v[0] as f32, v[1] as f32, v[2] as f32) + 0.5) * size
    }
}

/// Where a cloud's field comes from: summed over every ball at each point (the
/// reference), or interpolated in a mesher's sampled field (summed once over the balls
/// near each grid point: fast for any number of balls).
#[derive(Clone, Copy)]
pub enum Field<'a> {
    Exact(&'a Cloud),
    Sampled(&'a Mesher),
}

impl Field<'_> {
    fn value(&self, p: Vec3) -> f32 {
        match self {
            Self::Exact(c) => c.field(p),
            Self::Sampled(m) => m.field_at(p),
        }
    }

    fn threshold(&self) -> f32 {
        match self {
            Self::Exact(c) => c.threshold(),
            Self::Sampled(m) => m.threshold(),
        }
    }

    fn cloud(&self) -> &Cloud {
        match self {
            Self::Exact(c) => c,
            Self::Sampled(m) => m.cloud(),
        }
    }
}

/// The clouds as a medium.
pub struct Volume<'a> {
    fields: Vec<Field<'a>>,
    params: VolumeParams,
    noise: DetailNoise,
    lo: Vec3,
    hi: Vec3,
}

/// The density of a field value `field` against `threshold`: 0 at or below it, a
/// smoothstep over `edge` x threshold past it.
pub fn density_of_field(field: f32, threshold: f32, edge: f32) -> f32 {
    let t = ((field - threshold) / (edge * threshold).max(1e-6)).clamp(0.0, 1.0);
    t * t * (3.0 - 2.0 * t)
}

/// Henyey-Greenstein's phase function for eccentricity `g` and the cosine between the
/// light's travel and the view's.
pub fn henyey_greenstein(g: f32, cos: f32) -> f32 {
    let g2 = g * g;
    (1.0 - g2) / (4.0 * std::f32::consts::PI * (1.0 + g2 - 2.0 * g * cos).max(1e-6).powf(1.5))
}

/// One step of Hillaire's energy-conserving integration: the light and the
/// transmittance so far, after a step of length `dt` through a medium of extinction
/// `sigma_t` (above 0) whose in-scattered light is `source`.
pub fn integrate_step(
    (light, transmittance): (Vec3, f32),
    source: Vec3,
    sigma_t: f32,
    dt: f32,
) -> (Vec3, f32) {
    let step = (-sigma_t * dt).exp();
    (
        light + transmittance * (source - source * step) / sigma_t,
        transmittance * step,
    )
}

/// Where the ray meets the box, as distances along it, if it does.
fn ray_box(origin: Vec3, direction: Vec3, lo: Vec3, hi: Vec3) -> Option<(f32, f32)> {
    let inverse = direction.recip();
    let (a, b) = ((lo - origin) * inverse, (hi - origin) * inverse);
    let near = a.min(b).max_element().max(0.0);
    let far = a.max(b).min_element();
    (near < far).then_some((near, far))
}

impl<'a> Volume<'a> {
    /// The medium of `clouds`, each point's field summed over every ball.
    pub fn new(clouds: &'a [Cloud], params: VolumeParams) -> Self {
        Self::of(clouds.iter().map(Field::Exact).collect(), params)
    }

    /// The medium of the meshers' sampled fields.
    pub fn sampled(meshers: &'a [Mesher], params: VolumeParams) -> Self {
        Self::of(meshers.iter().map(Field::Sampled).collect(), params)
    }

    fn of(fields: Vec<Field<'a>>, params: VolumeParams) -> Self {
        let (mut lo, mut hi) = (Vec3::splat(f32::INFINITY), Vec3::splat(f32::NEG_INFINITY));
        for field in fields.iter().filter(|f| !f.cloud().balls.is_empty()) {
            let (l, h) = field.cloud().bounds();
            (lo, hi) = (lo.min(l), hi.max(h));
        }
        Self {
            fields,
            params,
            noise: DetailNoise::new(params.seed),
            lo,
            hi,
        }
    }

    /// The box the clouds' balls reach, empty (low above high) with no balls.
    pub fn bounds(&self) -> (Vec3, Vec3) {
        (self.lo, self.hi)
    }

    /// The medium baked on a grid of `longest` voxels along the box's longest side
    /// (at most `MAX_BAKE`), the others in proportion: the density, then the optical
    /// depth towards the sun marched through the baked density. Planes of voxels are
    /// baked in parallel. `None` when there are no balls.
    pub fn bake(&self, longest: u32) -> Option<Baked> {
        if !(self.lo.cmple(self.hi).all()) {
            return None;
        }
        let span = (self.hi - self.lo).max(Vec3::splat(1e-3));
        let longest = longest.clamp(2, MAX_BAKE);
        let voxel = span.max_element() / longest as f32;
        let dims = (span / voxel)
            .ceil()
            .as_uvec3()
            .max(glam::UVec3::ONE)
            .to_array();
        let hi = self.lo + Vec3::new(dims[0] as f32, dims[1] as f32, dims[2] as f32) * voxel;
        let mut baked = Baked {
            lo: self.lo,
            hi,
            dims,
            density: Vec::new(),
            sun_depth: Vec::new(),
        };
        let shape = baked.clone();
        let plane = dims[0] * dims[1];
        let voxels = |f: &(dyn Fn(Vec3) -> f32 + Sync)| -> Vec<f32> {
            (0..dims[2])
                .into_par_iter()
                .flat_map_iter(|z| {
                    let shape = &shape;
                    (0..plane).map(move |i| f(shape.centre([i % dims[0], i / dims[0], z])))
                })
                .collect()
        };
        baked.density = voxels(&|p| self.density(p));
        let density = &baked.density;
        let sample = |p: Vec3| -> f32 {
            let c = ((p - self.lo) / voxel - 0.5).round().as_ivec3();
            if c.cmplt(glam::IVec3::ZERO).any() || c.cmpge(glam::UVec3::from(dims).as_ivec3()).any()
            {
                return 0.0;
            }
            let (x, y, z) = (c.x as usize, c.y as usize, c.z as usize);
            density[x + dims[0] as usize * (y + dims[1] as usize * z)]
        };
        let sun = self.params.sun_direction;
        let steps = self.params.shadow_steps.max(1);
        let sun_depth = voxels(&|p| {
            let Some((_, far)) = ray_box(p, sun, self.lo, hi) else {
                return 0.0;
            };
            let dt = far / steps as f32;
            (0..steps)
                .map(|k| sample(p + sun * ((k as f32 + 0.5) * dt)))
                .sum::<f32>()
                * dt
        });
        baked.sun_depth = sun_depth;
        Some(baked)
    }

    /// The density at `p`: the densest cloud's there, eroded.
    pub fn density(&self, p: Vec3) -> f32 {
        let d = self
            .fields
            .iter()
            .map(|f| density_of_field(f.value(p), f.threshold(), self.params.edge))
            .fold(0.0, f32::max);
        if d <= 0.0 || self.params.erosion <= 0.0 {
            return d;
        }
        let n = self.noise.sample(p * self.params.noise_frequency);
        remap(d, self.params.erosion * n, 1.0, 0.0, 1.0).clamp(0.0, 1.0)
    }

    fn extinction(&self) -> f32 {
        self.params.scattering + self.params.absorption
    }

    /// The transmittance from `from` to `to` with an extinction `scale` times the
    /// medium's, in `steps` midpoint steps.
    pub fn transmittance(&self, from: Vec3, to: Vec3, steps: u32, scale: f32) -> f32 {
        let steps = steps.max(1);
        let dt = from.distance(to) / steps as f32;
        let depth: f32 = (0..steps)
            .map(|k| self.density(from.lerp(to, (k as f32 + 0.5) / steps as f32)))
            .sum::<f32>()
            * dt;
        (-self.extinction() * scale * depth).exp()
    }

    /// The optical depth (density times length) from `p` towards the sun, to the
    /// clouds' box.
    fn depth_to_sun(&self, p: Vec3) -> f32 {
        let sun = self.params.sun_direction;
        let Some((_, far)) = ray_box(p, sun, self.lo, self.hi) else {
            return 0.0;
        };
        let steps = self.params.shadow_steps.max(1);
        let dt = far / steps as f32;
        (0..steps)
            .map(|k| self.density(p + sun * ((k as f32 + 0.5) * dt)))
            .sum::<f32>()
            * dt
    }

    /// The light scattered towards the eye at `p`, per unit scattering, from the sun
    /// (with Wrenninge's octaves), the sky and `lights`; `view` is the ray's direction.
    fn in_scattered(&self, p: Vec3, view: Vec3, lights: &[PointLight]) -> Vec3 {
        let q = &self.params;
        let cos = q.sun_direction.dot(view);
        let depth = self.depth_to_sun(p);
        let mut light = Vec3::ZERO;
        let (mut a, mut b, mut c) = (1.0, 1.0, 1.0);
        for _ in 0..q.octaves.max(1) {
            let phase = q.forward_share * henyey_greenstein(c * q.g_forward, cos)
                + (1.0 - q.forward_share) * henyey_greenstein(c * q.g_back, cos);
            light += q.sun * (b * phase * (-self.extinction() * a * depth).exp());
            a *= q.octave_extinction;
            b *= q.octave_scattering;
            c *= q.octave_phase;
        }
        let isotropic = 1.0 / (4.0 * std::f32::consts::PI);
        light += q.sky * (isotropic * (-self.extinction() * 0.25 * depth).exp());
        for l in lights {
            let d2 = p.distance_squared(l.position) + q.light_radius * q.light_radius;
            let t = self.transmittance(p, l.position, q.shadow_steps, 1.0);
            light += l.intensity * (isotropic * t / d2);
        }
        light
    }

    /// The ray from `origin` along the unit `direction` through the clouds, with its
    /// start jittered by `jitter` in [0, 1) of a step.
    pub fn march(
        &self,
        origin: Vec3,
        direction: Vec3,
        lights: &[PointLight],
        jitter: f32,
    ) -> Radiance {
        let Some((near, far)) = ray_box(origin, direction, self.lo, self.hi) else {
            return Radiance {
                light: Vec3::ZERO,
                transmittance: 1.0,
            };
        };
        let steps = self.params.steps.clamp(1, MAX_STEPS);
        let dt = (far - near) / steps as f32;
        let (mut light, mut transmittance) = (Vec3::ZERO, 1.0f32);
        for k in 0..steps {
            let t = near + (k as f32 + jitter) * dt;
            let p = origin + direction * t;
            let density = self.density(p);
            if density <= 0.0 {
                continue;
            }
            let sigma_t = self.extinction() * density;
            let source =
                self.in_scattered(p, direction, lights) * (self.params.scattering * density);
            (light, transmittance) = integrate_step((light, transmittance), source, sigma_t, dt);
            if transmittance < 1e-4 {
                break;
            }
        }
        Radiance {
            light,
            transmittance,
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::{FieldFunction, Metaball};

    fn ball(function: FieldFunction, radius: f32) -> Cloud {
        let mut c = Cloud::new(function);
        c.balls.push(Metaball {
            center: Vec3::ZERO,
            radius,
        });
        c
    }

    const FUNCTIONS: [FieldFunction; 3] = [
        FieldFunction::InverseSquare,
        FieldFunction::Wyvill,
        FieldFunction::ModifiedWyvill,
    ];

    #[test]
    fn density_is_zero_outside_and_monotone_in_the_field() {
        for function in FUNCTIONS {
            let mut cloud = ball(function, 1.0);
            cloud.balls.push(Metaball {
                center: Vec3::new(1.2, 0.3, 0.0),
                radius: 0.7,
            });
            let clouds = [cloud];
            let volume = Volume::new(&clouds, VolumeParams::default());
            let mut samples: Vec<(f32, f32)> = (0..400)
                .map(|k| {
                    let p = Vec3::new(-1.8 + k as f32 * 0.009, 0.1 * (k % 7) as f32, 0.05);
                    (clouds[0].field(p), volume.density(p))
                })
                .collect();
            for &(field, density) in &samples {
                if field <= clouds[0].threshold() {
                    assert_eq!(density, 0.0, "{function:?}: outside, field {field}");
                }
                assert!((0.0..=1.0).contains(&density));
            }
            let plain = Volume::new(
                &clouds,
                VolumeParams {
                    erosion: 0.0,
                    ..VolumeParams::default()
                },
            );
            samples.sort_by(|a, b| a.0.total_cmp(&b.0));
            let densities: Vec<f32> = samples
                .iter()
                .map(|&(field, _)| density_of_field(field, clouds[0].threshold(), 0.6))
                .collect();
            assert!(
                densities.windows(2).all(|w| w[0] <= w[1]),
                "{function:?}: monotone"
            );
            assert!(
                densities.last().unwrap() > &0.5,
                "{function:?}: dense inside"
            );
            assert_eq!(plain.density(Vec3::new(5.0, 0.0, 0.0)), 0.0);
        }
    }

    #[test]
    fn a_dense_core_attenuates_as_beer_lambert_says() {
        let clouds = [ball(FieldFunction::ModifiedWyvill, 4.0)];
        let params = VolumeParams {
            erosion: 0.0,
            edge: 0.5,
            ..VolumeParams::default()
        };
        let volume = Volume::new(&clouds, params);
        let (from, to) = (Vec3::new(-0.3, 0.0, 0.0), Vec3::new(0.3, 0.0, 0.0));
        assert_eq!(volume.density(from), 1.0, "the core is saturated");
        let t = volume.transmittance(from, to, 16, 1.0);
        let expected = (-(params.scattering + params.absorption) * 0.6f32).exp();
        assert!((t - expected).abs() < 1e-4, "{t} against {expected}");
    }

    #[test]
    fn each_step_is_integrated_whatever_the_step_count() {
        // A uniform medium with a constant source: the exact S / sigma (1 - exp(-sigma
        // L)) at any step count (Hillaire's integration); plain Riemann sums are not.
        let (source, sigma, length) = (Vec3::new(2.0, 1.0, 0.5), 3.0, 1.5);
        let exact = source / sigma * (1.0 - (-sigma * length).exp());
        for steps in [1, 4, 256] {
            let dt = length / steps as f32;
            let (light, t) = (0..steps).fold((Vec3::ZERO, 1.0), |acc, _| {
                integrate_step(acc, source, sigma, dt)
            });
            assert!(
                (light - exact).abs().max_element() < 1e-5,
                "{steps}: {light}"
            );
            assert!((t - (-sigma * length).exp()).abs() < 1e-6);
        }
    }

    #[test]
    fn the_bake_samples_the_density_and_the_depth_towards_the_sun() {
        let clouds = [ball(FieldFunction::Wyvill, 1.0)];
        let volume = Volume::new(&clouds, VolumeParams::default());
        let baked = volume.bake(24).unwrap();
        let [w, h, d] = baked.dims;
        assert_eq!(baked.density.len(), (w * h * d) as usize);
        for (i, &density) in baked.density.iter().enumerate() {
            let i = i as u32;
            let p = baked.centre([i % w, (i / w) % h, i / (w * h)]);
            assert_eq!(density, volume.density(p), "{p}");
        }
        let middle = (w / 2 + w * (h / 2 + h * (d / 2))) as usize;
        let top = (w / 2 + w * (h - 1 + h * (d / 2))) as usize;
        assert!(
            baked.sun_depth[middle] > baked.sun_depth[top],
            "deeper inside"
        );
        assert_eq!(Volume::new(&[], VolumeParams::default()).bake(8), None);
    }

    #[test]
    fn the_sampled_field_is_near_the_exact_one() {
        let mut cloud = ball(FieldFunction::Wyvill, 1.0);
        cloud.balls.push(Metaball {
            center: Vec3::new(0.9, 0.2, 0.1),
            radius: 0.6,
        });
        cloud.grid = 48;
        let meshers = [Mesher::new(&cloud).unwrap()];
        let (exact, sampled) = (
            Volume::new(std::slice::from_ref(&cloud), VolumeParams::default()),
            Volume::sampled(&meshers, VolumeParams::default()),
        );
        let mut worst = 0.0f32;
        for k in 0..300 {
            let p = Vec3::new(-1.5 + k as f32 * 0.011, 0.05 * (k % 9) as f32, -0.2);
            worst = worst.max((exact.density(p) - sampled.density(p)).abs());
            assert!(
                (cloud.field(p) - meshers[0].field_at(p)).abs() < 0.05,
                "{p}"
            );
        }
        assert!(worst < 0.2, "densities differ by at most {worst}");
        assert_eq!(
            meshers[0].field_at(Vec3::splat(50.0)),
            0.0,
            "0 outside the grid"
        );
    }

    #[test]
    fn a_light_inside_lights_the_cloud_around_it_falling_with_distance() {
        let clouds = [ball(FieldFunction::Wyvill, 1.5)];
        let params = VolumeParams {
            sun: Vec3::ZERO,
            sky: Vec3::ZERO,
            erosion: 0.0,
            ..VolumeParams::default()
        };
        let volume = Volume::new(&clouds, params);
        let bolt = [PointLight {
            position: Vec3::new(0.0, -0.6, 0.0),
            intensity: Vec3::splat(40.0),
        }];
        let dark = [PointLight {
            intensity: Vec3::ZERO,
            ..bolt[0]
        }];
        let at = |x: f32, lights: &[PointLight]| {
            volume
                .march(Vec3::new(x, -0.6, -5.0), Vec3::Z, lights, 0.5)
                .light
                .x
        };
        let (near, mid, far) = (at(0.0, &bolt), at(0.6, &bolt), at(1.1, &bolt));
        assert!(near > mid && mid > far && far > 0.0, "{near} {mid} {far}");
        assert_eq!(
            at(0.0, &dark),
            0.0,
            "no light at intensity 0, sun and sky off"
        );
    }
}
