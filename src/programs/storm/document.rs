//! The storm file: the whole storm as one JSON document, what F5 saves, F9 loads and
//! `--storm` reads:
//!
//! ```json
//! {"clouds": [{"function": "wyvill", "balls": [...]}],
//!  "splines": [{"order": 4, "resolution": 64, "control": [[0, 0, 0], ...], "seed": 7}],
//!  "bolts": [{"model": "spline", "seed": 7, "segments": [...]}],
//!  "camera": {"eye": [0, 2, 12], "target": [0, 0, 0]}}
//! ```
//!
//! Each cloud is a cloud file's document, each spline a `lightning::SplineDocument`
//! and each bolt the `bolt` program's document (so `raytrace --bolt` renders a bolt
//! cut out of it). The bolts are exactly what the splines and their seeds generate:
//! loading regenerates each and refuses a file whose bolt differs. `strikes` are
//! bolts grown by DBM (`bolt` documents, model "dbm"), kept as they are. `clouds` is
//! required; `splines`, `bolts` (regenerated when left out), `strikes` and `camera`
//! may be left out. Unknown fields are refused. Storm's files are read and written
//! here too: `load_storm`, `load_cloud`, `load_spline`, `save` and `export_bolts`.

use std::path::{Path, PathBuf};

use anyhow::Context;
use clouds::Cloud;
use glam::Vec3;
use lightning::document::BoltDocument;
use lightning::{Bolt, SplineDocument};
use serde::{Deserialize, Serialize};
use serde_json::value::RawValue;

use super::splines::Splines;
use crate::logic::camera::SphericalCamera;

/// The camera of a storm file: where the eye is and what it orbits.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct CameraDocument {
    pub eye: Vec3,
    pub target: Vec3,
}

impl CameraDocument {
    /// The spherical camera at `eye` orbiting `target`.
    pub fn spherical(&self) -> SphericalCamera {
        let offset = self.eye - self.target;
        let radius = offset.length();
        SphericalCamera::new(
            offset.x.atan2(offset.z),
            (offset.y / radius).clamp(-1.0, 1.0).asin(),
            radius,
        )
        .looking_at(self.target)
    }

    fn check(&self) -> anyhow::Result<()> {
        let fine = |v: Vec3| v.is_finite() && v.abs().max_element() <= lightning::MAX_MAGNITUDE;
        anyhow::ensure!(
            fine(self.eye) && fine(self.target),
            "camera: the eye and the target must be finite, within {:e} of the origin",
            lightning::MAX_MAGNITUDE
        );
        anyhow::ensure!(
            self.eye.distance(self.target) > 1e-4,
            "camera: the eye is at the target"
        );
        Ok(())
    }
}

/// A storm, as its file holds it (checked).
#[derive(Clone, Debug, PartialEq)]
pub struct StormDocument {
    pub clouds: Vec<Cloud>,
    pub splines: Vec<SplineDocument>,
    /// Each spline's bolt, regenerated from it.
    pub bolts: Vec<Bolt>,
    /// The strikes grown by DBM, bolt documents kept as they are.
    pub strikes: Vec<BoltDocument>,
    pub camera: Option<CameraDocument>,
}

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct FileIn {
    clouds: Vec<Box<RawValue>>,
    #[serde(default)]
    splines: Vec<SplineDocument>,
    #[serde(default)]
    bolts: Option<Vec<Box<RawValue>>>,
    #[serde(default)]
    strikes: Vec<Box<RawValue>>,
    #[serde(default)]
    camera: Option<CameraDocument>,
}

#[derive(Serialize)]
struct FileOut<'a> {
    clouds: &'a [Cloud],
    splines: &'a [SplineDocument],
    bolts: Vec<BoltDocument>,
    #[serde(skip_serializing_if = "<[BoltDocument]>::is_empty")]
    strikes: &'a [BoltDocument],
    #[serde(skip_serializing_if = "Option::is_none")]
    camera: Option<CameraDocument>,
}

impl StormDocument {
    /// Parses and checks a storm file's text; `file` names it in errors.
    pub fn parse(text: &str, file: &str) -> anyhow::Result<Self> {
        let text = text.trim_start_matches('\u{feff}');
        let raw: FileIn = serde_json::from_str(text).map_err(|e| {
            anyhow::anyhow!(
                "{file}: not a storm file (JSON with \"clouds\", and optional \"splines\", \
                 \"bolts\" and \"camera\"): {e}"
            )
        })?;
        let clouds = raw
            .clouds
            .iter()
            .enumerate()
            .map(|(k, c)| Cloud::from_json(c.get(), &format!("{file}: clouds[{k}]")))
            .collect::<Result<Vec<_>, _>>()?;
        anyhow::ensure!(!clouds.is_empty(), "{file}: a storm has at least one cloud");
        let bolts = raw
            .splines
            .iter()
            .enumerate()
            .map(|(k, s)| {
                s.bolt()
                    .map_err(|e| anyhow::anyhow!("{file}: splines[{k}]: {e}"))
            })
            .collect::<anyhow::Result<Vec<_>>>()?;
        if let Some(given) = &raw.bolts {
            anyhow::ensure!(
                given.len() == bolts.len(),
                "{file}: {} bolts for {} splines; each spline has its bolt (leave \"bolts\" out \
                 to regenerate them)",
                given.len(),
                bolts.len()
            );
            for (k, (text, bolt)) in given.iter().zip(&bolts).enumerate() {
                let document = BoltDocument::parse(text.get())
                    .map_err(|e| anyhow::anyhow!("{file}: bolts[{k}]: {e}"))?;
                anyhow::ensure!(
                    document.bolt().segments == bolt.segments,
                    "{file}: bolts[{k}] is not the bolt that splines[{k}] and its seed generate \
                     (leave \"bolts\" out to regenerate them)"
                );
            }
        }
        let strikes = raw
            .strikes
            .iter()
            .enumerate()
            .map(|(k, text)| {
                BoltDocument::parse(text.get())
                    .map_err(|e| anyhow::anyhow!("{file}: strikes[{k}]: {e}"))
            })
            .collect::<anyhow::Result<Vec<_>>>()?;
        if let Some(camera) = &raw.camera {
            camera.check().map_err(|e| anyhow::anyhow!("{file}: {e}"))?;
        }
        Ok(Self {
            clouds,
            splines: raw.splines,
            bolts,
            strikes,
            camera: raw.camera,
        })
    }

    /// The document as pretty JSON, each bolt with its model, seed and parameters.
    pub fn to_json(&self) -> String {
        let bolts = self
            .splines
            .iter()
            .zip(&self.bolts)
            .map(|(s, b)| bolt_document(s, b))
            .collect();
        let out = FileOut {
            clouds: &self.clouds,
            splines: &self.splines,
            bolts,
            strikes: &self.strikes,
            camera: self.camera,
        };
        let mut text = serde_json::to_string_pretty(&out).expect("a storm always serialises");
        text.push('\n');
        text
    }
}

/// A spline's bolt as the `bolt` program's document: model "spline", its seed and
/// the spline's parameters.
pub fn bolt_document(spline: &SplineDocument, bolt: &Bolt) -> BoltDocument {
    let params = serde_json::value::to_raw_value(&spline.params())
        .expect("spline parameters always serialise");
    BoltDocument::new(bolt, Some(("spline", params)), Some(spline.seed))
}

/// Which kind of file `text` looks like, by its top level's keys: a storm file holds
/// "clouds", a cloud file "balls" (asked only once a file failed to load as the
/// other, to say why).
fn kind_of(text: &str) -> Option<&'static str> {
    let value: serde_json::Value =
        serde_json::from_str(text.trim_start_matches('\u{feff}')).ok()?;
    let object = value.as_object()?;
    if object.contains_key("clouds") {
        Some("storm")
    } else if object.contains_key("balls") {
        Some("cloud")
    } else {
        None
    }
}

/// The storm file at `path`, read bounded and interruptible (`shell::input_file`).
pub fn load_storm(path: &Path) -> anyhow::Result<StormDocument> {
    let text = crate::shell::input_file::read_text(path)?;
    let file = path.display().to_string();
    StormDocument::parse(&text, &file).map_err(|e| match kind_of(&text) {
        Some("cloud") => {
            anyhow::anyhow!("{file} is a cloud file (it has \"balls\"): load it with --cloud")
        }
        _ => e,
    })
}

/// The cloud in the file at `path`.
pub fn load_cloud(path: &Path) -> anyhow::Result<Cloud> {
    let text = crate::shell::input_file::read_text(path)?;
    let file = path.display().to_string();
    Cloud::from_json(&text, &file).map_err(|e| match kind_of(&text) {
        Some("storm") => anyhow::anyhow!(
            "{file} is a storm file (it has \"clouds\", as --save writes): load it with --storm"
        ),
        _ => e.into(),
    })
}

/// The spline in the file at `path`.
pub fn load_spline(path: &Path) -> anyhow::Result<SplineDocument> {
    let text = crate::shell::input_file::read_text(path)?;
    SplineDocument::parse(&text).with_context(|| path.display().to_string())
}

/// Writes `document` to `path` as the storm file (atomically).
pub fn save(document: &StormDocument, path: &Path) -> anyhow::Result<()> {
    crate::shell::files::write_bytes(path, document.to_json().as_bytes())
        .with_context(|| format!("saving {}", path.display()))
}

/// Writes each spline's bolt, then each grown strike, into `dir` (made if missing)
/// as `bolt-K.json`, the `bolt` program's document. Returns the paths written.
pub fn export_bolts(splines: &Splines, dir: &Path) -> anyhow::Result<Vec<PathBuf>> {
    std::fs::create_dir_all(dir).with_context(|| format!("making {}", dir.display()))?;
    let documents = splines
        .iter()
        .map(|s| bolt_document(s.document(), s.bolt()))
        .chain(splines.strikes().map(|s| s.document().clone()));
    documents
        .enumerate()
        .map(|(k, document)| {
            let path = dir.join(format!("bolt-{}.json", k + 1));
            let text = serde_json::to_string_pretty(&document)? + "\n";
            crate::shell::files::write_bytes(&path, text.as_bytes())
                .with_context(|| format!("exporting {}", path.display()))?;
            Ok(path)
        })
        .collect()
}

#[cfg(test)]
mod tests {
    use super::*;

    fn storm() -> StormDocument {
        let cloud = crate::programs::storm::default_cloud(3);
        let spline =
            super::super::strike::propose(&cloud, super::super::strike::Target::Ground, 9).unwrap();
        StormDocument {
            bolts: vec![spline.bolt().unwrap()],
            strikes: vec![
                super::super::strike::grow(&cloud, super::super::strike::Target::Ground, &[], 4)
                    .unwrap(),
            ],
            clouds: vec![cloud],
            splines: vec![spline],
            camera: Some(CameraDocument {
                eye: Vec3::new(1.0, 2.0, 9.0),
                target: Vec3::new(0.0, -1.0, 0.0),
            }),
        }
    }

    #[test]
    fn a_storm_round_trips_and_its_camera_is_the_same_view() {
        let s = storm();
        let text = s.to_json();
        let back = StormDocument::parse(&text, "s.json").unwrap();
        assert_eq!(back, s);
        assert_eq!(back.to_json(), text);
        let camera = s.camera.unwrap();
        assert!(camera.spherical().eye().abs_diff_eq(camera.eye, 1e-4));
        let bolt_text = serde_json::to_string(&bolt_document(&s.splines[0], &s.bolts[0])).unwrap();
        let cut = BoltDocument::parse(&bolt_text).unwrap();
        assert_eq!(
            cut.bolt(),
            s.bolts[0],
            "a bolt cut out of the file is the bolt"
        );
    }

    #[test]
    fn bad_storm_files_say_what_is_wrong() {
        let good: serde_json::Value = serde_json::from_str(&storm().to_json()).unwrap();
        let refused = |edit: &dyn Fn(&mut serde_json::Value)| {
            let mut v = good.clone();
            edit(&mut v);
            StormDocument::parse(&v.to_string(), "s.json")
                .unwrap_err()
                .to_string()
        };
        let m = refused(&|v| v["bolts"][0]["segments"][0]["end"][0] = 0.5.into());
        assert!(m.contains("bolts[0] is not the bolt"), "{m}");
        let m = refused(&|v| v["splines"][0]["order"] = 9.into());
        assert!(m.contains("splines[0]: order must be at most 8"), "{m}");
        let m = refused(&|v| v["splines"][0]["control"] = serde_json::json!([[0, 0, 0]]));
        assert!(m.contains("at least 4 control points"), "{m}");
        let m = refused(&|v| v["splines"][0]["resolution"] = 0.into());
        assert!(m.contains("resolution must be at least 1"), "{m}");
        let m = refused(&|v| v["weather"] = 1.into());
        assert!(m.contains("unknown field `weather`"), "{m}");
        let m = refused(&|v| v["camera"]["eye"] = serde_json::json!([1e30, 0, 0]));
        assert!(m.contains("camera"), "{m}");
        let m = refused(&|v| v["clouds"][0]["balls"][0]["radius"] = (-1).into());
        assert!(m.contains("clouds[0]"), "{m}");
        let m = refused(&|v| {
            v["splines"][0]["colors"] =
                serde_json::json!({"channel": [1, 1, 1], "glow": [0, 200, 0]})
        });
        assert!(m.contains("splines[0]: a colour component"), "{m}");
        let m = refused(&|v| v["strikes"][0]["segments"][0]["radius"] = (-1).into());
        assert!(m.contains("strikes[0]"), "{m}");
        let m = refused(&|v| v["bolts"] = serde_json::json!([]));
        assert!(m.contains("0 bolts for 1 splines"), "{m}");
        let m = StormDocument::parse("{nope", "s.json")
            .unwrap_err()
            .to_string();
        assert!(m.starts_with("s.json: not a storm file"), "{m}");
        let mut v = good.clone();
        v.as_object_mut().unwrap().remove("bolts");
        let regenerated = StormDocument::parse(&v.to_string(), "s.json").unwrap();
        // (Through a `serde_json::Value` the strikes' parameters come back with their
        // keys sorted: their text differs, their bolts do not.)
        let original = storm();
        assert_eq!(
            (&regenerated.splines, &regenerated.bolts),
            (&original.splines, &original.bolts),
            "bolts left out are regenerated"
        );
        assert_eq!(regenerated.strikes[0].bolt(), original.strikes[0].bolt());
    }
}
