use std::mem::ManuallyDrop;
use std::sync::{Arc, Mutex, MutexGuard};

use ash::vk;
use gpu_allocator::vulkan::{Allocator, AllocatorCreateDesc};

use crate::release::{Raw, Releases};
use crate::requirements::{Feature, FeatureChain, Features, Limits, Offer, Requirements};
use crate::{GpuError, Instance, Result};

/// Which device to use: the best that meets the program's needs (discrete, then
/// integrated, virtual, CPU), or one named by index or name.
#[derive(Clone, Debug, Default, PartialEq, Eq)]
pub enum DeviceChoice {
    #[default]
    Best,
    /// The index in the driver's list of Vulkan 1.3 devices.
    Index(usize),
    /// A device whose name is this (ignoring case), or begins with it followed by a
    /// space or a parenthesis: "llvmpipe" is "llvmpipe (LLVM 15.0.6, 256 bits)".
    Name(String),
}

impl std::fmt::Display for DeviceChoice {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        match self {
            Self::Best => write!(f, "any device"),
            Self::Index(i) => write!(f, "index {i}"),
            Self::Name(name) => write!(f, "the name {name:?}"),
        }
    }
}

impl DeviceChoice {
    /// A number is an index, anything else a name.
    pub fn parse(value: &str) -> Self {
        match value.trim().parse() {
            Ok(index) => Self::Index(index),
            Err(_) => Self::Name(value.trim().to_string()),
        }
    }

    pub fn matches(&self, index: usize, name: &str) -> bool {
        match self {
            Self::Best => true,
            Self::Index(i) => *i == index,
            Self::Name(wanted) => {
                let (name, wanted) = (name.to_lowercase(), wanted.to_lowercase());
                name == wanted
                    || name
                        .strip_prefix(&wanted)
                        .is_some_and(|rest| rest.starts_with([' ', '(']))
            }
        }
    }
}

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
    /// The optional features enabled (what the program asked for).
    pub enabled: Features,
    /// The most bytes one storage-buffer descriptor may span.
    pub max_storage_buffer_range: u32,
    /// The most bytes one uniform-buffer descriptor may span.
    pub max_uniform_buffer_range: u32,
    /// The most texels along any side of a 3-D image.
    pub max_image_dimension_3d: u32,
}

/// The logical device, its one graphics+compute queue and the memory allocator.
/// Every GPU object holds an `Arc<Device>`, so the device is destroyed after them.
pub struct Device {
    pub(crate) instance: Arc<Instance>,
    pub(crate) physical: vk::PhysicalDevice,
    pub(crate) raw: ash::Device,
    pub(crate) queue_family: u32,
    queue: Mutex<vk::Queue>,
    allocator: ManuallyDrop<Arc<Mutex<Allocator>>>,
    upload_pool: Mutex<vk::CommandPool>,
    /// Signalled with each submission's serial as it finishes.
    timeline: vk::Semaphore,
    releases: Mutex<Releases<Raw>>,
    info: DeviceInfo,
}

struct Candidate {
    physical: vk::PhysicalDevice,
    name: String,
    kind: vk::PhysicalDeviceType,
    queue_family: Option<u32>,
}

impl Device {
    /// Creates the device `choice` names, or the best one, with a queue family for
    /// graphics and compute that can also present to `surface` when one is given,
    /// and with the base features and what `needs` asks for enabled. A device that
    /// lacks any of it is refused with every missing feature and limit named.
    pub fn new(
        instance: &Arc<Instance>,
        surface: Option<&crate::Surface>,
        choice: &DeviceChoice,
        needs: &Requirements,
    ) -> Result<Arc<Self>> {
        let candidates = candidates(instance, surface)?;
        let listed = || {
            candidates
                .iter()
                .enumerate()
                .map(|(i, c)| format!("{i}: {}", c.name))
                .collect::<Vec<_>>()
                .join(", ")
        };
        let mut chosen: Vec<&Candidate> = candidates
            .iter()
            .enumerate()
            .filter(|(i, c)| choice.matches(*i, &c.name))
            .map(|(_, c)| c)
            .collect();
        if chosen.is_empty() {
            return Err(GpuError::DeviceNotFound {
                wanted: choice.to_string(),
                available: listed(),
            });
        }
        chosen.sort_by_key(|c| (c.queue_family.is_none(), kind_rank(c.kind)));
        // The best that meets every need; else the best's refusal.
        let mut refusal = None;
        for candidate in chosen {
            let attempt = candidate
                .queue_family
                .ok_or_else(|| GpuError::Unsupported {
                    name: candidate.name.clone(),
                    missing: "a queue family with graphics, compute and present".into(),
                })
                .and_then(|family| {
                    let info = device_info(instance, candidate, family, needs)?;
                    Ok((family, info))
                });
            match attempt {
                Ok((family, info)) => {
                    return Self::create(
                        instance,
                        candidate,
                        family,
                        surface.is_some(),
                        needs,
                        info,
                    );
                }
                Err(e) => {
                    refusal.get_or_insert(e);
                }
            }
        }
        Err(refusal.unwrap_or(GpuError::NoDevice))
    }

    fn create(
        instance: &Arc<Instance>,
        chosen: &Candidate,
        queue_family: u32,
        presents: bool,
        needs: &Requirements,
        info: DeviceInfo,
    ) -> Result<Arc<Self>> {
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

        let mut enable = FeatureChain::enabling(needs.features);
        let create_info = vk::DeviceCreateInfo::default()
            .queue_create_infos(&queue_info)
            .enabled_extension_names(extensions)
            .enabled_features(&enable.core)
            .push_next(&mut enable.v12)
            .push_next(&mut enable.v13);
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
        let mut timeline_info = vk::SemaphoreTypeCreateInfo::default()
            .semaphore_type(vk::SemaphoreType::TIMELINE)
            .initial_value(0);
        let timeline_create = vk::SemaphoreCreateInfo::default().push_next(&mut timeline_info);
        // SAFETY: valid device with timeline semaphores enabled.
        let timeline = unsafe { raw.create_semaphore(&timeline_create, None)? };

        Ok(Arc::new(Self {
            instance: instance.clone(),
            physical: chosen.physical,
            raw,
            queue_family,
            queue: Mutex::new(queue),
            allocator: ManuallyDrop::new(Arc::new(Mutex::new(allocator))),
            upload_pool: Mutex::new(upload_pool),
            timeline,
            releases: Mutex::default(),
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

    /// The allocator, shared with a renderer that allocates for itself (the
    /// overlay's). Every holder also holds the device, so it goes first.
    pub(crate) fn shared_allocator(&self) -> Arc<Mutex<Allocator>> {
        Arc::clone(&self.allocator)
    }

    /// The upload command pool, locked (for renderers that upload for themselves).
    pub(crate) fn upload_pool(&self) -> MutexGuard<'_, vk::CommandPool> {
        self.upload_pool.lock().unwrap_or_else(|p| p.into_inner())
    }

    pub(crate) fn queue(&self) -> MutexGuard<'_, vk::Queue> {
        self.queue.lock().unwrap_or_else(|p| p.into_inner())
    }

    /// Waits until the device has finished all submitted work (start-up, resize and
    /// shutdown only; never per frame).
    pub fn wait_idle(&self) -> Result<()> {
        {
            let _queue = self.queue();
            // SAFETY: valid device; the queue lock serialises against submits.
            unsafe { self.raw.device_wait_idle()? };
        }
        self.collect()
    }

    fn releases(&self) -> MutexGuard<'_, Releases<Raw>> {
        self.releases.lock().unwrap_or_else(|p| p.into_inner())
    }

    /// Destroys `raw` once no submission that may use it is unfinished.
    pub(crate) fn release(&self, raw: Raw) {
        self.releases().release(raw);
    }

    /// A command buffer began recording: what is released now may be named in it.
    pub(crate) fn begin_recording(&self) {
        self.releases().begin_recording();
    }

    /// A command buffer that began recording will not be submitted.
    pub(crate) fn abandon_recording(&self) {
        self.releases().abandon_recording();
    }

    /// Submits one recorded command buffer, waiting on `waits` and signalling
    /// `signals`, `fence` and the timeline with the submission's serial; then
    /// destroys what earlier submissions have finished with. Returns the serial.
    pub(crate) fn submit(
        &self,
        cmd: vk::CommandBuffer,
        waits: &[vk::SemaphoreSubmitInfo<'_>],
        signals: &[vk::SemaphoreSubmitInfo<'_>],
        fence: vk::Fence,
    ) -> Result<u64> {
        let serial = {
            let mut releases = self.releases();
            let serial = releases.next_serial();
            let mut all_signals = signals.to_vec();
            all_signals.push(
                vk::SemaphoreSubmitInfo::default()
                    .semaphore(self.timeline)
                    .value(serial)
                    .stage_mask(vk::PipelineStageFlags2::ALL_COMMANDS),
            );
            let cmds = [vk::CommandBufferSubmitInfo::default().command_buffer(cmd)];
            let submit = vk::SubmitInfo2::default()
                .command_buffer_infos(&cmds)
                .wait_semaphore_infos(waits)
                .signal_semaphore_infos(&all_signals);
            let queue = self.queue();
            // SAFETY: the command buffer is complete; the queue is locked, and serials
            // rise in submission order because the release lock is held too.
            let result = unsafe { self.raw.queue_submit2(*queue, &[submit], fence) };
            match result {
                Ok(()) => releases.submitted(),
                Err(e) => {
                    releases.abandon_recording();
                    return Err(e.into());
                }
            }
            serial
        };
        self.collect()?;
        Ok(serial)
    }

    /// Destroys every released object whose submissions have all finished.
    pub(crate) fn collect(&self) -> Result<()> {
        // SAFETY: the timeline semaphore belongs to this device.
        let finished = unsafe { self.raw.get_semaphore_counter_value(self.timeline)? };
        let done = self.releases().take_finished(finished);
        done.into_iter().for_each(|raw| self.destroy(raw));
        Ok(())
    }

    /// Waits until every submission made so far has signalled the timeline (a fence
    /// may be seen signalled a moment before its batch's semaphore), then destroys
    /// what they were the last to use.
    pub(crate) fn finish_submitted(&self) -> Result<()> {
        let serial = self.releases().submitted_serial();
        let semaphores = [self.timeline];
        let values = [serial];
        let wait = vk::SemaphoreWaitInfo::default()
            .semaphores(&semaphores)
            .values(&values);
        // SAFETY: the timeline semaphore belongs to this device; every serial up to
        // `serial` was submitted, so the wait ends.
        unsafe { self.raw.wait_semaphores(&wait, u64::MAX)? };
        self.collect()
    }

    /// Released objects not yet destroyed.
    pub fn pending_releases(&self) -> usize {
        self.releases().len()
    }

    /// Bytes of device memory allocated to live (or released, not yet destroyed) objects.
    pub fn allocated_bytes(&self) -> u64 {
        self.allocator().generate_report().total_allocated_bytes
    }

    /// The serial of the last submission.
    pub fn submitted_serial(&self) -> u64 {
        self.releases().submitted_serial()
    }

    fn destroy(&self, raw: Raw) {
        let d = &self.raw;
        // SAFETY: every submission that may use the object has finished (the release
        // queue's rule), and the object was created on this device.
        unsafe {
            match raw {
                Raw::Buffer(b) => d.destroy_buffer(b, None),
                Raw::Image(i) => d.destroy_image(i, None),
                Raw::ImageView(v) => d.destroy_image_view(v, None),
                Raw::Memory(a) => {
                    let _ = self.allocator().free(a);
                }
                Raw::Pipeline(p) => d.destroy_pipeline(p, None),
                Raw::PipelineLayout(l) => d.destroy_pipeline_layout(l, None),
                Raw::DescriptorSetLayout(l) => d.destroy_descriptor_set_layout(l, None),
                Raw::DescriptorPool(p) => d.destroy_descriptor_pool(p, None),
                Raw::QueryPool(q) => d.destroy_query_pool(q, None),
                Raw::Sampler(s) => d.destroy_sampler(s, None),
                Raw::Fence(f) => d.destroy_fence(f, None),
                Raw::Semaphore(s) => d.destroy_semaphore(s, None),
            }
        }
    }

    /// Records `record` into a one-off command buffer, submits it and waits for it.
    /// For uploads and readbacks, not for frames.
    pub fn immediate_submit(
        self: &Arc<Self>,
        record: impl FnOnce(&crate::Recorder<'_>) -> Result<()>,
    ) -> Result<()> {
        let pool = self.upload_pool.lock().unwrap_or_else(|p| p.into_inner());
        let alloc_info = vk::CommandBufferAllocateInfo::default()
            .command_pool(*pool)
            .level(vk::CommandBufferLevel::PRIMARY)
            .command_buffer_count(1);
        // SAFETY: the pool belongs to this device and is locked.
        let cmd = unsafe { self.raw.allocate_command_buffers(&alloc_info)?[0] };
        self.begin_recording();
        let mut submitted = false;
        let result = (|| {
            let begin = vk::CommandBufferBeginInfo::default()
                .flags(vk::CommandBufferUsageFlags::ONE_TIME_SUBMIT);
            // SAFETY: freshly allocated command buffer.
            unsafe { self.raw.begin_command_buffer(cmd, &begin)? };
            // The recorder ends a rendering left open when it goes, before the end.
            record(&crate::Recorder::new(self, cmd))?;
            // SAFETY: recording began above.
            unsafe { self.raw.end_command_buffer(cmd)? };
            let fence = crate::Fence::new(self, false)?;
            submitted = true;
            self.submit(cmd, &[], &[], fence.raw)?;
            fence.wait()
        })();
        if !submitted {
            self.abandon_recording();
        }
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
            let released = self.releases().take_all();
            released.into_iter().for_each(|raw| self.destroy(raw));
            self.raw.destroy_semaphore(self.timeline, None);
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

fn device_info(
    instance: &Instance,
    chosen: &Candidate,
    queue_family: u32,
    needs: &Requirements,
) -> Result<DeviceInfo> {
    let mut chain = FeatureChain::default();
    {
        let mut features = vk::PhysicalDeviceFeatures2::default()
            .push_next(&mut chain.v12)
            .push_next(&mut chain.v13);
        // SAFETY: plain query.
        unsafe {
            instance
                .raw
                .get_physical_device_features2(chosen.physical, &mut features)
        };
        chain.core = features.features;
    }
    // SAFETY: plain queries.
    let (props, families) = unsafe {
        (
            instance.raw.get_physical_device_properties(chosen.physical),
            instance
                .raw
                .get_physical_device_queue_family_properties(chosen.physical),
        )
    };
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
    let (base_missing, mut features) = chain.offered();
    let vote = vk::SubgroupFeatureFlags::BASIC | vk::SubgroupFeatureFlags::VOTE;
    if subgroups
        .supported_stages
        .contains(vk::ShaderStageFlags::COMPUTE)
        && subgroups.supported_operations.contains(vote)
    {
        features = features.union(Features::of(&[Feature::ComputeSubgroupVote]));
    }
    let limits = props.limits;
    let offer = Offer {
        base_missing,
        features,
        limits: Limits {
            max_compute_shared_memory: limits.max_compute_shared_memory_size,
            max_compute_workgroup_invocations: limits.max_compute_work_group_invocations,
            max_push_constants_size: limits.max_push_constants_size,
            max_storage_buffer_range: limits.max_storage_buffer_range,
        },
    };
    let missing = needs.missing(&offer);
    if !missing.is_empty() {
        return Err(GpuError::Unsupported {
            name: chosen.name.clone(),
            missing: missing.join(", "),
        });
    }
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
        enabled: needs.features,
        max_storage_buffer_range: limits.max_storage_buffer_range,
        max_uniform_buffer_range: limits.max_uniform_buffer_range,
        max_image_dimension_3d: limits.max_image_dimension3_d,
    })
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::{InstanceDesc, ValidationLog};

    #[test]
    fn a_device_is_chosen_by_index_or_by_its_name_or_first_words() {
        let lavapipe = "llvmpipe (LLVM 15.0.6, 256 bits)";
        assert!(DeviceChoice::parse("0").matches(0, lavapipe));
        assert!(
            !DeviceChoice::parse("2").matches(0, lavapipe),
            "2 is an index"
        );
        assert!(!DeviceChoice::parse("15").matches(0, lavapipe));
        assert!(DeviceChoice::parse("LLVMpipe").matches(0, lavapipe));
        assert!(DeviceChoice::parse(lavapipe).matches(0, lavapipe));
        assert!(
            !DeviceChoice::parse("llvm").matches(0, lavapipe),
            "not a word"
        );
        assert!(!DeviceChoice::parse("pipe").matches(0, lavapipe));
    }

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
        Some((
            Device::new(&instance, None, &DeviceChoice::Best, &Requirements::NONE).unwrap(),
            log,
        ))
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
