//! The bolt file: the JSON that `bolt` prints and `raytrace` and `storm` read.
//!
//! A file needs only its segments, each a `start` and an `end` (3 numbers each);
//! `depth` defaults to 0 (the main channel), `radius` to [`DEFAULT_RADIUS`], and
//! `parent` to none. `model`, `seed` and `params` (what made the bolt) are optional
//! metadata, kept as they are when present:
//!
//! ```json
//! {"segments": [{"start": [0, 2, 0], "end": [0.1, 1, 0]},
//!               {"start": [0.1, 1, 0], "end": [0, 0, 0], "radius": 0.03}]}
//! ```

use glam::Vec3;
use serde::{Deserialize, Serialize};
use serde_json::value::RawValue;

use crate::{Bolt, Segment};

/// The radius a segment gets when its file gives none: the B-spline model's default.
pub const DEFAULT_RADIUS: f32 = 0.02;

/// The largest coordinate a loaded segment may have, as the models' own limit.
pub const MAX_COORDINATE: f32 = crate::MAX_MAGNITUDE;

/// A bolt file.
#[derive(Clone, Debug, Serialize, Deserialize)]
pub struct BoltDocument {
    /// The model that made it (`spark`, `paper`, ...), if known.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub model: Option<String>,
    /// The model's parameters, kept as the text it wrote (numbers and all).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub params: Option<Box<RawValue>>,
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub seed: Option<u64>,
    pub segments: Vec<FileSegment>,
}

/// A segment as a file holds it: everything but the ends optional.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
pub struct FileSegment {
    pub start: Vec3,
    pub end: Vec3,
    #[serde(default)]
    pub depth: u32,
    #[serde(default = "default_radius")]
    pub radius: f32,
    #[serde(default)]
    pub parent: Option<usize>,
}

fn default_radius() -> f32 {
    DEFAULT_RADIUS
}

impl PartialEq for BoltDocument {
    fn eq(&self, other: &Self) -> bool {
        let params = |d: &Self| d.params.as_ref().map(|p| p.get().to_string());
        self.model == other.model
            && params(self) == params(other)
            && self.seed == other.seed
            && self.segments == other.segments
    }
}

impl From<Segment> for FileSegment {
    fn from(s: Segment) -> Self {
        Self {
            start: s.start,
            end: s.end,
            depth: s.depth,
            radius: s.radius,
            parent: s.parent,
        }
    }
}

/// Why a bolt file was refused.
#[derive(Debug, thiserror::Error)]
pub enum DocumentError {
    #[error("not a bolt file (JSON with a \"segments\" list of {{\"start\", \"end\"}}): {0}")]
    Json(serde_json::Error),
    #[error("segment {index} has a number that is not finite, or past {MAX_COORDINATE:e}")]
    Coordinate { index: usize },
    #[error(
        "segment {index} has a radius of {radius}, which is not finite, not more than 0, or \
         past {MAX_COORDINATE:e}"
    )]
    Radius { index: usize, radius: f32 },
    #[error("segment {index} grows from segment {parent}, which is not an earlier one")]
    Parent { index: usize, parent: usize },
}

impl BoltDocument {
    /// A document of `bolt`, with what made it.
    pub fn new(bolt: &Bolt, model: Option<(&str, Box<RawValue>)>, seed: Option<u64>) -> Self {
        let (model, params) = match model {
            Some((name, params)) => (Some(name.to_string()), Some(params)),
            None => (None, None),
        };
        Self {
            model,
            params,
            seed,
            segments: bolt.segments.iter().map(|&s| s.into()).collect(),
        }
    }

    /// Parses and checks a bolt file's text (a UTF-8 byte-order mark is skipped).
    pub fn parse(text: &str) -> Result<Self, DocumentError> {
        // The serde error is part of the message, not a source: shown once.
        let document: Self = serde_json::from_str(text.trim_start_matches('\u{feff}'))
            .map_err(DocumentError::Json)?;
        document.check()?;
        Ok(document)
    }

    fn check(&self) -> Result<(), DocumentError> {
        let coordinate = |v: Vec3| v.is_finite() && v.abs().max_element() <= MAX_COORDINATE;
        for (index, s) in self.segments.iter().enumerate() {
            if !(coordinate(s.start) && coordinate(s.end)) {
                return Err(DocumentError::Coordinate { index });
            }
            if !(s.radius.is_finite() && s.radius > 0.0 && s.radius <= MAX_COORDINATE) {
                return Err(DocumentError::Radius {
                    index,
                    radius: s.radius,
                });
            }
            if let Some(parent) = s.parent.filter(|&p| p >= index) {
                return Err(DocumentError::Parent { index, parent });
            }
        }
        Ok(())
    }

    /// The bolt it holds.
    pub fn bolt(&self) -> Bolt {
        Bolt {
            segments: self
                .segments
                .iter()
                .map(|s| Segment {
                    start: s.start,
                    end: s.end,
                    depth: s.depth,
                    radius: s.radius,
                    parent: s.parent,
                })
                .collect(),
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn plain_segments_are_a_bolt_with_documented_defaults() {
        let doc = BoltDocument::parse(
            r#"{"segments": [{"start": [0, 2, 0], "end": [0.1, 1, 0]},
                             {"start": [0.1, 1, 0], "end": [0, 0, 0], "radius": 0.03,
                              "depth": 1, "parent": 0}]}"#,
        )
        .unwrap();
        assert_eq!((doc.model.as_deref(), doc.seed), (None, None));
        let bolt = doc.bolt();
        assert_eq!(bolt.segments.len(), 2);
        let first = bolt.segments[0];
        assert_eq!(
            (first.depth, first.radius, first.parent),
            (0, DEFAULT_RADIUS, None)
        );
        assert_eq!(bolt.segments[1].parent, Some(0));
    }

    #[test]
    fn metadata_is_kept_when_present() {
        let text = r#"{"model":"external","params":{"tool":"x"},"seed":7,"segments":[]}"#;
        let doc = BoltDocument::parse(text).unwrap();
        assert_eq!(doc.model.as_deref(), Some("external"));
        assert_eq!(doc.seed, Some(7));
        assert_eq!(serde_json::to_string(&doc).unwrap(), text);
    }

    #[test]
    fn bad_segments_are_named() {
        let refuse = |segments: &str| {
            BoltDocument::parse(&format!(r#"{{"segments": [{segments}]}}"#))
                .unwrap_err()
                .to_string()
        };
        assert!(refuse(r#"{"start": [0, 0], "end": [0, 0, 0]}"#).contains("not a bolt file"));
        assert!(refuse(r#"{"end": [0, 0, 0]}"#).contains("missing field `start`"));
        assert_eq!(
            refuse(r#"{"start": [0, 0, 0], "end": [0, 2e6, 0]}"#),
            "segment 0 has a number that is not finite, or past 1e6"
        );
        assert!(
            refuse(r#"{"start": [0, 0, 0], "end": [0, 1, 0], "radius": 0}"#)
                .contains("radius of 0")
        );
        // Lengths are bounded by 1e6, radii too.
        assert!(
            refuse(r#"{"start": [0, 0, 0], "end": [0, 1, 0], "radius": 1e30}"#)
                .contains("past 1e6")
        );
        assert!(
            BoltDocument::parse(
                r#"{"segments": [{"start": [0, 0, 0], "end": [0, 1, 0], "radius": 1e6}]}"#
            )
            .is_ok()
        );
        assert!(
            refuse(r#"{"start": [0, 0, 0], "end": [0, 1, 0], "parent": 0}"#)
                .contains("grows from segment 0")
        );
    }

    #[test]
    fn a_written_bolt_reads_back() {
        let bolt = crate::spark(&crate::SparkParams::default(), 3).unwrap();
        let params = RawValue::from_string(r#"{"a":0.1}"#.into()).unwrap();
        let doc = BoltDocument::new(&bolt, Some(("spark", params)), Some(3));
        let text = serde_json::to_string(&doc).unwrap();
        let back = BoltDocument::parse(&text).unwrap();
        assert_eq!(back, doc);
        assert_eq!(back.bolt(), bolt);
    }
}
