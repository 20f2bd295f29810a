//! storm's volumetric clouds over the raster frame: the medium baked on the CPU
//! (`clouds::volume::Baked`: density and the depth towards the sun) is uploaded as two
//! 3-D textures; each frame a compute pass marches one ray a pixel through them,
//! stopped at the raster depth, lit by the sun, the sky and the bolt's sampled points,
//! into a storage image; a full-screen pass lays it over the frame, alpha-blended so
//! the frame shows through by the clouds' transmittance.

use std::sync::Arc;

use clouds::volume::{Baked, PointLight, VolumeParams};
use gpu::{
    Blend, ComputePass, ComputePipeline, Device, FRAMES_IN_FLIGHT, FrameBuffer, Image, ImageDesc,
    ImageUse, Resource, Sampler, SamplerDesc, ShaderModule, vk,
};

use super::composite::Composite;
use super::frame::{Frame, GpuSetup};
use super::interface::common::{GpuLight, MAX_SPARK_LIGHTS};
use super::interface::volume::{BINDINGS, VOLUME_TILE, VolumeUniforms, binding};
use super::interface::volume_composite;
use super::shaders;

const IMAGE_FORMAT: vk::Format = vk::Format::R16G16B16A16_SFLOAT;

/// The baked medium on the GPU.
struct Textures {
    density: Image,
    sun_depth: Image,
    lo: glam::Vec3,
    hi: glam::Vec3,
}

pub struct VolumePass {
    device: Arc<Device>,
    uniforms: FrameBuffer<VolumeUniforms>,
    pass: ComputePass,
    compute: ComputePipeline,
    composite: Composite,
    image: Option<Image>,
    textures: Option<Textures>,
    linear: Sampler,
    nearest: Sampler,
    /// Frames drawn so far, for the jitter's seed.
    frames: u32,
}

fn texels(values: &[f32]) -> &[u8] {
    bytemuck::cast_slice(values)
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
            volume_composite::binding::IMAGE,
            shaders::VOLUME_COMPOSITE_FRAG,
            Blend::Alpha,
        )?;
        Ok(Self {
            device: device.clone(),
            uniforms: FrameBuffer::new(
                device,
                "volume uniforms",
                vk::BufferUsageFlags::UNIFORM_BUFFER,
                1,
            ),
            pass,
            compute,
            composite,
            image: None,
            textures: None,
            linear: Sampler::new(device, SamplerDesc::LINEAR_CLAMP)?,
            nearest: Sampler::new(device, SamplerDesc::NEAREST_CLAMP)?,
            frames: 0,
        })
    }

    /// Uploads `baked` in place of the last bake (`None`: no clouds to draw).
    pub fn upload(&mut self, baked: Option<&Baked>) -> gpu::Result<()> {
        let Some(baked) = baked else {
            self.textures = None;
            return Ok(());
        };
        let [width, height, depth] = baked.dims;
        let extent = vk::Extent3D {
            width,
            height,
            depth,
        };
        let usage = vk::ImageUsageFlags::SAMPLED | vk::ImageUsageFlags::TRANSFER_DST;
        let desc = ImageDesc::new_3d(extent, vk::Format::R32_SFLOAT, usage);
        let density = Image::new(&self.device, "cloud density", desc)?;
        density.upload(texels(&baked.density), ImageUse::ShaderRead)?;
        let sun_depth = Image::new(&self.device, "cloud depth to the sun", desc)?;
        sun_depth.upload(texels(&baked.sun_depth), ImageUse::ShaderRead)?;
        self.textures = Some(Textures {
            density,
            sun_depth,
            lo: baked.lo,
            hi: baked.hi,
        });
        Ok(())
    }

    /// Records the clouds over the frame, after the raster pass (the output in
    /// `ColorAttachment` use, the depth as the raster pass left it), as passes
    /// "volume" and "volume composite"; nothing when nothing is uploaded.
    pub fn record(
        &mut self,
        frame: &mut Frame<'_>,
        params: &VolumeParams,
        lights: &[PointLight],
        exposure: f32,
    ) -> anyhow::Result<()> {
        let Some(textures) = &self.textures else {
            return Ok(());
        };
        let extent = frame.extent();
        if self
            .image
            .as_ref()
            .is_none_or(|image| image.handle().extent() != extent)
        {
            let desc = ImageDesc::new_2d(
                extent.width,
                extent.height,
                IMAGE_FORMAT,
                vk::ImageUsageFlags::STORAGE | vk::ImageUsageFlags::SAMPLED,
            );
            self.image = Some(Image::new(&self.device, "clouds", desc)?);
        }
        let image = self.image.as_ref().expect("made above");
        let v4 = |v: glam::Vec3, w: f32| v.extend(w).to_array();
        let mut gpu_lights = [GpuLight {
            position: [0.0; 4],
            color: [0.0; 4],
        }; MAX_SPARK_LIGHTS as usize];
        let count = lights.len().min(gpu_lights.len());
        for (slot, light) in gpu_lights.iter_mut().zip(lights) {
            *slot = GpuLight {
                position: v4(light.position, 1.0),
                color: v4(light.intensity, 0.0),
            };
        }
        self.frames = self.frames.wrapping_add(1);
        let uniforms = VolumeUniforms {
            inverse_view_proj: frame.camera.view_proj().inverse().to_cols_array_2d(),
            eye: v4(frame.camera.eye, 1.0),
            lo: v4(textures.lo, 0.0),
            hi: v4(textures.hi, 0.0),
            medium: [
                params.scattering,
                params.absorption,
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
            sun: v4(params.sun, params.light_radius),
            sky: v4(params.sky, exposure),
            size: [
                extent.width,
                extent.height,
                params.steps.clamp(1, clouds::volume::MAX_STEPS),
                count as u32,
            ],
            counts: [
                params.shadow_steps.max(1),
                self.frames.wrapping_mul(0x9E37_79B9),
                0,
                0,
            ],
            lights: gpu_lights,
        };
        let slot = frame.slot;
        let depth = frame.targets.depth();
        let sampled = |image, sampler, layout_use| Resource::Sampled {
            image,
            sampler,
            layout_use,
        };
        self.pass.sets().write_all(
            slot,
            &[
                (
                    binding::UNIFORMS,
                    Resource::Buffer(self.uniforms.write(slot, &[uniforms])?),
                ),
                (
                    binding::DENSITY,
                    sampled(
                        textures.density.handle(),
                        &self.linear,
                        ImageUse::ShaderRead,
                    ),
                ),
                (
                    binding::SUN_DEPTH,
                    sampled(
                        textures.sun_depth.handle(),
                        &self.linear,
                        ImageUse::ShaderRead,
                    ),
                ),
                (
                    binding::DEPTH,
                    sampled(depth, &self.nearest, ImageUse::DepthShaderRead),
                ),
                (binding::IMAGE, Resource::StorageImage(image.handle())),
            ],
        )?;
        let r = frame.recorder;
        frame.begin_pass("volume")?;
        r.transition(depth, ImageUse::DepthAttachment, ImageUse::DepthShaderRead);
        r.use_image(image, ImageUse::General);
        let groups = [
            extent.width.div_ceil(VOLUME_TILE),
            extent.height.div_ceil(VOLUME_TILE),
            1,
        ];
        self.pass.dispatch(r, &self.compute, slot, &[], groups)?;
        r.use_image(image, ImageUse::ShaderRead);
        r.transition(depth, ImageUse::DepthShaderRead, ImageUse::DepthAttachment);
        frame.end_pass()?;

        self.composite.record(
            frame,
            "volume composite",
            image.handle(),
            &self.nearest,
            None,
        )?;
        Ok(())
    }
}
