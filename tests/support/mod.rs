//! Shared by the integration tests: Vulkan presence, rendering ex1 in-process, and
//! image comparison against committed references.
#![allow(dead_code)]

pub mod compare;
pub mod xvfb;

use std::path::PathBuf;

use frankenlab::cli::Options;
use frankenlab::context::Validation;
use frankenlab::exercise::Exercise;

/// Where tests write their images.
pub fn output_dir() -> PathBuf {
    let dir = PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("target/test-output");
    std::fs::create_dir_all(&dir).expect("creating target/test-output");
    dir
}

pub fn in_ci() -> bool {
    std::env::var("CI").is_ok_and(|v| !v.is_empty() && v != "false" && v != "0")
}

/// Whether a Vulkan driver is reachable. Outside CI a missing driver skips the test
/// (returns false after saying so); in CI it fails it.
pub fn vulkan_available() -> bool {
    let probe = gpu::Instance::new(&gpu::InstanceDesc::default())
        .and_then(|i| gpu::Device::new(&i, None).map(|_| ()));
    match probe {
        Ok(()) => true,
        Err(e) if in_ci() => panic!("CI=true and no usable Vulkan device: {e}"),
        Err(e) => {
            eprintln!("skipping: no usable Vulkan device ({e}); install mesa-vulkan-drivers");
            false
        }
    }
}

/// Renders frames of `exercise` headless with validation required, asserting the
/// layer reported nothing (leaks at device destruction included).
pub fn render(exercise: &mut dyn Exercise, options: &Options) -> Vec<image::RgbaImage> {
    render_script(exercise, options, "")
}

/// As `render`, feeding the controls `script` (input::script syntax).
pub fn render_script(
    exercise: &mut dyn Exercise,
    options: &Options,
    script: &str,
) -> Vec<image::RgbaImage> {
    let script = frankenlab::input::Script::parse(script, "test script").expect("test script");
    let mut images = Vec::new();
    let log = frankenlab::app::render_headless(
        exercise,
        options,
        script,
        Validation::Required,
        |frame| {
            images.push(frame.image.clone());
            Ok(())
        },
    )
    .expect("headless render");
    assert_eq!(log.count(), 0, "validation messages: {:#?}", log.messages());
    images
}

/// Moves `exercise` to each time in `times` and renders the frame without reading it
/// back, calling `after` on the renderer after each submit (resource checks).
pub fn animate(
    headless: &mut frankenlab::headless::Headless,
    exercise: &mut dyn Exercise,
    scene: &mut frankenlab::scene::Scene,
    times: impl IntoIterator<Item = f64>,
    mut after: impl FnMut(&frankenlab::renderer::Renderer),
) {
    let view = frankenlab::scene::ViewOptions::default();
    for t in times {
        exercise.update(scene, t);
        let camera = headless.camera_view(scene);
        headless
            .submit(
                scene,
                &camera,
                frankenlab::headless::FrameContent::Scene(&view),
                false,
            )
            .expect("frame");
        after(headless.renderer());
    }
    headless.finish().expect("finishing the frames");
}

pub fn headless(width: u32, height: u32) -> Options {
    Options {
        headless: true,
        width,
        height,
        frames: Some(1),
        ..Options::default()
    }
}
