//! How storm is set up from its flags (`StormSetup`): the clouds, splines and bolts
//! loaded and checked, meshed, grown `--grow` rounds and struck (`--strike`), off the
//! frame thread and cancellable; the start view framed; and the files to write once
//! the program is built.

use std::path::PathBuf;

use clouds::{Cloud, FieldFunction, Metaball};
use glam::Vec3;

use super::document::{self, CameraDocument, StormDocument};
use super::editor::Editor;
use super::flags::{GROWTH, StormFlags, StrikeTo};
use super::job::Job;
use super::spline_mode::{self, SplineMode};
use super::splines::{self, Splines};
use super::strike::StrikeModel;
use super::world::World;
use crate::logic::camera::SphericalCamera;
use crate::logic::light::{Lights, PointLight};
use crate::logic::scene::Scene;
use crate::shell::run::is_interrupted;
use crate::shell::stdout::note;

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

/// The sphere the start camera frames: about the box of the clouds' balls (their
/// visible extent, centre plus and minus radius) and of `points` (the splines'
/// control points), at least a unit in radius. `--bolt` bolts are left out: a view
/// that moved with every `--bolt` would make frames with and without them
/// incomparable.
pub fn framed_sphere<'a>(clouds: impl Iterator<Item = &'a Cloud>, points: &[Vec3]) -> (Vec3, f32) {
    let (lo, hi) = clouds
        .flat_map(|c| &c.balls)
        .flat_map(|b| {
            [
                b.center - Vec3::splat(b.radius),
                b.center + Vec3::splat(b.radius),
            ]
        })
        .chain(points.iter().copied())
        .fold(
            (Vec3::splat(f32::INFINITY), Vec3::splat(f32::NEG_INFINITY)),
            |(lo, hi), p| (lo.min(p), hi.max(p)),
        );
    if !lo.is_finite() || !hi.is_finite() {
        return (Vec3::ZERO, 1.0);
    }
    ((lo + hi) * 0.5, (0.5 * (hi - lo).length()).max(1.0))
}

/// storm, set up: the world, the spline mode's state (`--strike cloud` targets the
/// second cloud), the start view and what to write once built.
pub struct StormSetup {
    pub world: World,
    pub spline_mode: SplineMode,
    /// The start view as a storm file holds it: the file's own when it gave one (so
    /// that a load and a save write it back bit for bit), else the framing's.
    pub start_camera: CameraDocument,
    pub outputs: StormOutputs,
}

impl StormSetup {
    /// Loads, checks, meshes, grows and strikes what `flags` name, and frames it.
    pub fn new(flags: &StormFlags, seed: u64) -> anyhow::Result<Self> {
        let storm = flags
            .storm
            .as_deref()
            .map(document::load_storm)
            .transpose()?;
        let (clouds, splines) = clouds_and_splines(flags, storm.as_ref(), seed)?;
        let bolts = load_bolts(flags)?;
        if let Some(path) = &flags.export_gltf {
            crate::programs::gltf::format_of(path)?;
        }
        let style = flags
            .gltf
            .style(raytrace::CHANNEL_COLOR, raytrace::GLOW_COLOR);
        if flags.export_gltf.is_some() {
            export::check_bolts(&bolts, &style)?;
        }
        // Framed as loaded (growth rounds leave the view as it was).
        let loaded = clouds.clone();
        let mut editor = grown(clouds, splines, seed, flags.grow)?;
        struck(&mut editor, flags, seed)?;
        if flags.export_gltf.is_some() && !editor.splines().is_empty() {
            // With the splines' bolts too, once they are made: the glTF holds them all.
            let all: Vec<lightning::Bolt> =
                editor.splines().bolts().chain(&bolts).cloned().collect();
            export::check_bolts(&all, &style)?;
        }
        let mut scene = lit_scene();
        let start_camera = frame(&mut scene, storm.as_ref(), &loaded, &editor);
        let save_path = flags
            .save
            .clone()
            .unwrap_or_else(|| PathBuf::from("storm.json"));
        let mut world = World::new(scene, editor, bolts, save_path, flags.mode);
        if let Some(path) = &flags.export_vdb {
            world.vdb_path.clone_from(path);
        }
        world.vdb_light = flags.vdb_light;
        world.set_look(flags.look.look());
        world.check_volume()?;
        say_surfaceless(&world);
        Ok(Self {
            world,
            spline_mode: SplineMode::new((flags.strike == Some(StrikeTo::Cloud)).then_some(1)),
            start_camera,
            outputs: StormOutputs {
                obj: flags.export_obj.clone(),
                save: flags.save.clone(),
                bolts: flags.export_bolts.clone(),
                vdb: flags.export_vdb.clone(),
                gltf: flags.export_gltf.clone().map(|path| (path, style)),
            },
        })
    }
}

/// The files storm writes once it is built (after `--grow`).
#[derive(Clone, Debug, Default, PartialEq)]
pub struct StormOutputs {
    pub obj: Option<PathBuf>,
    pub save: Option<PathBuf>,
    pub bolts: Option<PathBuf>,
    pub vdb: Option<PathBuf>,
    pub gltf: Option<(PathBuf, export::BoltStyle)>,
}

/// The clouds (the storm file's, the `--cloud` files' or the built-in cumulus) and
/// the splines (the storm file's and the `--spline` files').
fn clouds_and_splines(
    flags: &StormFlags,
    storm: Option<&StormDocument>,
    seed: u64,
) -> anyhow::Result<(Vec<Cloud>, Splines)> {
    let clouds: Vec<Cloud> = match storm {
        Some(storm) => storm.clouds.clone(),
        None if flags.clouds.is_empty() => vec![default_cloud(seed)],
        None => flags
            .clouds
            .iter()
            .map(|p| document::load_cloud(p))
            .collect::<anyhow::Result<_>>()?,
    };
    let mut documents = storm.map_or_else(Vec::new, |s| s.splines.clone());
    for path in &flags.splines {
        documents.push(document::load_spline(path)?);
    }
    fits_a_storm(&clouds)?;
    let strikes = storm.map_or_else(Vec::new, |s| s.strikes.clone());
    let splines = Splines::new(documents, strikes)?;
    if flags.strike == Some(StrikeTo::Cloud) && clouds.len() < 2 {
        anyhow::bail!(
            "--strike cloud strikes from the first cloud to the second: give two clouds \
             (--cloud twice, or a storm file with two)"
        );
    }
    Ok((clouds, splines))
}

/// The most clouds a storm holds.
pub const MAX_CLOUDS: usize = 64;
/// The most field points all of a storm's clouds take together (each cloud's own cap
/// is `clouds::MAX_POINTS`, half of this): about 300 MB of field and meshes.
pub const MAX_STORM_POINTS: u64 = 2 * clouds::MAX_POINTS;

/// Refuses clouds past `MAX_CLOUDS` or `MAX_STORM_POINTS`, before any is meshed.
fn fits_a_storm(clouds: &[Cloud]) -> anyhow::Result<()> {
    anyhow::ensure!(
        clouds.len() <= MAX_CLOUDS,
        "{} clouds: a storm holds at most {MAX_CLOUDS}",
        clouds.len()
    );
    let points: u64 = clouds.iter().map(clouds::Mesher::points_of).sum();
    anyhow::ensure!(
        points <= MAX_STORM_POINTS,
        "the clouds' grids would need {points} field points in all; a storm holds at most \
         {MAX_STORM_POINTS} (lower the clouds' \"grid\", or give fewer clouds)"
    );
    Ok(())
}

/// The `--bolt` bolts, at most `splines::MAX_SEGMENTS` segments in all.
fn load_bolts(flags: &StormFlags) -> anyhow::Result<Vec<lightning::Bolt>> {
    let bolts = flags
        .bolts
        .iter()
        .map(|p| crate::programs::files::load_bolt(p))
        .collect::<anyhow::Result<Vec<_>>>()?;
    let segments: usize = bolts.iter().map(|b| b.segments.len()).sum();
    if segments > splines::MAX_SEGMENTS {
        anyhow::bail!(
            "the --bolt files hold {segments} segments; a storm holds at most {} (the \
             glow and the clouds' light are made from them)",
            splines::MAX_SEGMENTS
        );
    }
    Ok(bolts)
}

/// The clouds meshed and grown `rounds` rounds, each a cancellable job; a round that
/// fails keeps the clouds of the round before, and says so.
fn grown(clouds: Vec<Cloud>, splines: Splines, seed: u64, rounds: u32) -> anyhow::Result<Editor> {
    let (mut editor, _) = Job::spawn("meshing the clouds", move |p| {
        Ok((Editor::with_progress(&clouds, splines, seed, p)?, None))
    })
    .wait()?;
    for round in 1..=rounds {
        let copy = editor.clone();
        let label = format!("growth round {round} of {rounds}");
        match Job::spawn(label, move |p| Ok((copy.grown(GROWTH, p)?, None))).wait() {
            Ok((grown, _)) => editor = grown,
            Err(e) if is_interrupted(&e) => return Err(e),
            Err(e) => {
                note(format_args!(
                    "storm: growth round {round} of {rounds} was not run: {e:#}; the clouds \
                     after round {} are kept",
                    round - 1
                ));
                break;
            }
        }
    }
    Ok(editor)
}

/// `--strike`: a strike from the first cloud, as a spline to edit or grown by DBM.
fn struck(editor: &mut Editor, flags: &StormFlags, seed: u64) -> anyhow::Result<()> {
    let Some(to) = flags.strike else {
        return Ok(());
    };
    let target = (to == StrikeTo::Cloud).then_some(1);
    let refused = |e: anyhow::Error| e.context("--strike");
    match flags.strike_model {
        StrikeModel::Spline => {
            let strike = spline_mode::propose(editor, 0, target, seed).map_err(refused)?;
            editor.splines_mut().push(strike)?;
        }
        StrikeModel::Dbm => {
            let copy = editor.clone();
            let job = Job::spawn("growing the strike (DBM)", move |_| {
                let document = spline_mode::grow(&copy, 0, target, seed)?;
                let mut grown = copy;
                grown.splines_mut().push_strike(document)?;
                Ok((grown, None))
            });
            *editor = match job.wait() {
                Ok((grown, _)) => grown,
                Err(e) if is_interrupted(&e) => return Err(e),
                Err(e) => return Err(refused(e)),
            };
        }
    }
    Ok(())
}

/// The scene the clouds are drawn in: the day's sky, light from straight above, a
/// dim one from below and one from a diagonal.
fn lit_scene() -> Scene {
    let mut scene = Scene::new(SphericalCamera::new(0.3, 0.25, 10.0));
    scene.clear_color = super::look::DAY_SKY;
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
    scene
}

/// Puts the scene's camera at the storm file's view, or framing the clouds as loaded
/// and the splines' control points; the start view as a storm file holds it.
fn frame(
    scene: &mut Scene,
    storm: Option<&StormDocument>,
    loaded: &[Cloud],
    editor: &Editor,
) -> CameraDocument {
    if let Some(camera) = storm.and_then(|s| s.camera) {
        scene.camera = camera.spherical();
        return camera;
    }
    let points: Vec<Vec3> = editor
        .splines()
        .iter()
        .flat_map(|s| s.document().control.iter().copied())
        .collect();
    let (centre, radius) = framed_sphere(loaded.iter(), &points);
    scene.camera = SphericalCamera::framing(
        0.3,
        0.25,
        centre,
        radius,
        crate::logic::camera::Projection::default().vertical_fov,
    );
    CameraDocument {
        eye: scene.camera.eye(),
        target: scene.camera.target,
    }
}

/// Says which clouds have balls but no surface at their grid.
fn say_surfaceless(world: &World) {
    for (k, cloud) in world.editor.clouds().enumerate() {
        if !cloud.balls.is_empty() && !world.has_surface(k) {
            note(format_args!(
                "storm: cloud {k} has no surface at grid {}: its balls are smaller than the \
                 grid's cells (raise \"grid\" in the cloud file)",
                cloud.grid
            ));
        }
    }
}
