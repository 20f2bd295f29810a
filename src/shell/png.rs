use std::path::{Path, PathBuf};

use anyhow::Context;

/// Writes tightly packed RGBA8 pixels as a PNG. The file appears whole or not at all:
/// it is written beside the target and renamed into place.
pub fn write_rgba(path: &Path, width: u32, height: u32, rgba: &[u8]) -> anyhow::Result<()> {
    let mut partial = PathBuf::from(path);
    partial.as_mut_os_string().push(".partial");
    image::save_buffer_with_format(
        &partial,
        rgba,
        width,
        height,
        image::ExtendedColorType::Rgba8,
        image::ImageFormat::Png,
    )
    .with_context(|| format!("writing {}", partial.display()))?;
    std::fs::rename(&partial, path)
        .with_context(|| format!("renaming {} to {}", partial.display(), path.display()))
}
