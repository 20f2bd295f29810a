//! An egui overlay drawn over a finished frame with egui-ash-renderer (dynamic
//! rendering, gpu-allocator sharing the device's allocator).
//!
//! egui-ash-renderer uploads and replaces textures at once, on the queue, and frees
//! them at once. A texture change is rare (the font atlas at start-up and when it
//! grows), so the overlay waits for the device before each one: no frame in flight
//! still samples what is replaced. Its vertex and index buffers rotate through one set
//! per frame in flight, one draw a frame at most, which the frame slots' fences
//! already guard.

use std::sync::Arc;

use egui_ash_renderer::{DynamicRendering, Options, RenderMode, Renderer};

use crate::{Device, GpuError, ImageHandle, ImageUse, Recorder, Result, vk};

/// What egui produced for one frame: its texture changes and its triangles.
pub struct OverlayFrame {
    pub textures: egui::TexturesDelta,
    pub primitives: Vec<egui::ClippedPrimitive>,
    pub pixels_per_point: f32,
}

/// The overlay's renderer on one device, for outputs of one colour format.
pub struct Overlay {
    renderer: Renderer<egui_ash_renderer::allocator::GpuAllocator>,
    device: Arc<Device>,
}

fn overlay_error(e: egui_ash_renderer::RendererError) -> GpuError {
    match e {
        egui_ash_renderer::RendererError::Vulkan(v) => GpuError::Vulkan(v),
        other => GpuError::Invalid(format!("the egui overlay: {other}")),
    }
}

impl Overlay {
    /// An overlay for outputs of `format` (sRGB formats get linear colours).
    pub fn new(device: &Arc<Device>, format: vk::Format) -> Result<Self> {
        let srgb = matches!(
            format,
            vk::Format::B8G8R8A8_SRGB | vk::Format::R8G8B8A8_SRGB
        );
        let renderer = Renderer::with_gpu_allocator(
            device.shared_allocator(),
            device.raw.clone(),
            RenderMode::DynamicRendering(DynamicRendering {
                color_attachment_format: format,
                depth_attachment_format: None,
                stencil_attachment_format: None,
            }),
            Options {
                in_flight_frames: crate::FRAMES_IN_FLIGHT,
                enable_depth_test: false,
                enable_depth_write: false,
                srgb_framebuffer: srgb,
            },
        )
        .map_err(overlay_error)?;
        Ok(Self {
            renderer,
            device: device.clone(),
        })
    }

    /// Applies and clears `frame`'s texture changes, waiting for the device first
    /// when there are any. Call for every frame egui lays out, drawn or not.
    pub fn apply(&mut self, frame: &mut OverlayFrame) -> Result<()> {
        let textures = &mut frame.textures;
        if !textures.is_empty() {
            self.device.wait_idle()?;
            let pool = self.device.upload_pool();
            let queue = self.device.queue();
            for (id, deltas) in &textures.set {
                for delta in deltas {
                    self.renderer
                        .set_texture(*queue, *pool, *id, delta)
                        .map_err(overlay_error)?;
                }
            }
            for id in &textures.free {
                self.renderer.free_texture(*id).map_err(overlay_error)?;
            }
            textures.clear();
        }
        Ok(())
    }

    /// Records `frame`'s triangles (its textures applied) over `output`, which was
    /// last in use `from` and is left in `ColorAttachment` use.
    pub fn record(
        &mut self,
        recorder: &Recorder<'_>,
        output: ImageHandle,
        from: ImageUse,
        frame: &OverlayFrame,
    ) -> Result<()> {
        recorder.begin_overlay(output, from)?;
        self.renderer
            .cmd_draw(
                recorder.raw(),
                output.extent,
                frame.pixels_per_point,
                &frame.primitives,
            )
            .map_err(overlay_error)?;
        recorder.end_rendering()
    }
}

impl Drop for Overlay {
    fn drop(&mut self) {
        // The renderer destroys its pipeline, buffers and textures at once.
        let _ = self.device.wait_idle();
    }
}
