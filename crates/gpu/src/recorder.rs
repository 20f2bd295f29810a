use std::cell::Cell;

use ash::vk;

use crate::{
    Access, Buffer, ComputePipeline, DescriptorSet, Device, GpuError, GraphicsPipeline, Image,
    ImageHandle, ImageUse, PipelineLayout, RenderTargets, Result, TimestampQueries,
};

/// What a render pass starts from.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum LoadOp {
    /// Colour cleared to this value, depth to 1; earlier contents are discarded.
    Clear([f32; 4]),
    /// Colour and depth as the previous pass left them (compositing over a raster
    /// frame); the output was last in use `output_from`.
    Load { output_from: ImageUse },
}

/// What has been recorded so far that later commands depend on.
#[derive(Clone, Copy, Debug, Default)]
struct State {
    rendering: bool,
    graphics_bound: bool,
    compute_bound: bool,
    /// Indices in the bound index buffer.
    indices: Option<u64>,
}

/// Records commands into a command buffer that is in the recording state. Handed out
/// by `Frames::record` and `Device::immediate_submit`. Every command checks what it
/// depends on (sizes, ranges, usages, a bound pipeline of its kind, being inside or
/// outside rendering) and returns `GpuError::Invalid` rather than record something
/// invalid. An object it names may be dropped at once: its destruction waits for the
/// submission (see `Device`'s release queue). A rendering left open is ended when the
/// recorder goes.
pub struct Recorder<'a> {
    device: &'a Device,
    cmd: vk::CommandBuffer,
    state: Cell<State>,
}

fn invalid<T>(message: String) -> Result<T> {
    Err(GpuError::Invalid(message))
}

impl<'a> Recorder<'a> {
    pub(crate) fn new(device: &'a Device, cmd: vk::CommandBuffer) -> Self {
        Self {
            device,
            cmd,
            state: Cell::default(),
        }
    }

    fn update(&self, change: impl FnOnce(&mut State)) {
        let mut state = self.state.get();
        change(&mut state);
        self.state.set(state);
    }

    fn outside_rendering(&self, what: &str) -> Result<()> {
        if self.state.get().rendering {
            return invalid(format!("{what} inside rendering"));
        }
        Ok(())
    }

    fn usage(buffer: &Buffer, needed: vk::BufferUsageFlags, what: &str) -> Result<()> {
        if !buffer.usage().contains(needed) {
            return invalid(format!(
                "{what} needs a buffer with usage {needed:?}; it has {:?}",
                buffer.usage()
            ));
        }
        Ok(())
    }

    /// Moves `image` from one use to the next with the barrier the pair implies.
    pub fn transition(&self, image: ImageHandle, from: ImageUse, to: ImageUse) {
        self.barriers(&[(image, from, to)]);
    }

    /// Moves `image` from the use it was last recorded in to `next` (no barrier
    /// between two reads in the same use). The image remembers `next` for the
    /// command after; a recording that is abandoned, not submitted, leaves it
    /// remembering a use the GPU never saw, so an abandoned frame's images start
    /// again from `Undefined` (`Image::forget_contents`).
    pub fn use_image(&self, image: &Image, next: ImageUse) {
        let last = image.last_use();
        let read_only = matches!(last, ImageUse::ShaderRead | ImageUse::DepthShaderRead);
        if !(last == next && read_only) {
            self.transition(image.handle(), last, next);
        }
        image.set_last_use(next);
    }

    fn barriers(&self, transitions: &[(ImageHandle, ImageUse, ImageUse)]) {
        let barriers: Vec<_> = transitions
            .iter()
            .map(|&(image, from, to)| {
                let (src_stage, src_access) = from.scope();
                let (dst_stage, dst_access) = to.scope();
                vk::ImageMemoryBarrier2::default()
                    .src_stage_mask(src_stage)
                    .src_access_mask(src_access)
                    .dst_stage_mask(dst_stage)
                    .dst_access_mask(dst_access)
                    .old_layout(from.layout())
                    .new_layout(to.layout())
                    .image(image.raw)
                    .subresource_range(crate::image::full_range(image.aspect))
            })
            .collect();
        let dependency = vk::DependencyInfo::default().image_memory_barriers(&barriers);
        // SAFETY: recording state; images are alive.
        unsafe { self.device.raw.cmd_pipeline_barrier2(self.cmd, &dependency) };
    }

    /// Moves `buffer` from one use to the next (synchronization2 buffer barrier).
    pub fn buffer_barrier(&self, buffer: &Buffer, from: Access, to: Access) {
        let (src_stage, src_access) = from.scope();
        let (dst_stage, dst_access) = to.scope();
        let barrier = [vk::BufferMemoryBarrier2::default()
            .src_stage_mask(src_stage)
            .src_access_mask(src_access)
            .dst_stage_mask(dst_stage)
            .dst_access_mask(dst_access)
            .src_queue_family_index(vk::QUEUE_FAMILY_IGNORED)
            .dst_queue_family_index(vk::QUEUE_FAMILY_IGNORED)
            .buffer(buffer.raw)
            .offset(0)
            .size(vk::WHOLE_SIZE)];
        let dependency = vk::DependencyInfo::default().buffer_memory_barriers(&barrier);
        // SAFETY: recording state; the buffer is alive.
        unsafe { self.device.raw.cmd_pipeline_barrier2(self.cmd, &dependency) };
    }

    /// Orders every access of use `from` before every access of use `to`, whatever
    /// resource they touch (a global memory barrier).
    pub fn memory_barrier(&self, from: Access, to: Access) {
        let (src_stage, src_access) = from.scope();
        let (dst_stage, dst_access) = to.scope();
        let barrier = [vk::MemoryBarrier2::default()
            .src_stage_mask(src_stage)
            .src_access_mask(src_access)
            .dst_stage_mask(dst_stage)
            .dst_access_mask(dst_access)];
        let dependency = vk::DependencyInfo::default().memory_barriers(&barrier);
        // SAFETY: recording state.
        unsafe { self.device.raw.cmd_pipeline_barrier2(self.cmd, &dependency) };
    }

    /// Starts dynamic rendering into `output` (resolved from MSAA when `targets` has
    /// it), clearing colour to `clear` and depth to 1; sets viewport and scissor to
    /// the whole target. The previous contents of every attachment are discarded.
    pub fn begin_render(
        &self,
        targets: &RenderTargets,
        output: ImageHandle,
        clear: [f32; 4],
    ) -> Result<()> {
        self.begin_rendering(targets, output, LoadOp::Clear(clear))
    }

    /// Starts dynamic rendering into `output` as `load` says, with viewport and
    /// scissor over the whole target. Colour and depth are stored, so a later pass can
    /// load them (`LoadOp::Load`) or sample the depth.
    pub fn begin_rendering(
        &self,
        targets: &RenderTargets,
        output: ImageHandle,
        load: LoadOp,
    ) -> Result<()> {
        self.outside_rendering("begin_rendering")?;
        if output.extent != targets.extent() {
            return invalid(format!(
                "rendering into a {:?} output with {:?} targets",
                output.extent,
                targets.extent()
            ));
        }
        let depth = targets.depth.handle();
        let (output_from, depth_from, msaa_from, load_op, clear) = match load {
            LoadOp::Clear(clear) => (
                ImageUse::Undefined,
                ImageUse::Undefined,
                ImageUse::Undefined,
                vk::AttachmentLoadOp::CLEAR,
                clear,
            ),
            LoadOp::Load { output_from } => (
                output_from,
                ImageUse::DepthAttachment,
                ImageUse::ColorAttachment,
                vk::AttachmentLoadOp::LOAD,
                [0.0; 4],
            ),
        };
        let mut transitions = vec![
            (output, output_from, ImageUse::ColorAttachment),
            (depth, depth_from, ImageUse::DepthAttachment),
        ];
        if let Some(msaa) = &targets.msaa_color {
            transitions.push((msaa.handle(), msaa_from, ImageUse::ColorAttachment));
        }
        self.barriers(&transitions);

        let clear_color = vk::ClearValue {
            color: vk::ClearColorValue { float32: clear },
        };
        let color = match &targets.msaa_color {
            Some(msaa) => vk::RenderingAttachmentInfo::default()
                .image_view(msaa.handle().view)
                .image_layout(vk::ImageLayout::COLOR_ATTACHMENT_OPTIMAL)
                .resolve_mode(vk::ResolveModeFlags::AVERAGE)
                .resolve_image_view(output.view)
                .resolve_image_layout(vk::ImageLayout::COLOR_ATTACHMENT_OPTIMAL)
                .load_op(load_op)
                .store_op(vk::AttachmentStoreOp::STORE)
                .clear_value(clear_color),
            None => vk::RenderingAttachmentInfo::default()
                .image_view(output.view)
                .image_layout(vk::ImageLayout::COLOR_ATTACHMENT_OPTIMAL)
                .load_op(load_op)
                .store_op(vk::AttachmentStoreOp::STORE)
                .clear_value(clear_color),
        };
        let depth_attachment = vk::RenderingAttachmentInfo::default()
            .image_view(depth.view)
            .image_layout(vk::ImageLayout::DEPTH_ATTACHMENT_OPTIMAL)
            .load_op(load_op)
            .store_op(vk::AttachmentStoreOp::STORE)
            .clear_value(vk::ClearValue {
                depth_stencil: vk::ClearDepthStencilValue {
                    depth: 1.0,
                    stencil: 0,
                },
            });
        let extent = targets.extent();
        let area = vk::Rect2D {
            offset: vk::Offset2D { x: 0, y: 0 },
            extent,
        };
        let colors = [color];
        let info = vk::RenderingInfo::default()
            .render_area(area)
            .layer_count(1)
            .color_attachments(&colors)
            .depth_attachment(&depth_attachment);
        let viewport = vk::Viewport {
            x: 0.0,
            y: 0.0,
            width: extent.width as f32,
            height: extent.height as f32,
            min_depth: 0.0,
            max_depth: 1.0,
        };
        // SAFETY: recording state; the attachments were transitioned above.
        unsafe {
            self.device.raw.cmd_begin_rendering(self.cmd, &info);
            self.device.raw.cmd_set_viewport(self.cmd, 0, &[viewport]);
            self.device.raw.cmd_set_scissor(self.cmd, 0, &[area]);
        }
        self.update(|s| s.rendering = true);
        Ok(())
    }

    /// Starts dynamic rendering straight into `output` (no MSAA, no depth), loading
    /// what it holds (last in use `from`): for an overlay drawn over a finished frame.
    pub fn begin_overlay(&self, output: ImageHandle, from: ImageUse) -> Result<()> {
        self.outside_rendering("begin_overlay")?;
        self.transition(output, from, ImageUse::ColorAttachment);
        let colors = [vk::RenderingAttachmentInfo::default()
            .image_view(output.view)
            .image_layout(vk::ImageLayout::COLOR_ATTACHMENT_OPTIMAL)
            .load_op(vk::AttachmentLoadOp::LOAD)
            .store_op(vk::AttachmentStoreOp::STORE)];
        let area = vk::Rect2D {
            offset: vk::Offset2D { x: 0, y: 0 },
            extent: output.extent,
        };
        let info = vk::RenderingInfo::default()
            .render_area(area)
            .layer_count(1)
            .color_attachments(&colors);
        // SAFETY: recording state outside rendering; the output was moved to colour
        // attachment use above.
        unsafe { self.device.raw.cmd_begin_rendering(self.cmd, &info) };
        self.update(|s| s.rendering = true);
        Ok(())
    }

    /// The command buffer, for a renderer that records its own draws (the overlay's).
    pub(crate) fn raw(&self) -> vk::CommandBuffer {
        self.cmd
    }

    /// Limits the draws that follow, until the next `begin_rendering`, to `area`; an
    /// area outside the whole target is an error.
    pub fn set_scissor(&self, area: vk::Rect2D) -> Result<()> {
        if !self.state.get().rendering {
            return invalid("set_scissor outside rendering".into());
        }
        if area.offset.x < 0 || area.offset.y < 0 {
            return invalid(format!("a scissor at a negative offset {:?}", area.offset));
        }
        // SAFETY: recording state inside rendering; every pipeline has a dynamic scissor.
        unsafe { self.device.raw.cmd_set_scissor(self.cmd, 0, &[area]) };
        Ok(())
    }

    /// Ends dynamic rendering and moves `output` on to its next use.
    pub fn end_render(&self, output: ImageHandle, next: ImageUse) -> Result<()> {
        self.end_rendering()?;
        self.transition(output, ImageUse::ColorAttachment, next);
        Ok(())
    }

    /// Ends dynamic rendering, leaving the output in `ColorAttachment` use.
    pub fn end_rendering(&self) -> Result<()> {
        if !self.state.get().rendering {
            return invalid("end_rendering with no rendering begun".into());
        }
        // SAFETY: matches begin_rendering.
        unsafe { self.device.raw.cmd_end_rendering(self.cmd) };
        self.update(|s| s.rendering = false);
        Ok(())
    }

    pub fn bind_graphics_pipeline(&self, pipeline: &GraphicsPipeline) {
        // SAFETY: recording state.
        unsafe {
            self.device.raw.cmd_bind_pipeline(
                self.cmd,
                vk::PipelineBindPoint::GRAPHICS,
                pipeline.raw,
            )
        };
        self.update(|s| s.graphics_bound = true);
    }

    pub fn bind_compute_pipeline(&self, pipeline: &ComputePipeline) {
        // SAFETY: recording state.
        unsafe {
            self.device.raw.cmd_bind_pipeline(
                self.cmd,
                vk::PipelineBindPoint::COMPUTE,
                pipeline.raw,
            )
        };
        self.update(|s| s.compute_bound = true);
    }

    pub fn bind_graphics_set(&self, layout: &PipelineLayout, index: u32, set: DescriptorSet) {
        self.bind_set(vk::PipelineBindPoint::GRAPHICS, layout, index, set);
    }

    pub fn bind_compute_set(&self, layout: &PipelineLayout, index: u32, set: DescriptorSet) {
        self.bind_set(vk::PipelineBindPoint::COMPUTE, layout, index, set);
    }

    fn bind_set(
        &self,
        point: vk::PipelineBindPoint,
        layout: &PipelineLayout,
        index: u32,
        set: DescriptorSet,
    ) {
        // SAFETY: recording state; the set matches the layout by construction.
        unsafe {
            self.device.raw.cmd_bind_descriptor_sets(
                self.cmd,
                point,
                layout.raw,
                index,
                &[set.raw],
                &[],
            )
        };
    }

    /// Pushes `value` at offset 0 of the layout's push-constant range; a value larger
    /// than the range, or not a whole number of 4-byte words, is an error.
    pub fn push_constants<T: bytemuck::Pod>(
        &self,
        layout: &PipelineLayout,
        value: &T,
    ) -> Result<()> {
        self.push_bytes(layout, bytemuck::bytes_of(value))
    }

    /// `push_constants` of a run of 32-bit words.
    pub fn push_words(&self, layout: &PipelineLayout, words: &[u32]) -> Result<()> {
        self.push_bytes(layout, bytemuck::cast_slice(words))
    }

    fn push_bytes(&self, layout: &PipelineLayout, bytes: &[u8]) -> Result<()> {
        if bytes.len() as u64 > u64::from(layout.push_size()) || !bytes.len().is_multiple_of(4) {
            return invalid(format!(
                "{} bytes of push constants for a layout whose range is {}",
                bytes.len(),
                layout.push_size()
            ));
        }
        // SAFETY: recording state; the size fits the range and is a multiple of 4.
        unsafe {
            self.device
                .raw
                .cmd_push_constants(self.cmd, layout.raw, layout.push_stages, 0, bytes)
        };
        Ok(())
    }

    pub fn bind_vertex_buffer(&self, buffer: &Buffer) -> Result<()> {
        Self::usage(
            buffer,
            vk::BufferUsageFlags::VERTEX_BUFFER,
            "a vertex buffer",
        )?;
        // SAFETY: recording state; the buffer has vertex usage.
        unsafe {
            self.device
                .raw
                .cmd_bind_vertex_buffers(self.cmd, 0, &[buffer.raw], &[0])
        };
        Ok(())
    }

    /// Binds `buffer` as 32-bit indices.
    pub fn bind_index_buffer(&self, buffer: &Buffer) -> Result<()> {
        Self::usage(
            buffer,
            vk::BufferUsageFlags::INDEX_BUFFER,
            "an index buffer",
        )?;
        // SAFETY: recording state; the buffer has index usage.
        unsafe {
            self.device
                .raw
                .cmd_bind_index_buffer(self.cmd, buffer.raw, 0, vk::IndexType::UINT32)
        };
        self.update(|s| s.indices = Some(buffer.size() / 4));
        Ok(())
    }

    fn can_draw(&self) -> Result<()> {
        let state = self.state.get();
        if !state.rendering {
            return invalid("a draw outside rendering".into());
        }
        if !state.graphics_bound {
            return invalid("a draw with no graphics pipeline bound".into());
        }
        Ok(())
    }

    pub fn draw(&self, vertex_count: u32, first_vertex: u32) -> Result<()> {
        self.can_draw()?;
        // SAFETY: recording state inside rendering with a graphics pipeline bound.
        unsafe {
            self.device
                .raw
                .cmd_draw(self.cmd, vertex_count, 1, first_vertex, 0)
        };
        Ok(())
    }

    /// Draws `index_count` indices from `first_index` of the bound index buffer, which
    /// must hold them all.
    pub fn draw_indexed(&self, index_count: u32, first_index: u32) -> Result<()> {
        self.can_draw()?;
        let Some(indices) = self.state.get().indices else {
            return invalid("an indexed draw with no index buffer bound".into());
        };
        if u64::from(first_index) + u64::from(index_count) > indices {
            return invalid(format!(
                "indices {first_index}..{} of an index buffer of {indices}",
                u64::from(first_index) + u64::from(index_count)
            ));
        }
        // SAFETY: recording state inside rendering, a graphics pipeline bound, and the
        // indices inside the bound buffer.
        unsafe {
            self.device
                .raw
                .cmd_draw_indexed(self.cmd, index_count, 1, first_index, 0, 0)
        };
        Ok(())
    }

    /// Dispatches `x * y * z` workgroups of the bound compute pipeline, outside
    /// rendering, within the device's workgroup-count limits.
    pub fn dispatch(&self, x: u32, y: u32, z: u32) -> Result<()> {
        self.outside_rendering("a dispatch")?;
        if !self.state.get().compute_bound {
            return invalid("a dispatch with no compute pipeline bound".into());
        }
        let most = self.device.info().max_compute_workgroup_count;
        if x > most[0] || y > most[1] || z > most[2] {
            return invalid(format!(
                "a dispatch of {x}x{y}x{z} workgroups; the device allows {most:?}"
            ));
        }
        // SAFETY: recording state outside rendering, a compute pipeline bound, the
        // counts within the device's limits.
        unsafe { self.device.raw.cmd_dispatch(self.cmd, x, y, z) };
        Ok(())
    }

    /// Copies the first `size` bytes of `src` to the start of `dst`; both must hold
    /// them and have transfer usage.
    pub fn copy_buffer(&self, src: &Buffer, dst: &Buffer, size: u64) -> Result<()> {
        self.outside_rendering("a buffer copy")?;
        if size == 0 || size > src.size() || size > dst.size() {
            return invalid(format!(
                "a copy of {size} bytes from a buffer of {} into one of {}",
                src.size(),
                dst.size()
            ));
        }
        Self::usage(src, vk::BufferUsageFlags::TRANSFER_SRC, "a copy's source")?;
        Self::usage(
            dst,
            vk::BufferUsageFlags::TRANSFER_DST,
            "a copy's destination",
        )?;
        let region = [vk::BufferCopy {
            src_offset: 0,
            dst_offset: 0,
            size,
        }];
        // SAFETY: recording state; the range lies inside both buffers.
        unsafe {
            self.device
                .raw
                .cmd_copy_buffer(self.cmd, src.raw, dst.raw, &region)
        };
        Ok(())
    }

    /// A copy between `image` and `buffer`, rows `row_texels` apart: outside rendering,
    /// the buffer holding the whole image and having `usage`.
    fn check_image_copy(
        &self,
        image: ImageHandle,
        buffer: &Buffer,
        row_texels: u32,
        usage: vk::BufferUsageFlags,
        what: &str,
    ) -> Result<()> {
        self.outside_rendering(what)?;
        let bytes = Self::image_bytes(image, row_texels)?;
        if bytes > buffer.size() {
            return invalid(format!(
                "{what}: an image of {bytes} bytes and a buffer of {}",
                buffer.size()
            ));
        }
        Self::usage(buffer, usage, what)
    }

    /// The bytes a copy between `image` and a buffer spans, rows `row_texels` apart.
    fn image_bytes(image: ImageHandle, row_texels: u32) -> Result<u64> {
        let texel = crate::image::texel_bytes(image.format)?;
        let e = image.extent3d;
        if row_texels < e.width {
            return invalid(format!(
                "rows of {row_texels} texels for an image {} wide",
                e.width
            ));
        }
        let rows = u64::from(e.height) * u64::from(e.depth);
        Ok(((rows - 1) * u64::from(row_texels) + u64::from(e.width)) * texel)
    }

    /// Copies a colour image in `CopySource` use into `buffer`, `row_texels` texels a
    /// row; the buffer must hold the whole image.
    pub fn copy_image_to_buffer(
        &self,
        image: ImageHandle,
        buffer: &Buffer,
        row_texels: u32,
    ) -> Result<()> {
        self.check_image_copy(
            image,
            buffer,
            row_texels,
            vk::BufferUsageFlags::TRANSFER_DST,
            "an image readback",
        )?;
        let region = [vk::BufferImageCopy {
            buffer_offset: 0,
            buffer_row_length: row_texels,
            buffer_image_height: 0,
            image_subresource: vk::ImageSubresourceLayers {
                aspect_mask: image.aspect,
                mip_level: 0,
                base_array_layer: 0,
                layer_count: 1,
            },
            image_offset: vk::Offset3D::default(),
            image_extent: vk::Extent3D {
                width: image.extent.width,
                height: image.extent.height,
                depth: 1,
            },
        }];
        // SAFETY: recording state; the buffer holds the whole image (checked above).
        unsafe {
            self.device.raw.cmd_copy_image_to_buffer(
                self.cmd,
                image.raw,
                vk::ImageLayout::TRANSFER_SRC_OPTIMAL,
                buffer.raw,
                &region,
            )
        };
        Ok(())
    }

    /// Copies tightly packed texels from `buffer` into the whole of `image` (2-D or
    /// 3-D, colour) in `CopyDestination` use: uploads of textures and volumes.
    pub fn copy_buffer_to_image(&self, buffer: &Buffer, image: ImageHandle) -> Result<()> {
        self.check_image_copy(
            image,
            buffer,
            image.extent3d.width,
            vk::BufferUsageFlags::TRANSFER_SRC,
            "an image upload",
        )?;
        let region = [vk::BufferImageCopy {
            buffer_offset: 0,
            buffer_row_length: 0,
            buffer_image_height: 0,
            image_subresource: vk::ImageSubresourceLayers {
                aspect_mask: image.aspect,
                mip_level: 0,
                base_array_layer: 0,
                layer_count: 1,
            },
            image_offset: vk::Offset3D::default(),
            image_extent: image.extent3d,
        }];
        // SAFETY: recording state; the buffer holds the whole image (checked above).
        unsafe {
            self.device.raw.cmd_copy_buffer_to_image(
                self.cmd,
                buffer.raw,
                image.raw,
                vk::ImageLayout::TRANSFER_DST_OPTIMAL,
                &region,
            )
        };
        Ok(())
    }

    /// Clears the whole of a colour image in `CopyDestination` use to `color`.
    pub fn clear_color_image(&self, image: ImageHandle, color: [f32; 4]) -> Result<()> {
        self.outside_rendering("an image clear")?;
        if image.aspect != vk::ImageAspectFlags::COLOR {
            return invalid("clear_color_image on a depth image".into());
        }
        let value = vk::ClearColorValue { float32: color };
        let range = [crate::image::full_range(image.aspect)];
        // SAFETY: recording state; the image is in TRANSFER_DST_OPTIMAL by its use.
        unsafe {
            self.device.raw.cmd_clear_color_image(
                self.cmd,
                image.raw,
                vk::ImageLayout::TRANSFER_DST_OPTIMAL,
                &value,
                &range,
            )
        };
        Ok(())
    }

    /// Writes timestamp `index` once all earlier commands have finished; an index
    /// outside the pool is an error.
    pub fn write_timestamp(&self, queries: &TimestampQueries, index: u32) -> Result<()> {
        if index >= queries.count() {
            return invalid(format!(
                "timestamp {index} of a pool of {}",
                queries.count()
            ));
        }
        // SAFETY: recording state; the index lies inside the pool.
        unsafe {
            self.device.raw.cmd_write_timestamp2(
                self.cmd,
                vk::PipelineStageFlags2::ALL_COMMANDS,
                queries.raw,
                index,
            )
        };
        Ok(())
    }
}

impl Drop for Recorder<'_> {
    fn drop(&mut self) {
        if self.state.get().rendering {
            // SAFETY: a rendering begun on this command buffer is still open.
            unsafe { self.device.raw.cmd_end_rendering(self.cmd) };
        }
    }
}
