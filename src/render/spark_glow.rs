//! The paper's glow of a spark, live over the raster frame (G in ex5a to ex5c): after
//! the raster pass, a compute pass reads the frame's depth and writes each pixel's
//! channel and glow (only the segments binned into its tile, stopped at the depth)
//! into a storage image, cleared first and computed only in the tiles a segment
//! reaches; a full-screen pass then adds that image to the output. A frame whose
//! lists one storage buffer of the device cannot hold is drawn without the glow.

use std::sync::Arc;

use glam::Vec3;
use gpu::{
    Blend, ComputePipeline, DescriptorPool, DescriptorSet, DescriptorSetLayout, Device,
    FRAMES_IN_FLIGHT, FrameBuffer, GraphicsPipeline, GraphicsPipelineDesc, Image, ImageDesc,
    ImageUse, LoadOp, PipelineLayout, Sampler, SamplerDesc, ShaderModule, vk,
};
use raytrace::{Camera, TraceSegment, bin};

use super::frame::{Frame, GpuSetup};
use super::shaders;

#[repr(C)]
#[derive(Clone, Copy, bytemuck::Pod, bytemuck::Zeroable)]
struct GlowUniforms {
    inverse_view_proj: [[f32; 4]; 4],
    eye: [f32; 4],
    channel_color: [f32; 4],
    glow_color: [f32; 4],
    size: [u32; 4],
}

#[repr(C)]
#[derive(Clone, Copy, bytemuck::Pod, bytemuck::Zeroable)]
struct GpuSegment {
    a: [f32; 4],
    b: [f32; 4],
}

const GLOW_FORMAT: vk::Format = vk::Format::R16G16B16A16_SFLOAT;

/// What `SparkGlow::record` did with a frame.
#[derive(Clone, Debug, PartialEq)]
pub enum Glowed {
    Drawn,
    /// Left out, for the reason given: lists too long for the device's storage
    /// buffers (a spark of very many segments near the eye, in a very large frame).
    LeftOut(String),
}

/// A frame slot's descriptor sets, rewritten each frame after its fence.
struct Sets {
    compute: DescriptorSet,
    composite: DescriptorSet,
}

pub struct SparkGlow {
    device: Arc<Device>,
    uniforms: FrameBuffer<GlowUniforms>,
    segments: FrameBuffer<GpuSegment>,
    offsets: FrameBuffer<u32>,
    indices: FrameBuffer<u32>,
    active: FrameBuffer<u32>,
    sets: Vec<Sets>,
    /// The glow image and whether a frame has used it yet (its last use was then a
    /// fragment-shader read).
    image: Option<(Image, bool)>,
    sampler: Sampler,
    compute: ComputePipeline,
    compute_layout: PipelineLayout,
    composite: GraphicsPipeline,
    composite_layout: PipelineLayout,
    _pool: DescriptorPool,
    _compute_sets: DescriptorSetLayout,
    _composite_sets: DescriptorSetLayout,
    pub channel_color: Vec3,
    pub glow_color: Vec3,
}

impl SparkGlow {
    pub fn new(setup: &GpuSetup<'_>) -> gpu::Result<Self> {
        let device = setup.device;
        let compute_stage = vk::ShaderStageFlags::COMPUTE;
        let compute_sets = DescriptorSetLayout::new(
            device,
            &[
                (0, vk::DescriptorType::UNIFORM_BUFFER, compute_stage),
                (1, vk::DescriptorType::STORAGE_BUFFER, compute_stage),
                (2, vk::DescriptorType::STORAGE_BUFFER, compute_stage),
                (3, vk::DescriptorType::STORAGE_BUFFER, compute_stage),
                (4, vk::DescriptorType::COMBINED_IMAGE_SAMPLER, compute_stage),
                (5, vk::DescriptorType::STORAGE_IMAGE, compute_stage),
                (6, vk::DescriptorType::STORAGE_BUFFER, compute_stage),
            ],
        )?;
        let composite_sets = DescriptorSetLayout::new(
            device,
            &[(
                0,
                vk::DescriptorType::COMBINED_IMAGE_SAMPLER,
                vk::ShaderStageFlags::FRAGMENT,
            )],
        )?;
        let n = FRAMES_IN_FLIGHT as u32;
        let pool = DescriptorPool::new(
            device,
            2 * n,
            &[
                (vk::DescriptorType::UNIFORM_BUFFER, n),
                (vk::DescriptorType::STORAGE_BUFFER, 4 * n),
                (vk::DescriptorType::COMBINED_IMAGE_SAMPLER, 2 * n),
                (vk::DescriptorType::STORAGE_IMAGE, n),
            ],
        )?;
        let storage = vk::BufferUsageFlags::STORAGE_BUFFER;
        let mut sets = Vec::new();
        for _ in 0..FRAMES_IN_FLIGHT {
            sets.push(Sets {
                compute: pool.allocate(&compute_sets)?,
                composite: pool.allocate(&composite_sets)?,
            });
        }
        let compute_layout = PipelineLayout::new(device, &[&compute_sets], 0, compute_stage)?;
        let shader = if setup.samples == vk::SampleCountFlags::TYPE_1 {
            shaders::SPARK_GLOW_COMP
        } else {
            shaders::SPARK_GLOW_MS_COMP
        };
        let compute =
            ComputePipeline::new(device, &compute_layout, &ShaderModule::new(device, shader)?)?;
        let composite_layout = PipelineLayout::new(
            device,
            &[&composite_sets],
            0,
            vk::ShaderStageFlags::FRAGMENT,
        )?;
        let vert = ShaderModule::new(device, shaders::FULLSCREEN_VERT)?;
        let frag = ShaderModule::new(device, shaders::GLOW_COMPOSITE_FRAG)?;
        let desc = GraphicsPipelineDesc::new(&vert, &frag, 0, &[])
            .targets(setup.color_format, Some(gpu::DEPTH_FORMAT), setup.samples)
            .cull_mode(vk::CullModeFlags::NONE)
            .depth(false, false)
            .blend(Blend::Additive);
        let composite = GraphicsPipeline::new(device, &composite_layout, &desc)?;
        Ok(Self {
            device: device.clone(),
            uniforms: FrameBuffer::new(
                device,
                "glow uniforms",
                vk::BufferUsageFlags::UNIFORM_BUFFER,
                1,
            ),
            segments: FrameBuffer::new(device, "glow segments", storage, 256),
            offsets: FrameBuffer::new(device, "glow tile offsets", storage, 256),
            indices: FrameBuffer::new(device, "glow tile indices", storage, 256),
            active: FrameBuffer::new(device, "glow active tiles", storage, 256),
            sets,
            image: None,
            sampler: Sampler::new(device, SamplerDesc::NEAREST_CLAMP)?,
            compute,
            compute_layout,
            composite,
            composite_layout,
            _pool: pool,
            _compute_sets: compute_sets,
            _composite_sets: composite_sets,
            channel_color: Vec3::new(0.85, 0.9, 1.0),
            glow_color: Vec3::new(0.45, 0.5, 1.0),
        })
    }

    /// Records the glow of `segments` over the frame, after the raster pass (the
    /// output in `ColorAttachment` use, the depth as the raster pass left it), as
    /// passes "glow" and "composite"; or nothing, if its lists do not fit.
    pub fn record(
        &mut self,
        frame: &mut Frame<'_>,
        segments: &[TraceSegment],
    ) -> anyhow::Result<Glowed> {
        let extent = frame.extent();
        if self
            .image
            .as_ref()
            .is_none_or(|(image, _)| image.handle().extent() != extent)
        {
            let desc = ImageDesc::new_2d(
                extent.width,
                extent.height,
                GLOW_FORMAT,
                vk::ImageUsageFlags::STORAGE
                    | vk::ImageUsageFlags::SAMPLED
                    | vk::ImageUsageFlags::TRANSFER_DST,
            );
            let fresh = Image::new(&self.device, "spark glow", desc)?;
            self.image = Some((fresh, false));
        }
        let (image, used) = self.image.as_mut().expect("made above");
        let glow = image.handle();
        let eye = frame.camera.eye;
        let view = frame.camera.view;
        // The raster camera as a pinhole, for binning: its frame from the view matrix.
        let inverse_view = view.inverse();
        let forward = -inverse_view.z_axis.truncate();
        let pinhole = Camera {
            eye,
            target: eye + forward,
            up: inverse_view.y_axis.truncate(),
            fovy_deg: crate::logic::camera::Projection::default()
                .vertical_fov
                .to_degrees(),
        };
        let basis = pinhole.basis()?;
        let tiles = bin(segments, eye, &basis, extent.width, extent.height);
        // Every tile of the span the bolt reaches is computed (those with no segment
        // write black), so nothing else needs clearing: the composite reads only the
        // span.
        let active = tiles.span_tiles();
        let sets = &self.sets[frame.slot];
        let uniforms = GlowUniforms {
            inverse_view_proj: frame.camera.view_proj().inverse().to_cols_array_2d(),
            eye: eye.extend(1.0).to_array(),
            channel_color: self.channel_color.extend(0.0).to_array(),
            glow_color: self.glow_color.extend(0.0).to_array(),
            size: [
                extent.width,
                extent.height,
                tiles.tiles_x,
                segments.len() as u32,
            ],
        };
        let gpu_segments: Vec<GpuSegment> = segments
            .iter()
            .map(|s| GpuSegment {
                a: s.a.extend(s.w).to_array(),
                b: s.b.extend(s.reach).to_array(),
            })
            .collect();
        let fits = [
            self.segments.check(gpu_segments.len()),
            self.offsets.check(tiles.offsets.len()),
            self.indices.check(tiles.indices.len()),
            self.active.check(active.len()),
        ];
        if let Some(too_large) = fits.into_iter().find_map(Result::err) {
            return Ok(Glowed::LeftOut(too_large.to_string()));
        }
        let pool = &self._pool;
        let set = sets.compute;
        let (uniform, storage) = (
            vk::DescriptorType::UNIFORM_BUFFER,
            vk::DescriptorType::STORAGE_BUFFER,
        );
        pool.write_buffer(
            set,
            0,
            uniform,
            self.uniforms.write(frame.slot, &[uniforms])?,
        );
        pool.write_buffer(
            set,
            1,
            storage,
            self.segments.write(frame.slot, &gpu_segments)?,
        );
        pool.write_buffer(
            set,
            2,
            storage,
            self.offsets.write(frame.slot, &tiles.offsets)?,
        );
        pool.write_buffer(
            set,
            3,
            storage,
            self.indices.write(frame.slot, &tiles.indices)?,
        );
        pool.write_buffer(set, 6, storage, self.active.write(frame.slot, &active)?);
        let depth = frame.targets.depth();
        pool.write_combined_image_sampler(set, 4, depth, &self.sampler, ImageUse::DepthShaderRead);
        pool.write_storage_image(set, 5, glow);
        pool.write_combined_image_sampler(
            sets.composite,
            0,
            glow,
            &self.sampler,
            ImageUse::ShaderRead,
        );

        let r = frame.recorder;
        frame.begin_pass("glow")?;
        r.transition(depth, ImageUse::DepthAttachment, ImageUse::DepthShaderRead);
        let before = if *used {
            ImageUse::ShaderRead
        } else {
            ImageUse::Undefined
        };
        r.transition(glow, before, ImageUse::General);
        if !active.is_empty() {
            r.bind_compute_pipeline(&self.compute);
            r.bind_compute_set(&self.compute_layout, 0, set);
            r.dispatch(active.len() as u32, 1, 1)?;
        }
        r.transition(glow, ImageUse::General, ImageUse::ShaderRead);
        r.transition(depth, ImageUse::DepthShaderRead, ImageUse::DepthAttachment);
        frame.end_pass()?;
        *used = true;

        // Only the span is composited (on lavapipe a full-screen pass costs several
        // milliseconds).
        frame.begin_pass("composite")?;
        if let Some((x, y, width, height)) = tiles.active_rect(extent.width, extent.height) {
            r.begin_rendering(
                frame.targets,
                frame.output,
                LoadOp::Load {
                    output_from: ImageUse::ColorAttachment,
                },
            )?;
            r.set_scissor(vk::Rect2D {
                offset: vk::Offset2D {
                    x: x as i32,
                    y: y as i32,
                },
                extent: vk::Extent2D { width, height },
            })?;
            r.bind_graphics_pipeline(&self.composite);
            r.bind_graphics_set(&self.composite_layout, 0, sets.composite);
            r.draw(3, 0)?;
            r.end_rendering()?;
        }
        frame.end_pass()?;
        Ok(Glowed::Drawn)
    }
}
