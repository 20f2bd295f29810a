//! ex1: a dull green plane on xz with four towers of seven shrinking dull blue tori,
//! each crowned by a dull dark grey sphere, lit by three point lights (Blinn-Phong).
//! The towers scene is shared with ex2 to ex4 (`tower_show`).

use glam::{Mat4, Vec3};

use crate::logic::camera::SphericalCamera;
use crate::logic::material::palette;
use crate::logic::scene::{ObjectId, Scene};
use crate::render::{Frame, GpuSetup, RasterPass};
use crate::shell::{NoFlags, Program, Stage};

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

/// The height of the middle of glow level `level` (a ring's centre, or the spheres').
pub fn level_height(level: u32) -> f32 {
    match rings().get(level as usize) {
        Some(ring) => ring.height,
        None => sphere_height(),
    }
}

/// The towers scene and the glow level of each tower object: level 0 is the bottom
/// ring of every tower, ..., level 6 the top ring, level 7 the spheres.
pub struct Towers {
    pub scene: Scene,
    pub levels: Vec<(ObjectId, u32)>,
}

/// The plane, 4 x 7 tori and 4 spheres. At reduced detail (lit per vertex) the tori
/// have about a third of their triangles (a tower's silhouette is a little less
/// round); the spheres keep theirs, which their highlights need when lit per vertex.
pub fn towers() -> anyhow::Result<Towers> {
    let mut scene = Scene::new(default_camera());
    let plane = scene.add_mesh(mesh::plane(PLANE_SIZE, 28)?);
    let torus = scene.add_mesh_with_reduced(
        mesh::torus(MAJOR, MINOR, 48, 20)?,
        mesh::torus(MAJOR, MINOR, 24, 12)?,
    );
    let sphere = scene.add_mesh(mesh::uv_sphere(SPHERE_RADIUS, 40, 20)?);
    scene.add(plane, Mat4::IDENTITY, palette::DULL_GREEN);
    let mut levels = Vec::new();
    for centre in TOWER_CENTRES {
        for (level, ring) in rings().into_iter().enumerate() {
            let transform = Mat4::from_translation(centre + Vec3::Y * ring.height)
                * Mat4::from_scale(Vec3::splat(ring.scale));
            levels.push((
                scene.add(torus, transform, palette::DULL_BLUE),
                level as u32,
            ));
        }
        let top = Mat4::from_translation(centre + Vec3::Y * sphere_height());
        levels.push((
            scene.add(sphere, top, palette::DULL_DARK_GREY),
            RINGS as u32,
        ));
    }
    Ok(Towers { scene, levels })
}

/// ex1 as a program: the towers, drawn by the raster pass.
pub struct Ex1 {
    scene: Scene,
}

impl Program for Ex1 {
    type Flags = NoFlags;
    type Gpu = RasterPass;
    const NAME: &'static str = "ex1";
    const ABOUT: &'static str =
        "Four towers of stacked tori on a green plane, lit by three point lights";

    fn new(_flags: NoFlags, _seed: u64) -> anyhow::Result<Self> {
        Ok(Self {
            scene: towers()?.scene,
        })
    }

    fn stage(&self) -> Stage {
        Stage::of(&self.scene)
    }

    fn build(&self, setup: &GpuSetup<'_>) -> anyhow::Result<RasterPass> {
        Ok(RasterPass::new(setup, &self.scene)?)
    }

    fn record(&mut self, pass: &mut RasterPass, frame: &mut Frame<'_>) -> anyhow::Result<()> {
        Ok(pass.record(frame, &self.scene)?)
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
        let t = towers().unwrap();
        assert_eq!(t.scene.meshes().count(), 3);
        assert_eq!(t.scene.objects().count(), 1 + 4 * (RINGS + 1));
    }

    #[test]
    fn levels_match_the_objects() {
        let t = towers().unwrap();
        assert_eq!(t.levels.len(), 4 * (RINGS + 1), "the plane never glows");
        for (id, level) in &t.levels {
            let height = t.scene.object(*id).unwrap().transform.w_axis.y;
            assert!(
                (height - level_height(*level)).abs() < 1e-5,
                "level {level}"
            );
        }
        for level in 0..=RINGS as u32 {
            let count = t.levels.iter().filter(|(_, l)| *l == level).count();
            assert_eq!(count, TOWER_CENTRES.len(), "level {level}: one per tower");
        }
    }
}
