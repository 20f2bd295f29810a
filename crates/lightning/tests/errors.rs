//! Every invalid parameter class gets its error.

use glam::Vec3;
use lightning::*;

fn spark_with(f: impl Fn(&mut SparkParams)) -> Result<Bolt> {
    let mut p = SparkParams::default();
    f(&mut p);
    spark(&p, 0)
}

#[test]
fn spark_errors() {
    assert!(matches!(
        spark_with(|p| p.start.x = f32::NAN),
        Err(LightningError::NotFinite { .. })
    ));
    assert!(matches!(
        spark_with(|p| p.end.y = f32::INFINITY),
        Err(LightningError::NotFinite { .. })
    ));
    assert!(matches!(
        spark_with(|p| p.mean_length = 0.0),
        Err(LightningError::NotPositive { .. })
    ));
    assert!(matches!(
        spark_with(|p| p.mean_length = -1.0),
        Err(LightningError::NotPositive { .. })
    ));
    assert!(matches!(
        spark_with(|p| p.radius = -0.1),
        Err(LightningError::NotPositive { .. })
    ));
    assert!(matches!(
        spark_with(|p| p.max_angle_deg = 181.0),
        Err(LightningError::Angle { .. })
    ));
    assert!(matches!(
        spark_with(|p| p.max_angle_deg = -1.0),
        Err(LightningError::Angle { .. })
    ));
    assert_eq!(
        spark_with(|p| p.end = p.start),
        Err(LightningError::SameEnds)
    );
    assert!(matches!(
        spark_with(|p| p.budget = 0),
        Err(LightningError::TooSmall { .. })
    ));
    assert_eq!(
        spark_with(|p| {
            p.mean_length = 1e-5;
            p.budget = 10
        }),
        Err(LightningError::BudgetExceeded { budget: 10 })
    );
}

#[test]
fn branching_errors() {
    let ok = BranchingParams::default();
    let bad_p = BranchingParams {
        branch_probability: 1.5,
        ..ok
    };
    assert!(matches!(
        branching(&bad_p, 0),
        Err(LightningError::Probability { .. })
    ));
    let neg_p = BranchingParams {
        branch_probability: -0.1,
        ..ok
    };
    assert!(matches!(
        branching(&neg_p, 0),
        Err(LightningError::Probability { .. })
    ));
    let bad_angle = BranchingParams {
        max_branch_angle_deg: 200.0,
        ..ok
    };
    assert!(matches!(
        branching(&bad_angle, 0),
        Err(LightningError::Angle { .. })
    ));
    let bad_length = BranchingParams {
        mean_branch_length: f32::NAN,
        ..ok
    };
    assert!(matches!(
        branching(&bad_length, 0),
        Err(LightningError::NotFinite { .. })
    ));
    let impossible = BranchingParams {
        branch_probability: 0.0,
        branch_range: Some((5, 6)),
        ..ok
    };
    assert!(matches!(
        branching(&impossible, 0),
        Err(LightningError::BranchRange { .. })
    ));
}

#[test]
fn paper_errors() {
    let ok = PaperParams::default();
    assert!(paper(&ok, 0).is_ok());
    let same = PaperParams {
        target: Target::Point(ok.start),
        ..ok.clone()
    };
    assert_eq!(paper(&same, 0), Err(LightningError::SameEnds));
    let none = PaperParams {
        target: Target::NearestSphere(vec![]),
        ..ok.clone()
    };
    assert_eq!(paper(&none, 0), Err(LightningError::NoTarget));
    let bad_sphere = PaperParams {
        target: Target::NearestSphere(vec![Sphere {
            centre: Vec3::ZERO,
            radius: -1.0,
        }]),
        ..ok.clone()
    };
    assert!(matches!(
        paper(&bad_sphere, 0),
        Err(LightningError::NotPositive { .. })
    ));
    let mut leader = ok.leader;
    leader.max_segment_angle_deg = 190.0;
    assert!(matches!(
        paper(
            &PaperParams {
                leader,
                ..ok.clone()
            },
            0
        ),
        Err(LightningError::Angle { .. })
    ));
    let tiny = PaperParams { budget: 5, ..ok };
    assert_eq!(
        paper(&tiny, 0),
        Err(LightningError::BudgetExceeded { budget: 5 })
    );
}

#[test]
fn spline_errors() {
    let ok = SplineParams::default();
    let few = SplineParams {
        control: ok.control[..2].to_vec(),
        ..ok.clone()
    };
    assert_eq!(
        spline(&few, 0),
        Err(LightningError::TooFewControlPoints { order: 3, given: 2 })
    );
    let order = SplineParams {
        order: 1,
        ..ok.clone()
    };
    assert_eq!(spline(&order, 0), Err(LightningError::Order(1)));
    let flat = SplineParams {
        control: vec![Vec3::ONE; 4],
        ..ok.clone()
    };
    assert_eq!(spline(&flat, 0), Err(LightningError::SameEnds));
    let nan = SplineParams {
        control: vec![Vec3::ZERO, Vec3::X, Vec3::new(f32::NAN, 0.0, 0.0)],
        ..ok.clone()
    };
    assert!(matches!(
        spline(&nan, 0),
        Err(LightningError::NotFinite { .. })
    ));
    let angle = SplineParams {
        mean_angle_deg: 400.0,
        ..ok.clone()
    };
    assert!(matches!(
        spline(&angle, 0),
        Err(LightningError::Angle { .. })
    ));
    let tiny = SplineParams {
        budget: 3,
        resolution: 2,
        ..ok.clone()
    };
    assert_eq!(
        spline(&tiny, 0),
        Err(LightningError::BudgetExceeded { budget: 3 })
    );
    // Spline samples are allocated: more of them than the budget is refused first,
    // at once, whatever the resolution.
    for resolution in [1_000_001, 1_000_000_000, usize::MAX] {
        let huge = SplineParams {
            resolution,
            ..ok.clone()
        };
        assert!(
            matches!(spline(&huge, 0), Err(LightningError::TooMany { .. })),
            "resolution {resolution}"
        );
    }
}

#[test]
fn geometry_too_large_for_f32_is_refused() {
    let far = SparkParams {
        end: Vec3::new(1e30, 0.0, 0.0),
        ..SparkParams::default()
    };
    assert!(matches!(
        spark(&far, 0),
        Err(LightningError::TooLarge { .. })
    ));
    let paper_far = PaperParams {
        start: Vec3::new(0.0, 3e19, 0.0),
        target: Target::Point(Vec3::new(0.0, -3e19, 0.0)),
        ..PaperParams::default()
    };
    assert!(matches!(
        paper(&paper_far, 0),
        Err(LightningError::TooLarge { .. })
    ));
    let long = SparkParams {
        mean_length: 1e20,
        ..SparkParams::default()
    };
    assert!(matches!(
        spark(&long, 0),
        Err(LightningError::TooLarge { .. })
    ));
    let budget = SparkParams {
        budget: usize::MAX,
        ..SparkParams::default()
    };
    assert!(matches!(
        spark(&budget, 0),
        Err(LightningError::TooMany { .. })
    ));
}

/// A branch range with MIN above MAX is refused at once by every model, before any
/// attempt is made.
#[test]
fn an_inverted_branch_range_is_refused_by_every_model() {
    let range = Some((5, 3));
    let expected = Err(LightningError::BranchRangeOrder { min: 5, max: 3 });
    let b = BranchingParams {
        branch_range: range,
        ..BranchingParams::default()
    };
    assert_eq!(branching(&b, 0), expected);
    let p = PaperParams {
        branch_range: range,
        ..PaperParams::default()
    };
    assert_eq!(paper(&p, 0), expected);
    let s = SplineParams {
        branch_range: range,
        ..SplineParams::default()
    };
    assert_eq!(spline(&s, 0), expected);
}
