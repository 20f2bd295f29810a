//! Marching cubes on metaball fields: closed meshes of the right size for every
//! function, merging balls, incremental edits equal to meshing from scratch,
//! deterministic growth on the surface, and files that round-trip.

use clouds::{
    Changes, Cloud, CloudError, FieldFunction, GrowthParams, Mesher, Metaball, Progress, grow,
};
use glam::Vec3;

const FUNCTIONS: [FieldFunction; 3] = [
    FieldFunction::InverseSquare,
    FieldFunction::Wyvill,
    FieldFunction::ModifiedWyvill,
];

fn cloud(function: FieldFunction, balls: &[(Vec3, f32)]) -> Cloud {
    let mut cloud = Cloud::new(function);
    cloud.balls = balls
        .iter()
        .map(|&(center, radius)| Metaball { center, radius })
        .collect();
    cloud
}

#[test]
fn a_lone_ball_is_a_closed_sphere_of_its_radius_for_every_function() {
    let r = 1.5;
    for function in FUNCTIONS {
        let mut c = cloud(function, &[(Vec3::new(0.3, -0.2, 0.1), r)]);
        // Cells along the longest side of the bounds: the support is 2R (Wyvill
        // kinds) to 4R (inverse square) on each side, so the ball spans 32 or 16 cells.
        c.grid = if function == FieldFunction::InverseSquare {
            256
        } else {
            128
        };
        let mesher = Mesher::new(&c).unwrap();
        let mesh = mesher.mesh();
        assert!(mesh.is_closed(), "{function:?}: not closed");
        assert_eq!(mesh.components(), 1, "{function:?}");
        let sphere = 4.0 / 3.0 * std::f32::consts::PI * r * r * r;
        let volume = mesh.volume();
        assert!(
            ((volume - sphere) / sphere).abs() < 0.02,
            "{function:?}: volume {volume} against {sphere}"
        );
        for p in &mesh.positions {
            let d = (*p - Vec3::new(0.3, -0.2, 0.1)).length();
            assert!(
                (d - r).abs() <= mesher.cell(),
                "{function:?}: a vertex at {d}"
            );
        }
        for (p, n) in mesh.positions.iter().zip(&mesh.normals) {
            let out = (*p - Vec3::new(0.3, -0.2, 0.1)).normalize();
            assert!(n.dot(out) > 0.9, "{function:?}: normals point out");
        }
    }
}

#[test]
fn two_overlapping_balls_merge_into_one_closed_surface() {
    for function in FUNCTIONS {
        let c = cloud(
            function,
            &[(Vec3::ZERO, 1.0), (Vec3::new(1.4, 0.2, 0.0), 0.9)],
        );
        let mesh = Mesher::new(&c).unwrap().mesh();
        assert!(mesh.is_closed(), "{function:?}");
        assert_eq!(mesh.components(), 1, "{function:?}: one surface");
        let apart = cloud(
            function,
            &[(Vec3::ZERO, 1.0), (Vec3::new(6.0, 0.0, 0.0), 0.9)],
        );
        assert_eq!(
            Mesher::new(&apart).unwrap().mesh().components(),
            2,
            "{function:?}"
        );
    }
}

fn bumpy(function: FieldFunction) -> Cloud {
    let mut balls = Vec::new();
    for k in 0..12 {
        let a = k as f32 * 0.7;
        balls.push((
            Vec3::new(a.cos() * 2.0, (k % 3) as f32 * 0.5, a.sin() * 2.0),
            0.8 + 0.05 * k as f32,
        ));
    }
    let mut c = cloud(function, &balls);
    c.grid = 96;
    c
}

/// The chunk parts cover the whole mesh, and after an edit the parts of the chunks it
/// reports are those of a fresh mesher while the others did not change.
#[test]
fn an_edit_reports_the_chunks_whose_parts_changed() {
    for function in FUNCTIONS {
        let mut mesher = Mesher::new(&bumpy(function)).unwrap();
        assert_eq!(mesher.take_changes(), Changes::All);
        assert_eq!(mesher.take_changes(), Changes::Chunks(Vec::new()));
        let parts: usize = (0..mesher.chunk_count())
            .map(|c| mesher.chunk_mesh(c).triangle_count())
            .sum();
        assert_eq!(parts, mesher.mesh().triangle_count(), "{function:?}");
        let before: Vec<_> = (0..mesher.chunk_count())
            .map(|c| mesher.chunk_mesh(c))
            .collect();
        mesher
            .add(&[Metaball {
                center: Vec3::new(0.5, 0.3, 1.9),
                radius: 0.4,
            }])
            .unwrap();
        let Changes::Chunks(changed) = mesher.take_changes() else {
            panic!("{function:?}: one ball inside the grid keeps the grid");
        };
        assert!(!changed.is_empty() && changed.len() < mesher.chunk_count());
        let fresh = Mesher::new(mesher.cloud()).unwrap();
        for (c, old) in before.iter().enumerate() {
            let now = mesher.chunk_mesh(c);
            assert_eq!(now, fresh.chunk_mesh(c), "{function:?}: chunk {c}");
            if !changed.contains(&c) {
                assert_eq!(&now, old, "{function:?}: chunk {c} changed unreported");
            }
        }
    }
}

#[test]
fn incremental_edits_give_the_mesh_of_meshing_from_scratch() {
    for function in FUNCTIONS {
        let start = bumpy(function);
        let mut mesher = Mesher::new(&start).unwrap();
        let total = {
            let c = mesher.cloud().clone();
            Mesher::new(&c).unwrap();
            usize::MAX
        };
        let added = Metaball {
            center: Vec3::new(0.5, 0.3, 1.9),
            radius: 0.4,
        };
        let touched = mesher.add(&[added]).unwrap();
        assert!(
            touched < 27 && touched < total,
            "{function:?}: {touched} chunks"
        );
        assert_eq!(
            mesher.mesh(),
            Mesher::new(mesher.cloud()).unwrap().mesh(),
            "{function:?}: add"
        );
        mesher
            .replace(
                3,
                Metaball {
                    center: Vec3::new(1.0, 0.2, -1.7),
                    radius: 0.7,
                },
            )
            .unwrap();
        assert_eq!(
            mesher.mesh(),
            Mesher::new(mesher.cloud()).unwrap().mesh(),
            "{function:?}: move"
        );
        mesher.remove(5).unwrap();
        assert_eq!(
            mesher.mesh(),
            Mesher::new(mesher.cloud()).unwrap().mesh(),
            "{function:?}: remove"
        );
        mesher.set_threshold(start.threshold() * 1.3).unwrap();
        let mesh = mesher.mesh();
        assert_eq!(
            mesh,
            Mesher::new(mesher.cloud()).unwrap().mesh(),
            "{function:?}: threshold"
        );
        assert!(mesh.is_closed());
    }
}

#[test]
fn growth_is_deterministic_on_the_surface_and_keeps_the_mesh_closed() {
    let mut c = bumpy(FieldFunction::Wyvill);
    c.seed = 7;
    c.grid = 64;
    let params = GrowthParams {
        share: 0.05,
        factor: 0.5,
    };
    let mut mesher = Mesher::new(&c).unwrap();
    for round in 0..4 {
        let mesh = mesher.mesh();
        let balls = grow(mesher.cloud(), &mesh, params, round, &Progress::new()).unwrap();
        assert_eq!(
            balls,
            grow(mesher.cloud(), &mesh, params, round, &Progress::new()).unwrap(),
            "seeded"
        );
        assert!(!balls.is_empty(), "round {round} grew nothing");
        for ball in &balls {
            let on_surface = (0..mesh.triangle_count()).any(|t| {
                let [a, b, cc] = mesh.triangle(t);
                let n = (b - a).cross(cc - a);
                n.length() > 0.0
                    && (ball.center - a).dot(n.normalize()).abs() < 1e-3
                    && (ball.center - a).length() < (b - a).length() + (cc - a).length() + 1e-3
            });
            assert!(on_surface, "round {round}: a ball off the surface");
            assert!(ball.radius < 0.8 * 1.6);
        }
        mesher = mesher.with_added(&balls, &Progress::new()).unwrap();
        let mesh = mesher.mesh();
        assert!(mesh.is_closed(), "round {round}");
        assert_eq!(
            mesh,
            Mesher::new(mesher.cloud()).unwrap().mesh(),
            "round {round}: a batch re-meshes as meshing from scratch does"
        );
    }
}

#[test]
fn save_load_save_is_the_same_file_and_obj_loads_elsewhere() {
    let c = bumpy(FieldFunction::ModifiedWyvill);
    let text = c.to_json();
    let back = Cloud::from_json(&text, "saved").unwrap();
    assert_eq!(back, c);
    assert_eq!(back.to_json(), text);

    let mesh = Mesher::new(&c).unwrap().mesh();
    let dir = std::env::temp_dir().join(format!("clouds-obj-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let path = dir.join("cloud.obj");
    std::fs::write(&path, mesh.to_obj()).unwrap();
    let (models, _) = tobj::load_obj(&path, &tobj::LoadOptions::default()).unwrap();
    let m = &models[0].mesh;
    assert_eq!(m.positions.len(), mesh.positions.len() * 3);
    assert_eq!(m.normals.len(), mesh.normals.len() * 3);
    assert_eq!(m.indices.len(), mesh.indices.len());
    std::fs::remove_dir_all(&dir).unwrap();
}

#[test]
fn hostile_clouds_are_refused_within_bounds() {
    let many = format!(
        r#"{{"function": "wyvill", "balls": [{}]}}"#,
        vec![r#"{"center": [0, 0, 0], "radius": 1}"#; 100_001].join(",")
    );
    assert!(Cloud::from_json(&many, "many").is_err());
    // Small balls far apart need a grid past the point limit.
    let sparse = cloud(
        FieldFunction::Wyvill,
        &[
            (Vec3::ZERO, 0.01),
            (Vec3::new(1000.0, 1000.0, 1000.0), 0.01),
        ],
    );
    let mut sparse = sparse;
    sparse.grid = 512;
    assert!(Mesher::new(&sparse).is_err());
    let nan = r#"{"function": "wyvill", "balls": [{"center": [NaN, 0, 0], "radius": 1}]}"#;
    assert!(Cloud::from_json(nan, "nan").is_err());
    let huge = r#"{"function": "wyvill", "balls": [{"center": [0, 0, 0], "radius": 1e39}]}"#;
    assert!(Cloud::from_json(huge, "huge").is_err());
}

#[test]
fn a_batch_over_most_of_the_grid_refills_once_and_equals_scratch() {
    for function in FUNCTIONS {
        let start = bumpy(function);
        let mesher = Mesher::new(&start).unwrap();
        // A ball inside every ball: most chunks change, so the whole field is refilled.
        let added: Vec<Metaball> = start
            .balls
            .iter()
            .map(|b| Metaball {
                center: b.center,
                radius: b.radius * 0.5,
            })
            .collect();
        let progress = Progress::new();
        let mesher = mesher.with_added(&added, &progress).unwrap();
        assert_eq!(progress.fraction(), 1.0, "{function:?}");
        assert_eq!(
            mesher.mesh(),
            Mesher::new(mesher.cloud()).unwrap().mesh(),
            "{function:?}"
        );
    }
}

#[test]
fn stopped_work_ends_with_stopped() {
    let cloud = bumpy(FieldFunction::Wyvill);
    let progress = Progress::new();
    progress.stop();
    assert!(matches!(
        Mesher::with_progress(&cloud, &progress),
        Err(CloudError::Stopped)
    ));
    let mesher = Mesher::new(&cloud).unwrap();
    let ball = Metaball {
        center: cloud.balls[0].center,
        radius: 0.3,
    };
    assert!(matches!(
        mesher.clone().with_added(&[ball], &progress),
        Err(CloudError::Stopped)
    ));
    assert!(matches!(
        mesher.with_threshold(0.6, &progress),
        Err(CloudError::Stopped)
    ));
}
