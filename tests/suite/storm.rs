//! storm's cloud mode as a program: headless frames before and after growth rounds,
//! the keys that edit the cloud, save and export, and hostile cloud files.

use crate::support;

use std::process::{Command, Output};

use frankenlab::programs::storm::Storm;
use frankenlab::programs::storm::document::StormDocument;

fn storm(args: &[&str]) -> Output {
    support::bin::run("storm", args)
}

fn white_share(image: &image::RgbaImage) -> f64 {
    let white = image
        .pixels()
        .filter(|p| p[0] > 170 && p[1] > 170 && p[2] > 170)
        .count();
    white as f64 / f64::from(image.width() * image.height())
}

#[test]
fn a_cloud_before_and_after_growth_and_the_keys_that_edit_it() {
    if !support::vulkan_available() {
        return;
    }
    let options = support::headless(320, 180);
    let before = support::render(support::program::<Storm>(0), &options).remove(0);
    before
        .save(support::output_dir().join("storm-before.png"))
        .unwrap();
    let share = white_share(&before);
    assert!(share > 0.05, "the cloud shows: {share}");

    let mut options = support::headless(320, 180);
    options.frames = Some(3);
    options.fps = 10.0;
    let script = "0.05 key J\n0.05 key J\n0.15 key T";
    let frames = support::render_script(support::program::<Storm>(0), &options, script);
    frames[1]
        .save(support::output_dir().join("storm-grown.png"))
        .unwrap();
    assert!(
        white_share(&frames[1]) > share,
        "two growth rounds make the cloud bigger"
    );
    assert!(
        white_share(&frames[2]) < white_share(&frames[1]),
        "T raises the threshold: the cloud shrinks at once"
    );
}

#[test]
fn save_load_save_and_export() {
    if !support::vulkan_available() {
        return;
    }
    let dir = support::temp_dir("storm-files");
    let first = dir.join("first.json");
    let second = dir.join("second.json");
    let obj = dir.join("cloud.obj");
    let out = storm(&[
        "--headless",
        "--size",
        "64x48",
        "--grow",
        "2",
        "--save",
        first.to_str().unwrap(),
        "--export-obj",
        obj.to_str().unwrap(),
        "--out",
        dir.to_str().unwrap(),
    ]);
    support::bin::assert_success(&out);
    let out = storm(&[
        "--headless",
        "--size",
        "64x48",
        "--storm",
        first.to_str().unwrap(),
        "--save",
        second.to_str().unwrap(),
        "--out",
        dir.to_str().unwrap(),
    ]);
    support::bin::assert_success(&out);
    assert_eq!(
        std::fs::read_to_string(&first).unwrap(),
        std::fs::read_to_string(&second).unwrap()
    );
    let text = std::fs::read_to_string(&obj).unwrap();
    let v = text.lines().filter(|l| l.starts_with("v ")).count();
    let vn = text.lines().filter(|l| l.starts_with("vn ")).count();
    let f = text.lines().filter(|l| l.starts_with("f ")).count();
    assert!(
        v > 100 && v == vn && f > v,
        "{v} vertices, {vn} normals, {f} faces"
    );
    std::fs::remove_dir_all(&dir).unwrap();
}

/// The radii of the first cloud's balls in the storm file at `path`.
fn balls(path: &std::path::Path) -> Vec<f32> {
    let text = std::fs::read_to_string(path).unwrap();
    let storm = StormDocument::parse(&text, "saved").unwrap();
    storm.clouds[0].balls.iter().map(|b| b.radius).collect()
}

fn frame(dir: &std::path::Path, k: u32) -> image::RgbaImage {
    image::open(dir.join(format!("storm-{k:04}.png")))
        .unwrap()
        .to_rgba8()
}

/// Scripted mouse and keys, headless: a click in the sky beside the cloud places a
/// ball there, + grows it, F5 saves; then a right click on it selects it, Delete
/// removes it, U undoes and F9 loads.
#[test]
fn the_mouse_places_and_selects_balls_and_undo_save_and_load_work() {
    if !support::vulkan_available() {
        return;
    }
    let dir = support::temp_dir("storm-edit");
    let saved = dir.join("edited.json");
    let script = dir.join("place.txt");
    std::fs::write(
        &script,
        "0.05 move 250 40\n0.05 button left down\n0.05 button left up\n0.15 key Plus\n0.25 key F5\n",
    )
    .unwrap();
    let out = storm(&[
        "--headless",
        "--size",
        "320x180",
        "--frames",
        "4",
        "--fps",
        "10",
        "--script",
        script.to_str().unwrap(),
        "--save",
        saved.to_str().unwrap(),
        "--out",
        dir.to_str().unwrap(),
    ]);
    let stderr = String::from_utf8_lossy(&out.stderr);
    support::bin::assert_success(&out);
    assert!(stderr.contains("storm: saved"), "{stderr}");
    let radii = balls(&saved);
    assert_eq!(
        radii.len(),
        8,
        "the default cloud's 7 balls and the placed one"
    );
    let first: Vec<f32> = balls(&saved)[..7].to_vec();
    let mean = first.iter().sum::<f32>() / 7.0;
    assert!((radii[7] - 0.6 * mean * frankenlab::programs::storm::RESIZE_STEP).abs() < 1e-4);
    assert!(frame(&dir, 0) != frame(&dir, 1), "the placed ball shows");

    // Reloaded, in the saved view: the placed ball is where it was clicked.
    let look = storm(&[
        "--headless",
        "--size",
        "320x180",
        "--storm",
        saved.to_str().unwrap(),
        "--out",
        dir.to_str().unwrap(),
    ]);
    support::bin::assert_success(&look);
    let p = frame(&dir, 0).get_pixel(250, 40).0;
    assert!(
        p[0] > 170 && p[1] > 170 && p[2] > 170,
        "the ball in the saved view: {p:?}"
    );
    let (x, y) = (250, 40);
    std::fs::write(
        &script,
        format!(
            "0.05 move {x} {y}\n0.05 button right down\n0.05 button right up\n0.15 key Delete\n\
         0.25 key F5\n0.35 key U\n0.45 key F9\n"
        ),
    )
    .unwrap();
    let out = storm(&[
        "--headless",
        "--size",
        "320x180",
        "--frames",
        "6",
        "--fps",
        "10",
        "--script",
        script.to_str().unwrap(),
        "--storm",
        saved.to_str().unwrap(),
        "--save",
        saved.to_str().unwrap(),
        "--out",
        dir.to_str().unwrap(),
    ]);
    support::bin::assert_success(&out);
    assert_eq!(
        balls(&saved).len(),
        7,
        "the selected ball was deleted before F5"
    );
    let (deleted, undone, loaded) = (frame(&dir, 2), frame(&dir, 4), frame(&dir, 5));
    assert!(deleted != undone, "U brings the ball back");
    assert!(deleted == loaded, "F9 loads what F5 saved");
    std::fs::remove_dir_all(&dir).unwrap();
}

#[test]
fn hostile_cloud_files_and_modes_are_refused() {
    let dir = support::temp_dir("storm-bad");
    for (name, text) in [
        (
            "nan.json",
            r#"{"function": "wyvill", "balls": [{"center": [NaN, 0, 0], "radius": 1}]}"#,
        ),
        (
            "negative.json",
            r#"{"function": "wyvill", "balls": [{"center": [0, 0, 0], "radius": -1}]}"#,
        ),
        (
            "grid.json",
            r#"{"function": "wyvill", "grid": 1000000000, "balls": []}"#,
        ),
        ("function.json", r#"{"function": "cubic", "balls": []}"#),
        (
            "truncated.json",
            r#"{"function": "wyvill", "balls": [{"center": [0, 0"#,
        ),
    ] {
        let path = dir.join(name);
        std::fs::write(&path, text).unwrap();
        let out = storm(&[
            "--headless",
            "--cloud",
            path.to_str().unwrap(),
            "--out",
            dir.to_str().unwrap(),
        ]);
        let err = String::from_utf8_lossy(&out.stderr);
        assert_eq!(out.status.code(), Some(2), "{name}: {err}");
        assert!(
            err.contains(name) || err.contains("ball 0") || err.contains("grid"),
            "{name}: {err}"
        );
    }
    // Forty clouds of a 300-point grid each (5.2 GB once meshed), and 65 small ones:
    // refused before any is meshed.
    let big =
        r#"{"function": "wyvill", "grid": 300, "balls": [{"center": [0, 0, 0], "radius": 1}]}"#;
    let small =
        r#"{"function": "wyvill", "grid": 8, "balls": [{"center": [0, 0, 0], "radius": 1}]}"#;
    for (name, cloud, count) in [("forty.json", big, 40), ("many.json", small, 65)] {
        let path = dir.join(name);
        let clouds = vec![cloud; count].join(",");
        std::fs::write(&path, format!(r#"{{"clouds": [{clouds}]}}"#)).unwrap();
        let started = std::time::Instant::now();
        let out = storm(&[
            "--headless",
            "--storm",
            path.to_str().unwrap(),
            "--out",
            dir.to_str().unwrap(),
        ]);
        let err = String::from_utf8_lossy(&out.stderr);
        assert_eq!(out.status.code(), Some(2), "{name}: {err}");
        assert!(err.contains("a storm holds at most"), "{name}: {err}");
        assert!(
            started.elapsed().as_secs() < 30,
            "{name}: refused before meshing"
        );
    }
    // A storm file given as a cloud, and a cloud file as a storm: each says what it
    // is and which flag loads it.
    let (storm_file, cloud_file) = (dir.join("storm.json"), dir.join("cloud.json"));
    let cloud = r#"{"function": "wyvill", "balls": [{"center": [0, 0, 0], "radius": 1}]}"#;
    std::fs::write(&cloud_file, cloud).unwrap();
    std::fs::write(&storm_file, format!(r#"{{"clouds": [{cloud}]}}"#)).unwrap();
    for (flag, file, says) in [
        ("--cloud", &storm_file, "is a storm file"),
        ("--storm", &cloud_file, "is a cloud file"),
    ] {
        let out = storm(&[
            "--headless",
            flag,
            file.to_str().unwrap(),
            "--out",
            dir.to_str().unwrap(),
        ]);
        let err = String::from_utf8_lossy(&out.stderr);
        assert_eq!(out.status.code(), Some(2), "{flag}: {err}");
        let other = if flag == "--cloud" {
            "--storm"
        } else {
            "--cloud"
        };
        assert!(err.contains(says) && err.contains(other), "{flag}: {err}");
    }
    let out = storm(&[
        "--headless",
        "--mode",
        "lightning",
        "--out",
        dir.to_str().unwrap(),
    ]);
    assert_eq!(out.status.code(), Some(2));
    assert!(String::from_utf8_lossy(&out.stderr).contains("invalid value 'lightning' for '--mode"));
    let pngs = std::fs::read_dir(&dir)
        .unwrap()
        .filter(|e| {
            e.as_ref()
                .unwrap()
                .path()
                .extension()
                .is_some_and(|x| x == "png")
        })
        .count();
    assert_eq!(pngs, 0, "nothing rendered");
    std::fs::remove_dir_all(&dir).unwrap();
}

/// `--export-gltf` writes the clouds and `--bolt` bolts as one scene of named nodes;
/// a write that fails is a runtime error (exit 1), a bad name bad input (exit 2), and
/// neither leaves a file or renders a frame.
#[test]
fn clouds_and_bolts_export_to_one_gltf_scene() {
    if !support::vulkan_available() {
        return;
    }
    let dir = support::temp_dir("storm-gltf");
    let bolt = dir.join("strike.json");
    let made = Command::new(env!("CARGO_BIN_EXE_bolt"))
        .args([
            "--model",
            "paper",
            "--start",
            "0,-0.5,0",
            "--end",
            "0.4,-4,0.2",
        ])
        .args(["--seed", "2", "--out", bolt.to_str().unwrap()])
        .output()
        .unwrap();
    support::bin::assert_success(&made);
    let path = dir.join("storm.glb");
    let out = storm(&[
        "--headless",
        "--size",
        "96x64",
        "--bolt",
        bolt.to_str().unwrap(),
        "--bolt",
        bolt.to_str().unwrap(),
        "--export-gltf",
        path.to_str().unwrap(),
        "--out",
        dir.to_str().unwrap(),
    ]);
    support::bin::assert_success(&out);
    let gltf = gltf::Gltf::from_slice(&std::fs::read(&path).unwrap()).unwrap();
    let top = support::gltf_top_names(&gltf);
    assert_eq!(top, ["cloud 1", "bolt 1", "bolt 2"]);
    let cloud = gltf.nodes().find(|n| n.name() == Some("cloud 1")).unwrap();
    let triangles = cloud
        .mesh()
        .unwrap()
        .primitives()
        .next()
        .unwrap()
        .indices()
        .unwrap()
        .count()
        / 3;
    let default = support::program::<Storm>(0);
    assert_eq!(triangles, default.mesh().triangle_count());
    // The bolts are drawn among the clouds: the frame differs from the bolt-less one
    // where their near-white lines are.
    let plain = dir.join("plain");
    let out = storm(&[
        "--headless",
        "--size",
        "96x64",
        "--out",
        plain.to_str().unwrap(),
    ]);
    support::bin::assert_success(&out);
    let frame = image::open(dir.join("storm-0000.png")).unwrap().to_rgba8();
    let without = image::open(plain.join("storm-0000.png"))
        .unwrap()
        .to_rgba8();
    let drawn: Vec<_> = frame
        .pixels()
        .zip(without.pixels())
        .filter(|(a, b)| a != b)
        .map(|(a, _)| *a)
        .collect();
    assert!(drawn.len() > 20, "{} pixels show the bolts", drawn.len());
    assert!(drawn.iter().all(|p| p[2] > 150), "the lines are pale");

    let frames = dir.join("frames");
    // A full device or a folder in the way cannot be written (exit 1); a name that is
    // not .glb or .gltf is bad input (exit 2).
    std::fs::create_dir(dir.join("folder.glb")).unwrap();
    for (target, code) in [("/dev/full", 1), ("folder.glb", 1), ("storm.obj", 2)] {
        let target = dir.join(target).to_str().unwrap().to_owned();
        let out = storm(&[
            "--headless",
            "--size",
            "32x24",
            "--export-gltf",
            &target,
            "--out",
            frames.to_str().unwrap(),
        ]);
        let err = String::from_utf8_lossy(&out.stderr);
        assert_eq!(out.status.code(), Some(code), "{target}: {err}");
        assert!(!frames.exists(), "{target}: no frame rendered");
    }
    assert!(!dir.join("storm.obj").exists());
    std::fs::remove_dir_all(&dir).unwrap();
}
