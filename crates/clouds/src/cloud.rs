//! A cloud: metaballs, their field function and threshold, the grid resolution and
//! the seed of its growth rounds, as the JSON of the issue:
//! `{"function": "inverse-square" | "wyvill" | "modified-wyvill", "threshold": t,
//! "grid": n, "seed": s, "balls": [{"center": [x, y, z], "radius": r}, ...]}`.

use std::path::Path;

use glam::Vec3;
use serde::{Deserialize, Serialize};

use crate::field::FieldFunction;

/// The most balls a cloud may have.
pub const MAX_BALLS: usize = 100_000;
/// The most grid cells along the longest side of a cloud's bounds.
pub const MAX_GRID: u32 = 512;
/// The most grid points a cloud's field may need (128 MiB of f32).
pub const MAX_POINTS: u64 = 1 << 25;
/// The largest coordinate or radius.
pub const MAX_MAGNITUDE: f32 = 1.0e5;
/// The grid cells along the longest side unless a cloud says.
pub const DEFAULT_GRID: u32 = 64;

#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Metaball {
    #[serde(deserialize_with = "three_numbers")]
    pub center: Vec3,
    pub radius: f32,
}

#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Cloud {
    pub function: FieldFunction,
    /// The field's iso-value; the function's default when absent.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub threshold: Option<f32>,
    /// Cells along the longest side of the bounds.
    #[serde(default = "default_grid")]
    pub grid: u32,
    /// Seed of the growth rounds.
    #[serde(default)]
    pub seed: u64,
    pub balls: Vec<Metaball>,
}

/// A point as exactly three numbers, `[x, y, z]`, saying how many there were when
/// there were not three.
fn three_numbers<'de, D: serde::Deserializer<'de>>(deserializer: D) -> Result<Vec3, D::Error> {
    let numbers = Vec::<f32>::deserialize(deserializer)?;
    match numbers[..] {
        [x, y, z] => Ok(Vec3::new(x, y, z)),
        _ => Err(serde::de::Error::invalid_length(
            numbers.len(),
            &"three numbers [x, y, z]",
        )),
    }
}

fn default_grid() -> u32 {
    DEFAULT_GRID
}

#[derive(Debug, thiserror::Error)]
pub enum CloudError {
    #[error("{file}: {message}")]
    File { file: String, message: String },
    #[error("ball {index}: {message}")]
    Ball { index: usize, message: String },
    #[error("{0}")]
    Invalid(String),
    /// Long work (`Progress`) stopped before it finished.
    #[error("stopped before it finished")]
    Stopped,
}

/// The most bytes `Cloud::load` reads: a cloud of `MAX_BALLS` balls is about 8 MB
/// of JSON.
pub const MAX_FILE_BYTES: u64 = 64 << 20;

impl Cloud {
    pub fn new(function: FieldFunction) -> Self {
        Self {
            function,
            threshold: None,
            grid: DEFAULT_GRID,
            seed: 0,
            balls: Vec::new(),
        }
    }

    pub fn threshold(&self) -> f32 {
        self.threshold
            .unwrap_or_else(|| self.function.default_threshold())
    }

    /// Checks every number against the documented limits.
    pub fn validate(&self) -> Result<(), CloudError> {
        let invalid = |m: String| Err(CloudError::Invalid(m));
        if self.balls.len() > MAX_BALLS {
            return invalid(format!(
                "{} balls; a cloud may have at most {MAX_BALLS}",
                self.balls.len()
            ));
        }
        if !(2..=MAX_GRID).contains(&self.grid) {
            return invalid(format!(
                "grid {}; it must be 2 to {MAX_GRID} cells along the longest side",
                self.grid
            ));
        }
        if let Some(t) = self.threshold
            && !(t.is_finite() && t > 0.0)
        {
            return invalid(format!("threshold {t}; it must be a finite number above 0"));
        }
        for (index, ball) in self.balls.iter().enumerate() {
            let fail = |message: &str| {
                Err(CloudError::Ball {
                    index,
                    message: message.to_string(),
                })
            };
            if !ball.center.is_finite() || ball.center.abs().max_element() > MAX_MAGNITUDE {
                return fail("the centre must be finite, within 100000 of the origin");
            }
            if !(ball.radius.is_finite() && ball.radius > 0.0 && ball.radius <= MAX_MAGNITUDE) {
                return fail("the radius must be above 0 and at most 100000");
            }
        }
        Ok(())
    }

    /// Parses and validates a cloud's JSON; `file` names it in errors.
    /// The cloud of JSON `text` (a UTF-8 byte-order mark first is skipped), checked;
    /// every error names `file`.
    pub fn from_json(text: &str, file: &str) -> Result<Self, CloudError> {
        let in_file = |message: String| CloudError::File {
            file: file.to_string(),
            message,
        };
        let text = text.strip_prefix('\u{feff}').unwrap_or(text);
        let mut json = serde_json::Deserializer::from_str(text);
        let cloud: Cloud = serde_path_to_error::deserialize(&mut json).map_err(|e| {
            let path = e.path().to_string();
            match path.as_str() {
                "." => in_file(e.into_inner().to_string()),
                _ => in_file(format!("{path}: {}", e.into_inner())),
            }
        })?;
        json.end().map_err(|e| in_file(e.to_string()))?;
        cloud.validate().map_err(|e| in_file(e.to_string()))?;
        Ok(cloud)
    }

    /// The cloud in the file at `path`: at most `MAX_FILE_BYTES` are read, whatever
    /// the file is (a device such as /dev/zero gives an error, not a full memory).
    pub fn load(path: &Path) -> Result<Self, CloudError> {
        use std::io::Read;
        let file = path.display().to_string();
        let in_file = |message: String| CloudError::File {
            file: file.clone(),
            message,
        };
        let mut bytes = Vec::new();
        std::fs::File::open(path)
            .and_then(|f| f.take(MAX_FILE_BYTES + 1).read_to_end(&mut bytes))
            .map_err(|e| in_file(e.to_string()))?;
        if bytes.len() as u64 > MAX_FILE_BYTES {
            return Err(in_file(format!("larger than {} MiB", MAX_FILE_BYTES >> 20)));
        }
        let text = String::from_utf8(bytes).map_err(|e| in_file(e.to_string()))?;
        Self::from_json(&text, &file)
    }

    /// The cloud as pretty JSON, ending in a newline.
    pub fn to_json(&self) -> String {
        let mut text = serde_json::to_string_pretty(self).expect("a cloud always serialises");
        text.push('\n');
        text
    }

    /// The field at `point`: every ball's contribution summed (the surface is where it
    /// equals the threshold, the inside where it is above). A sum over all the balls,
    /// for the few points an editor asks about, not for meshing.
    pub fn field(&self, point: Vec3) -> f32 {
        self.balls
            .iter()
            .map(|b| {
                self.function
                    .value(b.radius, (point - b.center).length_squared())
            })
            .sum()
    }

    /// The box every ball's support lies in (empty clouds: a unit box).
    pub fn bounds(&self) -> (Vec3, Vec3) {
        let mut lo = Vec3::splat(f32::INFINITY);
        let mut hi = Vec3::splat(f32::NEG_INFINITY);
        for ball in &self.balls {
            let s = Vec3::splat(self.function.support(ball.radius));
            lo = lo.min(ball.center - s);
            hi = hi.max(ball.center + s);
        }
        if self.balls.is_empty() {
            (Vec3::splat(-0.5), Vec3::splat(0.5))
        } else {
            (lo, hi)
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_field_is_the_threshold_on_a_lone_balls_surface() {
        let mut cloud = Cloud::new(FieldFunction::Wyvill);
        cloud.balls.push(Metaball {
            center: Vec3::new(1.0, 2.0, 3.0),
            radius: 2.0,
        });
        let surface = cloud.field(Vec3::new(3.0, 2.0, 3.0));
        assert!((surface - cloud.threshold()).abs() < 1e-5, "{surface}");
        assert!(cloud.field(Vec3::new(1.0, 2.5, 3.0)) > cloud.threshold());
        assert_eq!(cloud.field(Vec3::new(9.0, 2.0, 3.0)), 0.0);
    }

    #[test]
    fn a_bad_field_is_named() {
        let four = r#"{"function": "wyvill", "balls": [{"center": [0, 0, 0], "radius": 1}, {"center": [0, 0, 0, 1], "radius": 1}]}"#;
        let message = Cloud::from_json(four, "c.json").unwrap_err().to_string();
        assert!(
            message
                .starts_with("c.json: balls[1].center: invalid length 4, expected three numbers"),
            "{message}"
        );
        let bad = r#"{"function": "wyvill", "balls": [{"center": [0, 0, 0], "radius": "big"}]}"#;
        let message = Cloud::from_json(bad, "c.json").unwrap_err().to_string();
        assert!(message.contains("balls[0].radius"), "{message}");
    }

    #[test]
    fn defaults_fill_in_and_limits_hold() {
        let cloud = Cloud::from_json(
            r#"{"function": "modified-wyvill", "balls": [{"center": [0, 0, 0], "radius": 1}]}"#,
            "x",
        )
        .unwrap();
        assert_eq!((cloud.grid, cloud.seed, cloud.threshold()), (64, 0, 0.5));
        for bad in [
            r#"{"function": "cubic", "balls": []}"#,
            r#"{"function": "wyvill", "balls": [{"center": [0, 0, 0], "radius": -1}]}"#,
            r#"{"function": "wyvill", "grid": 1000000000, "balls": []}"#,
            r#"{"function": "wyvill", "threshold": 0, "balls": []}"#,
            r#"{"function": "wyvill", "balls": [{"center": [1e30, 0, 0], "radius": 1}]}"#,
            r#"{"function": "wyvill", "balls": [{"center": [0, 0], "radius": 1}]}"#,
            r#"{"function": "wyvill", "balls": [{"center": [0, 0, 0], "radius": 1}"#,
            r#"{"function": "wyvill", "balls": [], "extra": 1}"#,
        ] {
            assert!(Cloud::from_json(bad, "bad.json").is_err(), "{bad}");
        }
    }
}
