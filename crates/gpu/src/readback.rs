use std::sync::Arc;

use ash::vk;
use gpu_allocator::MemoryLocation;

use crate::{Buffer, Device, GpuError, ImageHandle, Recorder, Result};

/// Row pitch alignment for readbacks: copies land at a pitch that is a multiple of
/// this, as real GPUs prefer, and `rgba8` strips the padding.
pub const ROW_ALIGNMENT: u32 = 256;

/// A host-visible buffer that receives an RGBA8 image (the offscreen target).
pub struct Readback {
    buffer: Buffer,
    extent: vk::Extent2D,
    row_pitch: u32,
}

impl Readback {
    pub fn new(device: &Arc<Device>, extent: vk::Extent2D) -> Result<Self> {
        let row_pitch = row_pitch(extent.width);
        let buffer = Buffer::new(
            device,
            "readback",
            u64::from(row_pitch) * u64::from(extent.height),
            vk::BufferUsageFlags::TRANSFER_DST,
            MemoryLocation::GpuToCpu,
        )?;
        Ok(Self {
            buffer,
            extent,
            row_pitch,
        })
    }

    /// Records the copy of `image` (in `CopySource` use, same extent) into the buffer.
    pub fn record_copy(&self, recorder: &Recorder<'_>, image: ImageHandle) -> Result<()> {
        recorder.copy_image_to_buffer(image, &self.buffer, self.row_pitch / 4)
    }

    pub fn extent(&self) -> vk::Extent2D {
        self.extent
    }

    /// The pixels, tightly packed, top row first. Valid once the copy's submission
    /// has finished. Host memory that cannot be had for them is an error, not an
    /// abort.
    pub fn rgba8(&self) -> Result<Vec<u8>> {
        let data = self.buffer.mapped().unwrap_or(&[]);
        unpack_rows(data, self.extent.width, self.extent.height, self.row_pitch)
    }
}

pub(crate) fn row_pitch(width: u32) -> u32 {
    (width * 4).div_ceil(ROW_ALIGNMENT) * ROW_ALIGNMENT
}

fn unpack_rows(data: &[u8], width: u32, height: u32, pitch: u32) -> Result<Vec<u8>> {
    let row = (width * 4) as usize;
    let mut out = Vec::new();
    out.try_reserve_exact(row * height as usize)
        .map_err(|e| GpuError::Invalid(format!("reading back a {width}x{height} image: {e}")))?;
    for y in 0..height as usize {
        let start = y * pitch as usize;
        out.extend_from_slice(&data[start..start + row]);
    }
    Ok(out)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn pitch_is_aligned_and_large_enough() {
        for width in [1, 63, 64, 65, 333, 1280] {
            let pitch = row_pitch(width);
            assert_eq!(pitch % ROW_ALIGNMENT, 0);
            assert!(pitch >= width * 4 && pitch < width * 4 + ROW_ALIGNMENT);
        }
    }

    #[test]
    fn padding_is_stripped() {
        let pitch = row_pitch(3);
        let mut data = vec![0xAAu8; (pitch * 2) as usize];
        data[..12].copy_from_slice(&[1; 12]);
        data[pitch as usize..pitch as usize + 12].copy_from_slice(&[2; 12]);
        let out = unpack_rows(&data, 3, 2, pitch).unwrap();
        assert_eq!(out.len(), 24);
        assert!(out[..12].iter().all(|&b| b == 1));
        assert!(out[12..].iter().all(|&b| b == 2));
    }
}
