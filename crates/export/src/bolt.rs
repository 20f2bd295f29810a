//! A bolt as glTF: its channel as emissive tubes, and optionally its glow as a
//! larger transparent shell, its skeleton as lines, and its growth as an animation.

use glam::Vec3;
use gltf_json as json;
use json::validation::Checked::Valid;
use lightning::Bolt;

use std::ops::Range;

use crate::chains::chains;
use crate::document::{AccessorId, Document, MaterialId, NodeId};
use crate::{ExportError, MAX_BUFFER_BYTES};

/// The most sides a bolt's tubes may have in an export.
pub const MAX_SIDES: u32 = 64;
/// The glow shell's opacity.
pub const GLOW_ALPHA: f32 = 0.2;

/// How a bolt is exported.
#[derive(Clone, Debug, PartialEq)]
pub struct BoltStyle {
    /// Vertices around each tube (3 to [`MAX_SIDES`]; default 8).
    pub sides: u32,
    /// The channel's emissive colour (default white, the renderer's).
    pub channel_color: Vec3,
    /// The glow shell's colour (default the renderer's pale violet).
    pub glow_color: Vec3,
    /// `KHR_materials_emissive_strength` of the channel (default 10, so that engines
    /// with bloom make it bloom); the glow shell has a tenth of it, at least 1.
    pub emissive_strength: f32,
    /// Adds the glow as a transparent tube of the renderer's glow width, max(3 w, 0.08).
    pub glow_shell: bool,
    /// Adds the segments as a `LINES` primitive (the skeleton).
    pub lines: bool,
    /// Adds an animation of this many seconds in which each segment's node scales up
    /// from zero as the bolt grows to it (`raytrace --animate`'s arrival order).
    pub growth_seconds: Option<f32>,
}

impl Default for BoltStyle {
    fn default() -> Self {
        Self {
            sides: 8,
            channel_color: raytrace::CHANNEL_COLOR,
            glow_color: raytrace::GLOW_COLOR,
            emissive_strength: 10.0,
            glow_shell: false,
            lines: false,
            growth_seconds: None,
        }
    }
}

impl BoltStyle {
    pub fn validate(&self) -> Result<(), ExportError> {
        let bad =
            |what: &str, value: String| Err(ExportError::Style(format!("{what} must be {value}")));
        if !(3..=MAX_SIDES).contains(&self.sides) {
            return bad("sides", format!("3 to {MAX_SIDES}, got {}", self.sides));
        }
        for (what, c) in [
            ("the channel colour", self.channel_color),
            ("the glow colour", self.glow_color),
        ] {
            if !(c.is_finite() && c.min_element() >= 0.0) {
                return bad(what, format!("finite and not negative, got {c}"));
            }
        }
        if !(self.emissive_strength.is_finite() && self.emissive_strength >= 0.0) {
            return bad(
                "the emissive strength",
                format!("finite and not negative, got {}", self.emissive_strength),
            );
        }
        if let Some(s) = self.growth_seconds.filter(|s| !(s.is_finite() && *s > 0.0)) {
            return bad(
                "the growth time",
                format!("a positive number of seconds, got {s}"),
            );
        }
        Ok(())
    }

    /// About how many bytes the bolt's buffers take, before any is built.
    fn estimate(&self, bolt: &Bolt) -> usize {
        // A ring of vertices (24 bytes each) and two triangles (12 bytes) a side per
        // segment; pieces of a growth animation copy their start rings.
        let per_segment = self.sides as usize * (24 + 24);
        let shells = if self.glow_shell { 2 } else { 1 };
        let growth = if self.growth_seconds.is_some() { 2 } else { 1 };
        bolt.segments
            .len()
            .saturating_mul(per_segment * shells * growth)
    }
}

/// Whether `bolts` can be exported together in `style`: the style's values, every
/// segment's numbers, and the size of their buffers (at most [`MAX_BUFFER_BYTES`]),
/// all checked before anything is built.
pub fn check_bolts(bolts: &[Bolt], style: &BoltStyle) -> Result<(), ExportError> {
    style.validate()?;
    let mut estimate = 0usize;
    for bolt in bolts {
        for (segment, s) in bolt.segments.iter().enumerate() {
            if !(s.start.is_finite() && s.end.is_finite() && s.radius.is_finite() && s.radius > 0.0)
            {
                return Err(ExportError::Segment {
                    segment,
                    reason: "a number that is not finite, or a radius of 0 or less".to_owned(),
                });
            }
        }
        estimate = estimate.saturating_add(style.estimate(bolt));
    }
    if estimate > MAX_BUFFER_BYTES {
        return Err(ExportError::TooLarge {
            bytes: estimate,
            max: MAX_BUFFER_BYTES,
        });
    }
    Ok(())
}

/// The colour as an emissive factor (in [0, 1]) and the strength that restores a
/// colour brighter than 1.
fn emission(color: Vec3, strength: f32) -> ([f32; 3], f32) {
    let peak = color.max_element();
    if peak > 1.0 {
        ((color / peak).to_array(), strength * peak)
    } else {
        (color.to_array(), strength)
    }
}

fn emissive_material(
    name: String,
    color: Vec3,
    strength: f32,
    alpha: Option<f32>,
) -> json::Material {
    let (factor, strength) = emission(color, strength);
    let base = color / color.max_element().max(1.0);
    json::Material {
        name: Some(name),
        alpha_mode: Valid(if alpha.is_some() {
            json::material::AlphaMode::Blend
        } else {
            json::material::AlphaMode::Opaque
        }),
        pbr_metallic_roughness: json::material::PbrMetallicRoughness {
            base_color_factor: json::material::PbrBaseColorFactor(
                base.extend(alpha.unwrap_or(1.0)).to_array(),
            ),
            metallic_factor: json::material::StrengthFactor(0.0),
            roughness_factor: json::material::StrengthFactor(1.0),
            ..Default::default()
        },
        emissive_factor: json::material::EmissiveFactor(factor),
        extensions: (strength != 1.0).then(|| {
            // Built from the default: other gltf-json features add fields.
            let mut extensions = json::extensions::material::Material::default();
            extensions.emissive_strength = Some(json::extensions::material::EmissiveStrength {
                emissive_strength: json::extensions::material::EmissiveStrengthFactor(strength),
            });
            extensions
        }),
        ..Default::default()
    }
}

/// Each tube segment's bolt segments and its triangles in the combined mesh.
type Pieces = Vec<(Range<usize>, Range<usize>)>;

/// The bolt's tubes, every chain swept with `radius` of each segment's radius, in one
/// mesh, and its pieces.
fn tubes(
    bolt: &Bolt,
    sides: u32,
    radius: impl Fn(f32) -> f32,
) -> Result<(mesh::Mesh, Pieces), ExportError> {
    let mut all = mesh::Mesh::default();
    let mut pieces = Vec::new();
    for chain in chains(bolt, radius) {
        let tube =
            mesh::tube(&chain.points, &chain.radii, sides).map_err(|e| ExportError::Segment {
                segment: chain.spans[0].start,
                reason: e.to_string(),
            })?;
        let offset = all.triangle_count();
        for (span, piece) in chain.spans.into_iter().zip(tube.pieces) {
            pieces.push((span, piece.start + offset..piece.end + offset));
        }
        all.append(tube.mesh);
    }
    Ok((all, pieces))
}

/// Adds `bolt` under a node named `name`: a child "channel" (and "glow", "lines"),
/// or with growth one child a segment. Returns the node, or `None` for a bolt with
/// no segment of any length.
pub fn add_bolt(
    doc: &mut Document,
    name: &str,
    bolt: &Bolt,
    style: &BoltStyle,
) -> Result<Option<NodeId>, ExportError> {
    check_bolts(std::slice::from_ref(bolt), style)?;
    let (tube, pieces) = tubes(bolt, style.sides, |r| r)?;
    if pieces.is_empty() {
        return Ok(None);
    }
    let channel = doc.material(emissive_material(
        format!("{name} channel"),
        style.channel_color,
        style.emissive_strength,
        None,
    ));
    let mut parts = vec![("channel", tube, pieces, channel)];
    if style.glow_shell {
        let glow = doc.material(emissive_material(
            format!("{name} glow"),
            style.glow_color,
            (0.1 * style.emissive_strength).max(1.0),
            Some(GLOW_ALPHA),
        ));
        let (shell, pieces) = tubes(bolt, style.sides, raytrace::glow_width)?;
        parts.push(("glow", shell, pieces, glow));
    }
    let mut children = Vec::new();
    match style.growth_seconds {
        None => {
            for (part, mesh, _, material) in &parts {
                let label = format!("{name} {part}");
                let mesh = doc.triangles(&label, mesh, *material)?;
                children.push(doc.node(named_node(label, mesh)));
            }
        }
        Some(seconds) => children = grow(doc, name, bolt, seconds, &parts)?,
    }
    if style.lines {
        let positions: Vec<[f32; 3]> = bolt
            .segments
            .iter()
            .flat_map(|s| [s.start.to_array(), s.end.to_array()])
            .collect();
        let indices: Vec<u32> = (0..positions.len() as u32).collect();
        let mesh = doc.lines(&format!("{name} lines"), &positions, &indices, channel)?;
        children.push(doc.node(named_node(format!("{name} lines"), mesh)));
    }
    Ok(Some(doc.node(json::Node {
        name: Some(name.to_owned()),
        children: Some(children),
        ..Default::default()
    })))
}

fn named_node(name: String, mesh: json::Index<json::Mesh>) -> json::Node {
    json::Node {
        name: Some(name),
        mesh: Some(mesh),
        ..Default::default()
    }
}

/// One node a piece of each tube, placed at its first segment's start with the
/// piece about it, and an animation that scales each from zero to one while the
/// bolt grows along its segments.
fn grow(
    doc: &mut Document,
    name: &str,
    bolt: &Bolt,
    seconds: f32,
    parts: &[(&str, mesh::Mesh, Pieces, MaterialId)],
) -> Result<Vec<NodeId>, ExportError> {
    let arrival = raytrace::arrival(bolt);
    let longest = arrival.iter().copied().fold(0.0f32, f32::max);
    let per_unit = seconds / longest;
    let scales = doc.keys(&[[0.0; 3], [1.0; 3]])?;
    let mut children = Vec::new();
    let mut channels = Vec::new();
    let mut samplers = Vec::new();
    for (part, tube, pieces, material) in parts {
        for (span, triangles) in pieces {
            let first = &bolt.segments[span.start];
            let label = format!("{name} {part} {}", span.start);
            let piece = about(&tube.submesh(triangles.clone()), first.start);
            let mesh = doc.triangles(&label, &piece, *material)?;
            let node = doc.node(json::Node {
                name: Some(label),
                mesh: Some(mesh),
                translation: Some(first.start.to_array()),
                ..Default::default()
            });
            let start = ((arrival[span.start] - first.length()) * per_unit).max(0.0);
            let end = arrival[span.end - 1] * per_unit;
            let end = if end > start { end } else { start.next_up() };
            let times = doc.times(&[start, end])?;
            samplers.push(sampler(times, scales));
            channels.push(json::animation::Channel {
                sampler: json::Index::new(samplers.len() as u32 - 1),
                target: json::animation::Target {
                    extensions: None,
                    extras: Default::default(),
                    node,
                    path: Valid(json::animation::Property::Scale),
                },
                extensions: None,
                extras: Default::default(),
            });
            children.push(node);
        }
    }
    doc.animation(json::Animation {
        extensions: None,
        extras: Default::default(),
        channels,
        name: Some(format!("{name} growth")),
        samplers,
    });
    Ok(children)
}

fn sampler(input: AccessorId, output: AccessorId) -> json::animation::Sampler {
    json::animation::Sampler {
        extensions: None,
        extras: Default::default(),
        input,
        interpolation: Valid(json::animation::Interpolation::Linear),
        output,
    }
}

/// `mesh` moved so that `origin` is at its origin.
fn about(mesh: &mesh::Mesh, origin: Vec3) -> mesh::Mesh {
    let mut moved = mesh.clone();
    for v in &mut moved.vertices {
        v.position = (Vec3::from(v.position) - origin).to_array();
    }
    moved
}
