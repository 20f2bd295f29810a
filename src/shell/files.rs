//! Image files, written whole or not at all.

use std::io::{BufWriter, Write};
use std::path::Path;

use anyhow::Context;
use image::ImageEncoder;

/// Writes tightly packed RGBA8 pixels as a PNG, through `write_atomic`.
pub fn write_rgba(path: &Path, width: u32, height: u32, rgba: &[u8]) -> anyhow::Result<()> {
    write_pixels(path, width, height, rgba, image::ExtendedColorType::Rgba8)
}

/// What `write_rgb` writes.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum RgbFormat {
    Png,
    Ppm,
}

/// The format of `path` by its extension: `.png` or none (`/dev/stdout`, a pipe) is a
/// PNG, `.ppm` a binary PPM, in any case; any other extension is an error.
pub fn rgb_format(path: &Path) -> anyhow::Result<RgbFormat> {
    match path.extension().and_then(|e| e.to_str()) {
        None => Ok(RgbFormat::Png),
        Some(e) if e.eq_ignore_ascii_case("png") => Ok(RgbFormat::Png),
        Some(e) if e.eq_ignore_ascii_case("ppm") => Ok(RgbFormat::Ppm),
        Some(_) => anyhow::bail!("{} is neither FILE.png nor FILE.ppm", path.display()),
    }
}

/// As `write_rgba`, for tightly packed RGB8, in the format of `path` (`rgb_format`).
pub fn write_rgb(path: &Path, width: u32, height: u32, rgb: &[u8]) -> anyhow::Result<()> {
    match rgb_format(path)? {
        RgbFormat::Ppm => {
            check_size(path, width, height, rgb, 3)?;
            write_atomic(path, |w| {
                Ok(w.write_all(&raytrace::ppm(width, height, rgb))?)
            })
        }
        RgbFormat::Png => write_pixels(path, width, height, rgb, image::ExtendedColorType::Rgb8),
    }
}

fn check_size(
    path: &Path,
    width: u32,
    height: u32,
    pixels: &[u8],
    bytes: u64,
) -> anyhow::Result<()> {
    let expected = u64::from(width) * u64::from(height) * bytes;
    anyhow::ensure!(
        pixels.len() as u64 == expected,
        "writing {}: {} bytes of pixels for a {width}x{height} image",
        path.display(),
        pixels.len()
    );
    Ok(())
}

fn write_pixels(
    path: &Path,
    width: u32,
    height: u32,
    pixels: &[u8],
    colour: image::ExtendedColorType,
) -> anyhow::Result<()> {
    let bytes = if colour == image::ExtendedColorType::Rgb8 {
        3
    } else {
        4
    };
    check_size(path, width, height, pixels, bytes)?;
    write_atomic(path, |w| {
        Ok(image::codecs::png::PngEncoder::new(w).write_image(pixels, width, height, colour)?)
    })
}

/// A writer that notes whether a write met a pipe whose reader had gone (encoders
/// wrap the I/O error in their own, so the error itself may not say).
struct PipeWatch<W> {
    inner: W,
    broken: bool,
}

impl<W: Write> PipeWatch<W> {
    fn watch<T>(&mut self, result: std::io::Result<T>) -> std::io::Result<T> {
        if let Err(e) = &result {
            self.broken |= e.kind() == std::io::ErrorKind::BrokenPipe;
        }
        result
    }
}

impl<W: Write> Write for PipeWatch<W> {
    fn write(&mut self, bytes: &[u8]) -> std::io::Result<usize> {
        let result = self.inner.write(bytes);
        self.watch(result)
    }

    fn flush(&mut self) -> std::io::Result<()> {
        let result = self.inner.flush();
        self.watch(result)
    }
}

/// Writes `bytes` to `path` through `write_atomic` (OBJ, JSON, PPM).
pub fn write_bytes(path: &Path, bytes: &[u8]) -> anyhow::Result<()> {
    write_atomic(path, |w| Ok(w.write_all(bytes)?))
}

/// Writes a file that appears whole or not at all: `write` fills a temporary file of
/// a unique name in the same folder, which is renamed onto `path` at the end
/// (atomically, so two runs writing the same name never see a half file, and the last
/// one wins) and removed on every error path. A `path` that is a device, a pipe or a
/// socket (`/dev/stdout`, a FIFO) is written in place instead: a rename would replace
/// the node itself with a file. A symbolic link is followed, as a shell's `>` does:
/// the file it names is replaced, not the link (`/dev/stdout` redirected to a file
/// had become a file in `/dev`).
pub fn write_atomic(
    path: &Path,
    write: impl FnOnce(&mut dyn Write) -> anyhow::Result<()>,
) -> anyhow::Result<()> {
    let special = std::fs::metadata(path).is_ok_and(|m| !m.is_file() && !m.is_dir());
    if crate::shell::stdout::is_stdout(path) {
        crate::shell::stdout::claim();
    }
    if special {
        let file = std::fs::OpenOptions::new()
            .write(true)
            .open(path)
            .with_context(|| format!("opening {}", path.display()))?;
        let mut writer = BufWriter::new(PipeWatch {
            inner: file,
            broken: false,
        });
        let written = write(&mut writer).and_then(|()| Ok(writer.flush()?));
        let broken = writer.get_ref().broken;
        return match written {
            // The reader of stdout went away (`--out /dev/stdout | head -c 10`): a quiet
            // end, as for the programs' lines.
            Err(_) if broken && crate::shell::stdout::is_stdout(path) => {
                Err(crate::shell::stdout::StdoutClosed.into())
            }
            written => written.with_context(|| format!("writing {}", path.display())),
        };
    }
    let resolved = std::fs::canonicalize(path);
    let target = resolved.as_deref().unwrap_or(path);
    let dir = match target.parent() {
        Some(d) if !d.as_os_str().is_empty() => d,
        _ => Path::new("."),
    };
    let mut builder = tempfile::Builder::new();
    builder.prefix(".frankenlab-").suffix(".partial");
    // Temporary files are private (0600); the finished file is an ordinary one.
    #[cfg(unix)]
    {
        use std::os::unix::fs::PermissionsExt;
        builder.permissions(std::fs::Permissions::from_mode(0o644));
    }
    let file = builder
        .tempfile_in(dir)
        .with_context(|| format!("creating a file in {}", dir.display()))?;
    let mut writer = BufWriter::new(file);
    write(&mut writer).with_context(|| format!("writing {}", path.display()))?;
    let file = writer
        .into_inner()
        .map_err(|e| e.into_error())
        .with_context(|| format!("writing {}", path.display()))?;
    file.persist(target)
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
        #[cfg(unix)]
        {
            use std::os::unix::fs::PermissionsExt;
            let mode = std::fs::metadata(&path).unwrap().permissions().mode();
            assert_eq!(mode & 0o044, 0o044, "others may read it: {mode:o}");
        }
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

    #[test]
    fn the_rgb_format_follows_the_extension_and_refuses_others() {
        for (name, format) in [
            ("a.png", RgbFormat::Png),
            ("a.PNG", RgbFormat::Png),
            ("/dev/stdout", RgbFormat::Png),
            ("a.ppm", RgbFormat::Ppm),
            ("a.Ppm", RgbFormat::Ppm),
        ] {
            assert_eq!(rgb_format(Path::new(name)).unwrap(), format, "{name}");
        }
        let dir = tempfile::tempdir().unwrap();
        let jpeg = dir.path().join("a.jpg");
        assert!(rgb_format(&jpeg).is_err());
        assert!(write_rgb(&jpeg, 1, 1, &[0, 0, 0]).is_err());
        assert!(!jpeg.exists());
    }

    #[cfg(unix)]
    #[test]
    fn a_link_is_followed_not_replaced() {
        let dir = tempfile::tempdir().unwrap();
        let file = dir.path().join("real.png");
        std::fs::write(&file, b"old").unwrap();
        let link = dir.path().join("link.png");
        std::os::unix::fs::symlink(&file, &link).unwrap();
        write_rgba(&link, 1, 1, &[0, 0, 0, 255]).unwrap();
        assert!(std::fs::symlink_metadata(&link).unwrap().is_symlink());
        assert_eq!(image::open(&file).unwrap().width(), 1, "the file it names");
        assert!(leftovers(dir.path()).is_empty());
    }

    #[cfg(unix)]
    #[test]
    fn devices_are_written_in_place_not_replaced() {
        use std::os::unix::fs::FileTypeExt;
        let device = |p: &str| std::fs::metadata(p).unwrap().file_type().is_char_device();
        write_rgba(Path::new("/dev/null"), 1, 1, &[0, 0, 0, 255]).unwrap();
        assert!(device("/dev/null"));
        if Path::new("/dev/full").exists() {
            let error = write_rgba(Path::new("/dev/full"), 1, 1, &[0, 0, 0, 255])
                .expect_err("a full device is an error");
            assert!(
                format!("{error:#}").contains("writing /dev/full"),
                "{error:#}"
            );
            assert!(device("/dev/full"), "/dev/full is still the device");
        }
    }
}
