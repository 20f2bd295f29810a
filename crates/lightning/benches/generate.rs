//! Bolt generation on one core: segments per second for each model, a branching bolt
//! of about 2,000 segments, and a spark of about a million segments.
//!
//! `cargo bench -p lightning --bench generate`

use std::hint::black_box;
use std::time::Duration;

use criterion::{Criterion, Throughput, criterion_group, criterion_main};
use glam::Vec3;
use lightning::{
    BranchingParams, PaperParams, SparkParams, SplineParams, branching, paper, spark, spline,
};

fn far_spark(mean_length: f32) -> SparkParams {
    SparkParams {
        start: Vec3::new(-1.0, 0.0, 0.0),
        end: Vec3::new(1.0, 0.0, 0.0),
        mean_length,
        budget: 4_000_000,
        ..SparkParams::default()
    }
}

fn models(c: &mut Criterion) {
    let mut group = c.benchmark_group("segments per second");
    let spark_params = far_spark(0.001);
    let spark_n = spark(&spark_params, 1).unwrap().segments.len();
    group.throughput(Throughput::Elements(spark_n as u64));
    group.bench_function(format!("spark ({spark_n} segments)"), |b| {
        b.iter(|| spark(black_box(&spark_params), 1).unwrap())
    });

    let branching_params = BranchingParams {
        spark: far_spark(0.02),
        branch_probability: 0.05,
        ..BranchingParams::default()
    };
    let branching_n = branching(&branching_params, 1).unwrap().segments.len();
    group.throughput(Throughput::Elements(branching_n as u64));
    group.bench_function(format!("branching ({branching_n} segments)"), |b| {
        b.iter(|| branching(black_box(&branching_params), 1).unwrap())
    });

    let paper_params = PaperParams::default();
    let paper_n = paper(&paper_params, 1).unwrap().segments.len();
    group.throughput(Throughput::Elements(paper_n as u64));
    group.bench_function(format!("paper ({paper_n} segments)"), |b| {
        b.iter(|| paper(black_box(&paper_params), 1).unwrap())
    });

    let spline_params = SplineParams {
        mean_segment_length: 0.005,
        ..SplineParams::default()
    };
    let spline_n = spline(&spline_params, 1).unwrap().segments.len();
    group.throughput(Throughput::Elements(spline_n as u64));
    group.bench_function(format!("spline ({spline_n} segments)"), |b| {
        b.iter(|| spline(black_box(&spline_params), 1).unwrap())
    });
    group.finish();
}

fn sizes(c: &mut Criterion) {
    let mut group = c.benchmark_group("bolt sizes");
    // About 2,000 segments: ex5b's parameters with the finest segment length (and
    // so the first seed) that reaches 2,000 segments.
    let two_thousand = (1..200u64)
        .flat_map(|seed| [0.05f32, 0.04, 0.03, 0.025, 0.02].map(|mean| (seed, mean)))
        .find_map(|(seed, mean)| {
            let params = BranchingParams {
                spark: SparkParams {
                    budget: 100_000,
                    ..far_spark(mean)
                },
                ..BranchingParams::default()
            };
            let n = branching(&params, seed).ok()?.segments.len();
            (1800..=2400).contains(&n).then_some((params, seed, n))
        });
    let (two_thousand, seed, n) = two_thousand.expect("some seed gives about 2,000 segments");
    group.bench_function(format!("branching bolt of {n} segments"), |b| {
        b.iter(|| branching(black_box(&two_thousand), seed).unwrap())
    });
    let million = far_spark(0.0000025);
    let n = spark(&million, 3).unwrap().segments.len();
    group.sample_size(10);
    group.measurement_time(Duration::from_secs(8));
    group.bench_function(format!("spark of {n} segments"), |b| {
        b.iter(|| spark(black_box(&million), 3).unwrap())
    });
    group.finish();
}

criterion_group! {
    name = benches;
    config = Criterion::default().sample_size(20).measurement_time(Duration::from_secs(3)).warm_up_time(Duration::from_secs(1));
    targets = models, sizes
}
criterion_main!(benches);
