//! storm's spline mode as a program: a scripted editing session (points added, one
//! Shift-dragged in depth, the order raised, saved, reseeded and loaded), checked
//! through the saved storm file and the frames; strikes to the ground and between
//! clouds; the storm, spline and bolt files' round trips; and bad input.

use std::path::{Path, PathBuf};

use frankenlab::logic::camera::{CameraRig, CameraView};
use frankenlab::programs::storm::document::StormDocument;
use frankenlab::programs::storm::strike::GROUND_Y;
use glam::{Vec2, Vec3};

use crate::support;

fn storm(args: &[&str]) -> std::process::Output {
    support::bin::run("storm", args)
}

fn arg(p: &Path) -> &str {
    p.to_str().unwrap()
}

fn load(path: &Path) -> StormDocument {
    StormDocument::parse(&std::fs::read_to_string(path).unwrap(), "saved").unwrap()
}

fn frame(dir: &Path, k: u32) -> image::RgbaImage {
    image::open(dir.join(format!("storm-{k:04}.png")))
        .unwrap()
        .to_rgba8()
}

const SIZE: (u32, u32) = (320, 240);

/// The editing session: N starts a spline in the sky left of the cloud, two clicks
/// add points after the selected one, a Shift drag moves the last added one away
/// along the view axis, + raises the order, Tab leaves the point, F5 saves, R draws a
/// new seed and F9 loads the save back. Frame k is at time k / 10.
const SESSION: &str = "\
0.05 move 30 40
0.05 key N
0.15 move 50 90
0.15 button left down
0.15 button left up
0.25 move 40 140
0.25 button left down
0.25 button left up
0.35 down Shift
0.35 button left down
0.35 move 40 110
0.36 move 40 80
0.37 button left up
0.37 up Shift
0.45 key Plus
0.55 key Tab
0.55 key F5
0.65 key R
0.75 key F9
";

fn session(name: &str) -> (PathBuf, PathBuf) {
    let dir = support::temp_dir(name);
    let script = dir.join("session.txt");
    std::fs::write(&script, SESSION).unwrap();
    let saved = dir.join("storm.json");
    let out = storm(&[
        "--headless",
        "--mode",
        "spline",
        "--size",
        &format!("{}x{}", SIZE.0, SIZE.1),
        "--frames",
        "9",
        "--fps",
        "10",
        "--script",
        arg(&script),
        "--save",
        arg(&saved),
        "--out",
        arg(&dir),
    ]);
    support::bin::assert_success(&out);
    let said = support::bin::stderr(&out);
    assert!(said.contains("storm: saved") && said.contains("loaded 1 clouds and 1 splines"));
    (dir, saved)
}

/// Where `p` falls in the frame of `camera`.
fn pixel(view: &CameraView, p: Vec3) -> Vec2 {
    let ndc = view.view_proj().project_point3(p);
    Vec2::new(
        (ndc.x + 1.0) * 0.5 * SIZE.0 as f32,
        (ndc.y + 1.0) * 0.5 * SIZE.1 as f32,
    )
}

fn distance_to_polyline(p: Vec2, line: &[Vec2]) -> f32 {
    line.windows(2)
        .map(|w| {
            let (a, b) = (w[0], w[1]);
            let t = ((p - a).dot(b - a) / (b - a).length_squared().max(1e-9)).clamp(0.0, 1.0);
            p.distance(a + (b - a) * t)
        })
        .fold(f32::INFINITY, f32::min)
}

#[test]
fn a_scripted_session_edits_in_depth_saves_and_loads() {
    if !support::vulkan_available() {
        return;
    }
    let (dir, saved) = session("spline-session");
    let storm = load(&saved);
    assert_eq!(storm.splines.len(), 1);
    let spline = &storm.splines[0];
    assert_eq!(
        (spline.order, spline.control.len()),
        (4, 5),
        "+ raised the order"
    );
    let camera = storm.camera.unwrap();
    let forward = (camera.target - camera.eye).normalize();
    let depth = |p: Vec3| (p - camera.eye).dot(forward);
    // The points in order: the stroke's top, the two clicked, the stroke's rest.
    let (top, dragged) = (spline.control[0], spline.control[2]);
    assert!(
        depth(dragged) > depth(top) + 2.0,
        "the Shift drag moved the point away: {} against {}",
        depth(dragged),
        depth(top)
    );
    assert_eq!(
        storm.bolts[0],
        spline.bolt().unwrap(),
        "the bolt follows the spline"
    );

    // The frames: before N the sky is empty; after the edits the bolt's channel (near
    // white where the sky was) lies along the spline's curve, as the camera sees it.
    let (before, edited) = (frame(&dir, 0), frame(&dir, 6));
    let view = CameraView::of(&CameraRig::new(camera.spherical()), SIZE.0, SIZE.1);
    let curve: Vec<Vec2> = spline
        .curve()
        .unwrap()
        .iter()
        .map(|&p| pixel(&view, p))
        .collect();
    let white = |p: &image::Rgba<u8>| p[0] > 215 && p[1] > 215 && p[2] > 215;
    let mut lit = Vec::new();
    for (x, y, p) in edited.enumerate_pixels() {
        if white(p) && !white(before.get_pixel(x, y)) {
            lit.push(Vec2::new(x as f32 + 0.5, y as f32 + 0.5));
        }
    }
    assert!(lit.len() > 30, "the bolt shows: {} pixels", lit.len());
    // Along the curve the channel is never far; the branches stray, but not far.
    let covered = curve
        .iter()
        .filter(|&&c| lit.iter().any(|p| p.distance(c) < 10.0))
        .count();
    assert!(
        covered * 10 >= curve.len() * 8,
        "{covered} of {} curve samples have the bolt within 10 pixels",
        curve.len()
    );
    let stray = lit
        .iter()
        .filter(|&&p| distance_to_polyline(p, &curve) > 80.0)
        .count();
    assert_eq!(stray, 0, "bolt pixels far from the spline");
    assert_ne!(frame(&dir, 7), edited, "R drew a new seed");
    assert_eq!(frame(&dir, 8), edited, "F9 loads what F5 saved");
    std::fs::remove_dir_all(&dir).unwrap();
}

#[test]
fn strikes_go_to_the_ground_and_between_clouds_and_round_trip() {
    if !support::vulkan_available() {
        return;
    }
    let dir = support::temp_dir("spline-strikes");
    let ground = dir.join("ground.json");
    let out = storm(&[
        "--headless",
        "--mode",
        "spline",
        "--strike",
        "ground",
        "--seed",
        "3",
        "--size",
        "64x48",
        "--save",
        arg(&ground),
        "--out",
        arg(&dir),
    ]);
    support::bin::assert_success(&out);
    let twice = dir.join("twice");
    let out = storm(&[
        "--headless",
        "--mode",
        "spline",
        "--strike",
        "ground",
        "--seed",
        "3",
        "--size",
        "64x48",
        "--out",
        arg(&twice),
    ]);
    support::bin::assert_success(&out);
    assert_eq!(
        std::fs::read(dir.join("storm-0000.png")).unwrap(),
        std::fs::read(twice.join("storm-0000.png")).unwrap(),
        "the same seed, time and size give the same image"
    );
    let first = load(&ground);
    let end = *first.splines[0].control.last().unwrap();
    assert_eq!(end.y, GROUND_Y, "a ground strike ends on the ground");
    let start = first.splines[0].control[0];
    assert!(first.clouds[0].field(start) > first.clouds[0].threshold());

    // Two clouds from the first one, the second moved aside: cloud to cloud.
    let mut far = first.clouds[0].clone();
    for ball in &mut far.balls {
        ball.center += Vec3::new(7.0, 1.0, -1.5);
    }
    let (a, b) = (dir.join("a.json"), dir.join("b.json"));
    std::fs::write(&a, first.clouds[0].to_json()).unwrap();
    std::fs::write(&b, far.to_json()).unwrap();
    let pair = dir.join("pair.json");
    let bolts = dir.join("bolts");
    let out = storm(&[
        "--headless",
        "--mode",
        "spline",
        "--cloud",
        arg(&a),
        "--cloud",
        arg(&b),
        "--strike",
        "cloud",
        "--size",
        "64x48",
        "--save",
        arg(&pair),
        "--export-bolts",
        arg(&bolts),
        "--out",
        arg(&dir),
    ]);
    support::bin::assert_success(&out);
    let pair_storm = load(&pair);
    let end = *pair_storm.splines[0].control.last().unwrap();
    assert!(
        (far.field(end) - far.threshold()).abs() < 1e-3,
        "a cloud-to-cloud strike ends on the target's surface"
    );

    // Round trips: the storm file, the spline alone, the exported bolt.
    let again = dir.join("again.json");
    let out = storm(&[
        "--headless",
        "--storm",
        arg(&pair),
        "--size",
        "64x48",
        "--save",
        arg(&again),
        "--out",
        arg(&dir),
    ]);
    support::bin::assert_success(&out);
    assert_eq!(
        std::fs::read_to_string(&pair).unwrap(),
        std::fs::read_to_string(&again).unwrap()
    );
    let spline = dir.join("spline.json");
    std::fs::write(&spline, pair_storm.splines[0].to_json()).unwrap();
    let rebuilt = dir.join("rebuilt.json");
    let out = storm(&[
        "--headless",
        "--cloud",
        arg(&a),
        "--cloud",
        arg(&b),
        "--spline",
        arg(&spline),
        "--size",
        "64x48",
        "--save",
        arg(&rebuilt),
        "--out",
        arg(&dir),
    ]);
    support::bin::assert_success(&out);
    let rebuilt = load(&rebuilt);
    assert_eq!(
        (&rebuilt.splines, &rebuilt.bolts),
        (&pair_storm.splines, &pair_storm.bolts)
    );
    let exported = bolts.join("bolt-1.json");
    let cut =
        lightning::document::BoltDocument::parse(&std::fs::read_to_string(&exported).unwrap())
            .unwrap();
    assert_eq!(cut.bolt(), pair_storm.bolts[0]);
    let traced = dir.join("traced.png");
    let out = support::bin::run(
        "raytrace",
        &[
            "--bolt",
            arg(&exported),
            "--size",
            "48x32",
            "--out",
            arg(&traced),
        ],
    );
    support::bin::assert_success(&out);
    std::fs::remove_dir_all(&dir).unwrap();
}

/// A strike grown by DBM, headless with `--strike-model dbm` and in a script with D:
/// from inside the first cloud to the ground, kept in the storm file as it grew, and
/// exported with the splines' bolts.
#[test]
fn dbm_strikes_grow_from_the_cloud_and_are_kept_in_the_storm_file() {
    if !support::vulkan_available() {
        return;
    }
    let dir = support::temp_dir("spline-dbm");
    let saved = dir.join("dbm.json");
    let bolts = dir.join("bolts");
    let script = dir.join("d.txt");
    std::fs::write(&script, "0.05 key D\n").unwrap();
    let out = storm(&[
        "--headless",
        "--mode",
        "spline",
        "--strike",
        "ground",
        "--strike-model",
        "dbm",
        "--seed",
        "2",
        "--size",
        "64x48",
        "--frames",
        "2",
        "--fps",
        "10",
        "--script",
        arg(&script),
        "--save",
        arg(&saved),
        "--export-bolts",
        arg(&bolts),
        "--out",
        arg(&dir),
    ]);
    support::bin::assert_success(&out);
    let first = load(&saved);
    assert_eq!(
        (first.splines.len(), first.strikes.len()),
        (0, 1),
        "--save is written before D"
    );
    let strike = first.strikes[0].bolt();
    assert_eq!(first.strikes[0].model.as_deref(), Some("dbm"));
    let main = strike.main_channel();
    assert!(first.clouds[0].field(main[0].start) > first.clouds[0].threshold());
    assert!(
        (main.last().unwrap().end.y - GROUND_Y).abs() < 1e-3,
        "it strikes the ground"
    );
    let exported = std::fs::read_to_string(bolts.join("bolt-1.json")).unwrap();
    assert_eq!(
        lightning::document::BoltDocument::parse(&exported)
            .unwrap()
            .bolt(),
        strike
    );
    assert_ne!(frame(&dir, 0), frame(&dir, 1), "D grew a second strike");
    let again = dir.join("again.json");
    let out = storm(&[
        "--headless",
        "--storm",
        arg(&saved),
        "--size",
        "64x48",
        "--save",
        arg(&again),
        "--out",
        arg(&dir),
    ]);
    support::bin::assert_success(&out);
    assert_eq!(
        std::fs::read_to_string(&saved).unwrap(),
        std::fs::read_to_string(&again).unwrap(),
        "strikes are kept as they grew"
    );
    std::fs::remove_dir_all(&dir).unwrap();
}

/// Each spline's bolt is drawn in its own colours: a red one left of the cloud and a
/// green one right of it (the cloud mode, with no handles over them).
#[test]
fn each_spline_has_its_own_colours() {
    if !support::vulkan_available() {
        return;
    }
    let dir = support::temp_dir("spline-colours");
    let spline = |x: f32, name: &str, rgb: [f32; 3]| {
        let path = dir.join(name);
        let text = format!(
            r#"{{"order": 2, "resolution": 8, "control": [[{x}, 2, 0], [{x}, -3, 0]],
                 "colors": {{"channel": {rgb:?}, "glow": {rgb:?}}}}}"#
        );
        std::fs::write(&path, text).unwrap();
        path
    };
    let (red, green) = (
        spline(-4.0, "red.json", [1.0, 0.0, 0.0]),
        spline(4.0, "green.json", [0.0, 1.0, 0.0]),
    );
    let out = storm(&[
        "--headless",
        "--spline",
        arg(&red),
        "--spline",
        arg(&green),
        "--size",
        "320x180",
        "--out",
        arg(&dir),
    ]);
    support::bin::assert_success(&out);
    let image = frame(&dir, 0);
    let count = |half: std::ops::Range<u32>, hue: fn(&image::Rgba<u8>) -> bool| {
        image
            .enumerate_pixels()
            .filter(|(x, _, p)| half.contains(x) && hue(p))
            .count()
    };
    let reddish = |p: &image::Rgba<u8>| i32::from(p[0]) > i32::from(p[1]) + 60;
    let greenish = |p: &image::Rgba<u8>| i32::from(p[1]) > i32::from(p[0]) + 60 && p[1] > 200;
    // The outer thirds: the axes and the cloud (lit by both) are in the middle.
    let (left, right) = (0..110, 210..320);
    assert!(
        count(left.clone(), reddish) > 20,
        "the red bolt on the left"
    );
    assert!(
        count(right.clone(), greenish) > 20,
        "the green bolt on the right"
    );
    assert_eq!(count(left, greenish), 0, "no green on the left");
    assert_eq!(count(right, reddish), 0, "no red on the right");
    std::fs::remove_dir_all(&dir).unwrap();
}

#[test]
fn bad_splines_storms_and_strikes_are_refused_and_nothing_is_written() {
    let dir = support::temp_dir("spline-bad");
    let cloud = r#"{"function": "wyvill", "balls": [{"center": [0, 0, 0], "radius": 1}]}"#;
    let spline = |order: &str, resolution: &str, control: &str| {
        format!(r#"{{"order": {order}, "resolution": {resolution}, "control": {control}}}"#)
    };
    let four = "[[0, 3, 0], [1, 2, 0], [0, 1, 1], [0, 0, 0]]";
    let good = spline("3", "16", four);
    let storm_with =
        |bolts: &str| format!(r#"{{"clouds": [{cloud}], "splines": [{good}], "bolts": {bolts}}}"#);
    let spline_cases = [
        (
            "few.json",
            spline("4", "16", "[[0, 3, 0], [1, 2, 0], [0, 0, 0]]"),
            "at least 4 control points",
        ),
        (
            "order0.json",
            spline("0", "16", four),
            "order must be at least 2",
        ),
        (
            "order99.json",
            spline("99", "16", four),
            "order must be at most 8",
        ),
        (
            "res0.json",
            spline("3", "0", four),
            "resolution must be at least 1",
        ),
        (
            "res-huge.json",
            spline("3", "1000000000", four),
            "at most 20000",
        ),
        (
            "huge.json",
            spline("3", "16", "[[0, 3, 0], [1e30, 2, 0], [0, 1, 1], [0, 0, 0]]"),
            "control point",
        ),
        (
            "nan.json",
            spline("3", "16", "[[0, 3, 0], [NaN, 2, 0], [0, 1, 1], [0, 0, 0]]"),
            "not a spline",
        ),
        (
            "unknown.json",
            good.replace("\"order\"", "\"colour\": 1, \"order\""),
            "unknown field `colour`",
        ),
        ("text.json", "lightning!".to_string(), "not a spline"),
    ];
    let saved = dir.join("never.json");
    let frames = dir.join("frames");
    for (name, text, says) in &spline_cases {
        let path = dir.join(name);
        std::fs::write(&path, text).unwrap();
        let out = storm(&[
            "--headless",
            "--spline",
            arg(&path),
            "--save",
            arg(&saved),
            "--out",
            arg(&frames),
        ]);
        let err = support::bin::stderr(&out);
        assert_eq!(out.status.code(), Some(2), "{name}: {err}");
        assert!(err.contains(says), "{name}: {err}");
    }
    let bolt = r#"[{"segments": [{"start": [0, 3, 0], "end": [0, 0, 0]}]}]"#;
    let storm_cases = [
        (
            "mismatch.json",
            storm_with(bolt),
            "bolts[0] is not the bolt",
        ),
        ("count.json", storm_with("[]"), "0 bolts for 1 splines"),
        (
            "weather.json",
            format!(r#"{{"clouds": [{cloud}], "weather": 1}}"#),
            "unknown field `weather`",
        ),
        (
            "none.json",
            r#"{"clouds": []}"#.to_string(),
            "at least one cloud",
        ),
        ("text.json", "storm!".to_string(), "not a storm file"),
    ];
    for (name, text, says) in &storm_cases {
        let path = dir.join(name);
        std::fs::write(&path, text).unwrap();
        let out = storm(&[
            "--headless",
            "--storm",
            arg(&path),
            "--save",
            arg(&saved),
            "--out",
            arg(&frames),
        ]);
        let err = support::bin::stderr(&out);
        assert_eq!(out.status.code(), Some(2), "{name}: {err}");
        assert!(err.contains(says), "{name}: {err}");
    }
    let thin = dir.join("thin.json");
    std::fs::write(
        &thin,
        cloud.replace("\"balls\"", "\"threshold\": 50, \"balls\""),
    )
    .unwrap();
    let one = dir.join("one.json");
    std::fs::write(&one, cloud).unwrap();
    for (args, says) in [
        (
            vec!["--cloud", arg(&thin), "--strike", "ground"],
            "has no inside",
        ),
        (
            vec!["--cloud", arg(&one), "--strike", "cloud"],
            "give two clouds",
        ),
        (vec!["--strike", "sideways"], "invalid value 'sideways'"),
        (
            vec![
                "--cloud",
                arg(&thin),
                "--strike",
                "ground",
                "--strike-model",
                "dbm",
            ],
            "has no inside",
        ),
    ] {
        let mut all = vec!["--headless", "--save", arg(&saved), "--out", arg(&frames)];
        all.extend(args);
        let out = storm(&all);
        let err = support::bin::stderr(&out);
        assert_eq!(out.status.code(), Some(2), "{all:?}: {err}");
        assert!(err.contains(says), "{all:?}: {err}");
    }
    assert!(!saved.exists() && !frames.exists(), "nothing was written");
    std::fs::remove_dir_all(&dir).unwrap();
}
