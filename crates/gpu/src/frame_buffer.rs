//! Data that changes every frame (line vertices of a spark, lights, segments for a
//! compute pass): one host-visible buffer per frame in flight, mapped for its whole
//! life, written only after that slot's fence, and replaced by a larger one when a
//! frame needs more, up to what one descriptor of the device may span.

use std::marker::PhantomData;
use std::sync::Arc;

use ash::vk;
use gpu_allocator::MemoryLocation;

use crate::{Buffer, Device, FRAMES_IN_FLIGHT, GpuError, Result};

/// Per-frame-in-flight buffers of `T`, usable as vertex, index or storage buffers
/// (whatever `usage` says). They grow to the next power of two, never shrink, and
/// never past the device's `maxStorageBufferRange` (storage) or
/// `maxUniformBufferRange` (uniform), so one descriptor always spans the whole buffer.
pub struct FrameBuffer<T: bytemuck::Pod> {
    device: Arc<Device>,
    name: &'static str,
    usage: vk::BufferUsageFlags,
    min_bytes: u64,
    max_bytes: u64,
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
        let info = device.info();
        let mut max_bytes = u64::MAX;
        if usage.contains(vk::BufferUsageFlags::STORAGE_BUFFER) {
            max_bytes = max_bytes.min(u64::from(info.max_storage_buffer_range));
        }
        if usage.contains(vk::BufferUsageFlags::UNIFORM_BUFFER) {
            max_bytes = max_bytes.min(u64::from(info.max_uniform_buffer_range));
        }
        let min_bytes = (min_items.max(1) * std::mem::size_of::<T>()) as u64;
        Self {
            device: device.clone(),
            name,
            usage,
            min_bytes: min_bytes.min(max_bytes),
            max_bytes,
            buffers: (0..FRAMES_IN_FLIGHT).map(|_| None).collect(),
            lens: vec![0; FRAMES_IN_FLIGHT],
            _items: PhantomData,
        }
    }

    /// Writes `items` into slot `slot`'s buffer, growing it first if needed, and
    /// returns it. The caller has waited on the slot's fence, so neither the write nor
    /// dropping the old buffer can touch memory the GPU is reading. An empty `items`
    /// still yields a buffer (of the minimum size), so descriptors always have one.
    /// `items` too large for one descriptor is `GpuError::TooLarge`, and nothing is
    /// written.
    pub fn write(&mut self, slot: usize, items: &[T]) -> Result<&Buffer> {
        self.check(items.len())?;
        let bytes = std::mem::size_of_val(items) as u64;
        let entry = &mut self.buffers[slot];
        if entry.as_ref().is_none_or(|b| b.size() < bytes) {
            let size = bytes
                .next_power_of_two()
                .max(self.min_bytes)
                .min(self.max_bytes);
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

    /// Whether `count` items fit one buffer: `GpuError::TooLarge` if not.
    pub fn check(&self, count: usize) -> Result<()> {
        let bytes = (count as u64).saturating_mul(std::mem::size_of::<T>() as u64);
        if bytes > self.max_bytes {
            return Err(GpuError::TooLarge {
                what: self.name,
                bytes,
                most: self.max_bytes,
            });
        }
        Ok(())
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
