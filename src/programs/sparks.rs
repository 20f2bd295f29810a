//! ex5a, ex5b and ex5c: two pewter spheres on blue-plastic cylinders that pulse to
//! bright blue every 3 s, on the green plane, with a spark between the spheres drawn
//! as lines. ex5a: a single-channel spark regenerated every 0.25 s; ex5b: a branching
//! spark, every 0.25 s; ex5c: the branching spark on for a random time in
//! [0.25, 0.5] s, then off for a random time in the same range, and so on,
//! regenerated every 0.2 s while on. Every spark is a function of (seed, time).

use std::f64::consts::TAU;
use std::marker::PhantomData;

use glam::{Mat4, Vec3};
use lightning::{Bolt, BranchingParams, SparkParams};
use mesh::LineVertex;

use crate::logic::camera::SphericalCamera;
use crate::logic::input::{InputEvent, Key};
use crate::logic::light::PointLight;
use crate::logic::material::palette;
use crate::logic::random::SplitMix64;
use crate::logic::scene::{ObjectId, Scene};
use crate::render::spark_glow::{GlowBolt, GlowTo, Glowed, SPARK_CHANNEL, SPARK_GLOW, SparkGlow};
use crate::render::{Frame, GpuSetup, RasterPass};
use crate::shell::{InputContext, Program, Stage};

pub const SPHERE_RADIUS: f32 = 0.45;
pub const POST_RADIUS: f32 = 0.28;
pub const POST_HEIGHT: f32 = 1.6;
pub const HALF_GAP: f32 = 1.3;
pub const PULSE_SECONDS: f64 = 3.0;
/// The spark's colour: a hot blue-white.
pub const SPARK_COLOR: Vec3 = Vec3::new(0.85, 0.9, 1.0);
pub const BRIGHT_BLUE: Vec3 = Vec3::new(0.1, 0.3, 1.0);

/// The spheres' centres.
pub fn sphere_centres() -> [Vec3; 2] {
    let y = POST_HEIGHT + SPHERE_RADIUS * 0.8;
    [Vec3::new(-HALF_GAP, y, 0.0), Vec3::new(HALF_GAP, y, 0.0)]
}

/// The spark's ends: the points of the two spheres that face each other.
pub fn spark_ends() -> (Vec3, Vec3) {
    let [a, b] = sphere_centres();
    let towards = (b - a).normalize();
    (a + towards * SPHERE_RADIUS, b - towards * SPHERE_RADIUS)
}

/// The posts' glow, 0 to 1: fades in and out once every 3 s.
pub fn pulse(t: f64) -> f32 {
    (0.5 - 0.5 * (TAU * t / PULSE_SECONDS).cos()) as f32
}

/// ex5c's on/off schedule: alternating on and off spans, each uniform in [0.25, 0.5] s.
/// Time is cut into blocks of `BLOCK` seconds, each starting with an on span and made
/// of an even number of spans from its own generator, so finding the span at any time
/// costs the same (one block's spans), however late the time.
#[derive(Clone, Debug)]
pub struct OnOff {
    seed: u64,
}

impl OnOff {
    pub const MIN: f64 = 0.25;
    pub const MAX: f64 = 0.5;
    /// Seconds in one block of spans.
    pub const BLOCK: f64 = 60.0;

    pub fn new(seed: u64) -> Self {
        Self { seed }
    }

    /// The spans of block `block`, in order: they alternate on and off, starting on,
    /// and fill exactly `BLOCK` seconds. Uniform draws while more than 1.5 s are left;
    /// the rest is cut into three or four equal spans, whichever makes the count even.
    fn spans(&self, block: u64) -> Vec<f64> {
        let mut rng =
            SplitMix64::new(self.seed ^ 0x5EED_0FF5 ^ block.wrapping_mul(0x9E37_79B9_7F4A_7C15));
        let mut spans = Vec::new();
        let mut left = Self::BLOCK;
        while left > 1.5 {
            let u = (rng.next_u64() >> 11) as f64 / (1u64 << 53) as f64;
            let span = Self::MIN + (Self::MAX - Self::MIN) * u;
            spans.push(span);
            left -= span;
        }
        // 1.0 <= left <= 1.5: three spans of left / 3 or four of left / 4 both lie in
        // [0.25, 0.5].
        let tail: u32 = if spans.len() % 2 == 0 { 4 } else { 3 };
        spans.extend(std::iter::repeat_n(left / f64::from(tail), tail as usize));
        spans
    }

    /// `Some(start of the current on span)` when the spark is on at `t`.
    pub fn on_since(&self, t: f64) -> Option<f64> {
        let t = t.max(0.0);
        let block = (t / Self::BLOCK).floor();
        let mut start = block * Self::BLOCK;
        for (index, span) in self.spans(block as u64).into_iter().enumerate() {
            if t < start + span {
                return (index % 2 == 0).then_some(start);
            }
            start += span;
        }
        // Rounding at the block's very end: the next block starts on.
        Some(start)
    }
}

#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum SparkKind {
    /// ex5a.
    Single,
    /// ex5b.
    Branching,
    /// ex5c.
    Blinking,
}

/// Which model grows the sparks.
#[derive(Clone, Copy, Debug, PartialEq, Eq, clap::ValueEnum)]
pub enum SparkModel {
    /// The exercises' random walks (the targeted spark, the branching spark)
    Walk,
    /// The dielectric breakdown model: from one sphere to the other on a grid of
    /// [`DBM_GRID`] cells (ex5a keeps the main channel only)
    Dbm,
}

/// The grid of ex5's DBM sparks, cells along the longest side.
pub const DBM_GRID: u32 = 40;

pub struct SparkShow {
    kind: SparkKind,
    pub spark: SparkParams,
    pub branching: BranchingParams,
    /// The DBM's parameters when the sparks use it.
    pub dbm: Option<lightning::dbm::DbmParams>,
    seed: u64,
    pub scene: Scene,
    posts: Vec<ObjectId>,
    /// The spark shown and which regeneration it belongs to.
    current: Option<(u64, Bolt)>,
    /// Sparks not drawn because they went over their segment budget (the first is
    /// reported on stderr).
    pub skipped: u32,
}

impl SparkShow {
    pub fn new(kind: SparkKind, seed: u64) -> anyhow::Result<Self> {
        Self::with_model(kind, SparkModel::Walk, seed)
    }

    pub fn with_model(kind: SparkKind, model: SparkModel, seed: u64) -> anyhow::Result<Self> {
        let (start, end) = spark_ends();
        let spark = SparkParams {
            start,
            end,
            max_angle_deg: 60.0,
            mean_length: 0.01,
            ..SparkParams::default()
        };
        let branching = BranchingParams {
            spark: SparkParams {
                mean_length: 0.1,
                ..spark
            },
            ..BranchingParams::default()
        };
        spark.validate()?;
        branching.validate()?;
        let mut scene = Scene::new(SphericalCamera::new(0.0, 0.22, 8.0));
        scene.lights.movable = SphericalCamera::new(0.6, 0.7, 5.0);
        let plane = scene.add_mesh(mesh::plane(12.0, 24)?);
        let post = scene.add_mesh(
            mesh::PartialCylinder::full(POST_RADIUS, POST_HEIGHT, 32, 4, mesh::Axis::Y).build()?,
        );
        let sphere = scene.add_mesh(mesh::uv_sphere(SPHERE_RADIUS, 40, 20)?);
        scene.add(plane, Mat4::IDENTITY, palette::DULL_GREEN);
        let mut posts = Vec::new();
        for centre in sphere_centres() {
            posts.push(scene.add(
                post,
                Mat4::from_translation(Vec3::new(centre.x, 0.0, centre.z)),
                palette::BLUE_PLASTIC,
            ));
            scene.add(sphere, Mat4::from_translation(centre), palette::PEWTER);
        }
        let dbm = (model == SparkModel::Dbm).then(|| {
            let [_, far] = sphere_centres();
            lightning::dbm::DbmParams {
                start: lightning::dbm::Start::Point(start),
                target: lightning::dbm::Shape::Sphere {
                    centre: far,
                    radius: SPHERE_RADIUS,
                },
                grid: DBM_GRID,
                eta: 2.5,
                radius: spark.radius,
                min_branch_cells: if kind == SparkKind::Single {
                    usize::MAX
                } else {
                    3
                },
                ..lightning::dbm::DbmParams::default()
            }
        });
        if let Some(params) = &dbm {
            params.validate()?;
        }
        Ok(Self {
            kind,
            spark,
            branching,
            dbm,
            seed,
            scene,
            posts,
            current: None,
            skipped: 0,
        })
    }

    /// Which spark is showing at `t`: a number that changes at each regeneration, or
    /// `None` while ex5c's spark is off.
    pub fn spark_number(&self, t: f64) -> Option<u64> {
        match self.kind {
            SparkKind::Single | SparkKind::Branching => Some((t / 0.25).floor() as u64),
            SparkKind::Blinking => {
                let since = OnOff::new(self.seed).on_since(t)?;
                // Distinct for each on span and each 0.2 s within it.
                Some(((since * 1000.0).round() as u64) << 16 | ((t - since) / 0.2).floor() as u64)
            }
        }
    }

    /// The bolt showing at `t`, if any.
    pub fn bolt_at(&self, t: f64) -> anyhow::Result<Option<Bolt>> {
        let Some(number) = self.spark_number(t) else {
            return Ok(None);
        };
        let seed =
            SplitMix64::new(self.seed ^ number.wrapping_mul(0x9E37_79B9_7F4A_7C15)).next_u64();
        if let Some(params) = &self.dbm {
            return Ok(Some(lightning::dbm::dbm(params, seed)?.bolt));
        }
        Ok(Some(match self.kind {
            SparkKind::Single => lightning::spark(&self.spark, seed)?,
            SparkKind::Branching | SparkKind::Blinking => {
                lightning::branching(&self.branching, seed)?
            }
        }))
    }
}

impl SparkShow {
    /// Moves the posts' pulse and the spark to time `time`.
    pub fn show(&mut self, time: f64) {
        let glow = pulse(time);
        for &post in &self.posts {
            if let Some(object) = self.scene.object_mut(post) {
                object.material.emission = BRIGHT_BLUE * glow;
            }
        }
        let number = self.spark_number(time);
        if number != self.current.as_ref().map(|(n, _)| *n) {
            // Parameters were validated in new(); a budget error shows no spark, and
            // says so once.
            self.current = match (number, self.bolt_at(time)) {
                (Some(n), Ok(Some(bolt))) => Some((n, bolt)),
                (_, Err(e)) => {
                    self.skipped += 1;
                    if self.skipped == 1 {
                        crate::shell::stdout::note(format_args!(
                            "{:?} spark: not drawn, and later ones like it will not be: {e:#}",
                            self.kind
                        ));
                    }
                    None
                }
                _ => None,
            };
        }
        self.scene.lines.clear();
        if let Some((_, bolt)) = &self.current {
            let color = SPARK_COLOR.to_array();
            for s in &bolt.segments {
                self.scene.lines.push(LineVertex {
                    position: s.start.to_array(),
                    color,
                });
                self.scene.lines.push(LineVertex {
                    position: s.end.to_array(),
                    color,
                });
            }
        }
    }
}

/// The most points of a spark that light the scene while the glow is on: as many as
/// the frame's uniforms hold.
pub const SPARK_LIGHTS: usize = crate::render::uniforms::MAX_SPARK_LIGHTS;
/// Each spark light's strength (it falls off as 1 / (1 + d^2)).
pub const SPARK_LIGHT_POWER: f32 = 0.35;
/// How often the spark's light flickers, per second.
pub const FLICKERS_PER_SECOND: f64 = 30.0;

impl SparkShow {
    /// The spark showing now, if any.
    pub fn bolt(&self) -> Option<&Bolt> {
        self.current.as_ref().map(|(_, b)| b)
    }

    /// Up to `SPARK_LIGHTS` points spread along the spark (main channel first), each
    /// flickering with (seed, time): the spark lighting the scene.
    pub fn spark_lights(&self, time: f64) -> Vec<PointLight> {
        let Some(bolt) = self.bolt() else {
            return Vec::new();
        };
        let n = bolt.segments.len();
        let count = n.min(SPARK_LIGHTS);
        let bucket = (time * FLICKERS_PER_SECOND).floor() / FLICKERS_PER_SECOND;
        let mut rng = SplitMix64::at_time(self.seed ^ 0xF11C_4E55, bucket);
        (0..count)
            .map(|k| {
                let s = &bolt.segments[k * n / count];
                let flicker = 0.55 + 0.45 * (rng.next_u64() >> 40) as f32 / (1u64 << 24) as f32;
                PointLight {
                    position: (s.start + s.end) * 0.5,
                    color: SPARK_COLOR * SPARK_LIGHT_POWER * flicker,
                }
            })
            .collect()
    }

    /// The spark as the glow pass sees it.
    pub fn trace_segments(&self) -> Vec<raytrace::TraceSegment> {
        self.bolt()
            .map_or_else(Vec::new, |b| raytrace::segments_of([b], None))
    }
}

/// ex5a to ex5c's own flag.
#[derive(clap::Args, Clone, Debug, PartialEq)]
pub struct SparkFlags {
    /// Start with the compute glow on (G toggles it)
    #[arg(long)]
    pub glow: bool,
    /// What grows the sparks
    #[arg(long, value_enum, default_value_t = SparkModel::Walk)]
    pub model: SparkModel,
}

/// What sets ex5a, ex5b and ex5c apart: name, summary and spark.
pub trait SparkVariant {
    const NAME: &'static str;
    const ABOUT: &'static str;
    const KIND: SparkKind;
}

/// A spark show as a program; `Ex5a`, `Ex5b` and `Ex5c` name its three variants.
/// G toggles the paper's glow, computed over the raster frame, with the spark
/// lighting the scene.
pub struct SparkProgram<V> {
    pub show: SparkShow,
    pub glow: bool,
    /// Frames drawn without the glow because its lists did not fit (said once).
    glow_left_out: u64,
    variant: PhantomData<V>,
}

/// The raster pass and the glow pass.
pub struct SparkGpu {
    pub raster: RasterPass,
    pub glow: SparkGlow,
}

impl<V: SparkVariant> Program for SparkProgram<V> {
    type Flags = SparkFlags;
    type Gpu = SparkGpu;
    const NAME: &'static str = V::NAME;
    const ABOUT: &'static str = V::ABOUT;

    fn new(flags: SparkFlags, seed: u64) -> anyhow::Result<Self> {
        Ok(Self {
            show: SparkShow::with_model(V::KIND, flags.model, seed)?,
            glow: flags.glow,
            glow_left_out: 0,
            variant: PhantomData,
        })
    }

    fn stage(&self) -> Stage {
        Stage::of(&self.show.scene)
    }

    fn build(&self, setup: &GpuSetup<'_>) -> anyhow::Result<SparkGpu> {
        Ok(SparkGpu {
            raster: RasterPass::new(setup, &self.show.scene)?,
            glow: SparkGlow::new(setup)?,
        })
    }

    fn input(&mut self, event: &InputEvent, _context: &InputContext) -> bool {
        match event {
            InputEvent::KeyDown(Key::G) => {
                self.glow = !self.glow;
                true
            }
            _ => false,
        }
    }

    fn update(&mut self, time: f64) {
        self.show.show(time);
        self.show.scene.spark_lights = if self.glow {
            self.show.spark_lights(time)
        } else {
            Vec::new()
        };
    }

    fn record(&mut self, gpu: &mut SparkGpu, frame: &mut Frame<'_>) -> anyhow::Result<()> {
        gpu.raster.record(frame, &self.show.scene)?;
        if self.glow
            && let Glowed::LeftOut(why) = gpu.glow.record(
                frame,
                &[GlowBolt {
                    segments: self.show.trace_segments(),
                    channel: SPARK_CHANNEL,
                    glow: SPARK_GLOW,
                }],
                GlowTo::Frame,
            )?
        {
            self.glow_left_out += 1;
            if self.glow_left_out == 1 {
                crate::shell::stdout::note(format_args!(
                    "{}: the glow is left out of this frame, and of later ones like it: {why}",
                    V::NAME
                ));
            }
        }
        Ok(())
    }
}

pub struct Single;
pub struct Branching;
pub struct Blinking;

impl SparkVariant for Single {
    const NAME: &'static str = "ex5a";
    const ABOUT: &'static str =
        "A spark between two spheres on pulsing posts, regenerated every 0.25 s";
    const KIND: SparkKind = SparkKind::Single;
}

impl SparkVariant for Branching {
    const NAME: &'static str = "ex5b";
    const ABOUT: &'static str = "A branching spark between two spheres, regenerated every 0.25 s";
    const KIND: SparkKind = SparkKind::Branching;
}

impl SparkVariant for Blinking {
    const NAME: &'static str = "ex5c";
    const ABOUT: &'static str =
        "The branching spark switching on and off at random, regenerated every 0.2 s while on";
    const KIND: SparkKind = SparkKind::Blinking;
}

pub type Ex5a = SparkProgram<Single>;
pub type Ex5b = SparkProgram<Branching>;
pub type Ex5c = SparkProgram<Blinking>;

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_pulse_peaks_every_three_seconds() {
        assert!(pulse(0.0) < 1e-6 && pulse(3.0) < 1e-6 && pulse(6.0) < 1e-6);
        assert!((pulse(1.5) - 1.0).abs() < 1e-6);
    }

    #[test]
    fn on_and_off_spans_alternate_within_bounds() {
        let schedule = OnOff::new(4);
        let mut t = 0.0;
        let mut state = schedule.on_since(0.0).is_some();
        assert!(state, "starts on");
        let mut since = 0.0;
        let mut spans = Vec::new();
        while t < 30.0 {
            t += 0.001;
            let now = schedule.on_since(t).is_some();
            if now != state {
                spans.push(t - since);
                since = t;
                state = now;
            }
        }
        assert!(spans.len() > 50);
        for span in spans {
            assert!((0.249..=0.502).contains(&span), "span {span}");
        }
    }

    #[test]
    fn the_schedule_holds_across_blocks_and_costs_the_same_late() {
        let schedule = OnOff::new(9);
        for block in 0..20 {
            let spans = schedule.spans(block);
            assert_eq!(
                spans.len() % 2,
                0,
                "block {block} ends off, the next starts on"
            );
            assert!((spans.iter().sum::<f64>() - OnOff::BLOCK).abs() < 1e-9);
            assert!(
                spans
                    .iter()
                    .all(|s| (OnOff::MIN - 1e-12..=OnOff::MAX + 1e-12).contains(s))
            );
        }
        assert_eq!(schedule.on_since(60.0), Some(60.0), "each block starts on");
        let started = std::time::Instant::now();
        for t in [1e9, 1e16, 1e300, f64::MAX] {
            let _ = schedule.on_since(t);
        }
        assert!(started.elapsed() < std::time::Duration::from_secs(1));
    }

    #[test]
    fn sparks_regenerate_on_schedule() {
        let a = SparkShow::new(SparkKind::Single, 1).unwrap();
        assert_eq!(a.spark_number(0.1), a.spark_number(0.24));
        assert_ne!(a.spark_number(0.24), a.spark_number(0.26));
        let c = SparkShow::new(SparkKind::Blinking, 1).unwrap();
        let since = OnOff::new(1).on_since(0.0).unwrap();
        assert_eq!(c.spark_number(since + 0.05), c.spark_number(since + 0.15));
        assert_ne!(c.spark_number(since + 0.15), c.spark_number(since + 0.21));
    }

    #[test]
    fn sparks_over_budget_are_counted_and_the_show_goes_on() {
        let mut show = SparkShow::new(SparkKind::Branching, 3).unwrap();
        show.branching.spark.budget = 5;
        for i in 0..8 {
            show.show(f64::from(i) * 0.25);
        }
        assert_eq!(show.skipped, 8, "each regeneration went over the budget");
        assert!(show.scene.lines.is_empty());
        show.branching.spark.budget = lightning::DEFAULT_BUDGET;
        show.show(2.5);
        assert!(!show.scene.lines.is_empty(), "sparks return once they fit");
    }

    #[test]
    fn the_spark_joins_the_spheres() {
        let show = SparkShow::new(SparkKind::Single, 2).unwrap();
        let bolt = show.bolt_at(0.3).unwrap().unwrap();
        let (a, b) = spark_ends();
        assert_eq!(bolt.segments[0].start, a);
        assert_eq!(bolt.segments.last().unwrap().end, b);
    }

    #[test]
    fn dbm_sparks_run_from_sphere_to_sphere() {
        let [_, far] = sphere_centres();
        let (start, _) = spark_ends();
        for kind in [SparkKind::Single, SparkKind::Branching] {
            let show = SparkShow::with_model(kind, SparkModel::Dbm, 5).unwrap();
            let bolt = show.bolt_at(0.1).unwrap().unwrap();
            let main = bolt.main_channel();
            assert_eq!(main[0].start, start);
            let end = main.last().unwrap().end;
            assert!(
                (end.distance(far) - SPHERE_RADIUS).abs() < 1e-4,
                "{kind:?}: {end}"
            );
            if kind == SparkKind::Single {
                assert_eq!(bolt.segments.len(), main.len(), "ex5a keeps one channel");
            }
            assert_eq!(
                Some(bolt),
                show.bolt_at(0.2).unwrap(),
                "one spark a quarter second"
            );
        }
    }
}
