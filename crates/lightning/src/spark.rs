//! ex5a's spark: a targeted random walk from `start` to `end`.
//!
//! Each step aims at the end from the current point, turns that aim about a fresh
//! random axis by an angle uniform in [-max, max] and goes a length uniform in
//! [0, 2 x mean]. When the walk is closer to the end than the mean length, one last
//! segment joins the end exactly.

use glam::Vec3;
use rand::{RngExt, SeedableRng};

use crate::error::{angle, budget, point, positive};
use crate::geometry::{random_unit, rotate};
use crate::segment::Builder;
use crate::{Bolt, DEFAULT_BUDGET, LightningError, Result, Rng, Segment};

#[derive(Clone, Copy, Debug, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
pub struct SparkParams {
    pub start: Vec3,
    pub end: Vec3,
    /// Largest turn of a segment away from the aim, degrees in [0, 180].
    #[cfg_attr(feature = "serde", serde(rename = "max_angle"))]
    pub max_angle_deg: f32,
    /// Mean segment length (lengths are uniform in [0, 2 x mean]).
    pub mean_length: f32,
    /// Channel radius given to every segment.
    pub radius: f32,
    /// The most segments a bolt may have; more is an error, not a hang.
    pub budget: usize,
}

impl Default for SparkParams {
    fn default() -> Self {
        Self {
            start: Vec3::ZERO,
            end: Vec3::X,
            max_angle_deg: 60.0,
            mean_length: 0.01,
            radius: 0.002,
            budget: DEFAULT_BUDGET,
        }
    }
}

impl SparkParams {
    pub fn validate(&self) -> Result<()> {
        point("start", self.start)?;
        point("end", self.end)?;
        angle("max angle", self.max_angle_deg)?;
        positive("mean length", self.mean_length)?;
        positive("radius", self.radius)?;
        if self.start == self.end {
            return Err(LightningError::SameEnds);
        }
        budget(self.budget)?;
        Ok(())
    }
}

/// A spark for `params` and `seed`.
pub fn spark(params: &SparkParams, seed: u64) -> Result<Bolt> {
    params.validate()?;
    let mut rng = Rng::seed_from_u64(seed);
    let mut builder = Builder::new(params.budget);
    let walk = Walk {
        from: params.start,
        to: params.end,
        max_angle: params.max_angle_deg.to_radians(),
        mean_length: params.mean_length,
        radius: params.radius,
        depth: 0,
        parent: None,
    };
    walk.run(&mut builder, &mut rng)?;
    Ok(builder.finish())
}

/// One targeted walk: shared by the spark and each branch of a branching spark.
pub(crate) struct Walk {
    pub from: Vec3,
    pub to: Vec3,
    pub max_angle: f32,
    pub mean_length: f32,
    pub radius: f32,
    pub depth: u32,
    pub parent: Option<usize>,
}

impl Walk {
    /// Pushes the walk's segments; returns each random step's segment index and
    /// direction (the joining segment at the end is not a step).
    pub fn run(&self, builder: &mut Builder, rng: &mut Rng) -> Result<Vec<(usize, Vec3)>> {
        let mut steps = Vec::new();
        let mut at = self.from;
        let mut parent = self.parent;
        let push = |builder: &mut Builder, start: Vec3, end: Vec3, parent: &mut Option<usize>| {
            let index = builder.push(Segment {
                start,
                end,
                depth: self.depth,
                radius: self.radius,
                parent: parent.take(),
            })?;
            Ok::<usize, LightningError>(index)
        };
        // Each step depends on the one before, so the walk is as fast as that chain of
        // dependent operations. What is left to go is turned before it is scaled, so
        // its length's square root and division run beside the rotation, not before
        // it: one square root a step instead of three (docs/PERFORMANCE.md).
        loop {
            let left = self.to - at;
            let distance = left.length();
            if distance < self.mean_length {
                break;
            }
            let axis = random_unit(rng);
            let turn: f32 = if self.max_angle > 0.0 {
                rng.random_range(-self.max_angle..=self.max_angle)
            } else {
                0.0
            };
            let turned = rotate(left, axis, turn);
            let length: f32 = rng.random_range(0.0..=2.0 * self.mean_length);
            let direction = turned * distance.recip();
            let next = at + turned * (length / distance);
            let index = push(builder, at, next, &mut parent)?;
            steps.push((index, direction));
            at = next;
        }
        if at != self.to {
            push(builder, at, self.to, &mut parent)?;
        }
        Ok(steps)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn joins_the_ends() {
        let p = SparkParams {
            start: Vec3::new(-1.0, 0.5, 0.0),
            end: Vec3::new(1.0, 0.5, 0.2),
            ..Default::default()
        };
        let bolt = spark(&p, 4).unwrap();
        let segments = bolt.main_channel();
        assert_eq!(segments.len(), bolt.segments.len());
        assert_eq!(segments[0].start, p.start);
        assert_eq!(segments.last().unwrap().end, p.end);
        for pair in segments.windows(2) {
            assert_eq!(pair[0].end, pair[1].start);
        }
    }

    #[test]
    fn budget_is_an_error() {
        let p = SparkParams {
            mean_length: 0.0001,
            budget: 100,
            ..Default::default()
        };
        assert_eq!(
            spark(&p, 1),
            Err(LightningError::BudgetExceeded { budget: 100 })
        );
    }
}
