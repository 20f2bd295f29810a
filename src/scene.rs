use glam::{Mat4, Vec3};

use crate::camera::SphericalCamera;
use crate::light::Lights;
use crate::material::Material;

/// Index of a mesh in `Scene::meshes`.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub struct MeshId(pub usize);

/// One draw of a mesh: where, and in what material.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Object {
    pub mesh: MeshId,
    pub transform: Mat4,
    pub material: Material,
}

/// What an exercise shows: meshes (uploaded once), the objects drawn each frame,
/// three lights and the starting camera. No Vulkan here.
#[derive(Clone, Debug)]
pub struct Scene {
    pub meshes: Vec<mesh::Mesh>,
    pub objects: Vec<Object>,
    pub lights: Lights,
    pub camera: SphericalCamera,
    pub clear_color: Vec3,
    /// Line-list vertices drawn this frame (sparks): rewritten every frame into a
    /// per-frame-in-flight vertex buffer, never a new mesh.
    pub lines: Vec<mesh::LineVertex>,
}

impl Scene {
    pub fn new(camera: SphericalCamera) -> Self {
        Self {
            meshes: Vec::new(),
            objects: Vec::new(),
            lights: Lights::default(),
            camera,
            clear_color: Vec3::new(0.02, 0.02, 0.03),
            lines: Vec::new(),
        }
    }

    pub fn add_mesh(&mut self, mesh: mesh::Mesh) -> MeshId {
        self.meshes.push(mesh);
        MeshId(self.meshes.len() - 1)
    }

    pub fn add(&mut self, mesh: MeshId, transform: Mat4, material: Material) {
        self.objects.push(Object {
            mesh,
            transform,
            material,
        });
    }
}

/// How the solid objects are rasterised (F1 / F2 / F3).
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, Default)]
pub enum PolygonMode {
    #[default]
    Fill,
    Line,
    Point,
}

/// What is drawn besides the scene's objects, and how.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct ViewOptions {
    /// O: solid objects as a flat fill with their edges drawn over it.
    pub outline: bool,
    pub axes: bool,
    pub light_markers: bool,
    pub polygon_mode: PolygonMode,
}

impl Default for ViewOptions {
    fn default() -> Self {
        Self {
            outline: false,
            axes: true,
            light_markers: true,
            polygon_mode: PolygonMode::Fill,
        }
    }
}
