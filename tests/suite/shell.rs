//! The program interface: meshes added and replaced while running are drawn and the
//! old ones destroyed after their frames without a device wait; a program declares
//! what it needs from the device, and a device without it is refused by name; a program sees input before the camera;
//! programs declare their own flags; a frame can record compute work before the
//! raster pass and a pass after it that loads the raster output, each timed by name;
//! a benchmark waits for a program's work off the frame thread before it measures.

use std::sync::{Arc, OnceLock};

use crate::support;

use frankenlab::logic::camera::SphericalCamera;
use frankenlab::logic::input::{InputEvent, Key, Script};
use frankenlab::logic::material::Material;
use frankenlab::logic::scene::{MeshId, ObjectId, Scene};
use frankenlab::programs::tower_show::{Ex2, GlowFlags};
use frankenlab::render::interface::check_fill;
use frankenlab::render::{Frame, GpuSetup, RasterPass, shaders};
use frankenlab::shell::benchmark::Benchmark;
use frankenlab::shell::context::Validation;
use frankenlab::shell::session::Session;
use frankenlab::shell::{InputContext, NoFlags, Program, Stage};
use glam::{Mat4, Vec3};
use gpu::{
    Access, Buffer, ComputePass, ComputePipeline, LoadOp, MemoryLocation, Resource, ShaderModule,
    vk,
};

const SIZE: u32 = 64;
const ORANGE: Vec3 = Vec3::new(1.0, 0.5, 0.0);

/// Nothing at first; a large orange sphere from 0.5 s; from 1 s the same object with
/// its mesh replaced by a small sphere; from 1.5 s the mesh is gone.
struct Growing {
    scene: Scene,
    sphere: Option<(MeshId, ObjectId)>,
    /// Swallows the Left arrow when set.
    keeps_left: bool,
    seen: Vec<InputEvent>,
    /// The device, kept at build time, and its count of released objects not yet
    /// destroyed, read each frame right after the raster pass recorded (while the
    /// frame's recording is open, so nothing it dropped can have been destroyed yet).
    device: OnceLock<Arc<gpu::Device>>,
    pending_while_recording: Vec<usize>,
}

impl Program for Growing {
    type Flags = NoFlags;
    type Gpu = RasterPass;
    const NAME: &'static str = "growing";
    const ABOUT: &'static str = "meshes added and replaced while running";

    fn new(_flags: NoFlags, _seed: u64) -> anyhow::Result<Self> {
        let mut scene = Scene::new(SphericalCamera::new(0.0, 0.0, 5.0));
        scene.clear_color = Vec3::ZERO;
        Ok(Self {
            scene,
            sphere: None,
            keeps_left: false,
            seen: Vec::new(),
            device: OnceLock::new(),
            pending_while_recording: Vec::new(),
        })
    }

    fn stage(&self) -> Stage {
        Stage::of(&self.scene)
    }

    fn build(&self, setup: &GpuSetup<'_>) -> anyhow::Result<RasterPass> {
        self.device.get_or_init(|| setup.device.clone());
        Ok(RasterPass::new(setup, &self.scene)?)
    }

    fn input(&mut self, event: &InputEvent, context: &InputContext) -> bool {
        assert_eq!((context.width, context.height), (SIZE, SIZE));
        self.seen.push(*event);
        self.keeps_left && matches!(event, InputEvent::KeyDown(Key::Left))
    }

    fn update(&mut self, time: f64) {
        match (time, self.sphere) {
            (t, None) if (0.5..1.5).contains(&t) => {
                let mesh = self.scene.add_mesh(mesh::uv_sphere(1.5, 24, 12).unwrap());
                let object = self
                    .scene
                    .add(mesh, Mat4::IDENTITY, Material::emissive(ORANGE));
                self.sphere = Some((mesh, object));
            }
            (t, Some((mesh, _))) if (1.0..1.5).contains(&t) => {
                let small = mesh::uv_sphere(0.3, 24, 12).unwrap();
                if self.scene.mesh(mesh).is_some_and(|m| m.version == 0) {
                    self.scene.replace_mesh(mesh, small);
                }
            }
            (t, Some((mesh, _))) if t >= 1.5 => {
                self.scene.remove_mesh(mesh);
            }
            _ => {}
        }
    }

    fn record(&mut self, pass: &mut RasterPass, frame: &mut Frame<'_>) -> anyhow::Result<()> {
        pass.record(frame, &self.scene)?;
        if let Some(device) = self.device.get() {
            self.pending_while_recording.push(device.pending_releases());
        }
        Ok(())
    }
}

fn orange(p: &image::Rgba<u8>) -> bool {
    p[0] > 200 && p[1] > 100 && p[2] < 40
}

#[test]
fn meshes_added_replaced_and_removed_while_running_are_drawn_as_they_are() {
    if !support::vulkan_available() {
        return;
    }
    let common = frankenlab::shell::cli::Common {
        fps: 4.0,
        frames: Some(8),
        ..support::headless(SIZE, SIZE)
    };
    let frames = support::render(support::program::<Growing>(0), &common);
    let centre = |i: usize| orange(frames[i].get_pixel(SIZE / 2, SIZE / 2));
    let off_centre = |i: usize| orange(frames[i].get_pixel(SIZE / 2 + 10, SIZE / 2));
    assert!(!centre(0) && !centre(1), "nothing before 0.5 s");
    assert!(centre(2) && off_centre(2), "the large sphere at 0.5 s");
    assert!(
        centre(4) && !off_centre(4),
        "the small sphere at 1 s, same object"
    );
    assert!(!centre(7), "the mesh and its object are gone at 1.75 s");

    // Whether the GPU has finished a frame by the next submission is up to the
    // driver, so the count is read while the replacing frame is still recording: the
    // buffers it dropped wait in the device's queue for that frame's submission.
    let (mut retired, mut while_recording) = (Vec::new(), Vec::new());
    support::animate(support::program::<Growing>(0), SIZE, SIZE, 8, 4.0, |h| {
        retired.push(h.frame_loop.pending_releases());
        while_recording.clone_from(&h.session.program.pending_while_recording);
    });
    assert!(
        while_recording.iter().any(|&r| r > 0),
        "the replaced buffers wait for their frames: {while_recording:?}"
    );
    assert_eq!(*retired.last().unwrap(), 0, "and are gone at the end");
}

/// Each frame removes its mesh and adds a new one, which takes the removed one's slot
/// in the scene: the old buffers must still wait for their frame (a regression: the
/// raster pass once dropped them at once, in flight).
struct Swapping {
    scene: Scene,
    mesh: Option<frankenlab::logic::scene::MeshId>,
}

impl Program for Swapping {
    type Flags = NoFlags;
    type Gpu = RasterPass;
    const NAME: &'static str = "swapping";
    const ABOUT: &'static str = "a mesh removed and another added every frame";

    fn new(_flags: NoFlags, _seed: u64) -> anyhow::Result<Self> {
        Ok(Self {
            scene: Scene::new(SphericalCamera::new(0.0, 0.0, 5.0)),
            mesh: None,
        })
    }

    fn stage(&self) -> Stage {
        Stage::of(&self.scene)
    }

    fn build(&self, setup: &GpuSetup<'_>) -> anyhow::Result<RasterPass> {
        Ok(RasterPass::new(setup, &self.scene)?)
    }

    fn update(&mut self, time: f64) {
        if let Some(old) = self.mesh.take() {
            self.scene.remove_mesh(old);
        }
        let radius = 0.5 + (time as f32).fract();
        let mesh = self.scene.add_mesh(mesh::uv_sphere(radius, 12, 6).unwrap());
        self.scene
            .add(mesh, Mat4::IDENTITY, Material::emissive(ORANGE));
        self.mesh = Some(mesh);
    }

    fn record(&mut self, pass: &mut RasterPass, frame: &mut Frame<'_>) -> anyhow::Result<()> {
        Ok(pass.record(frame, &self.scene)?)
    }
}

#[test]
fn a_mesh_removed_while_another_takes_its_slot_waits_for_its_frame() {
    if !support::vulkan_available() {
        return;
    }
    support::animate(support::program::<Swapping>(0), SIZE, SIZE, 6, 10.0, |_| {});
}

#[test]
fn the_program_sees_input_before_the_camera_and_can_keep_it() {
    let run = |keeps_left: bool| {
        let mut program = support::program::<Growing>(0);
        program.keeps_left = keeps_left;
        let script = Script::parse("0.1 down Left\n0.9 up Left", "test").unwrap();
        let mut session = Session::new(program, 0.0, script, true);
        session.advance_to(1.0, SIZE, SIZE);
        (session.camera_view(SIZE, SIZE), session.program.seen.len())
    };
    let (kept, seen) = run(true);
    let (passed, _) = run(false);
    let start = Session::new(support::program::<Growing>(0), 0.0, Script::default(), true)
        .camera_view(SIZE, SIZE);
    assert_eq!(seen, 2, "both events reached the program");
    assert_eq!(kept, start, "a kept key does not turn the camera");
    assert_ne!(passed, start, "a key the program leaves turns the camera");
}

#[test]
fn programs_declare_their_own_flags() {
    let parse = |args: &[&str]| {
        frankenlab::shell::cli::parse::<GlowFlags>(
            Ex2::NAME,
            Ex2::ABOUT,
            args.iter().map(|s| s.to_string()),
        )
    };
    let (common, flags) = parse(&["--level-seconds", "2.5", "--headless"]).unwrap();
    assert!(common.headless);
    assert_eq!(flags.level_seconds, 2.5);
    assert!(parse(&["--level-seconds", "0"]).is_err());
    assert!(parse(&["--level-seconds", "nan"]).is_err());
    assert!(parse(&["--bogus"]).is_err(), "unknown flags stay errors");
    let help = parse(&["--help"]).unwrap_err().to_string();
    assert!(help.contains("--level-seconds") && help.contains("--headless"));
}

/// A compute pass before the raster pass and a pass after it that loads the raster
/// output, each timed by name.
struct Passes {
    inner: Growing,
}

struct PassesGpu {
    raster: RasterPass,
    values: Buffer,
    pass: ComputePass,
    pipeline: ComputePipeline,
}

impl Program for Passes {
    type Flags = NoFlags;
    type Gpu = PassesGpu;
    const NAME: &'static str = "passes";
    const ABOUT: &'static str = "compute, raster and a load pass";

    fn new(flags: NoFlags, seed: u64) -> anyhow::Result<Self> {
        Ok(Self {
            inner: Growing::new(flags, seed)?,
        })
    }

    fn stage(&self) -> Stage {
        self.inner.stage()
    }

    fn build(&self, setup: &GpuSetup<'_>) -> anyhow::Result<PassesGpu> {
        let device = setup.device;
        let values = Buffer::new(
            device,
            "values",
            256 * 4,
            vk::BufferUsageFlags::STORAGE_BUFFER,
            MemoryLocation::GpuOnly,
        )?;
        let pass = ComputePass::new(device, check_fill::BINDINGS, 1, 12)?;
        let bound = Resource::Buffer(&values);
        pass.sets().write(0, check_fill::binding::VALUES, bound)?;
        let shader = ShaderModule::new(device, shaders::CHECK_FILL_COMP)?;
        Ok(PassesGpu {
            raster: self.inner.build(setup)?,
            pipeline: pass.pipeline(&shader, &[])?,
            pass,
            values,
        })
    }

    fn update(&mut self, time: f64) {
        self.inner.update(time);
    }

    fn record(&mut self, gpu: &mut PassesGpu, frame: &mut Frame<'_>) -> anyhow::Result<()> {
        let r = frame.recorder;
        frame.begin_pass("compute")?;
        // The previous frame's dispatch wrote the same buffer.
        r.buffer_barrier(&gpu.values, Access::ComputeWrite, Access::ComputeWrite);
        gpu.pass
            .dispatch(r, &gpu.pipeline, 0, &[256, 3, 0], [4, 1, 1])?;
        frame.end_pass()?;
        gpu.raster.record(frame, &self.inner.scene)?;
        frame.begin_pass("overlay")?;
        r.begin_rendering(
            frame.targets,
            frame.output,
            LoadOp::Load {
                output_from: gpu::ImageUse::ColorAttachment,
            },
        )?;
        r.end_rendering()?;
        frame.end_pass()?;
        Ok(())
    }
}

#[test]
fn compute_before_and_a_load_pass_after_the_raster_pass_are_timed_by_name() {
    if !support::vulkan_available() {
        return;
    }
    let common = frankenlab::shell::cli::Common {
        fps: 4.0,
        frames: Some(4),
        ..support::headless(SIZE, SIZE)
    };
    let frames = support::render(support::program::<Passes>(0), &common);
    assert!(
        orange(frames[2].get_pixel(SIZE / 2, SIZE / 2)),
        "the load pass keeps the raster output"
    );
    let mut bench = Benchmark::new(
        support::program::<Passes>(0),
        &common,
        Validation::Required,
        None,
        2,
    )
    .unwrap();
    bench.run(8).unwrap();
    if bench.headless().frame_loop.timed() {
        let names: Vec<_> = bench.samples.passes.keys().copied().collect();
        assert_eq!(names, ["compute", "overlay", "raster"]);
        assert!(bench.samples.passes.values().all(|v| v.len() == 6));
    }
    let log = bench.headless().validation_log();
    drop(bench);
    assert_eq!(log.count(), 0, "{:#?}", log.messages());
}

/// Asks the device for more shared memory and push constants than any has, and for
/// subgroup votes (which ex1 does not need).
struct Greedy(Growing);

impl Program for Greedy {
    type Flags = NoFlags;
    type Gpu = RasterPass;
    const NAME: &'static str = "greedy";
    const ABOUT: &'static str = "needs more than any device has";
    const REQUIREMENTS: gpu::Requirements = RasterPass::REQUIREMENTS.and(gpu::Requirements {
        features: gpu::Features::of(&[gpu::Feature::ComputeSubgroupVote]),
        limits: gpu::Limits {
            max_compute_shared_memory: u32::MAX,
            max_push_constants_size: u32::MAX,
            ..gpu::Limits::NONE
        },
    });

    fn new(flags: NoFlags, seed: u64) -> anyhow::Result<Self> {
        Growing::new(flags, seed).map(Self)
    }

    fn stage(&self) -> Stage {
        self.0.stage()
    }

    fn build(&self, setup: &GpuSetup<'_>) -> anyhow::Result<RasterPass> {
        self.0.build(setup)
    }

    fn record(&mut self, pass: &mut RasterPass, frame: &mut Frame<'_>) -> anyhow::Result<()> {
        self.0.record(pass, frame)
    }
}

#[test]
fn a_device_that_lacks_what_a_program_needs_is_refused_naming_all_of_it() {
    if !support::vulkan_available() {
        return;
    }
    let common = support::headless(SIZE, SIZE);
    let error = frankenlab::shell::run::run_program(support::program::<Greedy>(0), &common)
        .expect_err("no device has u32::MAX bytes of shared memory");
    let message = format!("{error:#}");
    assert!(message.starts_with("greedy cannot run on "), "{message}");
    assert!(message.contains("maxComputeSharedMemorySize of at least 4294967295"));
    assert!(message.contains("maxPushConstantsSize of at least 4294967295"));
    assert_eq!(frankenlab::shell::run::exit_code(&error), 2);
}

/// The exercises ask for no subgroup operations (only raytrace's tiles use them), so
/// they run on a device without them.
#[test]
fn only_the_raytracer_needs_subgroup_votes() {
    use frankenlab::render::bolt_trace::BoltTracer;
    let vote = gpu::Feature::ComputeSubgroupVote;
    assert!(
        !frankenlab::programs::towers::Ex1::REQUIREMENTS
            .features
            .contains(vote)
    );
    assert!(!Ex2::REQUIREMENTS.features.contains(vote));
    assert!(BoltTracer::REQUIREMENTS.features.contains(vote));
    let no_subgroups = gpu::Offer {
        features: gpu::Features::of(&[gpu::Feature::FillModeNonSolid]),
        ..gpu::Offer::default()
    };
    assert!(
        frankenlab::programs::towers::Ex1::REQUIREMENTS
            .missing(&no_subgroups)
            .is_empty()
    );
    assert_eq!(
        BoltTracer::REQUIREMENTS.missing(&no_subgroups),
        ["subgroup basic and vote operations in compute"]
    );
}

/// Off-frame work that lands after its fifth frame: `working` until then.
struct Busy {
    inner: Growing,
    updates: u32,
}

impl Program for Busy {
    type Flags = NoFlags;
    type Gpu = RasterPass;
    const NAME: &'static str = "busy";
    const ABOUT: &'static str = "work under way for five frames";

    fn new(flags: NoFlags, seed: u64) -> anyhow::Result<Self> {
        Ok(Self {
            inner: Growing::new(flags, seed)?,
            updates: 0,
        })
    }

    fn stage(&self) -> Stage {
        self.inner.stage()
    }

    fn working(&self) -> bool {
        self.updates < 5
    }

    fn update(&mut self, time: f64) {
        self.updates += 1;
        self.inner.update(time);
    }

    fn build(&self, setup: &GpuSetup<'_>) -> anyhow::Result<RasterPass> {
        self.inner.build(setup)
    }

    fn record(&mut self, pass: &mut RasterPass, frame: &mut Frame<'_>) -> anyhow::Result<()> {
        self.inner.record(pass, frame)
    }
}

#[test]
fn a_benchmark_measures_only_frames_after_the_programs_work_has_landed() {
    if !support::vulkan_available() {
        return;
    }
    let common = support::headless(SIZE, SIZE);
    let mut bench = Benchmark::new(
        support::program::<Busy>(0),
        &common,
        Validation::Required,
        None,
        2,
    )
    .unwrap();
    let settled = bench.settle().unwrap();
    assert!(!bench.headless().session.program.working());
    assert!((1..=5).contains(&settled), "{settled} unmeasured frames");
    bench.run(8).unwrap();
    assert_eq!(
        bench.samples.wall.len(),
        6,
        "8 frames after the settling ones, 2 of them warm-up"
    );
    assert!(bench.headless().session.program.updates >= 5 + 8);
    let log = bench.headless().validation_log();
    drop(bench);
    assert_eq!(log.count(), 0, "{:#?}", log.messages());
}
