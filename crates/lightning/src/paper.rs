//! Atkinson and Chamberlain's branch model ("Visual Simulation and Rendering of
//! Lightning", sections 3.2 to 3.4).
//!
//! A branch starts at a point with a direction, a distance, a radius and the
//! properties of Table 1. Each segment turns the *branch's* direction by an angle
//! uniform in [-max segment angle, max segment angle] about the rotation normal and
//! goes a length uniform in [0, 2 x mean segment length]; the branch ends once it is
//! `distance` from its start. The radius shrinks along the branch. After each segment,
//! with the branch probability (and only while that probability is above the minimum),
//! a child branch leaves the segment's end: its direction is the parent's turned by up
//! to the max branch angle, its distance uniform in [0, 2 x mean branch length], and its
//! properties are the parent's times Table 1's multipliers.
//!
//! The downward leader (the main branch) aims at the target (an explicit point, or the
//! closest point of the nearest sphere), uses a smaller segment angle, and ends with a
//! segment that joins the target. Where the paper's scenes only knew spheres and could
//! run away, this takes any point, and the segment budget bounds every bolt.

use std::collections::VecDeque;

use glam::Vec3;
use rand::{RngExt, SeedableRng};

use crate::error::{angle, budget, finite, point, positive, probability};
use crate::geometry::rotate;
use crate::segment::Builder;
use crate::{Bolt, DEFAULT_BUDGET, LightningError, Result, Rng, Segment};

/// A sphere a bolt may strike.
#[derive(Clone, Copy, Debug, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
pub struct Sphere {
    pub centre: Vec3,
    pub radius: f32,
}

/// Where the downward leader goes.
#[derive(Clone, Debug, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
#[cfg_attr(feature = "serde", serde(rename_all = "snake_case"))]
pub enum Target {
    Point(Vec3),
    /// The closest point on the nearest of these spheres.
    NearestSphere(Vec<Sphere>),
}

impl Target {
    /// The point struck from `start`.
    pub fn resolve(&self, start: Vec3) -> Result<Vec3> {
        match self {
            Target::Point(p) => point("end", *p),
            Target::NearestSphere(spheres) => {
                let mut best: Option<(f32, Vec3)> = None;
                for s in spheres {
                    point("sphere centre", s.centre)?;
                    positive("sphere radius", s.radius)?;
                    let to_centre = s.centre - start;
                    let distance = to_centre.length() - s.radius;
                    let closest = s.centre - to_centre.normalize_or_zero() * s.radius;
                    if best.is_none_or(|(d, _)| distance < d) {
                        best = Some((distance, closest));
                    }
                }
                best.map(|(_, p)| p).ok_or(LightningError::NoTarget)
            }
        }
    }
}

/// The properties of one branch (Table 1's first column for the leader).
#[derive(Clone, Copy, Debug, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
pub struct BranchProperties {
    pub radius: f32,
    #[cfg_attr(feature = "serde", serde(rename = "branch_prob"))]
    pub branch_probability: f32,
    pub mean_branch_length: f32,
    #[cfg_attr(feature = "serde", serde(rename = "max_segment_angle"))]
    pub max_segment_angle_deg: f32,
    pub mean_segment_length: f32,
    #[cfg_attr(feature = "serde", serde(rename = "max_branch_angle"))]
    pub max_branch_angle_deg: f32,
}

impl BranchProperties {
    /// Table 1's starting values.
    pub const TABLE_1: Self = Self {
        radius: 0.05,
        branch_probability: 0.2,
        mean_branch_length: 0.8,
        max_segment_angle_deg: 30.0,
        mean_segment_length: 0.08,
        max_branch_angle_deg: 50.0,
    };

    /// Table 1's branch multipliers.
    pub const TABLE_1_MULTIPLIERS: Self = Self {
        radius: 0.5,
        branch_probability: 0.8,
        mean_branch_length: 0.5,
        max_segment_angle_deg: 1.3,
        mean_segment_length: 1.0,
        max_branch_angle_deg: 1.0,
    };

    fn times(&self, m: &Self) -> Self {
        Self {
            radius: self.radius * m.radius,
            branch_probability: self.branch_probability * m.branch_probability,
            mean_branch_length: self.mean_branch_length * m.mean_branch_length,
            max_segment_angle_deg: (self.max_segment_angle_deg * m.max_segment_angle_deg)
                .min(180.0),
            mean_segment_length: self.mean_segment_length * m.mean_segment_length,
            max_branch_angle_deg: (self.max_branch_angle_deg * m.max_branch_angle_deg).min(180.0),
        }
    }

    fn validate(&self) -> Result<()> {
        positive("radius", self.radius)?;
        probability("branch probability", self.branch_probability)?;
        positive("mean branch length", self.mean_branch_length)?;
        angle("max segment angle", self.max_segment_angle_deg)?;
        positive("mean segment length", self.mean_segment_length)?;
        angle("max branch angle", self.max_branch_angle_deg)?;
        Ok(())
    }
}

#[derive(Clone, Debug, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
pub struct PaperParams {
    pub start: Vec3,
    pub target: Target,
    pub leader: BranchProperties,
    pub multipliers: BranchProperties,
    /// The leader's max segment angle is its property times this (section 3.4).
    pub leader_angle_factor: f32,
    /// Branching stops once a branch's probability falls to this (section 3.3).
    #[cfg_attr(feature = "serde", serde(rename = "min_branch_prob"))]
    pub min_branch_probability: f32,
    /// Along a branch the radius shrinks linearly to this share of its start.
    pub end_radius_share: f32,
    /// Segments turn about this axis (Table 1: +z, so branches lie in the xy plane).
    pub rotation_normal: Vec3,
    /// The 3-D variant: each turn is about a random axis perpendicular to the branch's
    /// direction instead of `rotation_normal`, so the bolt is not flat.
    #[cfg_attr(feature = "serde", serde(default))]
    pub three_d: bool,
    pub branch_range: Option<(usize, usize)>,
    pub budget: usize,
}

impl Default for PaperParams {
    fn default() -> Self {
        Self {
            start: Vec3::new(0.0, 2.0, 0.0),
            target: Target::Point(Vec3::new(0.0, -2.0, 0.0)),
            leader: BranchProperties::TABLE_1,
            multipliers: BranchProperties::TABLE_1_MULTIPLIERS,
            leader_angle_factor: 0.5,
            min_branch_probability: 0.05,
            end_radius_share: 0.5,
            rotation_normal: Vec3::Z,
            three_d: false,
            branch_range: None,
            budget: DEFAULT_BUDGET,
        }
    }
}

impl PaperParams {
    pub fn validate(&self) -> Result<()> {
        point("start", self.start)?;
        self.leader.validate()?;
        for m in [
            self.multipliers.radius,
            self.multipliers.branch_probability,
            self.multipliers.mean_branch_length,
            self.multipliers.max_segment_angle_deg,
            self.multipliers.mean_segment_length,
            self.multipliers.max_branch_angle_deg,
        ] {
            positive("branch multiplier", m)?;
        }
        probability(
            "branch probability multiplier",
            self.multipliers.branch_probability,
        )?;
        probability("leader angle factor", self.leader_angle_factor)?;
        probability("minimum branch probability", self.min_branch_probability)?;
        probability("end radius share", self.end_radius_share)?;
        finite("rotation normal", self.rotation_normal.length())?;
        if self.rotation_normal.length() < 1e-6 {
            return Err(LightningError::NotPositive {
                name: "rotation normal length",
                value: 0.0,
            });
        }
        let end = self.target.resolve(self.start)?;
        if end == self.start {
            return Err(LightningError::SameEnds);
        }
        budget(self.budget)?;
        crate::error::branch_range(self.branch_range)?;
        Ok(())
    }
}

pub fn paper(params: &PaperParams, seed: u64) -> Result<Bolt> {
    params.validate()?;
    crate::with_branch_range(params.branch_range, seed, |s| generate(params, s))
}

struct Branch {
    start: Vec3,
    direction: Vec3,
    distance: f32,
    properties: BranchProperties,
    max_segment_angle: f32,
    depth: u32,
    parent: Option<usize>,
    join: Option<Vec3>,
}

fn generate(params: &PaperParams, seed: u64) -> Result<Bolt> {
    let mut rng = Rng::seed_from_u64(seed);
    let mut builder = Builder::new(params.budget);
    let fixed_normal = params.rotation_normal.normalize();
    // The axis of a turn of `direction`: the fixed normal, or in 3-D a random one
    // perpendicular to the direction.
    let axis = |rng: &mut Rng, direction: Vec3| {
        if params.three_d {
            let phi: f32 = rng.random_range(0.0..std::f32::consts::TAU);
            rotate(crate::geometry::perpendicular(direction), direction, phi)
        } else {
            fixed_normal
        }
    };
    let end = params.target.resolve(params.start)?;
    let leader = params.leader;
    let mut queue = VecDeque::from([Branch {
        start: params.start,
        direction: (end - params.start).normalize(),
        distance: (end - params.start).length(),
        properties: leader,
        max_segment_angle: (leader.max_segment_angle_deg * params.leader_angle_factor).to_radians(),
        depth: 0,
        parent: None,
        join: Some(end),
    }]);
    while let Some(branch) = queue.pop_front() {
        let p = branch.properties;
        let expected_segments = (branch.distance / p.mean_segment_length).max(1.0);
        let radius_delta = p.radius * (1.0 - params.end_radius_share) / expected_segments;
        let mut radius = p.radius;
        let (mut last, mut next) = (branch.start, branch.start);
        let mut parent = branch.parent;
        while (next - branch.start).length() < branch.distance {
            let turn = uniform_symmetric(&mut rng, branch.max_segment_angle);
            let length: f32 = rng.random_range(0.0..=2.0 * p.mean_segment_length);
            let normal = axis(&mut rng, branch.direction);
            next = last + rotate(branch.direction, normal, turn).normalize() * length;
            let index = builder.push(Segment {
                start: last,
                end: next,
                depth: branch.depth,
                radius,
                parent: parent.take(),
            })?;
            let child_probability = p.branch_probability;
            if child_probability > params.min_branch_probability
                && rng.random::<f32>() < child_probability
            {
                // The child starts thinner than the segment it grows from.
                let child = BranchProperties {
                    radius: radius * params.multipliers.radius,
                    ..p.times(&params.multipliers)
                };
                let turn = uniform_symmetric(&mut rng, p.max_branch_angle_deg.to_radians());
                let distance: f32 = rng.random_range(0.0..=2.0 * p.mean_branch_length);
                let normal = axis(&mut rng, branch.direction);
                if distance > 0.0 {
                    queue.push_back(Branch {
                        start: next,
                        direction: rotate(branch.direction, normal, turn).normalize(),
                        distance,
                        properties: child,
                        max_segment_angle: child.max_segment_angle_deg.to_radians(),
                        depth: branch.depth + 1,
                        parent: Some(index),
                        join: None,
                    });
                }
            }
            last = next;
            radius = (radius - radius_delta).max(p.radius * params.end_radius_share);
        }
        if let Some(target) = branch.join
            && last != target
        {
            builder.push(Segment {
                start: last,
                end: target,
                depth: branch.depth,
                radius,
                parent: parent.take(),
            })?;
        }
    }
    Ok(builder.finish())
}

fn uniform_symmetric(rng: &mut Rng, max: f32) -> f32 {
    if max > 0.0 {
        rng.random_range(-max..=max)
    } else {
        0.0
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_3d_variant_leaves_the_plane_and_still_strikes() {
        let flat = paper(&PaperParams::default(), 3).unwrap();
        assert!(
            flat.segments
                .iter()
                .all(|s| s.start.z == 0.0 && s.end.z == 0.0)
        );
        let params = PaperParams {
            three_d: true,
            ..PaperParams::default()
        };
        let bolt = paper(&params, 3).unwrap();
        let depth = bolt
            .segments
            .iter()
            .map(|s| s.end.z.abs())
            .fold(0.0, f32::max);
        assert!(depth > 0.05, "the bolt leaves the xy plane: {depth}");
        let end = bolt.main_channel().last().unwrap().end;
        assert!(
            (end - Vec3::new(0.0, -2.0, 0.0)).length() < 1e-5,
            "and reaches the target"
        );
    }

    #[test]
    fn strikes_the_nearest_sphere_at_its_closest_point() {
        let target = Target::NearestSphere(vec![
            Sphere {
                centre: Vec3::new(5.0, -5.0, 0.0),
                radius: 1.0,
            },
            Sphere {
                centre: Vec3::new(0.0, -3.0, 0.0),
                radius: 0.5,
            },
        ]);
        let hit = target.resolve(Vec3::new(0.0, 2.0, 0.0)).unwrap();
        assert!(hit.abs_diff_eq(Vec3::new(0.0, -2.5, 0.0), 1e-6));
        let params = PaperParams {
            target,
            ..Default::default()
        };
        let bolt = paper(&params, 2).unwrap();
        assert!(
            bolt.main_channel()
                .last()
                .unwrap()
                .end
                .abs_diff_eq(hit, 1e-6)
        );
    }

    #[test]
    fn radius_shrinks_along_and_by_branch() {
        let bolt = paper(&PaperParams::default(), 5).unwrap();
        let main = bolt.main_channel();
        assert!(main.first().unwrap().radius > main.last().unwrap().radius);
        for s in &bolt.segments {
            if let Some(parent) = s.parent {
                assert!(s.radius < bolt.segments[parent].radius);
                assert_eq!(s.start, bolt.segments[parent].end);
            }
        }
    }

    #[test]
    fn table_1_lies_in_the_xy_plane() {
        let bolt = paper(&PaperParams::default(), 8).unwrap();
        assert!(
            bolt.segments
                .iter()
                .all(|s| s.start.z.abs() < 1e-5 && s.end.z.abs() < 1e-5)
        );
    }

    #[test]
    fn the_minimum_probability_stops_branching() {
        let params = PaperParams {
            min_branch_probability: 0.25,
            ..Default::default()
        };
        assert_eq!(paper(&params, 1).unwrap().branch_count(), 0);
    }
}
