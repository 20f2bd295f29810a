//! Procedural lightning as geometry, with no Vulkan in it.
//!
//! Five models, each a function of its parameters and a seed; the same parameters
//! and seed give the same bolt, bit for bit (libm trigonometry, a PCG generator):
//!
//! - [`spark()`](spark()): a targeted random walk between two points (frankenlab's ex5a);
//! - [`branching()`](branching()): the spark with recursive branches (ex5b);
//! - [`paper()`](paper()): Atkinson and Chamberlain's branch model with Table 1's values;
//! - [`spline()`](spline()): a bolt that follows a 3-D B-spline (the "Modeling Project");
//! - [`dbm::dbm()`]: the dielectric breakdown model, grown on a 3-D grid around
//!   obstacles towards any target (physically based; see [`dbm`]).
//!
//! A [`Bolt`] is a list of [`Segment`]s (start, end, depth, radius): the main channel
//! first, in order, then the branches. Parameters are checked into a
//! [`LightningError`], and every model stops with an error past its segment budget
//! (one million by default), so no input can hang or exhaust memory.
//!
//! ```
//! use lightning::{SparkParams, spark};
//! use glam::Vec3;
//!
//! let params = SparkParams {
//!     start: Vec3::new(-1.0, 1.0, 0.0),
//!     end: Vec3::new(1.0, 1.0, 0.0),
//!     max_angle_deg: 60.0,
//!     mean_length: 0.05,
//!     ..SparkParams::default()
//! };
//! let bolt = spark(&params, 7)?;
//! assert_eq!(bolt.segments[0].start, params.start);
//! assert_eq!(bolt.segments.last().unwrap().end, params.end);
//! assert_eq!(bolt, spark(&params, 7)?); // same seed, same bolt
//! # Ok::<(), lightning::LightningError>(())
//! ```
//!
//! Keeping the branch count in a range (the paper's bolts swing from bare to
//! thickets): set `branch_range: Some((min, max))` on [`BranchingParams`],
//! [`PaperParams`] or [`SplineParams`]. The bolt is regenerated from seeds derived
//! from yours (seed, seed + 1 x golden ratio, ...) until its branch count is in range,
//! at most [`branching::RANGE_ATTEMPTS`] times. This conditions the distribution: the
//! branch count is the unconditioned one truncated to the range, and everything else
//! (segment lengths and angles) keeps its distribution.

pub mod branching;
pub mod bspline;
pub mod dbm;
#[cfg(feature = "serde")]
pub mod document;
mod error;
pub mod geometry;
pub mod paper;
mod segment;
pub mod spark;
pub mod spline;
#[cfg(feature = "serde")]
pub mod spline_document;

pub use branching::{BranchingParams, branching};
pub use bspline::BSpline;
pub use error::{LightningError, MAX_BUDGET, MAX_MAGNITUDE, Result};
pub use paper::{BranchProperties, PaperParams, Sphere, Target, paper};
pub use segment::{Bolt, Segment};
pub use spark::{SparkParams, spark};
pub use spline::{SplineParams, spline};
#[cfg(feature = "serde")]
pub use spline_document::{SplineDocument, SplineModel};

/// The default segment budget.
pub const DEFAULT_BUDGET: usize = 1_000_000;

/// The generator behind every model.
pub type Rng = rand_pcg::Pcg64Mcg;

/// Runs `generate` with `seed`, or, when `range` is given, with derived seeds until
/// the bolt's branch count falls in it.
pub(crate) fn with_branch_range(
    range: Option<(usize, usize)>,
    seed: u64,
    generate: impl Fn(u64) -> Result<Bolt>,
) -> Result<Bolt> {
    error::branch_range(range)?;
    let Some((min, max)) = range else {
        return generate(seed);
    };
    for attempt in 0..branching::RANGE_ATTEMPTS as u64 {
        let bolt = generate(seed.wrapping_add(attempt.wrapping_mul(0x9E37_79B9_7F4A_7C15)))?;
        if (min..=max).contains(&bolt.branch_count()) {
            return Ok(bolt);
        }
    }
    Err(LightningError::BranchRange {
        min,
        max,
        attempts: branching::RANGE_ATTEMPTS,
    })
}
