use std::sync::{Arc, Mutex, MutexGuard};

use ash::vk;

use crate::deletion::DeletionQueue;
use crate::{Device, Fence, Recorder, Result, Semaphore};

/// Frames in flight: the CPU records frame N+1 while the GPU runs frame N.
pub const FRAMES_IN_FLIGHT: usize = 2;

struct FrameSlot {
    pool: vk::CommandPool,
    cmd: vk::CommandBuffer,
    /// Signalled when the GPU has finished this slot's last submission.
    fence: Fence,
    /// Signalled by the swapchain when this slot's acquired image is ready.
    acquired: Semaphore,
    /// The serial of the slot's last submission, if any.
    submitted: Option<u64>,
}

/// `FRAMES_IN_FLIGHT` slots, each with its own command pool and buffer, fence and
/// acquire semaphore. Use per frame: `wait` (blocks until the slot is free), then
/// `record`, then `submit`, which moves on to the next slot. Frames are numbered by
/// a serial that counts submissions; frame `n` runs in slot `n % FRAMES_IN_FLIGHT`.
/// Resources replaced while running go to `retire`, which drops them once no frame
/// in flight can use them.
pub struct Frames {
    device: Arc<Device>,
    slots: Vec<FrameSlot>,
    serial: u64,
    deletions: Mutex<DeletionQueue>,
}

impl Frames {
    pub fn new(device: &Arc<Device>) -> Result<Self> {
        let mut slots = Vec::with_capacity(FRAMES_IN_FLIGHT);
        for _ in 0..FRAMES_IN_FLIGHT {
            let info = vk::CommandPoolCreateInfo::default()
                .queue_family_index(device.queue_family)
                .flags(vk::CommandPoolCreateFlags::TRANSIENT);
            // SAFETY: valid device.
            let pool = unsafe { device.raw.create_command_pool(&info, None)? };
            let alloc = vk::CommandBufferAllocateInfo::default()
                .command_pool(pool)
                .level(vk::CommandBufferLevel::PRIMARY)
                .command_buffer_count(1);
            // SAFETY: the pool was just created.
            let cmd = match unsafe { device.raw.allocate_command_buffers(&alloc) } {
                Ok(cmds) => cmds[0],
                Err(e) => {
                    // SAFETY: unused pool.
                    unsafe { device.raw.destroy_command_pool(pool, None) };
                    return Err(e.into());
                }
            };
            let sync = Fence::new(device, true).and_then(|f| Ok((f, Semaphore::new(device)?)));
            let (fence, acquired) = match sync {
                Ok(pair) => pair,
                Err(e) => {
                    // SAFETY: unused pool.
                    unsafe { device.raw.destroy_command_pool(pool, None) };
                    return Err(e);
                }
            };
            slots.push(FrameSlot {
                pool,
                cmd,
                fence,
                acquired,
                submitted: None,
            });
        }
        Ok(Self {
            device: device.clone(),
            slots,
            serial: 0,
            deletions: Mutex::default(),
        })
    }

    fn deletions(&self) -> MutexGuard<'_, DeletionQueue> {
        self.deletions.lock().unwrap_or_else(|p| p.into_inner())
    }

    fn current(&self) -> usize {
        (self.serial % FRAMES_IN_FLIGHT as u64) as usize
    }

    /// The index of the current slot, `0..FRAMES_IN_FLIGHT`: per-slot resources
    /// (uniform buffers, readbacks) are indexed by it.
    pub fn index(&self) -> usize {
        self.current()
    }

    /// The serial of the frame to be recorded next.
    pub fn serial(&self) -> u64 {
        self.serial
    }

    /// Blocks until the GPU is done with the current slot's previous submission, so
    /// its per-slot resources may be written, and drops the retired resources that
    /// no frame in flight can use any more. Returns that submission's serial.
    pub fn wait(&mut self) -> Result<Option<u64>> {
        let slot = &self.slots[self.current()];
        slot.fence.wait()?;
        let finished = slot.submitted;
        if let Some(serial) = finished {
            self.deletions().finished(serial);
        }
        Ok(finished)
    }

    /// Keeps `resource` alive until every frame recorded so far has finished on the
    /// GPU (the frame being recorded included), then drops it: for buffers, images
    /// and meshes replaced while running, with no device wait.
    pub fn retire(&self, resource: impl std::any::Any + Send) {
        self.deletions().retire(self.serial, Box::new(resource));
    }

    /// Resources retired and not yet dropped.
    pub fn retired_count(&self) -> usize {
        self.deletions().len()
    }

    /// The semaphore to hand to `Swapchain::acquire` for this slot.
    pub fn acquire_semaphore(&self) -> &Semaphore {
        &self.slots[self.current()].acquired
    }

    /// Resets the current slot's command buffer and begins recording into it.
    /// Call after `wait`.
    pub fn record(&self) -> Result<Recorder<'_>> {
        let slot = &self.slots[self.current()];
        // SAFETY: the caller waited on the slot's fence, so the pool is idle.
        unsafe {
            self.device
                .raw
                .reset_command_pool(slot.pool, vk::CommandPoolResetFlags::empty())?;
            let begin = vk::CommandBufferBeginInfo::default()
                .flags(vk::CommandBufferUsageFlags::ONE_TIME_SUBMIT);
            self.device.raw.begin_command_buffer(slot.cmd, &begin)?;
        }
        Ok(Recorder::new(&self.device, slot.cmd))
    }

    /// Ends recording and submits the current slot, waiting on the acquire semaphore
    /// when `presenting` and signalling `signal` (the swapchain image's
    /// render-finished semaphore) if given; then moves to the next slot.
    pub fn submit(&mut self, presenting: bool, signal: Option<&Semaphore>) -> Result<()> {
        let current = self.current();
        let slot = &self.slots[current];
        // SAFETY: recording began in `record`.
        unsafe { self.device.raw.end_command_buffer(slot.cmd)? };
        let cmds = [vk::CommandBufferSubmitInfo::default().command_buffer(slot.cmd)];
        let waits = [vk::SemaphoreSubmitInfo::default()
            .semaphore(slot.acquired.raw)
            .stage_mask(vk::PipelineStageFlags2::COLOR_ATTACHMENT_OUTPUT)];
        let signals: Vec<_> = signal
            .iter()
            .map(|s| {
                vk::SemaphoreSubmitInfo::default()
                    .semaphore(s.raw)
                    .stage_mask(vk::PipelineStageFlags2::ALL_COMMANDS)
            })
            .collect();
        let mut submit = vk::SubmitInfo2::default()
            .command_buffer_infos(&cmds)
            .signal_semaphore_infos(&signals);
        if presenting {
            submit = submit.wait_semaphore_infos(&waits);
        }
        slot.fence.reset()?;
        {
            let queue = self.device.queue();
            // SAFETY: the command buffer is complete; the queue is locked.
            unsafe {
                self.device
                    .raw
                    .queue_submit2(*queue, &[submit], slot.fence.raw)?
            };
        }
        self.slots[current].submitted = Some(self.serial);
        self.serial += 1;
        Ok(())
    }

    /// Waits for every slot (before reading results back, resizing or tearing down)
    /// and drops every retired resource.
    pub fn wait_all(&mut self) -> Result<()> {
        self.slots.iter().try_for_each(|s| s.fence.wait())?;
        self.deletions().clear();
        Ok(())
    }
}

impl Drop for Frames {
    fn drop(&mut self) {
        let _ = self.slots.iter().try_for_each(|s| s.fence.wait());
        self.deletions().clear();
        for slot in &self.slots {
            // SAFETY: every slot's fence has been waited on.
            unsafe { self.device.raw.destroy_command_pool(slot.pool, None) };
        }
    }
}
