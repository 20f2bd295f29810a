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
    Access, Buffer, ComputePipeline, DescriptorPool, DescriptorSetLayout, Device, MemoryLocation,
    PipelineLayout, ShaderModule, TimestampQueries, vk,
};
use raytrace::{
    LightSampler, Method, POOL, Primitive, RenderParams, TraceSegment, bin, bin_cells, seen_tiles,
};

use super::shaders;

#[repr(C)]
#[derive(Clone, Copy, bytemuck::Pod, bytemuck::Zeroable)]
struct Params {
    eye: [f32; 4],
    forward: [f32; 4],
    right: [f32; 4],
    up: [f32; 4],
    channel_color: [f32; 4],
    glow_color: [f32; 4],
    light_color: [f32; 4],
    ambient: [f32; 4],
    size: [u32; 4],
    counts: [u32; 4],
    tone: [f32; 4],
    pool_origin: [f32; 4],
    pool_step: [f32; 4],
}

#[repr(C)]
#[derive(Clone, Copy, bytemuck::Pod, bytemuck::Zeroable)]
struct GpuSegment {
    a: [f32; 4],
    b: [f32; 4],
}

#[repr(C)]
#[derive(Clone, Copy, bytemuck::Pod, bytemuck::Zeroable)]
struct GpuPrimitive {
    a: [f32; 4],
    b: [f32; 4],
    albedo: [f32; 4],
}

const BRUTE_FORCE: u32 = 1;
const SCENE: u32 = 2;
const SRGB: u32 = 4;
const EXPOSURE: u32 = 8;
/// The dispatch's tiles hold no segment (the shader leaves its segment loop out).
const NO_SEGMENTS: u32 = 16;
/// Each pixel's light is shared in its 2 x 2 quad (`raytrace::shared_light`).
const SHARED_LIGHT: u32 = 32;
/// The dispatch's tiles see no primitive and hold no segment: black, unshaded.
const EMPTY: u32 = 64;
const BINDINGS: u32 = 8;
/// The rows of pixels a row of the workgroup's invocations shades: a subgroup that
/// holds one such row (lavapipe's 8 lanes) visits its band's segments only.
const BAND: u32 = 2;
/// Workgroups along one dimension of a dispatch that every device allows.
const MAX_GROUPS: u32 = 65535;
const STORAGE: vk::BufferUsageFlags = vk::BufferUsageFlags::STORAGE_BUFFER;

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

pub struct BoltTracer {
    device: Arc<Device>,
    shader: ShaderModule,
    /// A pipeline for each count of spheres, planes and boxes and each set of flags met
    /// so far (the shader takes them as specialization constants, so that lavapipe,
    /// which runs both sides of every branch, runs only the code a render needs), each
    /// warmed up when made.
    pipelines: RefCell<HashMap<[u32; 4], Rc<ComputePipeline>>>,
    layout: PipelineLayout,
    set_layout: DescriptorSetLayout,
}

/// The bindings that are uniform buffers, not storage buffers: the parameters (0), the
/// light pool (4) and the primitives (5). lavapipe reads a storage buffer one lane at a
/// time with a bounds check per lane, even at an index every lane shares, and it reads
/// a uniform buffer in straight-line code (docs/PERFORMANCE.md has what the two
/// uniform blocks saved).
const UNIFORM_BINDINGS: [u32; 3] = [0, 4, 5];

/// The most primitives the uniform block holds: 16 KiB, the least any Vulkan device
/// allows a uniform buffer, of 48-byte primitives, less the one the shader's array
/// adds.
pub const MAX_GPU_PRIMITIVES: usize = 16384 / std::mem::size_of::<GpuPrimitive>() - 1;

fn descriptor_type(binding: u32) -> vk::DescriptorType {
    if UNIFORM_BINDINGS.contains(&binding) {
        vk::DescriptorType::UNIFORM_BUFFER
    } else {
        vk::DescriptorType::STORAGE_BUFFER
    }
}

fn primitive(p: &Primitive) -> GpuPrimitive {
    let v4 = |v: glam::Vec3, w: f32| [v.x, v.y, v.z, w];
    match *p {
        Primitive::Sphere {
            centre,
            radius,
            albedo,
        } => GpuPrimitive {
            a: v4(centre, radius),
            b: [0.0; 4],
            albedo: v4(albedo, 0.0),
        },
        Primitive::Plane {
            normal,
            offset,
            albedo,
        } => GpuPrimitive {
            a: v4(normal, offset),
            b: [0.0; 4],
            albedo: v4(albedo, 1.0),
        },
        Primitive::Box { min, max, albedo } => GpuPrimitive {
            a: v4(min, 0.0),
            b: v4(max, 0.0),
            albedo: v4(albedo, 2.0),
        },
    }
}

/// The sampler's pool as the shader's uniform block: always `POOL` words (zero
/// for a bolt of no length, whose light the shader skips).
fn light_pool(sampler: &LightSampler) -> Vec<u32> {
    let mut pool = sampler.pool.words.clone();
    pool.resize(POOL, 0);
    pool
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
        let stage = vk::ShaderStageFlags::COMPUTE;
        let bindings: Vec<_> = (0..BINDINGS)
            .map(|b| (b, descriptor_type(b), stage))
            .collect();
        let set_layout = DescriptorSetLayout::new(device, &bindings)?;
        // The push constants: the dispatch's first tile in the tile order, and how many.
        let layout = PipelineLayout::new(device, &[&set_layout], 8, stage)?;
        let tracer = Self {
            device: device.clone(),
            shader: ShaderModule::new(device, shaders::RAYTRACE_COMP)?,
            pipelines: RefCell::default(),
            layout,
            set_layout,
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
        let pipeline = Rc::new(ComputePipeline::specialized(
            &self.device,
            &self.layout,
            &self.shader,
            &constants,
        )?);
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

    fn upload<T: bytemuck::Pod>(
        &self,
        name: &str,
        items: &[T],
        usage: vk::BufferUsageFlags,
    ) -> gpu::Result<Buffer> {
        let bytes: &[u8] = bytemuck::cast_slice(items);
        let mut buffer = Buffer::new(
            &self.device,
            name,
            bytes.len().max(16) as u64,
            usage,
            MemoryLocation::CpuToGpu,
        )?;
        buffer.write(0, bytes)?;
        Ok(buffer)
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
        let basis = params.camera.basis()?;
        let (width, height) = (params.width, params.height);
        let pixel_bytes = u64::from(width) * u64::from(height) * 4;
        self.fits(&format!("a {width}x{height} image"), pixel_bytes, |most| {
            format!("at most {} pixels", most / 4)
        })?;
        let tiles = bin(segments, params.camera.eye, &basis, width, height);
        // Each tile's lists twice: for the whole tile and for each band of its rows
        // that a row of its invocations shades (BAND pixels tall), in one pair of
        // buffers, the bands' first.
        let bands = bin_cells(segments, params.camera.eye, &basis, width, height, BAND);
        let visited = bands.pairs();
        let (mut offsets, mut indices) = (bands.offsets, bands.indices);
        let band_count = offsets.len() as u32 - 1;
        offsets.pop();
        let band_pairs = indices.len() as u32;
        offsets.extend(tiles.offsets.iter().map(|o| o + band_pairs));
        indices.extend_from_slice(&tiles.indices);
        let pairs = indices.len() as u64;
        self.fits(&format!("{pairs} tile-segment pairs"), pairs * 4, |most| {
            format!("at most {}", most / 4)
        })?;
        let sampler = LightSampler::new(segments, params.seed);
        let scene = params.scene.as_ref();
        // Sorted by kind for the shader's shadow loops (a stable sort: the nearest hit
        // among equally near ones may differ from the CPU's only on exact ties).
        let mut primitives: Vec<GpuPrimitive> = scene
            .map(|s| s.primitives.iter().map(primitive).collect())
            .unwrap_or_default();
        primitives.sort_by_key(|q| q.albedo[3] as u32);
        if primitives.len() > MAX_GPU_PRIMITIVES {
            anyhow::bail!(
                "the GPU renderer takes at most {MAX_GPU_PRIMITIVES} primitives; the scene has {}",
                primitives.len()
            );
        }
        let kinds = [0, 1, 2].map(|kind| {
            primitives
                .iter()
                .filter(|q| q.albedo[3] as u32 == kind)
                .count() as u32
        });
        // The shader's block holds one more than the primitives (a GLSL array cannot be
        // empty).
        primitives.push(bytemuck::Zeroable::zeroed());
        let mut flags = 0;
        if method == Method::BruteForce {
            flags |= BRUTE_FORCE;
        }
        if scene.is_some() {
            flags |= SCENE;
        }
        if params.srgb {
            flags |= SRGB;
        }
        if params.exposure.is_some() {
            flags |= EXPOSURE;
        }
        if params.shared_light && scene.is_some() {
            flags |= SHARED_LIGHT;
        }
        // The tiles that segments reach, then those that only see the scene, then
        // those that see nothing (brute force: every tile, in one dispatch with the
        // segment loop), each run of them with its pipeline.
        let tile_count = tiles.offsets.len() - 1;
        let reached = |t: usize| {
            warm.is_some()
                || method == Method::BruteForce
                || tiles.offsets[t] < tiles.offsets[t + 1]
        };
        let seen = scene.map(|s| seen_tiles(s, params.camera.eye, &basis, width, height));
        let sees = |t: u32| seen.as_ref().is_some_and(|seen| seen[t as usize]);
        let (mut order, rest): (Vec<u32>, Vec<u32>) =
            (0..tile_count as u32).partition(|&t| reached(t as usize));
        let (scenery, empty): (Vec<u32>, Vec<u32>) = rest.into_iter().partition(|&t| sees(t));
        let busy = order.len() as u32;
        let lit = scenery.len() as u32;
        order.extend(scenery);
        order.extend(empty);
        let runs = [
            (0, busy, warm.unwrap_or(0)),
            (busy, lit, NO_SEGMENTS),
            (busy + lit, tile_count as u32 - busy - lit, EMPTY),
        ];
        let mut dispatches = Vec::new();
        for (first, count, extra) in runs {
            if count > 0 {
                let constants = [kinds[0], kinds[1], kinds[2], flags | extra];
                dispatches.push((first, count, self.pipeline(constants, params, segments)?));
            }
        }
        let v4 = |v: glam::Vec3, w: f32| [v.x, v.y, v.z, w];
        let uniforms = Params {
            eye: v4(params.camera.eye, 0.0),
            forward: v4(basis.forward, basis.tan_half),
            right: v4(basis.right, width as f32 / height as f32),
            up: v4(basis.up, 0.0),
            channel_color: v4(params.channel_color, 0.0),
            glow_color: v4(params.glow_color, 0.0),
            light_color: v4(params.light_color, params.light_power),
            ambient: v4(
                scene.map_or(glam::Vec3::ZERO, |s| s.ambient),
                sampler.total_length,
            ),
            size: [width, height, tiles.tiles_x, segments.len() as u32],
            counts: [band_count, params.light_samples, params.seed, 0],
            tone: [
                params.exposure.unwrap_or(1.0),
                1.0 / params.light_samples as f32,
                0.0,
                0.0,
            ],
            pool_origin: v4(sampler.pool.origin, 0.0),
            pool_step: v4(sampler.pool.step, 0.0),
        };
        let mut uniform = Buffer::new(
            &self.device,
            "raytrace params",
            std::mem::size_of::<Params>() as u64,
            vk::BufferUsageFlags::UNIFORM_BUFFER,
            MemoryLocation::CpuToGpu,
        )?;
        uniform.write(0, &[uniforms])?;
        let gpu_segments: Vec<GpuSegment> = segments
            .iter()
            .map(|s| GpuSegment {
                a: v4(s.a, s.w),
                b: v4(s.b, s.reach),
            })
            .collect();
        let buffers = [
            self.upload("segments", &gpu_segments, STORAGE)?,
            self.upload("tile offsets", &offsets, STORAGE)?,
            self.upload("tile indices", &indices, STORAGE)?,
            self.upload(
                "light pool",
                &light_pool(&sampler),
                vk::BufferUsageFlags::UNIFORM_BUFFER,
            )?,
            self.upload(
                "primitives",
                &primitives,
                vk::BufferUsageFlags::UNIFORM_BUFFER,
            )?,
            self.upload("tile order", &order, STORAGE)?,
        ];
        let pixels = Buffer::new(
            &self.device,
            "raytrace pixels",
            pixel_bytes,
            vk::BufferUsageFlags::STORAGE_BUFFER,
            MemoryLocation::GpuToCpu,
        )?;
        let pool = DescriptorPool::new(
            &self.device,
            1,
            &[
                (
                    vk::DescriptorType::UNIFORM_BUFFER,
                    UNIFORM_BINDINGS.len() as u32,
                ),
                (
                    vk::DescriptorType::STORAGE_BUFFER,
                    BINDINGS - UNIFORM_BINDINGS.len() as u32,
                ),
            ],
        )?;
        let set = pool.allocate(&self.set_layout)?;
        let bound = std::iter::once(&uniform).chain(&buffers).chain([&pixels]);
        for (binding, buffer) in (0..).zip(bound) {
            pool.write_buffer(set, binding, descriptor_type(binding), buffer);
        }
        let timestamps = TimestampQueries::new(&self.device, 2)?;
        if let Some(q) = &timestamps {
            q.reset(0, 2);
        }
        self.device.immediate_submit(|r| {
            if let Some(q) = &timestamps {
                r.write_timestamp(q, 0)?;
            }
            for (first, count, pipeline) in &dispatches {
                r.bind_compute_pipeline(pipeline);
                r.bind_compute_set(&self.layout, 0, set);
                r.push_constants(&self.layout, &[*first, *count])?;
                let rows = count.div_ceil(MAX_GROUPS);
                r.dispatch(count.div_ceil(rows), rows, 1)?;
            }
            if let Some(q) = &timestamps {
                r.write_timestamp(q, 1)?;
            }
            r.memory_barrier(Access::ComputeWrite, Access::HostRead);
            Ok(())
        })?;
        let gpu_ms = match &timestamps {
            Some(q) => q.elapsed_ns(0)?.map(|ns| ns / 1e6),
            None => None,
        };
        let packed: &[u8] = pixels.mapped().unwrap_or_default();
        let rgb = packed
            .chunks_exact(4)
            .flat_map(|p| [p[0], p[1], p[2]])
            .collect();
        let pairs = match method {
            Method::Tiled => visited,
            Method::BruteForce => u64::from(width) * u64::from(height) * segments.len() as u64,
        };
        Ok(Traced { rgb, gpu_ms, pairs })
    }
}
