//! Statistics over many seeds.

use glam::Vec3;
use lightning::spline::main_channel_turns;
use lightning::{BranchingParams, SparkParams, SplineParams, branching, spark};

#[test]
fn mean_segment_length_matches_the_parameter() {
    for mean_length in [0.01, 0.05, 0.2] {
        let params = SparkParams {
            start: Vec3::new(-2.0, 0.0, 0.0),
            end: Vec3::new(2.0, 0.0, 0.0),
            mean_length,
            ..SparkParams::default()
        };
        let (mut total, mut count) = (0.0f64, 0usize);
        for seed in 0..200 {
            let bolt = spark(&params, seed).unwrap();
            // The last segment joins the end and is not a random step.
            for s in &bolt.segments[..bolt.segments.len() - 1] {
                total += f64::from(s.length());
                count += 1;
            }
        }
        let measured = total / count as f64;
        let error = (measured / f64::from(mean_length) - 1.0).abs();
        assert!(
            error < 0.03,
            "mean {measured} for {mean_length} ({count} segments)"
        );
    }
}

#[test]
fn branch_counts_match_the_probability() {
    // Each random step of a walk at depth d < 5 grows a branch with probability p / 2^d:
    // over many bolts, first-level branches per main-channel step should be p.
    for p in [0.05f32, 0.1, 0.3] {
        let params = BranchingParams {
            branch_probability: p,
            ..BranchingParams::default()
        };
        let (mut steps, mut branches) = (0usize, 0usize);
        for seed in 0..300 {
            let bolt = branching(&params, seed).unwrap();
            steps += bolt.main_channel().len() - 1;
            branches += bolt
                .segments
                .iter()
                .filter(|s| s.parent.is_some() && s.depth == 1)
                .count();
        }
        let rate = branches as f64 / steps as f64;
        let sd = (f64::from(p) * (1.0 - f64::from(p)) / steps as f64).sqrt();
        assert!(
            (rate - f64::from(p)).abs() < 4.0 * sd + 0.002,
            "p {p}: {branches} branches over {steps} steps = {rate}"
        );
    }
}

#[test]
fn a_branch_range_keeps_every_bolt_inside_it() {
    let free = BranchingParams {
        branch_probability: 0.2,
        ..BranchingParams::default()
    };
    let counts: Vec<usize> = (0..100)
        .map(|s| branching(&free, s).unwrap().branch_count())
        .collect();
    let (lo, hi) = (*counts.iter().min().unwrap(), *counts.iter().max().unwrap());
    assert!(hi - lo >= 4, "the free counts swing: {lo}..{hi}");
    let ranged = BranchingParams {
        branch_range: Some((3, 5)),
        ..free
    };
    for seed in 0..100 {
        let n = branching(&ranged, seed).unwrap().branch_count();
        assert!((3..=5).contains(&n), "seed {seed}: {n}");
    }
}

#[test]
fn spline_turns_average_sixteen_degrees() {
    let params = SplineParams::default();
    let turns: Vec<f32> = (0..60)
        .flat_map(|seed| main_channel_turns(&params, seed).unwrap())
        .collect();
    let mean = turns.iter().sum::<f32>() / turns.len() as f32;
    assert!(
        (mean - 16.0).abs() < 1.0,
        "mean turn {mean} over {} segments",
        turns.len()
    );
}
