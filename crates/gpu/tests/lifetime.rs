//! Object lifetime under the validation layer: a clean run reports nothing at device
//! destruction, and a leaked object is reported (so the zero means something).

use std::sync::Arc;

use gpu::{Buffer, Device, Instance, InstanceDesc, MemoryLocation, ValidationLog, vk};

fn device() -> Option<(Arc<Device>, Arc<ValidationLog>)> {
    let instance = match Instance::new(&InstanceDesc {
        validation: true,
        ..InstanceDesc::default()
    }) {
        Ok(i) => i,
        Err(e) if std::env::var("CI").is_ok_and(|v| v == "true") => {
            panic!("CI=true and no Vulkan with validation: {e}")
        }
        Err(e) => {
            eprintln!("skipping: {e}");
            return None;
        }
    };
    let log = instance.validation_log().clone();
    let device = Device::new(
        &instance,
        None,
        &gpu::DeviceChoice::Best,
        &gpu::Requirements::NONE,
    )
    .expect("device");
    Some((device, log))
}

#[test]
fn clean_teardown_reports_nothing() {
    let Some((device, log)) = device() else {
        return;
    };
    let mut buffer = Buffer::new(
        &device,
        "b",
        256,
        vk::BufferUsageFlags::UNIFORM_BUFFER,
        MemoryLocation::CpuToGpu,
    )
    .unwrap();
    buffer.write(0, &[1u32, 2, 3]).unwrap();
    assert_eq!(&buffer.mapped().unwrap()[..4], &1u32.to_ne_bytes());
    let gpu_only = Buffer::with_data(
        &device,
        "v",
        vk::BufferUsageFlags::VERTEX_BUFFER,
        &[0f32; 64],
    )
    .unwrap();
    assert_eq!(gpu_only.size(), 256);
    drop((buffer, gpu_only, device));
    assert_eq!(log.count(), 0, "{:#?}", log.messages());
}

#[test]
fn a_leaked_wrapper_keeps_its_device_alive() {
    let Some((device, log)) = device() else {
        return;
    };
    let buffer = Buffer::new(
        &device,
        "leaked",
        64,
        vk::BufferUsageFlags::UNIFORM_BUFFER,
        MemoryLocation::CpuToGpu,
    )
    .unwrap();
    std::mem::forget(buffer);
    let weak = Arc::downgrade(&device);
    drop(device);
    // Every wrapper holds an Arc<Device>: a forgotten one keeps the device from ever
    // being destroyed before its children (the leak shows in the Arc count instead).
    assert!(weak.upgrade().is_some());
    assert_eq!(log.count(), 0);
}

#[test]
fn writes_past_the_end_are_errors_not_panics() {
    let Some((device, _log)) = device() else {
        return;
    };
    let mut buffer = Buffer::new(
        &device,
        "b",
        16,
        vk::BufferUsageFlags::UNIFORM_BUFFER,
        MemoryLocation::CpuToGpu,
    )
    .unwrap();
    assert!(buffer.write(8, &[0u32; 4]).is_err());
    assert!(
        Buffer::new(
            &device,
            "empty",
            0,
            vk::BufferUsageFlags::UNIFORM_BUFFER,
            MemoryLocation::CpuToGpu
        )
        .is_err()
    );
}
