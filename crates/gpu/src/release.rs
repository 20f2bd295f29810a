//! Deferred destruction, as kajiya's `defer_release`: a GPU object dropped by safe code
//! is destroyed only once every submission that may use it has finished on the GPU.
//!
//! Each submission to the queue gets a serial and signals the device's timeline
//! semaphore with it. An object dropped while no command buffer is being recorded can
//! be used only by submissions made so far, so it waits for the last serial. An object
//! dropped while a command buffer is open may be named in it, so it waits until every
//! open recording has been submitted, then for that submission's serial.

use ash::vk;
use gpu_allocator::vulkan::Allocation;

/// A Vulkan object (or memory) whose destruction is deferred.
pub(crate) enum Raw {
    Buffer(vk::Buffer),
    Image(vk::Image),
    ImageView(vk::ImageView),
    Memory(Allocation),
    Pipeline(vk::Pipeline),
    PipelineLayout(vk::PipelineLayout),
    DescriptorSetLayout(vk::DescriptorSetLayout),
    DescriptorPool(vk::DescriptorPool),
    QueryPool(vk::QueryPool),
    Sampler(vk::Sampler),
    Fence(vk::Fence),
    Semaphore(vk::Semaphore),
}

/// The bookkeeping, free of Vulkan: what was released, and after which serial it goes.
pub(crate) struct Releases<T> {
    /// The serial of the last submission (0 before the first).
    submitted: u64,
    /// Command buffers begun and neither submitted nor abandoned.
    open: usize,
    /// Released while a recording was open: they wait for the recordings' submission.
    waiting: Vec<T>,
    /// Released, each with the serial that must finish before it goes.
    queued: Vec<(u64, T)>,
}

impl<T> Default for Releases<T> {
    fn default() -> Self {
        Self {
            submitted: 0,
            open: 0,
            waiting: Vec::new(),
            queued: Vec::new(),
        }
    }
}

impl<T> Releases<T> {
    pub(crate) fn release(&mut self, item: T) {
        if self.open > 0 {
            self.waiting.push(item);
        } else {
            self.queued.push((self.submitted, item));
        }
    }

    pub(crate) fn begin_recording(&mut self) {
        self.open += 1;
    }

    /// A recording ended without a submission (an error, or its owner went).
    pub(crate) fn abandon_recording(&mut self) {
        self.open = self.open.saturating_sub(1);
        self.settle();
    }

    /// The serial the next submission signals.
    pub(crate) fn next_serial(&self) -> u64 {
        self.submitted + 1
    }

    /// An open recording was submitted with `next_serial()`.
    pub(crate) fn submitted(&mut self) {
        self.submitted += 1;
        self.open = self.open.saturating_sub(1);
        self.settle();
    }

    fn settle(&mut self) {
        if self.open == 0 {
            let serial = self.submitted;
            self.queued
                .extend(self.waiting.drain(..).map(|item| (serial, item)));
        }
    }

    /// Takes what no unfinished submission can use, once serial `finished` is done.
    pub(crate) fn take_finished(&mut self, finished: u64) -> Vec<T> {
        let (done, kept) = std::mem::take(&mut self.queued)
            .into_iter()
            .partition(|(serial, _)| *serial <= finished);
        self.queued = kept;
        done.into_iter().map(|(_, item)| item).collect()
    }

    /// Takes everything (the device is being destroyed: nothing records or runs).
    pub(crate) fn take_all(&mut self) -> Vec<T> {
        self.waiting
            .drain(..)
            .chain(self.queued.drain(..).map(|(_, item)| item))
            .collect()
    }

    pub(crate) fn submitted_serial(&self) -> u64 {
        self.submitted
    }

    pub(crate) fn len(&self) -> usize {
        self.waiting.len() + self.queued.len()
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_release_waits_for_the_submissions_made_so_far() {
        let mut r = Releases::default();
        r.begin_recording();
        r.submitted(); // serial 1 runs
        r.release("a");
        assert!(r.take_finished(0).is_empty());
        assert_eq!(r.take_finished(1), ["a"]);
    }

    #[test]
    fn a_release_during_a_recording_waits_for_its_submission() {
        let mut r = Releases::default();
        r.begin_recording();
        r.release("a");
        // Another submission (an upload in the middle of the frame) finishes first.
        r.begin_recording();
        r.submitted();
        assert!(r.take_finished(1).is_empty(), "the frame is still open");
        r.submitted(); // the frame, serial 2
        assert!(r.take_finished(1).is_empty());
        assert_eq!(r.take_finished(2), ["a"]);
        assert_eq!(r.len(), 0);
    }

    #[test]
    fn an_abandoned_recording_lets_its_releases_go_after_earlier_work() {
        let mut r = Releases::default();
        r.begin_recording();
        r.submitted();
        r.begin_recording();
        r.release("a");
        r.abandon_recording();
        assert!(r.take_finished(0).is_empty());
        assert_eq!(r.take_finished(1), ["a"]);
    }

    #[test]
    fn take_all_empties_both_lists() {
        let mut r = Releases::default();
        r.release("a");
        r.begin_recording();
        r.release("b");
        assert_eq!(r.len(), 2);
        assert_eq!(r.take_all().len(), 2);
        assert_eq!(r.len(), 0);
    }
}
