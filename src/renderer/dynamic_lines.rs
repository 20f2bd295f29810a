//! Line vertices that change every frame (sparks): one host-visible buffer per frame
//! in flight, mapped for its whole life, written only after that slot's fence says
//! the GPU is done with it, and replaced by a larger one when a frame needs more.

use std::sync::Arc;

use gpu::{Buffer, Device, FRAMES_IN_FLIGHT, MemoryLocation, vk};
use mesh::LineVertex;

const MIN_BYTES: u64 = 64 * 1024;

pub struct DynamicLines {
    device: Arc<Device>,
    buffers: Vec<Option<Buffer>>,
}

impl DynamicLines {
    pub fn new(device: &Arc<Device>) -> Self {
        Self {
            device: device.clone(),
            buffers: (0..FRAMES_IN_FLIGHT).map(|_| None).collect(),
        }
    }

    /// Writes `lines` into slot `slot`'s buffer, growing it first if needed. The caller
    /// has waited on the slot's fence, so neither the write nor dropping the old
    /// buffer can touch memory the GPU is reading.
    pub fn write(&mut self, slot: usize, lines: &[LineVertex]) -> gpu::Result<&Buffer> {
        let bytes = std::mem::size_of_val(lines) as u64;
        let entry = &mut self.buffers[slot];
        if entry.as_ref().is_none_or(|b| b.size() < bytes) {
            let size = bytes.next_power_of_two().max(MIN_BYTES);
            *entry = Some(Buffer::new(
                &self.device,
                "dynamic lines",
                size,
                vk::BufferUsageFlags::VERTEX_BUFFER,
                MemoryLocation::CpuToGpu,
            )?);
        }
        let buffer = entry.as_mut().expect("created above");
        buffer.write(0, lines)?;
        Ok(buffer)
    }

    pub fn capacities(&self) -> Vec<u64> {
        self.buffers
            .iter()
            .map(|b| b.as_ref().map_or(0, Buffer::size))
            .collect()
    }
}
