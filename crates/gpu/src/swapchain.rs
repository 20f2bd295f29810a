use std::sync::Arc;

use ash::{khr, vk};

use crate::{Device, GpuError, ImageHandle, Result, Semaphore, Surface};

/// What swapchain images are made for: drawn into, and copied from for screenshots.
const SWAPCHAIN_USAGE: vk::ImageUsageFlags = vk::ImageUsageFlags::from_raw(
    vk::ImageUsageFlags::COLOR_ATTACHMENT.as_raw() | vk::ImageUsageFlags::TRANSFER_SRC.as_raw(),
);

/// The present modes a program asks for: vsync'd, or as fast as possible.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum PresentPreference {
    Fifo,
    /// IMMEDIATE, else MAILBOX, else FIFO.
    Unlimited,
}

/// The swapchain, its image views and one render-finished semaphore per image
/// (a semaphore may only be re-signalled once the image it guarded is re-acquired).
pub struct Swapchain {
    device: Arc<Device>,
    loader: khr::swapchain::Device,
    raw: vk::SwapchainKHR,
    images: Vec<ImageHandle>,
    render_finished: Vec<Semaphore>,
    format: vk::Format,
    extent: vk::Extent2D,
    present_mode: vk::PresentModeKHR,
}

/// What acquiring gave.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Acquired {
    /// Draw into image `index`; `recreate` (suboptimal) asks for a new swapchain once
    /// this frame is presented.
    Image { index: u32, recreate: bool },
    /// The swapchain no longer matches the surface: recreate it and skip the frame.
    OutOfDate,
}

impl Swapchain {
    /// Creates a swapchain of `wanted` size (the surface's own extent wins where it
    /// has one). Returns `None` for a zero-sized (minimised) window: wait, don't
    /// create. `old` is retired by the new swapchain; the caller waits for the
    /// device to be idle before replacing it. With `keep`, the swapchain has that
    /// format (what the caller's pipelines were built for) or is refused with the
    /// reason; without it, an sRGB format is preferred.
    pub fn new(
        device: &Arc<Device>,
        surface: &Surface,
        wanted: vk::Extent2D,
        preference: PresentPreference,
        old: Option<&Swapchain>,
        keep: Option<vk::Format>,
    ) -> Result<Option<Self>> {
        // SAFETY: plain queries.
        let (caps, formats, modes) = unsafe {
            (
                surface
                    .loader
                    .get_physical_device_surface_capabilities(device.physical, surface.raw)?,
                surface
                    .loader
                    .get_physical_device_surface_formats(device.physical, surface.raw)?,
                surface
                    .loader
                    .get_physical_device_surface_present_modes(device.physical, surface.raw)?,
            )
        };
        let extent = choose_extent(&caps, wanted);
        if extent.width == 0 || extent.height == 0 {
            return Ok(None);
        }
        let format = choose_format(&formats, keep)?;
        let present_mode = choose_present_mode(&modes, preference);
        let mut image_count = caps.min_image_count + 1;
        if caps.max_image_count > 0 {
            image_count = image_count.min(caps.max_image_count);
        }
        let info = vk::SwapchainCreateInfoKHR::default()
            .surface(surface.raw)
            .min_image_count(image_count)
            .image_format(format.format)
            .image_color_space(format.color_space)
            .image_extent(extent)
            .image_array_layers(1)
            .image_usage(SWAPCHAIN_USAGE)
            .image_sharing_mode(vk::SharingMode::EXCLUSIVE)
            .pre_transform(caps.current_transform)
            .composite_alpha(vk::CompositeAlphaFlagsKHR::OPAQUE)
            .present_mode(present_mode)
            .clipped(true)
            .old_swapchain(old.map_or(vk::SwapchainKHR::null(), |o| o.raw));
        let loader = khr::swapchain::Device::new(&device.instance.raw, &device.raw);
        // SAFETY: valid surface and create info.
        let raw = unsafe { loader.create_swapchain(&info, None)? };
        let mut swapchain = Self {
            device: device.clone(),
            loader,
            raw,
            images: Vec::new(),
            render_finished: Vec::new(),
            format: format.format,
            extent,
            present_mode,
        };
        // SAFETY: raw was just created.
        let images = unsafe { swapchain.loader.get_swapchain_images(raw)? };
        for image in images {
            let view = crate::image::create_view(
                device,
                image,
                format.format,
                vk::ImageViewType::TYPE_2D,
            )?;
            swapchain.images.push(ImageHandle {
                raw: image,
                view,
                aspect: vk::ImageAspectFlags::COLOR,
                format: format.format,
                usage: SWAPCHAIN_USAGE,
                extent,
                extent3d: vk::Extent3D {
                    width: extent.width,
                    height: extent.height,
                    depth: 1,
                },
            });
            swapchain.render_finished.push(Semaphore::new(device)?);
        }
        Ok(Some(swapchain))
    }

    pub fn format(&self) -> vk::Format {
        self.format
    }

    pub fn extent(&self) -> vk::Extent2D {
        self.extent
    }

    pub fn present_mode(&self) -> vk::PresentModeKHR {
        self.present_mode
    }

    pub fn image(&self, index: u32) -> ImageHandle {
        self.images[index as usize]
    }

    pub fn render_finished(&self, index: u32) -> &Semaphore {
        &self.render_finished[index as usize]
    }

    pub fn acquire(&self, signal: &Semaphore) -> Result<Acquired> {
        // SAFETY: the semaphore is unsignalled: its frame slot's fence was waited on.
        let result = unsafe {
            self.loader
                .acquire_next_image(self.raw, u64::MAX, signal.raw, vk::Fence::null())
        };
        acquired(result)
    }

    /// Presents image `index` after its render-finished semaphore. Returns `true`
    /// when the swapchain should be recreated (out of date or suboptimal).
    pub fn present(&self, index: u32) -> Result<bool> {
        let waits = [self.render_finished[index as usize].raw];
        let swapchains = [self.raw];
        let indices = [index];
        let info = vk::PresentInfoKHR::default()
            .wait_semaphores(&waits)
            .swapchains(&swapchains)
            .image_indices(&indices);
        let queue = self.device.queue();
        // SAFETY: the image was acquired and rendered; the queue is locked.
        match unsafe { self.loader.queue_present(*queue, &info) } {
            Ok(suboptimal) => Ok(suboptimal),
            Err(vk::Result::ERROR_OUT_OF_DATE_KHR) => Ok(true),
            Err(e) => Err(e.into()),
        }
    }
}

impl Drop for Swapchain {
    fn drop(&mut self) {
        // SAFETY: the caller has waited for the device to be idle; semaphores drop
        // after this with their own Drop.
        unsafe {
            for image in &self.images {
                self.device.raw.destroy_image_view(image.view, None);
            }
            self.loader.destroy_swapchain(self.raw, None);
        }
    }
}

fn choose_extent(caps: &vk::SurfaceCapabilitiesKHR, wanted: vk::Extent2D) -> vk::Extent2D {
    if caps.current_extent.width != u32::MAX {
        return caps.current_extent;
    }
    vk::Extent2D {
        width: wanted
            .width
            .clamp(caps.min_image_extent.width, caps.max_image_extent.width),
        height: wanted
            .height
            .clamp(caps.min_image_extent.height, caps.max_image_extent.height),
    }
}

fn choose_format(
    formats: &[vk::SurfaceFormatKHR],
    keep: Option<vk::Format>,
) -> Result<vk::SurfaceFormatKHR> {
    if let Some(kept) = keep {
        return formats
            .iter()
            .find(|f| f.format == kept)
            .copied()
            .ok_or_else(|| {
                GpuError::Invalid(format!(
                    "the window's surface no longer offers {kept:?}, the format this \
                     program's pipelines were built for (it offers {:?}); a swapchain \
                     does not change format while running",
                    formats.iter().map(|f| f.format).collect::<Vec<_>>()
                ))
            });
    }
    let srgb = [vk::Format::B8G8R8A8_SRGB, vk::Format::R8G8B8A8_SRGB];
    Ok(formats
        .iter()
        .find(|f| srgb.contains(&f.format) && f.color_space == vk::ColorSpaceKHR::SRGB_NONLINEAR)
        .or_else(|| formats.first())
        .copied()
        .unwrap_or(vk::SurfaceFormatKHR {
            format: vk::Format::B8G8R8A8_SRGB,
            color_space: vk::ColorSpaceKHR::SRGB_NONLINEAR,
        }))
}

fn choose_present_mode(
    modes: &[vk::PresentModeKHR],
    preference: PresentPreference,
) -> vk::PresentModeKHR {
    match preference {
        PresentPreference::Fifo => vk::PresentModeKHR::FIFO,
        PresentPreference::Unlimited => {
            [vk::PresentModeKHR::IMMEDIATE, vk::PresentModeKHR::MAILBOX]
                .into_iter()
                .find(|m| modes.contains(m))
                .unwrap_or(vk::PresentModeKHR::FIFO)
        }
    }
}

/// An acquire result as the frame loop acts on it. A suboptimal image is still
/// acquired (its semaphore will signal), so it is drawn and presented, and the
/// swapchain is recreated before the next frame, as for out-of-date; lavapipe never
/// reports either on resize, so the window's resize event also counts.
fn acquired(result: std::result::Result<(u32, bool), vk::Result>) -> Result<Acquired> {
    match result {
        Ok((index, suboptimal)) => Ok(Acquired::Image {
            index,
            recreate: suboptimal,
        }),
        Err(vk::Result::ERROR_OUT_OF_DATE_KHR) => Ok(Acquired::OutOfDate),
        Err(e) => Err(e.into()),
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn suboptimal_asks_for_a_recreate() {
        let image = |recreate| Acquired::Image { index: 2, recreate };
        assert_eq!(acquired(Ok((2, false))).unwrap(), image(false));
        assert_eq!(acquired(Ok((2, true))).unwrap(), image(true));
        assert_eq!(
            acquired(Err(vk::Result::ERROR_OUT_OF_DATE_KHR)).unwrap(),
            Acquired::OutOfDate
        );
        assert!(acquired(Err(vk::Result::ERROR_DEVICE_LOST)).is_err());
    }

    #[test]
    fn unlimited_prefers_immediate_then_mailbox() {
        use vk::PresentModeKHR as M;
        let p = PresentPreference::Unlimited;
        assert_eq!(
            choose_present_mode(&[M::FIFO, M::MAILBOX, M::IMMEDIATE], p),
            M::IMMEDIATE
        );
        assert_eq!(choose_present_mode(&[M::FIFO, M::MAILBOX], p), M::MAILBOX);
        assert_eq!(choose_present_mode(&[M::FIFO], p), M::FIFO);
        assert_eq!(
            choose_present_mode(&[M::IMMEDIATE], PresentPreference::Fifo),
            M::FIFO
        );
    }

    #[test]
    fn extent_follows_the_surface_or_clamps_the_wish() {
        let mut caps = vk::SurfaceCapabilitiesKHR {
            current_extent: vk::Extent2D {
                width: 640,
                height: 480,
            },
            min_image_extent: vk::Extent2D {
                width: 1,
                height: 1,
            },
            max_image_extent: vk::Extent2D {
                width: 4096,
                height: 4096,
            },
            ..Default::default()
        };
        let wanted = vk::Extent2D {
            width: 9000,
            height: 0,
        };
        assert_eq!(choose_extent(&caps, wanted), caps.current_extent);
        caps.current_extent = vk::Extent2D {
            width: u32::MAX,
            height: u32::MAX,
        };
        assert_eq!(
            choose_extent(&caps, wanted),
            vk::Extent2D {
                width: 4096,
                height: 1
            }
        );
    }

    #[test]
    fn srgb_format_is_preferred() {
        let formats = [
            vk::SurfaceFormatKHR {
                format: vk::Format::B8G8R8A8_UNORM,
                color_space: vk::ColorSpaceKHR::SRGB_NONLINEAR,
            },
            vk::SurfaceFormatKHR {
                format: vk::Format::B8G8R8A8_SRGB,
                color_space: vk::ColorSpaceKHR::SRGB_NONLINEAR,
            },
        ];
        assert_eq!(
            choose_format(&formats, None).unwrap().format,
            vk::Format::B8G8R8A8_SRGB
        );
    }

    /// A recreated swapchain keeps the format the frame loop's pipelines were built
    /// for, or refuses with the reason: it never switches format under them.
    #[test]
    fn a_recreated_swapchain_keeps_its_format_or_refuses() {
        let offered = |format| vk::SurfaceFormatKHR {
            format,
            color_space: vk::ColorSpaceKHR::SRGB_NONLINEAR,
        };
        let both = [
            offered(vk::Format::B8G8R8A8_SRGB),
            offered(vk::Format::B8G8R8A8_UNORM),
        ];
        let kept = choose_format(&both, Some(vk::Format::B8G8R8A8_UNORM)).unwrap();
        assert_eq!(
            kept.format,
            vk::Format::B8G8R8A8_UNORM,
            "not the preferred sRGB"
        );
        let only_srgb = [offered(vk::Format::B8G8R8A8_SRGB)];
        let refused = choose_format(&only_srgb, Some(vk::Format::B8G8R8A8_UNORM)).unwrap_err();
        assert!(
            refused
                .to_string()
                .contains("no longer offers B8G8R8A8_UNORM")
        );
    }
}
