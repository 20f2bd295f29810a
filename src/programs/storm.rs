//! storm: the seed's metaball clouds (cloud mode). Clouds load from JSON files (or a
//! default cumulus), grow by `--grow K` rounds, and are drawn by the raster pass with
//! the seed's normal-based shading: light from straight above, a dim one from below
//! and one from a diagonal. Keys beside the common ones: J a growth round, R three
//! random balls, T and Shift+T the threshold up and down; each edit re-meshes only
//! the chunks it touches and replaces the mesh at once.
//!
//! Not built yet: placing and selecting balls with the mouse, undo, the spline bolt
//! and lightning among the clouds (the other modes).

use std::path::PathBuf;

use anyhow::{Context, bail};
use clouds::{Cloud, CloudMesh, FieldFunction, GrowthParams, Mesher, Metaball, grow};
use glam::{Mat4, Vec3};

use crate::logic::camera::SphericalCamera;
use crate::logic::input::{InputEvent, Key};
use crate::logic::light::{Lights, PointLight};
use crate::logic::material::Material;
use crate::logic::random::SplitMix64;
use crate::logic::scene::{MeshId, Scene};
use crate::render::{Frame, GpuSetup, RasterPass};
use crate::shell::{InputContext, Program, Stage};

/// The most growth rounds `--grow` takes (each may add thousands of balls).
pub const MAX_ROUNDS: u32 = 12;
/// How much T and Shift+T move the threshold.
pub const THRESHOLD_STEP: f32 = 1.1;
/// Growth: the share of triangles that grow a ball, and the size of the new balls.
pub const GROWTH: GrowthParams = GrowthParams {
    share: 0.015,
    factor: 0.5,
};
const CLOUD_WHITE: Material = Material::new(
    Vec3::new(0.3, 0.31, 0.34),
    Vec3::new(0.85, 0.85, 0.88),
    Vec3::new(0.05, 0.05, 0.05),
    8.0,
);

#[derive(clap::Args, Clone, Debug, PartialEq)]
pub struct StormFlags {
    /// What storm shows: `cloud` (the only mode built so far)
    #[arg(long, value_name = "MODE", default_value = "cloud")]
    pub mode: String,
    /// A cloud file (JSON); repeatable [default: a built-in cumulus]
    #[arg(long = "cloud", value_name = "FILE")]
    pub clouds: Vec<PathBuf>,
    /// Growth rounds before the first frame
    #[arg(long, value_name = "K", default_value_t = 0,
          value_parser = clap::value_parser!(u32).range(0..=i64::from(MAX_ROUNDS)))]
    pub grow: u32,
    /// Write the clouds' mesh, after growth, as OBJ with normals
    #[arg(long, value_name = "FILE")]
    pub export_obj: Option<PathBuf>,
    /// Write the cloud, after growth, as JSON (one cloud only)
    #[arg(long, value_name = "FILE")]
    pub save: Option<PathBuf>,
}

/// The built-in cumulus: a flat base of large balls and a few on top.
pub fn default_cloud(seed: u64) -> Cloud {
    let mut cloud = Cloud::new(FieldFunction::Wyvill);
    cloud.seed = seed;
    cloud.grid = 72;
    for (x, y, z, r) in [
        (-1.6, 0.0, 0.0, 1.0),
        (-0.4, 0.1, 0.3, 1.25),
        (0.9, 0.0, -0.2, 1.1),
        (2.0, -0.1, 0.2, 0.85),
        (-0.8, 0.9, 0.0, 0.9),
        (0.5, 1.1, 0.1, 1.0),
        (0.0, 0.3, -0.9, 0.9),
    ] {
        cloud.balls.push(Metaball {
            center: Vec3::new(x, y, z),
            radius: r,
        });
    }
    cloud
}

/// A cloud mesh as the raster pass takes it.
pub fn to_mesh(cloud: &CloudMesh) -> mesh::Mesh {
    mesh::Mesh {
        vertices: cloud
            .positions
            .iter()
            .zip(&cloud.normals)
            .map(|(p, n)| mesh::Vertex::new(*p, *n))
            .collect(),
        indices: cloud.indices.clone(),
    }
}

pub struct Storm {
    scene: Scene,
    clouds: Vec<(Mesher, MeshId)>,
    seed: u64,
    shift: bool,
    /// Growth rounds and random additions so far (each seeds the next).
    edits: u64,
}

impl Storm {
    /// The clouds as they are now.
    pub fn clouds(&self) -> impl Iterator<Item = &Cloud> {
        self.clouds.iter().map(|(m, _)| m.cloud())
    }

    /// Every cloud's mesh in one.
    pub fn mesh(&self) -> CloudMesh {
        let mut all = CloudMesh::default();
        for (mesher, _) in &self.clouds {
            let m = mesher.mesh();
            let base = all.positions.len() as u32;
            all.positions.extend(m.positions);
            all.normals.extend(m.normals);
            all.indices.extend(m.indices.iter().map(|i| i + base));
        }
        all
    }

    /// A growth round on every cloud.
    pub fn grow_round(&mut self) -> anyhow::Result<()> {
        self.edits += 1;
        for (mesher, _) in &mut self.clouds {
            let balls = grow(mesher.cloud(), &mesher.mesh(), GROWTH, self.edits);
            mesher.add(&balls)?;
        }
        self.refresh();
        Ok(())
    }

    /// Three balls at random places inside the first cloud's balls.
    pub fn add_random(&mut self) -> anyhow::Result<()> {
        self.edits += 1;
        let mut rng = SplitMix64::new(self.seed ^ self.edits.wrapping_mul(0xA24B_AED4_963E_E407));
        let mut unit = || (rng.next_u64() >> 40) as f32 / (1u64 << 24) as f32;
        let Some((mesher, _)) = self.clouds.first_mut() else {
            return Ok(());
        };
        let existing = mesher.cloud().balls.clone();
        let mut added = Vec::new();
        for _ in 0..3 {
            let Some(base) =
                existing.get((unit() * existing.len() as f32) as usize % existing.len().max(1))
            else {
                break;
            };
            let offset = Vec3::new(unit() - 0.5, unit() - 0.3, unit() - 0.5) * base.radius * 2.0;
            added.push(Metaball {
                center: base.center + offset,
                radius: base.radius * (0.4 + 0.4 * unit()),
            });
        }
        mesher.add(&added)?;
        self.refresh();
        Ok(())
    }

    /// Moves every cloud's threshold by `factor`; the meshes update at once.
    pub fn scale_threshold(&mut self, factor: f32) -> anyhow::Result<()> {
        for (mesher, _) in &mut self.clouds {
            let threshold = mesher.cloud().threshold() * factor;
            mesher.set_threshold(threshold)?;
        }
        self.refresh();
        Ok(())
    }

    fn refresh(&mut self) {
        for (mesher, mesh) in &self.clouds {
            self.scene.replace_mesh(*mesh, to_mesh(&mesher.mesh()));
        }
    }
}

impl Program for Storm {
    type Flags = StormFlags;
    type Gpu = RasterPass;
    const NAME: &'static str = "storm";
    const ABOUT: &'static str = "Metaball clouds grown by repeated marching cubes (cloud mode)";

    fn new(flags: StormFlags, seed: u64) -> anyhow::Result<Self> {
        if flags.mode != "cloud" {
            bail!("--mode {:?} is not built yet (known: cloud)", flags.mode);
        }
        let clouds: Vec<Cloud> = if flags.clouds.is_empty() {
            vec![default_cloud(seed)]
        } else {
            flags
                .clouds
                .iter()
                .map(|p| Cloud::load(p).map_err(anyhow::Error::from))
                .collect::<anyhow::Result<_>>()?
        };
        if flags.save.is_some() && clouds.len() != 1 {
            bail!("--save writes one cloud; {} were given", clouds.len());
        }
        let mut extent = 1.0f32;
        let mut scene = Scene::new(SphericalCamera::new(0.3, 0.25, 10.0));
        scene.clear_color = Vec3::new(0.32, 0.48, 0.72);
        scene.lights = Lights {
            fixed: [
                PointLight {
                    position: Vec3::new(0.0, 60.0, 0.0),
                    color: Vec3::splat(0.75),
                },
                PointLight {
                    position: Vec3::new(0.0, -60.0, 0.0),
                    color: Vec3::new(0.12, 0.14, 0.22),
                },
            ],
            movable_color: Vec3::splat(0.45),
            movable: SphericalCamera::new(0.8, 0.6, 60.0),
        };
        let mut meshers = Vec::new();
        for cloud in &clouds {
            let mesher = Mesher::new(cloud)?;
            let (lo, hi) = cloud.bounds();
            extent = extent.max((hi - lo).max_element());
            let mesh = scene.add_mesh(to_mesh(&mesher.mesh()));
            scene.add(mesh, Mat4::IDENTITY, CLOUD_WHITE);
            meshers.push((mesher, mesh));
        }
        scene.camera.radius = extent * 1.6;
        let mut storm = Self {
            scene,
            clouds: meshers,
            seed,
            shift: false,
            edits: 0,
        };
        for _ in 0..flags.grow {
            storm.grow_round()?;
        }
        if let Some(path) = &flags.export_obj {
            let obj = storm.mesh().to_obj();
            crate::shell::files::write_bytes(path, obj.as_bytes())
                .with_context(|| format!("exporting {}", path.display()))?;
        }
        if let (Some(path), Some(cloud)) = (&flags.save, storm.clouds().next()) {
            let json = cloud.to_json();
            crate::shell::files::write_bytes(path, json.as_bytes())
                .with_context(|| format!("saving {}", path.display()))?;
        }
        Ok(storm)
    }

    fn stage(&self) -> Stage {
        Stage::of(&self.scene)
    }

    fn build(&self, setup: &GpuSetup<'_>) -> anyhow::Result<RasterPass> {
        Ok(RasterPass::new(setup, &self.scene)?)
    }

    fn input(&mut self, event: &InputEvent, _context: &InputContext) -> bool {
        let result = match event {
            InputEvent::KeyDown(Key::Shift) => {
                self.shift = true;
                return false;
            }
            InputEvent::KeyUp(Key::Shift) => {
                self.shift = false;
                return false;
            }
            InputEvent::KeyDown(Key::J) => self.grow_round(),
            InputEvent::KeyDown(Key::R) => self.add_random(),
            InputEvent::KeyDown(Key::T) => {
                let factor = if self.shift {
                    1.0 / THRESHOLD_STEP
                } else {
                    THRESHOLD_STEP
                };
                self.scale_threshold(factor)
            }
            InputEvent::KeyUp(Key::J | Key::R | Key::T) => Ok(()),
            _ => return false,
        };
        if let Err(e) = result {
            eprintln!("storm: the edit was not made: {e:#}");
        }
        true
    }

    fn record(&mut self, pass: &mut RasterPass, frame: &mut Frame<'_>) -> anyhow::Result<()> {
        Ok(pass.record(frame, &self.scene)?)
    }
}
