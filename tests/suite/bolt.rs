//! The `bolt` program: JSON and OBJ for every model; bad input is an error on
//! stderr, a non-zero exit and nothing on stdout.

use crate::support;

use std::process::Output;

use serde_json::Value;
use support::bin;

fn bolt(args: &[&str]) -> Output {
    bin::run("bolt", args)
}

fn json(args: &[&str]) -> Value {
    let out = bolt(args);
    support::bin::assert_success(&out);
    serde_json::from_slice(&out.stdout).expect("valid JSON")
}

fn point(v: &Value) -> [f64; 3] {
    let a = v.as_array().unwrap();
    [
        a[0].as_f64().unwrap(),
        a[1].as_f64().unwrap(),
        a[2].as_f64().unwrap(),
    ]
}

#[test]
fn every_model_prints_json_with_the_main_channel_first() {
    for model in ["spark", "branching", "paper", "spline"] {
        let doc = json(&["--model", model, "--seed", "5"]);
        assert_eq!(doc["model"], model);
        assert_eq!(doc["seed"], 5);
        assert!(doc["params"].is_object());
        let segments = doc["segments"].as_array().unwrap();
        assert!(!segments.is_empty(), "{model}");
        let main: Vec<&Value> = segments.iter().take_while(|s| s["depth"] == 0).collect();
        assert!(
            segments[main.len()..]
                .iter()
                .all(|s| s["depth"].as_u64().unwrap() > 0),
            "{model}: depth 0 first"
        );
        for pair in main.windows(2) {
            assert_eq!(
                point(&pair[0]["end"]),
                point(&pair[1]["start"]),
                "{model}: in order"
            );
        }
        for s in segments {
            assert!(s["radius"].as_f64().unwrap() > 0.0);
        }
    }
}

#[test]
fn spark_joins_the_given_ends_and_defaults_follow_the_spec() {
    let doc = json(&[
        "--start",
        "0,1,0",
        "--end",
        "1,1,0.5",
        "--mean-length",
        "0.05",
    ]);
    let segments = doc["segments"].as_array().unwrap();
    assert_eq!(point(&segments[0]["start"]), [0.0, 1.0, 0.0]);
    assert_eq!(point(&segments.last().unwrap()["end"]), [1.0, 1.0, 0.5]);
    let defaults = json(&["--model", "branching"]);
    let p = &defaults["params"];
    assert_eq!(
        (p["max_angle"].as_f64(), p["mean_length"].as_f64()),
        (Some(60.0), Some(0.1))
    );
    assert_eq!(
        (
            p["branch_prob"].as_f64(),
            p["max_branch_angle"].as_f64(),
            p["mean_branch_length"].as_f64()
        ),
        (Some(0.1), Some(20.0), Some(0.5))
    );
}

#[test]
fn the_same_seed_prints_the_same_bolt() {
    let a = bolt(&["--model", "branching", "--seed", "9"]).stdout;
    assert_eq!(a, bolt(&["--model", "branching", "--seed", "9"]).stdout);
    assert_ne!(a, bolt(&["--model", "branching", "--seed", "10"]).stdout);
}

#[test]
fn obj_has_two_vertices_and_a_line_per_segment() {
    let out = bolt(&[
        "--model",
        "paper",
        "--sphere",
        "0,-3,0,0.5",
        "--format",
        "obj",
        "--seed",
        "2",
    ]);
    support::bin::assert_success(&out);
    let text = String::from_utf8(out.stdout).unwrap();
    let v = text.lines().filter(|l| l.starts_with("v ")).count();
    let l = text.lines().filter(|l| l.starts_with("l ")).count();
    assert!(l > 0 && v == 2 * l, "{v} vertices, {l} lines");
}

#[test]
fn a_spline_through_given_control_points() {
    let doc = json(&[
        "--model",
        "spline",
        "--control",
        "0,3,0:1,2,0.5:0,1,-0.5:0.5,0,0",
        "--order",
        "4",
    ]);
    let first = &doc["segments"][0];
    assert_eq!(point(&first["start"]), [0.0, 3.0, 0.0]);
}

#[test]
fn bad_input_is_an_error_with_nothing_on_stdout() {
    for (args, expected) in [
        (&["--model", "zap"][..], "--model"),
        (&["--start", "1,2"], "X,Y,Z"),
        (&["--start", "nan,0,0"], "finite"),
        (&["--mean-length", "-1"], "greater than 0"),
        (&["--mean-length", "0"], "greater than 0"),
        (&["--end", "0,0,0"], "same point"),
        (
            &["--model", "branching", "--branch-prob", "1.5"],
            "probability",
        ),
        (
            &["--model", "branching", "--branch-prob", "-0.1"],
            "probability",
        ),
        (&["--max-angle", "200"], "180"),
        (
            &["--model", "branching", "--max-branch-angle", "181"],
            "180",
        ),
        (
            &[
                "--model",
                "spline",
                "--control",
                "0,0,0:1,1,1",
                "--order",
                "3",
            ],
            "control points",
        ),
        (&["--mean-length", "0.00001", "--budget", "1000"], "budget"),
        (
            &[
                "--model",
                "branching",
                "--branch-prob",
                "0",
                "--branch-range",
                "3,5",
            ],
            "branches",
        ),
        (&["--format", "png"], "--format"),
        (&["--frobnicate"], "--frobnicate"),
        (&["--seed"], "a value is required"),
    ] {
        let out = bolt(args);
        let err = String::from_utf8_lossy(&out.stderr);
        assert_eq!(out.status.code(), Some(2), "{args:?}: {err}");
        assert!(out.stdout.is_empty(), "{args:?} printed to stdout");
        assert!(
            err.contains(expected),
            "{args:?}: expected {expected:?} in {err}"
        );
        assert!(!err.contains("panicked"));
    }
}

/// The names of a glTF scene's top nodes and of all its nodes.
fn gltf_names(bytes: &[u8]) -> (Vec<String>, Vec<String>) {
    let gltf = gltf::Gltf::from_slice(bytes).expect("a glTF document");
    let top = gltf
        .default_scene()
        .unwrap()
        .nodes()
        .map(|n| n.name().unwrap().to_owned())
        .collect();
    let all = gltf.nodes().map(|n| n.name().unwrap().to_owned()).collect();
    (top, all)
}

#[test]
fn glb_and_gltf_are_the_bolts_tubes() {
    let args = ["--model", "branching", "--seed", "3"];
    let glb = bolt(&[&args[..], &["--format", "glb"]].concat());
    support::bin::assert_success(&glb);
    // The same bolt, exported in-process from its JSON, gives the same bytes.
    let doc = json(&args);
    let bolt_of_json: lightning::Bolt = serde_json::from_value(serde_json::json!({
        "segments": doc["segments"]
    }))
    .unwrap();
    let mut export = export::Export::new();
    export
        .bolt("bolt", &bolt_of_json, &export::BoltStyle::default())
        .unwrap();
    assert_eq!(glb.stdout, export.finish(export::Format::Glb).unwrap());
    let (top, all) = gltf_names(&glb.stdout);
    assert_eq!(top, ["bolt"]);
    assert_eq!(all, ["bolt channel", "bolt"]);

    let dir = std::env::temp_dir().join(format!("frankenlab-bolt-gltf-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let file = dir.join("b.gltf");
    let out = bolt(
        &[
            &args[..],
            &[
                "--glow-shell",
                "--lines",
                "--growth-animation",
                "2",
                "--out",
                file.to_str().unwrap(),
            ],
        ]
        .concat(),
    );
    support::bin::assert_success(&out);
    assert!(out.stdout.is_empty());
    let text = std::fs::read(&file).unwrap();
    assert_eq!(text[0], b'{', "JSON glTF from the .gltf extension");
    let gltf = gltf::Gltf::from_slice(&text).unwrap();
    assert_eq!(gltf.animations().count(), 1);
    assert!(gltf.nodes().any(|n| n.name() == Some("bolt lines")));
    assert!(gltf.nodes().any(|n| n.name() == Some("bolt glow 0")));
    std::fs::remove_dir_all(&dir).unwrap();
}

#[test]
fn bad_gltf_requests_are_refused_and_write_nothing() {
    let dir = std::env::temp_dir().join(format!("frankenlab-bolt-gltf-bad-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let obj = dir.join("x.obj");
    let glb = dir.join("x.glb");
    for (args, code) in [
        (vec!["--format", "glb", "--out", obj.to_str().unwrap()], 2),
        (
            vec![
                "--format",
                "glb",
                "--sides",
                "2",
                "--out",
                glb.to_str().unwrap(),
            ],
            2,
        ),
        (
            vec![
                "--format",
                "glb",
                "--sides",
                "65",
                "--out",
                glb.to_str().unwrap(),
            ],
            2,
        ),
        (
            vec!["--growth-animation", "-1", "--out", glb.to_str().unwrap()],
            2,
        ),
        (vec!["--out", "/nonexistent-folder/x.glb"], 1),
    ] {
        let out = bolt(&args);
        let err = String::from_utf8_lossy(&out.stderr);
        assert_eq!(out.status.code(), Some(code), "{args:?}: {err}");
        assert!(
            err.starts_with("bolt: ") || err.starts_with("error: "),
            "{err}"
        );
        assert!(out.stdout.is_empty());
    }
    assert_eq!(
        std::fs::read_dir(&dir).unwrap().count(),
        0,
        "nothing written"
    );
    std::fs::remove_dir_all(&dir).unwrap();
}

#[test]
fn dbm_bolts_grow_around_obstacles_to_their_target_and_bad_scenes_exit_2() {
    let args = [
        "--model",
        "dbm",
        "--start",
        "0,2,0",
        "--grid",
        "32",
        "--obstacle",
        "sphere:0,1,0,0.4",
        "--seed",
        "4",
    ];
    let doc = json(&args);
    assert_eq!(doc["model"], "dbm");
    assert_eq!(doc["params"]["grid"], 32);
    let segments = doc["segments"].as_array().unwrap();
    assert_eq!(point(&segments[0]["start"]), [0.0, 2.0, 0.0]);
    let main: Vec<&Value> = segments.iter().take_while(|s| s["depth"] == 0).collect();
    assert_eq!(point(&main.last().unwrap()["end"])[1], 0.0, "on the ground");
    for s in segments {
        for end in ["start", "end"] {
            let [x, y, z] = point(&s[end]);
            let d = (x * x + (y - 1.0) * (y - 1.0) + z * z).sqrt();
            assert!(d > 0.4, "outside the obstacle: {d}");
        }
    }
    assert_eq!(doc, json(&args), "the same seed, the same bolt");
    for bad in [
        vec!["--model", "dbm", "--grid", "300"],
        vec!["--model", "dbm", "--eta", "-1"],
        vec!["--model", "dbm", "--target", "cone:1,2"],
        vec![
            "--model",
            "dbm",
            "--start",
            "0,1,0",
            "--obstacle",
            "sphere:0,1,0,0.5",
        ],
        vec![
            "--model",
            "dbm",
            "--start",
            "0,2,0",
            "--obstacle",
            "box:-9,0.5,-9,9,0.8,9",
        ],
    ] {
        let out = bolt(&bad);
        assert_eq!(out.status.code(), Some(2), "{bad:?}");
        assert!(out.stdout.is_empty());
        assert!(!out.stderr.is_empty());
    }
}
