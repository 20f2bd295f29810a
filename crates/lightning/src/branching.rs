//! ex5b's branching spark: the spark's walk where, at each step, with the branch
//! probability, a branch leaves the current point: the current direction turned
//! about a random axis by an angle uniform in [-max branch angle, max branch angle],
//! a length uniform in [0, 2 x mean branch length]. A branch is itself a walk to
//! that end with half the segment length and half the probability, one level deeper;
//! levels past `max_depth` (5) add nothing. The ends are swapped half the time.

use std::collections::VecDeque;

use glam::Vec3;
use rand::{RngExt, SeedableRng};

use crate::error::{angle, positive, probability};
use crate::geometry::{random_unit, rotate};
use crate::segment::Builder;
use crate::spark::{SparkParams, Walk};
use crate::{Bolt, Result, Rng};

/// How many times `branch_range` regenerates before giving up.
pub const RANGE_ATTEMPTS: usize = 1000;

#[derive(Clone, Copy, Debug, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
pub struct BranchingParams {
    #[cfg_attr(feature = "serde", serde(flatten))]
    pub spark: SparkParams,
    #[cfg_attr(feature = "serde", serde(rename = "branch_prob"))]
    pub branch_probability: f32,
    #[cfg_attr(feature = "serde", serde(rename = "max_branch_angle"))]
    pub max_branch_angle_deg: f32,
    pub mean_branch_length: f32,
    pub max_depth: u32,
    /// Keep only bolts whose branch count is in `min..=max`, by regenerating from
    /// seeds derived from the given one (see `with_branch_range`).
    pub branch_range: Option<(usize, usize)>,
}

impl Default for BranchingParams {
    fn default() -> Self {
        Self {
            spark: SparkParams {
                mean_length: 0.1,
                ..SparkParams::default()
            },
            branch_probability: 0.1,
            max_branch_angle_deg: 20.0,
            mean_branch_length: 0.5,
            max_depth: 5,
            branch_range: None,
        }
    }
}

impl BranchingParams {
    pub fn validate(&self) -> Result<()> {
        self.spark.validate()?;
        probability("branch probability", self.branch_probability)?;
        angle("max branch angle", self.max_branch_angle_deg)?;
        positive("mean branch length", self.mean_branch_length)?;
        crate::error::branch_range(self.branch_range)
    }
}

/// A branching spark for `params` and `seed`.
pub fn branching(params: &BranchingParams, seed: u64) -> Result<Bolt> {
    params.validate()?;
    crate::with_branch_range(params.branch_range, seed, |s| generate(params, s))
}

struct Pending {
    walk: Walk,
    probability: f32,
}

fn generate(params: &BranchingParams, seed: u64) -> Result<Bolt> {
    let mut rng = Rng::seed_from_u64(seed);
    let mut builder = Builder::new(params.spark.budget);
    let (mut from, mut to) = (params.spark.start, params.spark.end);
    if rng.random_bool(0.5) {
        std::mem::swap(&mut from, &mut to);
    }
    let max_branch_angle = params.max_branch_angle_deg.to_radians();
    let mut queue = VecDeque::from([Pending {
        walk: Walk {
            from,
            to,
            max_angle: params.spark.max_angle_deg.to_radians(),
            mean_length: params.spark.mean_length,
            radius: params.spark.radius,
            depth: 0,
            parent: None,
        },
        probability: params.branch_probability,
    }]);
    // Breadth first, so the main channel comes first and each branch is contiguous.
    while let Some(Pending { walk, probability }) = queue.pop_front() {
        let steps = walk.run(&mut builder, &mut rng)?;
        if walk.depth >= params.max_depth {
            continue;
        }
        for (index, direction) in steps {
            if rng.random::<f32>() >= probability {
                continue;
            }
            let axis = random_unit(&mut rng);
            let turn: f32 = if max_branch_angle > 0.0 {
                rng.random_range(-max_branch_angle..=max_branch_angle)
            } else {
                0.0
            };
            let length: f32 = rng.random_range(0.0..=2.0 * params.mean_branch_length);
            let start = builder.segments[index].end;
            let end: Vec3 = start + rotate(direction, axis, turn).normalize() * length;
            if end == start {
                continue;
            }
            queue.push_back(Pending {
                walk: Walk {
                    from: start,
                    to: end,
                    max_angle: walk.max_angle,
                    mean_length: walk.mean_length * 0.5,
                    radius: walk.radius * 0.6,
                    depth: walk.depth + 1,
                    parent: Some(index),
                },
                probability: probability * 0.5,
            });
        }
    }
    Ok(builder.finish())
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn branches_start_on_their_parent_and_respect_the_depth_limit() {
        let params = BranchingParams {
            branch_probability: 0.6,
            ..Default::default()
        };
        let bolt = branching(&params, 11).unwrap();
        assert!(bolt.branch_count() > 0);
        assert!(bolt.max_depth() <= 5);
        for s in &bolt.segments {
            if let Some(parent) = s.parent {
                let p = bolt.segments[parent];
                assert_eq!(s.start, p.end);
                assert_eq!(s.depth, p.depth + 1);
            }
        }
    }

    #[test]
    fn no_probability_no_branches() {
        let params = BranchingParams {
            branch_probability: 0.0,
            ..Default::default()
        };
        assert_eq!(branching(&params, 3).unwrap().branch_count(), 0);
    }

    #[test]
    fn the_ends_are_swapped_about_half_the_time() {
        let params = BranchingParams::default();
        let swapped = (0..200)
            .filter(|&seed| branching(&params, seed).unwrap().segments[0].start == params.spark.end)
            .count();
        assert!((70..130).contains(&swapped), "{swapped}");
    }
}
