//! Numbered PNG frames encoded into a video by ffmpeg (`raytrace --animate --video`,
//! and `--video` of every headless run).

use std::path::Path;

use anyhow::bail;

use crate::shell::run::BadParameters;

/// Encodes `dir/<name>-%04d.png` into `video` at `fps` frames a second.
pub fn encode(dir: &Path, name: &str, fps: f64, video: &Path) -> anyhow::Result<()> {
    let status = std::process::Command::new("ffmpeg")
        .args(["-loglevel", "error", "-y", "-framerate"])
        .arg(format!("{fps}"))
        .arg("-i")
        .arg(dir.join(format!("{name}-%04d.png")))
        .args(["-pix_fmt", "yuv420p"])
        .arg(video)
        .status();
    match status {
        Ok(s) if s.success() => Ok(()),
        Ok(s) => bail!("ffmpeg failed ({s}); the frames are in {}", dir.display()),
        Err(e) if e.kind() == std::io::ErrorKind::NotFound => bail!(
            "ffmpeg is not installed (apt-get install ffmpeg); the frames are in {}",
            dir.display()
        ),
        Err(e) => bail!("running ffmpeg: {e}"),
    }
}

/// Bad input unless the folder `path` is to be written in exists.
pub fn check_parent(path: &Path) -> anyhow::Result<()> {
    let parent = path.parent().filter(|p| !p.as_os_str().is_empty());
    if let Some(parent) = parent
        && !parent.is_dir()
    {
        return Err(BadParameters(anyhow::anyhow!(
            "the folder of {} does not exist",
            path.display()
        ))
        .into());
    }
    Ok(())
}
