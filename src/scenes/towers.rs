//! ex1: a dull green plane on xz with four towers of seven shrinking dull blue tori,
//! each crowned by a dull dark grey sphere.

use glam::{Mat4, Vec3};

use crate::camera::SphericalCamera;
use crate::exercise::Exercise;
use crate::material::palette;
use crate::scene::Scene;

pub const TOWER_CENTRES: [Vec3; 4] = [
    Vec3::new(-2.5, 0.0, -2.5),
    Vec3::new(2.5, 0.0, -2.5),
    Vec3::new(-2.5, 0.0, 2.5),
    Vec3::new(2.5, 0.0, 2.5),
];
pub const RINGS: usize = 7;
pub const PLANE_SIZE: f32 = 14.0;
const MAJOR: f32 = 0.8;
const MINOR: f32 = 0.26;
const SHRINK: f32 = 0.86;
pub const SPHERE_RADIUS: f32 = 0.42;

/// One ring of a tower: its height (centre of the tube) and scale of the unit torus.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Ring {
    pub height: f32,
    pub scale: f32,
}

impl Ring {
    pub fn major(&self) -> f32 {
        MAJOR * self.scale
    }

    pub fn minor(&self) -> f32 {
        MINOR * self.scale
    }
}

/// The seven rings from the bottom up, each resting on the one below.
pub fn rings() -> [Ring; RINGS] {
    let mut rings = [Ring {
        height: 0.0,
        scale: 1.0,
    }; RINGS];
    let mut top = 0.0;
    for (i, ring) in rings.iter_mut().enumerate() {
        let scale = SHRINK.powi(i as i32);
        let minor = MINOR * scale;
        // Stacked tori overlap a little so the tower reads as one piece.
        let height = top + 0.8 * minor;
        *ring = Ring { height, scale };
        top = height + minor;
    }
    rings
}

/// Height of the centre of the sphere on a tower.
pub fn sphere_height() -> f32 {
    let top = rings()[RINGS - 1];
    top.height + top.minor() + 0.6 * SPHERE_RADIUS
}

/// The default view: the spherical camera above and in front of the towers.
pub fn default_camera() -> SphericalCamera {
    SphericalCamera::new(0.35, 0.42, 13.0)
}

/// Objects per tower: seven rings and the sphere.
pub const OBJECTS_PER_TOWER: usize = RINGS + 1;

/// The glow level of object `index` of `scene()`: objects are the plane, then for
/// each tower its rings from the bottom (levels 0 to 6) and its sphere (level 7).
pub fn level_of(index: usize) -> Option<u32> {
    let tower_object = index.checked_sub(1)?;
    (tower_object < TOWER_CENTRES.len() * OBJECTS_PER_TOWER)
        .then_some((tower_object % OBJECTS_PER_TOWER) as u32)
}

/// The height of the middle of glow level `level` (a ring's centre, or the spheres').
pub fn level_height(level: u32) -> f32 {
    match rings().get(level as usize) {
        Some(ring) => ring.height,
        None => sphere_height(),
    }
}

/// The towers scene: plane, 4 x 7 tori and 4 spheres, in the order `level_of` reads.
pub fn scene() -> anyhow::Result<Scene> {
    let mut scene = Scene::new(default_camera());
    let plane = scene.add_mesh(mesh::plane(PLANE_SIZE, 28)?);
    let torus = scene.add_mesh(mesh::torus(MAJOR, MINOR, 48, 20)?);
    let sphere = scene.add_mesh(mesh::uv_sphere(SPHERE_RADIUS, 40, 20)?);
    scene.add(plane, Mat4::IDENTITY, palette::DULL_GREEN);
    for centre in TOWER_CENTRES {
        for ring in rings() {
            let transform = Mat4::from_translation(centre + Vec3::Y * ring.height)
                * Mat4::from_scale(Vec3::splat(ring.scale));
            scene.add(torus, transform, palette::DULL_BLUE);
        }
        scene.add(
            sphere,
            Mat4::from_translation(centre + Vec3::Y * sphere_height()),
            palette::DULL_DARK_GREY,
        );
    }
    Ok(scene)
}

/// ex1 as a program.
pub struct Towers;

impl Exercise for Towers {
    fn name(&self) -> &'static str {
        "ex1"
    }

    fn scene(&mut self, _seed: u64) -> anyhow::Result<Scene> {
        scene()
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn rings_shrink_and_rise() {
        let rings = rings();
        assert!((rings[0].height - 0.8 * MINOR).abs() < 1e-6);
        for pair in rings.windows(2) {
            assert!(pair[1].height > pair[0].height);
            assert!(pair[1].scale < pair[0].scale);
        }
        assert!(sphere_height() > rings[RINGS - 1].height);
    }

    #[test]
    fn scene_has_every_object() {
        let s = scene().unwrap();
        assert_eq!(s.meshes.len(), 3);
        assert_eq!(s.objects.len(), 1 + 4 * (RINGS + 1));
    }

    #[test]
    fn levels_match_the_objects() {
        let s = scene().unwrap();
        assert_eq!(level_of(0), None, "the plane never glows");
        for (index, object) in s.objects.iter().enumerate().skip(1) {
            let level = level_of(index).unwrap();
            let height = object.transform.w_axis.y;
            assert!(
                (height - level_height(level)).abs() < 1e-5,
                "object {index}"
            );
        }
        assert_eq!(level_of(s.objects.len()), None);
    }
}
