//! A moving view compiles no shader a frame. lavapipe inlines the uniforms that an
//! `if` or a loop's end reads and compiles a new variant of the shader for each new
//! value; a value that changes with the camera cost storm's render mode an LLVM
//! compile (about a second) a frame whenever Mesa's disk cache had not seen it. Each
//! variant compiled is one more entry in a fresh disk cache, so a run three times as
//! long must leave as many.

use std::path::Path;

use crate::support;

/// The entries in Mesa's disk cache at `dir`, after a moving benchmark of `frames`
/// frames of storm's render mode with a strike to the ground.
fn cache_entries(dir: &Path, frames: u32) -> usize {
    let script = dir.join("orbit.txt");
    std::fs::write(&script, "0 down Left\n").unwrap();
    let cache = dir.join(format!("cache-{frames}"));
    let out = support::bin::command("storm")
        .env("MESA_SHADER_CACHE_DIR", &cache)
        .env_remove("MESA_SHADER_CACHE_DISABLE")
        // A file an entry, as Mesa 22 keeps it (later Mesas default to a database of
        // a few files, whose count would not show a compile).
        .env("MESA_DISK_CACHE_MULTI_FILE", "1")
        .args([
            "--benchmark",
            "--mode",
            "render",
            "--strike",
            "ground",
            "--size",
            "160x120",
        ])
        .args(["--frames", &frames.to_string(), "--script"])
        .arg(&script)
        .output()
        .unwrap();
    support::bin::assert_success(&out);
    walk(&cache)
}

fn walk(dir: &Path) -> usize {
    std::fs::read_dir(dir).map_or(0, |entries| {
        entries
            .flatten()
            .map(|e| match e.file_type() {
                Ok(t) if t.is_dir() => walk(&e.path()),
                _ => 1,
            })
            .sum()
    })
}

#[test]
fn a_moving_view_compiles_no_shader_a_frame() {
    if !support::vulkan_available() {
        return;
    }
    let dir = support::temp_dir("shader-variants");
    let short = cache_entries(&dir, 12);
    let long = cache_entries(&dir, 36);
    assert!(
        short > 0,
        "Mesa's disk cache wrote nothing: it cannot count compiles"
    );
    assert_eq!(
        long,
        short,
        "36 moving frames compiled {} more shader variants than 12",
        long.abs_diff(short)
    );
}
