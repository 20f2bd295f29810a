//! What a program's passes get from the frame loop: the device and target formats at
//! build time (`GpuSetup`), and each frame's recorder, output and view (`Frame`).

use std::sync::Arc;

use glam::Vec3;
use gpu::{Device, ImageHandle, PassTimer, Recorder, RenderTargets, vk};

use crate::logic::camera::{CameraView, SphericalCamera};
use crate::logic::detail::Detail;
use crate::logic::scene::ViewOptions;

/// What passes are built for: the device, the output's colour format, the MSAA
/// samples, the detail (lighting per fragment or vertex, meshes) and the output's size (passes with size-dependent images
/// rebuild them in `Program::resize`).
#[derive(Clone, Copy)]
pub struct GpuSetup<'a> {
    pub device: &'a Arc<Device>,
    pub color_format: vk::Format,
    pub samples: vk::SampleCountFlags,
    pub detail: Detail,
    pub extent: vk::Extent2D,
    /// Frames are shown as they come (a window, `--benchmark`), not each one kept
    /// (headless PNGs): passes may spread costly work over frames.
    pub interactive: bool,
}

/// One frame being recorded. The program records into `recorder`: compute work,
/// the raster pass into `output` and `targets`, and passes after it. It leaves
/// `output` in `ImageUse::ColorAttachment` use; the loop moves it on to readback or
/// presentation.
pub struct Frame<'a> {
    pub recorder: &'a Recorder<'a>,
    /// The frame-in-flight slot: per-slot resources are indexed by it, and its fence
    /// has been waited on, so they may be written.
    pub slot: usize,
    pub output: ImageHandle,
    pub targets: &'a RenderTargets,
    pub camera: CameraView,
    /// The movable light's own spherical camera (its position is the eye).
    pub light: SphericalCamera,
    pub view: ViewOptions,
    pub(crate) timer: &'a mut PassTimer,
}

impl Frame<'_> {
    pub fn extent(&self) -> vk::Extent2D {
        self.targets.extent()
    }

    /// The movable light's position this frame.
    pub fn light_position(&self) -> Vec3 {
        self.light.eye()
    }

    /// Starts timing pass `name` on the GPU (the benchmark reports it per pass).
    pub fn begin_pass(&mut self, name: &'static str) -> gpu::Result<()> {
        self.timer.begin(self.recorder, self.slot, name)
    }

    pub fn end_pass(&mut self) -> gpu::Result<()> {
        self.timer.end(self.recorder, self.slot)
    }
}
