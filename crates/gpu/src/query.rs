use std::sync::Arc;

use ash::vk;

use crate::{Device, Result};

/// A pool of GPU timestamps, reset from the host (Vulkan 1.2 hostQueryReset).
pub struct TimestampQueries {
    device: Arc<Device>,
    pub(crate) raw: vk::QueryPool,
    count: u32,
    period_ns: f64,
}

impl TimestampQueries {
    /// `None` where the queue cannot write timestamps.
    pub fn new(device: &Arc<Device>, count: u32) -> Result<Option<Self>> {
        let Some(period_ns) = device.info().timestamp_period_ns else {
            return Ok(None);
        };
        let info = vk::QueryPoolCreateInfo::default()
            .query_type(vk::QueryType::TIMESTAMP)
            .query_count(count.max(1));
        // SAFETY: valid device and create info.
        let raw = unsafe { device.raw.create_query_pool(&info, None)? };
        let queries = Self {
            device: device.clone(),
            raw,
            count: count.max(1),
            period_ns: f64::from(period_ns),
        };
        queries.reset(0, queries.count);
        Ok(Some(queries))
    }

    pub fn count(&self) -> u32 {
        self.count
    }

    /// Resets queries before they are written again; the GPU must be done with them.
    pub fn reset(&self, first: u32, count: u32) {
        // SAFETY: hostQueryReset is enabled; the range is clamped to the pool.
        unsafe {
            self.device.raw.reset_query_pool(
                self.raw,
                first.min(self.count),
                count.min(self.count - first.min(self.count)),
            )
        };
    }

    /// Nanoseconds between timestamps `first` and `first + 1`, or `None` if either is
    /// not yet written.
    pub fn elapsed_ns(&self, first: u32) -> Result<Option<f64>> {
        if first + 1 >= self.count {
            return Ok(None);
        }
        let mut ticks = [[0u64; 2]; 2];
        // SAFETY: two queries in range, each with a value and an availability word.
        let result = unsafe {
            self.device.raw.get_query_pool_results(
                self.raw,
                first,
                &mut ticks,
                vk::QueryResultFlags::TYPE_64 | vk::QueryResultFlags::WITH_AVAILABILITY,
            )
        };
        match result {
            Ok(()) | Err(vk::Result::NOT_READY) => {}
            Err(e) => return Err(e.into()),
        }
        if ticks[0][1] == 0 || ticks[1][1] == 0 {
            return Ok(None);
        }
        Ok(Some(
            ticks[1][0].wrapping_sub(ticks[0][0]) as f64 * self.period_ns,
        ))
    }
}

impl Drop for TimestampQueries {
    fn drop(&mut self) {
        // SAFETY: owners wait for the GPU before dropping.
        unsafe { self.device.raw.destroy_query_pool(self.raw, None) };
    }
}
