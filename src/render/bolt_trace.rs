//! The lightning paper's renderer as a compute pass (`shaders/raytrace.comp`): the
//! segments and their screen-tile and band lists go to storage buffers, the light pool
//! and the scene's primitives to uniform buffers, up to three dispatches shade every
//! pixel (a workgroup of 8 x 8 invocations per 16 x 16 tile, four pixels an
//! invocation, segments staged in shared memory: first the tiles that segments reach,
//! then, with the segment loop left out, those that see a primitive, then the rest,
//! stored black unshaded), and the packed pixels come back to the host.
//! `raytrace::render` on the CPU is its reference.

use std::cell::RefCell;
use std::collections::HashMap;
use std::rc::Rc;
use std::sync::Arc;

use gpu::{
    Access, Buffer, ComputePass, ComputePipeline, Device, FrameBuffer, MemoryLocation, Resource,
    ShaderModule, TimestampQueries, vk,
};
use raytrace::{Method, RenderParams, TILE, TraceSegment, count_entries};

pub use super::bolt_plan::MAX_GPU_PRIMITIVES;
use super::bolt_plan::{Plan, plan};
use super::interface::common::Segment;
use super::interface::raytrace::{
    BAND, BINDINGS, BRUTE_FORCE, EMPTY, NO_SEGMENTS, Params, Primitive, binding,
};
use super::shaders;

/// An image rendered on the GPU.
pub struct Traced {
    /// Tightly packed RGB8, top row first.
    pub rgb: Vec<u8>,
    /// GPU time of the dispatch, where the device has timestamps.
    pub gpu_ms: Option<f64>,
    /// Pixel-segment pairs the bands list (brute force: pixels x segments): what a
    /// device whose subgroups are rows of the workgroup visits, as lavapipe's are;
    /// one with wider subgroups visits its tiles' lists.
    pub pairs: u64,
}

/// The buffers a render fills, kept from one render to the next and grown when a
/// render needs more (slot 0 of each `FrameBuffer`: a render waits for its own
/// submission, so the next one may write them).
///
/// The parameters (`PARAMS`), the light pool (`LIGHT_POOL`) and the primitives
/// (`PRIMITIVES`) are uniform buffers, not storage buffers: lavapipe reads a storage
/// buffer one lane at a time with a bounds check per lane, even at an index every lane
/// shares, and it reads a uniform buffer in straight-line code (docs/PERFORMANCE.md
/// has what the two uniform blocks saved).
struct Buffers {
    params: FrameBuffer<Params>,
    segments: FrameBuffer<Segment>,
    offsets: FrameBuffer<u32>,
    indices: FrameBuffer<u32>,
    light_pool: FrameBuffer<u32>,
    primitives: FrameBuffer<Primitive>,
    order: FrameBuffer<u32>,
    /// The packed pixels, read back.
    pixels: Option<Buffer>,
    timestamps: Option<TimestampQueries>,
}

impl Buffers {
    fn new(device: &Arc<Device>) -> gpu::Result<Self> {
        let storage = vk::BufferUsageFlags::STORAGE_BUFFER;
        let uniform = vk::BufferUsageFlags::UNIFORM_BUFFER;
        Ok(Self {
            params: FrameBuffer::new(device, "raytrace params", uniform, 1),
            segments: FrameBuffer::new(device, "segments", storage, 1),
            offsets: FrameBuffer::new(device, "tile offsets", storage, 1),
            indices: FrameBuffer::new(device, "tile indices", storage, 1),
            light_pool: FrameBuffer::new(device, "light pool", uniform, 1),
            primitives: FrameBuffer::new(device, "primitives", uniform, 1),
            order: FrameBuffer::new(device, "tile order", storage, 1),
            pixels: None,
            timestamps: TimestampQueries::new(device, 2)?,
        })
    }
}

pub struct BoltTracer {
    device: Arc<Device>,
    shader: ShaderModule,
    /// A pipeline for each count of spheres, planes and boxes and each set of flags met
    /// so far (the shader takes them as specialization constants, so that lavapipe,
    /// which runs both sides of every branch, runs only the code a render needs), each
    /// warmed up when made.
    pipelines: RefCell<HashMap<[u32; 4], Rc<ComputePipeline>>>,
    /// One descriptor set; push constants: the dispatch's first tile in the tile
    /// order, and how many.
    pass: ComputePass,
    buffers: RefCell<Buffers>,
}

impl BoltTracer {
    /// The tile shader waits on subgroup barriers and asks whether its subgroup is
    /// one row of the workgroup (`subgroupAllEqual`).
    pub const REQUIREMENTS: gpu::Requirements = gpu::Requirements {
        features: gpu::Features::of(&[gpu::Feature::ComputeSubgroupVote]),
        limits: gpu::Limits::NONE,
    };

    /// Builds the pipeline for the paper's scene and runs it once on a tiny image:
    /// lavapipe compiles a shader on its first dispatch, and that is kept out of the
    /// timed renders (other scenes' pipelines are made and warmed on first use).
    pub fn new(device: &Arc<Device>) -> anyhow::Result<Self> {
        let tracer = Self {
            device: device.clone(),
            shader: ShaderModule::new(device, shaders::RAYTRACE_COMP)?,
            pipelines: RefCell::default(),
            pass: ComputePass::new(device, BINDINGS, 1, 8)?,
            buffers: RefCell::new(Buffers::new(device)?),
        };
        let camera = raytrace::Camera {
            eye: glam::Vec3::Z,
            target: glam::Vec3::ZERO,
            up: glam::Vec3::Y,
            fovy_deg: 45.0,
        };
        let mut warm = RenderParams::new(16, 16, camera);
        warm.scene = Some(raytrace::Scene::paper());
        let point = TraceSegment::new(glam::Vec3::ZERO, glam::Vec3::Y, 0.01);
        tracer.render(&warm, &[point], Method::Tiled)?;
        Ok(tracer)
    }

    /// The pipeline for `constants` (spheres, planes, boxes and flags), made the first
    /// time and then warmed up on a 16 x 16 render of the same scene that dispatches
    /// it, so that lavapipe's compile on first use stays out of the timed render.
    fn pipeline(
        &self,
        constants: [u32; 4],
        params: &RenderParams,
        segments: &[TraceSegment],
    ) -> anyhow::Result<Rc<ComputePipeline>> {
        if let Some(pipeline) = self.pipelines.borrow().get(&constants) {
            return Ok(pipeline.clone());
        }
        let pipeline = Rc::new(self.pass.pipeline(&self.shader, &constants)?);
        self.pipelines
            .borrow_mut()
            .insert(constants, pipeline.clone());
        let tiny = RenderParams {
            width: 16,
            height: 16,
            ..params.clone()
        };
        let method = if constants[3] & BRUTE_FORCE != 0 {
            Method::BruteForce
        } else {
            Method::Tiled
        };
        self.trace(
            &tiny,
            segments,
            method,
            Some(constants[3] & (NO_SEGMENTS | EMPTY)),
        )?;
        Ok(pipeline)
    }

    /// An error unless `bytes` of `what` fit one storage buffer of this device (its
    /// `maxStorageBufferRange`; `limit` says what that allows).
    fn fits(&self, what: &str, bytes: u64, limit: impl Fn(u64) -> String) -> anyhow::Result<()> {
        let most = u64::from(self.device.info().max_storage_buffer_range);
        if bytes > most {
            anyhow::bail!(
                "{what} is too large for the GPU renderer on {}, which takes {} (in \
                 {most}-byte storage buffers): render a smaller --size, or with --cpu",
                self.device.info().name,
                limit(most)
            );
        }
        Ok(())
    }

    /// Renders `segments` as `params` says; the parameters are validated first.
    pub fn render(
        &self,
        params: &RenderParams,
        segments: &[TraceSegment],
        method: Method,
    ) -> anyhow::Result<Traced> {
        self.trace(params, segments, method, None)
    }

    /// `render`, or with `warm` a warm-up: every tile in one dispatch of the pipeline
    /// with those `NO_SEGMENTS` and `EMPTY` bits (its image is not the render's).
    fn trace(
        &self,
        params: &RenderParams,
        segments: &[TraceSegment],
        method: Method,
        warm: Option<u32>,
    ) -> anyhow::Result<Traced> {
        params.validate(segments)?;
        let (width, height) = (params.width, params.height);
        let pixel_bytes = u64::from(width) * u64::from(height) * 4;
        self.fits(&format!("a {width}x{height} image"), pixel_bytes, |most| {
            format!("at most {} pixels", most / 4)
        })?;
        // The lists' entries counted first, with nothing allocated: a bolt of very
        // many segments near the eye is refused before its lists are made.
        let basis = params.camera.basis()?;
        let count = |cell_height| {
            count_entries(
                segments,
                params.camera.eye,
                &basis,
                width,
                height,
                cell_height,
            )
        };
        let pairs = count(TILE) + count(BAND);
        self.fits(&format!("{pairs} tile-segment pairs"), pairs * 4, |most| {
            format!("at most {}", most / 4)
        })?;
        let plan = plan(params, segments, method, warm)?;
        // Every pipeline first: one made now warms up on a render of its own.
        let pipelines = plan
            .dispatches
            .iter()
            .map(|d| self.pipeline(d.constants, params, segments))
            .collect::<anyhow::Result<Vec<_>>>()?;
        let gpu_ms = self.encode(&plan, &pipelines)?;
        let buffers = self.buffers.borrow();
        let pixels = buffers.pixels.as_ref().expect("written by encode");
        let packed = &pixels.mapped().unwrap_or_default()[..plan.pixel_bytes as usize];
        let rgb = packed
            .chunks_exact(4)
            .flat_map(|p| [p[0], p[1], p[2]])
            .collect();
        Ok(Traced {
            rgb,
            gpu_ms,
            pairs: plan.pairs,
        })
    }

    /// Writes `plan`'s buffers, records its dispatches and waits for them: the GPU
    /// time, where the device has timestamps.
    fn encode(
        &self,
        plan: &Plan,
        pipelines: &[Rc<ComputePipeline>],
    ) -> anyhow::Result<Option<f64>> {
        let mut guard = self.buffers.borrow_mut();
        let b = &mut *guard;
        if b.pixels
            .as_ref()
            .is_none_or(|p| p.size() < plan.pixel_bytes)
        {
            b.pixels = Some(Buffer::new(
                &self.device,
                "raytrace pixels",
                plan.pixel_bytes,
                vk::BufferUsageFlags::STORAGE_BUFFER,
                MemoryLocation::GpuToCpu,
            )?);
        }
        let pixels = b.pixels.as_ref().expect("made above");
        self.pass.sets().write_all(
            0,
            &[
                (
                    binding::PARAMS,
                    Resource::Buffer(b.params.write(0, &[plan.params])?),
                ),
                (
                    binding::SEGMENTS,
                    Resource::Buffer(b.segments.write(0, &plan.segments)?),
                ),
                (
                    binding::OFFSETS,
                    Resource::Buffer(b.offsets.write(0, &plan.offsets)?),
                ),
                (
                    binding::INDICES,
                    Resource::Buffer(b.indices.write(0, &plan.indices)?),
                ),
                (
                    binding::LIGHT_POOL,
                    Resource::Buffer(b.light_pool.write(0, &plan.light_pool)?),
                ),
                (
                    binding::PRIMITIVES,
                    Resource::Buffer(b.primitives.write(0, &plan.primitives)?),
                ),
                (
                    binding::ORDER,
                    Resource::Buffer(b.order.write(0, &plan.order)?),
                ),
                (binding::PIXELS, Resource::Buffer(pixels)),
            ],
        )?;
        let timestamps = b.timestamps.as_ref();
        if let Some(q) = timestamps {
            q.reset(0, 2);
        }
        self.device.immediate_submit(|r| {
            if let Some(q) = timestamps {
                r.write_timestamp(q, 0)?;
            }
            for (d, pipeline) in plan.dispatches.iter().zip(pipelines) {
                self.pass
                    .dispatch(r, pipeline, 0, &[d.first, d.count], d.groups())?;
            }
            if let Some(q) = timestamps {
                r.write_timestamp(q, 1)?;
            }
            r.memory_barrier(Access::ComputeWrite, Access::HostRead);
            Ok(())
        })?;
        Ok(match timestamps {
            Some(q) => q.elapsed_ns(0)?.map(|ns| ns / 1e6),
            None => None,
        })
    }
}
