//! What storm's modes share: the scene and its camera, the clouds' editor, the bolts,
//! and the scene meshes that draw the clouds, kept in line with the editor chunk by
//! chunk.

use std::path::{Path, PathBuf};

use anyhow::Context;
use clouds::{Changes, Cloud, CloudMesh};
use glam::{Mat4, Vec3};

use super::editor::Editor;
use crate::logic::material::Material;
use crate::logic::scene::{MeshId, Scene};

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
/// never moves the view), the clouds' editor and its undo history, the bolts.
pub struct World {
    pub scene: Scene,
    pub editor: Editor,
    /// The bolts given with `--bolt`, and the lines that draw them.
    bolts: Vec<lightning::Bolt>,
    bolt_lines: Vec<mesh::LineVertex>,
    /// Each cloud's mesh as one scene mesh per non-empty chunk, so that an edit
    /// uploads only the chunks it re-meshed.
    parts: Vec<Vec<Option<MeshId>>>,
    /// Where F5 saves and F9 loads: the first cloud's file (the others number on).
    pub save_path: PathBuf,
}

impl World {
    /// The world of `clouds` and `bolts`, meshed, in `scene`.
    pub fn new(
        scene: Scene,
        editor: Editor,
        bolts: Vec<lightning::Bolt>,
        save_path: PathBuf,
    ) -> Self {
        let mut world = Self {
            scene,
            editor,
            bolt_lines: bolt_lines(&bolts),
            bolts,
            parts: Vec::new(),
            save_path,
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

    /// Writes every cloud as JSON: the first to `path`, cloud k (from 2) beside it
    /// with `-k` before the extension, and removes the numbered files past the last
    /// cloud that an earlier save of more clouds left, so that the set `load` reads
    /// is the one saved. Returns the paths written.
    pub fn save(&self, path: &Path) -> anyhow::Result<Vec<PathBuf>> {
        let mut written = Vec::new();
        for (k, cloud) in self.editor.clouds().enumerate() {
            let target = numbered(path, k);
            crate::shell::files::write_bytes(&target, cloud.to_json().as_bytes())
                .with_context(|| format!("saving {}", target.display()))?;
            written.push(target);
        }
        for k in written.len().. {
            let stale = numbered(path, k);
            if !stale.is_file() {
                break;
            }
            std::fs::remove_file(&stale)
                .with_context(|| format!("removing the stale {}", stale.display()))?;
        }
        Ok(written)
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
        for (k, bolt) in self.bolts.iter().enumerate() {
            scene.bolt(&format!("bolt {}", k + 1), bolt, style)?;
        }
        Ok(scene)
    }
}

/// The clouds `World::save` wrote to `path`: the first must be there, the numbered
/// ones are read while they exist.
pub fn load_clouds(path: &Path) -> anyhow::Result<Vec<Cloud>> {
    let mut clouds = vec![load_cloud(path)?];
    while let Some(next) = Some(numbered(path, clouds.len())).filter(|p| p.exists()) {
        clouds.push(load_cloud(&next)?);
    }
    Ok(clouds)
}

/// The cloud in the file at `path`, read bounded and interruptible
/// (`shell::input_file`).
pub fn load_cloud(path: &Path) -> anyhow::Result<Cloud> {
    let text = crate::shell::input_file::read_text(path)?;
    Ok(Cloud::from_json(&text, &path.display().to_string())?)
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
