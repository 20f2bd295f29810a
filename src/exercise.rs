use crate::scene::Scene;

/// A program's content: its scene and how the scene changes with simulated time.
/// Binaries implement this and hand it to `app::run`.
pub trait Exercise {
    /// Short name used in window titles and file names (`ex1`).
    fn name(&self) -> &'static str;

    /// Builds the scene for `seed`.
    fn scene(&mut self, seed: u64) -> anyhow::Result<Scene>;

    /// Moves the scene to simulated time `time` (seconds from the start). Everything
    /// animated is a function of time and seed, never of the frame count.
    fn update(&mut self, _scene: &mut Scene, _time: f64) {}
}
