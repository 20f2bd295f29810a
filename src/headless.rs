//! Offscreen rendering: frames go to an image per frame slot, are copied to a
//! host-visible buffer and come back as RGBA8 images. Two frames are in flight, so
//! frame N's readback is collected while frame N+1 renders.

use std::sync::Arc;
use std::time::{Duration, Instant};

use gpu::{
    Device, Frames, Image, ImageDesc, ImageUse, Readback, RenderTargets, TimestampQueries,
    ValidationLog, vk,
};

use crate::camera::Projection;
use crate::context::{self, Validation};
use crate::renderer::{CameraView, Renderer};
use crate::scene::{Scene, ViewOptions};

pub const OUTPUT_FORMAT: vk::Format = vk::Format::R8G8B8A8_SRGB;

/// What one frame draws.
#[derive(Clone, Copy, Debug)]
pub enum FrameContent<'a> {
    Scene(&'a ViewOptions),
    /// Only the clear: the floor a frame cannot go below.
    ClearOnly,
}

/// A frame that has finished on the GPU.
pub struct Finished {
    /// The number `submit` returned for it.
    pub id: u64,
    /// The pixels, when the frame asked for a readback.
    pub image: Option<image::RgbaImage>,
    /// GPU time from the frame's first to last command, where timestamps exist.
    pub gpu_time: Option<Duration>,
}

struct Slot {
    output: Image,
    readback: Readback,
    pending: Option<(u64, bool)>,
}

pub struct Headless {
    slots: Vec<Slot>,
    renderer: Renderer,
    timestamps: Option<TimestampQueries>,
    targets: RenderTargets,
    frames: Frames,
    device: Arc<Device>,
    log: Arc<ValidationLog>,
    width: u32,
    height: u32,
    next_id: u64,
    /// CPU time spent recording the last frame's commands.
    pub last_record_time: Duration,
}

impl Headless {
    /// An offscreen target of `width` x `height` with the MSAA of `context::msaa_samples`.
    pub fn new(
        scene: &Scene,
        width: u32,
        height: u32,
        validation: Validation,
    ) -> anyhow::Result<Self> {
        Self::with_samples(scene, width, height, validation, None)
    }

    /// As `new`, with `samples` MSAA samples when given (capped by the device).
    pub fn with_samples(
        scene: &Scene,
        width: u32,
        height: u32,
        validation: Validation,
        samples: Option<u32>,
    ) -> anyhow::Result<Self> {
        let instance = context::create_instance(Vec::new(), validation)?;
        let log = instance.validation_log().clone();
        let device = Device::new(&instance, None)?;
        let samples = context::msaa_samples(&device, samples);
        let extent = vk::Extent2D { width, height };
        let renderer = Renderer::new(&device, scene, OUTPUT_FORMAT, samples)?;
        let targets = RenderTargets::new(&device, extent, OUTPUT_FORMAT, samples)?;
        let frames = Frames::new(&device)?;
        let mut slots = Vec::new();
        for _ in 0..gpu::FRAMES_IN_FLIGHT {
            let desc = ImageDesc::new_2d(
                width,
                height,
                OUTPUT_FORMAT,
                vk::ImageUsageFlags::COLOR_ATTACHMENT | vk::ImageUsageFlags::TRANSFER_SRC,
            );
            slots.push(Slot {
                output: Image::new(&device, "offscreen output", desc)?,
                readback: Readback::new(&device, extent)?,
                pending: None,
            });
        }
        let timestamps = TimestampQueries::new(&device, 2 * gpu::FRAMES_IN_FLIGHT as u32)?;
        Ok(Self {
            slots,
            renderer,
            timestamps,
            targets,
            frames,
            device,
            log,
            width,
            height,
            next_id: 0,
            last_record_time: Duration::ZERO,
        })
    }

    pub fn device(&self) -> &Arc<Device> {
        &self.device
    }

    pub fn renderer(&self) -> &Renderer {
        &self.renderer
    }

    /// What the validation layer said; keep a clone to read it after dropping `self`
    /// (leaks are reported when the device is destroyed).
    pub fn validation_log(&self) -> Arc<ValidationLog> {
        self.log.clone()
    }

    /// The camera view of `scene`'s spherical camera for this target's size.
    pub fn camera_view(&self, scene: &Scene) -> CameraView {
        CameraView {
            view: scene.camera.view(),
            projection: Projection::default().matrix(self.width, self.height),
            eye: scene.camera.eye(),
        }
    }

    /// Records and submits one frame. Returns its id and, since the frame slot is
    /// reused, the frame that last used the slot (finished by now).
    pub fn submit(
        &mut self,
        scene: &Scene,
        camera: &CameraView,
        content: FrameContent<'_>,
        readback: bool,
    ) -> anyhow::Result<(u64, Option<Finished>)> {
        let slot_index = self.frames.index();
        self.frames.wait()?;
        let finished = self.collect(slot_index);

        let started = Instant::now();
        let slot = &self.slots[slot_index];
        let output = slot.output.handle();
        let recorder = self.frames.record()?;
        let next = if readback {
            ImageUse::CopySource
        } else {
            ImageUse::Undefined
        };
        let queries = self.timestamps.as_ref().map(|q| (q, 2 * slot_index as u32));
        if let Some((q, first)) = queries {
            q.reset(first, 2);
            recorder.write_timestamp(q, first);
        }
        match content {
            FrameContent::Scene(view) => {
                self.renderer.record_frame(
                    &recorder,
                    slot_index,
                    &self.targets,
                    output,
                    next,
                    scene,
                    camera,
                    view,
                )?;
            }
            FrameContent::ClearOnly => {
                recorder.begin_render(
                    &self.targets,
                    output,
                    scene.clear_color.extend(1.0).to_array(),
                );
                recorder.end_render(output, next);
            }
        }
        if readback {
            slot.readback.record_copy(&recorder, output);
        }
        if let Some((q, first)) = queries {
            recorder.write_timestamp(q, first + 1);
        }
        self.last_record_time = started.elapsed();
        self.frames.submit(false, None)?;

        let id = self.next_id;
        self.next_id += 1;
        self.slots[slot_index].pending = Some((id, readback));
        Ok((id, finished?))
    }

    /// Waits for every frame in flight and returns them in submission order.
    pub fn finish(&mut self) -> anyhow::Result<Vec<Finished>> {
        self.frames.wait_all()?;
        let mut done = Vec::new();
        for slot in 0..self.slots.len() {
            if let Some(f) = self.collect(slot)? {
                done.push(f);
            }
        }
        done.sort_by_key(|f| f.id);
        Ok(done)
    }

    fn collect(&mut self, slot_index: usize) -> anyhow::Result<Option<Finished>> {
        let slot = &mut self.slots[slot_index];
        let Some((id, readback)) = slot.pending.take() else {
            return Ok(None);
        };
        let image = if readback {
            let pixels = slot.readback.rgba8();
            Some(
                image::RgbaImage::from_raw(self.width, self.height, pixels)
                    .ok_or_else(|| anyhow::anyhow!("readback size mismatch"))?,
            )
        } else {
            None
        };
        let gpu_time = match &self.timestamps {
            Some(q) => q
                .elapsed_ns(2 * slot_index as u32)?
                .map(|ns| Duration::from_nanos(ns as u64)),
            None => None,
        };
        Ok(Some(Finished {
            id,
            image,
            gpu_time,
        }))
    }
}

impl Drop for Headless {
    fn drop(&mut self) {
        let _ = self.frames.wait_all();
    }
}
