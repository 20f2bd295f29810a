use std::sync::Arc;

use gpu::{Buffer, Device, MemoryLocation, Recorder, vk};

/// A mesh's vertex and index buffers on the GPU.
pub struct GpuMesh {
    vertices: Buffer,
    indices: Buffer,
    index_count: u32,
}

impl GpuMesh {
    /// GPU-only buffers through a staging copy: start-up uploads.
    pub fn upload(device: &Arc<Device>, mesh: &mesh::Mesh) -> gpu::Result<Self> {
        if mesh.indices.is_empty() || mesh.vertices.is_empty() {
            return Self::mapped(device, mesh);
        }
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

    /// Host-visible buffers written in place: meshes added or replaced while frames
    /// are in flight, with no submit and no wait.
    pub fn mapped(device: &Arc<Device>, mesh: &mesh::Mesh) -> gpu::Result<Self> {
        let buffer = |name, usage, bytes: &[u8]| -> gpu::Result<Buffer> {
            let mut buffer = Buffer::new(
                device,
                name,
                bytes.len().max(4) as u64,
                usage,
                MemoryLocation::CpuToGpu,
            )?;
            buffer.write(0, bytes)?;
            Ok(buffer)
        };
        Ok(Self {
            vertices: buffer(
                "edited mesh vertices",
                vk::BufferUsageFlags::VERTEX_BUFFER,
                bytemuck::cast_slice(&mesh.vertices),
            )?,
            indices: buffer(
                "edited mesh indices",
                vk::BufferUsageFlags::INDEX_BUFFER,
                bytemuck::cast_slice(&mesh.indices),
            )?,
            index_count: mesh.indices.len() as u32,
        })
    }

    pub fn draw(&self, recorder: &Recorder<'_>) -> gpu::Result<()> {
        if self.index_count == 0 {
            return Ok(());
        }
        recorder.bind_vertex_buffer(&self.vertices)?;
        recorder.bind_index_buffer(&self.indices)?;
        recorder.draw_indexed(self.index_count, 0)
    }
}
