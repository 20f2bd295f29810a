//! A bolt for a seed is fixed: these figures were recorded on x86_64 Linux. If they
//! change, every user's bolt for that seed changed (a new generator, a new order of
//! random draws); that is a breaking change to document, not a test to bless quietly.

use lightning::dbm::{DbmParams, Shape, Solver, Start, dbm};
use lightning::{
    Bolt, BranchingParams, PaperParams, SparkParams, SplineParams, branching, paper, spark, spline,
};

fn checksum(bolt: &Bolt) -> u64 {
    bolt.segments
        .iter()
        .flat_map(|s| {
            [
                s.start.to_array(),
                s.end.to_array(),
                [s.radius, s.depth as f32, 0.0],
            ]
        })
        .flatten()
        .fold(0xcbf2_9ce4_8422_2325u64, |h, x| {
            (h ^ u64::from(x.to_bits())).wrapping_mul(0x100_0000_01b3)
        })
}

#[test]
fn known_bolts() {
    let figures = [
        (
            "spark",
            spark(
                &SparkParams {
                    mean_length: 0.1,
                    ..SparkParams::default()
                },
                42,
            )
            .unwrap(),
        ),
        (
            "branching",
            branching(&BranchingParams::default(), 42).unwrap(),
        ),
        ("paper", paper(&PaperParams::default(), 42).unwrap()),
        ("spline", spline(&SplineParams::default(), 42).unwrap()),
        ("dbm fslg", dbm(&dbm_scene(Solver::Fslg), 42).unwrap().bolt),
        (
            "dbm laplace",
            dbm(&dbm_scene(Solver::Laplace), 42).unwrap().bolt,
        ),
    ]
    .map(|(name, bolt)| (name, bolt.segments.len(), checksum(&bolt)));
    for f in &figures {
        println!("{f:?}");
    }
    assert_eq!(figures, KNOWN);
}

/// A small DBM scene: a strike to the ground around a sphere.
fn dbm_scene(solver: Solver) -> DbmParams {
    DbmParams {
        start: Start::Point(glam::Vec3::new(0.0, 2.0, 0.0)),
        obstacles: vec![Shape::Sphere {
            centre: glam::Vec3::new(0.2, 1.0, 0.0),
            radius: 0.3,
        }],
        grid: 24,
        solver,
        ..DbmParams::default()
    }
}

/// Changed once, on 2026-12-25, for the spark and the branching spark: their walk turns
/// what is left to go before scaling it (one square root a step instead of three), so
/// their points moved by rounding. Over 400 seeds of each, every bolt kept its segment
/// count and its points moved by at most 2.1e-6 (docs/PERFORMANCE.md, "Branching bolt
/// generation").
const KNOWN: [(&str, usize, u64); 6] = [
    ("spark", 9, 8612450876258201514),
    ("branching", 21, 3794654452840134619),
    ("paper", 506, 5724628946977918676),
    ("spline", 120, 6114184701855443330),
    ("dbm fslg", 83, 16826794573842460608),
    ("dbm laplace", 61, 9017496141314380808),
];
