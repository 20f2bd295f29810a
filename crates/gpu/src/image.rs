use std::cell::Cell;
use std::sync::Arc;

use ash::vk;
use gpu_allocator::MemoryLocation;
use gpu_allocator::vulkan::{Allocation, AllocationCreateDesc, AllocationScheme};

use crate::release::Raw;
use crate::{Buffer, Device, GpuError, ImageUse, Result};

/// 2-D targets and textures, or 3-D volumes (cloud density fields).
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub enum ImageDimension {
    D2,
    D3,
}

/// What an image is: small and `Copy`, built with the constructors below.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub struct ImageDesc {
    pub dimension: ImageDimension,
    pub extent: vk::Extent3D,
    pub format: vk::Format,
    pub usage: vk::ImageUsageFlags,
    pub samples: vk::SampleCountFlags,
}

impl ImageDesc {
    pub fn new_2d(width: u32, height: u32, format: vk::Format, usage: vk::ImageUsageFlags) -> Self {
        Self {
            dimension: ImageDimension::D2,
            extent: vk::Extent3D {
                width,
                height,
                depth: 1,
            },
            format,
            usage,
            samples: vk::SampleCountFlags::TYPE_1,
        }
    }

    pub fn new_3d(extent: vk::Extent3D, format: vk::Format, usage: vk::ImageUsageFlags) -> Self {
        Self {
            dimension: ImageDimension::D3,
            extent,
            format,
            usage,
            samples: vk::SampleCountFlags::TYPE_1,
        }
    }

    pub fn samples(mut self, samples: vk::SampleCountFlags) -> Self {
        self.samples = samples;
        self
    }
}

/// An image handle that commands can name: a swapchain image or one of ours.
#[derive(Clone, Copy, Debug)]
pub struct ImageHandle {
    pub(crate) raw: vk::Image,
    pub(crate) view: vk::ImageView,
    pub(crate) aspect: vk::ImageAspectFlags,
    pub(crate) format: vk::Format,
    pub(crate) usage: vk::ImageUsageFlags,
    pub(crate) extent: vk::Extent2D,
    pub(crate) extent3d: vk::Extent3D,
}

impl ImageHandle {
    pub fn extent(&self) -> vk::Extent2D {
        self.extent
    }
}

/// An image with its memory and one view of the whole of it, and the use it was last
/// recorded in (`Recorder::use_image` moves it from there), so that passes do not
/// track it themselves.
pub struct Image {
    device: Arc<Device>,
    raw: vk::Image,
    view: vk::ImageView,
    allocation: Option<Allocation>,
    desc: ImageDesc,
    last_use: Cell<ImageUse>,
}

impl Image {
    pub fn new(device: &Arc<Device>, name: &str, desc: ImageDesc) -> Result<Self> {
        let e = desc.extent;
        if e.width == 0 || e.height == 0 || e.depth == 0 {
            return Err(GpuError::Invalid(format!(
                "image {name:?} of extent {}x{}x{}",
                e.width, e.height, e.depth
            )));
        }
        let image_type = match desc.dimension {
            ImageDimension::D2 => vk::ImageType::TYPE_2D,
            ImageDimension::D3 => vk::ImageType::TYPE_3D,
        };
        let info = vk::ImageCreateInfo::default()
            .image_type(image_type)
            .format(desc.format)
            .extent(desc.extent)
            .mip_levels(1)
            .array_layers(1)
            .samples(desc.samples)
            .tiling(vk::ImageTiling::OPTIMAL)
            .usage(desc.usage)
            .sharing_mode(vk::SharingMode::EXCLUSIVE)
            .initial_layout(vk::ImageLayout::UNDEFINED);
        // SAFETY: valid device and create info.
        let raw = unsafe { device.raw.create_image(&info, None)? };
        // SAFETY: raw was just created on this device.
        let requirements = unsafe { device.raw.get_image_memory_requirements(raw) };
        let allocation = device.allocator().allocate(&AllocationCreateDesc {
            name,
            requirements,
            location: MemoryLocation::GpuOnly,
            linear: false,
            allocation_scheme: AllocationScheme::GpuAllocatorManaged,
        });
        let allocation = match allocation {
            Ok(a) => a,
            Err(e) => {
                // SAFETY: unused image.
                unsafe { device.raw.destroy_image(raw, None) };
                return Err(e.into());
            }
        };
        let mut image = Self {
            device: device.clone(),
            raw,
            view: vk::ImageView::null(),
            allocation: Some(allocation),
            desc,
            last_use: Cell::new(ImageUse::Undefined),
        };
        let allocation = image.allocation.as_ref().expect("allocated above");
        // SAFETY: the allocation fits this image's requirements.
        unsafe {
            device
                .raw
                .bind_image_memory(raw, allocation.memory(), allocation.offset())?
        };
        let view_type = match desc.dimension {
            ImageDimension::D2 => vk::ImageViewType::TYPE_2D,
            ImageDimension::D3 => vk::ImageViewType::TYPE_3D,
        };
        image.view = create_view(device, raw, desc.format, view_type)?;
        Ok(image)
    }

    pub fn desc(&self) -> &ImageDesc {
        &self.desc
    }

    /// The use the last recorded command left the image in (`Undefined` when new).
    pub fn last_use(&self) -> ImageUse {
        self.last_use.get()
    }

    /// Makes the next `Recorder::use_image` start from `Undefined`: the contents
    /// are discarded (after an abandoned recording, or when nothing of them is read).
    pub fn forget_contents(&self) {
        self.last_use.set(ImageUse::Undefined);
    }

    pub(crate) fn set_last_use(&self, next: ImageUse) {
        self.last_use.set(next);
    }

    pub fn handle(&self) -> ImageHandle {
        ImageHandle {
            raw: self.raw,
            view: self.view,
            aspect: aspect_of(self.desc.format),
            format: self.desc.format,
            usage: self.desc.usage,
            extent: vk::Extent2D {
                width: self.desc.extent.width,
                height: self.desc.extent.height,
            },
            extent3d: self.desc.extent,
        }
    }

    /// Fills the whole image with tightly packed `texels` (rows, then slices of a
    /// 3-D image) through a staging buffer, leaving it in use `next`. Start-up and
    /// edit-time uploads, not per frame: it waits for its own copy.
    pub fn upload(&self, texels: &[u8], next: ImageUse) -> Result<()> {
        let e = self.desc.extent;
        let expected = u64::from(e.width)
            * u64::from(e.height)
            * u64::from(e.depth)
            * texel_bytes(self.desc.format)?;
        if texels.len() as u64 != expected {
            return Err(GpuError::Invalid(format!(
                "upload of {} bytes into an image of {expected}",
                texels.len()
            )));
        }
        let mut staging = Buffer::new(
            &self.device,
            "image staging",
            expected,
            vk::BufferUsageFlags::TRANSFER_SRC,
            MemoryLocation::CpuToGpu,
        )?;
        staging.write(0, texels)?;
        let handle = self.handle();
        self.device.immediate_submit(|r| {
            r.transition(handle, ImageUse::Undefined, ImageUse::CopyDestination);
            r.copy_buffer_to_image(&staging, handle)?;
            r.transition(handle, ImageUse::CopyDestination, next);
            Ok(())
        })?;
        self.set_last_use(next);
        Ok(())
    }
}

/// Bytes per texel of the colour formats that copies to and from buffers take.
pub(crate) fn texel_bytes(format: vk::Format) -> Result<u64> {
    Ok(match format {
        vk::Format::R8_UNORM | vk::Format::R8_UINT => 1,
        vk::Format::R16_SFLOAT => 2,
        vk::Format::R8G8B8A8_UNORM
        | vk::Format::R8G8B8A8_SRGB
        | vk::Format::B8G8R8A8_UNORM
        | vk::Format::B8G8R8A8_SRGB
        | vk::Format::R16G16_SFLOAT
        | vk::Format::R32_SFLOAT
        | vk::Format::R32_UINT => 4,
        vk::Format::R16G16B16A16_SFLOAT | vk::Format::R32G32_SFLOAT => 8,
        vk::Format::R32G32B32A32_SFLOAT => 16,
        other => {
            return Err(GpuError::Invalid(format!(
                "copies between buffers and {other:?} images are not supported"
            )));
        }
    })
}

impl Drop for Image {
    fn drop(&mut self) {
        if self.view != vk::ImageView::null() {
            self.device.release(Raw::ImageView(self.view));
        }
        self.device.release(Raw::Image(self.raw));
        if let Some(allocation) = self.allocation.take() {
            self.device.release(Raw::Memory(allocation));
        }
    }
}

pub(crate) fn create_view(
    device: &Device,
    image: vk::Image,
    format: vk::Format,
    view_type: vk::ImageViewType,
) -> Result<vk::ImageView> {
    let info = vk::ImageViewCreateInfo::default()
        .image(image)
        .view_type(view_type)
        .format(format)
        .subresource_range(full_range(aspect_of(format)));
    // SAFETY: image belongs to this device.
    Ok(unsafe { device.raw.create_image_view(&info, None)? })
}

pub(crate) fn full_range(aspect: vk::ImageAspectFlags) -> vk::ImageSubresourceRange {
    vk::ImageSubresourceRange {
        aspect_mask: aspect,
        base_mip_level: 0,
        level_count: 1,
        base_array_layer: 0,
        layer_count: 1,
    }
}

pub(crate) fn aspect_of(format: vk::Format) -> vk::ImageAspectFlags {
    match format {
        vk::Format::D16_UNORM | vk::Format::D32_SFLOAT | vk::Format::X8_D24_UNORM_PACK32 => {
            vk::ImageAspectFlags::DEPTH
        }
        vk::Format::D16_UNORM_S8_UINT
        | vk::Format::D24_UNORM_S8_UINT
        | vk::Format::D32_SFLOAT_S8_UINT => {
            vk::ImageAspectFlags::DEPTH | vk::ImageAspectFlags::STENCIL
        }
        _ => vk::ImageAspectFlags::COLOR,
    }
}
