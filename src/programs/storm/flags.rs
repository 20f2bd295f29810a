//! storm's command line: what it shows (`Mode`), what it loads, grows, strikes and
//! writes (`StormFlags`), and the render mode's look (`look::RenderFlags`).

use std::path::PathBuf;

use clouds::GrowthParams;

use super::look::RenderFlags;
use super::strike::StrikeModel;

/// The most growth rounds `--grow` takes (each may add thousands of balls).
pub const MAX_ROUNDS: u32 = 12;
/// Growth: the share of triangles that grow a ball, and the size of the new balls.
pub const GROWTH: GrowthParams = GrowthParams {
    share: 0.015,
    factor: 0.5,
};

/// What storm shows; M cycles them.
#[derive(Clone, Copy, Debug, PartialEq, Eq, clap::ValueEnum)]
pub enum Mode {
    /// Metaball clouds: load, grow, edit, save
    Cloud,
    /// 3-D B-splines and their bolts among the clouds: edit, strike, save
    Spline,
    /// Volumetric clouds lit by the sun, the sky and the bolts inside them
    Render,
}

impl Mode {
    /// The mode M switches to.
    pub fn next(self) -> Self {
        match self {
            Self::Cloud => Self::Spline,
            Self::Spline => Self::Render,
            Self::Render => Self::Cloud,
        }
    }
}

/// What `--strike` strikes from the first cloud.
#[derive(Clone, Copy, Debug, PartialEq, Eq, clap::ValueEnum)]
pub enum StrikeTo {
    /// The ground below it
    Ground,
    /// The second cloud (cloud-to-cloud lightning)
    Cloud,
}

#[derive(clap::Args, Clone, Debug, PartialEq)]
pub struct StormFlags {
    /// What storm shows (M switches in the window)
    #[arg(long, value_enum, default_value_t = Mode::Cloud)]
    pub mode: Mode,
    /// A storm file (JSON: clouds, splines, bolts, camera), as F5 saves it
    #[arg(long, value_name = "FILE", conflicts_with = "clouds")]
    pub storm: Option<PathBuf>,
    /// A cloud file (JSON); repeatable [default: a built-in cumulus]
    #[arg(long = "cloud", value_name = "FILE")]
    pub clouds: Vec<PathBuf>,
    /// A spline file (JSON: order, resolution, control, seed, params); repeatable
    #[arg(long = "spline", value_name = "FILE")]
    pub splines: Vec<PathBuf>,
    /// Propose a strike from the first cloud, after growth: to the ground, or to the
    /// second cloud
    #[arg(long, value_enum, value_name = "TO")]
    pub strike: Option<StrikeTo>,
    /// How `--strike` makes the strike: a spline to edit, or grown by the dielectric
    /// breakdown model around the other clouds
    #[arg(long, value_enum, value_name = "MODEL", default_value_t = StrikeModel::Spline)]
    pub strike_model: StrikeModel,
    /// Growth rounds before the first frame
    #[arg(long, value_name = "K", default_value_t = 0,
          value_parser = clap::value_parser!(u32).range(0..=i64::from(MAX_ROUNDS)))]
    pub grow: u32,
    /// Write the clouds' mesh, after growth, as OBJ with normals
    #[arg(long, value_name = "FILE")]
    pub export_obj: Option<PathBuf>,
    /// Write the storm file (clouds, splines, bolts, camera), after growth and the
    /// strike; F5 in the window saves there too and F9 loads [default for F5 and F9:
    /// storm.json]
    #[arg(long, value_name = "FILE")]
    pub save: Option<PathBuf>,
    /// Write the render mode's medium as OpenVDB (a `density` grid on the bake's
    /// voxels, in world units), after growth; F6 in the window exports there too
    /// [default for F6: storm.vdb]
    #[arg(long, value_name = "FILE")]
    pub export_vdb: Option<PathBuf>,
    /// With --export-vdb (and F6): the bolts' light as a second grid, `light`
    #[arg(long)]
    pub vdb_light: bool,
    /// Write each spline's bolt into DIR as bolt-K.json (the `bolt` program's format)
    #[arg(long, value_name = "DIR")]
    pub export_bolts: Option<PathBuf>,
    /// A bolt among the clouds (the JSON of `bolt`), drawn as lines; repeatable
    #[arg(long = "bolt", value_name = "FILE")]
    pub bolts: Vec<PathBuf>,
    /// Write the clouds (after growth) and the bolts as one glTF 2.0 scene with named
    /// nodes: FILE.glb binary, FILE.gltf JSON
    #[arg(long, value_name = "FILE")]
    pub export_gltf: Option<PathBuf>,
    #[command(flatten)]
    pub gltf: crate::programs::gltf::GltfFlags,
    #[command(flatten)]
    pub look: RenderFlags,
    /// The strikes' flash in N frames (headless: N frames over 0.6 s; in a window it
    /// comes again every 2 s): the leader growing through the cloud, then two to four
    /// return strokes (seeded)
    #[arg(long, value_name = "N", value_parser = clap::value_parser!(u32).range(2..=10000))]
    pub animate: Option<u32>,
}
