//! The `bolt` program: any lightning model's bolt as JSON or OBJ lines on stdout.

use glam::Vec3;
use lightning::{Bolt, BranchingParams, PaperParams, SparkParams, Sphere, SplineParams, Target};
use serde_json::{Value, json};

pub const USAGE: &str =
    "usage: bolt [--model spark|branching|paper|spline] [--start X,Y,Z] [--end X,Y,Z]
            [--max-angle DEG] [--mean-length L] [--branch-prob P] [--max-branch-angle DEG]
            [--mean-branch-length L] [--control X,Y,Z:X,Y,Z:...] [--order K] [--resolution N]
            [--sphere X,Y,Z,R]... [--radius R] [--branch-range MIN,MAX] [--budget N]
            [--seed N] [--format json|obj]

Prints one bolt on stdout. Defaults: model spark from 0,0,0 to 1,0,0 with max angle 60
and mean length 0.01; branching adds mean length 0.1, branch probability 0.1, max
branch angle 20 and mean branch length 0.5; paper uses Table 1 from 0,2,0 to 0,-2,0
(or the nearest --sphere); spline follows --control (order 3, resolution 64).
JSON: {\"model\", \"seed\", \"params\", \"segments\": [{\"start\", \"end\", \"depth\",
\"radius\", \"parent\"}]} with the main channel first and in order. --budget (default
1000000) caps the segments: a bolt that needs more is an error.";

#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Model {
    Spark,
    Branching,
    Paper,
    Spline,
}

#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Format {
    Json,
    Obj,
}

#[derive(Debug, Default)]
struct Raw {
    model: Option<Model>,
    start: Option<Vec3>,
    end: Option<Vec3>,
    max_angle: Option<f32>,
    mean_length: Option<f32>,
    branch_prob: Option<f32>,
    max_branch_angle: Option<f32>,
    mean_branch_length: Option<f32>,
    control: Option<Vec<Vec3>>,
    order: Option<usize>,
    resolution: Option<usize>,
    spheres: Vec<Sphere>,
    radius: Option<f32>,
    branch_range: Option<(usize, usize)>,
    budget: Option<usize>,
    seed: u64,
    format: Option<Format>,
}

pub enum Request {
    Help,
    Bolt { text: String },
}

fn number<T: std::str::FromStr>(flag: &str, text: &str) -> Result<T, String> {
    text.trim()
        .parse()
        .map_err(|_| format!("{flag} expects a number, got {text:?}"))
}

fn vector(flag: &str, text: &str) -> Result<Vec3, String> {
    let parts: Vec<&str> = text.split(',').collect();
    if parts.len() != 3 {
        return Err(format!("{flag} expects X,Y,Z, got {text:?}"));
    }
    let v: Result<Vec<f32>, String> = parts.iter().map(|p| number(flag, p)).collect();
    let v = v?;
    Ok(Vec3::new(v[0], v[1], v[2]))
}

fn parse(args: &[String]) -> Result<Option<Raw>, String> {
    let mut raw = Raw::default();
    let mut it = args.iter();
    while let Some(flag) = it.next() {
        if flag == "-h" || flag == "--help" {
            return Ok(None);
        }
        let mut value = || it.next().ok_or_else(|| format!("{flag} needs a value"));
        match flag.as_str() {
            "--model" => {
                raw.model = Some(match value()?.as_str() {
                    "spark" => Model::Spark,
                    "branching" => Model::Branching,
                    "paper" => Model::Paper,
                    "spline" => Model::Spline,
                    other => {
                        return Err(format!(
                            "--model expects spark, branching, paper or spline, got {other:?}"
                        ));
                    }
                })
            }
            "--start" => raw.start = Some(vector(flag, value()?)?),
            "--end" => raw.end = Some(vector(flag, value()?)?),
            "--max-angle" => raw.max_angle = Some(number(flag, value()?)?),
            "--mean-length" => raw.mean_length = Some(number(flag, value()?)?),
            "--branch-prob" => raw.branch_prob = Some(number(flag, value()?)?),
            "--max-branch-angle" => raw.max_branch_angle = Some(number(flag, value()?)?),
            "--mean-branch-length" => raw.mean_branch_length = Some(number(flag, value()?)?),
            "--control" => {
                let points: Result<Vec<Vec3>, String> =
                    value()?.split(':').map(|p| vector(flag, p)).collect();
                raw.control = Some(points?);
            }
            "--order" => raw.order = Some(number(flag, value()?)?),
            "--resolution" => raw.resolution = Some(number(flag, value()?)?),
            "--sphere" => {
                let text = value()?;
                let v: Result<Vec<f32>, String> =
                    text.split(',').map(|p| number(flag, p)).collect();
                match v?.as_slice() {
                    [x, y, z, r] => raw.spheres.push(Sphere {
                        centre: Vec3::new(*x, *y, *z),
                        radius: *r,
                    }),
                    _ => return Err(format!("--sphere expects X,Y,Z,R, got {text:?}")),
                }
            }
            "--radius" => raw.radius = Some(number(flag, value()?)?),
            "--branch-range" => {
                let text = value()?;
                let (a, b) = text
                    .split_once(',')
                    .ok_or_else(|| format!("--branch-range expects MIN,MAX, got {text:?}"))?;
                raw.branch_range = Some((number(flag, a)?, number(flag, b)?));
            }
            "--budget" => raw.budget = Some(number(flag, value()?)?),
            "--seed" => raw.seed = number(flag, value()?)?,
            "--format" => {
                raw.format = Some(match value()?.as_str() {
                    "json" => Format::Json,
                    "obj" => Format::Obj,
                    other => return Err(format!("--format expects json or obj, got {other:?}")),
                })
            }
            other => return Err(format!("unknown argument {other:?}")),
        }
    }
    Ok(Some(raw))
}

fn v(p: Vec3) -> Value {
    json!([p.x, p.y, p.z])
}

fn spark_params(raw: &Raw, mean_default: f32) -> SparkParams {
    let d = SparkParams::default();
    SparkParams {
        start: raw.start.unwrap_or(d.start),
        end: raw.end.unwrap_or(d.end),
        max_angle_deg: raw.max_angle.unwrap_or(d.max_angle_deg),
        mean_length: raw.mean_length.unwrap_or(mean_default),
        radius: raw.radius.unwrap_or(d.radius),
        budget: raw.budget.unwrap_or(d.budget),
    }
}

/// The bolt and its parameters as JSON, for the request in `raw`.
fn generate(raw: &Raw) -> Result<(Bolt, Value), lightning::LightningError> {
    match raw.model.unwrap_or(Model::Spark) {
        Model::Spark => {
            let p = spark_params(raw, SparkParams::default().mean_length);
            let params = json!({"start": v(p.start), "end": v(p.end), "max_angle": p.max_angle_deg, "mean_length": p.mean_length, "radius": p.radius, "budget": p.budget});
            Ok((lightning::spark(&p, raw.seed)?, params))
        }
        Model::Branching => {
            let d = BranchingParams::default();
            let p = BranchingParams {
                spark: spark_params(raw, d.spark.mean_length),
                branch_probability: raw.branch_prob.unwrap_or(d.branch_probability),
                max_branch_angle_deg: raw.max_branch_angle.unwrap_or(d.max_branch_angle_deg),
                mean_branch_length: raw.mean_branch_length.unwrap_or(d.mean_branch_length),
                branch_range: raw.branch_range,
                ..d
            };
            let params = json!({"start": v(p.spark.start), "end": v(p.spark.end), "max_angle": p.spark.max_angle_deg, "mean_length": p.spark.mean_length,
                "branch_prob": p.branch_probability, "max_branch_angle": p.max_branch_angle_deg, "mean_branch_length": p.mean_branch_length,
                "max_depth": p.max_depth, "radius": p.spark.radius, "branch_range": p.branch_range, "budget": p.spark.budget});
            Ok((lightning::branching(&p, raw.seed)?, params))
        }
        Model::Paper => {
            let d = PaperParams::default();
            let mut leader = d.leader;
            if let Some(a) = raw.max_angle {
                leader.max_segment_angle_deg = a;
            }
            if let Some(l) = raw.mean_length {
                leader.mean_segment_length = l;
            }
            if let Some(p) = raw.branch_prob {
                leader.branch_probability = p;
            }
            if let Some(a) = raw.max_branch_angle {
                leader.max_branch_angle_deg = a;
            }
            if let Some(l) = raw.mean_branch_length {
                leader.mean_branch_length = l;
            }
            if let Some(r) = raw.radius {
                leader.radius = r;
            }
            let target = match (&raw.spheres[..], raw.end) {
                ([], end) => Target::Point(end.unwrap_or(Vec3::new(0.0, -2.0, 0.0))),
                (spheres, _) => Target::NearestSphere(spheres.to_vec()),
            };
            let p = PaperParams {
                start: raw.start.unwrap_or(d.start),
                target,
                leader,
                branch_range: raw.branch_range,
                budget: raw.budget.unwrap_or(d.budget),
                ..d
            };
            let end = p.target.resolve(p.start)?;
            let params = json!({"start": v(p.start), "target": v(end), "max_segment_angle": leader.max_segment_angle_deg, "mean_segment_length": leader.mean_segment_length,
                "branch_prob": leader.branch_probability, "max_branch_angle": leader.max_branch_angle_deg, "mean_branch_length": leader.mean_branch_length,
                "radius": leader.radius, "leader_angle_factor": p.leader_angle_factor, "min_branch_prob": p.min_branch_probability, "branch_range": p.branch_range, "budget": p.budget});
            Ok((lightning::paper(&p, raw.seed)?, params))
        }
        Model::Spline => {
            let d = SplineParams::default();
            let p = SplineParams {
                control: raw.control.clone().unwrap_or(d.control.clone()),
                order: raw.order.unwrap_or(d.order),
                resolution: raw.resolution.unwrap_or(d.resolution),
                mean_segment_length: raw.mean_length.unwrap_or(d.mean_segment_length),
                branch_probability: raw.branch_prob.unwrap_or(d.branch_probability),
                mean_branch_length: raw.mean_branch_length.unwrap_or(d.mean_branch_length),
                radius: raw.radius.unwrap_or(d.radius),
                branch_range: raw.branch_range,
                budget: raw.budget.unwrap_or(d.budget),
                ..d
            };
            let params = json!({"control": p.control.iter().map(|c| v(*c)).collect::<Vec<_>>(), "order": p.order, "resolution": p.resolution,
                "mean_angle": p.mean_angle_deg, "mean_segment_length": p.mean_segment_length, "branch_prob": p.branch_probability,
                "mean_branch_length": p.mean_branch_length, "radius": p.radius, "branch_range": p.branch_range, "budget": p.budget});
            Ok((lightning::spline(&p, raw.seed)?, params))
        }
    }
}

/// Prints every float as the shortest decimal of its f32 (0.1, not 0.10000000149).
fn shortest_floats(value: Value) -> Value {
    match value {
        Value::Number(n) if n.is_f64() => {
            let shortest = n
                .as_f64()
                .map(|f| (f as f32).to_string())
                .and_then(|s| s.parse::<f64>().ok());
            shortest
                .and_then(serde_json::Number::from_f64)
                .map_or(Value::Number(n), Value::Number)
        }
        Value::Array(items) => Value::Array(items.into_iter().map(shortest_floats).collect()),
        Value::Object(map) => Value::Object(
            map.into_iter()
                .map(|(k, v)| (k, shortest_floats(v)))
                .collect(),
        ),
        other => other,
    }
}

/// Runs `bolt` with `args`: the text to print, or an error message.
pub fn run(args: &[String]) -> Result<Request, String> {
    let Some(raw) = parse(args)? else {
        return Ok(Request::Help);
    };
    let (bolt, params) = generate(&raw).map_err(|e| e.to_string())?;
    let text = match raw.format.unwrap_or(Format::Json) {
        Format::Obj => bolt.to_obj(),
        Format::Json => {
            let model = match raw.model.unwrap_or(Model::Spark) {
                Model::Spark => "spark",
                Model::Branching => "branching",
                Model::Paper => "paper",
                Model::Spline => "spline",
            };
            let segments: Vec<Value> = bolt
                .segments
                .iter()
                .map(|s| json!({"start": v(s.start), "end": v(s.end), "depth": s.depth, "radius": s.radius, "parent": s.parent}))
                .collect();
            let document = shortest_floats(
                json!({"model": model, "seed": raw.seed, "params": params, "segments": segments}),
            );
            let mut text = serde_json::to_string(&document).map_err(|e| e.to_string())?;
            text.push('\n');
            text
        }
    };
    Ok(Request::Bolt { text })
}
