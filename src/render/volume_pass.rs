//! storm's volumetric clouds over the raster frame. The medium baked on the CPU
//! (`clouds::volume`: density and the depth towards the sun, which also gives the
//! clouds' shadow on the ground; the bolts' light; their light on the ground) is
//! uploaded as textures when it is baked; a compute pass marches rays through them,
//! stopped at the raster depth, into two storage images of linear light (the sun's
//! and sky's, and the bolts' at unit power) that a full-screen pass scales by the
//! flash, tone maps and lays over the frame, alpha-blended so that the frame shows
//! through by the clouds' transmittance. The bolts' glow, kept by the glow pass with
//! its depth, is laid between them: the march finds the transmittance to its depth,
//! so it is dimmed by the clouds in front of it and over those behind it. A flash
//! changes only the composite, so a still view is marched once however it flashes.
//!
//! The march reads its parameters from a storage buffer, not a uniform block (see
//! `interface::volume::UNIFORMS`: lavapipe would compile it again for each view).
//!
//! Headless, every frame marches every pixel. In a window (`refine::Refinement`) a
//! changing view marches a sixteenth of the pixels at half the steps as a preview,
//! and a still one marches every pixel at full quality over the next sixteen frames;
//! then nothing is marched until something changes.

use std::sync::Arc;

use clouds::volume::erosion::{self, Erosion};
use clouds::volume::{Baked, BoltLight, GroundMap, VolumeParams};
use gpu::{
    Blend, ComputePass, ComputePipeline, Device, FRAMES_IN_FLIGHT, FrameBuffer, Image, ImageDesc,
    ImageUse, Resource, Sampler, SamplerDesc, ShaderModule, vk,
};

use super::composite::Composite;
use super::frame::{Frame, GpuSetup};
use super::interface::volume::{self, BINDINGS, VOLUME_TILE, VolumeUniforms, binding};
use super::interface::volume_composite::{self, CompositePush};
use super::refine::{Pattern, Refinement, Refiner};
use super::shaders;

// The erosion's constants are the CPU reference's.
const _: () = assert!(
    volume::DETAIL_SHARE == erosion::DETAIL_SHARE
        && volume::DETAIL == erosion::DETAIL
        && volume::DISTORTION == erosion::DISTORTION
        && volume::BASE_FADE == erosion::BASE_FADE
        && volume::BILLOW_HEIGHT == erosion::BILLOW_HEIGHT
);

/// The march's light: eight half floats a pixel (`interface::volume::binding::IMAGE`).
const IMAGE_FORMAT: vk::Format = vk::Format::R32G32B32A32_UINT;

/// The baked medium's grid on the GPU, and which of its bricks hold density.
struct Medium {
    image: Image,
    bricks: Image,
    lo: glam::Vec3,
    hi: glam::Vec3,
}

/// The erosion's noise tiles on the GPU, and the seed they are of.
struct Noise {
    seed: u64,
    base: Image,
    detail: Image,
}

impl Noise {
    fn new(device: &Arc<Device>, seed: u64) -> gpu::Result<Self> {
        let tiles = Erosion::new(seed);
        let side = erosion::TILE;
        let upload = |name, tile: &erosion::NoiseTile| {
            upload_3d(device, name, [side; 3], vk::Format::R8_UNORM, &tile.bytes())
        };
        Ok(Self {
            seed,
            base: upload("erosion base noise", &tiles.base)?,
            detail: upload("erosion detail noise", &tiles.detail)?,
        })
    }
}

/// The bolts' light and the ground's, on the GPU.
struct Lighting {
    bolt: Image,
    ground: Image,
    ground_box: [f32; 4],
    bolts_on: bool,
}

/// The bolts' glow kept by the glow pass (`ShaderRead` use) for a frame: the one
/// whose depths the march reads, and the one laid over the clouds, which differ
/// while a flash's leader grows (the march's is the whole bolt's).
#[derive(Clone, Copy)]
pub struct KeptGlow {
    pub depth: gpu::ImageHandle,
    pub shown: gpu::ImageHandle,
}

/// What the composite scales the march's light by (a flash's moment): the exposure,
/// the bolts' light in the clouds and their glow.
#[derive(Clone, Copy, Debug)]
pub struct Brightness {
    pub exposure: f32,
    pub light: f32,
    pub glow: f32,
}

pub struct VolumePass {
    device: Arc<Device>,
    uniforms: FrameBuffer<VolumeUniforms>,
    pass: ComputePass,
    compute: ComputePipeline,
    composite: Composite,
    /// The march's light at the frame's size.
    image: Option<Image>,
    /// A black glow, for frames with none.
    no_glow: Image,
    medium: Option<Medium>,
    lighting: Lighting,
    noise: Option<Noise>,
    linear: Sampler,
    repeat: Sampler,
    nearest: Sampler,
    /// What the march was for: its uniforms and what the frame and the glow show
    /// beyond the view (`record`'s `shown`).
    refiner: Refiner<(VolumeUniforms, u64)>,
}

/// `values` as half floats' bytes (bounded to the largest finite half). Every texture
/// the march filters is 16-bit float: Vulkan requires linear filtering of
/// `R16G16_SFLOAT` and `R16G16B16A16_SFLOAT`, not of their 32-bit forms.
fn halves(values: &[f32]) -> Vec<u8> {
    values
        .iter()
        .flat_map(|&v| half::f16::from_f32(v.clamp(-65504.0, 65504.0)).to_le_bytes())
        .collect()
}

fn upload_3d(
    device: &Arc<Device>,
    name: &str,
    dims: [u32; 3],
    format: vk::Format,
    bytes: &[u8],
) -> gpu::Result<Image> {
    let [width, height, depth] = dims;
    let extent = vk::Extent3D {
        width,
        height,
        depth,
    };
    let usage = vk::ImageUsageFlags::SAMPLED | vk::ImageUsageFlags::TRANSFER_DST;
    let image = Image::new(device, name, ImageDesc::new_3d(extent, format, usage))?;
    image.upload(bytes, ImageUse::ShaderRead)?;
    Ok(image)
}

fn upload_2d(device: &Arc<Device>, name: &str, side: u32, bytes: &[u8]) -> gpu::Result<Image> {
    let usage = vk::ImageUsageFlags::SAMPLED | vk::ImageUsageFlags::TRANSFER_DST;
    let desc = ImageDesc::new_2d(side, side, vk::Format::R16G16B16A16_SFLOAT, usage);
    let image = Image::new(device, name, desc)?;
    image.upload(bytes, ImageUse::ShaderRead)?;
    Ok(image)
}

/// No bolt light and an unshadowed ground: one texel each.
fn unlit(device: &Arc<Device>) -> gpu::Result<Lighting> {
    let format = vk::Format::R16G16B16A16_SFLOAT;
    Ok(Lighting {
        bolt: upload_3d(
            device,
            "no bolt light",
            [1, 1, 1],
            format,
            &halves(&[0.0; 4]),
        )?,
        ground: upload_2d(device, "no ground map", 1, &halves(&[0.0; 4]))?,
        ground_box: [-1.0, -1.0, 1.0, 1.0],
        bolts_on: false,
    })
}

impl VolumePass {
    pub fn new(setup: &GpuSetup<'_>) -> gpu::Result<Self> {
        let device = setup.device;
        let pass = ComputePass::new(device, BINDINGS, FRAMES_IN_FLIGHT, 0)?;
        let shader = if setup.samples == vk::SampleCountFlags::TYPE_1 {
            shaders::VOLUME_MARCH_COMP
        } else {
            shaders::VOLUME_MARCH_MS_COMP
        };
        let compute = pass.pipeline(&ShaderModule::new(device, shader)?, &[])?;
        let composite = Composite::new(
            setup,
            volume_composite::BINDINGS,
            shaders::VOLUME_COMPOSITE_FRAG,
            std::mem::size_of::<CompositePush>() as u32,
            Blend::Premultiplied,
        )?;
        let refinement = if setup.interactive {
            Refinement::Progressive
        } else {
            Refinement::Full
        };
        Ok(Self {
            device: device.clone(),
            uniforms: FrameBuffer::new(
                device,
                "volume uniforms",
                vk::BufferUsageFlags::STORAGE_BUFFER,
                1,
            ),
            pass,
            compute,
            composite,
            image: None,
            no_glow: upload_2d(device, "no glow", 1, &halves(&[0.0; 4]))?,
            medium: None,
            lighting: unlit(device)?,
            noise: None,
            linear: Sampler::new(device, SamplerDesc::LINEAR_CLAMP)?,
            repeat: Sampler::new(device, SamplerDesc::LINEAR_REPEAT)?,
            nearest: Sampler::new(device, SamplerDesc::NEAREST_CLAMP)?,
            refiner: Refiner::new(refinement),
        })
    }

    /// Uploads `baked` in place of the last bake (`None`: no clouds to draw).
    pub fn upload(&mut self, baked: Option<&Baked>) -> gpu::Result<()> {
        self.refiner.reset();
        let Some(baked) = baked else {
            self.medium = None;
            return Ok(());
        };
        let pairs: Vec<f32> = baked
            .density
            .iter()
            .zip(&baked.sun_depth)
            .flat_map(|(&d, &s)| [d, s])
            .collect();
        let image = upload_3d(
            &self.device,
            "cloud medium",
            baked.grid.dims,
            vk::Format::R16G16_SFLOAT,
            &halves(&pairs),
        )?;
        let (dims, cells) = baked.occupancy();
        let bricks = upload_3d(
            &self.device,
            "cloud bricks",
            dims,
            vk::Format::R8_UNORM,
            &cells.iter().map(|&c| c * 255).collect::<Vec<u8>>(),
        )?;
        self.medium = Some(Medium {
            image,
            bricks,
            lo: baked.grid.lo,
            hi: baked.grid.hi,
        });
        Ok(())
    }

    /// Uploads the bolts' light and the ground's (`None`: no bolts, the ground lit
    /// by the sun alone, unshadowed).
    pub fn upload_lighting(
        &mut self,
        lighting: Option<(&BoltLight, &GroundMap)>,
    ) -> gpu::Result<()> {
        self.refiner.reset();
        let Some((bolt, ground)) = lighting else {
            self.lighting = unlit(&self.device)?;
            return Ok(());
        };
        self.lighting = Lighting {
            bolt: upload_3d(
                &self.device,
                "bolt light",
                bolt.grid.dims,
                vk::Format::R16G16B16A16_SFLOAT,
                &halves(bolt.light.as_flattened()),
            )?,
            ground: upload_2d(
                &self.device,
                "ground map",
                ground.size,
                &halves(ground.texels.as_flattened()),
            )?,
            ground_box: [ground.lo.x, ground.lo.y, ground.hi.x, ground.hi.y],
            bolts_on: bolt.light.iter().any(|l| l[..3].iter().any(|&c| c > 0.0)),
        };
        Ok(())
    }

    /// Records the clouds over the frame, after the raster pass (the output in
    /// `ColorAttachment` use, the depth as the raster pass left it), with the bolts'
    /// `glow` between them, scaled by `brightness`: the march (the pixels the
    /// refinement asks for) and the composite; nothing when nothing is uploaded.
    /// `shown` changes whenever the raster frame or the glow's depths show something
    /// new other than by the view (an edit, a view option, the glow drawn or not),
    /// which the march reads: the refinement starts again.
    pub fn record(
        &mut self,
        frame: &mut Frame<'_>,
        params: &VolumeParams,
        brightness: Brightness,
        glow: Option<KeptGlow>,
        shown: u64,
    ) -> anyhow::Result<()> {
        let Some(medium) = &self.medium else {
            return Ok(());
        };
        let extent = frame.extent();
        if self
            .image
            .as_ref()
            .is_none_or(|image| image.handle().extent() != extent)
        {
            let usage = vk::ImageUsageFlags::STORAGE | vk::ImageUsageFlags::SAMPLED;
            let desc = ImageDesc::new_2d(extent.width, extent.height, IMAGE_FORMAT, usage);
            self.image = Some(Image::new(&self.device, "clouds", desc)?);
        }
        let image = self.image.as_ref().expect("made above");
        if image.last_use() == ImageUse::Undefined {
            self.refiner.reset();
        }
        if self.noise.as_ref().is_none_or(|n| n.seed != params.seed) {
            self.noise = Some(Noise::new(&self.device, params.seed)?);
        }
        let glow = glow.unwrap_or(KeptGlow {
            depth: self.no_glow.handle(),
            shown: self.no_glow.handle(),
        });
        let key = self.uniforms_for(frame, medium, params);
        if let Some(pattern) = self.refiner.next((key, shown)) {
            self.march(frame, key, pattern, glow.depth)?;
        }
        let image = self.image.as_ref().expect("made above");
        let push = CompositePush {
            scale: [brightness.exposure, brightness.light, brightness.glow, 0.0],
        };
        self.composite.record(
            frame,
            "volume composite",
            bytemuck::cast_slice(&[push]),
            &[
                (
                    volume_composite::binding::LIGHT,
                    image.handle(),
                    &self.nearest,
                ),
                (volume_composite::binding::GLOW, glow.shown, &self.linear),
            ],
            None,
        )?;
        Ok(())
    }

    /// The march's uniforms for the frame's view of `medium` (its pattern left 0).
    fn uniforms_for(
        &self,
        frame: &Frame<'_>,
        medium: &Medium,
        params: &VolumeParams,
    ) -> VolumeUniforms {
        let extent = frame.extent();
        let v4 = |v: glam::Vec3, w: f32| v.extend(w).to_array();
        let l = &self.lighting;
        VolumeUniforms {
            inverse_view_proj: frame.camera.view_proj().inverse().to_cols_array_2d(),
            eye: v4(frame.camera.eye, 1.0),
            lo: v4(medium.lo, 0.0),
            hi: v4(medium.hi, 0.0),
            medium: [
                params.sigma_s(),
                params.extinction(),
                params.g_forward,
                params.g_back,
            ],
            octaves: [
                params.forward_share,
                params.octave_extinction,
                params.octave_scattering,
                params.octave_phase,
            ],
            sun_direction: v4(params.sun_direction, params.octaves as f32),
            sun: v4(params.sun, if l.bolts_on { 1.0 } else { 0.0 }),
            sky: v4(params.sky, 0.0),
            ground: [
                params.ground.unwrap_or(0.0),
                if params.ground.is_some() { 1.0 } else { 0.0 },
                clouds::volume::SKY_ON_GROUND,
                0.0,
            ],
            ground_albedo: v4(params.ground_albedo, 0.0),
            ground_box: l.ground_box,
            erosion: [
                params.erosion,
                1.0 / erosion::base_span(params),
                medium.lo.y,
                0.0,
            ],
            size: [
                extent.width,
                extent.height,
                params.steps.clamp(1, clouds::volume::MAX_STEPS),
                (params.seed as u32).wrapping_mul(0x9E37_79B9),
            ],
            pattern: [0; 4],
        }
    }

    /// The march of `pattern`'s pixels into the image, as the pattern's pass.
    fn march(
        &mut self,
        frame: &mut Frame<'_>,
        key: VolumeUniforms,
        pattern: Pattern,
        glow: gpu::ImageHandle,
    ) -> anyhow::Result<()> {
        let (Some(medium), Some(image), Some(noise)) = (&self.medium, &self.image, &self.noise)
        else {
            return Ok(());
        };
        let uniforms = VolumeUniforms {
            pattern: [
                pattern.block,
                pattern.offset.0,
                pattern.offset.1,
                u32::from(pattern.fill),
            ],
            ..key
        };
        let slot = frame.slot;
        let depth = frame.targets.depth();
        let read = |image, sampler| Resource::Sampled {
            image,
            sampler,
            layout_use: ImageUse::ShaderRead,
        };
        let depth_read = Resource::Sampled {
            image: depth,
            sampler: &self.nearest,
            layout_use: ImageUse::DepthShaderRead,
        };
        let (linear, nearest) = (&self.linear, &self.nearest);
        self.pass.sets().write_all(
            slot,
            &[
                (
                    binding::UNIFORMS,
                    Resource::Buffer(self.uniforms.write(slot, &[uniforms])?),
                ),
                (binding::MEDIUM, read(medium.image.handle(), linear)),
                (
                    binding::BOLT_LIGHT,
                    read(self.lighting.bolt.handle(), linear),
                ),
                (binding::GROUND, read(self.lighting.ground.handle(), linear)),
                (binding::DEPTH, depth_read),
                (binding::GLOW, read(glow, linear)),
                (binding::BRICKS, read(medium.bricks.handle(), nearest)),
                (binding::BASE_NOISE, read(noise.base.handle(), &self.repeat)),
                (
                    binding::DETAIL_NOISE,
                    read(noise.detail.handle(), &self.repeat),
                ),
                (binding::IMAGE, Resource::StorageImage(image.handle())),
            ],
        )?;
        let r = frame.recorder;
        let extent = frame.extent();
        frame.begin_pass(pattern.label())?;
        r.transition(depth, ImageUse::DepthAttachment, ImageUse::DepthShaderRead);
        r.use_image(image, ImageUse::General);
        let blocks = |side: u32| side.div_ceil(pattern.block).div_ceil(VOLUME_TILE);
        let groups = [blocks(extent.width), blocks(extent.height), 1];
        self.pass.dispatch(r, &self.compute, slot, &[], groups)?;
        r.use_image(image, ImageUse::ShaderRead);
        r.transition(depth, ImageUse::DepthShaderRead, ImageUse::DepthAttachment);
        frame.end_pass()?;
        Ok(())
    }
}
