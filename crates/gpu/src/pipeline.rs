use std::sync::Arc;

use ash::vk;

use crate::release::Raw;
use crate::{DescriptorSetLayout, Device, GpuError, Result, ShaderModule};

/// Descriptor set layouts plus one push-constant range shared by all stages.
pub struct PipelineLayout {
    device: Arc<Device>,
    pub(crate) raw: vk::PipelineLayout,
    pub(crate) push_stages: vk::ShaderStageFlags,
    push_size: u32,
}

impl PipelineLayout {
    pub fn new(
        device: &Arc<Device>,
        set_layouts: &[&DescriptorSetLayout],
        push_size: u32,
        push_stages: vk::ShaderStageFlags,
    ) -> Result<Self> {
        let limit = device.info().max_push_constants_size;
        if push_size > limit {
            return Err(GpuError::Invalid(format!(
                "{push_size} bytes of push constants; the device allows {limit}"
            )));
        }
        let sets: Vec<_> = set_layouts.iter().map(|l| l.raw).collect();
        let ranges = [vk::PushConstantRange {
            stage_flags: push_stages,
            offset: 0,
            size: push_size,
        }];
        let mut info = vk::PipelineLayoutCreateInfo::default().set_layouts(&sets);
        if push_size > 0 {
            info = info.push_constant_ranges(&ranges);
        }
        // SAFETY: valid device and create info.
        let raw = unsafe { device.raw.create_pipeline_layout(&info, None)? };
        Ok(Self {
            device: device.clone(),
            raw,
            push_stages,
            push_size,
        })
    }

    pub fn push_size(&self) -> u32 {
        self.push_size
    }
}

impl Drop for PipelineLayout {
    fn drop(&mut self) {
        self.device.release(Raw::PipelineLayout(self.raw));
    }
}

/// One interleaved vertex attribute: location, format, byte offset.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub struct VertexAttribute {
    pub location: u32,
    pub format: vk::Format,
    pub offset: u32,
}

/// How the fragments of a pipeline are combined with the target.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub enum Blend {
    Opaque,
    Additive,
    /// Premultiplied alpha: the fragment's colour plus the target's times one minus
    /// the fragment's alpha.
    Premultiplied,
}

/// Everything a graphics pipeline is, for dynamic rendering (no render pass).
/// Viewport and scissor are dynamic, so a pipeline survives a resize.
#[derive(Clone, Copy)]
pub struct GraphicsPipelineDesc<'a> {
    pub vertex: &'a ShaderModule,
    pub fragment: &'a ShaderModule,
    pub vertex_stride: u32,
    pub attributes: &'a [VertexAttribute],
    pub topology: vk::PrimitiveTopology,
    pub polygon_mode: vk::PolygonMode,
    pub cull_mode: vk::CullModeFlags,
    pub depth_test: bool,
    pub depth_write: bool,
    /// Pulls lines and points towards the camera so they win over the faces they outline.
    pub depth_bias: bool,
    pub blend: Blend,
    pub color_format: vk::Format,
    pub depth_format: Option<vk::Format>,
    pub samples: vk::SampleCountFlags,
}

impl<'a> GraphicsPipelineDesc<'a> {
    /// Opaque, depth-tested, back-face-culled filled triangles.
    pub fn new(
        vertex: &'a ShaderModule,
        fragment: &'a ShaderModule,
        vertex_stride: u32,
        attributes: &'a [VertexAttribute],
    ) -> Self {
        Self {
            vertex,
            fragment,
            vertex_stride,
            attributes,
            topology: vk::PrimitiveTopology::TRIANGLE_LIST,
            polygon_mode: vk::PolygonMode::FILL,
            cull_mode: vk::CullModeFlags::BACK,
            depth_test: true,
            depth_write: true,
            depth_bias: false,
            blend: Blend::Opaque,
            color_format: vk::Format::R8G8B8A8_SRGB,
            depth_format: None,
            samples: vk::SampleCountFlags::TYPE_1,
        }
    }

    pub fn targets(
        mut self,
        color: vk::Format,
        depth: Option<vk::Format>,
        samples: vk::SampleCountFlags,
    ) -> Self {
        self.color_format = color;
        self.depth_format = depth;
        self.samples = samples;
        self
    }

    pub fn topology(mut self, topology: vk::PrimitiveTopology) -> Self {
        self.topology = topology;
        self
    }

    pub fn polygon_mode(mut self, mode: vk::PolygonMode) -> Self {
        self.polygon_mode = mode;
        self
    }

    pub fn cull_mode(mut self, cull: vk::CullModeFlags) -> Self {
        self.cull_mode = cull;
        self
    }

    pub fn depth(mut self, test: bool, write: bool) -> Self {
        self.depth_test = test;
        self.depth_write = write;
        self
    }

    pub fn depth_bias(mut self, on: bool) -> Self {
        self.depth_bias = on;
        self
    }

    pub fn blend(mut self, blend: Blend) -> Self {
        self.blend = blend;
        self
    }
}

/// A graphics pipeline, built once at start-up.
pub struct GraphicsPipeline {
    device: Arc<Device>,
    pub(crate) raw: vk::Pipeline,
}

impl GraphicsPipeline {
    pub fn new(
        device: &Arc<Device>,
        layout: &PipelineLayout,
        desc: &GraphicsPipelineDesc<'_>,
    ) -> Result<Self> {
        let stages = [
            vk::PipelineShaderStageCreateInfo::default()
                .stage(vk::ShaderStageFlags::VERTEX)
                .module(desc.vertex.raw)
                .name(c"main"),
            vk::PipelineShaderStageCreateInfo::default()
                .stage(vk::ShaderStageFlags::FRAGMENT)
                .module(desc.fragment.raw)
                .name(c"main"),
        ];
        // No attributes: a pass that makes its vertices in the shader (full-screen).
        let binding = [vk::VertexInputBindingDescription {
            binding: 0,
            stride: desc.vertex_stride,
            input_rate: vk::VertexInputRate::VERTEX,
        }];
        let bindings: &[_] = if desc.attributes.is_empty() {
            &[]
        } else {
            &binding
        };
        let attributes: Vec<_> = desc
            .attributes
            .iter()
            .map(|a| vk::VertexInputAttributeDescription {
                location: a.location,
                binding: 0,
                format: a.format,
                offset: a.offset,
            })
            .collect();
        let vertex_input = vk::PipelineVertexInputStateCreateInfo::default()
            .vertex_binding_descriptions(bindings)
            .vertex_attribute_descriptions(&attributes);
        let input_assembly =
            vk::PipelineInputAssemblyStateCreateInfo::default().topology(desc.topology);
        let viewport = vk::PipelineViewportStateCreateInfo::default()
            .viewport_count(1)
            .scissor_count(1);
        let mut raster = vk::PipelineRasterizationStateCreateInfo::default()
            .polygon_mode(desc.polygon_mode)
            .cull_mode(desc.cull_mode)
            .front_face(vk::FrontFace::COUNTER_CLOCKWISE)
            .line_width(1.0);
        if desc.depth_bias {
            raster = raster
                .depth_bias_enable(true)
                .depth_bias_constant_factor(-1.0)
                .depth_bias_slope_factor(-1.0);
        }
        let multisample =
            vk::PipelineMultisampleStateCreateInfo::default().rasterization_samples(desc.samples);
        let depth = vk::PipelineDepthStencilStateCreateInfo::default()
            .depth_test_enable(desc.depth_test && desc.depth_format.is_some())
            .depth_write_enable(desc.depth_write && desc.depth_format.is_some())
            .depth_compare_op(vk::CompareOp::LESS_OR_EQUAL);
        let attachment = [blend_state(desc.blend)];
        let blend = vk::PipelineColorBlendStateCreateInfo::default().attachments(&attachment);
        let dynamic_states = [vk::DynamicState::VIEWPORT, vk::DynamicState::SCISSOR];
        let dynamic = vk::PipelineDynamicStateCreateInfo::default().dynamic_states(&dynamic_states);
        let color_formats = [desc.color_format];
        let mut rendering = vk::PipelineRenderingCreateInfo::default()
            .color_attachment_formats(&color_formats)
            .depth_attachment_format(desc.depth_format.unwrap_or(vk::Format::UNDEFINED));
        let info = vk::GraphicsPipelineCreateInfo::default()
            .stages(&stages)
            .vertex_input_state(&vertex_input)
            .input_assembly_state(&input_assembly)
            .viewport_state(&viewport)
            .rasterization_state(&raster)
            .multisample_state(&multisample)
            .depth_stencil_state(&depth)
            .color_blend_state(&blend)
            .dynamic_state(&dynamic)
            .layout(layout.raw)
            .push_next(&mut rendering);
        // SAFETY: every referenced object is alive for the call.
        let raw = unsafe {
            device
                .raw
                .create_graphics_pipelines(vk::PipelineCache::null(), &[info], None)
                .map_err(|(_, e)| e)?[0]
        };
        Ok(Self {
            device: device.clone(),
            raw,
        })
    }
}

impl Drop for GraphicsPipeline {
    fn drop(&mut self) {
        self.device.release(Raw::Pipeline(self.raw));
    }
}

/// A compute pipeline from one shader.
pub struct ComputePipeline {
    device: Arc<Device>,
    pub(crate) raw: vk::Pipeline,
    /// The layout it was made with.
    pub(crate) layout: vk::PipelineLayout,
}

impl ComputePipeline {
    pub fn new(
        device: &Arc<Device>,
        layout: &PipelineLayout,
        shader: &ShaderModule,
    ) -> Result<Self> {
        Self::specialized(device, layout, shader, &[])
    }

    /// The pipeline with `constants[i]` as the shader's specialization constant `i`
    /// (`layout(constant_id = i) const uint ...`): the driver compiles the shader with
    /// them as literals, so loops over them can be unrolled.
    pub fn specialized(
        device: &Arc<Device>,
        layout: &PipelineLayout,
        shader: &ShaderModule,
        constants: &[u32],
    ) -> Result<Self> {
        let entries: Vec<vk::SpecializationMapEntry> = (0..constants.len() as u32)
            .map(|i| {
                vk::SpecializationMapEntry::default()
                    .constant_id(i)
                    .offset(4 * i)
                    .size(4)
            })
            .collect();
        let data: &[u8] = bytemuck::cast_slice(constants);
        let specialization = vk::SpecializationInfo::default()
            .map_entries(&entries)
            .data(data);
        let stage = vk::PipelineShaderStageCreateInfo::default()
            .stage(vk::ShaderStageFlags::COMPUTE)
            .module(shader.raw)
            .name(c"main")
            .specialization_info(&specialization);
        let info = vk::ComputePipelineCreateInfo::default()
            .stage(stage)
            .layout(layout.raw);
        // SAFETY: every referenced object is alive for the call.
        let raw = unsafe {
            device
                .raw
                .create_compute_pipelines(vk::PipelineCache::null(), &[info], None)
                .map_err(|(_, e)| e)?[0]
        };
        Ok(Self {
            device: device.clone(),
            raw,
            layout: layout.raw,
        })
    }
}

impl Drop for ComputePipeline {
    fn drop(&mut self) {
        self.device.release(Raw::Pipeline(self.raw));
    }
}

fn blend_state(blend: Blend) -> vk::PipelineColorBlendAttachmentState {
    let state = vk::PipelineColorBlendAttachmentState::default()
        .color_write_mask(vk::ColorComponentFlags::RGBA);
    match blend {
        Blend::Opaque => state,
        Blend::Additive => state
            .blend_enable(true)
            .src_color_blend_factor(vk::BlendFactor::ONE)
            .dst_color_blend_factor(vk::BlendFactor::ONE)
            .color_blend_op(vk::BlendOp::ADD)
            .src_alpha_blend_factor(vk::BlendFactor::ONE)
            .dst_alpha_blend_factor(vk::BlendFactor::ONE)
            .alpha_blend_op(vk::BlendOp::ADD),
        Blend::Premultiplied => state
            .blend_enable(true)
            .src_color_blend_factor(vk::BlendFactor::ONE)
            .dst_color_blend_factor(vk::BlendFactor::ONE_MINUS_SRC_ALPHA)
            .color_blend_op(vk::BlendOp::ADD)
            .src_alpha_blend_factor(vk::BlendFactor::ONE)
            .dst_alpha_blend_factor(vk::BlendFactor::ONE_MINUS_SRC_ALPHA)
            .alpha_blend_op(vk::BlendOp::ADD),
    }
}
