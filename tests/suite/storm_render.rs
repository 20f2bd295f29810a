//! storm's render mode (the first cut of the volumetric clouds): the cumulus marched
//! on the GPU over the sky, against the CPU reference at sampled pixels; a bolt inside
//! it lighting it around the bolt, and a bolt of no light leaving the image as it is
//! without one.

use std::path::Path;

use crate::support;

pub(super) fn render(dir: &Path, name: &str, extra: &[&str]) -> image::RgbaImage {
    let out = dir.join(name);
    let mut args = vec![
        "--headless",
        "--mode",
        "render",
        "--size",
        "192x108",
        "--out",
        out.to_str().unwrap(),
    ];
    args.extend_from_slice(extra);
    support::bin::assert_success(&support::bin::run("storm", &args));
    let image = image::open(out.join("storm-0000.png")).unwrap().to_rgba8();
    image
        .save(support::output_dir().join(format!("storm-render-{name}.png")))
        .unwrap();
    image
}

/// The built-in cumulus (a storm file of it) seen from `camera`, with `extra` flags
/// and the axes hidden (L: the march would stop where they are drawn).
pub(super) fn render_cumulus(
    dir: &Path,
    name: &str,
    camera: &frankenlab::programs::storm::document::CameraDocument,
    extra: &[&str],
) -> image::RgbaImage {
    let cloud = frankenlab::programs::storm::default_cloud(0);
    let storm = serde_json::json!({
        "clouds": [serde_json::from_str::<serde_json::Value>(&cloud.to_json()).unwrap()],
        "camera": {"eye": camera.eye.to_array(), "target": camera.target.to_array()},
    });
    let file = dir.join(format!("{name}.json"));
    std::fs::write(&file, storm.to_string()).unwrap();
    // The render mode starts with the axes off.
    let mut args = vec!["--storm", file.to_str().unwrap()];
    args.extend_from_slice(extra);
    render(dir, name, &args)
}

/// A spline inside the cumulus, in front, drawn in `rgb`.
fn spline(dir: &Path, name: &str, rgb: f32) -> std::path::PathBuf {
    let path = dir.join(name);
    let text = format!(
        r#"{{"order": 2, "resolution": 8, "control": [[-0.4, 0.6, 0.5], [-0.4, -0.4, 0.5]],
             "params": {{"branch_prob": 0}},
             "colors": {{"channel": [{rgb}, {rgb}, {rgb}], "glow": [{rgb}, {rgb}, {rgb}]}}}}"#
    );
    std::fs::write(&path, text).unwrap();
    path
}

pub(super) fn luma(image: &image::RgbaImage, x: u32, y: u32) -> u32 {
    let p = image.get_pixel(x, y);
    u32::from(p[0]) + u32::from(p[1]) + u32::from(p[2])
}

#[test]
fn the_cumulus_as_a_medium_lit_by_a_bolt_inside_it() {
    if !support::vulkan_available() {
        return;
    }
    let dir = support::temp_dir("storm-render");
    let plain = render(&dir, "plain", &[]);
    // The sky is blue; the cloud over it white, and brighter.
    let blue = |p: &image::Rgba<u8>| i32::from(p[2]) - i32::from(p[0]);
    let (w, h) = plain.dimensions();
    let (sky, centre) = (plain.get_pixel(4, 4), plain.get_pixel(w / 2, h / 2));
    assert!(
        blue(sky) > 40 && blue(centre) < 25,
        "a white cloud: {centre:?} on {sky:?}"
    );
    assert!(luma(&plain, w / 2, h / 2) > luma(&plain, 4, 4));

    let bright = spline(&dir, "bright.json", 4.0);
    let dark = spline(&dir, "dark.json", 0.0);
    let lit = render(&dir, "lit", &["--spline", bright.to_str().unwrap()]);
    let unlit = render(&dir, "unlit", &["--spline", dark.to_str().unwrap()]);
    assert_eq!(unlit, plain, "a bolt of no light changes nothing");
    let off = render(
        &dir,
        "off",
        &[
            "--spline",
            bright.to_str().unwrap(),
            "--bolt-intensity",
            "0",
        ],
    );
    assert_eq!(off, plain, "a bolt of intensity 0 changes nothing");
    let raised: Vec<(u32, u32, i64)> = plain
        .enumerate_pixels()
        .map(|(x, y, _)| {
            (
                x,
                y,
                i64::from(luma(&lit, x, y)) - i64::from(luma(&plain, x, y)),
            )
        })
        .collect();
    // Light only adds, to within one 8-bit step: lavapipe compiles the march for the
    // textures bound (a bolt's light volume, or one black texel), and the two
    // compilations may round the sun's light differently in the last bit.
    let lower = raised.iter().filter(|&&(_, _, d)| d < 0).count();
    assert!(raised.iter().all(|&(_, _, d)| d >= -1), "light only adds");
    assert!(lower * 100 < raised.len(), "{lower} pixels darker");
    let total: i64 = raised.iter().map(|r| r.2).sum();
    assert!(total > 2000, "the bolt lights the cloud: {total}");
    std::fs::remove_dir_all(&dir).unwrap();
}

pub(super) fn to_linear(c: u8) -> f32 {
    let c = f32::from(c) / 255.0;
    if c <= 0.04045 {
        c / 12.92
    } else {
        ((c + 0.055) / 1.055).powf(2.4)
    }
}

pub(super) fn to_srgb(c: f32) -> f32 {
    let c = c.clamp(0.0, 1.0);
    255.0
        * if c <= 0.0031308 {
            c * 12.92
        } else {
            1.055 * c.powf(1.0 / 2.4) - 0.055
        }
}

/// The GPU march (on the baked medium, jittered) against the CPU reference (the
/// medium itself, a step's middle) at pixels across the cloud, composited alike:
/// within 10 of 255 a channel (the bake's voxels and the jitter account for it;
/// measured: at most 3.1 on lavapipe).
#[test]
fn the_gpu_march_agrees_with_the_cpu_reference() {
    use clouds::volume::{Volume, VolumeParams};
    use frankenlab::logic::camera::{CameraRig, CameraView};
    use frankenlab::programs::storm::document::CameraDocument;
    use glam::Vec3;
    if !support::vulkan_available() {
        return;
    }
    let dir = support::temp_dir("storm-render-reference");
    let cloud = frankenlab::programs::storm::default_cloud(0);
    // From below, looking up a little: the sky alone behind the cloud.
    let camera = CameraDocument {
        eye: Vec3::new(2.5, -1.0, 8.5),
        target: Vec3::new(0.2, 0.6, 0.0),
    };
    let gpu = render_cumulus(&dir, "reference", &camera, &[]);
    let (w, h) = gpu.dimensions();
    let view = CameraView::of(&CameraRig::new(camera.spherical()), w, h);
    let clouds = [cloud];
    let params = VolumeParams {
        steps: 64,
        shadow_steps: 8,
        ..VolumeParams::default()
    };
    let reference = Volume::new(&clouds, params);
    let (mut compared, mut worst) = (0, 0.0f32);
    for y in (h / 4..3 * h / 4).step_by(9) {
        for x in (w / 4..3 * w / 4).step_by(11) {
            let (origin, direction) = view.ray(x as f32 + 0.5, y as f32 + 0.5, w, h);
            let r = reference.march(origin, direction, &[], 0.5);
            if r.transmittance > 0.9 {
                continue;
            }
            compared += 1;
            // The frame behind: the sky at the pixel's row, left of the cloud.
            let behind = gpu.get_pixel(2, y);
            let alpha = 1.0 - r.transmittance;
            let light = r.light / alpha;
            for c in 0..3 {
                let tone = 1.0 - (-light[c]).exp();
                let expected = to_srgb(tone * alpha + to_linear(behind[c]) * r.transmittance);
                let got = f32::from(gpu.get_pixel(x, y)[c]);
                worst = worst.max((got - expected).abs());
                assert!(
                    (got - expected).abs() <= 10.0,
                    "pixel {x}, {y} channel {c}: {got} on the GPU, {expected} on the CPU"
                );
            }
        }
    }
    assert!(compared > 20, "{compared} pixels of cloud compared");
    eprintln!("{compared} pixels compared, at most {worst:.1} of 255 apart");
    std::fs::remove_dir_all(&dir).unwrap();
}
