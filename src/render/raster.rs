//! The raster pass: draws a `Scene` (its visible objects lit by the three lights,
//! the frame's line vertices, and the axes and light markers as the view asks) into
//! the frame's output. Pipelines are built once; the scene's meshes are mirrored on
//! the GPU and re-uploaded when added or replaced; the old buffers are dropped, and the
//! device destroys them once their frames are done.

use std::sync::Arc;

use glam::{Mat4, Vec3};
use gpu::{
    BindingSets, Blend, Buffer, Device, FRAMES_IN_FLIGHT, FrameBuffer, GraphicsPipeline,
    GraphicsPipelineDesc, LoadOp, MemoryLocation, PipelineLayout, Recorder, Resource, ShaderModule,
    VertexAttribute, vk,
};
use mesh::{LineVertex, Vertex};
use slotmap::SecondaryMap;

use super::frame::{Frame, GpuSetup};
use super::gpu_mesh::GpuMesh;
use super::uniforms::{DrawPush, FrameUniforms};
use super::{interface, shaders};
use crate::logic::detail::Detail;
use crate::logic::material::Material;
use crate::logic::scene::{MeshId, PolygonMode, Scene};

/// One fragment shader's pipelines, one per polygon mode.
struct Shaded {
    fill: GraphicsPipeline,
    line: GraphicsPipeline,
    point: GraphicsPipeline,
}

impl Shaded {
    fn new(
        device: &Arc<Device>,
        layout: &PipelineLayout,
        fill: &GraphicsPipelineDesc<'_>,
    ) -> gpu::Result<Self> {
        let wire = fill
            .polygon_mode(vk::PolygonMode::LINE)
            .cull_mode(vk::CullModeFlags::NONE);
        Ok(Self {
            fill: GraphicsPipeline::new(device, layout, fill)?,
            line: GraphicsPipeline::new(device, layout, &wire)?,
            point: GraphicsPipeline::new(
                device,
                layout,
                &wire.polygon_mode(vk::PolygonMode::POINT),
            )?,
        })
    }

    fn get(&self, mode: PolygonMode) -> &GraphicsPipeline {
        match mode {
            PolygonMode::Fill => &self.fill,
            PolygonMode::Line => &self.line,
            PolygonMode::Point => &self.point,
        }
    }
}

/// The solid pipelines, all built at start-up: lit by the three lights, lit by the
/// spark's lights too (a separate shader, so that scenes without them do not pay for
/// their loop), and the outline edges.
struct LitPipelines {
    plain: Shaded,
    sparks: Shaded,
    /// Line mode pulled towards the camera, so edges win over their own faces.
    edges: GraphicsPipeline,
}

impl LitPipelines {
    /// The pipeline for `mode`, with the spark's lights when the scene has some.
    fn get(&self, mode: PolygonMode, spark_lights: bool) -> &GraphicsPipeline {
        if spark_lights {
            &self.sparks
        } else {
            &self.plain
        }
        .get(mode)
    }
}

const MARKER_RADIUS: f32 = 0.12;
const AXES_LENGTH: f32 = 3.0;
/// The x and z axes lie in the ground plane; lifting them a hair keeps them from
/// z-fighting with it.
const AXES_LIFT: Mat4 = Mat4::from_cols_array(&[
    1.0, 0.0, 0.0, 0.0, 0.0, 1.0, 0.0, 0.0, 0.0, 0.0, 1.0, 0.0, 0.0, 0.005, 0.0, 1.0,
]);

pub struct RasterPass {
    device: Arc<Device>,
    /// The tessellation uploaded for meshes that have a reduced one.
    detail: Detail,
    /// The scene's meshes on the GPU, with the version each was uploaded at.
    meshes: SecondaryMap<MeshId, (u64, GpuMesh)>,
    marker: GpuMesh,
    axes: Buffer,
    axes_vertex_count: u32,
    uniforms: Vec<Buffer>,
    /// The frame uniforms' set for each frame in flight.
    sets: BindingSets,
    lines: FrameBuffer<LineVertex>,
    overlay_lines: FrameBuffer<LineVertex>,
    lit: LitPipelines,
    line_pipeline: GraphicsPipeline,
    /// Lines drawn over everything (no depth test): an editor's handles.
    overlay_pipeline: GraphicsPipeline,
    layout: PipelineLayout,
}

impl RasterPass {
    /// Wireframe views draw lines of polygons.
    pub const REQUIREMENTS: gpu::Requirements = gpu::Requirements {
        features: gpu::Features::of(&[gpu::Feature::FillModeNonSolid]),
        limits: gpu::Limits::NONE,
    };

    /// Uploads `scene`'s meshes and builds the pipelines for `setup`'s targets.
    pub fn new(setup: &GpuSetup<'_>, scene: &Scene) -> gpu::Result<Self> {
        let device = setup.device;
        let mut meshes = SecondaryMap::new();
        for (id, entry) in scene.meshes() {
            meshes.insert(
                id,
                (
                    entry.version,
                    GpuMesh::upload(device, entry.at(setup.detail))?,
                ),
            );
        }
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

        let stages = vk::ShaderStageFlags::VERTEX | vk::ShaderStageFlags::FRAGMENT;
        let sets = BindingSets::new(
            device,
            interface::raster::BINDINGS,
            stages,
            FRAMES_IN_FLIGHT,
        )?;
        let mut uniforms = Vec::new();
        for slot in 0..FRAMES_IN_FLIGHT {
            let buffer = Buffer::new(
                device,
                "frame uniforms",
                std::mem::size_of::<FrameUniforms>() as u64,
                vk::BufferUsageFlags::UNIFORM_BUFFER,
                MemoryLocation::CpuToGpu,
            )?;
            sets.write(
                slot,
                interface::raster::binding::FRAME,
                Resource::Buffer(&buffer),
            )?;
            uniforms.push(buffer);
        }
        let layout = PipelineLayout::new(
            device,
            &[sets.layout()],
            std::mem::size_of::<DrawPush>() as u32,
            stages,
        )?;
        let (lit, line_pipeline, overlay_pipeline) = pipelines(setup, &layout)?;
        Ok(Self {
            device: device.clone(),
            detail: setup.detail,
            meshes,
            marker,
            axes,
            axes_vertex_count: axes_lines.len() as u32,
            uniforms,
            sets,
            lines: FrameBuffer::new(
                device,
                "dynamic lines",
                vk::BufferUsageFlags::VERTEX_BUFFER,
                4096,
            ),
            overlay_lines: FrameBuffer::new(
                device,
                "overlay lines",
                vk::BufferUsageFlags::VERTEX_BUFFER,
                1024,
            ),
            lit,
            line_pipeline,
            overlay_pipeline,
            layout,
        })
    }

    /// Bytes of line vertex buffer held per frame in flight (it grows, never shrinks).
    pub fn line_capacity(&self) -> Vec<u64> {
        self.lines.capacities()
    }

    /// Meshes resident on the GPU (the scene's plus the light marker).
    pub fn mesh_count(&self) -> usize {
        self.meshes.len() + 1
    }

    /// Brings the GPU meshes in line with `scene`: uploads new and replaced meshes,
    /// and drops the buffers of replaced and removed ones (the device destroys them
    /// once the frames in flight are done with them).
    fn sync_meshes(&mut self, scene: &Scene) -> gpu::Result<()> {
        self.meshes.retain(|id, _| scene.mesh(id).is_some());
        for (id, entry) in scene.meshes() {
            if self
                .meshes
                .get(id)
                .is_some_and(|(v, _)| *v == entry.version)
            {
                continue;
            }
            let fresh = GpuMesh::mapped(&self.device, entry.at(self.detail))?;
            self.meshes.insert(id, (entry.version, fresh));
        }
        Ok(())
    }

    /// Records the scene as pass "raster": clears the output and depth, draws, and
    /// leaves the output in `ColorAttachment` use.
    pub fn record(&mut self, frame: &mut Frame<'_>, scene: &Scene) -> gpu::Result<()> {
        self.record_with(
            frame,
            scene,
            LoadOp::Clear(scene.clear_color.extend(1.0).to_array()),
        )
    }

    /// As `record`, starting from `load` (a scene drawn over an earlier pass's
    /// colour and depth with `LoadOp::Load`).
    pub fn record_with(
        &mut self,
        frame: &mut Frame<'_>,
        scene: &Scene,
        load: LoadOp,
    ) -> gpu::Result<()> {
        self.sync_meshes(scene)?;
        let mut lights = scene.lights;
        lights.movable = frame.light;
        let lights = lights.all();
        let slot = frame.slot;
        self.uniforms[slot].write(
            0,
            &[FrameUniforms::new(
                frame.camera.view_proj(),
                frame.camera.eye,
                lights,
                &scene.spark_lights,
            )],
        )?;
        let lines = write_lines(&mut self.lines, slot, &scene.lines)?;
        let overlay_lines = write_lines(&mut self.overlay_lines, slot, &scene.overlay_lines)?;
        frame.begin_pass("raster")?;
        let recorder = frame.recorder;
        let view = frame.view;
        recorder.begin_rendering(frame.targets, frame.output, load)?;
        recorder.bind_graphics_set(&self.layout, 0, self.sets.set(slot)?);

        if view.outline {
            // A flat fill in each object's own colour, its edges drawn over it.
            recorder.bind_graphics_pipeline(&self.lit.plain.fill);
            self.draw_objects(recorder, scene, |m| Material::emissive(outline_fill(m)))?;
            recorder.bind_graphics_pipeline(&self.lit.edges);
            self.draw_objects(recorder, scene, |m| Material::emissive(outline_edge(m)))?;
        } else {
            recorder.bind_graphics_pipeline(
                self.lit
                    .get(view.polygon_mode, !scene.spark_lights.is_empty()),
            );
            self.draw_objects(recorder, scene, |m| *m)?;
        }
        if view.light_markers {
            recorder.bind_graphics_pipeline(&self.lit.plain.fill);
            for light in lights {
                let marker = Material::emissive(light.color / light.color.max_element().max(1e-3));
                recorder.push_constants(
                    &self.layout,
                    &DrawPush::new(Mat4::from_translation(light.position), &marker),
                )?;
                self.marker.draw(recorder)?;
            }
        }
        if lines && let Some((buffer, count)) = self.lines.get(slot) {
            self.draw_lines(recorder, &self.line_pipeline, Mat4::IDENTITY, buffer, count)?;
        }
        if view.axes {
            let count = self.axes_vertex_count as usize;
            self.draw_lines(recorder, &self.line_pipeline, AXES_LIFT, &self.axes, count)?;
        }
        if overlay_lines && let Some((buffer, count)) = self.overlay_lines.get(slot) {
            self.draw_lines(
                recorder,
                &self.overlay_pipeline,
                Mat4::IDENTITY,
                buffer,
                count,
            )?;
        }
        recorder.end_rendering()?;
        frame.end_pass()?;
        Ok(())
    }

    /// Draws `count` line vertices of `buffer` with `pipeline`, moved by `transform`.
    fn draw_lines(
        &self,
        recorder: &Recorder<'_>,
        pipeline: &GraphicsPipeline,
        transform: Mat4,
        buffer: &Buffer,
        count: usize,
    ) -> gpu::Result<()> {
        recorder.bind_graphics_pipeline(pipeline);
        recorder.push_constants(
            &self.layout,
            &DrawPush::new(transform, &Material::emissive(Vec3::ONE)),
        )?;
        recorder.bind_vertex_buffer(buffer)?;
        recorder.draw(count as u32, 0)
    }

    fn draw_objects(
        &self,
        recorder: &Recorder<'_>,
        scene: &Scene,
        material: impl Fn(&Material) -> Material,
    ) -> gpu::Result<()> {
        for object in scene.visible_objects() {
            let Some((_, mesh)) = self.meshes.get(object.mesh) else {
                continue;
            };
            recorder.push_constants(
                &self.layout,
                &DrawPush::new(object.transform, &material(&object.material)),
            )?;
            mesh.draw(recorder)?;
        }
        Ok(())
    }
}

/// Writes `lines` into `buffer`'s `slot`; whether there are any to draw.
fn write_lines(
    buffer: &mut FrameBuffer<LineVertex>,
    slot: usize,
    lines: &[LineVertex],
) -> gpu::Result<bool> {
    if !lines.is_empty() {
        buffer.write(slot, lines)?;
    }
    Ok(!lines.is_empty())
}

// A line vertex's position and colour sit where a mesh vertex's position and normal
// do, so that the line pipeline takes the lit pipeline's attributes.
const _: () = assert!(
    std::mem::offset_of!(LineVertex, position) == std::mem::offset_of!(Vertex, position)
        && std::mem::offset_of!(LineVertex, color) == std::mem::offset_of!(Vertex, normal)
        && std::mem::size_of::<LineVertex>() == std::mem::size_of::<Vertex>()
);

/// The lit pipelines, the line pipeline and the overlay's (lines with no depth test).
fn pipelines(
    setup: &GpuSetup<'_>,
    layout: &PipelineLayout,
) -> gpu::Result<(LitPipelines, GraphicsPipeline, GraphicsPipeline)> {
    let device = setup.device;
    // Lighting per fragment at full detail, per vertex at reduced detail; each with and
    // without the spark's lights.
    let [lit_vert, lit_frag, sparks_vert, sparks_frag] = match setup.detail {
        Detail::Full => [
            shaders::LIT_VERT,
            shaders::LIT_FRAG,
            shaders::LIT_VERT,
            shaders::LIT_SPARKS_FRAG,
        ],
        Detail::Reduced => [
            shaders::LIT_VERTEX_VERT,
            shaders::LIT_VERTEX_FRAG,
            shaders::LIT_SPARKS_VERTEX_VERT,
            shaders::LIT_VERTEX_FRAG,
        ],
    }
    .map(|code| ShaderModule::new(device, code));
    let (lit_vert, lit_frag, sparks_vert, sparks_frag) =
        (lit_vert?, lit_frag?, sparks_vert?, sparks_frag?);
    let lines_vert = ShaderModule::new(device, shaders::LINES_VERT)?;
    let lines_frag = ShaderModule::new(device, shaders::LINES_FRAG)?;
    let attributes = [
        VertexAttribute {
            location: 0,
            format: vk::Format::R32G32B32_SFLOAT,
            offset: std::mem::offset_of!(Vertex, position) as u32,
        },
        VertexAttribute {
            location: 1,
            format: vk::Format::R32G32B32_SFLOAT,
            offset: std::mem::offset_of!(Vertex, normal) as u32,
        },
    ];
    let lit = GraphicsPipelineDesc::new(
        &lit_vert,
        &lit_frag,
        std::mem::size_of::<Vertex>() as u32,
        &attributes,
    )
    .targets(setup.color_format, Some(gpu::DEPTH_FORMAT), setup.samples);
    let lit = LitPipelines {
        plain: Shaded::new(device, layout, &lit)?,
        sparks: Shaded::new(
            device,
            layout,
            &GraphicsPipelineDesc {
                vertex: &sparks_vert,
                fragment: &sparks_frag,
                ..lit
            },
        )?,
        edges: GraphicsPipeline::new(
            device,
            layout,
            &lit.polygon_mode(vk::PolygonMode::LINE)
                .cull_mode(vk::CullModeFlags::NONE)
                .depth_bias(true),
        )?,
    };
    // Line vertices share the lit layout (a const assertion above checks it).
    let lines_desc = GraphicsPipelineDesc::new(
        &lines_vert,
        &lines_frag,
        std::mem::size_of::<LineVertex>() as u32,
        &attributes,
    )
    .targets(setup.color_format, Some(gpu::DEPTH_FORMAT), setup.samples)
    .topology(vk::PrimitiveTopology::LINE_LIST)
    .cull_mode(vk::CullModeFlags::NONE)
    .blend(Blend::Opaque);
    let line = GraphicsPipeline::new(device, layout, &lines_desc)?;
    let overlay = GraphicsPipeline::new(device, layout, &lines_desc.depth(false, false))?;
    Ok((lit, line, overlay))
}

/// The flat colour of an object in outline mode: its diffuse colour, unlit.
pub fn outline_fill(material: &Material) -> Vec3 {
    material.diffuse * 0.8 + material.emission
}

/// The colour of an object's edges in outline mode: a lighter shade of its own.
pub fn outline_edge(material: &Material) -> Vec3 {
    (material.diffuse * 2.2 + Vec3::splat(0.12)).min(Vec3::ONE)
}
