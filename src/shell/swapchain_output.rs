//! A window's swapchain as the frame loop's output: acquire, submit and present, and
//! recreation after a resize or a suboptimal or out-of-date swapchain, always in the
//! format the frame loop's pipelines were built for.

use std::sync::Arc;

use anyhow::Context;
use gpu::{
    Acquired, Device, Frames, ImageHandle, ImageUse, PresentPreference, Semaphore, Surface,
    Swapchain, vk,
};
use winit::window::Window;

use crate::shell::frame_loop::Output;

/// The format asked of a window's swapchain (the surface may give another).
pub const WINDOW_FORMAT: vk::Format = vk::Format::B8G8R8A8_SRGB;

/// A window's swapchain as the frame loop's output. `None` while the window has no
/// area.
pub struct SwapchainOutput {
    swapchain: Option<Swapchain>,
    surface: Surface,
    device: Arc<Device>,
    window: Arc<Window>,
    pub present: PresentPreference,
    pub needs_recreate: bool,
    /// The format of the first swapchain (`WINDOW_FORMAT` if the window had no area
    /// then), which the frame loop's pipelines are built for: every later one keeps
    /// it. `None` only while the first is made.
    format: Option<vk::Format>,
}

impl SwapchainOutput {
    /// The output and its first swapchain (none while the window has no area: then
    /// format is `WINDOW_FORMAT`).
    pub fn new(
        device: &Arc<Device>,
        surface: Surface,
        window: Arc<Window>,
    ) -> anyhow::Result<Self> {
        let mut output = Self {
            swapchain: None,
            surface,
            device: device.clone(),
            window,
            present: PresentPreference::Fifo,
            needs_recreate: false,
            format: None,
        };
        output.recreate()?;
        output.format.get_or_insert(WINDOW_FORMAT);
        Ok(output)
    }

    pub fn swapchain(&self) -> Option<&Swapchain> {
        self.swapchain.as_ref()
    }

    fn window_extent(&self) -> vk::Extent2D {
        let size = self.window.inner_size();
        vk::Extent2D {
            width: size.width,
            height: size.height,
        }
    }

    /// A new swapchain for the window's size, in the format of the first; the device
    /// is idle.
    pub fn recreate(&mut self) -> anyhow::Result<()> {
        let swapchain = Swapchain::new(
            &self.device,
            &self.surface,
            self.window_extent(),
            self.present,
            self.swapchain.as_ref(),
            self.format,
        )?;
        self.swapchain = swapchain;
        if let Some(s) = &self.swapchain {
            self.format = Some(s.format());
        }
        Ok(())
    }
}

impl Output for SwapchainOutput {
    fn format(&self) -> vk::Format {
        self.format.unwrap_or(WINDOW_FORMAT)
    }

    fn extent(&self) -> vk::Extent2D {
        self.swapchain
            .as_ref()
            .map_or_else(|| self.window_extent(), Swapchain::extent)
    }

    fn final_use(&self) -> ImageUse {
        ImageUse::Present
    }

    fn acquire(
        &mut self,
        _slot: usize,
        acquired: &Semaphore,
    ) -> anyhow::Result<Option<(u32, ImageHandle)>> {
        let Some(swapchain) = &self.swapchain else {
            return Ok(None);
        };
        match swapchain.acquire(acquired)? {
            Acquired::Image { index, recreate } => {
                self.needs_recreate |= recreate;
                Ok(Some((index, swapchain.image(index))))
            }
            Acquired::OutOfDate => {
                self.needs_recreate = true;
                Ok(None)
            }
        }
    }

    fn submit(&mut self, frames: &mut Frames, index: u32) -> anyhow::Result<()> {
        let swapchain = self
            .swapchain
            .as_ref()
            .context("submitting with no swapchain")?;
        frames.submit(true, Some(swapchain.render_finished(index)))?;
        if swapchain.present(index)? {
            self.needs_recreate = true;
        }
        Ok(())
    }
}
