//! storm's render mode lit by its bolts: at night a bolt inside the cumulus lights it
//! around itself, less with the distance, and the GPU march agrees with the CPU
//! reference's emitters; the animated flash; the render mode's bad input.

use std::path::Path;

use clouds::volume::{Emitter, MAX_EMITTERS, Volume, VolumeParams, chords};
use frankenlab::logic::camera::{CameraRig, CameraView};
use frankenlab::programs::storm::document::CameraDocument;
use frankenlab::programs::storm::flash::{DURATION, Flash};
use glam::Vec3;

use super::storm_render::{luma, render_cumulus, to_linear, to_srgb};
use crate::support;

/// A straight spline through the cumulus, `rgb` its channel and glow.
fn inside(dir: &Path, name: &str, rgb: f32) -> std::path::PathBuf {
    let path = dir.join(name);
    let text = format!(
        r#"{{"order": 2, "resolution": 6, "control": [[-1.2, 0.25, 0.1], [1.2, 0.25, 0.1]],
             "params": {{"branch_prob": 0, "angle_sd": 5}},
             "colors": {{"channel": [{rgb}, {rgb}, {rgb}], "glow": [{rgb}, {rgb}, {rgb}]}}}}"#
    );
    std::fs::write(&path, text).unwrap();
    path
}

#[test]
fn a_bolt_inside_lights_the_cloud_around_it_and_agrees_with_the_reference() {
    if !support::vulkan_available() {
        return;
    }
    let dir = support::temp_dir("storm-volume-night");
    let camera = CameraDocument {
        eye: Vec3::new(1.5, -0.8, 8.0),
        target: Vec3::new(0.1, 0.4, 0.0),
    };
    let (bright, dark) = (
        inside(&dir, "bright.json", 1.0),
        inside(&dir, "dark.json", 0.0),
    );
    let bolts = dir.join("bolts");
    let night = |name: &str, spline: &Path| {
        let args = [
            "--night",
            "--spline",
            spline.to_str().unwrap(),
            "--export-bolts",
            bolts.to_str().unwrap(),
        ];
        render_cumulus(&dir, name, &camera, &args)
    };
    let lit = night("night-lit", &bright);
    let unlit = night("night-unlit", &dark);
    let (w, h) = lit.dimensions();
    let view = CameraView::of(&CameraRig::new(camera.spherical()), w, h);

    // The rise the bolt makes falls with the distance above it.
    let middle = view.view_proj().project_point3(Vec3::new(0.0, 0.25, 0.1));
    let (bx, by) = (
        ((middle.x + 1.0) * 0.5 * w as f32) as u32,
        ((1.0 - middle.y) * 0.5 * h as f32).min(h as f32 - 1.0) as u32,
    );
    let rise = |x: u32, y: u32| i64::from(luma(&lit, x, y)) - i64::from(luma(&unlit, x, y));
    let rises: Vec<i64> = [3, 6, 9, 12]
        .iter()
        .map(|&dy| {
            (-3..=3)
                .map(|dx| rise((bx as i32 + dx) as u32, by - dy))
                .sum::<i64>()
        })
        .collect();
    assert!(
        rises.windows(2).all(|r| r[0] > r[1]) && rises[3] > 0,
        "the rise above the bolt at 3, 6, 9 and 12 px: {rises:?}"
    );

    // The reference: the exported bolt as the same emitters (storm's power of 6 a
    // unit of length, times the glow colour), marched through the exact field.
    let text = std::fs::read_to_string(bolts.join("bolt-1.json")).unwrap();
    let document: serde_json::Value = serde_json::from_str(&text).unwrap();
    let segments: Vec<(Vec3, Vec3, Vec3)> = document["segments"]
        .as_array()
        .unwrap()
        .iter()
        .map(|s| {
            let v = |k: &str| {
                let a = s[k].as_array().unwrap();
                Vec3::new(
                    a[0].as_f64().unwrap() as f32,
                    a[1].as_f64().unwrap() as f32,
                    a[2].as_f64().unwrap() as f32,
                )
            };
            (v("start"), v("end"), Vec3::splat(6.0))
        })
        .collect();
    let emitters: Vec<Emitter> = chords(&segments, MAX_EMITTERS);
    let clouds = [frankenlab::programs::storm::default_cloud(0)];
    let params = VolumeParams {
        steps: 64,
        shadow_steps: 8,
        sun: Vec3::ZERO,
        sky: Vec3::new(0.02, 0.025, 0.05),
        ground: Some(-5.0),
        ..VolumeParams::default()
    };
    let reference = Volume::new(&clouds, params);
    let (mut compared, mut worst) = (0, 0.0f32);
    for y in (h / 5..h * 4 / 5).step_by(5) {
        for x in (w / 5..w * 4 / 5).step_by(7) {
            let (origin, direction) = view.ray(x as f32 + 0.5, y as f32 + 0.5, w, h);
            // Away from the channel and its glow, which the composite adds.
            let near_bolt = segments.iter().any(|(a, b, _)| {
                let t = ((a + b) * 0.5 - origin).dot(direction);
                (origin + direction * t).distance((a + b) * 0.5) < 0.5
            });
            let r = reference.march(origin, direction, &emitters, 0.5);
            if near_bolt || r.transmittance > 0.9 {
                continue;
            }
            compared += 1;
            let behind = unlit.get_pixel(1, 1);
            let alpha = 1.0 - r.transmittance;
            for c in 0..3 {
                let tone = 1.0 - (-r.light[c] / alpha).exp();
                let expected = to_srgb(tone * alpha + to_linear(behind[c]) * r.transmittance);
                let got = f32::from(lit.get_pixel(x, y)[c]);
                worst = worst.max((got - expected).abs());
            }
        }
    }
    eprintln!("{compared} pixels compared, at most {worst:.1} of 255 apart");
    assert!(compared > 20, "{compared} pixels of cloud compared");
    // Measured on lavapipe: at most 5.5 of 255.
    assert!(worst <= 8.0, "GPU and CPU {worst} of 255 apart");
    std::fs::remove_dir_all(&dir).unwrap();
}

#[test]
fn an_animated_strike_grows_then_flashes_two_to_four_times() {
    if !support::vulkan_available() {
        return;
    }
    let dir = support::temp_dir("storm-volume-animate");
    let out = dir.join("frames");
    let video = dir.join("flash.mp4");
    let args = [
        "--headless",
        "--mode",
        "render",
        "--night",
        "--strike",
        "ground",
        "--animate",
        "30",
        "--size",
        "96x54",
        "--out",
        out.to_str().unwrap(),
        "--video",
        video.to_str().unwrap(),
    ];
    let run = support::bin::run("storm", &args);
    let stderr = support::bin::stderr(&run);
    if stderr.contains("ffmpeg is not installed") {
        assert_eq!(run.status.code(), Some(1), "{stderr}");
    } else {
        support::bin::assert_success(&run);
        assert!(std::fs::metadata(&video).unwrap().len() > 0);
    }
    let total = |k: usize| -> u64 {
        let image = image::open(out.join(format!("storm-{k:04}.png")))
            .unwrap()
            .to_rgba8();
        image
            .pixels()
            .map(|p| u64::from(p[0]) + u64::from(p[1]) + u64::from(p[2]))
            .sum()
    };
    let light: Vec<u64> = (0..30).map(total).collect();
    // Once the leader has grown, the frames brighten and darken as the flash's
    // strokes do (its 2 to 4 strokes are `flash`'s unit tests').
    let flash = Flash::new(0);
    let at = |k: usize| flash.at(k as f32 * DURATION / 29.0).brightness;
    for k in 7..30 {
        let (model, image) = (at(k).total_cmp(&at(k - 1)), light[k].cmp(&light[k - 1]));
        assert_eq!(image, model, "frame {k}: {light:?}");
    }
    assert!(
        (1..30).filter(|&k| at(k) > at(k - 1) * 1.5).count() >= 2,
        "two strokes or more in the frames"
    );
    assert!(
        light[0] < *light.iter().max().unwrap() / 2,
        "the leader is dim"
    );
    let first = std::fs::read(out.join("storm-0011.png")).unwrap();
    support::bin::run("storm", &args);
    let again = std::fs::read(out.join("storm-0011.png")).unwrap();
    assert_eq!(first, again, "the same seed, the same frames");
    std::fs::remove_dir_all(&dir).unwrap();
}

#[test]
fn a_medium_of_no_density_leaves_the_ground_as_it_is() {
    if !support::vulkan_available() {
        return;
    }
    let dir = support::temp_dir("storm-volume-empty");
    let camera = CameraDocument {
        eye: Vec3::new(2.0, 4.0, 10.0),
        target: Vec3::new(1.0, -4.0, 0.0),
    };
    let image = render_cumulus(&dir, "no-density", &camera, &["--density-scale", "0"]);
    // The view is all ground, the cloud near its top: every pixel the same
    // unshadowed ground (a density scale of 0 once made the cloud a black hole: 0 / 0
    // in the march), within the composite's dithering of one 8-bit step.
    let ground = *image.get_pixel(0, image.height() - 1);
    let others = image
        .pixels()
        .filter(|p| (0..3).any(|c| p[c].abs_diff(ground[c]) > 1))
        .count();
    assert_eq!(
        others, 0,
        "{others} pixels differ from the ground {ground:?} by more than a step"
    );
    let dithered = image.pixels().filter(|p| **p != ground).count();
    assert!(
        dithered > 100,
        "the ground is dithered: {dithered} pixels of it differ"
    );
    std::fs::remove_dir_all(&dir).unwrap();
}

#[test]
fn the_render_modes_bad_input_is_refused_and_writes_nothing() {
    let dir = support::temp_dir("storm-volume-bad");
    let out = dir.join("frames");
    // A bolt file past the storm's 200,000 segments.
    let huge = dir.join("huge.json");
    let segment = r#"{"start": [0, 0, 0], "end": [0, -0.1, 0]}"#;
    let segments = vec![segment; 200_001].join(",");
    std::fs::write(&huge, format!(r#"{{"segments": [{segments}]}}"#)).unwrap();
    let huge = huge.to_str().unwrap();
    for (flags, says) in [
        (&["--steps", "5000"][..], "1..=1024"),
        (&["--exposure", "NaN"], "expected a number from 0.01 to 100"),
        (
            &["--density-scale", "inf"],
            "expected a number from 0 to 100",
        ),
        (&["--volume-voxels", "1000"], "lower --volume-voxels"),
        // Negative numbers are values, refused by their range.
        (
            &["--density-scale", "-1"],
            "expected a number from 0 to 100",
        ),
        (&["--absorption", "-1"], "expected a number from 0 to 50"),
        (&["--scattering", "-0.5"], "expected a number from 0 to 50"),
        (&["--phase-g", "-0.5"], "expected a number from 0 to 0.95"),
        (
            &["--bolt-intensity", "-3"],
            "expected a number from 0 to 1000",
        ),
        (&["--exposure", "-2"], "expected a number from 0.01 to 100"),
        (&["--sun", "400,10"], "expected AZ,EL"),
        (&["--animate", "1"], "2..=10000"),
        (&["--bolt", huge], "a storm holds at most 200000"),
    ] {
        let mut args = vec![
            "--headless",
            "--mode",
            "render",
            "--out",
            out.to_str().unwrap(),
        ];
        args.extend_from_slice(flags);
        let run = support::bin::run("storm", &args);
        let stderr = support::bin::stderr(&run);
        assert_eq!(run.status.code(), Some(2), "{flags:?}: {stderr}");
        assert!(stderr.contains(says), "{flags:?}: {stderr}");
        assert!(!out.exists(), "{flags:?} wrote frames");
    }
    std::fs::remove_dir_all(&dir).unwrap();
}

#[test]
fn the_ground_and_the_clouds_shadow_on_it_agree_with_the_reference() {
    if !support::vulkan_available() {
        return;
    }
    let dir = support::temp_dir("storm-volume-ground");
    let camera = CameraDocument {
        eye: Vec3::new(2.0, 4.0, 10.0),
        target: Vec3::new(1.0, -4.0, 0.0),
    };
    let gpu = render_cumulus(&dir, "ground", &camera, &[]);
    let (w, h) = gpu.dimensions();
    let view = CameraView::of(&CameraRig::new(camera.spherical()), w, h);
    let clouds = [frankenlab::programs::storm::default_cloud(0)];
    let params = VolumeParams {
        steps: 64,
        shadow_steps: 8,
        ground: Some(-5.0),
        ..VolumeParams::default()
    };
    let reference = Volume::new(&clouds, params);
    let (mut shadowed, mut open, mut worst) = (0, 0, 0.0f32);
    let (mut compared, mut far) = (0usize, 0usize);
    for y in (0..h).step_by(4) {
        for x in (0..w).step_by(6) {
            let (origin, direction) = view.ray(x as f32 + 0.5, y as f32 + 0.5, w, h);
            let Some(t) = params.ground_hit(origin, direction) else {
                continue;
            };
            // Only the ground seen past no cloud.
            let ground = origin + direction * t;
            let r = reference.march(origin, direction, &[], 0.5);
            if (r.light - reference.ground_radiance(ground, &[])).length() > 1e-4 {
                continue;
            }
            let sun = reference.ground_radiance(ground, &[]);
            let unshadowed = {
                let none = Volume::new(&[], params);
                none.ground_radiance(ground, &[])
            };
            if sun.x < 0.6 * unshadowed.x {
                shadowed += 1;
            } else {
                open += 1;
            }
            for c in 0..3 {
                let expected = to_srgb(1.0 - (-sun[c]).exp());
                let got = f32::from(gpu.get_pixel(x, y)[c]);
                far += usize::from((got - expected).abs() > 8.0);
                compared += 1;
                worst = worst.max((got - expected).abs());
            }
        }
    }
    eprintln!(
        "{shadowed} shadowed and {open} open ground pixels: {far} of {compared} channels more \
         than 8 of 255 apart, at most {worst:.1}"
    );
    assert!(
        shadowed > 10 && open > 10,
        "{shadowed} shadowed, {open} open"
    );
    // The march takes the depth to the sun where the sun's ray enters the baked box
    // (swept through the baked density), the reference marches the field: they part
    // only along the shadow's edge (measured: 39 of 2,361 channels more than 8
    // apart, at most 61.2).
    assert!(
        far * 50 < compared,
        "{far} of {compared} ground channels more than 8 of 255 apart"
    );
    std::fs::remove_dir_all(&dir).unwrap();
}

#[test]
fn a_flashing_still_view_is_marched_once_then_only_composited() {
    if !support::vulkan_available() {
        return;
    }
    // A benchmark refines as a window does. Its 30 warm-up frames hold the preview
    // and the sixteen frames of refinement; the 120 measured ones (2.5 s of the
    // flash's frames, two flashes) must march nothing, only lay the clouds again.
    let args = [
        "--benchmark",
        "--mode",
        "render",
        "--night",
        "--strike",
        "ground",
        "--animate",
        "30",
        "--size",
        "160x90",
        "--frames",
        "150",
    ];
    let run = support::bin::run("storm", &args);
    support::bin::assert_success(&run);
    let table = String::from_utf8_lossy(&run.stdout);
    let passes: Vec<&str> = table
        .lines()
        .filter_map(|l| l.strip_prefix("| GPU pass `"))
        .filter_map(|l| l.split('`').next())
        .collect();
    assert!(passes.contains(&"volume composite"), "{table}");
    assert!(passes.contains(&"glow"), "the leader's glow grows: {table}");
    assert!(
        !passes
            .iter()
            .any(|p| p.starts_with("volume") && *p != "volume composite"),
        "a march while only the flash changed: {table}"
    );
}
