//! Data that changes every frame (line vertices of a spark, lights, segments for a
//! compute pass): one host-visible buffer per frame in flight, mapped for its whole
//! life, written only after that slot's fence, and replaced by a larger one when a
//! frame needs more.

use std::marker::PhantomData;
use std::sync::Arc;

use ash::vk;
use gpu_allocator::MemoryLocation;

use crate::{Buffer, Device, FRAMES_IN_FLIGHT, Result};

/// Per-frame-in-flight buffers of `T`, usable as vertex, index or storage buffers
/// (whatever `usage` says). They grow to the next power of two, never shrink.
pub struct FrameBuffer<T: bytemuck::Pod> {
    device: Arc<Device>,
    name: &'static str,
    usage: vk::BufferUsageFlags,
    min_bytes: u64,
    buffers: Vec<Option<Buffer>>,
    lens: Vec<usize>,
    _items: PhantomData<T>,
}

impl<T: bytemuck::Pod> FrameBuffer<T> {
    /// No memory is allocated until the first write; `min_items` sizes the first one.
    pub fn new(
        device: &Arc<Device>,
        name: &'static str,
        usage: vk::BufferUsageFlags,
        min_items: usize,
    ) -> Self {
        Self {
            device: device.clone(),
            name,
            usage,
            min_bytes: (min_items.max(1) * std::mem::size_of::<T>()) as u64,
            buffers: (0..FRAMES_IN_FLIGHT).map(|_| None).collect(),
            lens: vec![0; FRAMES_IN_FLIGHT],
            _items: PhantomData,
        }
    }

    /// Writes `items` into slot `slot`'s buffer, growing it first if needed, and
    /// returns it. The caller has waited on the slot's fence, so neither the write nor
    /// dropping the old buffer can touch memory the GPU is reading. An empty `items`
    /// still yields a buffer (of the minimum size), so descriptors always have one.
    pub fn write(&mut self, slot: usize, items: &[T]) -> Result<&Buffer> {
        let bytes = std::mem::size_of_val(items) as u64;
        let entry = &mut self.buffers[slot];
        if entry.as_ref().is_none_or(|b| b.size() < bytes) {
            let size = bytes.next_power_of_two().max(self.min_bytes);
            *entry = Some(Buffer::new(
                &self.device,
                self.name,
                size,
                self.usage,
                MemoryLocation::CpuToGpu,
            )?);
        }
        let buffer = entry.as_mut().expect("created above");
        buffer.write(0, items)?;
        self.lens[slot] = items.len();
        Ok(buffer)
    }

    /// Slot `slot`'s buffer and how many items its last write put there.
    pub fn get(&self, slot: usize) -> Option<(&Buffer, usize)> {
        self.buffers[slot].as_ref().map(|b| (b, self.lens[slot]))
    }

    /// Bytes held by each slot's buffer (0 before its first write).
    pub fn capacities(&self) -> Vec<u64> {
        self.buffers
            .iter()
            .map(|b| b.as_ref().map_or(0, Buffer::size))
            .collect()
    }
}
