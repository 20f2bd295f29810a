//! The bolt along a B-spline (seed 001, "Modeling Project", section 2.2.2).
//!
//! The spline is sampled at `resolution` steps. From the current point the bolt aims
//! at the next spline point, turns that aim by an angle drawn from a normal
//! distribution (mean 16 degrees) about an axis in the plane of the aim's Frenet
//! normal and binormal, and goes a length uniform in [0, 2 x mean segment length]. Its
//! progress is the segment projected on the current piece of the spline; the bolt ends
//! when that progress has covered the whole spline. Branches are free walks (the same
//! turning rule about their own direction) whose probability grows with height, from
//! `branch_probability x low_share` at the spline's lowest point to
//! `branch_probability` at its highest.

use std::collections::VecDeque;

use glam::Vec3;
use rand::{RngExt, SeedableRng};

use crate::bspline::BSpline;
use crate::error::{angle, budget, positive, probability};
use crate::geometry::{perpendicular, rotate, standard_normal};
use crate::segment::Builder;
use crate::{Bolt, DEFAULT_BUDGET, LightningError, Result, Rng, Segment};

#[derive(Clone, Debug, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
pub struct SplineParams {
    pub control: Vec<Vec3>,
    pub order: usize,
    /// Spline samples (the path the bolt aims along).
    pub resolution: usize,
    #[cfg_attr(feature = "serde", serde(rename = "mean_angle"))]
    pub mean_angle_deg: f32,
    /// Standard deviation of the turn (the report's "variance of 0.1 degrees" read as a
    /// variance in degrees squared: about 0.32 degrees).
    #[cfg_attr(feature = "serde", serde(rename = "angle_sd"))]
    pub angle_sd_deg: f32,
    pub mean_segment_length: f32,
    pub radius: f32,
    #[cfg_attr(feature = "serde", serde(rename = "branch_prob"))]
    pub branch_probability: f32,
    /// Share of the branch probability left at the spline's lowest point.
    pub low_share: f32,
    pub mean_branch_length: f32,
    pub max_depth: u32,
    pub branch_range: Option<(usize, usize)>,
    pub budget: usize,
}

impl Default for SplineParams {
    fn default() -> Self {
        Self {
            control: vec![
                Vec3::new(0.0, 3.0, 0.0),
                Vec3::new(0.8, 2.0, 0.3),
                Vec3::new(-0.5, 1.0, -0.2),
                Vec3::new(0.3, 0.0, 0.1),
            ],
            order: 3,
            resolution: 64,
            mean_angle_deg: 16.0,
            angle_sd_deg: 0.1f32.sqrt(),
            mean_segment_length: 0.05,
            radius: 0.02,
            branch_probability: 0.08,
            low_share: 0.25,
            mean_branch_length: 0.4,
            max_depth: 3,
            branch_range: None,
            budget: DEFAULT_BUDGET,
        }
    }
}

impl SplineParams {
    pub fn validate(&self) -> Result<BSpline> {
        let spline = BSpline::new(self.control.clone(), self.order)?;
        if self.resolution < 1 {
            return Err(LightningError::TooSmall {
                name: "resolution",
                min: 1,
                value: 0,
            });
        }
        angle("mean angle", self.mean_angle_deg)?;
        crate::error::finite("angle deviation", self.angle_sd_deg)?;
        if self.angle_sd_deg < 0.0 {
            return Err(LightningError::NotPositive {
                name: "angle deviation",
                value: self.angle_sd_deg,
            });
        }
        positive("mean segment length", self.mean_segment_length)?;
        positive("radius", self.radius)?;
        probability("branch probability", self.branch_probability)?;
        probability("low share", self.low_share)?;
        positive("mean branch length", self.mean_branch_length)?;
        budget(self.budget)?;
        crate::error::branch_range(self.branch_range)?;
        if self.resolution > self.budget {
            // Checked before the spline is sampled: the samples are allocated.
            return Err(LightningError::TooMany {
                name: "resolution (spline samples; at most the segment budget)",
                max: self.budget,
                value: self.resolution,
            });
        }
        let path = spline.sample(self.resolution);
        if path.windows(2).all(|w| w[0] == w[1]) {
            return Err(LightningError::SameEnds);
        }
        Ok(spline)
    }
}

pub fn spline(params: &SplineParams, seed: u64) -> Result<Bolt> {
    let spline = params.validate()?;
    let path: Vec<Vec3> = {
        let mut p = spline.sample(params.resolution);
        p.dedup();
        p
    };
    crate::with_branch_range(params.branch_range, seed, |s| generate(params, &path, s))
}

/// The aim turned by a normal angle about a random axis perpendicular to it (in the
/// plane of its Frenet normal `normal` and binormal).
fn turn(rng: &mut Rng, aim: Vec3, normal: Vec3, params: &SplineParams) -> (Vec3, f32) {
    let binormal = aim.cross(normal).normalize();
    let phi: f32 = rng.random_range(0.0..std::f32::consts::TAU);
    let axis = normal * libm::cosf(phi) + binormal * libm::sinf(phi);
    let degrees =
        (params.mean_angle_deg + params.angle_sd_deg * standard_normal(rng)).clamp(0.0, 180.0);
    (
        rotate(aim, axis.normalize(), degrees.to_radians()).normalize(),
        degrees,
    )
}

/// The Frenet normal of the path at piece `i`: towards where the path bends, or any
/// perpendicular on a straight stretch.
fn frenet_normal(path: &[Vec3], i: usize, aim: Vec3) -> Vec3 {
    let bend = match (path.get(i), path.get(i + 1), path.get(i + 2)) {
        (Some(a), Some(b), Some(c)) => {
            (*c - *b).normalize_or_zero() - (*b - *a).normalize_or_zero()
        }
        _ => Vec3::ZERO,
    };
    let normal = bend - aim * aim.dot(bend);
    if normal.length() > 1e-4 {
        normal.normalize()
    } else {
        perpendicular(aim)
    }
}

/// How far along the sampled spline the bolt has come: the piece it is on and the
/// distance covered of that piece, by projecting each segment on the piece.
#[derive(Default)]
struct Progress {
    piece: usize,
    along: f32,
}

impl Progress {
    /// The piece being followed, `None` once the whole spline is covered.
    fn piece(&self, path: &[Vec3]) -> Option<usize> {
        (self.piece + 1 < path.len()).then_some(self.piece)
    }

    /// The direction from `at` to the end of the current piece.
    fn aim(&self, path: &[Vec3], at: Vec3) -> Vec3 {
        let (a, b) = (path[self.piece], path[self.piece + 1]);
        (b - at).normalize_or(b - a).normalize()
    }

    fn advance(&mut self, path: &[Vec3], from: Vec3, to: Vec3) {
        let piece = path[self.piece + 1] - path[self.piece];
        self.along += (to - from).dot(piece.normalize());
        while self.piece + 1 < path.len()
            && self.along >= (path[self.piece + 1] - path[self.piece]).length()
        {
            self.along -= (path[self.piece + 1] - path[self.piece]).length();
            self.piece += 1;
        }
    }
}

fn generate(params: &SplineParams, path: &[Vec3], seed: u64) -> Result<Bolt> {
    let mut rng = Rng::seed_from_u64(seed);
    let mut builder = Builder::new(params.budget);
    let (low, high) = path.iter().fold((f32::MAX, f32::MIN), |(lo, hi), p| {
        (lo.min(p.y), hi.max(p.y))
    });
    let height_share = |y: f32| {
        if high > low {
            ((y - low) / (high - low)).clamp(0.0, 1.0)
        } else {
            1.0
        }
    };
    let branch_chance = |y: f32| {
        params.branch_probability * (params.low_share + (1.0 - params.low_share) * height_share(y))
    };

    let mut branches: VecDeque<(Vec3, Vec3, f32, u32, usize)> = VecDeque::new();
    let mut at = path[0];
    let mut progress = Progress::default();
    while let Some(piece) = progress.piece(path) {
        let aim = progress.aim(path, at);
        let (direction, _) = turn(&mut rng, aim, frenet_normal(path, piece, aim), params);
        let length: f32 = rng.random_range(0.0..=2.0 * params.mean_segment_length);
        let next = at + direction * length;
        let index = builder.push(Segment {
            start: at,
            end: next,
            depth: 0,
            radius: params.radius,
            parent: None,
        })?;
        if params.max_depth > 0 && rng.random::<f32>() < branch_chance(next.y) {
            let distance: f32 = rng.random_range(0.0..=2.0 * params.mean_branch_length);
            let (branch_direction, _) = turn(&mut rng, direction, perpendicular(direction), params);
            branches.push_back((next, branch_direction, distance, 1, index));
        }
        progress.advance(path, at, next);
        at = next;
    }

    while let Some((start, direction, distance, depth, parent)) = branches.pop_front() {
        let mut at = start;
        let mut heading = direction;
        let mut parent = Some(parent);
        let radius = params.radius * 0.6f32.powi(depth as i32);
        while (at - start).length() < distance {
            let (next_heading, _) = turn(&mut rng, heading, perpendicular(heading), params);
            // A branch keeps its general direction: each turn is from the branch's own.
            heading = (next_heading + direction).normalize_or(direction);
            let length: f32 = rng.random_range(0.0..=2.0 * params.mean_segment_length);
            let next = at + heading * length;
            let index = builder.push(Segment {
                start: at,
                end: next,
                depth,
                radius,
                parent: parent.take(),
            })?;
            if depth < params.max_depth
                && rng.random::<f32>() < branch_chance(next.y) * 0.5f32.powi(depth as i32)
            {
                let d: f32 = rng.random_range(0.0..=params.mean_branch_length);
                let (b, _) = turn(&mut rng, heading, perpendicular(heading), params);
                branches.push_back((next, b, d, depth + 1, index));
            }
            at = next;
        }
    }
    Ok(builder.finish())
}

/// The turning angles (degrees) of the main channel's segments from their aims, for
/// statistics: generated exactly as `spline` does, with the same seed.
pub fn main_channel_turns(params: &SplineParams, seed: u64) -> Result<Vec<f32>> {
    let spline = params.validate()?;
    let mut path = spline.sample(params.resolution);
    path.dedup();
    let bolt = generate(params, &path, seed)?;
    // Replay the walk's progress to recover each segment's aim.
    let mut turns = Vec::new();
    let mut progress = Progress::default();
    for s in bolt.main_channel() {
        if progress.piece(&path).is_none() {
            break;
        }
        if s.length() > 0.0 {
            let aim = progress.aim(&path, s.start);
            turns.push(crate::geometry::angle_between(aim, s.end - s.start).to_degrees());
        }
        progress.advance(&path, s.start, s.end);
    }
    Ok(turns)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn follows_the_spline_from_its_start() {
        let params = SplineParams::default();
        let bolt = spline(&params, 3).unwrap();
        let main = bolt.main_channel();
        assert_eq!(main[0].start, params.control[0]);
        let end = main.last().unwrap().end;
        assert!(
            (end - *params.control.last().unwrap()).length() < 1.0,
            "ends near the spline's end: {end}"
        );
    }

    /// The main channel's distance from the sampled spline: the mean over its
    /// segment ends of the distance to the nearest sample.
    fn mean_distance(bolt: &Bolt, path: &[Vec3]) -> f32 {
        let main = bolt.main_channel();
        let near = |p: Vec3| path.iter().map(|q| q.distance(p)).fold(f32::MAX, f32::min);
        main.iter().map(|s| near(s.end)).sum::<f32>() / main.len() as f32
    }

    #[test]
    fn the_bolt_follows_a_3d_spline_and_is_not_flat() {
        // Not coplanar: the last two points leave the plane of the first three.
        let params = SplineParams {
            control: vec![
                Vec3::new(0.0, 4.0, 0.0),
                Vec3::new(1.5, 3.0, 0.0),
                Vec3::new(1.5, 1.5, 2.0),
                Vec3::new(0.0, 0.0, 2.5),
            ],
            mean_segment_length: 0.06,
            ..SplineParams::default()
        };
        let spline_path = params.validate().unwrap().sample(512);
        let length: f32 = spline_path.windows(2).map(|w| w[0].distance(w[1])).sum();
        for seed in 0..10 {
            let bolt = spline(&params, seed).unwrap();
            let mean = mean_distance(&bolt, &spline_path);
            assert!(
                mean < 0.05 * length,
                "seed {seed}: mean distance {mean} of {length}"
            );
            let end = bolt.main_channel().last().unwrap().end;
            assert!(
                end.distance(params.control[3]) < 0.1 * length,
                "ends near the end: {end}"
            );
            // The plane of the first three control points: the bolt leaves it by
            // about as far as the spline does.
            let c = &params.control;
            let normal = (c[1] - c[0]).cross(c[2] - c[0]).normalize();
            let off = bolt
                .main_channel()
                .iter()
                .map(|s| (s.end - c[0]).dot(normal).abs())
                .fold(0.0f32, f32::max);
            assert!(
                off > 1.0,
                "seed {seed}: the bolt stays within {off} of one plane"
            );
        }
    }

    #[test]
    fn more_branches_high_than_low() {
        let params = SplineParams {
            branch_probability: 0.3,
            low_share: 0.0,
            max_depth: 1,
            ..Default::default()
        };
        let (mut high, mut low) = (0, 0);
        for seed in 0..40 {
            let bolt = spline(&params, seed).unwrap();
            for s in bolt.segments.iter().filter(|s| s.parent.is_some()) {
                if s.start.y > 1.5 { high += 1 } else { low += 1 }
            }
        }
        assert!(high > low, "{high} high, {low} low");
    }
}
