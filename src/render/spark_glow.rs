//! The paper's glow of a spark, live over the raster frame (G in ex5a to ex5c, and
//! storm's bolts): after the raster pass, a compute pass reads the frame's depth and
//! writes each pixel's channel and glow, each bolt in its own colours (only the
//! segments binned into its tile, stopped at the depth)
//! into a storage image, computed only in the tiles of the bolts' span; a full-screen
//! pass then adds that image to the output, or the image is kept, cleared outside
//! the span, for a later pass to lay by depth (storm's render mode). A frame whose
//! lists one storage buffer of the device cannot hold is drawn without the glow.

use std::sync::Arc;

use glam::Vec3;
use gpu::{
    Blend, ComputePass, ComputePipeline, Device, FRAMES_IN_FLIGHT, FrameBuffer, Image, ImageDesc,
    ImageUse, Resource, Sampler, SamplerDesc, ShaderModule, vk,
};
use raytrace::{Camera, TraceSegment, bin};

use super::composite::Composite;
use super::frame::{Frame, GpuSetup};
use super::interface::common::Segment;
use super::interface::glow_composite;
use super::interface::spark_glow::{BINDINGS, BoltColors, GlowUniforms, binding};
use super::shaders;

const GLOW_FORMAT: vk::Format = vk::Format::R16G16B16A16_SFLOAT;

/// The colours ex5's sparks are drawn in.
pub const SPARK_CHANNEL: Vec3 = Vec3::new(0.85, 0.9, 1.0);
pub const SPARK_GLOW: Vec3 = Vec3::new(0.45, 0.5, 1.0);

/// A bolt for the glow: its segments and the colours they are drawn in.
pub struct GlowBolt {
    pub segments: Vec<TraceSegment>,
    pub channel: Vec3,
    pub glow: Vec3,
}

/// Where `SparkGlow::record` puts the glow.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum GlowTo {
    /// Added to the frame.
    Frame,
    /// Kept in the glow image (`SparkGlow::kept`) at 1 / the given scale of the
    /// frame's resolution: rgb the glow, a the distance along the ray of what it
    /// shows.
    Kept(u32),
}

/// What `SparkGlow::record` did with a frame.
#[derive(Clone, Debug, PartialEq)]
pub enum Glowed {
    Drawn,
    /// Left out, for the reason given: lists too long for the device's storage
    /// buffers (a spark of very many segments near the eye, in a very large frame).
    LeftOut(String),
}

pub struct SparkGlow {
    device: Arc<Device>,
    uniforms: FrameBuffer<GlowUniforms>,
    segments: FrameBuffer<Segment>,
    offsets: FrameBuffer<u32>,
    indices: FrameBuffer<u32>,
    active: FrameBuffer<u32>,
    palette: FrameBuffer<BoltColors>,
    bolt_of: FrameBuffer<u32>,
    /// The compute pass, a descriptor set per frame in flight.
    pass: ComputePass,
    compute: ComputePipeline,

    image: Option<Image>,
    sampler: Sampler,
    composite: Composite,
}

impl SparkGlow {
    pub fn new(setup: &GpuSetup<'_>) -> gpu::Result<Self> {
        let device = setup.device;
        let pass = ComputePass::new(device, BINDINGS, FRAMES_IN_FLIGHT, 0)?;
        let shader = if setup.samples == vk::SampleCountFlags::TYPE_1 {
            shaders::SPARK_GLOW_COMP
        } else {
            shaders::SPARK_GLOW_MS_COMP
        };
        let compute = pass.pipeline(&ShaderModule::new(device, shader)?, &[])?;
        let composite = Composite::new(
            setup,
            glow_composite::BINDINGS,
            shaders::GLOW_COMPOSITE_FRAG,
            Blend::Additive,
        )?;
        let storage = vk::BufferUsageFlags::STORAGE_BUFFER;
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
            palette: FrameBuffer::new(device, "glow bolt colours", storage, 16),
            bolt_of: FrameBuffer::new(device, "glow segments' bolts", storage, 256),
            pass,
            compute,
            image: None,
            sampler: Sampler::new(device, SamplerDesc::NEAREST_CLAMP)?,
            composite,
        })
    }

    /// The glow image of the last `GlowTo::Kept` frame (in `ShaderRead` use).
    pub fn kept(&self) -> Option<gpu::ImageHandle> {
        self.image.as_ref().map(Image::handle)
    }

    /// Records the glow of `bolts` after the raster pass (the output in
    /// `ColorAttachment` use, the depth as the raster pass left it), as pass "glow",
    /// then "composite" over the frame for `GlowTo::Frame`; or nothing, if its lists
    /// do not fit.
    pub fn record(
        &mut self,
        frame: &mut Frame<'_>,
        bolts: &[GlowBolt],
        to: GlowTo,
    ) -> anyhow::Result<Glowed> {
        let segments: Vec<TraceSegment> = bolts
            .iter()
            .flat_map(|b| b.segments.iter().copied())
            .collect();
        let bolt_of: Vec<u32> = (0u32..)
            .zip(bolts)
            .flat_map(|(k, b)| std::iter::repeat_n(k, b.segments.len()))
            .collect();
        let palette: Vec<BoltColors> = bolts
            .iter()
            .map(|b| BoltColors {
                channel: b.channel.extend(0.0).to_array(),
                glow: b.glow.extend(0.0).to_array(),
            })
            .collect();
        let segments = &segments[..];
        let scale = match to {
            GlowTo::Frame => 1,
            GlowTo::Kept(scale) => scale.max(1),
        };
        let full = frame.extent();
        let extent = vk::Extent2D {
            width: full.width.div_ceil(scale),
            height: full.height.div_ceil(scale),
        };
        if self
            .image
            .as_ref()
            .is_none_or(|image| image.handle().extent() != extent)
        {
            let desc = ImageDesc::new_2d(
                extent.width,
                extent.height,
                GLOW_FORMAT,
                vk::ImageUsageFlags::STORAGE
                    | vk::ImageUsageFlags::SAMPLED
                    | vk::ImageUsageFlags::TRANSFER_DST,
            );
            self.image = Some(Image::new(&self.device, "spark glow", desc)?);
        }
        let image = self.image.as_ref().expect("made above");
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
        let uniforms = GlowUniforms {
            inverse_view_proj: frame.camera.view_proj().inverse().to_cols_array_2d(),
            eye: eye.extend(1.0).to_array(),
            size: [
                extent.width,
                extent.height,
                tiles.tiles_x,
                segments.len() as u32,
            ],
            scale: [scale, 0, 0, 0],
        };
        let gpu_segments: Vec<Segment> = segments.iter().map(Segment::of).collect();
        let fits = [
            self.segments.check(gpu_segments.len()),
            self.offsets.check(tiles.offsets.len()),
            self.indices.check(tiles.indices.len()),
            self.active.check(active.len()),
            self.palette.check(palette.len()),
            self.bolt_of.check(bolt_of.len()),
        ];
        if let Some(too_large) = fits.into_iter().find_map(Result::err) {
            return Ok(Glowed::LeftOut(too_large.to_string()));
        }
        let slot = frame.slot;
        let depth = frame.targets.depth();
        self.pass.sets().write_all(
            slot,
            &[
                (
                    binding::UNIFORMS,
                    Resource::Buffer(self.uniforms.write(slot, &[uniforms])?),
                ),
                (
                    binding::SEGMENTS,
                    Resource::Buffer(self.segments.write(slot, &gpu_segments)?),
                ),
                (
                    binding::OFFSETS,
                    Resource::Buffer(self.offsets.write(slot, &tiles.offsets)?),
                ),
                (
                    binding::INDICES,
                    Resource::Buffer(self.indices.write(slot, &tiles.indices)?),
                ),
                (
                    binding::ACTIVE,
                    Resource::Buffer(self.active.write(slot, &active)?),
                ),
                (
                    binding::PALETTE,
                    Resource::Buffer(self.palette.write(slot, &palette)?),
                ),
                (
                    binding::BOLT_OF,
                    Resource::Buffer(self.bolt_of.write(slot, &bolt_of)?),
                ),
                (
                    binding::DEPTH,
                    Resource::Sampled {
                        image: depth,
                        sampler: &self.sampler,
                        layout_use: ImageUse::DepthShaderRead,
                    },
                ),
                (binding::GLOW, Resource::StorageImage(glow)),
            ],
        )?;
        let r = frame.recorder;
        frame.begin_pass("glow")?;
        r.transition(depth, ImageUse::DepthAttachment, ImageUse::DepthShaderRead);
        if to != GlowTo::Frame {
            // The whole image is read later, not just the span.
            r.use_image(image, ImageUse::CopyDestination);
            r.clear_color_image(glow, [0.0; 4])?;
        }
        r.use_image(image, ImageUse::General);
        if !active.is_empty() {
            let groups = [active.len() as u32, 1, 1];
            self.pass.dispatch(r, &self.compute, slot, &[], groups)?;
        }
        r.use_image(image, ImageUse::ShaderRead);
        r.transition(depth, ImageUse::DepthShaderRead, ImageUse::DepthAttachment);
        frame.end_pass()?;

        if to != GlowTo::Frame {
            return Ok(Glowed::Drawn);
        }
        // Only the span is composited (on lavapipe a full-screen pass costs several
        // milliseconds).
        if let Some((x, y, width, height)) = tiles.active_rect(extent.width, extent.height) {
            let span = vk::Rect2D {
                offset: vk::Offset2D {
                    x: x as i32,
                    y: y as i32,
                },
                extent: vk::Extent2D { width, height },
            };
            self.composite.record(
                frame,
                "composite",
                &[(glow_composite::binding::GLOW, glow)],
                &self.sampler,
                Some(span),
            )?;
        }
        Ok(Glowed::Drawn)
    }
}
