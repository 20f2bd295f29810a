//! A small Vulkan 1.3 core on ash: everything frankenlab's programs need from the
//! GPU, and the only crate in the workspace with `unsafe` in it.
//!
//! How the pieces fit:
//! - [`Instance`] loads Vulkan and, with validation on, installs a debug messenger
//!   that counts every warning and error into a [`ValidationLog`].
//! - [`Device`] picks a physical device (discrete first, lavapipe last, or the
//!   [`DeviceChoice`] given) that meets the program's [`Requirements`], enables
//!   the base (dynamic rendering, synchronization2, maintenance4, timeline
//!   semaphores, host query reset) and what the program asked for, and owns the one
//!   queue and the gpu-allocator.
//! - A pass's bindings are a table of [`Binding`]s: [`BindingSets`] builds the set
//!   layout and pool from it and checks every write; [`ComputePass`] adds the
//!   pipeline layout, pipelines and a checked dispatch.
//! - Resources ([`Buffer`], [`Image`], [`ShaderModule`], [`GraphicsPipeline`],
//!   [`ComputePipeline`], descriptor sets, [`TimestampQueries`]) each hold an
//!   `Arc<Device>`, so the device outlives them and the instance outlives the device.
//! - Dropping any resource defers its destruction: the device destroys it once every
//!   submission that may use it has finished (a timeline semaphore counts them).
//! - [`Frames`] holds the frames in flight; [`FrameBuffer`] is per-frame data
//!   that grows; [`PassTimer`] times named passes.
//! - [`Recorder`] is the safe face of a command buffer; [`ImageUse`] and [`Access`]
//!   turn "from this use to that one" into an image, buffer or memory barrier.
//! - Output goes either to a [`Swapchain`] on a [`Surface`] or to an offscreen image
//!   read back with a [`Readback`]; both render through the same [`RenderTargets`]
//!   (MSAA colour and depth).

mod access;
mod binding;
mod buffer;
mod descriptor;
mod device;
mod error;
mod frame_buffer;
mod frames;
mod image;
mod image_use;
mod instance;
mod overlay;
mod pipeline;
mod query;
mod readback;
mod recorder;
mod release;
mod requirements;
mod sampler;
mod shader;
mod surface;
mod swapchain;
mod sync;
mod targets;
mod validation;

pub use access::Access;
// Not inlined: rustdoc documenting all of ash's `vk` here took 29 of the 33 s the
// crate's docs took.
#[doc(no_inline)]
pub use ash::vk;
pub use binding::{Binding, BindingSets, ComputePass, DescriptorKind, Resource};
pub use buffer::Buffer;
pub use descriptor::{DescriptorSet, DescriptorSetLayout};
pub use device::{Device, DeviceChoice, DeviceInfo};
pub use error::{GpuError, Result};
pub use frame_buffer::FrameBuffer;
pub use frames::{FRAMES_IN_FLIGHT, Frames};
pub use gpu_allocator::MemoryLocation;
pub use image::{Image, ImageDesc, ImageDimension, ImageHandle};
pub use image_use::ImageUse;
pub use instance::{Instance, InstanceDesc};
pub use overlay::{Overlay, OverlayFrame};
pub use pipeline::{
    Blend, ComputePipeline, GraphicsPipeline, GraphicsPipelineDesc, PipelineLayout, VertexAttribute,
};
pub use query::{PassTimer, TimestampQueries};
pub use readback::{ROW_ALIGNMENT, Readback};
pub use recorder::{LoadOp, Recorder};
pub use requirements::{Feature, Features, Limits, Offer, Requirements};
pub use sampler::{Sampler, SamplerDesc};
pub use shader::ShaderModule;
pub use surface::Surface;
pub use swapchain::{Acquired, PresentPreference, Swapchain};
pub use sync::{Fence, Semaphore};
pub use targets::{DEPTH_FORMAT, RenderTargets};
pub use validation::ValidationLog;
