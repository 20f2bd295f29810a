//! A spline bolt as storm's files hold it: the B-spline (order, resolution, control
//! points), the seed and the model's parameters, from which the bolt is regenerated
//! exactly. `order`, `resolution` and `control` are required; `seed` defaults to 0,
//! every parameter to [`SplineModel::default`], and `colors` (how the bolt is drawn,
//! `{"channel": [r, g, b], "glow": [r, g, b]}`) to the program's:
//!
//! ```json
//! {"order": 3, "resolution": 64, "control": [[0, 3, 0], [0.5, 1.5, 0.2], [0, 0, 0]],
//!  "seed": 7, "params": {"mean_angle": 16, "branch_prob": 0.1}}
//! ```

use glam::Vec3;
use serde::{Deserialize, Serialize};

use crate::{BSpline, Bolt, LightningError, Result, SplineParams};

/// The highest B-spline order a spline may have (degree 7).
pub const MAX_ORDER: usize = 8;
/// The most control points a spline may have.
pub const MAX_CONTROL_POINTS: usize = 1024;
/// The segment budget of one spline's bolt; the resolution may not pass it either.
pub const SPLINE_BUDGET: usize = 20_000;

/// The spline model's parameters (`SplineParams` less the spline itself), with the
/// file's names.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct SplineModel {
    /// The mean turn of each segment from its aim, degrees.
    pub mean_angle: f32,
    /// The turn's standard deviation, degrees.
    pub angle_sd: f32,
    /// The mean segment length (lengths are uniform in [0, twice this]).
    pub segment_length: f32,
    /// The main channel's radius.
    pub radius: f32,
    /// The chance that a segment of the main channel starts a branch, at the
    /// spline's highest point.
    pub branch_prob: f32,
    /// The share of `branch_prob` left at the spline's lowest point (the height share).
    pub low_share: f32,
    /// The mean branch length.
    pub branch_length: f32,
    /// The deepest branch level.
    pub max_depth: u32,
}

impl Default for SplineModel {
    fn default() -> Self {
        let p = SplineParams::default();
        Self {
            mean_angle: p.mean_angle_deg,
            angle_sd: p.angle_sd_deg,
            segment_length: 0.06,
            radius: 0.05,
            branch_prob: p.branch_probability,
            low_share: p.low_share,
            branch_length: 0.6,
            max_depth: p.max_depth,
        }
    }
}

/// The brightest colour component a spline may give.
pub const MAX_COLOR: f32 = 100.0;

/// The colours a spline's bolt is drawn in, linear RGB: the channel's and the glow's.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct SplineColors {
    pub channel: Vec3,
    pub glow: Vec3,
}

/// One spline of a storm file.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct SplineDocument {
    pub order: usize,
    /// Spline samples the bolt aims along.
    pub resolution: usize,
    pub control: Vec<Vec3>,
    #[serde(default)]
    pub seed: u64,
    #[serde(default)]
    pub params: SplineModel,
    /// How its bolt is drawn; `None` takes the program's colours.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub colors: Option<SplineColors>,
}

impl SplineDocument {
    /// The model's parameters for this spline.
    pub fn params(&self) -> SplineParams {
        let m = &self.params;
        SplineParams {
            control: self.control.clone(),
            order: self.order,
            resolution: self.resolution,
            mean_angle_deg: m.mean_angle,
            angle_sd_deg: m.angle_sd,
            mean_segment_length: m.segment_length,
            radius: m.radius,
            branch_probability: m.branch_prob,
            low_share: m.low_share,
            mean_branch_length: m.branch_length,
            max_depth: m.max_depth,
            branch_range: None,
            budget: SPLINE_BUDGET,
        }
    }

    /// Checks the spline against the documented limits and the model's own.
    pub fn check(&self) -> Result<BSpline> {
        if self.order > MAX_ORDER {
            return Err(LightningError::TooMany {
                name: "order",
                max: MAX_ORDER,
                value: self.order,
            });
        }
        if self.control.len() > MAX_CONTROL_POINTS {
            return Err(LightningError::TooMany {
                name: "control points",
                max: MAX_CONTROL_POINTS,
                value: self.control.len(),
            });
        }
        if let Some(c) = self.colors {
            for value in c.channel.to_array().into_iter().chain(c.glow.to_array()) {
                if !(0.0..=MAX_COLOR).contains(&value) {
                    return Err(LightningError::Color {
                        max: MAX_COLOR,
                        value,
                    });
                }
            }
        }
        self.params().validate()
    }

    /// The bolt this spline and seed generate.
    pub fn bolt(&self) -> Result<Bolt> {
        self.check()?;
        crate::spline(&self.params(), self.seed)
    }

    /// The spline's curve sampled at its resolution, for drawing.
    pub fn curve(&self) -> Result<Vec<Vec3>> {
        Ok(self.check()?.sample(self.resolution))
    }

    /// Parses and checks one spline's JSON (a UTF-8 byte-order mark is skipped).
    pub fn parse(text: &str) -> std::result::Result<Self, SplineFileError> {
        let document: Self = serde_json::from_str(text.trim_start_matches('\u{feff}'))
            .map_err(SplineFileError::Json)?;
        document.check().map_err(SplineFileError::Spline)?;
        Ok(document)
    }

    /// The document as pretty JSON.
    pub fn to_json(&self) -> String {
        serde_json::to_string_pretty(self).expect("a spline always serialises")
    }
}

/// Why a spline's JSON was refused.
#[derive(Debug, thiserror::Error)]
pub enum SplineFileError {
    #[error(
        "not a spline (JSON with \"order\", \"resolution\" and \"control\", and optional \
         \"seed\" and \"params\"): {0}"
    )]
    Json(serde_json::Error),
    #[error("{0}")]
    Spline(LightningError),
}

#[cfg(test)]
mod tests {
    use super::*;

    fn text(order: usize, resolution: usize, control: &str) -> String {
        format!(r#"{{"order": {order}, "resolution": {resolution}, "control": {control}}}"#)
    }

    const FOUR: &str = "[[0, 3, 0], [1, 2, 0.5], [0, 1, -0.5], [0.2, 0, 0]]";

    #[test]
    fn defaults_fill_in_and_the_bolt_is_regenerated_exactly() {
        let d = SplineDocument::parse(&text(3, 32, FOUR)).unwrap();
        assert_eq!((d.seed, d.params), (0, SplineModel::default()));
        let again = SplineDocument::parse(&d.to_json()).unwrap();
        assert_eq!(again, d);
        assert_eq!(again.bolt().unwrap(), d.bolt().unwrap());
    }

    #[test]
    fn bad_splines_are_refused_with_what_is_wrong() {
        let refused = |t: &str| SplineDocument::parse(t).unwrap_err().to_string();
        assert!(refused(&text(5, 32, FOUR)).contains("at least 5 control points, got 4"));
        assert!(refused(&text(0, 32, FOUR)).contains("order must be at least 2"));
        assert!(refused(&text(9, 32, FOUR)).contains("order must be at most 8"));
        assert!(refused(&text(3, 0, FOUR)).contains("resolution must be at least 1"));
        assert!(refused(&text(3, 20_001, FOUR)).contains("at most 20000"));
        let huge = "[[0, 3, 0], [1e30, 2, 0], [0, 1, 0], [0, 0, 0]]";
        assert!(refused(&text(3, 32, huge)).contains("control point"));
        assert!(
            refused(r#"{"order": 3, "resolution": 8, "control": [], "colour": 1}"#)
                .contains("unknown field `colour`")
        );
        assert!(
            refused(r#"{"order": 3, "resolution": 8, "control": [], "params": {"angle": 1}}"#)
                .contains("unknown field `angle`")
        );
        assert!(refused("not json").starts_with("not a spline"));
        let dark = r#"{"order": 2, "resolution": 8, "control": [[0,0,0],[1,1,1]], "colors": {"channel": [1, 1, 1], "glow": [0, -1, 0]}}"#;
        assert!(refused(dark).contains("colour component"));
        let nan = r#"{"order": 3, "resolution": 8, "control": [[0,0,0],[1,1,1],[2,0,0]], "params": {"radius": -1}}"#;
        assert!(refused(nan).contains("radius"));
    }
}
