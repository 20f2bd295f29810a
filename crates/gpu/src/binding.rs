//! Descriptor sets built from a binding table, and the compute-pass skeleton on them.
//!
//! A pass states its bindings once, as a `&'static [Binding]` (frankenlab generates
//! the tables and the shaders' binding numbers from one description). The table makes
//! the set layout and sizes the pool; every write is checked against it (the kind of
//! descriptor, a buffer's usage, an image's usage) and refused as `GpuError::Invalid`
//! rather than left to the validation layer.

use std::sync::Arc;

use ash::vk;

use crate::descriptor::DescriptorPool;
use crate::{
    Buffer, ComputePipeline, DescriptorSet, DescriptorSetLayout, Device, GpuError, ImageHandle,
    ImageUse, PipelineLayout, Recorder, Result, Sampler, ShaderModule,
};

/// What a binding holds.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum DescriptorKind {
    UniformBuffer,
    StorageBuffer,
    /// A storage image, in the `General` use while a shader reads or writes it.
    StorageImage,
    /// A combined image and sampler.
    SampledImage,
}

impl DescriptorKind {
    fn raw(self) -> vk::DescriptorType {
        match self {
            Self::UniformBuffer => vk::DescriptorType::UNIFORM_BUFFER,
            Self::StorageBuffer => vk::DescriptorType::STORAGE_BUFFER,
            Self::StorageImage => vk::DescriptorType::STORAGE_IMAGE,
            Self::SampledImage => vk::DescriptorType::COMBINED_IMAGE_SAMPLER,
        }
    }
}

/// One binding of set 0: its name (for errors), number and kind.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct Binding {
    pub name: &'static str,
    pub number: u32,
    pub kind: DescriptorKind,
}

/// What a descriptor write points a binding at.
#[derive(Clone, Copy)]
pub enum Resource<'a> {
    /// The whole of a uniform or storage buffer.
    Buffer(&'a Buffer),
    /// A storage image.
    StorageImage(ImageHandle),
    /// An image seen through `sampler`, in `layout_use` (`ShaderRead`, or
    /// `DepthShaderRead` for depth) while shaders read it.
    Sampled {
        image: ImageHandle,
        sampler: &'a Sampler,
        layout_use: ImageUse,
    },
}

/// `count` descriptor sets of one binding table's layout.
pub struct BindingSets {
    table: &'static [Binding],
    sets: Vec<DescriptorSet>,
    pool: DescriptorPool,
    layout: DescriptorSetLayout,
}

impl BindingSets {
    pub fn new(
        device: &Arc<Device>,
        table: &'static [Binding],
        stages: vk::ShaderStageFlags,
        count: usize,
    ) -> Result<Self> {
        for (i, b) in table.iter().enumerate() {
            if table[..i].iter().any(|a| a.number == b.number) {
                return Err(GpuError::Invalid(format!(
                    "binding {} ({}) is in the table twice",
                    b.number, b.name
                )));
            }
        }
        let bindings: Vec<_> = table
            .iter()
            .map(|b| (b.number, b.kind.raw(), stages))
            .collect();
        let layout = DescriptorSetLayout::new(device, &bindings)?;
        let kinds = [
            DescriptorKind::UniformBuffer,
            DescriptorKind::StorageBuffer,
            DescriptorKind::StorageImage,
            DescriptorKind::SampledImage,
        ];
        let sizes: Vec<_> = kinds
            .iter()
            .map(|&kind| {
                let per_set = table.iter().filter(|b| b.kind == kind).count();
                (kind.raw(), (per_set * count) as u32)
            })
            .filter(|&(_, n)| n > 0)
            .collect();
        let pool = DescriptorPool::new(device, count.max(1) as u32, &sizes)?;
        let sets = (0..count)
            .map(|_| pool.allocate(&layout))
            .collect::<Result<_>>()?;
        Ok(Self {
            table,
            sets,
            pool,
            layout,
        })
    }

    pub fn layout(&self) -> &DescriptorSetLayout {
        &self.layout
    }

    /// Set `index`, or `GpuError::Invalid` past the count.
    pub fn set(&self, index: usize) -> Result<DescriptorSet> {
        self.sets.get(index).copied().ok_or_else(|| {
            GpuError::Invalid(format!(
                "descriptor set {index} of {} sets",
                self.sets.len()
            ))
        })
    }

    /// Points binding `number` of set `index` at `resource`, after checking that the
    /// table has the binding and that the resource is of its kind and usage. The set
    /// must not be in use by a submission that has not finished (each frame in
    /// flight writes its own set, after its fence).
    pub fn write(&self, index: usize, number: u32, resource: Resource<'_>) -> Result<()> {
        let set = self.set(index)?;
        let binding = self
            .table
            .iter()
            .find(|b| b.number == number)
            .ok_or_else(|| GpuError::Invalid(format!("no binding {number} in the table")))?;
        let refuse = |what: &str| {
            Err(GpuError::Invalid(format!(
                "binding {number} ({}) is a {:?}, given {what}",
                binding.name, binding.kind
            )))
        };
        match (binding.kind, resource) {
            (DescriptorKind::UniformBuffer, Resource::Buffer(buffer)) => {
                if !buffer
                    .usage()
                    .contains(vk::BufferUsageFlags::UNIFORM_BUFFER)
                {
                    return refuse("a buffer without uniform usage");
                }
                self.pool
                    .write_buffer(set, number, vk::DescriptorType::UNIFORM_BUFFER, buffer);
            }
            (DescriptorKind::StorageBuffer, Resource::Buffer(buffer)) => {
                if !buffer
                    .usage()
                    .contains(vk::BufferUsageFlags::STORAGE_BUFFER)
                {
                    return refuse("a buffer without storage usage");
                }
                self.pool
                    .write_buffer(set, number, vk::DescriptorType::STORAGE_BUFFER, buffer);
            }
            (DescriptorKind::StorageImage, Resource::StorageImage(image)) => {
                if !image.usage.contains(vk::ImageUsageFlags::STORAGE) {
                    return refuse("an image without storage usage");
                }
                self.pool.write_storage_image(set, number, image);
            }
            (
                DescriptorKind::SampledImage,
                Resource::Sampled {
                    image,
                    sampler,
                    layout_use,
                },
            ) => {
                if !image.usage.contains(vk::ImageUsageFlags::SAMPLED) {
                    return refuse("an image without sampled usage");
                }
                if !matches!(layout_use, ImageUse::ShaderRead | ImageUse::DepthShaderRead) {
                    return refuse("an image in a use shaders do not sample");
                }
                self.pool
                    .write_combined_image_sampler(set, number, image, sampler, layout_use);
            }
            (_, Resource::Buffer(_)) => return refuse("a buffer"),
            (_, Resource::StorageImage(_)) => return refuse("a storage image"),
            (_, Resource::Sampled { .. }) => return refuse("a sampled image"),
        }
        Ok(())
    }

    /// `write` for each `(binding, resource)` pair.
    pub fn write_all(&self, index: usize, resources: &[(u32, Resource<'_>)]) -> Result<()> {
        resources
            .iter()
            .try_for_each(|&(number, resource)| self.write(index, number, resource))
    }
}

/// The skeleton of a compute pass: a binding table's sets (one per frame in flight,
/// or one), a pipeline layout with `push_bytes` of push constants, its pipelines, and
/// a checked dispatch.
pub struct ComputePass {
    device: Arc<Device>,
    layout: PipelineLayout,
    sets: BindingSets,
}

impl ComputePass {
    pub fn new(
        device: &Arc<Device>,
        table: &'static [Binding],
        sets: usize,
        push_bytes: u32,
    ) -> Result<Self> {
        let stage = vk::ShaderStageFlags::COMPUTE;
        let sets = BindingSets::new(device, table, stage, sets)?;
        let layout = PipelineLayout::new(device, &[sets.layout()], push_bytes, stage)?;
        Ok(Self {
            device: device.clone(),
            layout,
            sets,
        })
    }

    /// A pipeline of `shader` on this pass's layout, with `constants` as its
    /// specialization constants 0, 1, ...
    pub fn pipeline(&self, shader: &ShaderModule, constants: &[u32]) -> Result<ComputePipeline> {
        ComputePipeline::specialized(&self.device, &self.layout, shader, constants)
    }

    pub fn sets(&self) -> &BindingSets {
        &self.sets
    }

    pub fn layout(&self) -> &PipelineLayout {
        &self.layout
    }

    /// Records `pipeline` (one of this pass's) over `groups` workgroups with set
    /// `set` and `push` constants (empty for none).
    pub fn dispatch(
        &self,
        r: &Recorder<'_>,
        pipeline: &ComputePipeline,
        set: usize,
        push: &[u32],
        groups: [u32; 3],
    ) -> Result<()> {
        if pipeline.layout != self.layout.raw {
            return Err(GpuError::Invalid(
                "a pipeline made for another layout than the pass's".into(),
            ));
        }
        let set = self.sets.set(set)?;
        r.bind_compute_pipeline(pipeline);
        r.bind_compute_set(&self.layout, 0, set);
        if !push.is_empty() {
            r.push_words(&self.layout, push)?;
        }
        r.dispatch(groups[0], groups[1], groups[2])
    }
}
