use std::cell::Cell;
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
    /// The serial of the slot's last submission, if any.
    submitted: Option<u64>,
    /// Recording began and the slot has not been submitted since.
    open: Cell<bool>,
}

/// `FRAMES_IN_FLIGHT` slots, each with its own command pool and buffer, fence and
/// acquire semaphore. Use per frame: `wait` (blocks until the slot is free), then
/// `record`, then `submit`, which moves on to the next slot. Frames are numbered by
/// a serial that counts submissions; frame `n` runs in slot `n % FRAMES_IN_FLIGHT`.
/// Resources dropped while running need nothing from their owner: the device
/// destroys them once no frame in flight can use them.
pub struct Frames {
    device: Arc<Device>,
    slots: Vec<FrameSlot>,
    serial: u64,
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
                open: Cell::new(false),
            });
        }
        Ok(Self {
            device: device.clone(),
            slots,
            serial: 0,
        })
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
    /// its per-slot resources may be written, and destroys the dropped resources that
    /// no submission in flight can use any more. Returns that submission's serial.
    pub fn wait(&mut self) -> Result<Option<u64>> {
        let slot = &self.slots[self.current()];
        slot.fence.wait()?;
        self.device.collect()?;
        Ok(slot.submitted)
    }

    /// The semaphore to hand to `Swapchain::acquire` for this slot.
    pub fn acquire_semaphore(&self) -> &Semaphore {
        &self.slots[self.current()].acquired
    }

    /// Resets the current slot's command buffer and begins recording into it.
    /// Waits for the slot's previous submission first (at once after `wait`).
    pub fn record(&self) -> Result<Recorder<'_>> {
        let slot = &self.slots[self.current()];
        if !slot.open.replace(true) {
            self.device.begin_recording();
        }
        slot.fence.wait()?;
        // SAFETY: the slot's fence has signalled, so the pool is idle.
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
        if !slot.open.replace(false) {
            return Err(crate::GpuError::Invalid(
                "a frame submitted with nothing recorded".into(),
            ));
        }
        // SAFETY: recording began in `record`.
        if let Err(e) = unsafe { self.device.raw.end_command_buffer(slot.cmd) } {
            self.device.abandon_recording();
            return Err(e.into());
        }
        let waits = [vk::SemaphoreSubmitInfo::default()
            .semaphore(slot.acquired.raw)
            .stage_mask(vk::PipelineStageFlags2::COLOR_ATTACHMENT_OUTPUT)];
        let waits: &[_] = if presenting { &waits } else { &[] };
        let signals: Vec<_> = signal
            .iter()
            .map(|s| {
                vk::SemaphoreSubmitInfo::default()
                    .semaphore(s.raw)
                    .stage_mask(vk::PipelineStageFlags2::ALL_COMMANDS)
            })
            .collect();
        if let Err(e) = slot.fence.reset() {
            self.device.abandon_recording();
            return Err(e);
        }
        self.device
            .submit(slot.cmd, waits, &signals, slot.fence.raw)?;
        self.slots[current].submitted = Some(self.serial);
        self.serial += 1;
        Ok(())
    }

    /// Waits for every slot (before reading results back, resizing or tearing down)
    /// and destroys what the finished frames were the last to use.
    pub fn wait_all(&mut self) -> Result<()> {
        self.slots.iter().try_for_each(|s| s.fence.wait())?;
        self.device.finish_submitted()
    }
}

impl Drop for Frames {
    fn drop(&mut self) {
        let _ = self.slots.iter().try_for_each(|s| s.fence.wait());
        for slot in &self.slots {
            if slot.open.get() {
                self.device.abandon_recording();
            }
            // SAFETY: every slot's fence has been waited on.
            unsafe { self.device.raw.destroy_command_pool(slot.pool, None) };
        }
    }
}
