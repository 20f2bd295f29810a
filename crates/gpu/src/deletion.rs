//! Resources replaced while frames are in flight: kept alive until every frame that
//! might still use them has finished on the GPU, then dropped, with no device wait.

use std::any::Any;

use crate::FRAMES_IN_FLIGHT;

/// Retired resources, each tagged with the serial number of the frame being recorded
/// when it was retired. A frame's fence covers only its own submission, so a resource
/// retired in frame `n` goes once frame `n` and every earlier frame are known done.
#[derive(Default)]
pub(crate) struct DeletionQueue {
    retired: Vec<(u64, Box<dyn Any + Send>)>,
    /// For each frame slot, the serial of its last submission known to be finished.
    finished: [Option<u64>; FRAMES_IN_FLIGHT],
}

impl DeletionQueue {
    pub(crate) fn retire(&mut self, serial: u64, resource: Box<dyn Any + Send>) {
        self.retired.push((serial, resource));
    }

    /// Records that frame `serial` (run in slot `serial % FRAMES_IN_FLIGHT`) has
    /// finished, and drops whatever no unfinished frame can use any more.
    pub(crate) fn finished(&mut self, serial: u64) {
        let slot = (serial % FRAMES_IN_FLIGHT as u64) as usize;
        self.finished[slot] = Some(serial);
        let finished = self.finished;
        let done = |n: u64| {
            let slot = (n % FRAMES_IN_FLIGHT as u64) as usize;
            finished[slot].is_some_and(|f| f >= n)
        };
        self.retired
            .retain(|(serial, _)| !(0..=*serial).rev().take(FRAMES_IN_FLIGHT).all(done));
    }

    /// Drops everything (the device is idle).
    pub(crate) fn clear(&mut self) {
        self.retired.clear();
    }

    pub(crate) fn len(&self) -> usize {
        self.retired.len()
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_resource_outlives_every_frame_that_may_use_it() {
        let mut queue = DeletionQueue::default();
        queue.retire(3, Box::new(()));
        queue.finished(2);
        assert_eq!(queue.len(), 1, "frame 3 has not finished");
        queue.finished(3);
        assert_eq!(queue.len(), 0, "frames 2 and 3 are done");

        queue.retire(5, Box::new(()));
        queue.finished(5);
        assert_eq!(queue.len(), 1, "frame 4 is not known to be done");
        queue.finished(4);
        assert_eq!(queue.len(), 0);
    }

    #[test]
    fn early_frames_need_no_predecessor() {
        let mut queue = DeletionQueue::default();
        queue.retire(0, Box::new(()));
        queue.finished(0);
        assert_eq!(queue.len(), 0);
    }
}
