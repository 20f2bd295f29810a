//! Clouds, the renderer's primitives and its camera as glTF nodes.

use glam::{Mat3, Quat, Vec3};
use gltf_json as json;
use json::validation::Checked::Valid;
use raytrace::{Camera, Primitive};

use crate::ExportError;
use crate::document::{Document, NodeId};

/// The side of the square that stands for an infinite plane.
pub const PLANE_SIZE: f32 = 20.0;
/// A cloud's base colour: white, rough, not metallic.
pub const CLOUD_WHITE: [f32; 4] = [0.92, 0.92, 0.95, 1.0];

fn rough(name: String, color: [f32; 4]) -> json::Material {
    json::Material {
        name: Some(name),
        pbr_metallic_roughness: json::material::PbrMetallicRoughness {
            base_color_factor: json::material::PbrBaseColorFactor(color),
            metallic_factor: json::material::StrengthFactor(0.0),
            roughness_factor: json::material::StrengthFactor(1.0),
            ..Default::default()
        },
        ..Default::default()
    }
}

fn mesh_node(
    doc: &mut Document,
    name: &str,
    mesh: &mesh::Mesh,
    color: [f32; 4],
) -> Result<NodeId, ExportError> {
    let material = doc.material(rough(name.to_owned(), color));
    let mesh = doc.triangles(name, mesh, material)?;
    Ok(doc.node(json::Node {
        name: Some(name.to_owned()),
        mesh: Some(mesh),
        ..Default::default()
    }))
}

/// A cloud's mesh in a white, rough material; `None` for an empty mesh.
pub fn add_cloud(
    doc: &mut Document,
    name: &str,
    cloud: &clouds::CloudMesh,
) -> Result<Option<NodeId>, ExportError> {
    if cloud.indices.is_empty() {
        return Ok(None);
    }
    mesh_node(doc, name, &cloud.to_mesh(), CLOUD_WHITE).map(Some)
}

/// One of the renderer's primitives in its albedo; a plane is a square of side
/// [`PLANE_SIZE`] about the point of it nearest the origin.
pub fn add_primitive(
    doc: &mut Document,
    name: &str,
    primitive: &Primitive,
) -> Result<NodeId, ExportError> {
    let bad = |e: mesh::MeshError| ExportError::Primitive {
        name: name.to_owned(),
        reason: e.to_string(),
    };
    let (mesh, albedo) = match *primitive {
        Primitive::Sphere {
            centre,
            radius,
            albedo,
        } => {
            let mut m = mesh::uv_sphere(radius, 48, 24).map_err(bad)?;
            moved(&mut m, |p| p + centre, |n| n);
            (m, albedo)
        }
        Primitive::Plane {
            normal,
            offset,
            albedo,
        } => {
            let mut m = mesh::plane(PLANE_SIZE, 8).map_err(bad)?;
            let turn = Quat::from_rotation_arc(Vec3::Y, normal.normalize());
            let shift = normal.normalize() * (offset / normal.length());
            moved(&mut m, |p| turn * p + shift, |n| turn * n);
            (m, albedo)
        }
        Primitive::Box { min, max, albedo } => (mesh::cuboid(min, max).map_err(bad)?, albedo),
    };
    mesh_node(doc, name, &mesh, albedo.extend(1.0).to_array())
}

fn moved(mesh: &mut mesh::Mesh, place: impl Fn(Vec3) -> Vec3, turn: impl Fn(Vec3) -> Vec3) {
    for v in &mut mesh.vertices {
        v.position = place(Vec3::from(v.position)).to_array();
        v.normal = turn(Vec3::from(v.normal)).normalize().to_array();
    }
}

/// The renderer's pinhole camera as a perspective camera node (glTF cameras look
/// down their -z with +y up).
pub fn add_camera(
    doc: &mut Document,
    name: &str,
    camera: &Camera,
    aspect_ratio: f32,
) -> Result<NodeId, ExportError> {
    let forward = (camera.target - camera.eye).normalize();
    let right = forward.cross(camera.up).normalize();
    if !(forward.is_finite() && right.is_finite() && aspect_ratio.is_finite() && aspect_ratio > 0.0)
    {
        return Err(ExportError::Primitive {
            name: name.to_owned(),
            reason: "the camera has no direction, or an up along its view".to_owned(),
        });
    }
    let up = right.cross(forward);
    let rotation = Quat::from_mat3(&Mat3::from_cols(right, up, -forward)).normalize();
    let lens = doc.camera(json::Camera {
        name: Some(name.to_owned()),
        orthographic: None,
        perspective: Some(json::camera::Perspective {
            aspect_ratio: Some(aspect_ratio),
            yfov: camera.fovy_deg.to_radians(),
            zfar: None,
            znear: 0.01,
            extensions: None,
            extras: Default::default(),
        }),
        type_: Valid(json::camera::Type::Perspective),
        extensions: None,
        extras: Default::default(),
    });
    Ok(doc.node(json::Node {
        name: Some(name.to_owned()),
        camera: Some(lens),
        translation: Some(camera.eye.to_array()),
        rotation: Some(json::scene::UnitQuaternion(rotation.to_array())),
        ..Default::default()
    }))
}
