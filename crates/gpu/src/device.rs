use std::mem::ManuallyDrop;
use std::sync::{Arc, Mutex, MutexGuard};

use ash::vk;
use gpu_allocator::vulkan::{Allocator, AllocatorCreateDesc};

use crate::{GpuError, Instance, Result};

/// The environment variable that picks a device by index or by part of its name
/// (for example `FRANKENLAB_DEVICE=llvmpipe`).
pub const DEVICE_ENV: &str = "FRANKENLAB_DEVICE";

/// What the chosen physical device is and offers.
#[derive(Clone, Debug)]
pub struct DeviceInfo {
    pub name: String,
    pub kind: vk::PhysicalDeviceType,
    pub api_version: u32,
    /// The largest of 4, 2 and 1 samples that colour and depth targets both support.
    pub max_msaa_samples: vk::SampleCountFlags,
    /// Nanoseconds per timestamp tick; `None` where timestamps are not supported.
    pub timestamp_period_ns: Option<f32>,
    pub max_push_constants_size: u32,
    /// Bytes of workgroup shared memory a compute shader may declare.
    pub max_compute_shared_memory: u32,
    /// The largest local size along x, y and z.
    pub max_compute_workgroup_size: [u32; 3],
    /// The most invocations in one workgroup (x * y * z).
    pub max_compute_workgroup_invocations: u32,
    /// The most workgroups one dispatch may have along x, y and z.
    pub max_compute_workgroup_count: [u32; 3],
    /// Fragment shaders may write storage images and buffers (enabled when offered).
    pub fragment_stores: bool,
    /// The most bytes one storage-buffer descriptor may span.
    pub max_storage_buffer_range: u32,
    /// The most bytes one uniform-buffer descriptor may span.
    pub max_uniform_buffer_range: u32,
}

/// The logical device, its one graphics+compute queue and the memory allocator.
/// Every GPU object holds an `Arc<Device>`, so the device is destroyed after them.
pub struct Device {
    pub(crate) instance: Arc<Instance>,
    pub(crate) physical: vk::PhysicalDevice,
    pub(crate) raw: ash::Device,
    pub(crate) queue_family: u32,
    queue: Mutex<vk::Queue>,
    allocator: ManuallyDrop<Mutex<Allocator>>,
    upload_pool: Mutex<vk::CommandPool>,
    info: DeviceInfo,
}

struct Candidate {
    physical: vk::PhysicalDevice,
    name: String,
    kind: vk::PhysicalDeviceType,
    queue_family: Option<u32>,
}

impl Device {
    /// Picks a device (the `FRANKENLAB_DEVICE` choice, else discrete, integrated,
    /// virtual, CPU in that order) with a queue family for graphics and compute that
    /// can also present to `surface` when one is given.
    pub fn new(instance: &Arc<Instance>, surface: Option<&crate::Surface>) -> Result<Arc<Self>> {
        let candidates = candidates(instance, surface)?;
        let wanted = std::env::var(DEVICE_ENV).ok().filter(|w| !w.is_empty());
        let chosen = match &wanted {
            Some(wanted) => candidates
                .iter()
                .enumerate()
                .find(|(i, c)| {
                    wanted.parse::<usize>() == Ok(*i)
                        || c.name.to_lowercase().contains(&wanted.to_lowercase())
                })
                .map(|(_, c)| c)
                .ok_or_else(|| GpuError::DeviceNotFound {
                    wanted: wanted.clone(),
                    available: candidates
                        .iter()
                        .enumerate()
                        .map(|(i, c)| format!("{i}: {}", c.name))
                        .collect::<Vec<_>>()
                        .join(", "),
                })?,
            None => candidates
                .iter()
                .filter(|c| c.queue_family.is_some())
                .min_by_key(|c| kind_rank(c.kind))
                .ok_or(GpuError::NoDevice)?,
        };
        let queue_family = chosen.queue_family.ok_or_else(|| GpuError::Unsupported {
            name: chosen.name.clone(),
            missing: "a queue family with graphics, compute and present".into(),
        })?;
        Self::create(instance, chosen, queue_family, surface.is_some())
    }

    fn create(
        instance: &Arc<Instance>,
        chosen: &Candidate,
        queue_family: u32,
        presents: bool,
    ) -> Result<Arc<Self>> {
        let info = device_info(instance, chosen, queue_family)?;
        let priorities = [1.0];
        let queue_info = [vk::DeviceQueueCreateInfo::default()
            .queue_family_index(queue_family)
            .queue_priorities(&priorities)];
        let extensions = [ash::khr::swapchain::NAME.as_ptr()];
        if presents && !supports_extension(instance, chosen.physical, ash::khr::swapchain::NAME)? {
            return Err(GpuError::Unsupported {
                name: chosen.name.clone(),
                missing: "VK_KHR_swapchain".into(),
            });
        }
        // Swapchains only for windows: a headless instance has no surface extension.
        let extensions: &[*const i8] = if presents { &extensions } else { &[] };

        let core = vk::PhysicalDeviceFeatures::default()
            .fill_mode_non_solid(true)
            .fragment_stores_and_atomics(info.fragment_stores);
        let mut v13 = vk::PhysicalDeviceVulkan13Features::default()
            .dynamic_rendering(true)
            .synchronization2(true)
            .maintenance4(true);
        let mut v12 = vk::PhysicalDeviceVulkan12Features::default().host_query_reset(true);
        let create_info = vk::DeviceCreateInfo::default()
            .queue_create_infos(&queue_info)
            .enabled_extension_names(extensions)
            .enabled_features(&core)
            .push_next(&mut v12)
            .push_next(&mut v13);
        // SAFETY: the physical device came from this instance; features were checked.
        let raw = unsafe {
            instance
                .raw
                .create_device(chosen.physical, &create_info, None)?
        };
        // SAFETY: family and index 0 were requested above.
        let queue = unsafe { raw.get_device_queue(queue_family, 0) };

        let mut debug_settings = gpu_allocator::AllocatorDebugSettings::default();
        debug_settings.log_leaks_on_shutdown = instance.validation_enabled();
        let allocator = Allocator::new(&AllocatorCreateDesc {
            instance: instance.raw.clone(),
            device: raw.clone(),
            physical_device: chosen.physical,
            debug_settings,
            buffer_device_address: false,
            allocation_sizes: gpu_allocator::AllocationSizes::new(64 << 20, 16 << 20),
        });
        let allocator = match allocator {
            Ok(a) => a,
            Err(e) => {
                // SAFETY: nothing was created from the device.
                unsafe { raw.destroy_device(None) };
                return Err(e.into());
            }
        };
        let pool_info = vk::CommandPoolCreateInfo::default()
            .queue_family_index(queue_family)
            .flags(vk::CommandPoolCreateFlags::TRANSIENT);
        // SAFETY: valid device.
        let upload_pool = unsafe { raw.create_command_pool(&pool_info, None)? };

        Ok(Arc::new(Self {
            instance: instance.clone(),
            physical: chosen.physical,
            raw,
            queue_family,
            queue: Mutex::new(queue),
            allocator: ManuallyDrop::new(Mutex::new(allocator)),
            upload_pool: Mutex::new(upload_pool),
            info,
        }))
    }

    pub fn info(&self) -> &DeviceInfo {
        &self.info
    }

    pub fn instance(&self) -> &Arc<Instance> {
        &self.instance
    }

    pub(crate) fn allocator(&self) -> MutexGuard<'_, Allocator> {
        self.allocator.lock().unwrap_or_else(|p| p.into_inner())
    }

    pub(crate) fn queue(&self) -> MutexGuard<'_, vk::Queue> {
        self.queue.lock().unwrap_or_else(|p| p.into_inner())
    }

    /// Waits until the device has finished all submitted work (start-up, resize and
    /// shutdown only; never per frame).
    pub fn wait_idle(&self) -> Result<()> {
        // SAFETY: valid device; the queue lock serialises against submits.
        let _queue = self.queue();
        unsafe { self.raw.device_wait_idle()? };
        Ok(())
    }

    /// Records `record` into a one-off command buffer, submits it and waits for it.
    /// For uploads and readbacks, not for frames.
    pub fn immediate_submit(
        self: &Arc<Self>,
        record: impl FnOnce(&crate::Recorder<'_>),
    ) -> Result<()> {
        let pool = self.upload_pool.lock().unwrap_or_else(|p| p.into_inner());
        let alloc_info = vk::CommandBufferAllocateInfo::default()
            .command_pool(*pool)
            .level(vk::CommandBufferLevel::PRIMARY)
            .command_buffer_count(1);
        // SAFETY: the pool belongs to this device and is locked.
        let cmd = unsafe { self.raw.allocate_command_buffers(&alloc_info)?[0] };
        let result = (|| {
            let begin = vk::CommandBufferBeginInfo::default()
                .flags(vk::CommandBufferUsageFlags::ONE_TIME_SUBMIT);
            // SAFETY: freshly allocated command buffer.
            unsafe { self.raw.begin_command_buffer(cmd, &begin)? };
            record(&crate::Recorder::new(self, cmd));
            // SAFETY: recording began above.
            unsafe { self.raw.end_command_buffer(cmd)? };
            let fence = crate::Fence::new(self, false)?;
            let cmds = [vk::CommandBufferSubmitInfo::default().command_buffer(cmd)];
            let submit = [vk::SubmitInfo2::default().command_buffer_infos(&cmds)];
            {
                let queue = self.queue();
                // SAFETY: the command buffer is complete; the queue is locked.
                unsafe { self.raw.queue_submit2(*queue, &submit, fence.raw)? };
            }
            fence.wait()
        })();
        // SAFETY: the fence wait finished (or submit failed), so the buffer is idle.
        unsafe { self.raw.free_command_buffers(*pool, &[cmd]) };
        result
    }
}

impl Drop for Device {
    fn drop(&mut self) {
        // SAFETY: all objects holding an Arc<Device> are gone; wait, then destroy.
        unsafe {
            let _ = self.raw.device_wait_idle();
            let pool = self
                .upload_pool
                .get_mut()
                .map(|p| *p)
                .unwrap_or_else(|p| *p.into_inner());
            self.raw.destroy_command_pool(pool, None);
            self.report_leaked_allocations();
            ManuallyDrop::drop(&mut self.allocator);
            self.raw.destroy_device(None);
        }
    }
}

impl Device {
    /// Allocations still alive when the device goes are leaks: with validation on they
    /// count as validation errors (so tests fail on them as on a leaked Vulkan object),
    /// and gpu-allocator's own report goes to the `log` crate.
    fn report_leaked_allocations(&self) {
        if !self.instance.validation_enabled() {
            return;
        }
        let report = self.allocator().generate_report();
        for leak in &report.allocations {
            self.instance.validation_log().record(
                true,
                format!(
                    "gpu-allocator: allocation {:?} of {} bytes leaked at device destruction",
                    leak.name, leak.size
                ),
            );
        }
    }
}

fn kind_rank(kind: vk::PhysicalDeviceType) -> u8 {
    match kind {
        vk::PhysicalDeviceType::DISCRETE_GPU => 0,
        vk::PhysicalDeviceType::INTEGRATED_GPU => 1,
        vk::PhysicalDeviceType::VIRTUAL_GPU => 2,
        vk::PhysicalDeviceType::CPU => 3,
        _ => 4,
    }
}

fn candidates(instance: &Instance, surface: Option<&crate::Surface>) -> Result<Vec<Candidate>> {
    // SAFETY: plain queries on a valid instance.
    let physicals = unsafe { instance.raw.enumerate_physical_devices()? };
    let mut out = Vec::new();
    for physical in physicals {
        // SAFETY: as above.
        let props = unsafe { instance.raw.get_physical_device_properties(physical) };
        if props.api_version < vk::API_VERSION_1_3 {
            continue;
        }
        let name = props
            .device_name_as_c_str()
            .map(|n| n.to_string_lossy().into_owned())
            .unwrap_or_default();
        // SAFETY: as above.
        let families = unsafe {
            instance
                .raw
                .get_physical_device_queue_family_properties(physical)
        };
        let mut queue_family = None;
        for (index, family) in families.iter().enumerate() {
            let flags = vk::QueueFlags::GRAPHICS | vk::QueueFlags::COMPUTE;
            if !family.queue_flags.contains(flags) {
                continue;
            }
            let presents = match surface {
                Some(s) => s.supports(physical, index as u32)?,
                None => true,
            };
            if presents {
                queue_family = Some(index as u32);
                break;
            }
        }
        out.push(Candidate {
            physical,
            name,
            kind: props.device_type,
            queue_family,
        });
    }
    if out.is_empty() {
        return Err(GpuError::NoDevice);
    }
    Ok(out)
}

fn supports_extension(
    instance: &Instance,
    physical: vk::PhysicalDevice,
    name: &std::ffi::CStr,
) -> Result<bool> {
    // SAFETY: plain query.
    let extensions = unsafe {
        instance
            .raw
            .enumerate_device_extension_properties(physical)?
    };
    Ok(extensions
        .iter()
        .any(|e| e.extension_name_as_c_str() == Ok(name)))
}

fn device_info(instance: &Instance, chosen: &Candidate, queue_family: u32) -> Result<DeviceInfo> {
    let mut v13 = vk::PhysicalDeviceVulkan13Features::default();
    let mut v12 = vk::PhysicalDeviceVulkan12Features::default();
    let core = {
        let mut features = vk::PhysicalDeviceFeatures2::default()
            .push_next(&mut v12)
            .push_next(&mut v13);
        // SAFETY: plain query.
        unsafe {
            instance
                .raw
                .get_physical_device_features2(chosen.physical, &mut features)
        };
        features.features
    };
    // SAFETY: plain queries.
    let (props, families) = unsafe {
        (
            instance.raw.get_physical_device_properties(chosen.physical),
            instance
                .raw
                .get_physical_device_queue_family_properties(chosen.physical),
        )
    };
    let mut missing = Vec::new();
    if v13.dynamic_rendering == 0 {
        missing.push("dynamicRendering");
    }
    if v13.synchronization2 == 0 {
        missing.push("synchronization2");
    }
    if v13.maintenance4 == 0 {
        missing.push("maintenance4");
    }
    if v12.host_query_reset == 0 {
        missing.push("hostQueryReset");
    }
    if core.fill_mode_non_solid == 0 {
        missing.push("fillModeNonSolid");
    }
    // raytrace's compute shader waits on subgroup barriers and asks whether its
    // subgroup is one row of the workgroup (subgroupAllEqual).
    let mut subgroups = vk::PhysicalDeviceSubgroupProperties::default();
    {
        let mut props2 = vk::PhysicalDeviceProperties2::default().push_next(&mut subgroups);
        // SAFETY: plain query.
        unsafe {
            instance
                .raw
                .get_physical_device_properties2(chosen.physical, &mut props2)
        };
    }
    let needed = vk::SubgroupFeatureFlags::BASIC | vk::SubgroupFeatureFlags::VOTE;
    if !subgroups
        .supported_stages
        .contains(vk::ShaderStageFlags::COMPUTE)
        || !subgroups.supported_operations.contains(needed)
    {
        missing.push("subgroup basic and vote operations in compute shaders");
    }
    if !missing.is_empty() {
        return Err(GpuError::Unsupported {
            name: chosen.name.clone(),
            missing: missing.join(", "),
        });
    }
    let limits = props.limits;
    let counts = limits.framebuffer_color_sample_counts & limits.framebuffer_depth_sample_counts;
    let max_msaa_samples = [vk::SampleCountFlags::TYPE_4, vk::SampleCountFlags::TYPE_2]
        .into_iter()
        .find(|s| counts.contains(*s))
        .unwrap_or(vk::SampleCountFlags::TYPE_1);
    let timestamps = families[queue_family as usize].timestamp_valid_bits > 0
        && limits.timestamp_compute_and_graphics != 0;
    Ok(DeviceInfo {
        name: chosen.name.clone(),
        kind: chosen.kind,
        api_version: props.api_version,
        max_msaa_samples,
        timestamp_period_ns: timestamps.then_some(limits.timestamp_period),
        max_push_constants_size: limits.max_push_constants_size,
        max_compute_shared_memory: limits.max_compute_shared_memory_size,
        max_compute_workgroup_size: limits.max_compute_work_group_size,
        max_compute_workgroup_invocations: limits.max_compute_work_group_invocations,
        max_compute_workgroup_count: limits.max_compute_work_group_count,
        fragment_stores: core.fragment_stores_and_atomics != 0,
        max_storage_buffer_range: limits.max_storage_buffer_range,
        max_uniform_buffer_range: limits.max_uniform_buffer_range,
    })
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::{InstanceDesc, ValidationLog};

    /// A device with the validation layer, or `None` (after a note) without Vulkan
    /// outside CI.
    fn validated_device() -> Option<(Arc<Device>, Arc<ValidationLog>)> {
        let desc = InstanceDesc {
            validation: true,
            ..InstanceDesc::default()
        };
        let instance = match Instance::new(&desc) {
            Ok(i) => i,
            Err(e) if std::env::var("CI").is_ok_and(|v| v == "true") => {
                panic!("CI=true and no Vulkan: {e}")
            }
            Err(e) => {
                eprintln!("skipping: {e}");
                return None;
            }
        };
        let log = instance.validation_log().clone();
        Some((Device::new(&instance, None).unwrap(), log))
    }

    /// The zero that the tests check at teardown means something: a raw object left
    /// alive when the device is destroyed is reported by the validation layer.
    #[test]
    fn validation_reports_an_object_leaked_at_device_destruction() {
        let Some((device, log)) = validated_device() else {
            return;
        };
        // SAFETY: a valid device; the semaphore is deliberately never destroyed.
        unsafe {
            device
                .raw
                .create_semaphore(&vk::SemaphoreCreateInfo::default(), None)
        }
        .unwrap();
        drop(device);
        assert!(log.errors() > 0, "the leaked semaphore went unreported");
    }

    /// Memory leaked from gpu-allocator (not a Vulkan object) is reported too.
    #[test]
    fn validation_reports_an_allocation_leaked_at_device_destruction() {
        let Some((device, log)) = validated_device() else {
            return;
        };
        let allocation = device
            .allocator()
            .allocate(&gpu_allocator::vulkan::AllocationCreateDesc {
                name: "deliberate leak",
                requirements: vk::MemoryRequirements {
                    size: 256,
                    alignment: 16,
                    memory_type_bits: u32::MAX,
                },
                location: gpu_allocator::MemoryLocation::CpuToGpu,
                linear: true,
                allocation_scheme: gpu_allocator::vulkan::AllocationScheme::GpuAllocatorManaged,
            })
            .unwrap();
        std::mem::forget(allocation);
        assert_eq!(log.count(), 0);
        drop(device);
        assert_eq!(log.errors(), 1, "{:?}", log.messages());
        assert!(log.messages()[0].contains("deliberate leak"));
    }
}
