//! The renderer: GPU copies of a scene's meshes, the pipelines, and the recording of
//! one frame. Safe Rust over `gpu`; built once per program, never per frame.

mod dynamic_lines;
mod uniforms;

use std::sync::Arc;

use glam::{Mat4, Vec3};
use gpu::{
    Blend, Buffer, DescriptorPool, DescriptorSet, DescriptorSetLayout, Device, FRAMES_IN_FLIGHT,
    GraphicsPipeline, GraphicsPipelineDesc, ImageHandle, ImageUse, MemoryLocation, PipelineLayout,
    Recorder, RenderTargets, ShaderModule, VertexAttribute, vk,
};
use mesh::{LineVertex, Vertex};

use crate::material::Material;
use crate::scene::{PolygonMode, Scene, ViewOptions};
use crate::shaders;
use dynamic_lines::DynamicLines;
pub use uniforms::{DrawPush, FrameUniforms};

/// Where the camera is and how it projects, for one frame.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct CameraView {
    pub view: Mat4,
    pub projection: Mat4,
    pub eye: Vec3,
}

impl CameraView {
    pub fn view_proj(&self) -> Mat4 {
        self.projection * self.view
    }
}

struct GpuMesh {
    vertices: Buffer,
    indices: Buffer,
    index_count: u32,
}

impl GpuMesh {
    fn upload(device: &Arc<Device>, mesh: &mesh::Mesh) -> gpu::Result<Self> {
        Ok(Self {
            vertices: Buffer::with_data(
                device,
                "mesh vertices",
                vk::BufferUsageFlags::VERTEX_BUFFER,
                &mesh.vertices,
            )?,
            indices: Buffer::with_data(
                device,
                "mesh indices",
                vk::BufferUsageFlags::INDEX_BUFFER,
                &mesh.indices,
            )?,
            index_count: mesh.indices.len() as u32,
        })
    }

    fn draw(&self, recorder: &Recorder<'_>) {
        recorder.bind_vertex_buffer(&self.vertices);
        recorder.bind_index_buffer(&self.indices);
        recorder.draw_indexed(self.index_count, 0);
    }
}

/// The solid pipelines, one per polygon mode plus the outline edges, all built at
/// start-up.
struct LitPipelines {
    fill: GraphicsPipeline,
    line: GraphicsPipeline,
    point: GraphicsPipeline,
    /// Line mode pulled towards the camera, so edges win over their own faces.
    edges: GraphicsPipeline,
}

impl LitPipelines {
    fn get(&self, mode: PolygonMode) -> &GraphicsPipeline {
        match mode {
            PolygonMode::Fill => &self.fill,
            PolygonMode::Line => &self.line,
            PolygonMode::Point => &self.point,
        }
    }
}

const MARKER_RADIUS: f32 = 0.12;
const AXES_LENGTH: f32 = 3.0;
/// The x and z axes lie in the ground plane; lifting them a hair keeps them from
/// z-fighting with it.
const AXES_LIFT: Mat4 = Mat4::from_cols_array(&[
    1.0, 0.0, 0.0, 0.0, 0.0, 1.0, 0.0, 0.0, 0.0, 0.0, 1.0, 0.0, 0.0, 0.005, 0.0, 1.0,
]);

pub struct Renderer {
    meshes: Vec<GpuMesh>,
    marker: GpuMesh,
    axes: Buffer,
    axes_vertex_count: u32,
    uniforms: Vec<Buffer>,
    sets: Vec<DescriptorSet>,
    dynamic_lines: DynamicLines,
    lit: LitPipelines,
    lines: GraphicsPipeline,
    layout: PipelineLayout,
    _pool: DescriptorPool,
    _set_layout: DescriptorSetLayout,
}

impl Renderer {
    /// Uploads `scene`'s meshes and builds the pipelines for targets of
    /// `color_format` with `samples` MSAA samples.
    pub fn new(
        device: &Arc<Device>,
        scene: &Scene,
        color_format: vk::Format,
        samples: vk::SampleCountFlags,
    ) -> gpu::Result<Self> {
        let meshes = scene
            .meshes
            .iter()
            .map(|m| GpuMesh::upload(device, m))
            .collect::<gpu::Result<Vec<_>>>()?;
        let marker_mesh = mesh::uv_sphere(MARKER_RADIUS, 16, 8)
            .map_err(|e| gpu::GpuError::Invalid(e.to_string()))?;
        let marker = GpuMesh::upload(device, &marker_mesh)?;
        let axes_lines = mesh::axes(AXES_LENGTH);
        let axes = Buffer::with_data(
            device,
            "axes",
            vk::BufferUsageFlags::VERTEX_BUFFER,
            &axes_lines,
        )?;

        let set_layout = DescriptorSetLayout::new(
            device,
            &[(
                0,
                vk::DescriptorType::UNIFORM_BUFFER,
                vk::ShaderStageFlags::VERTEX | vk::ShaderStageFlags::FRAGMENT,
            )],
        )?;
        let pool = DescriptorPool::new(
            device,
            FRAMES_IN_FLIGHT as u32,
            &[(vk::DescriptorType::UNIFORM_BUFFER, FRAMES_IN_FLIGHT as u32)],
        )?;
        let mut uniforms = Vec::new();
        let mut sets = Vec::new();
        for _ in 0..FRAMES_IN_FLIGHT {
            let buffer = Buffer::new(
                device,
                "frame uniforms",
                std::mem::size_of::<FrameUniforms>() as u64,
                vk::BufferUsageFlags::UNIFORM_BUFFER,
                MemoryLocation::CpuToGpu,
            )?;
            let set = pool.allocate(&set_layout)?;
            pool.write_buffer(set, 0, vk::DescriptorType::UNIFORM_BUFFER, &buffer);
            uniforms.push(buffer);
            sets.push(set);
        }
        let layout = PipelineLayout::new(
            device,
            &[&set_layout],
            std::mem::size_of::<DrawPush>() as u32,
            vk::ShaderStageFlags::VERTEX | vk::ShaderStageFlags::FRAGMENT,
        )?;

        let lit_vert = ShaderModule::new(device, shaders::LIT_VERT)?;
        let lit_frag = ShaderModule::new(device, shaders::LIT_FRAG)?;
        let lines_vert = ShaderModule::new(device, shaders::LINES_VERT)?;
        let lines_frag = ShaderModule::new(device, shaders::LINES_FRAG)?;
        let lit_attributes = [
            VertexAttribute {
                location: 0,
                format: vk::Format::R32G32B32_SFLOAT,
                offset: 0,
            },
            VertexAttribute {
                location: 1,
                format: vk::Format::R32G32B32_SFLOAT,
                offset: 12,
            },
        ];
        let lit = GraphicsPipelineDesc::new(
            &lit_vert,
            &lit_frag,
            std::mem::size_of::<Vertex>() as u32,
            &lit_attributes,
        )
        .targets(color_format, Some(gpu::DEPTH_FORMAT), samples);
        let wire = lit
            .polygon_mode(vk::PolygonMode::LINE)
            .cull_mode(vk::CullModeFlags::NONE);
        let lit = LitPipelines {
            fill: GraphicsPipeline::new(device, &layout, &lit)?,
            line: GraphicsPipeline::new(device, &layout, &wire)?,
            point: GraphicsPipeline::new(
                device,
                &layout,
                &wire.polygon_mode(vk::PolygonMode::POINT),
            )?,
            edges: GraphicsPipeline::new(device, &layout, &wire.depth_bias(true))?,
        };
        // Line vertices share the lit layout: position at 0, colour at 12.
        let lines_desc = GraphicsPipelineDesc::new(
            &lines_vert,
            &lines_frag,
            std::mem::size_of::<LineVertex>() as u32,
            &lit_attributes,
        )
        .targets(color_format, Some(gpu::DEPTH_FORMAT), samples)
        .topology(vk::PrimitiveTopology::LINE_LIST)
        .cull_mode(vk::CullModeFlags::NONE)
        .blend(Blend::Opaque);
        let lines = GraphicsPipeline::new(device, &layout, &lines_desc)?;

        Ok(Self {
            meshes,
            marker,
            axes,
            axes_vertex_count: axes_lines.len() as u32,
            uniforms,
            sets,
            dynamic_lines: DynamicLines::new(device),
            lit,
            lines,
            layout,
            _pool: pool,
            _set_layout: set_layout,
        })
    }

    fn draw_objects(
        &self,
        recorder: &Recorder<'_>,
        scene: &Scene,
        material: impl Fn(&Material) -> Material,
    ) {
        for object in &scene.objects {
            recorder.push_constants(
                &self.layout,
                &DrawPush::new(object.transform, &material(&object.material)),
            );
            self.meshes[object.mesh.0].draw(recorder);
        }
    }

    /// Bytes of line vertex buffer held per frame in flight (it grows, never shrinks).
    pub fn line_capacity(&self) -> Vec<u64> {
        self.dynamic_lines.capacities()
    }

    /// Meshes resident on the GPU (the scene's plus the light marker).
    pub fn mesh_count(&self) -> usize {
        self.meshes.len() + 1
    }

    /// Records a whole frame into `output`: clear, the scene's objects, then axes and
    /// light markers as `view` asks, and leaves `output` ready for `next`. `slot` is the
    /// frame-in-flight index; its uniform buffer is written here, so the slot's fence
    /// must have been waited on.
    #[allow(clippy::too_many_arguments)]
    pub fn record_frame(
        &mut self,
        recorder: &Recorder<'_>,
        slot: usize,
        targets: &RenderTargets,
        output: ImageHandle,
        next: ImageUse,
        scene: &Scene,
        camera: &CameraView,
        view: &ViewOptions,
    ) -> gpu::Result<()> {
        let lights = scene.lights.all();
        self.uniforms[slot].write(
            0,
            &[FrameUniforms::new(camera.view_proj(), camera.eye, lights)],
        )?;
        recorder.begin_render(targets, output, scene.clear_color.extend(1.0).to_array());
        recorder.bind_graphics_set(&self.layout, 0, self.sets[slot]);

        if view.outline {
            // A flat fill in each object's own colour, its edges drawn over it.
            recorder.bind_graphics_pipeline(&self.lit.fill);
            self.draw_objects(recorder, scene, |m| Material::emissive(outline_fill(m)));
            recorder.bind_graphics_pipeline(&self.lit.edges);
            self.draw_objects(recorder, scene, |m| Material::emissive(outline_edge(m)));
        } else {
            recorder.bind_graphics_pipeline(self.lit.get(view.polygon_mode));
            self.draw_objects(recorder, scene, |m| *m);
        }
        if view.light_markers {
            recorder.bind_graphics_pipeline(&self.lit.fill);
            for light in lights {
                let marker = Material::emissive(light.color / light.color.max_element().max(1e-3));
                recorder.push_constants(
                    &self.layout,
                    &DrawPush::new(Mat4::from_translation(light.position), &marker),
                );
                self.marker.draw(recorder);
            }
        }
        if !scene.lines.is_empty() {
            let buffer = self.dynamic_lines.write(slot, &scene.lines)?;
            recorder.bind_graphics_pipeline(&self.lines);
            recorder.push_constants(
                &self.layout,
                &DrawPush::new(Mat4::IDENTITY, &Material::emissive(Vec3::ONE)),
            );
            recorder.bind_vertex_buffer(buffer);
            recorder.draw(scene.lines.len() as u32, 0);
        }
        if view.axes {
            recorder.bind_graphics_pipeline(&self.lines);
            recorder.push_constants(
                &self.layout,
                &DrawPush::new(AXES_LIFT, &Material::emissive(Vec3::ONE)),
            );
            recorder.bind_vertex_buffer(&self.axes);
            recorder.draw(self.axes_vertex_count, 0);
        }
        recorder.end_render(output, next);
        Ok(())
    }
}

/// The flat colour of an object in outline mode: its diffuse colour, unlit.
pub fn outline_fill(material: &Material) -> Vec3 {
    material.diffuse * 0.8 + material.emission
}

/// The colour of an object's edges in outline mode: a lighter shade of its own.
pub fn outline_edge(material: &Material) -> Vec3 {
    (material.diffuse * 2.2 + Vec3::splat(0.12)).min(Vec3::ONE)
}
