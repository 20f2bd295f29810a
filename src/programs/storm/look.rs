//! The render mode's look (`render_mode` draws it): the clouds as a medium
//! (`clouds::volume`), baked after an edit and marched on the GPU
//! (`render::volume_pass`). Its flags and its panel take the look: day or night, the
//! sun's direction, the density scale, the medium's scattering, absorption and phase,
//! the steps, the bolts' brightness, the exposure and the bake's voxels; a change of
//! the medium re-bakes it.

use clouds::volume::{MAX_STEPS, VolumeParams};
use glam::Vec3;

use super::panel;
use super::world::World;

/// The most voxels a bake may have (256 MiB of density and depth).
pub const MAX_VOXELS: u64 = 1 << 25;

/// The most voxels along the bake's longest side `--volume-voxels` takes (the device's
/// 3-D images and `MAX_VOXELS` may allow fewer).
pub const MAX_VOLUME_SIDE: u32 = 16384;

/// The day's sky behind the clouds, and the night's.
pub const DAY_SKY: Vec3 = Vec3::new(0.32, 0.48, 0.72);
const NIGHT_SKY: Vec3 = Vec3::new(0.01, 0.012, 0.025);

/// How the render mode draws the clouds.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct RenderLook {
    pub volume: VolumeParams,
    /// The light is tone mapped as 1 - exp(-exposure x light).
    pub exposure: f32,
    /// How brightly the bolts light the medium: power per unit length, times their
    /// glow colour.
    pub bolt_power: f32,
    /// The sky behind the clouds (the frame's clear colour in the render mode).
    pub background: Vec3,
    /// Voxels along the baked box's longest side.
    pub voxels: u32,
}

impl Default for RenderLook {
    fn default() -> Self {
        Self {
            volume: VolumeParams {
                steps: 64,
                shadow_steps: 8,
                ground: Some(super::strike::GROUND_Y),
                ..VolumeParams::default()
            },
            exposure: 1.0,
            bolt_power: 6.0,
            background: DAY_SKY,
            voxels: super::world::BAKE_VOXELS,
        }
    }
}

/// The render mode's look on the command line. Its numbers take a leading minus as
/// part of the value, so that a negative one is refused by its range, not read as a
/// flag.
#[derive(clap::Args, Clone, Debug, PartialEq)]
pub struct RenderFlags {
    /// Render mode at night: no sun, a dark sky; the strikes light the clouds
    #[arg(long)]
    pub night: bool,
    /// Render mode: the sun's azimuth and elevation in degrees
    #[arg(long, value_name = "AZ,EL", value_parser = sun, allow_hyphen_values = true)]
    pub sun: Option<(f32, f32)>,
    /// Render mode: the clouds' density times F (0 to 100) [default: 1]
    #[arg(long, value_name = "F", value_parser = at_most(100.0), allow_hyphen_values = true)]
    pub density_scale: Option<f32>,
    /// Render mode: scattering per unit length at density 1 (0 to 50) [default: 2.5]
    #[arg(long, value_name = "F", value_parser = at_most(50.0), allow_hyphen_values = true)]
    pub scattering: Option<f32>,
    /// Render mode: absorption per unit length at density 1 (0 to 50) [default: 0.05]
    #[arg(long, value_name = "F", value_parser = at_most(50.0), allow_hyphen_values = true)]
    pub absorption: Option<f32>,
    /// Render mode: the forward Henyey-Greenstein lobe's g (0 to 0.95) [default: 0.6]
    #[arg(long, value_name = "G", value_parser = at_most(0.95), allow_hyphen_values = true)]
    pub phase_g: Option<f32>,
    /// Render mode: steps along a view ray (1 to 1024) [default: 64]
    #[arg(long, value_name = "N", value_parser = clap::value_parser!(u32).range(1..=i64::from(MAX_STEPS)))]
    pub steps: Option<u32>,
    /// Render mode: the bolts' light, power per unit length (0 to 1000) [default: 6]
    #[arg(long, value_name = "F", value_parser = at_most(1000.0), allow_hyphen_values = true)]
    pub bolt_intensity: Option<f32>,
    /// Render mode: the exposure the light is tone mapped by (0.01 to 100) [default: 1]
    #[arg(long, value_name = "F", value_parser = exposure, allow_hyphen_values = true)]
    pub exposure: Option<f32>,
    /// Render mode: voxels along the baked volume's longest side (2 to 16384; the
    /// device's 3-D images and 33,554,432 voxels in all bound it) [default: 96]
    #[arg(long, value_name = "N", value_parser = clap::value_parser!(u32).range(2..=i64::from(MAX_VOLUME_SIDE)))]
    pub volume_voxels: Option<u32>,
}

/// A finite number from 0 to `max`.
fn at_most(max: f32) -> impl Fn(&str) -> Result<f32, String> + Clone + Send + Sync + 'static {
    move |text| match text.trim().parse::<f32>() {
        Ok(v) if (0.0..=max).contains(&v) => Ok(v),
        _ => Err(format!("expected a number from 0 to {max}")),
    }
}

fn exposure(text: &str) -> Result<f32, String> {
    match text.trim().parse::<f32>() {
        Ok(v) if (0.01..=100.0).contains(&v) => Ok(v),
        _ => Err("expected a number from 0.01 to 100".into()),
    }
}

/// `AZ,EL`: an azimuth from -180 to 180 and an elevation from -89 to 89 degrees.
fn sun(text: &str) -> Result<(f32, f32), String> {
    let parts: Vec<Option<f32>> = text.split(',').map(|p| p.trim().parse().ok()).collect();
    match parts[..] {
        [Some(a), Some(e)] if (-180.0..=180.0).contains(&a) && (-89.0..=89.0).contains(&e) => {
            Ok((a, e))
        }
        _ => Err(
            "expected AZ,EL: an azimuth from -180 to 180 and an elevation from -89 to 89 \
                  degrees"
                .into(),
        ),
    }
}

impl RenderFlags {
    /// The look the flags ask for, over the default.
    pub fn look(&self) -> RenderLook {
        let mut look = RenderLook::default();
        let v = &mut look.volume;
        if self.night {
            v.sun = Vec3::ZERO;
            v.sky = Vec3::new(0.02, 0.025, 0.05);
            look.background = NIGHT_SKY;
        }
        if let Some((azimuth, elevation)) = self.sun {
            v.sun_direction = direction(azimuth, elevation);
        }
        let set = |slot: &mut f32, value: Option<f32>| {
            if let Some(value) = value {
                *slot = value;
            }
        };
        set(&mut v.density_scale, self.density_scale);
        set(&mut v.scattering, self.scattering);
        set(&mut v.absorption, self.absorption);
        set(&mut v.g_forward, self.phase_g);
        v.steps = self.steps.unwrap_or(v.steps);
        set(&mut look.bolt_power, self.bolt_intensity);
        set(&mut look.exposure, self.exposure);
        look.voxels = self.volume_voxels.unwrap_or(look.voxels);
        look
    }
}

/// The sun's direction as azimuth and elevation, degrees.
fn angles(direction: Vec3) -> (f32, f32) {
    (
        direction.x.atan2(direction.z).to_degrees(),
        direction.y.clamp(-1.0, 1.0).asin().to_degrees(),
    )
}

fn direction(azimuth: f32, elevation: f32) -> Vec3 {
    let (a, e) = (azimuth.to_radians(), elevation.to_radians());
    Vec3::new(e.cos() * a.sin(), e.sin(), e.cos() * a.cos())
}

/// An error, saying what to lower, if a bake of `voxels` along its longest side
/// would not fit a device whose 3-D images are at most `most` texels a side.
pub fn fits_device(voxels: u32, most: u32) -> anyhow::Result<()> {
    if voxels > most {
        anyhow::bail!(
            "a volume of {voxels} voxels a side is larger than this device's 3-D images (at \
             most {most} a side): lower --volume-voxels"
        );
    }
    Ok(())
}

/// The panel: the look's numbers; the new look when one changed.
pub fn ui(world: &World, ui: &mut egui::Ui) -> Option<RenderLook> {
    let mut look = world.look;
    ui.strong("render mode: volumetric clouds");
    let (mut azimuth, mut elevation) = angles(look.volume.sun_direction);
    let mut edited = false;
    egui::CollapsingHeader::new("numbers")
        .default_open(false)
        .show(ui, |ui| {
            egui::Grid::new("render numbers").show(ui, |ui| {
                edited = numbers(ui, &mut look, &mut azimuth, &mut elevation);
            });
        });
    ui.small(
        "the medium is baked after each edit (its density on the GPU, its light on the CPU) \
         and marched on the GPU · U undo · M mode · F5 save · F6 VDB · F9 load",
    );
    if !edited {
        return None;
    }
    look.volume.sun_direction = direction(azimuth, elevation);
    Some(look)
}

/// The panel's grid of numbers, two to a row: whether one changed.
fn numbers(
    ui: &mut egui::Ui,
    look: &mut RenderLook,
    azimuth: &mut f32,
    elevation: &mut f32,
) -> bool {
    let v = &mut look.volume;
    let rows = vec![
        vec![
            (
                "sun azimuth",
                egui::DragValue::new(azimuth).range(-180.0..=180.0),
            ),
            (
                "sun elevation",
                egui::DragValue::new(elevation).range(-89.0..=89.0),
            ),
        ],
        vec![
            (
                "scattering",
                egui::DragValue::new(&mut v.scattering)
                    .range(0.0..=50.0)
                    .speed(0.05),
            ),
            (
                "density scale",
                egui::DragValue::new(&mut v.density_scale)
                    .range(0.0..=100.0)
                    .speed(0.02),
            ),
        ],
        vec![(
            "absorption",
            egui::DragValue::new(&mut v.absorption)
                .range(0.0..=50.0)
                .speed(0.01),
        )],
        vec![
            (
                "phase g forward",
                egui::DragValue::new(&mut v.g_forward)
                    .range(0.0..=0.95)
                    .speed(0.01),
            ),
            (
                "phase g back",
                egui::DragValue::new(&mut v.g_back)
                    .range(-0.95..=0.0)
                    .speed(0.01),
            ),
        ],
        vec![
            (
                "steps",
                egui::DragValue::new(&mut v.steps).range(1..=MAX_STEPS),
            ),
            (
                "bolt brightness",
                egui::DragValue::new(&mut look.bolt_power)
                    .range(0.0..=100.0)
                    .speed(0.1),
            ),
        ],
        vec![(
            "exposure",
            egui::DragValue::new(&mut look.exposure)
                .range(0.01..=20.0)
                .speed(0.02),
        )],
    ];
    panel::rows(ui, rows)
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::logic::camera::SphericalCamera;
    use crate::logic::scene::Scene;
    use crate::programs::storm::bake::CpuDensities;
    use crate::programs::storm::world::Rebaked;
    use crate::programs::storm::{Editor, Mode, default_cloud};

    #[test]
    fn only_what_a_change_of_look_reaches_is_baked_again() {
        let editor = Editor::new(&[default_cloud(0)], 0).unwrap();
        let scene = Scene::new(SphericalCamera::new(0.3, 0.25, 10.0));
        let mut world = World::new(
            scene,
            editor,
            Vec::new(),
            "unused.json".into(),
            Mode::Render,
        );
        assert!(
            world.bake_if_stale(&mut CpuDensities).unwrap().medium,
            "the first bake"
        );
        assert_eq!(
            world.bake_if_stale(&mut CpuDensities).unwrap(),
            Rebaked::default(),
            "nothing changed"
        );
        let first = world.baked().unwrap().sun_depth.clone();
        world.set_look(RenderLook {
            exposure: 3.0,
            ..world.look
        });
        assert_eq!(
            world.bake_if_stale(&mut CpuDensities).unwrap(),
            Rebaked::default(),
            "the exposure is the march's only"
        );
        let mut look = world.look;
        look.volume.g_forward = 0.3;
        world.set_look(look);
        assert_eq!(
            world.bake_if_stale(&mut CpuDensities).unwrap(),
            Rebaked::default(),
            "a new phase"
        );
        look.volume.scattering = 4.0;
        world.set_look(look);
        assert_eq!(
            world.bake_if_stale(&mut CpuDensities).unwrap(),
            Rebaked {
                medium: false,
                lighting: true
            },
            "a new extinction: the light through the cloud"
        );
        look.volume.sun_direction = direction(90.0, 30.0);
        world.set_look(look);
        assert!(
            world.bake_if_stale(&mut CpuDensities).unwrap().medium,
            "a new sun"
        );
        assert_ne!(world.baked().unwrap().sun_depth, first);
    }

    #[test]
    fn a_volume_past_the_device_is_refused_with_what_to_lower() {
        assert!(fits_device(96, 256).is_ok());
        let e = fits_device(300, 256).unwrap_err().to_string();
        assert!(
            e.contains("at most 256") && e.contains("--volume-voxels"),
            "{e}"
        );
    }

    #[test]
    fn the_flags_make_the_look() {
        use clap::Parser;
        #[derive(clap::Parser)]
        struct Flags {
            #[command(flatten)]
            look: RenderFlags,
        }
        let parse = |args: &[&str]| {
            Flags::try_parse_from(std::iter::once("storm").chain(args.iter().copied()))
                .map(|f| f.look.look())
        };
        let night = parse(&["--night", "--steps", "32", "--exposure", "2"]).unwrap();
        assert_eq!(night.volume.sun, Vec3::ZERO);
        assert_eq!((night.volume.steps, night.exposure), (32, 2.0));
        for bad in [
            &["--steps", "1025"][..],
            &["--exposure", "NaN"],
            &["--density-scale", "inf"],
            &["--sun", "10"],
            &["--phase-g", "1"],
        ] {
            assert!(parse(bad).is_err(), "{bad:?}");
        }
    }

    #[test]
    fn the_sun_round_trips_through_its_angles() {
        for d in [
            Vec3::new(0.4, 0.8, 0.3).normalize(),
            Vec3::new(-0.7, 0.1, -0.7).normalize(),
        ] {
            let (a, e) = angles(d);
            assert!(direction(a, e).abs_diff_eq(d, 1e-5), "{d}");
        }
    }
}
