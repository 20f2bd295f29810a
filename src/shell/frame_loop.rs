//! The one frame loop, over an [`Output`]: an offscreen image read back to memory, or a
//! window's swapchain. Per frame: wait on the frame slot (which also destroys resources
//! whose frames are done and collects the slot's last frame: its pixels and pass
//! times), acquire the output image, let the program record, move the output on to
//! its readback or presentation, submit, and present.

use std::sync::Arc;
use std::time::{Duration, Instant};

use anyhow::Context;
use gpu::{
    Device, FRAMES_IN_FLIGHT, Frames, ImageHandle, ImageUse, Overlay, OverlayFrame, PassTimer,
    Readback, RenderTargets, Semaphore, vk,
};

use crate::logic::camera::{CameraView, SphericalCamera};
use crate::logic::scene::ViewOptions;
use crate::render::{Frame, GpuSetup};
use crate::shell::context::Settings;
use crate::shell::program::Program;

/// The most passes a frame can time.
const MAX_TIMED_PASSES: u32 = 16;

/// Where frames go.
pub trait Output {
    fn format(&self) -> vk::Format;
    fn extent(&self) -> vk::Extent2D;
    /// The use the output image must be in once the frame is recorded.
    fn final_use(&self) -> ImageUse;
    /// The image to draw frame slot `slot` into and its index, or `None` to skip the
    /// frame (a window with no area, a swapchain out of date). A swapchain signals
    /// `acquired` when the image is ready.
    fn acquire(
        &mut self,
        slot: usize,
        acquired: &Semaphore,
    ) -> anyhow::Result<Option<(u32, ImageHandle)>>;
    /// Submits the recorded frame and presents image `index` where there is a
    /// screen to present to.
    fn submit(&mut self, frames: &mut Frames, index: u32) -> anyhow::Result<()>;
}

/// What the controls make of a frame: the camera, the movable light, the toggles.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct FrameView {
    pub camera: CameraView,
    pub light: SphericalCamera,
    pub view: ViewOptions,
}

/// A frame that has finished on the GPU.
pub struct Finished {
    /// The serial `FrameLoop::frame` returned for it.
    pub serial: u64,
    /// Its pixels, when it asked for a readback.
    pub image: Option<image::RgbaImage>,
    /// GPU time of each timed pass, in recording order (empty without timestamps).
    pub passes: Vec<(&'static str, Duration)>,
    /// CPU time spent recording the frame's commands.
    pub record_time: Duration,
}

/// What one call of `FrameLoop::frame` did.
pub struct Step {
    /// The serial of the frame submitted, or `None` if the output skipped it.
    pub submitted: Option<u64>,
    /// The frame that last used this slot, finished by now.
    pub finished: Option<Finished>,
}

struct Pending {
    serial: u64,
    readback: bool,
    record_time: Duration,
}

#[derive(Default)]
struct SlotState {
    readback: Option<Readback>,
    pending: Option<Pending>,
}

/// The frame loop's GPU state: the program's passes, the depth and MSAA targets, the
/// frame slots and their readbacks. Fields drop in order, after `Drop` has waited
/// for the GPU: the program's passes first, the device last.
pub struct FrameLoop<P: Program> {
    pub gpu: P::Gpu,
    overlay: Option<Overlay>,
    targets: RenderTargets,
    timer: PassTimer,
    slots: Vec<SlotState>,
    frames: Frames,
    device: Arc<Device>,
    format: vk::Format,
    settings: Settings,
}

impl<P: Program> FrameLoop<P> {
    /// Builds `program`'s passes for an output of `format` and `extent`, and the
    /// overlay's renderer when `overlay`.
    pub fn new(
        device: &Arc<Device>,
        program: &P,
        format: vk::Format,
        extent: vk::Extent2D,
        settings: Settings,
        overlay: bool,
    ) -> anyhow::Result<Self> {
        let setup = GpuSetup {
            device,
            color_format: format,
            samples: settings.samples,
            detail: settings.detail,
            extent,
            interactive: settings.interactive,
        };
        let gpu = program.build(&setup)?;
        Ok(Self {
            gpu,
            overlay: overlay.then(|| Overlay::new(device, format)).transpose()?,
            targets: RenderTargets::new(device, extent, format, settings.samples)?,
            timer: PassTimer::new(device, MAX_TIMED_PASSES)?,
            slots: (0..FRAMES_IN_FLIGHT)
                .map(|_| SlotState::default())
                .collect(),
            frames: Frames::new(device)?,
            device: device.clone(),
            format,
            settings,
        })
    }

    pub fn device(&self) -> &Arc<Device> {
        &self.device
    }

    pub fn extent(&self) -> vk::Extent2D {
        self.targets.extent()
    }

    /// Whether pass times are measured (the device has timestamps).
    pub fn timed(&self) -> bool {
        self.timer.enabled()
    }

    /// Resources dropped while running and not yet destroyed (their frames run).
    pub fn pending_releases(&self) -> usize {
        self.device.pending_releases()
    }

    /// Records and submits one frame of `program` into `output`, with `ui` drawn
    /// over it when the loop has an overlay, read back to memory when `readback`.
    /// Returns the frame's serial and the frame that last used this slot, if any.
    pub fn frame(
        &mut self,
        program: &mut P,
        output: &mut impl Output,
        view: &FrameView,
        readback: bool,
        mut ui: Option<&mut OverlayFrame>,
    ) -> anyhow::Result<Step> {
        if let Some(ui) = ui.as_deref_mut() {
            match self.overlay.as_mut() {
                Some(overlay) => overlay.apply(ui)?,
                None => ui.textures.clear(),
            }
        }
        let slot = self.frames.index();
        self.frames.wait()?;
        let finished = self.collect(slot)?;
        let Some((index, image)) = output.acquire(slot, self.frames.acquire_semaphore())? else {
            return Ok(Step {
                submitted: None,
                finished,
            });
        };
        let started = Instant::now();
        self.timer.begin_frame(slot);
        if readback {
            let state = &mut self.slots[slot];
            let extent = image.extent();
            if state.readback.as_ref().is_none_or(|r| r.extent() != extent) {
                state.readback = Some(Readback::new(&self.device, extent)?);
            }
        }
        let serial = self.frames.serial();
        {
            let recorder = self.frames.record()?;
            let mut frame = Frame {
                recorder: &recorder,
                slot,
                output: image,
                targets: &self.targets,
                camera: view.camera,
                light: view.light,
                view: view.view,
                timer: &mut self.timer,
            };
            program.record(&mut self.gpu, &mut frame)?;
            if let (Some(overlay), Some(ui)) = (self.overlay.as_mut(), ui.as_deref()) {
                overlay.record(&recorder, image, ImageUse::ColorAttachment, ui)?;
            }
            let last = output.final_use();
            match self.slots[slot].readback.as_ref().filter(|_| readback) {
                Some(copy) => {
                    recorder.transition(image, ImageUse::ColorAttachment, ImageUse::CopySource);
                    copy.record_copy(&recorder, image)?;
                    if last != ImageUse::CopySource {
                        recorder.transition(image, ImageUse::CopySource, last);
                    }
                }
                None => recorder.transition(image, ImageUse::ColorAttachment, last),
            }
        }
        let record_time = started.elapsed();
        output.submit(&mut self.frames, index)?;
        self.slots[slot].pending = Some(Pending {
            serial,
            readback,
            record_time,
        });
        Ok(Step {
            submitted: Some(serial),
            finished,
        })
    }

    /// Waits for every frame in flight and returns them in submission order.
    pub fn finish(&mut self) -> anyhow::Result<Vec<Finished>> {
        self.frames.wait_all()?;
        let mut done = Vec::new();
        for slot in 0..self.slots.len() {
            done.extend(self.collect(slot)?);
        }
        done.sort_by_key(|f| f.serial);
        Ok(done)
    }

    /// The output changed size: finishes the frames in flight (returned), rebuilds the
    /// targets and lets the program rebuild what depends on the size.
    pub fn resize(&mut self, program: &P, extent: vk::Extent2D) -> anyhow::Result<Vec<Finished>> {
        let done = self.finish()?;
        self.targets =
            RenderTargets::new(&self.device, extent, self.format, self.settings.samples)?;
        let setup = GpuSetup {
            device: &self.device,
            color_format: self.format,
            samples: self.settings.samples,
            detail: self.settings.detail,
            extent,
            interactive: self.settings.interactive,
        };
        program.resize(&mut self.gpu, &setup)?;
        Ok(done)
    }

    fn collect(&mut self, slot: usize) -> anyhow::Result<Option<Finished>> {
        let state = &mut self.slots[slot];
        let Some(pending) = state.pending.take() else {
            return Ok(None);
        };
        let image = match (&state.readback, pending.readback) {
            (Some(readback), true) => {
                Some(to_rgba(readback.rgba8()?, readback.extent(), self.format)?)
            }
            _ => None,
        };
        let passes = self
            .timer
            .results(slot)?
            .into_iter()
            .map(|(name, ns)| (name, Duration::from_nanos(ns as u64)))
            .collect();
        Ok(Some(Finished {
            serial: pending.serial,
            image,
            passes,
            record_time: pending.record_time,
        }))
    }
}

impl<P: Program> Drop for FrameLoop<P> {
    fn drop(&mut self) {
        let _ = self.frames.wait_all();
    }
}

/// Read-back pixels as RGBA (swapchains are often BGRA).
fn to_rgba(
    mut pixels: Vec<u8>,
    extent: vk::Extent2D,
    format: vk::Format,
) -> anyhow::Result<image::RgbaImage> {
    if matches!(
        format,
        vk::Format::B8G8R8A8_SRGB | vk::Format::B8G8R8A8_UNORM
    ) {
        for p in pixels.chunks_exact_mut(4) {
            p.swap(0, 2);
        }
    }
    image::RgbaImage::from_raw(extent.width, extent.height, pixels)
        .context("readback size mismatch")
}
