//! The headless output: one image per frame slot, left in `CopySource` use at the end
//! of every frame, read back or not (never transitioned to `UNDEFINED`, which the
//! spec forbids as a new layout).

use std::sync::Arc;

use gpu::{
    Device, FRAMES_IN_FLIGHT, Frames, Image, ImageDesc, ImageHandle, ImageUse, Semaphore, vk,
};

use crate::shell::frame_loop::Output;

pub const OFFSCREEN_FORMAT: vk::Format = vk::Format::R8G8B8A8_SRGB;

pub struct Offscreen {
    images: Vec<Image>,
    extent: vk::Extent2D,
}

impl Offscreen {
    pub fn new(device: &Arc<Device>, extent: vk::Extent2D) -> gpu::Result<Self> {
        let images = (0..FRAMES_IN_FLIGHT)
            .map(|_| {
                let desc = ImageDesc::new_2d(
                    extent.width,
                    extent.height,
                    OFFSCREEN_FORMAT,
                    vk::ImageUsageFlags::COLOR_ATTACHMENT | vk::ImageUsageFlags::TRANSFER_SRC,
                );
                Image::new(device, "offscreen output", desc)
            })
            .collect::<gpu::Result<_>>()?;
        Ok(Self { images, extent })
    }
}

impl Output for Offscreen {
    fn format(&self) -> vk::Format {
        OFFSCREEN_FORMAT
    }

    fn extent(&self) -> vk::Extent2D {
        self.extent
    }

    fn final_use(&self) -> ImageUse {
        ImageUse::CopySource
    }

    fn acquire(
        &mut self,
        slot: usize,
        _acquired: &Semaphore,
    ) -> anyhow::Result<Option<(u32, ImageHandle)>> {
        Ok(Some((slot as u32, self.images[slot].handle())))
    }

    fn submit(&mut self, frames: &mut Frames, _index: u32) -> anyhow::Result<()> {
        Ok(frames.submit(false, None)?)
    }
}
