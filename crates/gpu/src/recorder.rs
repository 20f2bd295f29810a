use ash::vk;

use crate::{
    Access, Buffer, ComputePipeline, DescriptorSet, Device, GraphicsPipeline, ImageHandle,
    ImageUse, PipelineLayout, RenderTargets, TimestampQueries,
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

/// Records commands into a command buffer that is in the recording state. Handed out
/// by `Frames::record` and `Device::immediate_submit`; every object it names is a
/// wrapper that outlives the frame (programs build them at start-up).
pub struct Recorder<'a> {
    device: &'a Device,
    cmd: vk::CommandBuffer,
}

impl<'a> Recorder<'a> {
    pub(crate) fn new(device: &'a Device, cmd: vk::CommandBuffer) -> Self {
        Self { device, cmd }
    }

    /// Moves `image` from one use to the next with the barrier the pair implies.
    pub fn transition(&self, image: ImageHandle, from: ImageUse, to: ImageUse) {
        self.barriers(&[(image, from, to)]);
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
    pub fn begin_render(&self, targets: &RenderTargets, output: ImageHandle, clear: [f32; 4]) {
        self.begin_rendering(targets, output, LoadOp::Clear(clear));
    }

    /// Starts dynamic rendering into `output` as `load` says, with viewport and
    /// scissor over the whole target. Colour and depth are stored, so a later pass can
    /// load them (`LoadOp::Load`) or sample the depth.
    pub fn begin_rendering(&self, targets: &RenderTargets, output: ImageHandle, load: LoadOp) {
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
    }

    /// Limits the draws that follow, until the next `begin_rendering`, to `area` (which
    /// must lie inside the render area).
    pub fn set_scissor(&self, area: vk::Rect2D) {
        // SAFETY: recording state; every pipeline has a dynamic scissor.
        unsafe { self.device.raw.cmd_set_scissor(self.cmd, 0, &[area]) };
    }

    /// Ends dynamic rendering and moves `output` on to its next use.
    pub fn end_render(&self, output: ImageHandle, next: ImageUse) {
        self.end_rendering();
        self.transition(output, ImageUse::ColorAttachment, next);
    }

    /// Ends dynamic rendering, leaving the output in `ColorAttachment` use.
    pub fn end_rendering(&self) {
        // SAFETY: matches begin_rendering.
        unsafe { self.device.raw.cmd_end_rendering(self.cmd) };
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

    /// Pushes `value` at offset 0 of the layout's push-constant range.
    pub fn push_constants<T: bytemuck::Pod>(&self, layout: &PipelineLayout, value: &T) {
        let bytes = bytemuck::bytes_of(value);
        debug_assert!(
            bytes.len() as u32 <= layout.push_size(),
            "push constants larger than the layout's range"
        );
        // SAFETY: recording state; the size fits the range.
        unsafe {
            self.device
                .raw
                .cmd_push_constants(self.cmd, layout.raw, layout.push_stages, 0, bytes)
        };
    }

    pub fn bind_vertex_buffer(&self, buffer: &Buffer) {
        // SAFETY: recording state.
        unsafe {
            self.device
                .raw
                .cmd_bind_vertex_buffers(self.cmd, 0, &[buffer.raw], &[0])
        };
    }

    pub fn bind_index_buffer(&self, buffer: &Buffer) {
        // SAFETY: recording state.
        unsafe {
            self.device
                .raw
                .cmd_bind_index_buffer(self.cmd, buffer.raw, 0, vk::IndexType::UINT32)
        };
    }

    pub fn draw(&self, vertex_count: u32, first_vertex: u32) {
        // SAFETY: recording state inside rendering.
        unsafe {
            self.device
                .raw
                .cmd_draw(self.cmd, vertex_count, 1, first_vertex, 0)
        };
    }

    pub fn draw_indexed(&self, index_count: u32, first_index: u32) {
        // SAFETY: recording state inside rendering.
        unsafe {
            self.device
                .raw
                .cmd_draw_indexed(self.cmd, index_count, 1, first_index, 0, 0)
        };
    }

    pub fn dispatch(&self, x: u32, y: u32, z: u32) {
        // SAFETY: recording state with a compute pipeline bound.
        unsafe { self.device.raw.cmd_dispatch(self.cmd, x, y, z) };
    }

    pub fn copy_buffer(&self, src: &Buffer, dst: &Buffer, size: u64) {
        let region = [vk::BufferCopy {
            src_offset: 0,
            dst_offset: 0,
            size,
        }];
        // SAFETY: recording state; callers size the copy to both buffers.
        unsafe {
            self.device
                .raw
                .cmd_copy_buffer(self.cmd, src.raw, dst.raw, &region)
        };
    }

    /// Copies a colour image in `CopySource` use into `buffer`, `row_texels` texels a row.
    pub fn copy_image_to_buffer(&self, image: ImageHandle, buffer: &Buffer, row_texels: u32) {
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
        // SAFETY: recording state; Readback sizes the buffer for the image.
        unsafe {
            self.device.raw.cmd_copy_image_to_buffer(
                self.cmd,
                image.raw,
                vk::ImageLayout::TRANSFER_SRC_OPTIMAL,
                buffer.raw,
                &region,
            )
        };
    }

    /// Copies tightly packed texels from `buffer` into the whole of `image` (2-D or
    /// 3-D, colour) in `CopyDestination` use: uploads of textures and volumes.
    pub fn copy_buffer_to_image(&self, buffer: &Buffer, image: ImageHandle) {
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
        // SAFETY: recording state; `Image::upload` sizes the buffer for the image.
        unsafe {
            self.device.raw.cmd_copy_buffer_to_image(
                self.cmd,
                buffer.raw,
                image.raw,
                vk::ImageLayout::TRANSFER_DST_OPTIMAL,
                &region,
            )
        };
    }

    /// Clears the whole of a colour image in `CopyDestination` use to `color`.
    pub fn clear_color_image(&self, image: ImageHandle, color: [f32; 4]) {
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
    }

    /// Writes timestamp `index` once all earlier commands have finished.
    pub fn write_timestamp(&self, queries: &TimestampQueries, index: u32) {
        // SAFETY: recording state; the index is checked against the pool.
        unsafe {
            self.device.raw.cmd_write_timestamp2(
                self.cmd,
                vk::PipelineStageFlags2::ALL_COMMANDS,
                queries.raw,
                index.min(queries.count() - 1),
            )
        };
    }
}
