//! Long edits off the frame thread. A copy of the editor goes to a thread of its own
//! with a `clouds::Progress`; the clouds shown stay the ones before the edit until
//! the edited copy comes back. A window polls the job every frame and shows how far
//! it got, and Escape stops it; a headless run waits for it with a progress bar on a
//! terminal, and SIGINT or SIGTERM stop it. A stopped job's copy is dropped, so the
//! clouds stay as they were and nothing half-done is written.

use std::collections::VecDeque;
use std::sync::Arc;
use std::thread::JoinHandle;
use std::time::Duration;

use clouds::Progress;

use super::editor::Editor;
use crate::shell::signals::{self, InterruptedWhile};

/// What a job gives back: the edited editor and a line to say when it lands.
pub type Outcome = anyhow::Result<(Editor, Option<String>)>;

/// How often a wait looks at the job and the signals.
const POLL: Duration = Duration::from_millis(25);

pub struct Job {
    label: String,
    progress: Arc<Progress>,
    handle: JoinHandle<Outcome>,
}

impl Job {
    /// Runs `work` (which owns its copy of the editor) on a thread of its own.
    /// `label` says what it does ("growing the clouds").
    pub fn spawn(
        label: impl Into<String>,
        work: impl FnOnce(&Progress) -> Outcome + Send + 'static,
    ) -> Self {
        let progress = Arc::new(Progress::new());
        let shared = progress.clone();
        Self {
            label: label.into(),
            progress,
            handle: std::thread::spawn(move || work(&shared)),
        }
    }

    pub fn label(&self) -> &str {
        &self.label
    }

    /// The share done, 0 to 1.
    pub fn fraction(&self) -> f32 {
        self.progress.fraction()
    }

    /// The outcome once the work finished; the job itself while it runs.
    pub fn try_finish(self) -> Result<Outcome, Self> {
        if self.handle.is_finished() {
            Ok(self.join())
        } else {
            Err(self)
        }
    }

    /// Stops the work without waiting: its thread ends within a unit of work (one
    /// plane of the field or one chunk) and its copy of the editor is dropped.
    pub fn cancel(self) {
        self.progress.stop();
    }

    /// Waits for the outcome, drawing a bar on stderr when that is a terminal. SIGINT
    /// or SIGTERM stop the work: the error is then `InterruptedWhile`.
    pub fn wait(self) -> Outcome {
        let bar = indicatif::ProgressBar::new(1000)
            .with_style(
                indicatif::ProgressStyle::with_template("{msg} [{bar:40}] {percent}% {elapsed}")
                    .expect("the template is valid")
                    .progress_chars("=> "),
            )
            .with_message(self.label.clone());
        while !self.handle.is_finished() {
            if signals::stop_requested() {
                self.progress.stop();
                bar.finish_and_clear();
                let _ = self.handle.join();
                return Err(InterruptedWhile(self.label).into());
            }
            bar.set_position((self.fraction() * 1000.0) as u64);
            std::thread::sleep(POLL);
        }
        bar.finish_and_clear();
        self.join()
    }

    fn join(self) -> Outcome {
        let label = self.label;
        self.handle
            .join()
            .unwrap_or_else(|_| Err(anyhow::anyhow!("{label} failed: its thread panicked")))
    }
}

/// The most commands that wait for a running job; past them, commands are refused.
pub const MAX_QUEUED: usize = 256;

/// The job running, if any, and the commands given since, which wait for it to land
/// and are then taken in order until one starts the next job.
pub struct Pending<C> {
    job: Option<Job>,
    queue: VecDeque<C>,
}

impl<C> Default for Pending<C> {
    fn default() -> Self {
        Self {
            job: None,
            queue: VecDeque::new(),
        }
    }
}

impl<C> Pending<C> {
    pub fn job(&self) -> Option<&Job> {
        self.job.as_ref()
    }

    /// Runs `job` from now on (no job may be running).
    pub fn start(&mut self, job: Job) {
        debug_assert!(self.job.is_none(), "one job at a time");
        self.job = Some(job);
    }

    /// Queues `command`; false when `MAX_QUEUED` already wait.
    pub fn push(&mut self, command: C) -> bool {
        let room = self.queue.len() < MAX_QUEUED;
        if room {
            self.queue.push_back(command);
        }
        room
    }

    /// The next command to apply: none while a job runs.
    pub fn next_command(&mut self) -> Option<C> {
        if self.job.is_some() {
            None
        } else {
            self.queue.pop_front()
        }
    }

    /// Cancels the running job and drops the commands waiting for it: the job's label
    /// and how many were dropped, or `None` when no job runs.
    pub fn cancel(&mut self) -> Option<(String, usize)> {
        let job = self.job.take()?;
        let label = job.label().to_string();
        job.cancel();
        let dropped = self.queue.len();
        self.queue.clear();
        Some((label, dropped))
    }

    /// The running job's outcome once it has finished (a window's frame looks).
    pub fn poll(&mut self) -> Option<Outcome> {
        match self.job.take()?.try_finish() {
            Ok(outcome) => Some(outcome),
            Err(running) => {
                self.job = Some(running);
                None
            }
        }
    }

    /// Waits for the running job's outcome (`Job::wait`).
    pub fn wait(&mut self) -> Option<Outcome> {
        self.job.take().map(Job::wait)
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use clouds::{Cloud, CloudError, FieldFunction, Metaball};

    fn editor() -> Editor {
        let mut cloud = Cloud::new(FieldFunction::Wyvill);
        cloud.balls.push(Metaball {
            center: glam::Vec3::ZERO,
            radius: 1.0,
        });
        Editor::new(&[cloud], 1).unwrap()
    }

    #[test]
    fn a_job_gives_back_its_edit_and_a_cancelled_one_stops() {
        let e = editor();
        let job = Job::spawn("thresholding", move |p| {
            Ok((e.threshold_scaled(1.5, p)?, Some("done".into())))
        });
        let (edited, note) = job.wait().unwrap();
        assert_eq!(note.as_deref(), Some("done"));
        assert_eq!(edited.clouds().next().unwrap().threshold(), 0.75);

        let (sender, receiver) = std::sync::mpsc::channel();
        let job = Job::spawn("waiting", move |p| {
            while !p.stopped() {
                std::thread::sleep(Duration::from_millis(1));
            }
            sender.send(()).unwrap();
            Err(CloudError::Stopped.into())
        });
        let job = job.try_finish().err().expect("still running");
        assert_eq!(job.label(), "waiting");
        job.cancel();
        receiver
            .recv_timeout(Duration::from_secs(5))
            .expect("the work saw the stop");
    }

    #[test]
    fn commands_wait_for_the_job_and_a_cancel_drops_them() {
        let mut pending: Pending<u32> = Pending::default();
        assert!(pending.push(1));
        assert_eq!(pending.next_command(), Some(1), "no job: at once");
        let (sender, receiver) = std::sync::mpsc::channel::<()>();
        pending.start(Job::spawn("waiting", move |_| {
            receiver.recv().unwrap();
            Ok((editor(), None))
        }));
        assert!(pending.push(2) && pending.push(3));
        assert_eq!(pending.next_command(), None, "they wait for the job");
        assert!(pending.poll().is_none(), "still running");
        sender.send(()).unwrap();
        assert!(pending.wait().unwrap().is_ok());
        assert_eq!(pending.next_command(), Some(2));
        pending.start(Job::spawn("stopped", |p| {
            while !p.stopped() {
                std::thread::sleep(Duration::from_millis(1));
            }
            Err(CloudError::Stopped.into())
        }));
        for k in 0..MAX_QUEUED {
            pending.push(10 + k as u32);
        }
        assert!(!pending.push(0), "full");
        assert_eq!(pending.cancel(), Some(("stopped".to_string(), MAX_QUEUED)));
        assert_eq!(pending.next_command(), None, "dropped with the job");
        assert_eq!(pending.cancel(), None);
    }
}
