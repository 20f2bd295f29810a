//! Shared by the integration tests: Vulkan presence, rendering ex1 in-process, and
//! image comparison against committed references.
#![allow(dead_code)]

pub mod bin;
pub mod compare;
pub mod xvfb;

use std::path::PathBuf;

use frankenlab::logic::input::Script;
use frankenlab::shell::Program;
use frankenlab::shell::cli::Common;
use frankenlab::shell::context::Validation;
use frankenlab::shell::headless::Headless;

/// Where tests write their images.
pub fn output_dir() -> PathBuf {
    let dir = PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("target/test-output");
    std::fs::create_dir_all(&dir).expect("creating target/test-output");
    dir
}

/// A fresh, empty folder for one test's files under the system's temporary folder,
/// named `frankenlab-<name>-<process id>`.
pub fn temp_dir(name: &str) -> PathBuf {
    let dir = std::env::temp_dir().join(format!("frankenlab-{name}-{}", std::process::id()));
    let _ = std::fs::remove_dir_all(&dir);
    std::fs::create_dir_all(&dir).unwrap();
    dir
}

pub fn in_ci() -> bool {
    std::env::var("CI").is_ok_and(|v| !v.is_empty() && v != "false" && v != "0")
}

/// Whether a Vulkan driver is reachable. Outside CI a missing driver skips the test
/// (returns false after saying so); in CI it fails it.
pub fn vulkan_available() -> bool {
    let probe = gpu::Instance::new(&gpu::InstanceDesc::default()).and_then(|i| {
        gpu::Device::new(&i, None, &gpu::DeviceChoice::Best, &gpu::Requirements::NONE).map(|_| ())
    });
    match probe {
        Ok(()) => true,
        Err(e) if in_ci() => panic!("CI=true and no usable Vulkan device: {e}"),
        Err(e) => {
            eprintln!("skipping: no usable Vulkan device ({e}); install mesa-vulkan-drivers");
            false
        }
    }
}

/// Renders frames of `program` headless with validation (and synchronization
/// validation) required, asserting the layer reported nothing (leaks at device
/// destruction included).
pub fn render<P: Program>(program: P, common: &Common) -> Vec<image::RgbaImage> {
    render_script(program, common, "")
}

/// As `render`, feeding the controls `script` (input::script syntax).
pub fn render_script<P: Program>(
    program: P,
    common: &Common,
    script: &str,
) -> Vec<image::RgbaImage> {
    let script = Script::parse(script, "test script").expect("test script");
    let mut images = Vec::new();
    let log = frankenlab::shell::headless::render(
        program,
        common,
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

/// Renders `frames` frames of `program` at `fps` without reading them back (as the
/// benchmark does), calling `after` after each, then requires zero validation
/// messages once everything is destroyed.
pub fn animate<P: Program>(
    program: P,
    width: u32,
    height: u32,
    frames: u32,
    fps: f64,
    mut after: impl FnMut(&Headless<P>),
) {
    let common = Common {
        fps,
        ..Common::headless(width, height)
    };
    let mut headless = Headless::new(
        program,
        &common,
        Script::default(),
        Validation::Required,
        None,
    )
    .expect("headless");
    let log = headless.validation_log();
    for _ in 0..frames {
        headless.step(false).expect("frame");
        after(&headless);
    }
    headless.finish().expect("finishing the frames");
    after(&headless);
    drop(headless);
    assert_eq!(log.count(), 0, "validation messages: {:#?}", log.messages());
}

pub fn headless(width: u32, height: u32) -> Common {
    Common::headless(width, height)
}

/// `P` built from its default flags and `seed`.
pub fn program<P: Program>(seed: u64) -> P {
    let (_, flags) = frankenlab::shell::cli::parse::<P::Flags>(P::NAME, P::ABOUT, Vec::new())
        .expect("default flags");
    P::new(flags, seed).expect("program")
}

/// The names of a glTF file's top nodes (its default scene's).
pub fn gltf_top_names(gltf: &gltf::Gltf) -> Vec<String> {
    gltf.default_scene()
        .expect("a default scene")
        .nodes()
        .map(|n| n.name().unwrap_or_default().to_owned())
        .collect()
}
