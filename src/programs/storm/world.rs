//! What storm's modes share: the scene and its camera, the editor (clouds and
//! splines), the bolts, and the scene meshes that draw the clouds, kept in line with
//! the editor chunk by chunk; the state of the render mode's bakes.

use std::path::PathBuf;
use std::sync::Arc;

use clouds::volume::{Baked, BoltLight, Emitter, GroundMap, MAX_EMITTERS, Volume};
use clouds::{Changes, Cloud, CloudMesh};
use glam::{Mat4, Vec3};

use super::Mode;
use super::bake::{Densities, Inputs, Outputs, Stale};
use super::document::{CameraDocument, StormDocument};
use super::editor::Editor;
use super::flash::FlashState;
use super::look::RenderLook;
use crate::logic::camera::CameraView;
use crate::logic::light::PointLight;
use crate::logic::material::Material;
use crate::logic::scene::{MeshId, Scene};
use crate::render::spark_glow::GlowBolt;

const CLOUD_WHITE: Material = Material::new(
    Vec3::new(0.3, 0.31, 0.34),
    Vec3::new(0.85, 0.85, 0.88),
    Vec3::new(0.05, 0.05, 0.05),
    8.0,
);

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

/// What every mode of storm shares: the scene and its one camera (switching modes
/// never moves the view), the editor and its undo history, the bolts.
pub struct World {
    pub scene: Scene,
    pub editor: Editor,
    /// The mode shown: what the lines over the scene are (the cloud mode's selection,
    /// the spline mode's curves, control points and ground grid).
    pub shows: Mode,
    /// The bolts given with `--bolt`, and the lines that draw them.
    bolts: Vec<lightning::Bolt>,
    bolt_lines: Vec<mesh::LineVertex>,
    /// Each cloud's mesh as one scene mesh per non-empty chunk, so that an edit
    /// uploads only the chunks it re-meshed.
    parts: Vec<Vec<Option<MeshId>>>,
    /// Where F5 saves and F9 loads the storm file.
    pub save_path: PathBuf,
    /// Where F6 exports the medium as OpenVDB, and whether with the bolts' light.
    pub vdb_path: PathBuf,
    pub vdb_light: bool,
    /// The render mode's look, and its medium's bake (made when the render mode shows
    /// the clouds after an edit or a change of look).
    pub look: RenderLook,
    baked: Option<Arc<Baked>>,
    bake_stale: Stale,
    /// The bolts' light and the ground's, baked after the medium or the bolts change.
    lighting: Option<(BoltLight, GroundMap)>,
    lighting_stale: bool,
    /// The bolts as the glow pass takes them, and a count of the times they and the
    /// raster frame under them were made again (a glow already drawn of the same
    /// count and view needs no drawing again).
    glow: Vec<GlowBolt>,
    /// The render mode's glow of a flash's leader as it grows (`leader_bolts`).
    leader: Vec<GlowBolt>,
    pub generation: u64,
    /// The bolts' moment in an animated flash (`--animate`): grown part and light.
    flash: Option<FlashState>,
}

/// Voxels along the baked box's longest side.
pub const BAKE_VOXELS: u32 = 96;

/// What `World::bake_if_stale` baked again.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct Rebaked {
    pub medium: bool,
    pub lighting: bool,
}

/// How many points of the splines' bolts light the scene, and how brightly.
const BOLT_LIGHTS: usize = crate::render::uniforms::MAX_SPARK_LIGHTS;
const BOLT_LIGHT_POWER: f32 = 0.6;

impl World {
    /// The world of `clouds` and `bolts`, meshed, in `scene`.
    pub fn new(
        scene: Scene,
        editor: Editor,
        bolts: Vec<lightning::Bolt>,
        save_path: PathBuf,
        shows: Mode,
    ) -> Self {
        let mut world = Self {
            scene,
            editor,
            shows,
            bolt_lines: bolt_lines(&bolts),
            bolts,
            parts: Vec::new(),
            save_path,
            vdb_path: PathBuf::from("storm.vdb"),
            vdb_light: false,
            look: RenderLook::default(),
            baked: None,
            bake_stale: Stale::All,
            lighting: None,
            lighting_stale: true,
            glow: Vec::new(),
            leader: Vec::new(),
            generation: 0,
            flash: None,
        };
        world.refresh();
        world
    }

    /// The clouds as they are now.
    pub fn clouds(&self) -> impl Iterator<Item = &Cloud> {
        self.editor.clouds()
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

    /// The centre of the clouds' box (what the start camera frames).
    pub fn centre(&self) -> Vec3 {
        super::setup::framed_sphere(self.editor.clouds(), &[]).0
    }

    /// The storm as its file holds it, with `camera`.
    pub fn document(&self, camera: Option<CameraDocument>) -> StormDocument {
        let splines = self.editor.splines();
        StormDocument {
            clouds: self.editor.clouds().cloned().collect(),
            splines: splines.documents(),
            bolts: splines.bolts().cloned().collect(),
            strikes: splines.strikes().map(|s| s.document().clone()).collect(),
            camera,
        }
    }

    /// The camera of a storm file for `view`: its eye, and the point it looks at at
    /// the depth of the clouds' centre.
    pub fn camera_of(&self, view: &CameraView) -> CameraDocument {
        let forward = view.forward();
        let depth = (self.centre() - view.eye).dot(forward).max(1.0);
        CameraDocument {
            eye: view.eye,
            target: view.eye + forward * depth,
        }
    }

    /// The splines' and strikes' bolts as the glow pass takes them, each in its
    /// colours (made again by `refresh`, after an edit, not every frame): in the
    /// render mode whole and at unit brightness (the march takes their depths, the
    /// composite scales their light by the flash), elsewhere as the flash shows them.
    pub fn glow_bolts(&self) -> &[GlowBolt] {
        &self.glow
    }

    /// The render mode's glow of the part of the bolts a flash's leader has grown, at
    /// unit brightness, laid in place of the whole bolts' while it grows; none once
    /// they are whole.
    pub fn leader_bolts(&self) -> &[GlowBolt] {
        &self.leader
    }

    fn make_glow_bolts(&self) -> Vec<GlowBolt> {
        let grown = self.flash().grown;
        match self.shows {
            Mode::Render => self.glow_of(1.0, 1.0),
            _ => self.glow_of(grown, self.flash().brightness),
        }
    }

    fn make_leader_bolts(&self) -> Vec<GlowBolt> {
        match self.flash {
            Some(flash) if self.shows == Mode::Render && flash.grown < 1.0 => {
                self.glow_of(flash.grown, 1.0)
            }
            _ => Vec::new(),
        }
    }

    /// The glow of the bolts `grown` of the way, at `light` times their colours.
    fn glow_of(&self, grown: f32, light: f32) -> Vec<GlowBolt> {
        // The render mode's bolt intensity is the channel's and glow's too: at 0 a
        // bolt is not there.
        let intensity = match self.shows {
            Mode::Render => self.look.bolt_power / RenderLook::default().bolt_power,
            _ => 1.0,
        };
        let light = light * intensity;
        self.shown_bolts(grown)
            .iter()
            .map(|(bolt, colors)| GlowBolt {
                segments: raytrace::segments_of([bolt], None),
                channel: colors.channel * light,
                glow: colors.glow * light,
            })
            .collect()
    }

    /// The splines' and strikes' bolts in their colours, `grown` of the way from
    /// their starts (1: whole).
    fn shown_bolts(
        &self,
        grown: f32,
    ) -> Vec<(lightning::Bolt, lightning::spline_document::SplineColors)> {
        let (bolts, colors): (
            Vec<lightning::Bolt>,
            Vec<lightning::spline_document::SplineColors>,
        ) = self
            .editor
            .splines()
            .colored_bolts()
            .map(|(b, c)| (b.clone(), c))
            .unzip();
        let bolts = if grown < 1.0 {
            raytrace::Growth::new(&bolts, 1).at(grown)
        } else {
            bolts
        };
        bolts.into_iter().zip(colors).collect()
    }

    /// Puts the bolts at `flash`'s moment (`None`: whole and steady). The render mode
    /// changes only the leader's glow: the flash scales the composite's bolt light,
    /// which is the whole bolts'. A leader's glow grows, but it lights the clouds
    /// and the ground not at all: its light, a tenth of a stroke's for a tenth of a
    /// second, would need a new bake and march every frame it grows, and the whole
    /// bolts' light would show where it has not yet reached.
    pub fn set_flash(&mut self, flash: Option<FlashState>) {
        if flash == self.flash {
            return;
        }
        let grown = |f: Option<FlashState>| f.map_or(1.0, |f| f.grown);
        let grew = grown(flash) != grown(self.flash);
        self.flash = flash;
        if self.shows == Mode::Render {
            if grew {
                self.leader = self.make_leader_bolts();
            }
            return;
        }
        self.glow = self.make_glow_bolts();
        self.generation += 1;
    }

    /// The bolts' moment in a flash: whole and at full light when none is animated.
    pub fn flash(&self) -> FlashState {
        self.flash.unwrap_or(FlashState {
            grown: 1.0,
            brightness: 1.0,
        })
    }

    /// Points along the bolts' main channels that light the scene, each in its
    /// bolt's glow colour: `BOLT_LIGHTS` at most, spread evenly over every main
    /// channel.
    pub fn bolt_lights(&self) -> Vec<PointLight> {
        let main: Vec<(&lightning::Segment, Vec3)> = self
            .editor
            .splines()
            .colored_bolts()
            .flat_map(|(b, colors)| b.main_channel().iter().map(move |s| (s, colors.glow)))
            .collect();
        let count = main.len().min(BOLT_LIGHTS);
        (0..count)
            .map(|k| {
                let (s, glow) = main[(2 * k + 1) * main.len() / (2 * count)];
                PointLight {
                    position: (s.start + s.end) * 0.5,
                    color: glow * BOLT_LIGHT_POWER,
                }
            })
            .collect()
    }

    /// Puts `editor` (an edited copy of this world's, from a job) in place of the
    /// current one and brings the scene in line.
    pub fn install(&mut self, editor: Editor) {
        self.editor = editor;
        self.refresh();
    }

    /// Brings the scene in line with the editor: the parts of the chunks each edit
    /// re-meshed, and the selected ball outlined by three circles.
    pub fn refresh(&mut self) {
        let changes = self.editor.take_changes();
        self.mark_stale(&changes);
        self.refresh_meshes(changes);
        self.refresh_lines();
        self.refresh_background();
        // The render mode draws the clouds as a medium, not as meshes.
        let meshes = self.shows != Mode::Render;
        for (_, object) in self.scene.objects_mut() {
            object.visible = meshes;
        }
        self.scene.spark_lights = self.bolt_lights();
        self.glow = self.make_glow_bolts();
        self.leader = self.make_leader_bolts();
        self.generation += 1;
    }

    /// Counts the medium's bake out of date where `changes` reached it, and the
    /// bolts' light always (the bolts may have changed with any edit; their light
    /// is cheap to bake).
    fn mark_stale(&mut self, changes: &[Changes]) {
        if changes.len() != self.parts.len() {
            self.bake_stale = Stale::All;
        }
        for (change, mesher) in changes.iter().zip(self.editor.meshers()) {
            self.bake_stale = self.bake_stale.and(match change {
                Changes::All => Stale::All,
                Changes::Chunks(list) => list.iter().fold(Stale::No, |s, &c| {
                    let (lo, hi) = mesher.chunk_bounds(c);
                    s.and(Stale::Within(lo, hi))
                }),
            });
        }
        self.lighting_stale = true;
    }

    /// Replaces the scene meshes of the chunks `changes` names.
    fn refresh_meshes(&mut self, changes: Vec<Changes>) {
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
    }

    /// The lines over the scene: the mode's (the cloud mode's selection rings, the
    /// spline mode's ground grid and handles) and the `--bolt` bolts.
    fn refresh_lines(&mut self) {
        let meshers = self.editor.meshers();
        self.scene.lines = match self.shows {
            Mode::Cloud => self
                .editor
                .selection()
                .and_then(|s| meshers.get(s.cloud)?.cloud().balls.get(s.ball).copied())
                .map(|ball| super::cloud_mode::selection_rings(ball.center, ball.radius))
                .unwrap_or_default(),
            // The render mode's march draws the ground itself.
            Mode::Spline => super::spline_lines::ground(self.centre()),
            Mode::Render => Vec::new(),
        };
        self.scene.overlay_lines = match self.shows {
            Mode::Cloud | Mode::Render => Vec::new(),
            Mode::Spline => super::spline_lines::handles(self.editor.splines()),
        };
        self.scene.lines.extend_from_slice(&self.bolt_lines);
    }

    /// Whether the render mode shows a bake that is out of date.
    pub fn bake_due(&self) -> bool {
        self.shows == Mode::Render && (self.bake_stale != Stale::No || self.lighting_stale)
    }

    /// What the render mode's bakes are to be made from, if the render mode shows
    /// the clouds and something changed since the last bake: the medium when the
    /// clouds changed (only the voxels an edit reached when it can); then, always,
    /// the bolts' and the ground's light. The world counts them as made from now on.
    pub fn take_bake(&mut self) -> Option<Inputs> {
        if !self.bake_due() {
            return None;
        }
        let inputs = Inputs {
            clouds: self.clouds().cloned().collect(),
            params: self.look.volume,
            voxels: self.look.voxels,
            medium: std::mem::replace(&mut self.bake_stale, Stale::No),
            previous: self.baked.clone(),
            emitters: self.emitters(),
            ground: self.look.volume.ground.unwrap_or(super::strike::GROUND_Y),
        };
        self.lighting_stale = false;
        Some(inputs)
    }

    /// Takes what a bake made; says what it was.
    pub fn install_bake(&mut self, outputs: Outputs) -> Rebaked {
        let medium = outputs.medium.is_some();
        if let Some(baked) = outputs.medium {
            self.baked = baked;
        }
        self.lighting = outputs.lighting;
        Rebaked {
            medium,
            lighting: true,
        }
    }

    /// `take_bake`, run here with the densities from `source` and installed.
    pub fn bake_if_stale(&mut self, source: &mut dyn Densities) -> anyhow::Result<Rebaked> {
        match self.take_bake() {
            Some(inputs) => Ok(self.install_bake(super::bake::run(inputs, source)?)),
            None => Ok(Rebaked::default()),
        }
    }

    /// Takes `look` for the render mode: a change of what the medium's bake depends on
    /// re-bakes it; of the extinction, the ground or the bolts' brightness, their
    /// light; of anything else (phase, steps, sun and sky colours, exposure), only the
    /// march.
    pub fn set_look(&mut self, look: RenderLook) {
        if !look.volume.bakes_alike(&self.look.volume) || look.voxels != self.look.voxels {
            self.bake_stale = Stale::All;
        }
        let power = look.bolt_power != self.look.bolt_power;
        self.lighting_stale |= power || !look.volume.lights_alike(&self.look.volume);
        self.look = look;
        if power {
            self.glow = self.make_glow_bolts();
            self.generation += 1;
        }
        self.refresh_background();
    }

    /// The frame's clear colour: the render mode's sky, or the day's.
    fn refresh_background(&mut self) {
        self.scene.clear_color = match self.shows {
            Mode::Render => self.look.background,
            _ => super::look::DAY_SKY,
        };
    }

    /// An error if a bake of the clouds at the look's voxels would pass
    /// `MAX_VOXELS`, saying what to lower.
    pub fn check_volume(&self) -> anyhow::Result<()> {
        let clouds: Vec<Cloud> = self.clouds().cloned().collect();
        let Some(grid) = Volume::new(&clouds, self.look.volume).grid(self.look.voxels) else {
            return Ok(());
        };
        let voxels = grid.len() as u64;
        if voxels > super::look::MAX_VOXELS {
            anyhow::bail!(
                "a volume of {} x {} x {} = {voxels} voxels is more than the {} a bake may have: \
                 lower --volume-voxels",
                grid.dims[0],
                grid.dims[1],
                grid.dims[2],
                super::look::MAX_VOXELS
            );
        }
        Ok(())
    }

    /// The last bake, if there are clouds.
    pub fn baked(&self) -> Option<&Baked> {
        self.baked.as_deref()
    }

    /// The bolts' light and the ground's, if there are clouds.
    pub fn lighting(&self) -> Option<(&BoltLight, &GroundMap)> {
        self.lighting.as_ref().map(|(b, g)| (b, g))
    }

    /// Every bolt as the volume's light: its segments in its glow colour, the
    /// branches dimmer, as at most `MAX_EMITTERS` chords.
    pub fn emitters(&self) -> Vec<Emitter> {
        let power = self.look.bolt_power;
        let shown = self.shown_bolts(1.0);
        let colored = shown
            .iter()
            .map(|(bolt, colors)| (bolt, colors.glow))
            .chain(self.bolts.iter().map(|b| (b, BOLT_LINE_COLOR)));
        let segments: Vec<(Vec3, Vec3, Vec3)> = colored
            .flat_map(|(bolt, glow)| {
                bolt.segments.iter().map(move |s| {
                    let share = 1.0 / (1.0 + 2.0 * s.depth as f32);
                    (s.start, s.end, glow * (power * share))
                })
            })
            .collect();
        clouds::volume::chords(&segments, MAX_EMITTERS)
    }

    /// Whether cloud `k`'s mesh has any triangle (a chunk part in the scene).
    pub fn has_surface(&self, k: usize) -> bool {
        self.parts
            .get(k)
            .is_some_and(|parts| parts.iter().any(Option::is_some))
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
        let bolts = self.editor.splines().all_bolts().chain(&self.bolts);
        for (k, bolt) in bolts.enumerate() {
            scene.bolt(&format!("bolt {}", k + 1), bolt, style)?;
        }
        Ok(scene)
    }
}
