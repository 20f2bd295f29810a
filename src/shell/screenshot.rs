//! Where frames and screenshots are written.

use std::path::{Path, PathBuf};

use anyhow::Context;

/// The path of headless frame `index` of `program` in `out`.
pub fn frame_path(out: &Path, program: &str, index: u64) -> PathBuf {
    out.join(format!("{program}-{index:04}.png"))
}

/// `dir/screenshot-<program>-<n>.png` for the first n from 1 not taken yet.
pub fn next_path(dir: &Path, program: &str) -> PathBuf {
    (1..)
        .map(|n| dir.join(format!("screenshot-{program}-{n}.png")))
        .find(|p| !p.exists())
        .expect("some screenshot number is free")
}

/// Writes `image` as the next screenshot of `program` in `dir` (created if missing).
pub fn write_next(dir: &Path, program: &str, image: &image::RgbaImage) -> anyhow::Result<PathBuf> {
    std::fs::create_dir_all(dir).with_context(|| format!("creating {}", dir.display()))?;
    let path = next_path(dir, program);
    crate::shell::files::write_rgba(&path, image.width(), image.height(), image.as_raw())?;
    Ok(path)
}
