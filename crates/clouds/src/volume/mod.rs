//! Clouds as a participating medium, the CPU reference (no Vulkan): the density a
//! metaball field makes, and the light that reaches the eye through it from the sun,
//! the sky and a bolt's segments, by a ray march; the ground under it, lit and
//! shadowed. The GPU march (`shaders/volume_march.glsl`) takes the same medium from
//! grids baked here (`bake`).
//!
//! - **Density** is 0 wherever the field is at most the threshold (outside the
//!   surface, so none of the seed's "positive lip" outside it) and rises smoothly and
//!   monotonically inside: a smoothstep of how far the field is past the threshold,
//!   over `VolumeParams::edge` times the threshold: the coarse shape, which the bake
//!   holds. Each sample of a march erodes it (`erosion`: tiling Perlin-Worley and
//!   Worley noises in world space, finer than the bake's voxels, and a flat base):
//!   the density is remapped from [erosion x noise, 1] to [0, 1], which leaves it 0
//!   where it was. The light's depths (to the sun, to the bolts, the shadows) go
//!   through the coarse shape, as the GPU's bakes do.
//! - **Extinction** is Beer-Lambert, sigma_t = (scattering + absorption) x density x
//!   the density scale.
//! - **Phase**: two Henyey-Greenstein lobes, forward and back, mixed.
//! - **Light from the sun** is marched towards it (`shadow_steps`); **multiple
//!   scattering** is Wrenninge's octaves: octave i scatters b^i as much, with an
//!   extinction a^i as strong and a phase c^i as eccentric. The **sky** adds an
//!   ambient term, dimmed by the same transmittance towards the sun.
//! - **The bolt** is a set of emitters (`emitter`: segments, their power spread along
//!   them), each adding its power times the mean of 1 / (d^2 + r0^2) over it, times
//!   the transmittance between the point and the emitter's nearest point, with an
//!   isotropic phase: a strike inside a cloud lights it from inside.
//! - Each step is integrated as Hillaire does (energy conserving: the in-scattered
//!   light of a step times (1 - exp(-sigma_t dt)) / sigma_t), from a start jittered
//!   within the first step.
//! - **The ground** (a plane at `VolumeParams::ground`) is diffuse: the sun through
//!   the clouds' transmittance (their shadows), the sky, and the bolt's emitters
//!   facing it through the clouds.

mod bake;
mod bins;
mod emitter;
pub mod erosion;

use glam::Vec3;

pub use bake::{
    BRICK, Baked, BoltLight, GROUND_TEXELS, Grid, GroundMap, LIGHT_VOXELS, MAX_BAKE, VoxelBox,
};
pub use bins::{BinnedBall, FieldBins};
pub use emitter::{Emitter, MAX_EMITTERS, chords};

use crate::{Cloud, Mesher};
use erosion::Erosion;

/// The most steps a view ray may take.
pub const MAX_STEPS: u32 = 1024;

/// The most of Wrenninge's octaves.
pub const MAX_OCTAVES: u32 = 8;

/// An isotropic phase function's value, 1 / (4 pi).
pub const ISOTROPIC: f32 = 1.0 / (4.0 * std::f32::consts::PI);

/// The share of the sky's light the ground takes.
pub const SKY_ON_GROUND: f32 = 0.15;

/// How the clouds' medium looks.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct VolumeParams {
    /// The field past the threshold, as a share of it, over which density rises from
    /// 0 to 1.
    pub edge: f32,
    /// Scattering and absorption per unit length at density 1, both times the
    /// density scale.
    pub scattering: f32,
    pub absorption: f32,
    pub density_scale: f32,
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
    /// The emitters' softening radius (no infinity on the channel).
    pub light_radius: f32,
    /// The ground plane's height, if there is one, and its colour.
    pub ground: Option<f32>,
    pub ground_albedo: Vec3,
}

impl VolumeParams {
    /// Scattering per unit length at density 1.
    pub fn sigma_s(&self) -> f32 {
        self.scattering * self.density_scale
    }

    /// Extinction (scattering and absorption) per unit length at density 1.
    pub fn extinction(&self) -> f32 {
        (self.scattering + self.absorption) * self.density_scale
    }

    /// Whether `other` bakes the same medium (`Volume::bake`: density and depth
    /// towards the sun), whatever its light and scattering.
    pub fn bakes_alike(&self, other: &Self) -> bool {
        (self.edge, self.erosion, self.noise_frequency, self.seed)
            == (other.edge, other.erosion, other.noise_frequency, other.seed)
            && (self.sun_direction, self.shadow_steps) == (other.sun_direction, other.shadow_steps)
    }

    /// Whether `other` bakes the same bolts' and ground's light from the same medium
    /// (`Baked::bolt_light`, `Baked::ground`): the same extinction and emitters'
    /// softening, the same ground.
    pub fn lights_alike(&self, other: &Self) -> bool {
        self.bakes_alike(other)
            && self.extinction() == other.extinction()
            && (self.light_radius, self.ground) == (other.light_radius, other.ground)
    }

    /// Where the ray from `origin` along `direction` meets the ground from above.
    pub fn ground_hit(&self, origin: Vec3, direction: Vec3) -> Option<f32> {
        let y = self.ground?;
        (origin.y > y && direction.y < 0.0).then(|| (y - origin.y) / direction.y)
    }
}

impl Default for VolumeParams {
    fn default() -> Self {
        Self {
            edge: 0.8,
            scattering: 2.5,
            absorption: 0.05,
            density_scale: 1.0,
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
            ground: None,
            ground_albedo: Vec3::new(0.3, 0.28, 0.25),
        }
    }
}

/// What a view ray brings back: the light scattered towards the eye and the
/// transmittance of the clouds along it (what shows through of the background).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Radiance {
    pub light: Vec3,
    pub transmittance: f32,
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
    /// Made when a density is first asked for (a bake needs only the coarse shape).
    erosion: std::sync::OnceLock<Erosion>,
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
/// `sigma_t` whose in-scattered light is `source` (with no extinction, the limit:
/// `source` times `dt`).
pub fn integrate_step(
    (light, transmittance): (Vec3, f32),
    source: Vec3,
    sigma_t: f32,
    dt: f32,
) -> (Vec3, f32) {
    let step = (-sigma_t * dt).exp();
    let added = if sigma_t > 1e-6 {
        (source - source * step) / sigma_t
    } else {
        source * dt
    };
    (light + transmittance * added, transmittance * step)
}

/// Where the ray meets the box, as distances along it, if it does.
pub(crate) fn ray_box(origin: Vec3, direction: Vec3, lo: Vec3, hi: Vec3) -> Option<(f32, f32)> {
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
            erosion: std::sync::OnceLock::new(),
            lo,
            hi,
        }
    }

    /// The box the clouds' balls reach, empty (low above high) with no balls.
    pub fn bounds(&self) -> (Vec3, Vec3) {
        (self.lo, self.hi)
    }

    /// The grid a bake of `longest` voxels along the longest side uses, `None` with no
    /// balls.
    pub fn grid(&self, longest: u32) -> Option<Grid> {
        self.lo
            .cmple(self.hi)
            .all()
            .then(|| Grid::cubic(self.lo, self.hi - self.lo, longest))
    }

    /// The medium baked on a grid of `longest` voxels along the box's longest side
    /// (at most `MAX_BAKE`), the others in proportion: the density, then the optical
    /// depth towards the sun marched through the baked density. Voxels are baked in
    /// parallel. `None` when there are no balls.
    pub fn bake(&self, longest: u32) -> Option<Baked> {
        self.bake_by(longest, |grid, voxels| self.cpu_densities(grid, voxels))
            .unwrap_or_else(|never| match never {})
    }

    /// `bake` with the densities from `densities` (of the grid's voxels in a box, as
    /// `densities` here makes them): a GPU bake's.
    pub fn bake_by<E>(
        &self,
        longest: u32,
        densities: impl FnOnce(&Grid, VoxelBox) -> Result<Vec<f32>, E>,
    ) -> Result<Option<Baked>, E> {
        let Some(grid) = self.grid(longest) else {
            return Ok(None);
        };
        let density = densities(&grid, grid.whole())?;
        Ok(Some(Baked::new(grid, density, &self.params)))
    }

    /// `previous` baked again after an edit that changed the field only within the box
    /// `changed` (low, high): the density of the voxels there, the rest kept, then
    /// the depth towards the sun. The same as `bake` when the grid is the same; a
    /// whole bake when the clouds' box (so the grid) changed.
    pub fn rebake(&self, previous: &Baked, changed: (Vec3, Vec3), longest: u32) -> Option<Baked> {
        self.rebake_by(previous, changed, longest, |grid, voxels| {
            self.cpu_densities(grid, voxels)
        })
        .unwrap_or_else(|never| match never {})
    }

    /// `rebake` with the densities from `densities`, as `bake_by`.
    pub fn rebake_by<E>(
        &self,
        previous: &Baked,
        changed: (Vec3, Vec3),
        longest: u32,
        densities: impl FnOnce(&Grid, VoxelBox) -> Result<Vec<f32>, E>,
    ) -> Result<Option<Baked>, E> {
        match self.grid(longest) {
            Some(grid) if grid == previous.grid => match grid.within(changed.0, changed.1) {
                Some(voxels) => {
                    let values = densities(&grid, voxels)?;
                    Ok(Some(previous.replaced(voxels, &values, &self.params)))
                }
                None => Ok(Some(previous.clone())),
            },
            _ => self.bake_by(longest, densities),
        }
    }

    fn cpu_densities(
        &self,
        grid: &Grid,
        voxels: VoxelBox,
    ) -> Result<Vec<f32>, std::convert::Infallible> {
        Ok(self.densities(grid, voxels))
    }

    /// The density at the centre of each voxel of `voxels` of `grid`, x fastest: what
    /// a GPU bake of the same voxels is tested against.
    pub fn densities(&self, grid: &Grid, voxels: VoxelBox) -> Vec<f32> {
        voxels.fill(grid, |p| self.coarse_density(p))
    }

    /// The coarse density at `p`: the densest cloud's there (what the bake holds).
    pub fn coarse_density(&self, p: Vec3) -> f32 {
        self.fields
            .iter()
            .map(|f| density_of_field(f.value(p), f.threshold(), self.params.edge))
            .fold(0.0, f32::max)
    }

    /// The density at `p`: the coarse density eroded (`erosion`).
    pub fn density(&self, p: Vec3) -> f32 {
        let coarse = self.coarse_density(p);
        self.erosion().erode(&self.params, coarse, p, self.lo.y)
    }

    /// The erosion's noise tiles (of the params' seed).
    pub fn erosion(&self) -> &Erosion {
        self.erosion.get_or_init(|| Erosion::new(self.params.seed))
    }

    /// The optical depth (coarse density x length) from `from` to `to` in `steps`
    /// midpoint steps.
    fn optical_depth(&self, from: Vec3, to: Vec3, steps: u32) -> f32 {
        let steps = steps.max(1);
        let dt = from.distance(to) / steps as f32;
        (0..steps)
            .map(|k| self.coarse_density(from.lerp(to, (k as f32 + 0.5) / steps as f32)))
            .sum::<f32>()
            * dt
    }

    /// The transmittance from `from` to `to` with an extinction `scale` times the
    /// medium's, in `steps` midpoint steps.
    pub fn transmittance(&self, from: Vec3, to: Vec3, steps: u32, scale: f32) -> f32 {
        (-self.params.extinction() * scale * self.optical_depth(from, to, steps)).exp()
    }

    /// `optical_depth` over the part of the segment inside the clouds' box.
    fn clipped_depth(&self, from: Vec3, to: Vec3, steps: u32) -> f32 {
        let length = from.distance(to);
        let direction = (to - from) / length.max(1e-12);
        match ray_box(from, direction, self.lo, self.hi) {
            Some((near, far)) if near < far.min(length) => self.optical_depth(
                from + direction * near,
                from + direction * far.min(length),
                steps,
            ),
            _ => 0.0,
        }
    }

    /// The optical depth (density times length) from `p` towards the sun, to the
    /// clouds' box.
    fn depth_to_sun(&self, p: Vec3) -> f32 {
        let sun = self.params.sun_direction;
        let Some((_, far)) = ray_box(p, sun, self.lo, self.hi) else {
            return 0.0;
        };
        self.optical_depth(p, p + sun * far, self.params.shadow_steps)
    }

    /// The light scattered towards the eye at `p`, per unit scattering, from the sun
    /// (with Wrenninge's octaves), the sky and `emitters`; `view` is the ray's
    /// direction.
    pub fn in_scattered(&self, p: Vec3, view: Vec3, emitters: &[Emitter]) -> Vec3 {
        let q = &self.params;
        let depth = self.depth_to_sun(p);
        let mut light = sun_and_sky(q, q.sun_direction.dot(view), depth);
        light += bake::emitted(q, emitters, p, |to| {
            self.optical_depth(p, to, q.shadow_steps)
        });
        light
    }

    /// The ground's radiance at `q` (on the ground plane), lit by the sun through the
    /// clouds, the sky and `emitters`.
    pub fn ground_radiance(&self, q: Vec3, emitters: &[Emitter]) -> Vec3 {
        let steps = self.params.shadow_steps;
        let bolt = bake::ground_bolt_light(&self.params, emitters, q, |a, b| {
            self.clipped_depth(a, b, steps)
        });
        let sun = q + self.params.sun_direction * 1e4;
        let t = (-self.params.extinction() * self.clipped_depth(q, sun, steps)).exp();
        ground_radiance(&self.params, bolt, t)
    }

    /// The ray from `origin` along the unit `direction` through the clouds, with its
    /// start jittered by `jitter` in [0, 1) of a step, ending on the ground if it
    /// meets it (then nothing shows through).
    pub fn march(
        &self,
        origin: Vec3,
        direction: Vec3,
        emitters: &[Emitter],
        jitter: f32,
    ) -> Radiance {
        let q = &self.params;
        let ground = q.ground_hit(origin, direction);
        let (mut light, mut transmittance) = (Vec3::ZERO, 1.0f32);
        if let Some((near, far)) = ray_box(origin, direction, self.lo, self.hi) {
            let far = ground.map_or(far, |g| far.min(g));
            let steps = q.steps.clamp(1, MAX_STEPS);
            let dt = (far - near).max(0.0) / steps as f32;
            for k in 0..steps {
                let t = near + (k as f32 + jitter) * dt;
                let p = origin + direction * t;
                let density = self.density(p);
                if density <= 0.0 {
                    continue;
                }
                let sigma_t = q.extinction() * density;
                let source = self.in_scattered(p, direction, emitters) * (q.sigma_s() * density);
                (light, transmittance) =
                    integrate_step((light, transmittance), source, sigma_t, dt);
                if transmittance < 1e-4 {
                    break;
                }
            }
        }
        if let Some(t) = ground {
            light += transmittance * self.ground_radiance(origin + direction * t, emitters);
            transmittance = 0.0;
        }
        Radiance {
            light,
            transmittance,
        }
    }
}

/// The sun's light (Wrenninge's octaves, for the cosine `cos` between the sun's
/// direction and the view's) and the sky's, at an optical depth `depth` towards the
/// sun, per unit scattering.
pub fn sun_and_sky(q: &VolumeParams, cos: f32, depth: f32) -> Vec3 {
    let mut light = Vec3::ZERO;
    let (mut a, mut b, mut c) = (1.0, 1.0, 1.0);
    for _ in 0..q.octaves.clamp(1, MAX_OCTAVES) {
        let phase = q.forward_share * henyey_greenstein(c * q.g_forward, cos)
            + (1.0 - q.forward_share) * henyey_greenstein(c * q.g_back, cos);
        light += q.sun * (b * phase * (-q.extinction() * a * depth).exp());
        a *= q.octave_extinction;
        b *= q.octave_scattering;
        c *= q.octave_phase;
    }
    light + q.sky * (ISOTROPIC * (-q.extinction() * 0.25 * depth).exp())
}

/// The ground's radiance for the bolts' irradiance `bolt` and the sun's transmittance
/// `sun` there: diffuse, the sun's cosine, and a sky term.
pub fn ground_radiance(q: &VolumeParams, bolt: Vec3, sun: f32) -> Vec3 {
    let cos = q.sun_direction.y.max(0.0);
    q.ground_albedo * ((q.sun * (sun * cos) + bolt) / std::f32::consts::PI + q.sky * SKY_ON_GROUND)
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
        let expected = (-params.extinction() * 0.6f32).exp();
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
        // No extinction: the light adds up, nothing is dimmed (no 0 / 0).
        let (light, t) = integrate_step((Vec3::ZERO, 1.0), source, 0.0, length);
        assert_eq!((light, t), (source * length, 1.0));
    }

    #[test]
    fn the_bake_samples_the_density_and_the_depth_towards_the_sun() {
        let clouds = [ball(FieldFunction::Wyvill, 1.0)];
        let volume = Volume::new(&clouds, VolumeParams::default());
        let baked = volume.bake(24).unwrap();
        let [w, h, d] = baked.grid.dims;
        assert_eq!(baked.density.len(), (w * h * d) as usize);
        for (i, &density) in baked.density.iter().enumerate() {
            let p = baked.grid.centre(baked.grid.at(i));
            assert_eq!(density, volume.coarse_density(p), "the coarse shape at {p}");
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
        let bolt = [Emitter::point(Vec3::new(0.0, -0.6, 0.0), Vec3::splat(40.0))];
        let dark = [Emitter {
            intensity: Vec3::ZERO,
            ..bolt[0]
        }];
        let at = |x: f32, lights: &[Emitter]| {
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

    fn strike() -> Vec<Emitter> {
        chords(
            &(0..12)
                .map(|k| {
                    let y = 0.5 - 0.15 * k as f32;
                    let x = 0.1 * (k as f32 * 1.7).sin();
                    (
                        Vec3::new(x, y, 0.1),
                        Vec3::new(0.1 * ((k + 1) as f32 * 1.7).sin(), y - 0.15, 0.1),
                        Vec3::splat(30.0),
                    )
                })
                .collect::<Vec<_>>(),
            6,
        )
    }

    #[test]
    fn the_bolt_light_bake_is_the_reference_at_its_voxels() {
        let clouds = [ball(FieldFunction::Wyvill, 1.5)];
        let params = VolumeParams {
            erosion: 0.0,
            shadow_steps: 16,
            ..VolumeParams::default()
        };
        let volume = Volume::new(&clouds, params);
        let baked = volume.bake(64).unwrap();
        let emitters = strike();
        let light = baked.bolt_light(&params, &emitters, 16);
        let mut worst = 0.0f32;
        for (i, l) in light.light.iter().enumerate() {
            let p = light.grid.centre(light.grid.at(i));
            let exact = bake::emitted(&params, &emitters, p, |to| {
                volume.optical_depth(p, to, params.shadow_steps)
            });
            let got = Vec3::new(l[0], l[1], l[2]);
            worst = worst.max(((got - exact).abs() / exact.max(Vec3::splat(1e-3))).max_element());
        }
        // The bake marches through the nearest voxels of the density, the
        // reference through the field itself.
        assert!(worst < 0.08, "relative difference {worst}");
        let none = baked.bolt_light(&params, &[], 16);
        assert!(none.light.iter().all(|l| *l == [0.0; 4]));
    }

    #[test]
    fn the_swept_depth_to_the_sun_is_the_march_through_the_bake() {
        // A saturated core, the sun at a slant: the sweep against a fine march of the
        // same baked density from each voxel, within a few percent inside the cloud.
        let clouds = [ball(FieldFunction::ModifiedWyvill, 3.0)];
        let params = VolumeParams {
            erosion: 0.0,
            edge: 0.8,
            sun_direction: Vec3::new(0.5, 0.8, -0.3).normalize(),
            ..VolumeParams::default()
        };
        let baked = Volume::new(&clouds, params).bake(40).unwrap();
        let far = (baked.grid.hi - baked.grid.lo).length();
        let (mut compared, mut worst) = (0, 0.0f32);
        for (i, &swept) in baked.sun_depth.iter().enumerate() {
            let p = baked.grid.centre(baked.grid.at(i));
            let marched = baked.optical_depth(p, p + params.sun_direction * far, 400);
            if baked.density[i] < 0.5 || marched < 0.5 {
                continue;
            }
            compared += 1;
            worst = worst.max((swept - marched).abs() / marched);
        }
        assert!(compared > 1000, "{compared} voxels compared");
        assert!(
            worst < 0.1,
            "the sweep and the march {worst} apart (relative)"
        );
    }

    #[test]
    fn empty_bricks_hold_no_density_within_a_voxel_of_them() {
        let clouds = [ball(FieldFunction::Wyvill, 1.0)];
        let baked = Volume::new(&clouds, VolumeParams::default())
            .bake(40)
            .unwrap();
        let (bricks, cells) = baked.occupancy();
        assert!(cells.contains(&0) && cells.contains(&1), "{cells:?}");
        let grid = baked.grid;
        for (i, &d) in baked.density.iter().enumerate() {
            if d <= 0.0 {
                continue;
            }
            let v = grid.at(i);
            // Every brick holding a voxel next to this one is marked.
            for dz in -1i32..=1 {
                for dy in -1i32..=1 {
                    for dx in -1i32..=1 {
                        let n = [v[0] as i32 + dx, v[1] as i32 + dy, v[2] as i32 + dz];
                        if (0..3).any(|a| n[a] < 0 || n[a] >= grid.dims[a] as i32) {
                            continue;
                        }
                        let b = n.map(|c| c as usize / BRICK as usize);
                        let cell = b[0] + bricks[0] as usize * (b[1] + bricks[1] as usize * b[2]);
                        assert_eq!(cells[cell], 1, "voxel {v:?}, neighbour {n:?}");
                    }
                }
            }
        }
    }

    #[test]
    fn a_rebake_after_an_edit_is_the_whole_bake() {
        let centre = Vec3::new(0.3, 0.1, 0.0);
        let mut cloud = ball(FieldFunction::Wyvill, 1.2);
        cloud.balls.push(Metaball {
            center: centre,
            radius: 0.6,
        });
        let before = [cloud.clone()];
        let params = VolumeParams::default();
        let baked = Volume::new(&before, params).bake(40).unwrap();
        // The second ball grows inside the first one's box: the grid stays.
        cloud.balls[1].radius = 0.7;
        let reach = Vec3::splat(cloud.function.support(0.7));
        let after = [cloud];
        let volume = Volume::new(&after, params);
        let whole = volume.bake(40).unwrap();
        assert_eq!(whole.grid, baked.grid);
        let partial = volume
            .rebake(&baked, (centre - reach, centre + reach), 40)
            .unwrap();
        assert_eq!(partial, whole);
        assert_ne!(partial.density, baked.density, "the edit changed voxels");
        // A ball that grows the box: a whole bake.
        let mut grown = after[0].clone();
        grown.balls[1].center.x = 3.0;
        let moved = [grown];
        let volume = Volume::new(&moved, params);
        let changed = (Vec3::splat(2.0), Vec3::splat(4.0));
        assert_eq!(volume.rebake(&baked, changed, 40), volume.bake(40));
    }

    #[test]
    fn the_ground_is_shadowed_under_the_cloud_and_lit_by_the_bolt() {
        let clouds = [ball(FieldFunction::Wyvill, 1.5)];
        let day = VolumeParams {
            erosion: 0.0,
            ground: Some(-3.0),
            sun_direction: Vec3::Y,
            ..VolumeParams::default()
        };
        let volume = Volume::new(&clouds, day);
        let under = volume.ground_radiance(Vec3::new(0.0, -3.0, 0.0), &[]);
        let open = volume.ground_radiance(Vec3::new(6.0, -3.0, 0.0), &[]);
        assert!(under.x < 0.5 * open.x, "a shadow: {under} against {open}");
        let night = VolumeParams {
            sun: Vec3::ZERO,
            sky: Vec3::ZERO,
            ..day
        };
        let dark = Volume::new(&clouds, night);
        let below = [Emitter {
            start: Vec3::new(0.0, -1.5, 0.0),
            end: Vec3::new(0.2, -2.9, 0.0),
            intensity: Vec3::splat(20.0),
        }];
        let near = dark.ground_radiance(Vec3::new(0.3, -3.0, 0.0), &below);
        let far = dark.ground_radiance(Vec3::new(4.0, -3.0, 0.0), &below);
        assert!(near.x > 4.0 * far.x && far.x > 0.0, "{near} {far}");
        // The map holds the same light at its texels.
        let map = dark.bake(48).unwrap().ground(&night, &below, -3.0);
        let n = map.size as usize;
        let (texel, at) = map
            .texels
            .iter()
            .enumerate()
            .map(|(i, t)| {
                let uv = (glam::Vec2::new((i % n) as f32, (i / n) as f32) + 0.5) / n as f32;
                let xz = map.lo + (map.hi - map.lo) * uv;
                (t, Vec3::new(xz.x, -3.0, xz.y))
            })
            .max_by(|a, b| a.0[0].total_cmp(&b.0[0]))
            .unwrap();
        let exact = dark.ground_radiance(at, &below) * std::f32::consts::PI / night.ground_albedo;
        assert!(
            (texel[0] - exact.x).abs() < 0.05 * exact.x,
            "the map's brightest texel {} against {}",
            texel[0],
            exact.x
        );
        assert_eq!(
            dark.ground_radiance(Vec3::new(0.3, -3.0, 0.0), &[]),
            Vec3::ZERO
        );
        // A ray down to the ground brings the ground back, and nothing shows through.
        let r = dark.march(Vec3::new(0.3, 5.0, 0.0), -Vec3::Y, &below, 0.5);
        assert_eq!(r.transmittance, 0.0);
    }
}
