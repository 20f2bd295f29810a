//! What a program shows, as plain data: meshes and the objects that draw them, each
//! addressed by the handle that adding it returned, the three lights, the starting
//! camera and the frame's line vertices. The raster pass mirrors it on the GPU and
//! re-uploads a mesh when its version changes, so meshes can be added, replaced and
//! removed while running.

use glam::{Mat4, Vec3};
use slotmap::SlotMap;

use crate::logic::camera::SphericalCamera;
use crate::logic::detail::Detail;
use crate::logic::light::Lights;
use crate::logic::material::Material;

slotmap::new_key_type! {
    /// A mesh of a `Scene`.
    pub struct MeshId;
    /// An object of a `Scene`.
    pub struct ObjectId;
}

/// One draw of a mesh: where, and in what material.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Object {
    pub mesh: MeshId,
    pub transform: Mat4,
    pub material: Material,
    /// Hidden objects keep their handle and are not drawn.
    pub visible: bool,
}

/// A mesh and how many times it was replaced (the raster pass re-uploads on change).
#[derive(Clone, Debug)]
pub struct MeshEntry {
    pub mesh: mesh::Mesh,
    /// A coarser tessellation of the same surface, drawn at `Detail::Reduced`.
    pub reduced: Option<mesh::Mesh>,
    pub version: u64,
}

impl MeshEntry {
    /// The tessellation to draw at `detail`.
    pub fn at(&self, detail: Detail) -> &mesh::Mesh {
        match (detail, &self.reduced) {
            (Detail::Reduced, Some(reduced)) => reduced,
            _ => &self.mesh,
        }
    }
}

#[derive(Clone, Debug)]
pub struct Scene {
    meshes: SlotMap<MeshId, MeshEntry>,
    objects: SlotMap<ObjectId, Object>,
    pub lights: Lights,
    pub camera: SphericalCamera,
    pub clear_color: Vec3,
    /// Line-list vertices drawn this frame (sparks): rewritten every frame into a
    /// per-frame-in-flight vertex buffer, never a new mesh.
    pub lines: Vec<mesh::LineVertex>,
    /// Line-list vertices drawn over everything, hidden by nothing (an editor's
    /// handles), rewritten every frame as `lines` are.
    pub overlay_lines: Vec<mesh::LineVertex>,
    /// Extra point lights this frame (a spark lighting the scene; at most 16 drawn).
    pub spark_lights: Vec<crate::logic::light::PointLight>,
}

impl Scene {
    pub fn new(camera: SphericalCamera) -> Self {
        Self {
            meshes: SlotMap::with_key(),
            objects: SlotMap::with_key(),
            lights: Lights::default(),
            camera,
            clear_color: Vec3::new(0.02, 0.02, 0.03),
            lines: Vec::new(),
            overlay_lines: Vec::new(),
            spark_lights: Vec::new(),
        }
    }

    pub fn add_mesh(&mut self, mesh: mesh::Mesh) -> MeshId {
        self.meshes.insert(MeshEntry {
            mesh,
            reduced: None,
            version: 0,
        })
    }

    /// Adds a mesh with a coarser tessellation for `Detail::Reduced`.
    pub fn add_mesh_with_reduced(&mut self, mesh: mesh::Mesh, reduced: mesh::Mesh) -> MeshId {
        self.meshes.insert(MeshEntry {
            mesh,
            reduced: Some(reduced),
            version: 0,
        })
    }

    /// Replaces mesh `id`'s geometry (at every detail); objects drawing it show the new
    /// one from the next frame. Returns false for a mesh that is not there.
    pub fn replace_mesh(&mut self, id: MeshId, mesh: mesh::Mesh) -> bool {
        match self.meshes.get_mut(id) {
            Some(entry) => {
                entry.mesh = mesh;
                entry.reduced = None;
                entry.version += 1;
                true
            }
            None => false,
        }
    }

    /// Removes mesh `id` and every object that draws it.
    pub fn remove_mesh(&mut self, id: MeshId) -> Option<mesh::Mesh> {
        self.objects.retain(|_, o| o.mesh != id);
        self.meshes.remove(id).map(|e| e.mesh)
    }

    pub fn mesh(&self, id: MeshId) -> Option<&MeshEntry> {
        self.meshes.get(id)
    }

    pub fn meshes(&self) -> impl Iterator<Item = (MeshId, &MeshEntry)> {
        self.meshes.iter()
    }

    /// Adds a visible object drawing `mesh`.
    pub fn add(&mut self, mesh: MeshId, transform: Mat4, material: Material) -> ObjectId {
        self.objects.insert(Object {
            mesh,
            transform,
            material,
            visible: true,
        })
    }

    pub fn object(&self, id: ObjectId) -> Option<&Object> {
        self.objects.get(id)
    }

    pub fn object_mut(&mut self, id: ObjectId) -> Option<&mut Object> {
        self.objects.get_mut(id)
    }

    pub fn remove(&mut self, id: ObjectId) -> Option<Object> {
        self.objects.remove(id)
    }

    /// Every object, hidden ones included.
    pub fn objects(&self) -> impl Iterator<Item = (ObjectId, &Object)> {
        self.objects.iter()
    }

    /// Every object, to change (show or hide them all).
    pub fn objects_mut(&mut self) -> impl Iterator<Item = (ObjectId, &mut Object)> {
        self.objects.iter_mut()
    }

    /// The objects to draw this frame.
    pub fn visible_objects(&self) -> impl Iterator<Item = &Object> {
        self.objects.values().filter(|o| o.visible)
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
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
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

#[cfg(test)]
mod tests {
    use super::*;

    fn tiny() -> mesh::Mesh {
        mesh::uv_sphere(1.0, 4, 3).unwrap()
    }

    #[test]
    fn handles_survive_removal_of_others() {
        let mut scene = Scene::new(SphericalCamera::new(0.0, 0.0, 5.0));
        let m = scene.add_mesh(tiny());
        let a = scene.add(m, Mat4::IDENTITY, Material::emissive(Vec3::X));
        let b = scene.add(m, Mat4::IDENTITY, Material::emissive(Vec3::Y));
        scene.remove(a);
        assert_eq!(scene.object(b).unwrap().material.emission, Vec3::Y);
        assert!(scene.object(a).is_none(), "a stale handle finds nothing");
        let c = scene.add(m, Mat4::IDENTITY, Material::emissive(Vec3::Z));
        assert_ne!(a, c, "a reused slot gets a new handle");
    }

    #[test]
    fn replacing_a_mesh_bumps_its_version_and_removing_it_drops_its_objects() {
        let mut scene = Scene::new(SphericalCamera::new(0.0, 0.0, 5.0));
        let m = scene.add_mesh(tiny());
        let o = scene.add(m, Mat4::IDENTITY, Material::emissive(Vec3::X));
        assert!(scene.replace_mesh(m, mesh::uv_sphere(2.0, 6, 4).unwrap()));
        assert_eq!(scene.mesh(m).unwrap().version, 1);
        scene.remove_mesh(m);
        assert!(scene.object(o).is_none());
        assert!(!scene.replace_mesh(m, tiny()));
    }

    #[test]
    fn a_reduced_mesh_is_drawn_at_reduced_detail_until_the_mesh_is_replaced() {
        let mut scene = Scene::new(SphericalCamera::new(0.0, 0.0, 5.0));
        let coarse = mesh::uv_sphere(1.0, 6, 4).unwrap();
        let m = scene.add_mesh_with_reduced(mesh::uv_sphere(1.0, 24, 12).unwrap(), coarse.clone());
        let plain = scene.add_mesh(tiny());
        let entry = scene.mesh(m).unwrap();
        assert_eq!(
            entry.at(Detail::Reduced).vertices.len(),
            coarse.vertices.len()
        );
        assert!(entry.at(Detail::Full).vertices.len() > coarse.vertices.len());
        let tiny_len = tiny().vertices.len();
        assert_eq!(
            scene
                .mesh(plain)
                .unwrap()
                .at(Detail::Reduced)
                .vertices
                .len(),
            tiny_len
        );
        scene.replace_mesh(m, tiny());
        assert_eq!(
            scene.mesh(m).unwrap().at(Detail::Reduced).vertices.len(),
            tiny_len
        );
    }

    #[test]
    fn hidden_objects_are_not_drawn() {
        let mut scene = Scene::new(SphericalCamera::new(0.0, 0.0, 5.0));
        let m = scene.add_mesh(tiny());
        let o = scene.add(m, Mat4::IDENTITY, Material::emissive(Vec3::X));
        scene.object_mut(o).unwrap().visible = false;
        assert_eq!(scene.visible_objects().count(), 0);
        assert_eq!(scene.objects().count(), 1);
    }
}
