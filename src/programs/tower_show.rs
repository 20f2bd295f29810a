//! ex2, ex3 and ex4: the towers of ex1 with the glow that climbs them (ex2), laser
//! beams between the spheres while they glow (ex3), and beams at every level while it
//! glows (ex4).

use std::marker::PhantomData;

use glam::{Mat4, Vec3};

use crate::logic::beam::beam_transform;
use crate::logic::glow::{GlowSchedule, LEVELS};
use crate::logic::material::Material;
use crate::logic::random::SplitMix64;
use crate::logic::scene::{ObjectId, Scene};
use crate::programs::towers::{self, TOWER_CENTRES};
use crate::render::{Frame, GpuSetup, RasterPass};
use crate::shell::{Program, Stage};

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

/// ex2 to ex4's own flag.
#[derive(clap::Args, Clone, Debug, PartialEq)]
pub struct GlowFlags {
    /// Seconds each level's glow takes to fade in and out
    #[arg(long, value_name = "S", default_value_t = 1.0, value_parser = parse_level_seconds)]
    pub level_seconds: f64,
}

fn parse_level_seconds(text: &str) -> Result<f64, String> {
    match text.trim().parse::<f64>() {
        Ok(s) if s.is_finite() && (0.001..=3600.0).contains(&s) => Ok(s),
        _ => Err("expected seconds from 0.001 to 3600".into()),
    }
}

/// The towers with the climbing glow and, for ex3 and ex4, the beams.
pub struct TowerShow {
    beams: Beams,
    pub schedule: GlowSchedule,
    seed: u64,
    pub scene: Scene,
    /// Each glowing object, its level and its own material.
    levels: Vec<(ObjectId, u32, Material)>,
    /// One object per beam a frame can have, hidden when unused; all draw the one
    /// unit cylinder mesh, placed by their transform.
    beam_objects: Vec<ObjectId>,
}

impl TowerShow {
    pub fn new(beams: Beams, schedule: GlowSchedule, seed: u64) -> anyhow::Result<Self> {
        let towers = towers::towers()?;
        let mut scene = towers.scene;
        let levels = towers
            .levels
            .iter()
            .filter_map(|&(id, level)| Some((id, level, scene.object(id)?.material)))
            .collect();
        let beam_count = match beams {
            Beams::None => 0,
            Beams::Spheres => 1,
            Beams::EveryLevel => BEAMS_PER_LEVEL,
        };
        let mut beam_objects = Vec::new();
        if beam_count > 0 {
            let cylinder = mesh::PartialCylinder::full(1.0, 1.0, 16, 1, mesh::Axis::Y).build()?;
            let mesh = scene.add_mesh(cylinder);
            for _ in 0..beam_count {
                let id = scene.add(mesh, Mat4::IDENTITY, Material::emissive(BEAM_RED));
                if let Some(object) = scene.object_mut(id) {
                    object.visible = false;
                }
                beam_objects.push(id);
            }
        }
        Ok(Self {
            beams,
            schedule,
            seed,
            scene,
            levels,
            beam_objects,
        })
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

impl TowerShow {
    /// Moves the glow and the beams to time `time`.
    pub fn show(&mut self, time: f64) {
        for &(id, level, material) in &self.levels {
            if let Some(object) = self.scene.object_mut(id) {
                object.material = glowing(material, self.schedule.intensity(level, time));
            }
        }
        let mut beams = self
            .beams_at(time)
            .into_iter()
            .filter_map(|(a, b)| beam_transform(a, b, BEAM_RADIUS));
        for &id in &self.beam_objects {
            let transform = beams.next();
            if let Some(object) = self.scene.object_mut(id) {
                object.visible = transform.is_some();
                object.transform = transform.unwrap_or(Mat4::IDENTITY);
            }
        }
    }
}

/// What sets ex2, ex3 and ex4 apart: name, summary and beams.
pub trait ShowKind {
    const NAME: &'static str;
    const ABOUT: &'static str;
    const BEAMS: Beams;
}

/// A tower show as a program; `Ex2`, `Ex3` and `Ex4` name its three kinds.
pub struct TowerProgram<K> {
    pub show: TowerShow,
    kind: PhantomData<K>,
}

impl<K: ShowKind> Program for TowerProgram<K> {
    type Flags = GlowFlags;
    type Gpu = RasterPass;
    const NAME: &'static str = K::NAME;
    const ABOUT: &'static str = K::ABOUT;

    fn new(flags: GlowFlags, seed: u64) -> anyhow::Result<Self> {
        let schedule = GlowSchedule {
            level_seconds: flags.level_seconds,
        };
        Ok(Self {
            show: TowerShow::new(K::BEAMS, schedule, seed)?,
            kind: PhantomData,
        })
    }

    fn stage(&self) -> Stage {
        Stage::of(&self.show.scene)
    }

    fn build(&self, setup: &GpuSetup<'_>) -> anyhow::Result<RasterPass> {
        Ok(RasterPass::new(setup, &self.show.scene)?)
    }

    fn update(&mut self, time: f64) {
        self.show.show(time);
    }

    fn record(&mut self, pass: &mut RasterPass, frame: &mut Frame<'_>) -> anyhow::Result<()> {
        Ok(pass.record(frame, &self.show.scene)?)
    }
}

pub struct Glow;
pub struct SphereBeams;
pub struct LevelBeams;

impl ShowKind for Glow {
    const NAME: &'static str = "ex2";
    const ABOUT: &'static str =
        "The towers of ex1 with a red glow that climbs them, level by level";
    const BEAMS: Beams = Beams::None;
}

impl ShowKind for SphereBeams {
    const NAME: &'static str = "ex3";
    const ABOUT: &'static str =
        "The climbing glow, and a laser beam between two spheres while they glow";
    const BEAMS: Beams = Beams::Spheres;
}

impl ShowKind for LevelBeams {
    const NAME: &'static str = "ex4";
    const ABOUT: &'static str =
        "The climbing glow, and two laser beams at every level while it glows";
    const BEAMS: Beams = Beams::EveryLevel;
}

pub type Ex2 = TowerProgram<Glow>;
pub type Ex3 = TowerProgram<SphereBeams>;
pub type Ex4 = TowerProgram<LevelBeams>;

#[cfg(test)]
mod tests {
    use super::*;

    fn show(beams: Beams, seed: u64) -> TowerShow {
        TowerShow::new(beams, GlowSchedule::default(), seed).unwrap()
    }

    #[test]
    fn ex3_beams_only_while_the_spheres_glow() {
        let show = show(Beams::Spheres, 1);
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
        let show = show(Beams::EveryLevel, 3);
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
        let mut show = show(Beams::None, 0);
        show.show(2.5);
        let level_of = |id| show.levels.iter().find(|(o, _, _)| *o == id).map(|l| l.1);
        for (id, object) in show.scene.objects() {
            let glowing = object.material.emission.x > 0.5;
            assert_eq!(glowing, level_of(id) == Some(2), "{id:?}");
        }
        show.show(3.0);
        assert!(
            show.scene
                .objects()
                .all(|(_, o)| o.material.emission.x < 1e-6),
            "level boundary: nothing glows"
        );
    }

    #[test]
    fn beam_objects_show_only_while_there_are_beams() {
        let mut show = show(Beams::Spheres, 1);
        let visible = |s: &TowerShow| s.scene.visible_objects().count();
        show.show(3.5);
        let without = visible(&show);
        show.show(7.5);
        assert_eq!(
            visible(&show),
            without + 1,
            "one beam while the spheres glow"
        );
        let beam = show.scene.object(show.beam_objects[0]).unwrap();
        assert!(beam.transform.w_axis.y > 1.0, "placed at the spheres");
    }
}
