//! The gpu crate's building blocks on the real driver (lavapipe in CI) with the
//! validation layer and its synchronization validation on: buffer and memory
//! barriers, storage and sampled images in compute and fragment shaders, samplers,
//! 2-D and 3-D uploads, load-op passes, growing per-frame buffers, deferred deletion,
//! named pass timings and the compute limits. Each test requires the layer to stay
//! silent; one shows that it does speak up when a barrier is missing.

use crate::support;

use std::sync::Arc;

use frankenlab::render::interface::{check_fill, check_fragment, check_sample};
use frankenlab::render::shaders;
use frankenlab::shell::context::{self, Validation};
use gpu::{
    Access, Binding, BindingSets, Buffer, ComputePass, ComputePipeline, DescriptorKind, Device,
    FrameBuffer, Frames, GpuError, GraphicsPipeline, GraphicsPipelineDesc, Image, ImageDesc,
    ImageUse, LoadOp, MemoryLocation, PassTimer, PipelineLayout, Readback, RenderTargets,
    Requirements, Resource, Sampler, SamplerDesc, ShaderModule, ValidationLog, vk,
};

struct Gpu {
    device: Arc<Device>,
    log: Arc<ValidationLog>,
}

impl Gpu {
    fn new() -> Option<Self> {
        Self::with(&Requirements::NONE)
    }

    /// A validated device with `needs`, or `None` (after a note) where the driver
    /// lacks them outside CI.
    fn with(needs: &Requirements) -> Option<Self> {
        if !support::vulkan_available() {
            return None;
        }
        let instance = context::create_instance(Vec::new(), Validation::Required).unwrap();
        let log = instance.validation_log().clone();
        let device = match Device::new(&instance, None, &gpu::DeviceChoice::Best, needs) {
            Ok(device) => device,
            Err(e @ GpuError::Unsupported { .. }) if !support::in_ci() => {
                eprintln!("skipping: {e}");
                return None;
            }
            Err(e) => panic!("{e}"),
        };
        Some(Self { device, log })
    }

    /// Drops the device and returns the log, leak reports included.
    fn finish(self) -> Arc<ValidationLog> {
        drop(self.device);
        self.log
    }

    fn assert_silent(self) {
        let log = self.finish();
        assert_eq!(log.count(), 0, "validation: {:#?}", log.messages());
    }
}

const COUNT: u32 = 256;

/// The fill shader's pipeline over one storage buffer, on the compute-pass skeleton.
struct Fill {
    pass: ComputePass,
    pipeline: ComputePipeline,
}

impl Fill {
    fn new(device: &Arc<Device>, buffer: &Buffer) -> Self {
        let pass = ComputePass::new(device, check_fill::BINDINGS, 1, 12).unwrap();
        let values = Resource::Buffer(buffer);
        pass.sets()
            .write(0, check_fill::binding::VALUES, values)
            .unwrap();
        let shader = ShaderModule::new(device, shaders::CHECK_FILL_COMP).unwrap();
        let pipeline = pass.pipeline(&shader, &[]).unwrap();
        Self { pass, pipeline }
    }

    fn dispatch(&self, r: &gpu::Recorder<'_>, mode: u32) -> gpu::Result<()> {
        let groups = [COUNT / 64, 1, 1];
        self.pass
            .dispatch(r, &self.pipeline, 0, &[COUNT, 3, mode], groups)
    }
}

fn storage_buffer(device: &Arc<Device>) -> Buffer {
    Buffer::new(
        device,
        "values",
        u64::from(COUNT) * 4,
        vk::BufferUsageFlags::STORAGE_BUFFER | vk::BufferUsageFlags::TRANSFER_SRC,
        MemoryLocation::GpuOnly,
    )
    .unwrap()
}

fn host_buffer(device: &Arc<Device>, bytes: u64, usage: vk::BufferUsageFlags) -> Buffer {
    Buffer::new(device, "host copy", bytes, usage, MemoryLocation::GpuToCpu).unwrap()
}

fn words(buffer: &Buffer) -> Vec<u32> {
    bytemuck::cast_slice(&buffer.mapped().unwrap()[..(COUNT * 4) as usize]).to_vec()
}

#[test]
fn compute_writes_reach_a_later_dispatch_and_the_host_through_barriers() {
    let Some(gpu) = Gpu::new() else { return };
    let device = &gpu.device;
    let values = storage_buffer(device);
    let host = host_buffer(
        device,
        u64::from(COUNT) * 4,
        vk::BufferUsageFlags::TRANSFER_DST,
    );
    let fill = Fill::new(device, &values);
    device
        .immediate_submit(|r| {
            fill.dispatch(r, 0)?;
            r.buffer_barrier(&values, Access::ComputeWrite, Access::ComputeWrite);
            fill.dispatch(r, 1)?;
            r.buffer_barrier(&values, Access::ComputeWrite, Access::TransferRead);
            r.copy_buffer(&values, &host, u64::from(COUNT) * 4)?;
            r.memory_barrier(Access::TransferWrite, Access::HostRead);
            Ok(())
        })
        .unwrap();
    let expected: Vec<u32> = (0..COUNT).map(|i| (i * 3 + 1) * 2).collect();
    assert_eq!(words(&host), expected);
    drop((fill, values, host));
    gpu.assert_silent();
}

/// The zero the other tests check means something: with the barrier between a
/// dispatch and the copy of what it wrote left out, synchronization validation
/// reports the hazard.
#[test]
fn synchronization_validation_reports_a_missing_barrier() {
    let Some(gpu) = Gpu::new() else { return };
    let device = &gpu.device;
    let values = storage_buffer(device);
    let host = host_buffer(
        device,
        u64::from(COUNT) * 4,
        vk::BufferUsageFlags::TRANSFER_DST,
    );
    let fill = Fill::new(device, &values);
    device
        .immediate_submit(|r| {
            fill.dispatch(r, 0)?;
            r.copy_buffer(&values, &host, u64::from(COUNT) * 4)?;
            Ok(())
        })
        .unwrap();
    drop((fill, values, host));
    let log = gpu.finish();
    assert!(
        log.messages().iter().any(|m| m.contains("SYNC-HAZARD")),
        "no hazard reported: {:#?}",
        log.messages()
    );
}

fn texels(count: usize, salt: u8) -> Vec<u8> {
    (0..count * 4)
        .map(|i| (i as u8).wrapping_mul(7).wrapping_add(salt))
        .collect()
}

/// A square RGBA8 image of `size` texels a side.
fn image_2d(device: &Arc<Device>, name: &str, size: u32, usage: vk::ImageUsageFlags) -> Image {
    let desc = ImageDesc::new_2d(size, size, vk::Format::R8G8B8A8_UNORM, usage);
    Image::new(device, name, desc).unwrap()
}

fn sampled_image(device: &Arc<Device>, desc: ImageDesc, data: &[u8]) -> Image {
    let image = Image::new(device, "sampled", desc).unwrap();
    image.upload(data, ImageUse::ShaderRead).unwrap();
    image
}

#[test]
fn images_upload_in_2d_and_3d_and_read_through_samplers() {
    let Some(gpu) = Gpu::new() else { return };
    let device = &gpu.device;
    let usage = vk::ImageUsageFlags::SAMPLED | vk::ImageUsageFlags::TRANSFER_DST;
    let format = vk::Format::R8G8B8A8_UNORM;
    let (fw, fh) = (4u32, 3u32);
    let volume_extent = vk::Extent3D {
        width: 3,
        height: 2,
        depth: 2,
    };
    let flat_data = texels((fw * fh) as usize, 1);
    let volume_data = texels(12, 100);
    let flat = sampled_image(device, ImageDesc::new_2d(fw, fh, format, usage), &flat_data);
    let volume = sampled_image(
        device,
        ImageDesc::new_3d(volume_extent, format, usage),
        &volume_data,
    );
    let sampler = Sampler::new(device, SamplerDesc::NEAREST_CLAMP).unwrap();
    let out = host_buffer(device, 24 * 16, vk::BufferUsageFlags::STORAGE_BUFFER);

    let pass = ComputePass::new(device, check_sample::BINDINGS, 1, 32).unwrap();
    let read = |image: &Image| Resource::Sampled {
        image: image.handle(),
        sampler: &sampler,
        layout_use: ImageUse::ShaderRead,
    };
    let b = check_sample::binding::FLAT;
    pass.sets().write(0, b, read(&flat)).unwrap();
    let b = check_sample::binding::VOLUME;
    pass.sets().write(0, b, read(&volume)).unwrap();
    let b = check_sample::binding::TEXELS;
    pass.sets().write(0, b, Resource::Buffer(&out)).unwrap();
    let shader = ShaderModule::new(device, shaders::CHECK_SAMPLE_COMP).unwrap();
    let pipeline = pass.pipeline(&shader, &[]).unwrap();
    device
        .immediate_submit(|r| {
            let push = [fw, fh, 0, 0, 3, 2, 2, 0];
            pass.dispatch(r, &pipeline, 0, &push, [1, 1, 1])?;
            r.memory_barrier(Access::ComputeWrite, Access::HostRead);
            Ok(())
        })
        .unwrap();
    let read: &[f32] = bytemuck::cast_slice(out.mapped().unwrap());
    let bytes: Vec<u8> = read.iter().map(|v| (v * 255.0).round() as u8).collect();
    assert_eq!(&bytes[..flat_data.len()], &flat_data[..], "the 2-D image");
    assert_eq!(&bytes[flat_data.len()..], &volume_data[..], "the 3-D image");
    drop((pipeline, shader, pass, out, sampler, flat, volume));
    gpu.assert_silent();
}

#[test]
fn a_fragment_shader_samples_an_image_and_writes_a_storage_image() {
    let needs = Requirements {
        features: gpu::Features::of(&[gpu::Feature::FragmentStoresAndAtomics]),
        limits: gpu::Limits::NONE,
    };
    let Some(gpu) = Gpu::with(&needs) else { return };
    let device = &gpu.device;
    let format = vk::Format::R8G8B8A8_UNORM;
    let size = 8u32;
    let extent = vk::Extent2D {
        width: size,
        height: size,
    };
    let colour = [200u8, 100, 50, 255];
    let source = sampled_image(
        device,
        ImageDesc::new_2d(
            size,
            size,
            format,
            vk::ImageUsageFlags::SAMPLED | vk::ImageUsageFlags::TRANSFER_DST,
        ),
        &colour.repeat((size * size) as usize),
    );
    let written = image_2d(
        device,
        "written",
        size,
        vk::ImageUsageFlags::STORAGE | vk::ImageUsageFlags::TRANSFER_SRC,
    );
    let output = image_2d(
        device,
        "output",
        size,
        vk::ImageUsageFlags::COLOR_ATTACHMENT | vk::ImageUsageFlags::TRANSFER_SRC,
    );
    let targets = RenderTargets::new(device, extent, format, vk::SampleCountFlags::TYPE_1).unwrap();
    let sampler = Sampler::new(device, SamplerDesc::LINEAR_CLAMP).unwrap();
    let stage = vk::ShaderStageFlags::FRAGMENT;
    let sets = BindingSets::new(device, check_fragment::BINDINGS, stage, 1).unwrap();
    let sampled = Resource::Sampled {
        image: source.handle(),
        sampler: &sampler,
        layout_use: ImageUse::ShaderRead,
    };
    sets.write(0, check_fragment::binding::SOURCE, sampled)
        .unwrap();
    let storage = Resource::StorageImage(written.handle());
    sets.write(0, check_fragment::binding::WRITTEN, storage)
        .unwrap();
    let layout = PipelineLayout::new(device, &[sets.layout()], 0, stage).unwrap();
    let vert = ShaderModule::new(device, shaders::FULLSCREEN_VERT).unwrap();
    let frag = ShaderModule::new(device, shaders::CHECK_FRAGMENT_FRAG).unwrap();
    let desc = GraphicsPipelineDesc::new(&vert, &frag, 0, &[])
        .targets(
            format,
            Some(gpu::DEPTH_FORMAT),
            vk::SampleCountFlags::TYPE_1,
        )
        .cull_mode(vk::CullModeFlags::NONE)
        .depth(false, false);
    let pipeline = GraphicsPipeline::new(device, &layout, &desc).unwrap();
    let colour_back = Readback::new(device, extent).unwrap();
    let written_back = Readback::new(device, extent).unwrap();
    device
        .immediate_submit(|r| {
            r.transition(
                written.handle(),
                ImageUse::Undefined,
                ImageUse::FragmentStorage,
            );
            r.begin_rendering(&targets, output.handle(), LoadOp::Clear([0.0; 4]))?;
            r.bind_graphics_pipeline(&pipeline);
            r.bind_graphics_set(&layout, 0, sets.set(0)?);
            r.draw(3, 0)?;
            r.end_render(output.handle(), ImageUse::CopySource)?;
            r.transition(
                written.handle(),
                ImageUse::FragmentStorage,
                ImageUse::CopySource,
            );
            colour_back.record_copy(r, output.handle())?;
            written_back.record_copy(r, written.handle())?;
            r.memory_barrier(Access::TransferWrite, Access::HostRead);
            Ok(())
        })
        .unwrap();
    let colours = colour_back.rgba8().unwrap();
    assert!(
        colours.chunks(4).all(|p| p == colour),
        "the sampled colour everywhere: {:?}",
        &colours[..8]
    );
    let stored = written_back.rgba8().unwrap();
    for y in 0..size {
        for x in 0..size {
            let i = ((y * size + x) * 4) as usize;
            assert_eq!(
                &stored[i..i + 4],
                &[x as u8, y as u8, 128, 255],
                "texel {x},{y}"
            );
        }
    }
    drop((pipeline, vert, frag, layout, sets, sampler));
    drop((targets, output, written, source, colour_back, written_back));
    gpu.assert_silent();
}

#[test]
fn a_load_pass_keeps_what_the_clear_pass_drew() {
    let Some(gpu) = Gpu::new() else { return };
    let device = &gpu.device;
    let format = vk::Format::R8G8B8A8_UNORM;
    let extent = vk::Extent2D {
        width: 16,
        height: 16,
    };
    let output = image_2d(
        device,
        "output",
        16,
        vk::ImageUsageFlags::COLOR_ATTACHMENT | vk::ImageUsageFlags::TRANSFER_SRC,
    );
    let targets = RenderTargets::new(device, extent, format, vk::SampleCountFlags::TYPE_1).unwrap();
    let back = Readback::new(device, extent).unwrap();
    device
        .immediate_submit(|r| {
            r.begin_rendering(
                &targets,
                output.handle(),
                LoadOp::Clear([1.0, 0.0, 0.0, 1.0]),
            )?;
            r.end_rendering()?;
            r.begin_rendering(
                &targets,
                output.handle(),
                LoadOp::Load {
                    output_from: ImageUse::ColorAttachment,
                },
            )?;
            r.end_render(output.handle(), ImageUse::CopySource)?;
            back.record_copy(r, output.handle())?;
            r.memory_barrier(Access::TransferWrite, Access::HostRead);
            Ok(())
        })
        .unwrap();
    assert!(
        back.rgba8()
            .unwrap()
            .chunks(4)
            .all(|p| p == [255, 0, 0, 255])
    );
    drop((targets, output, back));
    gpu.assert_silent();
}

#[test]
fn frame_buffers_grow_and_dropped_resources_wait_for_their_frames() {
    let Some(gpu) = Gpu::new() else { return };
    let device = &gpu.device;
    let mut frames = Frames::new(device).unwrap();
    let mut data = FrameBuffer::<u32>::new(
        device,
        "per-frame data",
        vk::BufferUsageFlags::STORAGE_BUFFER | vk::BufferUsageFlags::TRANSFER_SRC,
        16,
    );
    let mut most_pending = 0;
    for frame in 0..12u32 {
        let slot = frames.index();
        frames.wait().unwrap();
        let items: Vec<u32> = (0..frame * 1000 + 1).collect();
        let bytes = std::mem::size_of_val(&items[..]) as u64;
        data.write(slot, &items).unwrap();
        let (buffer, len) = data.get(slot).unwrap();
        assert_eq!(len, items.len());
        // A buffer the frame copies into, dropped every frame while the frame is open.
        let copy = Buffer::new(
            device,
            "replaced every frame",
            bytes,
            vk::BufferUsageFlags::TRANSFER_DST,
            MemoryLocation::GpuOnly,
        )
        .unwrap();
        {
            let r = frames.record().unwrap();
            r.copy_buffer(buffer, &copy, bytes).unwrap();
        }
        drop(copy);
        // Counted before the submission: after it, lavapipe may be done at once.
        most_pending = most_pending.max(device.pending_releases());
        frames.submit(false, None).unwrap();
    }
    // Each buffer is two objects (the buffer and its memory); the frame buffers that
    // grew wait too.
    assert!(
        (2..=4 * (gpu::FRAMES_IN_FLIGHT + 1)).contains(&most_pending),
        "dropped buffers go once their frames are done: at most {most_pending} waited"
    );
    assert!(data.capacities().iter().all(|&c| c >= 11_001 * 4), "grown");
    frames.wait_all().unwrap();
    assert_eq!(device.pending_releases(), 0);
    drop((data, frames));
    gpu.assert_silent();
}

/// Safe code drops a buffer that a frame in flight reads: nothing is destroyed under
/// the GPU (validation and synchronization validation stay silent), and the memory
/// is freed once that frame has finished.
#[test]
fn a_buffer_dropped_while_a_frame_reads_it_is_freed_after_that_frame() {
    let Some(gpu) = Gpu::new() else { return };
    let device = &gpu.device;
    let mut frames = Frames::new(device).unwrap();
    const BYTES: u64 = 8 << 20;
    let target = Buffer::new(
        device,
        "target",
        BYTES,
        vk::BufferUsageFlags::TRANSFER_DST,
        MemoryLocation::GpuOnly,
    )
    .unwrap();
    let before = device.allocated_bytes();
    let source = Buffer::new(
        device,
        "read in flight",
        BYTES,
        vk::BufferUsageFlags::TRANSFER_SRC,
        MemoryLocation::GpuOnly,
    )
    .unwrap();
    assert!(device.allocated_bytes() >= before + BYTES);
    frames.wait().unwrap();
    {
        let r = frames.record().unwrap();
        r.copy_buffer(&source, &target, BYTES).unwrap();
    }
    // Dropped while the frame that reads it is still being recorded: nothing can
    // destroy it before that frame is submitted.
    drop(source);
    assert!(
        device.pending_releases() >= 2,
        "the buffer and its memory wait"
    );
    assert!(
        device.allocated_bytes() >= before + BYTES,
        "its memory is still allocated while the frame records"
    );
    frames.submit(false, None).unwrap();
    // An upload in between submits and collects: it may destroy the buffer only if
    // the frame has finished by then (which is up to the driver); destroying it
    // while the frame still reads it would be a validation error, checked below.
    let upload = Buffer::with_data(
        device,
        "upload",
        vk::BufferUsageFlags::STORAGE_BUFFER,
        &[1u32],
    );
    drop(upload.unwrap());
    frames.wait_all().unwrap();
    assert_eq!(device.pending_releases(), 0, "destroyed after the frame");
    assert_eq!(device.allocated_bytes(), before, "and its memory freed");
    drop((target, frames));
    gpu.assert_silent();
}

/// Every check that used to be the caller's obligation is an error value now.
#[test]
fn recorder_misuse_is_an_error_not_a_command() {
    let Some(gpu) = Gpu::new() else { return };
    let device = &gpu.device;
    let small = Buffer::new(
        device,
        "small",
        64,
        vk::BufferUsageFlags::TRANSFER_SRC | vk::BufferUsageFlags::TRANSFER_DST,
        MemoryLocation::GpuOnly,
    )
    .unwrap();
    let large = Buffer::new(
        device,
        "large",
        256,
        vk::BufferUsageFlags::TRANSFER_SRC | vk::BufferUsageFlags::TRANSFER_DST,
        MemoryLocation::GpuOnly,
    )
    .unwrap();
    let values = storage_buffer(device);
    let fill = Fill::new(device, &values);
    let queries = gpu::TimestampQueries::new(device, 2).unwrap();
    let extent = vk::Extent2D {
        width: 8,
        height: 8,
    };
    let targets = RenderTargets::new(
        device,
        extent,
        vk::Format::R8G8B8A8_UNORM,
        vk::SampleCountFlags::TYPE_1,
    )
    .unwrap();
    let output = Image::new(
        device,
        "output",
        ImageDesc::new_2d(
            8,
            8,
            vk::Format::R8G8B8A8_UNORM,
            vk::ImageUsageFlags::COLOR_ATTACHMENT,
        ),
    )
    .unwrap();
    let message = |e: GpuError| match e {
        GpuError::Invalid(m) => m,
        other => panic!("not an Invalid error: {other}"),
    };
    device
        .immediate_submit(|r| {
            let copy = r.copy_buffer(&large, &small, 256).unwrap_err();
            assert!(message(copy).contains("256 bytes"));
            r.copy_buffer(&small, &large, 64).unwrap();

            let dispatch = r.dispatch(1, 1, 1).unwrap_err();
            assert!(message(dispatch).contains("no compute pipeline"));

            let push = r
                .push_constants(fill.pass.layout(), &[0u32; 4])
                .unwrap_err();
            assert!(message(push).contains("16 bytes of push constants"));

            if let Some(q) = &queries {
                let stamp = r.write_timestamp(q, 2).unwrap_err();
                assert!(message(stamp).contains("timestamp 2 of a pool of 2"));
            }

            let draw = r.draw(3, 0).unwrap_err();
            assert!(message(draw).contains("outside rendering"));
            r.begin_rendering(&targets, output.handle(), LoadOp::Clear([0.0; 4]))?;
            let draw = r.draw(3, 0).unwrap_err();
            assert!(message(draw).contains("no graphics pipeline"));
            let inside = r.dispatch(1, 1, 1).unwrap_err();
            assert!(message(inside).contains("inside rendering"));
            let again = r
                .begin_rendering(&targets, output.handle(), LoadOp::Clear([0.0; 4]))
                .unwrap_err();
            assert!(message(again).contains("inside rendering"));
            // Left open: the recorder ends it.
            Ok(())
        })
        .unwrap();
    drop((small, large, fill, values, queries, targets, output));
    gpu.assert_silent();
}

/// A frame buffer grows no further than one storage-buffer descriptor of the device
/// may span: the most items that fit are written and bound without a validation
/// message, one more is refused and nothing is written.
#[test]
fn frame_buffers_stop_at_the_devices_storage_range() {
    let Some(gpu) = Gpu::new() else { return };
    let device = &gpu.device;
    let most = u64::from(device.info().max_storage_buffer_range);
    let mut data = FrameBuffer::<u32>::new(
        device,
        "as large as a descriptor spans",
        vk::BufferUsageFlags::STORAGE_BUFFER,
        16,
    );
    let fit = (most / 4) as usize;
    assert!(matches!(
        data.check(fit + 1),
        Err(GpuError::TooLarge { bytes, .. }) if bytes == (fit as u64 + 1) * 4
    ));
    data.check(fit).unwrap();
    // Filling the whole range on a GPU (4 GiB on many) would take too much memory.
    if most <= 1 << 28 {
        let items = vec![7u32; fit + 1];
        assert!(data.write(0, &items).is_err());
        assert!(data.get(0).is_none(), "nothing written");
        let buffer = data.write(0, &items[..fit]).unwrap();
        assert!(buffer.size() <= most);
        let _bound = Fill::new(device, buffer);
    }
    drop(data);
    gpu.assert_silent();
}

#[test]
fn named_passes_are_timed_in_order() {
    let Some(gpu) = Gpu::new() else { return };
    let device = &gpu.device;
    let mut timer = PassTimer::new(device, 4).unwrap();
    if !timer.enabled() {
        return eprintln!("skipping: no timestamps on this device");
    }
    let values = storage_buffer(device);
    let fill = Fill::new(device, &values);
    let mut frames = Frames::new(device).unwrap();
    let slot = frames.index();
    frames.wait().unwrap();
    timer.begin_frame(slot);
    {
        let r = frames.record().unwrap();
        timer.begin(&r, slot, "first").unwrap();
        fill.dispatch(&r, 0).unwrap();
        timer.end(&r, slot).unwrap();
        r.buffer_barrier(&values, Access::ComputeWrite, Access::ComputeWrite);
        timer.begin(&r, slot, "second").unwrap();
        fill.dispatch(&r, 1).unwrap();
        timer.end(&r, slot).unwrap();
    }
    frames.submit(false, None).unwrap();
    frames.wait_all().unwrap();
    let names: Vec<_> = timer
        .results(slot)
        .unwrap()
        .into_iter()
        .map(|(name, ns)| {
            assert!(ns >= 0.0);
            name
        })
        .collect();
    assert_eq!(names, ["first", "second"]);
    drop((frames, fill, values, timer));
    gpu.assert_silent();
}

/// A binding table builds the pass's layout, and every write is checked against it:
/// the wrong kind, usage, binding number or set is an error, and nothing is written.
#[test]
fn a_compute_pass_checks_every_write_against_its_table() {
    let Some(gpu) = Gpu::new() else { return };
    let device = &gpu.device;
    const TABLE: &[Binding] = &[
        Binding {
            name: "VALUES",
            number: 0,
            kind: DescriptorKind::StorageBuffer,
        },
        Binding {
            name: "PARAMS",
            number: 1,
            kind: DescriptorKind::UniformBuffer,
        },
        Binding {
            name: "OUT",
            number: 2,
            kind: DescriptorKind::StorageImage,
        },
    ];
    let pass = ComputePass::new(device, TABLE, 2, 12).unwrap();
    let values = storage_buffer(device);
    let uniform = host_buffer(device, 64, vk::BufferUsageFlags::UNIFORM_BUFFER);
    let sampled_only = image_2d(device, "sampled only", 4, vk::ImageUsageFlags::SAMPLED);
    let sets = pass.sets();
    let refused = [
        sets.write(0, 0, Resource::Buffer(&uniform)),
        sets.write(0, 1, Resource::Buffer(&values)),
        sets.write(0, 2, Resource::Buffer(&values)),
        sets.write(0, 2, Resource::StorageImage(sampled_only.handle())),
        sets.write(0, 7, Resource::Buffer(&values)),
        sets.write(2, 0, Resource::Buffer(&values)),
    ];
    for result in refused {
        assert!(matches!(result, Err(GpuError::Invalid(_))), "{result:?}");
    }
    sets.write(1, 0, Resource::Buffer(&values)).unwrap();
    sets.write(1, 1, Resource::Buffer(&uniform)).unwrap();
    let twice = [TABLE[0], TABLE[0]];
    let twice: &'static [Binding] = Box::leak(Box::new(twice));
    assert!(ComputePass::new(device, twice, 1, 0).is_err());

    // The pass dispatches with set 1 (binding 2 is never read by the shader).
    let shader = ShaderModule::new(device, shaders::CHECK_FILL_COMP).unwrap();
    let pipeline = pass.pipeline(&shader, &[]).unwrap();
    let host = host_buffer(
        device,
        u64::from(COUNT) * 4,
        vk::BufferUsageFlags::TRANSFER_DST,
    );
    device
        .immediate_submit(|r| {
            pass.dispatch(r, &pipeline, 1, &[COUNT, 5, 0], [COUNT / 64, 1, 1])?;
            assert!(pass.dispatch(r, &pipeline, 3, &[], [1, 1, 1]).is_err());
            r.buffer_barrier(&values, Access::ComputeWrite, Access::TransferRead);
            r.copy_buffer(&values, &host, u64::from(COUNT) * 4)?;
            r.memory_barrier(Access::TransferWrite, Access::HostRead);
            Ok(())
        })
        .unwrap();
    let expected: Vec<u32> = (0..COUNT).map(|i| i * 5 + 1).collect();
    assert_eq!(words(&host), expected);
    drop((pipeline, pass, values, uniform, sampled_only, host));
    gpu.assert_silent();
}

/// An image remembers the use it was last recorded in: `use_image` moves it from
/// there, so a pass names only where the image goes next.
#[test]
fn an_image_knows_its_last_use() {
    let Some(gpu) = Gpu::new() else { return };
    let device = &gpu.device;
    let usage = vk::ImageUsageFlags::TRANSFER_DST
        | vk::ImageUsageFlags::TRANSFER_SRC
        | vk::ImageUsageFlags::SAMPLED;
    let image = image_2d(device, "tracked", 8, usage);
    assert_eq!(image.last_use(), ImageUse::Undefined);
    let host = host_buffer(device, 8 * 8 * 4, vk::BufferUsageFlags::TRANSFER_DST);
    for round in 0..2 {
        device
            .immediate_submit(|r| {
                r.use_image(&image, ImageUse::CopyDestination);
                r.clear_color_image(image.handle(), [1.0, 0.5, 0.0, 1.0])?;
                r.use_image(&image, ImageUse::ShaderRead);
                r.use_image(&image, ImageUse::ShaderRead);
                r.use_image(&image, ImageUse::CopySource);
                r.copy_image_to_buffer(image.handle(), &host, 8)?;
                r.memory_barrier(Access::TransferWrite, Access::HostRead);
                Ok(())
            })
            .unwrap();
        assert_eq!(image.last_use(), ImageUse::CopySource, "round {round}");
    }
    assert_eq!(&host.mapped().unwrap()[..4], &[255, 128, 0, 255]);
    image.upload(&texels(64, 0), ImageUse::ShaderRead).unwrap();
    assert_eq!(image.last_use(), ImageUse::ShaderRead);
    image.forget_contents();
    assert_eq!(image.last_use(), ImageUse::Undefined);
    drop((image, host));
    gpu.assert_silent();
}

#[test]
fn compute_limits_are_reported() {
    let Some(gpu) = Gpu::new() else { return };
    let info = gpu.device.info().clone();
    // Vulkan's required minimums.
    assert!(info.max_compute_shared_memory >= 16384, "{info:?}");
    assert!(info.max_compute_workgroup_invocations >= 128, "{info:?}");
    assert!(info.max_compute_workgroup_size[0] >= 128, "{info:?}");
    assert!(info.max_compute_workgroup_count[0] >= 65535, "{info:?}");
    gpu.assert_silent();
}
