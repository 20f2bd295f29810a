use std::sync::Arc;

use ash::vk;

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
}

/// `FRAMES_IN_FLIGHT` slots, each with its own command pool and buffer, fence and
/// acquire semaphore. Use per frame: `wait` (blocks until the slot is free), then
/// `record`, then `submit`, which moves on to the next slot.
pub struct Frames {
    device: Arc<Device>,
    slots: Vec<FrameSlot>,
    current: usize,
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
            });
        }
        Ok(Self {
            device: device.clone(),
            slots,
            current: 0,
        })
    }

    /// The index of the current slot, `0..FRAMES_IN_FLIGHT`: per-slot resources
    /// (uniform buffers, readbacks) are indexed by it.
    pub fn index(&self) -> usize {
        self.current
    }

    /// Blocks until the GPU is done with the current slot's previous submission, so
    /// its per-slot resources may be written.
    pub fn wait(&self) -> Result<()> {
        self.slots[self.current].fence.wait()
    }

    /// The semaphore to hand to `Swapchain::acquire` for this slot.
    pub fn acquire_semaphore(&self) -> &Semaphore {
        &self.slots[self.current].acquired
    }

    /// Resets the current slot's command buffer and begins recording into it.
    /// Call after `wait`.
    pub fn record(&self) -> Result<Recorder<'_>> {
        let slot = &self.slots[self.current];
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
        let slot = &self.slots[self.current];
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
        self.current = (self.current + 1) % self.slots.len();
        Ok(())
    }

    /// Waits for every slot (before reading results back or tearing down).
    pub fn wait_all(&self) -> Result<()> {
        self.slots.iter().try_for_each(|s| s.fence.wait())
    }

    /// Waits for the slot submitted last.
    pub fn wait_previous(&self) -> Result<()> {
        let previous = (self.current + self.slots.len() - 1) % self.slots.len();
        self.slots[previous].fence.wait()
    }
}

impl Drop for Frames {
    fn drop(&mut self) {
        let _ = self.wait_all();
        for slot in &self.slots {
            // SAFETY: every slot's fence has been waited on.
            unsafe { self.device.raw.destroy_command_pool(slot.pool, None) };
        }
    }
}
