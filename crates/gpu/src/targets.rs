use std::sync::Arc;

use ash::vk;

use crate::{Device, Image, ImageDesc, ImageHandle, Result};

pub const DEPTH_FORMAT: vk::Format = vk::Format::D32_SFLOAT;

/// The attachments a scene renders into besides its output: a multisampled colour
/// image (when MSAA is on; it resolves into the output) and a depth image. One set
/// serves every frame in flight: the barriers in `Recorder::begin_rendering` order
/// the frames' uses of it.
pub struct RenderTargets {
    pub(crate) msaa_color: Option<Image>,
    pub(crate) depth: Image,
    extent: vk::Extent2D,
    color_format: vk::Format,
    samples: vk::SampleCountFlags,
}

impl RenderTargets {
    pub fn new(
        device: &Arc<Device>,
        extent: vk::Extent2D,
        color_format: vk::Format,
        samples: vk::SampleCountFlags,
    ) -> Result<Self> {
        let msaa_color = if samples == vk::SampleCountFlags::TYPE_1 {
            None
        } else {
            let desc = ImageDesc::new_2d(
                extent.width,
                extent.height,
                color_format,
                vk::ImageUsageFlags::COLOR_ATTACHMENT,
            )
            .samples(samples);
            Some(Image::new(device, "msaa colour", desc)?)
        };
        // Kept after the pass (not transient), so a later pass can load it, and
        // sampled by passes that read the raster depth.
        let depth_desc = ImageDesc::new_2d(
            extent.width,
            extent.height,
            DEPTH_FORMAT,
            vk::ImageUsageFlags::DEPTH_STENCIL_ATTACHMENT | vk::ImageUsageFlags::SAMPLED,
        )
        .samples(samples);
        let depth = Image::new(device, "depth", depth_desc)?;
        Ok(Self {
            msaa_color,
            depth,
            extent,
            color_format,
            samples,
        })
    }

    pub fn extent(&self) -> vk::Extent2D {
        self.extent
    }

    pub fn color_format(&self) -> vk::Format {
        self.color_format
    }

    pub fn depth_format(&self) -> vk::Format {
        DEPTH_FORMAT
    }

    pub fn samples(&self) -> vk::SampleCountFlags {
        self.samples
    }

    /// The depth image, for passes that read it (`ImageUse::DepthShaderRead`) after
    /// the raster pass; multisampled when MSAA is on.
    pub fn depth(&self) -> ImageHandle {
        self.depth.handle()
    }
}
