//! A glTF document and its one binary buffer, built through `gltf-json`.
//!
//! Every array that goes into the buffer is 4-byte aligned and gets its own buffer
//! view; positions carry the `min` and `max` the specification requires.

use std::borrow::Cow;
use std::collections::BTreeMap;

use base64::Engine as _;
use gltf_json as json;
use json::validation::Checked::Valid;
use json::validation::USize64;

use crate::{ExportError, Format, MAX_BUFFER_BYTES};

/// A material's place in the document.
pub type MaterialId = json::Index<json::Material>;
/// A node's place in the document.
pub type NodeId = json::Index<json::Node>;
/// An accessor's place in the document.
pub type AccessorId = json::Index<json::Accessor>;

/// The extension that scales emission past 1 (for bloom in engines that have it).
pub const EMISSIVE_STRENGTH: &str = "KHR_materials_emissive_strength";

/// A glTF document being built: the JSON root and its binary buffer.
#[derive(Debug)]
pub struct Document {
    root: json::Root,
    bin: Vec<u8>,
}

impl Default for Document {
    fn default() -> Self {
        Self::new()
    }
}

impl Document {
    pub fn new() -> Self {
        let mut root = json::Root::default();
        root.asset.generator = Some(format!("frankenlab {}", env!("CARGO_PKG_VERSION")));
        Self {
            root,
            bin: Vec::new(),
        }
    }

    /// Appends `bytes` as a buffer view of its own.
    fn view(
        &mut self,
        bytes: &[u8],
        target: Option<json::buffer::Target>,
    ) -> Result<json::Index<json::buffer::View>, ExportError> {
        let offset = self.bin.len();
        let bytes_after = offset + bytes.len().next_multiple_of(4);
        if bytes_after > MAX_BUFFER_BYTES {
            return Err(ExportError::TooLarge {
                bytes: bytes_after,
                max: MAX_BUFFER_BYTES,
            });
        }
        self.bin.extend_from_slice(bytes);
        self.bin.resize(bytes_after, 0);
        Ok(self.root.push(json::buffer::View {
            buffer: json::Index::new(0),
            byte_length: USize64::from(bytes.len()),
            byte_offset: Some(USize64::from(offset)),
            byte_stride: None,
            extensions: None,
            extras: Default::default(),
            name: None,
            target: target.map(Valid),
        }))
    }

    fn accessor(
        &mut self,
        bytes: &[u8],
        count: usize,
        kind: (json::accessor::ComponentType, json::accessor::Type),
        target: Option<json::buffer::Target>,
        bounds: Option<(Vec<f32>, Vec<f32>)>,
    ) -> Result<AccessorId, ExportError> {
        let view = self.view(bytes, target)?;
        let (min, max) = bounds.unzip();
        Ok(self.root.push(json::Accessor {
            buffer_view: Some(view),
            byte_offset: None,
            count: USize64::from(count),
            component_type: Valid(json::accessor::GenericComponentType(kind.0)),
            extensions: None,
            extras: Default::default(),
            type_: Valid(kind.1),
            min: min.map(json::Value::from),
            max: max.map(json::Value::from),
            name: None,
            normalized: false,
            sparse: None,
        }))
    }

    /// Three-component float vectors (positions carry their bounds).
    pub fn vec3s(&mut self, values: &[[f32; 3]], bounded: bool) -> Result<AccessorId, ExportError> {
        let bounds = bounded.then(|| {
            let mut lo = [f32::INFINITY; 3];
            let mut hi = [f32::NEG_INFINITY; 3];
            for v in values {
                for k in 0..3 {
                    lo[k] = lo[k].min(v[k]);
                    hi[k] = hi[k].max(v[k]);
                }
            }
            (lo.to_vec(), hi.to_vec())
        });
        self.accessor(
            bytemuck::cast_slice(values),
            values.len(),
            (
                json::accessor::ComponentType::F32,
                json::accessor::Type::Vec3,
            ),
            Some(json::buffer::Target::ArrayBuffer),
            bounds,
        )
    }

    /// Triangle or line indices.
    pub fn indices(&mut self, values: &[u32]) -> Result<AccessorId, ExportError> {
        self.accessor(
            bytemuck::cast_slice(values),
            values.len(),
            (
                json::accessor::ComponentType::U32,
                json::accessor::Type::Scalar,
            ),
            Some(json::buffer::Target::ElementArrayBuffer),
            None,
        )
    }

    /// Key-frame times in seconds, increasing (they carry their bounds, as animation
    /// inputs must).
    pub fn times(&mut self, values: &[f32]) -> Result<AccessorId, ExportError> {
        let lo = values.iter().copied().fold(f32::INFINITY, f32::min);
        let hi = values.iter().copied().fold(f32::NEG_INFINITY, f32::max);
        self.accessor(
            bytemuck::cast_slice(values),
            values.len(),
            (
                json::accessor::ComponentType::F32,
                json::accessor::Type::Scalar,
            ),
            None,
            Some((vec![lo], vec![hi])),
        )
    }

    /// Animation outputs: one vector a key frame.
    pub fn keys(&mut self, values: &[[f32; 3]]) -> Result<AccessorId, ExportError> {
        self.accessor(
            bytemuck::cast_slice(values),
            values.len(),
            (
                json::accessor::ComponentType::F32,
                json::accessor::Type::Vec3,
            ),
            None,
            None,
        )
    }

    /// A triangle mesh with positions and normals, in one material.
    pub fn triangles(
        &mut self,
        name: &str,
        mesh: &mesh::Mesh,
        material: MaterialId,
    ) -> Result<json::Index<json::Mesh>, ExportError> {
        let positions: Vec<[f32; 3]> = mesh.vertices.iter().map(|v| v.position).collect();
        let normals: Vec<[f32; 3]> = mesh.vertices.iter().map(|v| v.normal).collect();
        let positions = self.vec3s(&positions, true)?;
        let normals = self.vec3s(&normals, false)?;
        let indices = self.indices(&mesh.indices)?;
        let attributes = BTreeMap::from([
            (Valid(json::mesh::Semantic::Positions), positions),
            (Valid(json::mesh::Semantic::Normals), normals),
        ]);
        Ok(self.primitive_mesh(
            name,
            attributes,
            indices,
            material,
            json::mesh::Mode::Triangles,
        ))
    }

    /// Line segments between `positions` (two a segment, `indices` giving the pairs).
    pub fn lines(
        &mut self,
        name: &str,
        positions: &[[f32; 3]],
        indices: &[u32],
        material: MaterialId,
    ) -> Result<json::Index<json::Mesh>, ExportError> {
        let positions = self.vec3s(positions, true)?;
        let indices = self.indices(indices)?;
        let attributes = BTreeMap::from([(Valid(json::mesh::Semantic::Positions), positions)]);
        Ok(self.primitive_mesh(name, attributes, indices, material, json::mesh::Mode::Lines))
    }

    fn primitive_mesh(
        &mut self,
        name: &str,
        attributes: BTreeMap<json::validation::Checked<json::mesh::Semantic>, AccessorId>,
        indices: AccessorId,
        material: MaterialId,
        mode: json::mesh::Mode,
    ) -> json::Index<json::Mesh> {
        self.root.push(json::Mesh {
            extensions: None,
            extras: Default::default(),
            name: Some(name.to_owned()),
            primitives: vec![json::mesh::Primitive {
                attributes,
                extensions: None,
                extras: Default::default(),
                indices: Some(indices),
                material: Some(material),
                mode: Valid(mode),
                targets: None,
            }],
            weights: None,
        })
    }

    /// Adds a material; one with an emissive strength other than 1 declares the
    /// extension it uses.
    pub fn material(&mut self, material: json::Material) -> MaterialId {
        let strong = material
            .extensions
            .as_ref()
            .is_some_and(|e| e.emissive_strength.is_some());
        if strong
            && !self
                .root
                .extensions_used
                .iter()
                .any(|e| e == EMISSIVE_STRENGTH)
        {
            self.root.extensions_used.push(EMISSIVE_STRENGTH.to_owned());
        }
        self.root.push(material)
    }

    pub fn node(&mut self, node: json::Node) -> NodeId {
        self.root.push(node)
    }

    pub fn camera(&mut self, camera: json::Camera) -> json::Index<json::Camera> {
        self.root.push(camera)
    }

    pub fn animation(&mut self, animation: json::Animation) {
        self.root.push(animation);
    }

    /// Finishes the document with one scene of `nodes` and encodes it.
    pub fn finish(mut self, nodes: Vec<NodeId>, format: Format) -> Result<Vec<u8>, ExportError> {
        let scene = self.root.push(json::Scene {
            extensions: None,
            extras: Default::default(),
            name: Some("frankenlab".to_owned()),
            nodes,
        });
        self.root.scene = Some(scene);
        let uri = match format {
            Format::Glb => None,
            Format::Gltf => Some(format!(
                "data:application/octet-stream;base64,{}",
                base64::engine::general_purpose::STANDARD.encode(&self.bin)
            )),
        };
        if !self.bin.is_empty() {
            self.root.push(json::Buffer {
                byte_length: USize64::from(self.bin.len()),
                extensions: None,
                extras: Default::default(),
                name: None,
                uri,
            });
        }
        match format {
            Format::Gltf => {
                let mut text = json::serialize::to_string_pretty(&self.root)
                    .expect("a glTF root always serialises");
                text.push('\n');
                Ok(text.into_bytes())
            }
            Format::Glb => {
                let text =
                    json::serialize::to_string(&self.root).expect("a glTF root always serialises");
                let glb = gltf::binary::Glb {
                    header: gltf::binary::Header {
                        magic: *b"glTF",
                        version: 2,
                        // Computed again by `to_vec`.
                        length: 0,
                    },
                    json: Cow::Owned(text.into_bytes()),
                    bin: (!self.bin.is_empty()).then_some(Cow::Owned(self.bin)),
                };
                glb.to_vec().map_err(|e| ExportError::Encode(e.to_string()))
            }
        }
    }
}
