//! The `bolt` program: any lightning model's bolt as JSON or OBJ lines on stdout.
//! Its options are a clap struct; the document is a `lightning::document::BoltDocument`
//! whose `model` and `params` are serde's rendering of [`ModelParams`].

use std::path::{Path, PathBuf};

use clap::{Parser, ValueEnum};
use glam::Vec3;
use lightning::document::BoltDocument;
use lightning::{BranchingParams, PaperParams, SparkParams, Sphere, SplineParams, Target};
use serde::{Deserialize, Serialize};

const AFTER_HELP: &str = "\
Defaults: model spark from 0,0,0 to 1,0,0 with max angle 60 and mean length 0.01;
branching adds mean length 0.1, branch probability 0.1, max branch angle 20 and mean
branch length 0.5; paper uses Table 1 from 0,2,0 to 0,-2,0 (or the nearest --sphere);
spline follows --control (order 3, resolution 64); dbm grows from --start (default
0,4,0) on a --grid of 64 cells to --target (default the ground at y 0) around any
--obstacle, with --eta 2 and the fslg solver (see docs/DBM.md).

JSON: {\"model\", \"seed\", \"params\", \"segments\": [{\"start\", \"end\", \"depth\",
\"radius\", \"parent\"}]} with the main channel first and in order; \"params\" holds the
model's parameters. --budget (default 1000000) caps the segments: a bolt that needs
more is an error.

glb and gltf: glTF 2.0 (binary, or JSON with the buffer inside) with the bolt as closed
tubes in an emissive material (KHR_materials_emissive_strength); --sides, --glow-shell,
--lines and --growth-animation shape it. Binary glTF is not written to a terminal: redirect
stdout or give --out. --out FILE writes the file whole or not at all; without
--format, its extension (.json, .obj, .glb, .gltf) picks the format.

Exit codes: 0 success, 1 the bolt could not be written, 2 bad input.";

#[derive(Clone, Copy, Debug, PartialEq, Eq, ValueEnum)]
pub enum Model {
    Spark,
    Branching,
    Paper,
    Spline,
    /// The dielectric breakdown model: grown on a grid around obstacles
    Dbm,
}

#[derive(Clone, Copy, Debug, PartialEq, Eq, ValueEnum)]
pub enum Format {
    Json,
    Obj,
    /// Binary glTF 2.0
    Glb,
    /// glTF 2.0 JSON with the buffer embedded
    Gltf,
}

impl Format {
    /// The format a file name's extension names, if any.
    pub fn of_path(path: &Path) -> Option<Self> {
        let extension = path.extension()?.to_str()?.to_ascii_lowercase();
        Self::value_variants().iter().copied().find(|f| {
            f.to_possible_value()
                .is_some_and(|v| v.get_name() == extension)
        })
    }

    /// Whether the output is binary (never printed to a terminal).
    pub fn is_binary(self) -> bool {
        self == Self::Glb
    }
}

/// What `bolt` could not do with its arguments: bad input, exit code 2.
#[derive(Debug, thiserror::Error)]
pub enum BoltError {
    #[error(transparent)]
    Lightning(#[from] lightning::LightningError),
    #[error(transparent)]
    Export(#[from] export::ExportError),
    #[error("--format {format} does not match --out {path} (its extension names {named})")]
    FormatMismatch {
        format: String,
        path: String,
        named: String,
    },
}

/// Control points `X,Y,Z:X,Y,Z:...`.
#[derive(Clone, Debug, PartialEq)]
pub struct Points(pub Vec<Vec3>);

#[derive(Parser, Debug)]
#[command(
    name = "bolt",
    about = "Prints one lightning bolt of any model on stdout, as JSON or OBJ lines",
    after_help = AFTER_HELP
)]
pub struct BoltArgs {
    #[arg(long, value_enum, default_value_t = Model::Spark)]
    pub model: Model,
    #[arg(long, value_name = "X,Y,Z", allow_hyphen_values = true, value_parser = vector)]
    pub start: Option<Vec3>,
    #[arg(long, value_name = "X,Y,Z", allow_hyphen_values = true, value_parser = vector)]
    pub end: Option<Vec3>,
    /// Largest turn of a segment, degrees
    #[arg(long, value_name = "DEG", allow_hyphen_values = true)]
    pub max_angle: Option<f32>,
    #[arg(long, value_name = "L", allow_hyphen_values = true)]
    pub mean_length: Option<f32>,
    #[arg(long, value_name = "P", allow_hyphen_values = true)]
    pub branch_prob: Option<f32>,
    #[arg(long, value_name = "DEG", allow_hyphen_values = true)]
    pub max_branch_angle: Option<f32>,
    #[arg(long, value_name = "L", allow_hyphen_values = true)]
    pub mean_branch_length: Option<f32>,
    /// The spline's control points
    #[arg(long, value_name = "X,Y,Z:X,Y,Z:...", allow_hyphen_values = true, value_parser = points)]
    pub control: Option<Points>,
    #[arg(long, value_name = "K", allow_negative_numbers = true)]
    pub order: Option<usize>,
    #[arg(long, value_name = "N", allow_negative_numbers = true)]
    pub resolution: Option<usize>,
    /// A sphere the paper model may strike (the nearest is struck); repeatable
    #[arg(long = "sphere", value_name = "X,Y,Z,R", allow_hyphen_values = true, value_parser = sphere)]
    pub spheres: Vec<Sphere>,
    #[arg(long, value_name = "R", allow_hyphen_values = true)]
    pub radius: Option<f32>,
    /// Regenerate until the branch count is in MIN..=MAX
    #[arg(long, value_name = "MIN,MAX", allow_hyphen_values = true, value_parser = range)]
    pub branch_range: Option<(usize, usize)>,
    #[arg(long, value_name = "N", allow_negative_numbers = true)]
    pub budget: Option<usize>,
    /// Paper model: turn about random axes, not the fixed +z (the bolt is not flat)
    #[arg(long)]
    pub three_d: bool,
    #[arg(
        long,
        value_name = "N",
        default_value_t = 0,
        allow_negative_numbers = true
    )]
    pub seed: u64,
    /// The output's format [default: from --out's extension, or json]
    #[arg(long, value_enum)]
    pub format: Option<Format>,
    /// Write to FILE (whole or not at all) instead of stdout
    #[arg(long, value_name = "FILE")]
    pub out: Option<PathBuf>,
    #[command(flatten)]
    pub gltf: crate::programs::gltf::GltfFlags,
    #[command(flatten)]
    pub dbm: crate::programs::dbm_flags::DbmFlags,
}

/// The model and its parameters, as `"model": NAME, "params": {...}` in the bolt file
/// (`lightning::document`).
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(tag = "model", content = "params", rename_all = "lowercase")]
pub enum ModelParams {
    Spark(SparkParams),
    Branching(BranchingParams),
    Paper(PaperParams),
    Spline(SplineParams),
    Dbm(lightning::dbm::DbmParams),
}

impl ModelParams {
    /// The file's `model` and `params`, the parameters as serde writes them (an f32's
    /// shortest digits: 0.1, not 0.10000000149011612).
    pub fn metadata(&self) -> (String, Box<serde_json::value::RawValue>) {
        #[derive(Deserialize)]
        struct Tagged {
            model: String,
            params: Box<serde_json::value::RawValue>,
        }
        let text = serde_json::to_string(self).expect("parameters always serialise");
        let tagged: Tagged = serde_json::from_str(&text).expect("written just now");
        (tagged.model, tagged.params)
    }
}

fn number<T: std::str::FromStr>(text: &str) -> Result<T, String> {
    text.trim()
        .parse()
        .map_err(|_| format!("expected a number, got {text:?}"))
}

fn vector(text: &str) -> Result<Vec3, String> {
    let parts: Vec<&str> = text.split(',').collect();
    if parts.len() != 3 {
        return Err(format!("expected X,Y,Z, got {text:?}"));
    }
    let v = parts
        .iter()
        .map(|p| number(p))
        .collect::<Result<Vec<f32>, _>>()?;
    Ok(Vec3::new(v[0], v[1], v[2]))
}

fn points(text: &str) -> Result<Points, String> {
    text.split(':')
        .map(vector)
        .collect::<Result<_, _>>()
        .map(Points)
}

fn sphere(text: &str) -> Result<Sphere, String> {
    let v = text
        .split(',')
        .map(number)
        .collect::<Result<Vec<f32>, _>>()?;
    match v.as_slice() {
        [x, y, z, r] => Ok(Sphere {
            centre: Vec3::new(*x, *y, *z),
            radius: *r,
        }),
        _ => Err(format!("expected X,Y,Z,R, got {text:?}")),
    }
}

fn range(text: &str) -> Result<(usize, usize), String> {
    let (a, b) = text
        .split_once(',')
        .ok_or_else(|| format!("expected MIN,MAX, got {text:?}"))?;
    Ok((number(a)?, number(b)?))
}

impl BoltArgs {
    fn spark(&self, mean_default: f32) -> SparkParams {
        let d = SparkParams::default();
        SparkParams {
            start: self.start.unwrap_or(d.start),
            end: self.end.unwrap_or(d.end),
            max_angle_deg: self.max_angle.unwrap_or(d.max_angle_deg),
            mean_length: self.mean_length.unwrap_or(mean_default),
            radius: self.radius.unwrap_or(d.radius),
            budget: self.budget.unwrap_or(d.budget),
        }
    }

    /// The bolt and its parameters for these arguments.
    pub fn generate(&self) -> Result<BoltDocument, lightning::LightningError> {
        let (bolt, model) = match self.model {
            Model::Spark => {
                let p = self.spark(SparkParams::default().mean_length);
                (lightning::spark(&p, self.seed)?, ModelParams::Spark(p))
            }
            Model::Branching => {
                let d = BranchingParams::default();
                let p = BranchingParams {
                    spark: self.spark(d.spark.mean_length),
                    branch_probability: self.branch_prob.unwrap_or(d.branch_probability),
                    max_branch_angle_deg: self.max_branch_angle.unwrap_or(d.max_branch_angle_deg),
                    mean_branch_length: self.mean_branch_length.unwrap_or(d.mean_branch_length),
                    branch_range: self.branch_range,
                    ..d
                };
                (
                    lightning::branching(&p, self.seed)?,
                    ModelParams::Branching(p),
                )
            }
            Model::Paper => {
                let p = self.paper();
                (lightning::paper(&p, self.seed)?, ModelParams::Paper(p))
            }
            Model::Spline => {
                let d = SplineParams::default();
                let p = SplineParams {
                    control: self.control.clone().map_or(d.control.clone(), |c| c.0),
                    order: self.order.unwrap_or(d.order),
                    resolution: self.resolution.unwrap_or(d.resolution),
                    mean_segment_length: self.mean_length.unwrap_or(d.mean_segment_length),
                    branch_probability: self.branch_prob.unwrap_or(d.branch_probability),
                    mean_branch_length: self.mean_branch_length.unwrap_or(d.mean_branch_length),
                    radius: self.radius.unwrap_or(d.radius),
                    branch_range: self.branch_range,
                    budget: self.budget.unwrap_or(d.budget),
                    ..d
                };
                (lightning::spline(&p, self.seed)?, ModelParams::Spline(p))
            }
            Model::Dbm => {
                let p = self.dbm.params(self.start, self.radius);
                let grown = lightning::dbm::dbm(&p, self.seed)?;
                let budget = self.budget.unwrap_or(lightning::DEFAULT_BUDGET);
                if grown.bolt.segments.len() > budget {
                    return Err(lightning::LightningError::BudgetExceeded { budget });
                }
                (grown.bolt, ModelParams::Dbm(p))
            }
        };
        let (name, params) = model.metadata();
        Ok(BoltDocument::new(
            &bolt,
            Some((&name, params)),
            Some(self.seed),
        ))
    }

    fn paper(&self) -> PaperParams {
        let d = PaperParams::default();
        let mut leader = d.leader;
        if let Some(a) = self.max_angle {
            leader.max_segment_angle_deg = a;
        }
        if let Some(l) = self.mean_length {
            leader.mean_segment_length = l;
        }
        if let Some(p) = self.branch_prob {
            leader.branch_probability = p;
        }
        if let Some(a) = self.max_branch_angle {
            leader.max_branch_angle_deg = a;
        }
        if let Some(l) = self.mean_branch_length {
            leader.mean_branch_length = l;
        }
        if let Some(r) = self.radius {
            leader.radius = r;
        }
        let target = match (&self.spheres[..], self.end) {
            ([], end) => Target::Point(end.unwrap_or(Vec3::new(0.0, -2.0, 0.0))),
            (spheres, _) => Target::NearestSphere(spheres.to_vec()),
        };
        PaperParams {
            start: self.start.unwrap_or(d.start),
            target,
            leader,
            branch_range: self.branch_range,
            budget: self.budget.unwrap_or(d.budget),
            three_d: self.three_d,
            ..d
        }
    }

    /// The format asked for: `--format`, else `--out`'s extension, else JSON; a
    /// `--format` that `--out`'s extension contradicts is an error.
    pub fn format(&self) -> Result<Format, BoltError> {
        let named = self.out.as_deref().and_then(Format::of_path);
        match (self.format, named) {
            (Some(f), Some(n)) if f != n => Err(BoltError::FormatMismatch {
                format: format!("{f:?}").to_lowercase(),
                path: self
                    .out
                    .as_deref()
                    .unwrap_or(Path::new(""))
                    .display()
                    .to_string(),
                named: format!("{n:?}").to_lowercase(),
            }),
            (f, n) => Ok(f.or(n).unwrap_or(Format::Json)),
        }
    }

    /// The bytes to write (`Output::bytes`).
    pub fn output(&self) -> Result<Vec<u8>, BoltError> {
        let mut bytes = Vec::new();
        self.prepare()?
            .write_to(&mut bytes)
            .expect("writing to memory");
        Ok(bytes)
    }

    /// The bolt, generated, ready to be written in the asked format.
    pub fn prepare(&self) -> Result<Output, BoltError> {
        let format = self.format()?;
        let document = self.generate()?;
        Ok(match format {
            Format::Obj => Output::Obj(document.bolt()),
            Format::Json => Output::Json(document),
            Format::Glb | Format::Gltf => {
                let bolt = document.bolt();
                let style = self
                    .gltf
                    .style(raytrace::CHANNEL_COLOR, raytrace::GLOW_COLOR);
                let mut scene = export::Export::new();
                scene.bolt("bolt", &bolt, &style)?;
                Output::Bytes(scene.finish(if format == Format::Glb {
                    export::Format::Glb
                } else {
                    export::Format::Gltf
                })?)
            }
        })
    }
}

/// A generated bolt in its output format, written by streaming: the JSON document or
/// OBJ lines go straight to the file, never whole into memory.
pub enum Output {
    Obj(lightning::Bolt),
    Json(lightning::document::BoltDocument),
    /// A glTF export.
    Bytes(Vec<u8>),
}

impl Output {
    /// Writes the output into `w`: the JSON document or OBJ lines (ending in a
    /// newline), or the glTF export.
    pub fn write_to(&self, w: &mut dyn std::io::Write) -> std::io::Result<()> {
        match self {
            Self::Obj(bolt) => bolt.write_obj(w),
            Self::Json(document) => {
                serde_json::to_writer(&mut *w, document)?;
                writeln!(w)
            }
            Self::Bytes(bytes) => w.write_all(bytes),
        }
    }
}

/// Runs `bolt`: writes the bolt to `--out` or stdout. Refused arguments are bad input
/// (exit 2); a write that fails is a runtime error (exit 1); a closed stdout ends it
/// quietly.
pub fn run(args: &BoltArgs) -> anyhow::Result<()> {
    use std::io::{IsTerminal, Write};
    let bad = |e: anyhow::Error| crate::shell::run::BadParameters(e);
    let binary = args.format().is_ok_and(|f| f.is_binary());
    if binary && args.out.is_none() && std::io::stdout().is_terminal() {
        return Err(bad(anyhow::anyhow!(
            "binary glTF is not written to a terminal: redirect stdout or give --out FILE"
        ))
        .into());
    }
    let output = args.prepare().map_err(|e| bad(e.into()))?;
    match &args.out {
        Some(path) => crate::shell::files::write_atomic(path, |w| Ok(output.write_to(w)?))
            .map_err(|e| e.context("writing the bolt")),
        None => {
            let mut out = std::io::BufWriter::new(std::io::stdout().lock());
            match output.write_to(&mut out).and_then(|()| out.flush()) {
                Ok(()) => Ok(()),
                Err(e) if e.kind() == std::io::ErrorKind::BrokenPipe => {
                    Err(crate::shell::stdout::StdoutClosed.into())
                }
                Err(e) => Err(anyhow::Error::from(e).context("writing the bolt")),
            }
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn args(list: &[&str]) -> BoltArgs {
        BoltArgs::try_parse_from(std::iter::once("bolt").chain(list.iter().copied())).unwrap()
    }

    #[test]
    fn the_document_reads_back_as_it_was_written() {
        for model in ["spark", "branching", "paper", "spline"] {
            let a = args(&["--model", model, "--seed", "3"]);
            let text = a.output().unwrap();
            let back = BoltDocument::parse(std::str::from_utf8(&text).unwrap()).unwrap();
            assert_eq!(back, a.generate().unwrap(), "{model}");
            assert_eq!(back.model.as_deref(), Some(model));
        }
    }

    #[test]
    fn params_keep_their_documented_names() {
        let json = |list: &[&str]| -> serde_json::Value {
            serde_json::from_slice(&args(list).output().unwrap()).unwrap()
        };
        let doc = json(&["--model", "branching"]);
        for key in [
            "max_angle",
            "mean_length",
            "branch_prob",
            "max_branch_angle",
        ] {
            assert!(
                doc["params"].get(key).is_some(),
                "{key} in {}",
                doc["params"]
            );
        }
        assert_eq!(doc["params"]["mean_length"].to_string(), "0.1");
        let paper = json(&["--model", "paper", "--sphere", "0,-3,0,0.5"]);
        assert!(paper["params"]["target"]["nearest_sphere"].is_array());
    }

    #[test]
    fn the_format_comes_from_the_flag_or_the_file_name() {
        assert_eq!(args(&[]).format().unwrap(), Format::Json);
        assert_eq!(args(&["--out", "x.GLB"]).format().unwrap(), Format::Glb);
        assert_eq!(args(&["--out", "x.txt"]).format().unwrap(), Format::Json);
        assert_eq!(
            args(&["--format", "gltf", "--out", "x"]).format().unwrap(),
            Format::Gltf
        );
        assert!(matches!(
            args(&["--format", "glb", "--out", "x.obj"]).format(),
            Err(BoltError::FormatMismatch { .. })
        ));
        let glb = args(&["--format", "glb", "--model", "branching"])
            .output()
            .unwrap();
        assert_eq!(&glb[..4], b"glTF");
    }

    #[test]
    fn shapes_of_values_are_checked() {
        assert!(vector("1,2").is_err());
        assert!(sphere("1,2,3").is_err());
        assert!(range("3").is_err());
        assert_eq!(points("0,0,0:1,1,1").unwrap().0.len(), 2);
    }
}
