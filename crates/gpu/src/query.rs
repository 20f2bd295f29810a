use std::sync::Arc;

use ash::vk;

use crate::release::Raw;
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
        self.device.release(Raw::QueryPool(self.raw));
    }
}

/// GPU time of named passes, any number of them a frame (up to the capacity given),
/// kept per frame slot: `begin_frame` after the slot's fence, `begin` and `end`
/// around each pass while recording, `results` once the slot's fence has signalled
/// again. Does nothing where the device has no timestamps.
pub struct PassTimer {
    queries: Option<TimestampQueries>,
    max_passes: u32,
    /// For each slot, the passes recorded into it, in order.
    names: Vec<Vec<&'static str>>,
}

impl PassTimer {
    pub fn new(device: &Arc<Device>, max_passes: u32) -> Result<Self> {
        let slots = crate::FRAMES_IN_FLIGHT as u32;
        Ok(Self {
            queries: TimestampQueries::new(device, 2 * max_passes * slots)?,
            max_passes,
            names: vec![Vec::new(); slots as usize],
        })
    }

    pub fn enabled(&self) -> bool {
        self.queries.is_some()
    }

    fn first(&self, slot: usize) -> u32 {
        2 * self.max_passes * slot as u32
    }

    /// Forgets slot `slot`'s last passes and resets their queries. Call after the
    /// slot's fence, before recording into it.
    pub fn begin_frame(&mut self, slot: usize) {
        self.names[slot].clear();
        if let Some(q) = &self.queries {
            q.reset(self.first(slot), 2 * self.max_passes);
        }
    }

    /// Starts timing pass `name` once every earlier command has finished. Passes past
    /// the capacity are not timed.
    pub fn begin(
        &mut self,
        recorder: &crate::Recorder<'_>,
        slot: usize,
        name: &'static str,
    ) -> Result<()> {
        let index = self.names[slot].len() as u32;
        if index >= self.max_passes {
            return Ok(());
        }
        self.names[slot].push(name);
        match &self.queries {
            Some(q) => recorder.write_timestamp(q, self.first(slot) + 2 * index),
            None => Ok(()),
        }
    }

    /// Ends the pass begun last.
    pub fn end(&self, recorder: &crate::Recorder<'_>, slot: usize) -> Result<()> {
        let Some(index) = self.names[slot].len().checked_sub(1) else {
            return Ok(());
        };
        match &self.queries {
            Some(q) => recorder.write_timestamp(q, self.first(slot) + 2 * index as u32 + 1),
            None => Ok(()),
        }
    }

    /// Each pass of slot `slot`'s last frame with its GPU time in nanoseconds, in the
    /// order they were recorded. Empty without timestamps.
    pub fn results(&self, slot: usize) -> Result<Vec<(&'static str, f64)>> {
        let Some(q) = &self.queries else {
            return Ok(Vec::new());
        };
        let mut out = Vec::new();
        for (index, name) in self.names[slot].iter().enumerate() {
            if let Some(ns) = q.elapsed_ns(self.first(slot) + 2 * index as u32)? {
                out.push((*name, ns));
            }
        }
        Ok(out)
    }
}
