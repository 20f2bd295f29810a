//! A full-screen pass that lays images compute passes wrote over the frame, blended
//! as its fragment shader and `Blend` say, within an optional scissor: the live glow's
//! (additive) and the volumetric clouds' with the glow between them (premultiplied
//! alpha).

use gpu::{
    Binding, BindingSets, Blend, FRAMES_IN_FLIGHT, GraphicsPipeline, GraphicsPipelineDesc,
    ImageHandle, ImageUse, LoadOp, PipelineLayout, Resource, Sampler, ShaderModule, vk,
};

use super::frame::{Frame, GpuSetup};
use super::shaders;

pub struct Composite {
    sets: BindingSets,
    layout: PipelineLayout,
    pipeline: GraphicsPipeline,
}

impl Composite {
    /// The pass of `fragment` (SPIR-V), whose one set is `bindings` (sampled
    /// images) and whose push constants are `push_size` bytes, blended by `blend`.
    pub fn new(
        setup: &GpuSetup<'_>,
        bindings: &'static [Binding],
        fragment: &[u8],
        push_size: u32,
        blend: Blend,
    ) -> gpu::Result<Self> {
        let device = setup.device;
        let stage = vk::ShaderStageFlags::FRAGMENT;
        let sets = BindingSets::new(device, bindings, stage, FRAMES_IN_FLIGHT)?;
        let layout = PipelineLayout::new(device, &[sets.layout()], push_size, stage)?;
        let vert = ShaderModule::new(device, shaders::FULLSCREEN_VERT)?;
        let frag = ShaderModule::new(device, fragment)?;
        let desc = GraphicsPipelineDesc::new(&vert, &frag, 0, &[])
            .targets(setup.color_format, Some(gpu::DEPTH_FORMAT), setup.samples)
            .cull_mode(vk::CullModeFlags::NONE)
            .depth(false, false)
            .blend(blend);
        let pipeline = GraphicsPipeline::new(device, &layout, &desc)?;
        Ok(Self {
            sets,
            layout,
            pipeline,
        })
    }

    /// Records pass `name`: `images` (each at its binding through its sampler, in
    /// `ShaderRead` use) over
    /// the frame's output (in `ColorAttachment` use) with `push` as the push
    /// constants, only within `scissor` when given.
    pub fn record(
        &self,
        frame: &mut Frame<'_>,
        name: &'static str,
        push: &[u32],
        images: &[(u32, ImageHandle, &Sampler)],
        scissor: Option<vk::Rect2D>,
    ) -> anyhow::Result<()> {
        let slot = frame.slot;
        let resources: Vec<(u32, Resource<'_>)> = images
            .iter()
            .map(|&(binding, image, sampler)| {
                (
                    binding,
                    Resource::Sampled {
                        image,
                        sampler,
                        layout_use: ImageUse::ShaderRead,
                    },
                )
            })
            .collect();
        self.sets.write_all(slot, &resources)?;
        let r = frame.recorder;
        frame.begin_pass(name)?;
        r.begin_rendering(
            frame.targets,
            frame.output,
            LoadOp::Load {
                output_from: ImageUse::ColorAttachment,
            },
        )?;
        if let Some(rect) = scissor {
            r.set_scissor(rect)?;
        }
        r.bind_graphics_pipeline(&self.pipeline);
        r.bind_graphics_set(&self.layout, 0, self.sets.set(slot)?);
        if !push.is_empty() {
            r.push_words(&self.layout, push)?;
        }
        r.draw(3, 0)?;
        r.end_rendering()?;
        frame.end_pass()?;
        Ok(())
    }
}
