//! The dielectric breakdown model: bolts reach their targets around obstacles, eta
//! shapes them, the two solvers agree, and bad scenes are refused.

use glam::Vec3;
use lightning::dbm::{Attractor, DbmParams, Field, Shape, Solver, Start, dbm};
use lightning::{Bolt, LightningError};

fn open(grid: u32) -> DbmParams {
    DbmParams {
        start: Start::Point(Vec3::new(0.0, 2.0, 0.0)),
        target: Shape::Ground { y: 0.0 },
        grid,
        ..DbmParams::default()
    }
}

/// Every segment starts where an earlier one ends (or at the bolt's start), and the
/// main channel runs without a gap from the start to its end.
fn assert_connected(bolt: &Bolt, start: Vec3) {
    let main = bolt.main_channel();
    assert_eq!(main[0].start, start);
    for pair in main.windows(2) {
        assert_eq!(pair[0].end, pair[1].start, "the main channel is one path");
    }
    for (i, s) in bolt.segments.iter().enumerate().skip(main.len()) {
        let joined = bolt.segments[..i]
            .iter()
            .any(|t| t.end == s.start || t.start == s.start);
        assert!(joined, "segment {i} grows from the bolt");
    }
}

/// Points along every segment, every tenth of it.
fn samples(bolt: &Bolt) -> impl Iterator<Item = Vec3> + '_ {
    bolt.segments
        .iter()
        .flat_map(|s| (0..=10).map(move |k| s.start.lerp(s.end, k as f32 / 10.0)))
}

#[test]
fn the_bolt_reaches_the_ground_along_a_connected_main_channel() {
    for solver in [Solver::Fslg, Solver::Laplace] {
        let params = DbmParams { solver, ..open(24) };
        let grown = dbm(&params, 3).unwrap();
        assert_connected(&grown.bolt, Vec3::new(0.0, 2.0, 0.0));
        let end = grown.bolt.main_channel().last().unwrap().end;
        assert_eq!(end.y, 0.0, "{solver:?} ends on the ground");
        assert!(grown.steps > 10 && grown.cells == grown.steps + 1);
        assert_eq!(grown.bolt, dbm(&params, 3).unwrap().bolt, "seeded");
        assert_ne!(grown.bolt, dbm(&params, 4).unwrap().bolt);
    }
}

#[test]
fn every_kind_of_target_is_struck_on_its_surface() {
    let targets = [
        Shape::Sphere {
            centre: Vec3::new(1.0, 0.5, 0.0),
            radius: 0.5,
        },
        Shape::Box {
            min: Vec3::new(-1.0, 0.0, -0.5),
            max: Vec3::new(-0.2, 0.6, 0.5),
        },
        Shape::Point {
            at: Vec3::new(0.5, 0.3, 0.2),
        },
        Shape::Field(Field {
            balls: vec![
                (Vec3::new(0.0, 0.4, 0.0), 0.6),
                (Vec3::new(0.5, 0.4, 0.0), 0.5),
            ],
            threshold: 0.3,
        }),
    ];
    for target in targets {
        let params = DbmParams {
            target: target.clone(),
            ..open(28)
        };
        let grown = dbm(&params, 1).unwrap();
        let end = grown.bolt.main_channel().last().unwrap().end;
        assert!(
            target.distance(end) < 0.02 * grown.h.max(1.0),
            "{target:?}: {end}"
        );
    }
}

#[test]
fn no_segment_enters_an_obstacle_even_a_curved_one_in_the_way() {
    let obstacles = [
        Shape::Sphere {
            centre: Vec3::new(0.0, 1.0, 0.0),
            radius: 0.45,
        },
        Shape::Box {
            min: Vec3::new(-0.5, 0.8, -0.5),
            max: Vec3::new(0.5, 1.1, 0.5),
        },
        Shape::Field(Field {
            balls: vec![
                (Vec3::new(-0.3, 1.0, 0.0), 0.45),
                (Vec3::new(0.3, 1.0, 0.0), 0.45),
            ],
            threshold: 0.2,
        }),
    ];
    for obstacle in obstacles {
        for solver in [Solver::Fslg, Solver::Laplace] {
            for seed in 0..3 {
                let params = DbmParams {
                    obstacles: vec![obstacle.clone()],
                    solver,
                    ..open(28)
                };
                let grown = dbm(&params, seed).unwrap();
                for p in samples(&grown.bolt) {
                    assert!(!obstacle.contains(p), "{obstacle:?} {solver:?} {seed}: {p}");
                }
                assert_eq!(grown.bolt.main_channel().last().unwrap().end.y, 0.0);
            }
        }
    }
}

#[test]
fn an_attractor_pulls_the_strike_towards_it() {
    let rod = Vec3::new(1.2, 0.6, 0.0);
    // The mean distance, over 16 seeds, from where the strike ends to the rod.
    let miss = |attractors: Vec<Attractor>| -> f32 {
        (0..16)
            .map(|seed| {
                let params = DbmParams {
                    attractors: attractors.clone(),
                    ..open(28)
                };
                let end = dbm(&params, seed)
                    .unwrap()
                    .bolt
                    .main_channel()
                    .last()
                    .unwrap()
                    .end;
                end.distance(rod)
            })
            .sum::<f32>()
            / 16.0
    };
    let free = miss(Vec::new());
    let pulled = miss(vec![Attractor {
        at: rod,
        radius: 0.1,
        strength: 2.0,
    }]);
    eprintln!("mean miss {pulled} against {free}");
    assert!(pulled < 0.7 * free, "mean miss {pulled} against {free}");
}

/// Mean over seeds of (pattern cells, branches per main-channel segment, box-counting
/// dimension, tortuosity).
fn stats(params: &DbmParams, seeds: u64) -> (f32, f32, f32, f32) {
    let mut sum = (0.0, 0.0, 0.0, 0.0);
    for seed in 0..seeds {
        let g = dbm(params, seed).unwrap();
        let main = g.bolt.main_channel();
        let length: f32 = main.iter().map(|s| s.length()).sum();
        let straight = main[0].start.distance(main.last().unwrap().end);
        sum.0 += g.cells as f32;
        sum.1 += g.bolt.branch_count() as f32 / main.len() as f32;
        sum.2 += g.dimension;
        sum.3 += length / straight;
    }
    let n = seeds as f32;
    (sum.0 / n, sum.1 / n, sum.2 / n, sum.3 / n)
}

#[test]
fn branching_and_the_box_counting_dimension_fall_as_eta_rises() {
    let at = |eta: f32| stats(&DbmParams { eta, ..open(32) }, 6);
    let (one, two, four) = (at(1.0), at(2.0), at(4.0));
    eprintln!("eta 1: {one:?}\neta 2: {two:?}\neta 4: {four:?}");
    assert!(one.0 > two.0 && two.0 > four.0, "cells");
    assert!(one.1 > two.1 && two.1 > four.1, "branches per main segment");
    assert!(one.2 > two.2 && two.2 > four.2, "dimension");
}

#[test]
fn fslg_and_the_laplace_solve_agree_in_distribution_on_an_open_scene() {
    let at = |solver| stats(&DbmParams { solver, ..open(28) }, 8);
    let (fslg, laplace) = (at(Solver::Fslg), at(Solver::Laplace));
    eprintln!("fslg {fslg:?}\nlaplace {laplace:?}");
    // Measured (docs/DBM.md): FSLG grows 1.3 to 1.5 times the cells; the main
    // channel's tortuosity is within 6%.
    let cells = fslg.0 / laplace.0;
    assert!((0.6..2.0).contains(&cells), "cells {cells}");
    let tortuosity = fslg.3 / laplace.3;
    assert!(
        (0.85..1.15).contains(&tortuosity),
        "tortuosity {tortuosity}"
    );
}

#[test]
fn an_unreachable_target_ends_with_an_error_before_growing() {
    // A closed shell around the start.
    let walled = DbmParams {
        obstacles: vec![Shape::Box {
            min: Vec3::new(-3.0, 1.0, -3.0),
            max: Vec3::new(3.0, 1.3, 3.0),
        }],
        bounds: Some((Vec3::new(-2.0, -0.2, -2.0), Vec3::new(2.0, 3.0, 2.0))),
        ..open(32)
    };
    let started = std::time::Instant::now();
    assert_eq!(dbm(&walled, 0), Err(LightningError::DbmUnreachable));
    assert!(started.elapsed().as_secs() < 5);
    // A cap reached before the target: the error, not a hang.
    let capped = DbmParams {
        max_cells: 5,
        ..open(32)
    };
    assert_eq!(dbm(&capped, 0), Err(LightningError::DbmCap { cells: 5 }));
}

#[test]
fn bad_scenes_are_refused() {
    let bad = [
        DbmParams {
            grid: 3,
            ..open(32)
        },
        DbmParams {
            grid: 257,
            ..open(32)
        },
        DbmParams {
            grid: 129,
            solver: Solver::Laplace,
            ..open(32)
        },
        DbmParams {
            eta: -1.0,
            ..open(32)
        },
        DbmParams {
            eta: f32::NAN,
            ..open(32)
        },
        DbmParams {
            eta: 11.0,
            ..open(32)
        },
        DbmParams {
            start: Start::Point(Vec3::new(f32::NAN, 0.0, 0.0)),
            ..open(32)
        },
        DbmParams {
            obstacles: vec![Shape::Sphere {
                centre: Vec3::new(0.0, 2.0, 0.0),
                radius: 0.3,
            }],
            ..open(32)
        },
        DbmParams {
            target: Shape::Sphere {
                centre: Vec3::new(0.0, 2.0, 0.0),
                radius: 0.5,
            },
            ..open(32)
        },
        DbmParams {
            target: Shape::Sphere {
                centre: Vec3::ZERO,
                radius: -1.0,
            },
            ..open(32)
        },
    ];
    for params in bad {
        assert!(dbm(&params, 0).is_err(), "{params:?}");
    }
}

#[test]
fn a_cloud_region_starts_a_strike_from_its_underside() {
    let cloud = Field {
        balls: vec![
            (Vec3::new(0.0, 2.5, 0.0), 0.8),
            (Vec3::new(0.7, 2.6, 0.0), 0.7),
        ],
        threshold: 0.3,
    };
    let params = DbmParams {
        start: Start::Inside(Shape::Field(cloud.clone())),
        ..open(28)
    };
    let grown = dbm(&params, 2).unwrap();
    let main = grown.bolt.main_channel();
    let start = main[0].start;
    assert!(
        start.y < 2.5,
        "it leaves the cloud below its centre: {start}"
    );
    assert_eq!(main.last().unwrap().end.y, 0.0);
}
