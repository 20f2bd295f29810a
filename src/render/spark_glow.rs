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
use raytrace::{Camera, TileLists, TraceSegment, bin};

use super::composite::Composite;
use super::frame::{Frame, GpuSetup};
use super::interface::common::Segment;
use super::interface::glow_composite;
use super::interface::spark_glow::{BINDINGS, BoltColors, GlowUniforms, binding};
use super::shaders;
use crate::logic::camera::CameraView;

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
            0,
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
        let scale = match to {
            GlowTo::Frame => 1,
            GlowTo::Kept(scale) => scale.max(1),
        };
        let full = frame.extent();
        let extent = vk::Extent2D {
            width: full.width.div_ceil(scale),
            height: full.height.div_ceil(scale),
        };
        let glow = self.fit_image(extent)?;
        let lists = Lists::of(bolts, &frame.camera, extent)?;
        if let Some(too_large) = self.too_large(&lists) {
            return Ok(Glowed::LeftOut(too_large));
        }
        let uniforms = GlowUniforms {
            inverse_view_proj: frame.camera.view_proj().inverse().to_cols_array_2d(),
            eye: frame.camera.eye.extend(1.0).to_array(),
            size: [
                extent.width,
                extent.height,
                lists.tiles.tiles_x,
                lists.segments.len() as u32,
            ],
            scale: [scale, 0, 0, 0],
        };
        self.write_sets(frame, uniforms, &lists, glow)?;
        let image = self.image.as_ref().expect("fitted above");
        let depth = frame.targets.depth();
        let r = frame.recorder;
        frame.begin_pass("glow")?;
        r.transition(depth, ImageUse::DepthAttachment, ImageUse::DepthShaderRead);
        if to != GlowTo::Frame {
            // The whole image is read later, not just the span.
            r.use_image(image, ImageUse::CopyDestination);
            r.clear_color_image(glow, [0.0; 4])?;
        }
        r.use_image(image, ImageUse::General);
        if !lists.active.is_empty() {
            let groups = [lists.active.len() as u32, 1, 1];
            self.pass
                .dispatch(r, &self.compute, frame.slot, &[], groups)?;
        }
        r.use_image(image, ImageUse::ShaderRead);
        r.transition(depth, ImageUse::DepthShaderRead, ImageUse::DepthAttachment);
        frame.end_pass()?;
        if to == GlowTo::Frame {
            self.composite_span(frame, &lists.tiles, extent, glow)?;
        }
        Ok(Glowed::Drawn)
    }

    /// Makes the glow image `extent` large, unless it is; the image.
    fn fit_image(&mut self, extent: vk::Extent2D) -> gpu::Result<gpu::ImageHandle> {
        if let Some(image) = &self.image
            && image.handle().extent() == extent
        {
            return Ok(image.handle());
        }
        let desc = ImageDesc::new_2d(
            extent.width,
            extent.height,
            GLOW_FORMAT,
            vk::ImageUsageFlags::STORAGE
                | vk::ImageUsageFlags::SAMPLED
                | vk::ImageUsageFlags::TRANSFER_DST,
        );
        let image = Image::new(&self.device, "spark glow", desc)?;
        let handle = image.handle();
        self.image = Some(image);
        Ok(handle)
    }

    /// Why `lists` do not fit the device's storage buffers, if they do not.
    fn too_large(&self, lists: &Lists) -> Option<String> {
        [
            self.segments.check(lists.segments.len()),
            self.offsets.check(lists.tiles.offsets.len()),
            self.indices.check(lists.tiles.indices.len()),
            self.active.check(lists.active.len()),
            self.palette.check(lists.palette.len()),
            self.bolt_of.check(lists.bolt_of.len()),
        ]
        .into_iter()
        .find_map(Result::err)
        .map(|e| e.to_string())
    }

    /// Writes this frame's descriptor set: the uniforms, the lists, the depth and
    /// the glow image.
    fn write_sets(
        &mut self,
        frame: &Frame<'_>,
        uniforms: GlowUniforms,
        lists: &Lists,
        glow: gpu::ImageHandle,
    ) -> anyhow::Result<()> {
        let slot = frame.slot;
        let buffer = Resource::Buffer;
        self.pass.sets().write_all(
            slot,
            &[
                (
                    binding::UNIFORMS,
                    buffer(self.uniforms.write(slot, &[uniforms])?),
                ),
                (
                    binding::SEGMENTS,
                    buffer(self.segments.write(slot, &lists.segments)?),
                ),
                (
                    binding::OFFSETS,
                    buffer(self.offsets.write(slot, &lists.tiles.offsets)?),
                ),
                (
                    binding::INDICES,
                    buffer(self.indices.write(slot, &lists.tiles.indices)?),
                ),
                (
                    binding::ACTIVE,
                    buffer(self.active.write(slot, &lists.active)?),
                ),
                (
                    binding::PALETTE,
                    buffer(self.palette.write(slot, &lists.palette)?),
                ),
                (
                    binding::BOLT_OF,
                    buffer(self.bolt_of.write(slot, &lists.bolt_of)?),
                ),
                (
                    binding::DEPTH,
                    Resource::Sampled {
                        image: frame.targets.depth(),
                        sampler: &self.sampler,
                        layout_use: ImageUse::DepthShaderRead,
                    },
                ),
                (binding::GLOW, Resource::StorageImage(glow)),
            ],
        )?;
        Ok(())
    }

    /// Adds the glow to the frame, only over the span the tiles reach (on lavapipe a
    /// full-screen pass costs several milliseconds).
    fn composite_span(
        &mut self,
        frame: &mut Frame<'_>,
        tiles: &TileLists,
        extent: vk::Extent2D,
        glow: gpu::ImageHandle,
    ) -> anyhow::Result<()> {
        let Some((x, y, width, height)) = tiles.active_rect(extent.width, extent.height) else {
            return Ok(());
        };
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
            &[],
            &[(glow_composite::binding::GLOW, glow, &self.sampler)],
            Some(span),
        )?;
        Ok(())
    }
}

/// One frame's lists for the glow pass: every bolt's segments, the bolt of each and
/// their colours, binned into the tiles of the frame seen as a pinhole camera.
struct Lists {
    segments: Vec<Segment>,
    bolt_of: Vec<u32>,
    palette: Vec<BoltColors>,
    tiles: TileLists,
    /// Every tile of the span the bolts reach: all are computed (those with no
    /// segment write black), so nothing else needs clearing, as the composite reads
    /// only the span.
    active: Vec<u32>,
}

impl Lists {
    fn of(bolts: &[GlowBolt], camera: &CameraView, extent: vk::Extent2D) -> anyhow::Result<Self> {
        let segments: Vec<TraceSegment> = bolts
            .iter()
            .flat_map(|b| b.segments.iter().copied())
            .collect();
        let bolt_of = (0u32..)
            .zip(bolts)
            .flat_map(|(k, b)| std::iter::repeat_n(k, b.segments.len()))
            .collect();
        let palette = bolts
            .iter()
            .map(|b| BoltColors {
                channel: b.channel.extend(0.0).to_array(),
                glow: b.glow.extend(0.0).to_array(),
            })
            .collect();
        let basis = pinhole(camera).basis()?;
        let tiles = bin(&segments, camera.eye, &basis, extent.width, extent.height);
        Ok(Self {
            segments: segments.iter().map(Segment::of).collect(),
            bolt_of,
            palette,
            active: tiles.span_tiles(),
            tiles,
        })
    }
}

/// The raster camera as a pinhole, for binning: its frame from the view matrix.
fn pinhole(camera: &CameraView) -> Camera {
    let inverse_view = camera.view.inverse();
    let forward = -inverse_view.z_axis.truncate();
    Camera {
        eye: camera.eye,
        target: camera.eye + forward,
        up: inverse_view.y_axis.truncate(),
        fovy_deg: crate::logic::camera::Projection::default()
            .vertical_fov
            .to_degrees(),
    }
}
