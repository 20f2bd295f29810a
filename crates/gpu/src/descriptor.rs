use std::sync::Arc;

use ash::vk;

use crate::release::Raw;
use crate::{Buffer, Device, ImageHandle, ImageUse, Result, Sampler};

/// A descriptor set layout, made by `BindingSets` from a binding table.
pub struct DescriptorSetLayout {
    device: Arc<Device>,
    pub(crate) raw: vk::DescriptorSetLayout,
}

impl DescriptorSetLayout {
    /// The layout of `(binding, type, stages)` triples.
    pub(crate) fn new(
        device: &Arc<Device>,
        bindings: &[(u32, vk::DescriptorType, vk::ShaderStageFlags)],
    ) -> Result<Self> {
        let bindings: Vec<_> = bindings
            .iter()
            .map(|&(binding, ty, stages)| {
                vk::DescriptorSetLayoutBinding::default()
                    .binding(binding)
                    .descriptor_type(ty)
                    .descriptor_count(1)
                    .stage_flags(stages)
            })
            .collect();
        let info = vk::DescriptorSetLayoutCreateInfo::default().bindings(&bindings);
        // SAFETY: valid device and create info.
        let raw = unsafe { device.raw.create_descriptor_set_layout(&info, None)? };
        Ok(Self {
            device: device.clone(),
            raw,
        })
    }
}

impl Drop for DescriptorSetLayout {
    fn drop(&mut self) {
        self.device.release(Raw::DescriptorSetLayout(self.raw));
    }
}

/// A descriptor set of a `BindingSets`, freed with it.
#[derive(Clone, Copy, Debug)]
pub struct DescriptorSet {
    pub(crate) raw: vk::DescriptorSet,
}

/// A pool sized for the sets of one `BindingSets`. Its writes are unchecked: only
/// `BindingSets::write` calls them, after checking the resource against the table.
pub(crate) struct DescriptorPool {
    device: Arc<Device>,
    raw: vk::DescriptorPool,
}

impl DescriptorPool {
    pub(crate) fn new(
        device: &Arc<Device>,
        max_sets: u32,
        sizes: &[(vk::DescriptorType, u32)],
    ) -> Result<Self> {
        let sizes: Vec<_> = sizes
            .iter()
            .map(|&(ty, descriptor_count)| vk::DescriptorPoolSize {
                ty,
                descriptor_count,
            })
            .collect();
        let info = vk::DescriptorPoolCreateInfo::default()
            .max_sets(max_sets)
            .pool_sizes(&sizes);
        // SAFETY: valid device and create info.
        let raw = unsafe { device.raw.create_descriptor_pool(&info, None)? };
        Ok(Self {
            device: device.clone(),
            raw,
        })
    }

    pub(crate) fn allocate(&self, layout: &DescriptorSetLayout) -> Result<DescriptorSet> {
        let layouts = [layout.raw];
        let info = vk::DescriptorSetAllocateInfo::default()
            .descriptor_pool(self.raw)
            .set_layouts(&layouts);
        // SAFETY: pool and layout belong to this device.
        let raw = unsafe { self.device.raw.allocate_descriptor_sets(&info)?[0] };
        Ok(DescriptorSet { raw })
    }

    /// Points `binding` of `set` at the whole of `buffer` (uniform or storage).
    pub(crate) fn write_buffer(
        &self,
        set: DescriptorSet,
        binding: u32,
        ty: vk::DescriptorType,
        buffer: &Buffer,
    ) {
        let info = [vk::DescriptorBufferInfo {
            buffer: buffer.raw,
            offset: 0,
            range: vk::WHOLE_SIZE,
        }];
        let write = vk::WriteDescriptorSet::default()
            .dst_set(set.raw)
            .dst_binding(binding)
            .descriptor_type(ty)
            .buffer_info(&info);
        // SAFETY: the set is not in use by the GPU while it is updated (start-up).
        unsafe { self.device.raw.update_descriptor_sets(&[write], &[]) };
    }

    /// Points `binding` of `set` at a storage image in the GENERAL layout.
    pub(crate) fn write_storage_image(&self, set: DescriptorSet, binding: u32, image: ImageHandle) {
        let info = [vk::DescriptorImageInfo {
            sampler: vk::Sampler::null(),
            image_view: image.view,
            image_layout: vk::ImageLayout::GENERAL,
        }];
        let write = vk::WriteDescriptorSet::default()
            .dst_set(set.raw)
            .dst_binding(binding)
            .descriptor_type(vk::DescriptorType::STORAGE_IMAGE)
            .image_info(&info);
        // SAFETY: as for write_buffer.
        unsafe { self.device.raw.update_descriptor_sets(&[write], &[]) };
    }
}

impl DescriptorPool {
    /// Points `binding` of `set` at `image` seen through `sampler`, the image being in
    /// `layout_use` (`ImageUse::ShaderRead`, or `DepthShaderRead` for depth) when the
    /// shader reads it.
    pub(crate) fn write_combined_image_sampler(
        &self,
        set: DescriptorSet,
        binding: u32,
        image: ImageHandle,
        sampler: &Sampler,
        layout_use: ImageUse,
    ) {
        let info = [vk::DescriptorImageInfo {
            sampler: sampler.raw,
            image_view: image.view,
            image_layout: layout_use.layout(),
        }];
        let write = vk::WriteDescriptorSet::default()
            .dst_set(set.raw)
            .dst_binding(binding)
            .descriptor_type(vk::DescriptorType::COMBINED_IMAGE_SAMPLER)
            .image_info(&info);
        // SAFETY: as for write_buffer.
        unsafe { self.device.raw.update_descriptor_sets(&[write], &[]) };
    }
}

impl Drop for DescriptorPool {
    fn drop(&mut self) {
        self.device.release(Raw::DescriptorPool(self.raw));
    }
}
