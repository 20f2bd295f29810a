//! Bolts, clouds and the renderer's scenes as glTF 2.0, the format Blender, three.js,
//! Bevy, Godot and Unity import, with no Vulkan in it.
//!
//! - A bolt becomes closed tubes (the mesh crate's [`mesh::tube`]), one for each run
//!   of segments that continue one another, each segment a cylinder of its radius,
//!   in an emissive material of the channel colour with
//!   `KHR_materials_emissive_strength`, so that it blooms in an engine with bloom.
//!   Optionally ([`BoltStyle`]): the glow as a larger transparent shell, the
//!   segments as `LINES`, and the growth as an animation that scales each segment's
//!   node up from zero when the bolt reaches it.
//! - A cloud's mesh is a white, rough material; a renderer primitive its albedo; the
//!   renderer's camera a perspective camera.
//! - [`Export`] gathers them into one scene with named nodes and writes binary
//!   `.glb` ([`Format::Glb`]) or `.gltf` with the buffer embedded as a data URI.
//!
//! The document is built with `gltf-json`; nothing writes JSON by hand.
//!
//! ```
//! use export::{BoltStyle, Export, Format};
//!
//! let bolt = lightning::branching(&lightning::BranchingParams::default(), 3)?;
//! let mut export = Export::new();
//! export.bolt("bolt", &bolt, &BoltStyle::default())?;
//! let glb = export.finish(Format::Glb)?;
//! assert_eq!(&glb[..4], b"glTF");
//! # Ok::<(), Box<dyn std::error::Error>>(())
//! ```

mod bolt;
mod chains;
mod document;
mod scene;

use std::path::Path;

pub use bolt::{BoltStyle, GLOW_ALPHA, MAX_SIDES, check_bolts};
pub use chains::{Chain, SPAN_WIDTHS, chains};
pub use document::EMISSIVE_STRENGTH;
pub use scene::{CLOUD_WHITE, PLANE_SIZE};

use document::{Document, NodeId};

/// The largest binary buffer an export makes (1 GiB; a `.glb` may not pass 4 GiB).
pub const MAX_BUFFER_BYTES: usize = 1 << 30;

/// What an export could not do.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum ExportError {
    #[error(
        "the export would take about {bytes} bytes, past the limit of {max}: use fewer segments or sides"
    )]
    TooLarge { bytes: usize, max: usize },
    #[error("segment {segment}: {reason}")]
    Segment { segment: usize, reason: String },
    #[error("{name}: {reason}")]
    Primitive { name: String, reason: String },
    #[error("{0}")]
    Style(String),
    #[error("encoding the glTF binary: {0}")]
    Encode(String),
    #[error(
        "{0}: an export is named .glb (binary glTF) or .gltf (JSON with the buffer inside), or has no extension (binary)"
    )]
    Extension(String),
}

/// The two encodings of glTF.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Format {
    /// Binary glTF: a JSON chunk and a binary chunk in one file.
    Glb,
    /// JSON, with the buffer embedded as a base64 data URI.
    Gltf,
}

impl Format {
    /// The format a file name asks for by its extension; a name with none (a device
    /// such as `/dev/stdout`, a pipe) gets binary glTF.
    pub fn of_path(path: &Path) -> Result<Self, ExportError> {
        match path.extension().and_then(|e| e.to_str()) {
            None => Ok(Self::Glb),
            Some(e) if e.eq_ignore_ascii_case("glb") => Ok(Self::Glb),
            Some(e) if e.eq_ignore_ascii_case("gltf") => Ok(Self::Gltf),
            _ => Err(ExportError::Extension(path.display().to_string())),
        }
    }
}

/// One glTF scene being gathered: every bolt, cloud, primitive and camera added
/// becomes a named node at its top level.
#[derive(Debug, Default)]
pub struct Export {
    doc: Document,
    nodes: Vec<NodeId>,
}

impl Export {
    pub fn new() -> Self {
        Self::default()
    }

    /// Adds a bolt (nothing for a bolt with no segment of any length).
    pub fn bolt(
        &mut self,
        name: &str,
        bolt: &lightning::Bolt,
        style: &BoltStyle,
    ) -> Result<(), ExportError> {
        self.nodes
            .extend(bolt::add_bolt(&mut self.doc, name, bolt, style)?);
        Ok(())
    }

    /// Adds a cloud's mesh (nothing for an empty one).
    pub fn cloud(&mut self, name: &str, cloud: &clouds::CloudMesh) -> Result<(), ExportError> {
        self.nodes
            .extend(scene::add_cloud(&mut self.doc, name, cloud)?);
        Ok(())
    }

    /// Adds one of the renderer's primitives.
    pub fn primitive(
        &mut self,
        name: &str,
        primitive: &raytrace::Primitive,
    ) -> Result<(), ExportError> {
        let node = scene::add_primitive(&mut self.doc, name, primitive)?;
        self.nodes.push(node);
        Ok(())
    }

    /// Adds the renderer's camera, for an image `aspect_ratio` wide for 1 high.
    pub fn camera(
        &mut self,
        name: &str,
        camera: &raytrace::Camera,
        aspect_ratio: f32,
    ) -> Result<(), ExportError> {
        let node = scene::add_camera(&mut self.doc, name, camera, aspect_ratio)?;
        self.nodes.push(node);
        Ok(())
    }

    /// The scene, encoded.
    pub fn finish(self, format: Format) -> Result<Vec<u8>, ExportError> {
        self.doc.finish(self.nodes, format)
    }
}
