use std::sync::Arc;

use ash::vk;

use crate::release::Raw;
use crate::{Device, Result};

/// How a sampler filters and what it does past the edge.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub struct SamplerDesc {
    pub filter: vk::Filter,
    pub address_mode: vk::SamplerAddressMode,
}

impl SamplerDesc {
    /// Bilinear, clamped to the edge: volumes and full-screen images.
    pub const LINEAR_CLAMP: Self = Self {
        filter: vk::Filter::LINEAR,
        address_mode: vk::SamplerAddressMode::CLAMP_TO_EDGE,
    };
    /// Bilinear, repeating: tiling textures (the clouds' erosion noise).
    pub const LINEAR_REPEAT: Self = Self {
        filter: vk::Filter::LINEAR,
        address_mode: vk::SamplerAddressMode::REPEAT,
    };
    /// Nearest texel, clamped: depth and exact lookups.
    pub const NEAREST_CLAMP: Self = Self {
        filter: vk::Filter::NEAREST,
        address_mode: vk::SamplerAddressMode::CLAMP_TO_EDGE,
    };
}

/// A sampler, for combined image-sampler descriptors.
pub struct Sampler {
    device: Arc<Device>,
    pub(crate) raw: vk::Sampler,
}

impl Sampler {
    pub fn new(device: &Arc<Device>, desc: SamplerDesc) -> Result<Self> {
        let mipmap = match desc.filter {
            vk::Filter::LINEAR => vk::SamplerMipmapMode::LINEAR,
            _ => vk::SamplerMipmapMode::NEAREST,
        };
        let info = vk::SamplerCreateInfo::default()
            .mag_filter(desc.filter)
            .min_filter(desc.filter)
            .mipmap_mode(mipmap)
            .address_mode_u(desc.address_mode)
            .address_mode_v(desc.address_mode)
            .address_mode_w(desc.address_mode)
            .max_lod(0.0);
        // SAFETY: valid device and create info.
        let raw = unsafe { device.raw.create_sampler(&info, None)? };
        Ok(Self {
            device: device.clone(),
            raw,
        })
    }
}

impl Drop for Sampler {
    fn drop(&mut self) {
        self.device.release(Raw::Sampler(self.raw));
    }
}
