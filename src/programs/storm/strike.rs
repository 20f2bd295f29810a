//! Strikes placed among the clouds, with no GPU: a spline proposed from a point
//! inside a cloud (in its lower part, where the field is above the threshold) to the
//! ground below it, or to another cloud's surface (found by its field) for
//! cloud-to-cloud lightning. The proposal is a few control points from start to end
//! with a seeded lateral wander; it is then edited like any other spline.
//!
//! Or the strike is grown by the dielectric breakdown model (`lightning::dbm`) from
//! the same start to the same target, around the other clouds as obstacles: a bolt,
//! not a spline, kept as it grew.

use clouds::Cloud;
use glam::Vec3;
use lightning::dbm::{self, DbmParams, Shape};
use lightning::document::BoltDocument;
use lightning::{SplineDocument, SplineModel};

use crate::logic::random::SplitMix64;

/// The ground plane's height: strikes to the ground end on it.
pub const GROUND_Y: f32 = -5.0;
/// The control points of a proposed strike, ends included.
const POINTS: usize = 5;
/// The order and resolution of a proposed strike.
const ORDER: usize = 4;
const RESOLUTION: usize = 64;
/// The lateral wander of the middle control points, as a share of the strike's length.
const WANDER: f32 = 0.12;
/// How far below a ball's centre, in radii, a strike may start.
const START_DEPTHS: [f32; 3] = [0.6, 0.3, 0.0];

/// What a strike ends on.
#[derive(Clone, Copy, Debug)]
pub enum Target<'a> {
    Ground,
    Cloud(&'a Cloud),
}

/// How a strike is made.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, clap::ValueEnum)]
pub enum StrikeModel {
    /// A spline from start to end, edited as any other
    #[default]
    Spline,
    /// Grown by the dielectric breakdown model around the other clouds
    Dbm,
}

/// The DBM strike's grid (cells along the box's longest side) and growth exponent:
/// about a tenth of a second a strike on one core (docs/DBM.md).
pub const DBM_GRID: u32 = 64;
pub const DBM_ETA: f32 = 3.0;
/// A DBM strike's main channel radius, as the splines' bolts have by default.
const DBM_RADIUS: f32 = 0.05;

/// A cloud's inside as the DBM's metaball field (the modified Wyvill profile): each
/// ball keeps its support radius, and the threshold is where a lone ball's surface
/// falls at its radius, scaled as the cloud's threshold is from its function's
/// default. Merged balls' surfaces differ from the cloud's own function a little.
pub fn dbm_field(cloud: &Cloud) -> dbm::Field {
    let function = cloud.function;
    let a = 1.0 / function.support(1.0);
    let lone = (1.0 - a * a).powi(3);
    dbm::Field {
        balls: cloud
            .balls
            .iter()
            .map(|b| (b.center, function.support(b.radius)))
            .collect(),
        threshold: lone * cloud.threshold() / function.default_threshold(),
    }
}

/// A strike grown by DBM from inside `from` to `target`, around `obstacles` (the
/// other clouds), seeded by `seed`: the bolt's document, model "dbm" with its
/// parameters.
pub fn grow(
    from: &Cloud,
    target: Target<'_>,
    obstacles: &[&Cloud],
    seed: u64,
) -> anyhow::Result<BoltDocument> {
    let mut rng = SplitMix64::new(seed ^ 0x5791_7E5E_ED00_0001);
    let start = start_inside(from, &mut rng)?;
    let target = match target {
        Target::Ground => {
            if start.y - GROUND_Y < 0.5 {
                anyhow::bail!(
                    "the cloud's inside is not above the ground (y = {GROUND_Y}): nothing to \
                     strike down to"
                );
            }
            Shape::Ground { y: GROUND_Y }
        }
        Target::Cloud(cloud) => {
            surface_towards(cloud, start)?;
            Shape::Field(dbm_field(cloud))
        }
    };
    let params = DbmParams {
        start: dbm::Start::Point(start),
        target,
        obstacles: obstacles
            .iter()
            .map(|c| Shape::Field(dbm_field(c)))
            .collect(),
        grid: DBM_GRID,
        eta: DBM_ETA,
        radius: DBM_RADIUS,
        ..DbmParams::default()
    };
    let grown = dbm::dbm(&params, seed)?;
    let params = serde_json::value::to_raw_value(&params)?;
    Ok(BoltDocument::new(
        &grown.bolt,
        Some(("dbm", params)),
        Some(seed),
    ))
}

/// A strike's spline from inside `from` to `target`, seeded by `seed`.
pub fn propose(from: &Cloud, target: Target<'_>, seed: u64) -> anyhow::Result<SplineDocument> {
    let mut rng = SplitMix64::new(seed ^ 0x5791_7E5E_ED00_0001);
    let start = start_inside(from, &mut rng)?;
    let end = match target {
        Target::Ground => {
            let drop = start.y - GROUND_Y;
            if drop < 0.5 {
                anyhow::bail!(
                    "the cloud's inside is not above the ground (y = {GROUND_Y}): nothing to \
                     strike down to"
                );
            }
            let (dx, dz) = (signed(&mut rng), signed(&mut rng));
            Vec3::new(
                start.x + dx * 0.3 * drop,
                GROUND_Y,
                start.z + dz * 0.3 * drop,
            )
        }
        Target::Cloud(cloud) => surface_towards(cloud, start)?,
    };
    let length = (end - start).length();
    let along = (end - start).normalize();
    let side = lightning::geometry::perpendicular(along);
    let other = along.cross(side);
    let control = (0..POINTS)
        .map(|k| {
            let t = k as f32 / (POINTS - 1) as f32;
            let swing = WANDER * length * (t * std::f32::consts::PI).sin();
            let (a, b) = (signed(&mut rng), signed(&mut rng));
            start.lerp(end, t) + (side * a + other * b) * swing
        })
        .collect();
    Ok(SplineDocument {
        order: ORDER,
        resolution: RESOLUTION,
        control,
        seed,
        params: SplineModel::default(),
        colors: None,
    })
}

/// A number in [-1, 1).
fn signed(rng: &mut SplitMix64) -> f32 {
    ((rng.next_u64() >> 40) as f32 / (1u64 << 24) as f32) * 2.0 - 1.0
}

/// A point inside `cloud`, low in it: below one of its lowest balls' centres, where
/// the field is above the threshold.
fn start_inside(cloud: &Cloud, rng: &mut SplitMix64) -> anyhow::Result<Vec3> {
    let threshold = cloud.threshold();
    let mut inside: Vec<Vec3> = cloud
        .balls
        .iter()
        .filter_map(|b| {
            START_DEPTHS
                .iter()
                .map(|d| b.center - Vec3::Y * (d * b.radius))
                .find(|&p| cloud.field(p) > threshold)
        })
        .collect();
    if inside.is_empty() {
        anyhow::bail!(
            "the cloud has no inside: its field is below the threshold {threshold} at its \
             balls (lower the threshold, or add larger balls)"
        );
    }
    inside.sort_by(|a, b| a.y.total_cmp(&b.y));
    let lowest = inside.len().div_ceil(4);
    Ok(inside[(rng.next_u64() % lowest as u64) as usize])
}

/// The point where the line from `from` to the nearest of `cloud`'s balls first
/// enters it (its field reaches the threshold), found by marching and bisection.
fn surface_towards(cloud: &Cloud, from: Vec3) -> anyhow::Result<Vec3> {
    const STEPS: usize = 256;
    let threshold = cloud.threshold();
    if cloud.field(from) >= threshold {
        anyhow::bail!("the strike starts inside the target cloud too: the clouds overlap there");
    }
    let nearest = cloud
        .balls
        .iter()
        .min_by(|a, b| {
            a.center
                .distance_squared(from)
                .total_cmp(&b.center.distance_squared(from))
        })
        .ok_or_else(|| anyhow::anyhow!("the target cloud has no balls"))?;
    let at = |t: f32| from.lerp(nearest.center, t);
    let hit = (1..=STEPS)
        .map(|k| k as f32 / STEPS as f32)
        .find(|&t| cloud.field(at(t)) >= threshold)
        .ok_or_else(|| {
            anyhow::anyhow!(
                "the target cloud has no inside: its field is below the threshold {threshold} \
                 at its balls"
            )
        })?;
    let (mut lo, mut hi) = (hit - 1.0 / STEPS as f32, hit);
    for _ in 0..32 {
        let mid = 0.5 * (lo + hi);
        if cloud.field(at(mid)) >= threshold {
            hi = mid;
        } else {
            lo = mid;
        }
    }
    Ok(at(hi))
}

#[cfg(test)]
mod tests {
    use super::*;
    use clouds::{FieldFunction, Metaball};

    fn cloud_at(x: f32) -> Cloud {
        let mut c = Cloud::new(FieldFunction::Wyvill);
        for (dx, y, r) in [(-0.8, 0.0, 1.0), (0.7, 0.2, 1.1), (0.0, 0.9, 0.8)] {
            c.balls.push(Metaball {
                center: Vec3::new(x + dx, y, 0.0),
                radius: r,
            });
        }
        c
    }

    #[test]
    fn a_ground_strike_starts_low_inside_its_cloud_and_ends_on_the_ground() {
        let cloud = cloud_at(0.0);
        for seed in 0..20 {
            let d = propose(&cloud, Target::Ground, seed).unwrap();
            let (start, end) = (d.control[0], *d.control.last().unwrap());
            assert!(
                cloud.field(start) > cloud.threshold(),
                "seed {seed}: {start}"
            );
            assert!(start.y < 0.2, "in the lower part: {start}");
            assert_eq!(end.y, GROUND_Y);
            assert!(d.bolt().is_ok());
        }
        let again = propose(&cloud, Target::Ground, 3).unwrap();
        assert_eq!(again, propose(&cloud, Target::Ground, 3).unwrap(), "seeded");
        assert_ne!(again, propose(&cloud, Target::Ground, 4).unwrap());
    }

    #[test]
    fn a_cloud_to_cloud_strike_ends_on_the_target_surface() {
        let (from, to) = (cloud_at(0.0), cloud_at(8.0));
        let d = propose(&from, Target::Cloud(&to), 1).unwrap();
        let end = *d.control.last().unwrap();
        assert!(from.field(d.control[0]) > from.threshold());
        assert!(
            (to.field(end) - to.threshold()).abs() < 1e-3,
            "on the surface: {}",
            to.field(end)
        );
        assert!(
            end.x > 5.0 && end.x < 8.0,
            "the near side of the target: {end}"
        );
    }

    #[test]
    fn a_dbm_strike_grows_from_inside_to_the_ground_around_another_cloud() {
        let from = cloud_at(0.0);
        let field = dbm_field(&from);
        for b in &from.balls {
            // A lone ball's surface stays where it was.
            let mut lone = from.clone();
            lone.balls = vec![*b];
            let f = dbm_field(&lone);
            let at = b.center + Vec3::X * b.radius;
            assert!((f.value(at) - f.threshold).abs() < 1e-4);
        }
        assert!(field.value(from.balls[0].center) > field.threshold);
        let mut below = cloud_at(0.0);
        for b in &mut below.balls {
            b.center += Vec3::new(0.0, -2.6, 0.0);
            b.radius *= 0.5;
        }
        let document = grow(&from, Target::Ground, &[&below], 2).unwrap();
        let bolt = document.bolt();
        assert_eq!(document.model.as_deref(), Some("dbm"));
        let main = bolt.main_channel();
        assert!(
            from.field(main[0].start) > from.threshold(),
            "starts inside"
        );
        assert!(
            (main.last().unwrap().end.y - GROUND_Y).abs() < 1e-3,
            "ends on the ground"
        );
        let obstacle = dbm_field(&below);
        assert!(
            bolt.segments
                .iter()
                .all(|s| obstacle.value(s.end) < obstacle.threshold),
            "no segment enters the cloud in the way"
        );
        let again = grow(&from, Target::Ground, &[&below], 2).unwrap();
        assert_eq!(again.bolt(), bolt, "seeded");
    }

    #[test]
    fn clouds_with_no_inside_or_overlapping_are_refused() {
        let mut thin = cloud_at(0.0);
        thin.threshold = Some(50.0);
        assert!(
            propose(&thin, Target::Ground, 0)
                .unwrap_err()
                .to_string()
                .contains("has no inside")
        );
        let (from, to) = (cloud_at(0.0), cloud_at(0.3));
        assert!(
            propose(&from, Target::Cloud(&to), 0)
                .unwrap_err()
                .to_string()
                .contains("overlap")
        );
        let mut thin_far = cloud_at(8.0);
        thin_far.threshold = Some(50.0);
        assert!(
            propose(&from, Target::Cloud(&thin_far), 0)
                .unwrap_err()
                .to_string()
                .contains("target cloud has no inside")
        );
        let mut low = cloud_at(0.0);
        for b in &mut low.balls {
            b.center.y = GROUND_Y - 2.0;
        }
        assert!(propose(&low, Target::Ground, 0).is_err());
    }
}
