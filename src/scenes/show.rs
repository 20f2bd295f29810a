//! ex2, ex3 and ex4: the towers of ex1 with the glow that climbs them (ex2), laser
//! beams between the spheres while they glow (ex3), and beams at every level while it
//! glows (ex4).

use glam::Vec3;

use crate::beam::beam_transform;
use crate::exercise::Exercise;
use crate::glow::{GlowSchedule, LEVELS};
use crate::material::Material;
use crate::random::SplitMix64;
use crate::scene::{MeshId, Object, Scene};
use crate::scenes::towers::{self, TOWER_CENTRES};

/// The red added to a glowing object's emission at full intensity.
pub const GLOW_RED: Vec3 = Vec3::new(0.9, 0.0, 0.0);
/// Beams are unlit bright red.
pub const BEAM_RED: Vec3 = Vec3::new(1.0, 0.06, 0.04);
pub const BEAM_RADIUS: f32 = 0.045;
/// ex4's beams per frame (two distinct pairs of towers).
pub const BEAMS_PER_LEVEL: usize = 2;

/// `material` glowing at `intensity` (0 to 1): red emission added and its own
/// reflectance faded, so a glowing object reads clearly red.
pub fn glowing(material: Material, intensity: f32) -> Material {
    let keep = 1.0 - 0.8 * intensity;
    Material {
        ambient: material.ambient * keep,
        diffuse: material.diffuse * keep,
        specular: material.specular * keep,
        emission: material.emission + GLOW_RED * intensity,
        ..material
    }
}

#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Beams {
    None,
    /// ex3: one beam between two distinct spheres, while the spheres glow.
    Spheres,
    /// ex4: `BEAMS_PER_LEVEL` beams at the glowing level's height.
    EveryLevel,
}

pub struct TowerShow {
    name: &'static str,
    beams: Beams,
    pub schedule: GlowSchedule,
    seed: u64,
    beam_mesh: Option<MeshId>,
    /// The scene's own objects, before glow and beams.
    base: Vec<Object>,
}

impl TowerShow {
    pub fn new(name: &'static str, beams: Beams) -> Self {
        Self {
            name,
            beams,
            schedule: GlowSchedule::default(),
            seed: 0,
            beam_mesh: None,
            base: Vec::new(),
        }
    }

    pub fn ex2() -> Self {
        Self::new("ex2", Beams::None)
    }

    pub fn ex3() -> Self {
        Self::new("ex3", Beams::Spheres)
    }

    pub fn ex4() -> Self {
        Self::new("ex4", Beams::EveryLevel)
    }

    /// The segments the beams take at time `t`.
    pub fn beams_at(&self, t: f64) -> Vec<(Vec3, Vec3)> {
        let level = self.schedule.level_at(t);
        let mut rng = SplitMix64::at_time(self.seed, t);
        let at_height = |tower: usize, height: f32| TOWER_CENTRES[tower] + Vec3::Y * height;
        match self.beams {
            Beams::None => Vec::new(),
            Beams::Spheres if level == LEVELS - 1 => {
                let (a, b) = rng.distinct_pair(TOWER_CENTRES.len());
                let h = towers::sphere_height();
                vec![(at_height(a, h), at_height(b, h))]
            }
            Beams::Spheres => Vec::new(),
            Beams::EveryLevel => {
                let h = towers::level_height(level);
                let mut pairs: Vec<(usize, usize)> = Vec::new();
                while pairs.len() < BEAMS_PER_LEVEL {
                    let (a, b) = rng.distinct_pair(TOWER_CENTRES.len());
                    if !pairs
                        .iter()
                        .any(|&(c, d)| (c, d) == (a, b) || (c, d) == (b, a))
                    {
                        pairs.push((a, b));
                    }
                }
                pairs
                    .into_iter()
                    .map(|(a, b)| (at_height(a, h), at_height(b, h)))
                    .collect()
            }
        }
    }
}

impl Exercise for TowerShow {
    fn name(&self) -> &'static str {
        self.name
    }

    fn scene(&mut self, seed: u64) -> anyhow::Result<Scene> {
        let mut scene = towers::scene()?;
        self.seed = seed;
        self.base = scene.objects.clone();
        if self.beams != Beams::None {
            // One unit cylinder, uploaded once; each beam is a model matrix.
            let cylinder = mesh::PartialCylinder::full(1.0, 1.0, 16, 1, mesh::Axis::Y).build()?;
            self.beam_mesh = Some(scene.add_mesh(cylinder));
        }
        Ok(scene)
    }

    fn update(&mut self, scene: &mut Scene, time: f64) {
        scene.objects.clone_from(&self.base);
        for (index, object) in scene.objects.iter_mut().enumerate() {
            if let Some(level) = towers::level_of(index) {
                object.material = glowing(object.material, self.schedule.intensity(level, time));
            }
        }
        if let Some(mesh) = self.beam_mesh {
            for (a, b) in self.beams_at(time) {
                if let Some(transform) = beam_transform(a, b, BEAM_RADIUS) {
                    scene.objects.push(Object {
                        mesh,
                        transform,
                        material: Material::emissive(BEAM_RED),
                    });
                }
            }
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn ex3_beams_only_while_the_spheres_glow() {
        let mut show = TowerShow::ex3();
        show.scene(1).unwrap();
        assert!(show.beams_at(3.5).is_empty());
        let beams = show.beams_at(7.5);
        assert_eq!(beams.len(), 1);
        let (a, b) = beams[0];
        assert_ne!(a, b);
        assert!((a.y - towers::sphere_height()).abs() < 1e-6);
        assert!(show.beams_at(15.5).len() == 1, "the cycle repeats");
    }

    #[test]
    fn ex4_beams_at_every_level_at_its_height() {
        let mut show = TowerShow::ex4();
        show.scene(3).unwrap();
        for level in 0..LEVELS {
            let beams = show.beams_at(f64::from(level) + 0.5);
            assert_eq!(beams.len(), BEAMS_PER_LEVEL);
            for (a, b) in &beams {
                assert!((a.y - towers::level_height(level)).abs() < 1e-6 && a.y == b.y);
            }
            assert_ne!(beams[0], beams[1]);
        }
    }

    #[test]
    fn glow_goes_to_the_right_objects() {
        let mut show = TowerShow::ex2();
        let mut scene = show.scene(0).unwrap();
        show.update(&mut scene, 2.5);
        for (index, object) in scene.objects.iter().enumerate() {
            let glowing = object.material.emission.x > 0.5;
            assert_eq!(
                glowing,
                towers::level_of(index) == Some(2),
                "object {index}"
            );
        }
        show.update(&mut scene, 3.0);
        assert!(
            scene.objects.iter().all(|o| o.material.emission.x < 1e-6),
            "level boundary: nothing glows"
        );
    }
}
