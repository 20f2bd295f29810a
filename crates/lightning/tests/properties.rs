//! Properties over random valid parameters and seeds.

use glam::Vec3;
use lightning::geometry::angle_between;
use lightning::{BranchingParams, LightningError, SparkParams, branching, spark};
use proptest::prelude::*;

fn point() -> impl Strategy<Value = Vec3> {
    (-3.0f32..3.0, -3.0f32..3.0, -3.0f32..3.0).prop_map(|(x, y, z)| Vec3::new(x, y, z))
}

fn spark_params() -> impl Strategy<Value = SparkParams> {
    (point(), point(), 0.0f32..=90.0, 0.02f32..0.4).prop_filter_map(
        "distinct ends",
        |(start, end, max_angle_deg, mean_length)| {
            ((start - end).length() > 0.05).then_some(SparkParams {
                start,
                end,
                max_angle_deg,
                mean_length,
                budget: 200_000,
                ..SparkParams::default()
            })
        },
    )
}

fn branching_params() -> impl Strategy<Value = BranchingParams> {
    (spark_params(), 0.0f32..=0.5, 0.0f32..=90.0, 0.05f32..1.0).prop_map(
        |(spark, p, angle, length)| BranchingParams {
            spark,
            branch_probability: p,
            max_branch_angle_deg: angle,
            mean_branch_length: length,
            ..BranchingParams::default()
        },
    )
}

/// The generator may refuse with a budget error (a legal outcome: it terminated).
fn generated<T>(result: Result<T, LightningError>) -> Option<T> {
    match result {
        Ok(v) => Some(v),
        Err(LightningError::BudgetExceeded { .. }) => None,
        Err(e) => panic!("valid parameters refused: {e}"),
    }
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(64))]

    #[test]
    fn the_main_channel_joins_the_ends(params in spark_params(), seed in any::<u64>()) {
        if let Some(bolt) = generated(spark(&params, seed)) {
            let main = bolt.main_channel();
            prop_assert_eq!(main[0].start, params.start);
            prop_assert_eq!(main.last().unwrap().end, params.end);
            for pair in main.windows(2) {
                prop_assert_eq!(pair[0].end, pair[1].start);
            }
        }
    }

    #[test]
    fn each_step_turns_at_most_the_max_angle_and_is_at_most_twice_the_mean(params in spark_params(), seed in any::<u64>()) {
        if let Some(bolt) = generated(spark(&params, seed)) {
            let main = bolt.main_channel();
            for s in &main[..main.len() - 1] {
                let aim = params.end - s.start;
                // The length is measured between the ends, each to a float's step.
                let slack = 1e-6 * (1.0 + s.start.length());
                prop_assert!(s.length() <= 2.0 * params.mean_length * (1.0 + 1e-5) + slack);
                // A segment's direction is known only to a float's step at its ends
                // over its length: about 1.2e-7 x |start| / length radians. Shorter
                // segments than this bound's 0.05 degrees are left out (one of 0.24
                // degrees was seen on a step of about 1e-5 at |start| = 4).
                if s.length() > 2e-4 * (1.0 + s.start.length()) {
                    let turn = angle_between(aim, s.end - s.start).to_degrees();
                    prop_assert!(turn <= params.max_angle_deg + 0.05, "turned {} > {}", turn, params.max_angle_deg);
                }
            }
            prop_assert!(main.last().unwrap().length() < params.mean_length * (1.0 + 1e-4) + 2.0 * params.mean_length);
        }
    }

    #[test]
    fn branches_start_on_their_parent_and_stay_within_depth_five(params in branching_params(), seed in any::<u64>()) {
        if let Some(bolt) = generated(branching(&params, seed)) {
            prop_assert!(bolt.max_depth() <= 5);
            let main = bolt.main_channel();
            let (a, b) = (main[0].start, main.last().unwrap().end);
            prop_assert!((a == params.spark.start && b == params.spark.end) || (a == params.spark.end && b == params.spark.start));
            for (i, s) in bolt.segments.iter().enumerate() {
                match s.parent {
                    Some(parent) => {
                        prop_assert!(parent < i);
                        prop_assert_eq!(s.start, bolt.segments[parent].end);
                        prop_assert_eq!(s.depth, bolt.segments[parent].depth + 1);
                    }
                    None if i > 0 && s.depth > 0 => prop_assert_eq!(s.start, bolt.segments[i - 1].end, "a branch is contiguous"),
                    None => {}
                }
            }
        }
    }

    #[test]
    fn same_seed_same_bolt(params in branching_params(), seed in any::<u64>()) {
        let a = branching(&params, seed);
        let b = branching(&params, seed);
        prop_assert_eq!(a, b);
    }

    #[test]
    fn generation_stays_inside_the_budget(params in branching_params(), seed in any::<u64>(), budget in 1usize..400) {
        let params = BranchingParams { spark: SparkParams { budget, ..params.spark }, ..params };
        match branching(&params, seed) {
            Ok(bolt) => prop_assert!(bolt.segments.len() <= budget),
            Err(e) => prop_assert_eq!(e, LightningError::BudgetExceeded { budget }),
        }
    }
}

/// A magnitude from 1e-6 to 1e38 with either sign.
fn magnitude() -> impl Strategy<Value = f32> {
    (-6i32..=38, any::<bool>(), 1.0f32..10.0)
        .prop_map(|(e, negative, m)| m * 10f32.powi(e) * if negative { -1.0 } else { 1.0 })
}

fn extreme_point() -> impl Strategy<Value = Vec3> {
    (magnitude(), magnitude(), magnitude()).prop_map(|(x, y, z)| Vec3::new(x, y, z))
}

fn all_finite(bolt: &lightning::Bolt) -> bool {
    bolt.segments
        .iter()
        .all(|s| s.start.is_finite() && s.end.is_finite() && s.radius.is_finite())
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(64))]

    /// Whatever the magnitudes, a model either refuses the parameters or makes a bolt
    /// of finite numbers only.
    #[test]
    fn extreme_magnitudes_give_an_error_or_a_finite_bolt(
        start in extreme_point(),
        end in extreme_point(),
        length in magnitude(),
        radius in magnitude(),
        seed in any::<u64>(),
    ) {
        let s = SparkParams {
            start,
            end,
            mean_length: length.abs(),
            radius: radius.abs(),
            budget: 5_000,
            ..SparkParams::default()
        };
        if let Ok(bolt) = spark(&s, seed) {
            prop_assert!(all_finite(&bolt));
        }
        let b = BranchingParams { spark: s, ..BranchingParams::default() };
        if let Ok(bolt) = branching(&b, seed) {
            prop_assert!(all_finite(&bolt));
        }
        let p = lightning::PaperParams {
            start,
            target: lightning::Target::NearestSphere(vec![lightning::Sphere {
                centre: end,
                radius: radius.abs(),
            }]),
            budget: 5_000,
            ..lightning::PaperParams::default()
        };
        if let Ok(bolt) = lightning::paper(&p, seed) {
            prop_assert!(all_finite(&bolt));
        }
        let l = lightning::SplineParams {
            control: vec![start, (start + end) * 0.5, end, end + Vec3::splat(length)],
            mean_segment_length: length.abs(),
            budget: 5_000,
            ..lightning::SplineParams::default()
        };
        if let Ok(bolt) = lightning::spline(&l, seed) {
            prop_assert!(all_finite(&bolt));
        }
    }
}
