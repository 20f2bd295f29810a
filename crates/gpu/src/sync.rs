use std::sync::Arc;

use ash::vk;

use crate::release::Raw;
use crate::{Device, Result};

/// A fence, optionally created signalled (so the first wait of a frame slot returns at once).
pub struct Fence {
    device: Arc<Device>,
    pub(crate) raw: vk::Fence,
}

impl Fence {
    pub(crate) fn new(device: &Arc<Device>, signaled: bool) -> Result<Self> {
        let flags = if signaled {
            vk::FenceCreateFlags::SIGNALED
        } else {
            vk::FenceCreateFlags::empty()
        };
        // SAFETY: valid device.
        let raw = unsafe {
            device
                .raw
                .create_fence(&vk::FenceCreateInfo::default().flags(flags), None)?
        };
        Ok(Self {
            device: device.clone(),
            raw,
        })
    }

    pub fn wait(&self) -> Result<()> {
        // SAFETY: the fence belongs to this device.
        unsafe {
            self.device
                .raw
                .wait_for_fences(&[self.raw], true, u64::MAX)?
        };
        Ok(())
    }

    pub(crate) fn reset(&self) -> Result<()> {
        // SAFETY: callers only reset a fence they have waited on.
        unsafe { self.device.raw.reset_fences(&[self.raw])? };
        Ok(())
    }
}

impl Drop for Fence {
    fn drop(&mut self) {
        self.device.release(Raw::Fence(self.raw));
    }
}

/// A binary semaphore.
pub struct Semaphore {
    device: Arc<Device>,
    pub(crate) raw: vk::Semaphore,
}

impl Semaphore {
    pub(crate) fn new(device: &Arc<Device>) -> Result<Self> {
        // SAFETY: valid device.
        let raw = unsafe {
            device
                .raw
                .create_semaphore(&vk::SemaphoreCreateInfo::default(), None)?
        };
        Ok(Self {
            device: device.clone(),
            raw,
        })
    }
}

impl Drop for Semaphore {
    fn drop(&mut self) {
        self.device.release(Raw::Semaphore(self.raw));
    }
}
