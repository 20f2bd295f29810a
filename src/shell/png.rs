use std::io::BufWriter;
use std::path::Path;

use anyhow::Context;
use image::ImageEncoder;

/// Writes tightly packed RGBA8 pixels as a PNG. The file appears whole or not at all:
/// the PNG goes to a temporary file of a unique name in the same folder, which is
/// renamed onto `path` at the end (atomically, so two runs writing the same name
/// never see a half file, and the last one wins) and removed on every error path.
pub fn write_rgba(path: &Path, width: u32, height: u32, rgba: &[u8]) -> anyhow::Result<()> {
    let expected = u64::from(width) * u64::from(height) * 4;
    anyhow::ensure!(
        rgba.len() as u64 == expected,
        "writing {}: {} bytes of pixels for a {width}x{height} image",
        path.display(),
        rgba.len()
    );
    let dir = match path.parent() {
        Some(d) if !d.as_os_str().is_empty() => d,
        _ => Path::new("."),
    };
    let file = tempfile::Builder::new()
        .prefix(".frankenlab-")
        .suffix(".png.partial")
        .tempfile_in(dir)
        .with_context(|| format!("creating a file in {}", dir.display()))?;
    let mut writer = BufWriter::new(file);
    image::codecs::png::PngEncoder::new(&mut writer)
        .write_image(rgba, width, height, image::ExtendedColorType::Rgba8)
        .with_context(|| format!("writing {}", path.display()))?;
    let file = writer
        .into_inner()
        .map_err(|e| e.into_error())
        .with_context(|| format!("writing {}", path.display()))?;
    file.persist(path)
        .map_err(|e| e.error)
        .with_context(|| format!("writing {}", path.display()))?;
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;

    fn leftovers(dir: &Path) -> Vec<String> {
        std::fs::read_dir(dir)
            .unwrap()
            .filter_map(|e| e.ok()?.file_name().into_string().ok())
            .filter(|n| n.contains("partial"))
            .collect()
    }

    #[test]
    fn writes_whole_files_and_leaves_no_temporary_behind() {
        let dir = tempfile::tempdir().unwrap();
        let path = dir.path().join("a.png");
        write_rgba(&path, 2, 1, &[255, 0, 0, 255, 0, 255, 0, 255]).unwrap();
        let image = image::open(&path).unwrap().to_rgba8();
        assert_eq!(image.get_pixel(1, 0).0, [0, 255, 0, 255]);
        assert!(leftovers(dir.path()).is_empty());
    }

    #[test]
    fn a_failed_write_removes_its_temporary() {
        let dir = tempfile::tempdir().unwrap();
        // The target is a folder: the final rename fails after the PNG was written.
        let path = dir.path().join("taken");
        std::fs::create_dir(&path).unwrap();
        std::fs::write(path.join("inside"), b"x").unwrap();
        assert!(write_rgba(&path, 1, 1, &[0, 0, 0, 255]).is_err());
        assert!(
            leftovers(dir.path()).is_empty(),
            "{:?}",
            leftovers(dir.path())
        );
        // Pixels that do not fill the image are refused before any file is made.
        assert!(write_rgba(&dir.path().join("short.png"), 4, 4, &[0; 8]).is_err());
        assert!(leftovers(dir.path()).is_empty());
    }
}
