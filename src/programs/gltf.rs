//! The glTF options that `bolt`, `storm` and `raytrace` share, and the one way they
//! write an export (the `export` crate builds it).

use std::path::Path;

use anyhow::Context;
use export::{BoltStyle, Export, Format};

/// How bolts look in a glTF export.
#[derive(clap::Args, Clone, Debug, PartialEq)]
pub struct GltfFlags {
    /// glTF: vertices around each tube of a bolt (3 to 64)
    #[arg(long, value_name = "N", default_value_t = BoltStyle::default().sides,
          value_parser = clap::value_parser!(u32).range(3..=i64::from(export::MAX_SIDES)))]
    pub sides: u32,
    /// glTF: add each bolt's glow as a larger transparent tube
    #[arg(long)]
    pub glow_shell: bool,
    /// glTF: add each bolt's segments as LINES (the skeleton)
    #[arg(long)]
    pub lines: bool,
    /// glTF: add an animation of the bolts growing, SECONDS long
    #[arg(long = "growth-animation", value_name = "SECONDS", value_parser = seconds)]
    pub growth: Option<f32>,
}

fn seconds(text: &str) -> Result<f32, String> {
    match text.trim().parse::<f32>() {
        Ok(s) if s.is_finite() && s > 0.0 && s <= 3600.0 => Ok(s),
        _ => Err(format!(
            "expected a number of seconds in (0, 3600], got {text:?}"
        )),
    }
}

impl GltfFlags {
    /// The style for bolts of `channel` and `glow` colour.
    pub fn style(&self, channel: glam::Vec3, glow: glam::Vec3) -> BoltStyle {
        BoltStyle {
            sides: self.sides,
            channel_color: channel,
            glow_color: glow,
            glow_shell: self.glow_shell,
            lines: self.lines,
            growth_seconds: self.growth,
            ..BoltStyle::default()
        }
    }
}

/// The format an export path asks for: checked before any work (bad input).
pub fn format_of(path: &Path) -> anyhow::Result<Format> {
    Ok(Format::of_path(path)?)
}

/// Encodes `export` in the format `path` names and writes it atomically.
pub fn write(path: &Path, export: Export) -> anyhow::Result<()> {
    let bytes = export.finish(format_of(path)?)?;
    crate::shell::files::write_bytes(path, &bytes)
        .with_context(|| format!("exporting {}", path.display()))
}

#[cfg(test)]
mod tests {
    use super::*;
    use clap::Parser;

    #[derive(Parser)]
    struct Args {
        #[command(flatten)]
        gltf: GltfFlags,
    }

    #[test]
    fn the_flags_make_the_style() {
        let args = Args::try_parse_from([
            "x",
            "--sides",
            "12",
            "--glow-shell",
            "--growth-animation",
            "1.5",
        ])
        .unwrap();
        let style = args.gltf.style(glam::Vec3::ONE, glam::Vec3::X);
        assert_eq!(style.sides, 12);
        assert!(style.glow_shell && !style.lines);
        assert_eq!(style.growth_seconds, Some(1.5));
        let defaults = Args::try_parse_from(["x"]).unwrap();
        assert_eq!(
            defaults.gltf.style(glam::Vec3::ONE, glam::Vec3::X).sides,
            BoltStyle::default().sides
        );
        for bad in [
            ["--sides", "2"],
            ["--sides", "65"],
            ["--growth-animation", "0"],
            ["--growth-animation", "nan"],
        ] {
            assert!(
                Args::try_parse_from(["x", bad[0], bad[1]]).is_err(),
                "{bad:?}"
            );
        }
    }
}
