//! storm's render mode (the first cut of the volumetric clouds): the cumulus marched
//! on the GPU over the sky, a bolt inside it lighting it around the bolt, and a bolt
//! of no light leaving the image as it is without one.

use std::path::Path;

use crate::support;

fn render(dir: &Path, name: &str, extra: &[&str]) -> image::RgbaImage {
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

fn luma(image: &image::RgbaImage, x: u32, y: u32) -> u32 {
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
    assert!(raised.iter().all(|&(_, _, d)| d >= 0), "light only adds");
    let total: i64 = raised.iter().map(|r| r.2).sum();
    assert!(total > 2000, "the bolt lights the cloud: {total}");
    std::fs::remove_dir_all(&dir).unwrap();
}
