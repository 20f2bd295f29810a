//! storm: the seed's metaball clouds (cloud mode). Clouds load from JSON files (or a
//! default cumulus), grow by `--grow K` rounds, and are drawn by the raster pass with
//! the seed's normal-based shading: light from straight above, a dim one from below
//! and one from a diagonal. The editor (`editor`) re-meshes only the chunks an edit
//! touches and the mesh is replaced at once. Keys beside the common ones
//! (docs/CONTROLS.md): a left click places a ball on a plane facing the camera
//! (PageUp and PageDown move that plane away and nearer), a right click selects the
//! ball under the cursor, the wheel or + and - grow and shrink it, Delete removes it,
//! Tab selects the next cloud, U undoes; J a growth round, R three random balls, T
//! and Shift+T the threshold up and down; F5 saves the clouds and F9 loads them.
//!
//! Not built yet: the spline bolt and lightning among the clouds (the other modes).

mod editor;

use std::path::{Path, PathBuf};

use anyhow::Context;
use clouds::{Changes, Cloud, CloudMesh, FieldFunction, GrowthParams, Metaball};
use glam::{Mat4, Vec2, Vec3};

pub use editor::{Editor, RESIZE_STEP, Selection};

use crate::logic::camera::SphericalCamera;
use crate::logic::input::{InputEvent, Key, MouseButton};
use crate::logic::light::{Lights, PointLight};
use crate::logic::material::Material;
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

/// What storm shows. The spline editor and the volumetric render come next.
#[derive(Clone, Copy, Debug, PartialEq, Eq, clap::ValueEnum)]
pub enum Mode {
    /// Metaball clouds: load, grow, edit, save
    Cloud,
}

#[derive(clap::Args, Clone, Debug, PartialEq)]
pub struct StormFlags {
    /// What storm shows (only the cloud mode is built so far)
    #[arg(long, value_enum, default_value_t = Mode::Cloud)]
    pub mode: Mode,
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
    /// Write the clouds, after growth, as JSON (cloud k from 2 as FILE-k); F5 in the
    /// window saves there too and F9 loads [default for F5 and F9: storm-cloud.json]
    #[arg(long, value_name = "FILE")]
    pub save: Option<PathBuf>,
    /// A bolt among the clouds (the JSON of `bolt`), drawn as lines; repeatable
    #[arg(long = "bolt", value_name = "FILE")]
    pub bolts: Vec<PathBuf>,
    /// Write the clouds (after growth) and the bolts as one glTF 2.0 scene with named
    /// nodes: FILE.glb binary, FILE.gltf JSON
    #[arg(long, value_name = "FILE")]
    pub export_gltf: Option<PathBuf>,
    #[command(flatten)]
    pub gltf: crate::programs::gltf::GltfFlags,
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

/// The files storm writes once it is built (after `--grow`).
#[derive(Clone, Debug, Default, PartialEq)]
struct StormOutputs {
    obj: Option<PathBuf>,
    save: Option<PathBuf>,
    gltf: Option<(PathBuf, export::BoltStyle)>,
}

/// A bolt's segments as line vertices.
fn bolt_lines(bolts: &[lightning::Bolt]) -> Vec<mesh::LineVertex> {
    let color = BOLT_LINE_COLOR.to_array();
    bolts
        .iter()
        .flat_map(|b| &b.segments)
        .flat_map(|s| [s.start, s.end])
        .map(|p| mesh::LineVertex {
            position: p.to_array(),
            color,
        })
        .collect()
}

/// The colour `--bolt` bolts are drawn in: the channel's white, a little violet.
const BOLT_LINE_COLOR: Vec3 = Vec3::new(0.9, 0.85, 1.0);

/// Cursor travel, in pixels, under which a left press and release is a click (a
/// longer one is the camera's drag).
const CLICK_SLOP: f32 = 4.0;

pub struct Storm {
    scene: Scene,
    editor: Editor,
    /// The bolts given with `--bolt`, and the lines that draw them.
    bolts: Vec<lightning::Bolt>,
    bolt_lines: Vec<mesh::LineVertex>,
    /// Written once the program is built: `--export-obj`, `--save`, `--export-gltf`.
    outputs: StormOutputs,
    /// Each cloud's mesh as one scene mesh per non-empty chunk, so that an edit
    /// uploads only the chunks it re-meshed.
    parts: Vec<Vec<Option<MeshId>>>,
    /// Where F5 saves and F9 loads: the first cloud's file (the others number on).
    save_path: PathBuf,
    cursor: Vec2,
    pressed_at: Option<Vec2>,
}

impl Storm {
    /// The clouds as they are now.
    pub fn clouds(&self) -> impl Iterator<Item = &Cloud> {
        self.editor.clouds()
    }

    pub fn editor(&self) -> &Editor {
        &self.editor
    }

    /// Every cloud's mesh in one.
    pub fn mesh(&self) -> CloudMesh {
        let mut all = CloudMesh::default();
        for mesher in self.editor.meshers() {
            let m = mesher.mesh();
            let base = all.positions.len() as u32;
            all.positions.extend(m.positions);
            all.normals.extend(m.normals);
            all.indices.extend(m.indices.iter().map(|i| i + base));
        }
        all
    }

    /// Writes every cloud as JSON: the first to `path`, cloud k (from 2) beside it
    /// with `-k` before the extension. Returns the paths written.
    pub fn save(&self, path: &Path) -> anyhow::Result<Vec<PathBuf>> {
        let mut written = Vec::new();
        for (k, cloud) in self.editor.clouds().enumerate() {
            let target = numbered(path, k);
            crate::shell::files::write_bytes(&target, cloud.to_json().as_bytes())
                .with_context(|| format!("saving {}", target.display()))?;
            written.push(target);
        }
        Ok(written)
    }

    /// Loads the clouds `save` wrote to `path` (the first must be there; the numbered
    /// ones are read while they exist) in place of the current ones.
    pub fn load(&mut self, path: &Path) -> anyhow::Result<usize> {
        let mut clouds = vec![Cloud::load(path)?];
        while let Some(next) = Some(numbered(path, clouds.len())).filter(|p| p.exists()) {
            clouds.push(Cloud::load(&next)?);
        }
        self.editor.replace_all(&clouds)?;
        self.refresh();
        Ok(clouds.len())
    }

    /// Brings the scene in line with the editor: the parts of the chunks each edit
    /// re-meshed, and the selected ball outlined by three circles.
    fn refresh(&mut self) {
        let changes = self.editor.take_changes();
        while self.parts.len() > changes.len() {
            for id in self.parts.pop().into_iter().flatten().flatten() {
                self.scene.remove_mesh(id);
            }
        }
        let meshers = self.editor.meshers();
        for (k, change) in changes.into_iter().enumerate() {
            if k == self.parts.len() {
                self.parts.push(Vec::new());
            }
            let parts = &mut self.parts[k];
            let chunks = match change {
                Changes::All => {
                    for id in parts.drain(..).flatten() {
                        self.scene.remove_mesh(id);
                    }
                    parts.resize(meshers[k].chunk_count(), None);
                    (0..parts.len()).collect()
                }
                Changes::Chunks(chunks) => chunks,
            };
            for c in chunks {
                let part = meshers[k].chunk_mesh(c);
                match (parts[c], part.indices.is_empty()) {
                    (Some(id), true) => {
                        self.scene.remove_mesh(id);
                        parts[c] = None;
                    }
                    (Some(id), false) => {
                        self.scene.replace_mesh(id, part.to_mesh());
                    }
                    (None, false) => {
                        let id = self.scene.add_mesh(part.to_mesh());
                        self.scene.add(id, Mat4::IDENTITY, CLOUD_WHITE);
                        parts[c] = Some(id);
                    }
                    (None, true) => {}
                }
            }
        }
        self.scene.lines = self
            .editor
            .selection()
            .and_then(|s| meshers.get(s.cloud)?.cloud().balls.get(s.ball).copied())
            .map(|ball| selection_rings(ball.center, ball.radius))
            .unwrap_or_default();
        self.scene.lines.extend_from_slice(&self.bolt_lines);
    }

    /// The bolts given with `--bolt`.
    pub fn bolts(&self) -> &[lightning::Bolt] {
        &self.bolts
    }

    /// The clouds and the bolts as one glTF scene: nodes "cloud 1", ..., "bolt 1", ...
    pub fn to_gltf(&self, style: &export::BoltStyle) -> anyhow::Result<export::Export> {
        let mut scene = export::Export::new();
        for (k, mesher) in self.editor.meshers().iter().enumerate() {
            scene.cloud(&format!("cloud {}", k + 1), &mesher.mesh())?;
        }
        for (k, bolt) in self.bolts.iter().enumerate() {
            scene.bolt(&format!("bolt {}", k + 1), bolt, style)?;
        }
        Ok(scene)
    }

    fn ray(&self, context: &InputContext) -> (Vec3, Vec3, Vec3) {
        let (origin, direction) =
            context
                .camera
                .ray(self.cursor.x, self.cursor.y, context.width, context.height);
        (origin, direction, context.camera.forward())
    }

    /// What a key or button does in the cloud mode; `None` for events it leaves to the
    /// camera controls.
    fn edit(&mut self, event: &InputEvent, context: &InputContext) -> Option<anyhow::Result<()>> {
        let editor = &mut self.editor;
        let result: anyhow::Result<()> = match *event {
            InputEvent::KeyDown(Key::J) => done(editor.grow_round(GROWTH)),
            InputEvent::KeyDown(Key::R) => done(editor.add_random()),
            InputEvent::KeyDown(Key::T) => {
                let step = if context.modifiers.shift {
                    1.0 / THRESHOLD_STEP
                } else {
                    THRESHOLD_STEP
                };
                done(editor.scale_threshold(step))
            }
            InputEvent::KeyDown(Key::Plus) => done(editor.resize_selected(RESIZE_STEP)),
            InputEvent::KeyDown(Key::Minus) => done(editor.resize_selected(1.0 / RESIZE_STEP)),
            InputEvent::Wheel { dy } if editor.selection().is_some() => {
                done(editor.resize_selected(RESIZE_STEP.powf(dy)))
            }
            InputEvent::KeyDown(Key::Delete) => done(editor.delete_selected()),
            InputEvent::KeyDown(Key::U) => done(editor.undo()),
            InputEvent::KeyDown(Key::Tab) => {
                editor.next_cloud();
                Ok(())
            }
            InputEvent::KeyDown(key @ (Key::PageUp | Key::PageDown)) => {
                let (eye, _, forward) = self.ray(context);
                let steps = if key == Key::PageUp { 1 } else { -1 };
                self.editor.move_depth(eye, forward, steps);
                Ok(())
            }
            InputEvent::KeyDown(Key::F5) => self.save(&self.save_path).map(|paths| {
                for path in paths {
                    crate::shell::stdout::note(format_args!("storm: saved {}", path.display()));
                }
            }),
            InputEvent::KeyDown(Key::F9) => {
                let path = self.save_path.clone();
                self.load(&path).map(|n| {
                    crate::shell::stdout::note(format_args!(
                        "storm: loaded {n} clouds from {}",
                        path.display()
                    ))
                })
            }
            InputEvent::Button {
                button: MouseButton::Right,
                pressed: true,
            } => {
                let (origin, direction, _) = self.ray(context);
                self.editor.pick(origin, direction);
                Ok(())
            }
            InputEvent::Button {
                button: MouseButton::Right,
                pressed: false,
            } => Ok(()),
            _ => return None,
        };
        Some(result)
    }

    /// A left press and release with the cursor still is a click: a ball is placed.
    /// The events go on to the camera controls either way (a drag turns the camera).
    fn track_click(&mut self, event: &InputEvent, context: &InputContext) {
        match *event {
            InputEvent::MouseMove { x, y } => self.cursor = Vec2::new(x, y),
            InputEvent::Button {
                button: MouseButton::Left,
                pressed: true,
            } => self.pressed_at = Some(self.cursor),
            InputEvent::Button {
                button: MouseButton::Left,
                pressed: false,
            } => {
                let still = self
                    .pressed_at
                    .take()
                    .is_some_and(|at| at.distance(self.cursor) < CLICK_SLOP);
                if still {
                    let (origin, direction, forward) = self.ray(context);
                    if let Err(e) = self.editor.place(origin, direction, forward) {
                        crate::shell::stdout::note(format_args!(
                            "storm: the ball was not placed: {e}"
                        ));
                    }
                    self.refresh();
                }
            }
            _ => {}
        }
    }
}

/// An editor call's outcome as an edit's: done or why not (whether anything was
/// selected or left to undo does not matter here).
fn done<T>(result: Result<T, clouds::CloudError>) -> anyhow::Result<()> {
    result.map(drop).map_err(Into::into)
}

/// `path` for cloud 0; `stem-(k+1).ext` beside it for cloud k.
pub fn numbered(path: &Path, k: usize) -> PathBuf {
    if k == 0 {
        return path.to_path_buf();
    }
    let stem = path.file_stem().unwrap_or_default().to_string_lossy();
    let name = match path.extension() {
        Some(ext) => format!("{stem}-{}.{}", k + 1, ext.to_string_lossy()),
        None => format!("{stem}-{}", k + 1),
    };
    path.with_file_name(name)
}

/// Three circles around a ball (in the xy, yz and zx planes), as line vertices.
fn selection_rings(center: Vec3, radius: f32) -> Vec<mesh::LineVertex> {
    const SEGMENTS: usize = 32;
    let color = Vec3::new(1.0, 0.75, 0.2);
    let r = radius * 1.05;
    let mut lines = Vec::with_capacity(3 * SEGMENTS * 2);
    for (a, b) in [(Vec3::X, Vec3::Y), (Vec3::Y, Vec3::Z), (Vec3::Z, Vec3::X)] {
        let at = |i: usize| {
            let t = i as f32 / SEGMENTS as f32 * std::f32::consts::TAU;
            center + (a * t.cos() + b * t.sin()) * r
        };
        for i in 0..SEGMENTS {
            for end in [at(i), at(i + 1)] {
                lines.push(mesh::LineVertex {
                    position: end.to_array(),
                    color: color.to_array(),
                });
            }
        }
    }
    lines
}

impl Program for Storm {
    type Flags = StormFlags;
    type Gpu = RasterPass;
    const NAME: &'static str = "storm";
    const ABOUT: &'static str = "Metaball clouds grown by repeated marching cubes (cloud mode)";

    fn new(flags: StormFlags, seed: u64) -> anyhow::Result<Self> {
        let Mode::Cloud = flags.mode;
        let clouds: Vec<Cloud> = if flags.clouds.is_empty() {
            vec![default_cloud(seed)]
        } else {
            flags
                .clouds
                .iter()
                .map(|p| Cloud::load(p).map_err(anyhow::Error::from))
                .collect::<anyhow::Result<_>>()?
        };
        let bolts = flags
            .bolts
            .iter()
            .map(|p| crate::programs::raytrace::load_bolt(p))
            .collect::<anyhow::Result<Vec<_>>>()?;
        if let Some(path) = &flags.export_gltf {
            crate::programs::gltf::format_of(path)?;
        }
        let style = flags
            .gltf
            .style(raytrace::CHANNEL_COLOR, raytrace::GLOW_COLOR);
        if flags.export_gltf.is_some() {
            export::check_bolts(&bolts, &style)?;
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
        for cloud in &clouds {
            let (lo, hi) = cloud.bounds();
            extent = extent.max((hi - lo).max_element());
        }
        scene.camera.radius = extent * 1.6;
        let mut storm = Self {
            scene,
            editor: Editor::new(&clouds, seed)?,
            bolt_lines: bolt_lines(&bolts),
            bolts,
            outputs: StormOutputs {
                obj: flags.export_obj.clone(),
                save: flags.save.clone(),
                gltf: flags.export_gltf.clone().map(|path| (path, style)),
            },
            parts: Vec::new(),
            save_path: flags
                .save
                .clone()
                .unwrap_or_else(|| PathBuf::from("storm-cloud.json")),
            cursor: Vec2::ZERO,
            pressed_at: None,
        };
        for _ in 0..flags.grow {
            storm.editor.grow_round(GROWTH)?;
        }
        storm.refresh();
        Ok(storm)
    }

    fn write_outputs(&self) -> anyhow::Result<()> {
        if let Some(path) = &self.outputs.obj {
            let obj = self.mesh().to_obj();
            crate::shell::files::write_bytes(path, obj.as_bytes())
                .with_context(|| format!("exporting {}", path.display()))?;
        }
        if let Some(path) = &self.outputs.save {
            self.save(path)?;
        }
        if let Some((path, style)) = &self.outputs.gltf {
            crate::programs::gltf::write(path, self.to_gltf(style)?)?;
        }
        Ok(())
    }

    fn stage(&self) -> Stage {
        Stage::of(&self.scene)
    }

    fn build(&self, setup: &GpuSetup<'_>) -> anyhow::Result<RasterPass> {
        Ok(RasterPass::new(setup, &self.scene)?)
    }

    fn input(&mut self, event: &InputEvent, context: &InputContext) -> bool {
        self.track_click(event, context);
        let Some(result) = self.edit(event, context) else {
            return false;
        };
        if let Err(e) = result {
            crate::shell::stdout::note(format_args!("storm: the edit was not made: {e:#}"));
        }
        self.refresh();
        true
    }

    fn ui(&mut self, ctx: &egui::Context) {
        let editor = &self.editor;
        egui::Area::new(egui::Id::new("storm"))
            .anchor(egui::Align2::LEFT_BOTTOM, egui::vec2(8.0, -8.0))
            .movable(false)
            .show(ctx, |ui| {
                egui::Frame::popup(ui.style()).show(ui, |ui| {
                    ui.strong("cloud mode");
                    for (i, cloud) in editor.clouds().enumerate() {
                        let mark = if i == editor.selected_cloud() {
                            ">"
                        } else {
                            " "
                        };
                        ui.monospace(format!(
                            "{mark} cloud {i}: {} balls, grid {}, threshold {:.3}",
                            cloud.balls.len(),
                            cloud.grid,
                            cloud.threshold(),
                        ));
                    }
                    let selected = match editor.selection() {
                        Some(s) => format!("ball {} of cloud {} selected", s.ball, s.cloud),
                        None => "no ball selected (right-click picks one)".into(),
                    };
                    ui.label(selected);
                    ui.small(
                        "J grow · R random ball · T/Shift+T threshold · click place · \
                         +/- or wheel resize · Del · U undo · Tab next cloud · F5 save · F9 load",
                    );
                });
            });
    }

    fn record(&mut self, pass: &mut RasterPass, frame: &mut Frame<'_>) -> anyhow::Result<()> {
        Ok(pass.record(frame, &self.scene)?)
    }
}
