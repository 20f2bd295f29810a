//! storm's render mode: the clouds as a medium (`clouds::volume`), baked after an edit
//! and marched on the GPU (`render::volume_pass`). Its panel takes the look as numbers:
//! the sun's direction, the medium's scattering, absorption and phase, the steps, the
//! bolts' brightness and the exposure; a change re-bakes the medium.

use clouds::volume::{MAX_STEPS, VolumeParams};
use glam::Vec3;

use super::world::World;

/// How the render mode draws the clouds.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct RenderLook {
    pub volume: VolumeParams,
    /// The light is tone mapped as 1 - exp(-exposure x light).
    pub exposure: f32,
    /// How brightly the bolts' points light the medium, times their glow colour.
    pub bolt_power: f32,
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
        }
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

/// The panel: the look's numbers; the new look when one changed.
pub fn ui(world: &World, ui: &mut egui::Ui) -> Option<RenderLook> {
    let mut look = world.look;
    let v = &mut look.volume;
    ui.strong("render mode: volumetric clouds");
    let (mut azimuth, mut elevation) = angles(v.sun_direction);
    let mut edited = false;
    egui::CollapsingHeader::new("numbers")
        .default_open(false)
        .show(ui, |ui| {
            egui::Grid::new("render numbers").show(ui, |ui| {
                let mut pair = |ui: &mut egui::Ui, name: &str, widget: egui::DragValue<'_>| {
                    ui.label(name);
                    edited |= ui.add(widget).changed();
                };
                pair(
                    ui,
                    "sun azimuth",
                    egui::DragValue::new(&mut azimuth).range(-180.0..=180.0),
                );
                pair(
                    ui,
                    "sun elevation",
                    egui::DragValue::new(&mut elevation).range(-89.0..=89.0),
                );
                ui.end_row();
                pair(
                    ui,
                    "scattering",
                    egui::DragValue::new(&mut v.scattering)
                        .range(0.0..=50.0)
                        .speed(0.05),
                );
                pair(
                    ui,
                    "absorption",
                    egui::DragValue::new(&mut v.absorption)
                        .range(0.0..=50.0)
                        .speed(0.01),
                );
                ui.end_row();
                pair(
                    ui,
                    "phase g forward",
                    egui::DragValue::new(&mut v.g_forward)
                        .range(0.0..=0.95)
                        .speed(0.01),
                );
                pair(
                    ui,
                    "phase g back",
                    egui::DragValue::new(&mut v.g_back)
                        .range(-0.95..=0.0)
                        .speed(0.01),
                );
                ui.end_row();
                pair(
                    ui,
                    "steps",
                    egui::DragValue::new(&mut v.steps).range(1..=MAX_STEPS),
                );
                pair(
                    ui,
                    "bolt brightness",
                    egui::DragValue::new(&mut look.bolt_power)
                        .range(0.0..=100.0)
                        .speed(0.1),
                );
                ui.end_row();
                pair(
                    ui,
                    "exposure",
                    egui::DragValue::new(&mut look.exposure)
                        .range(0.01..=20.0)
                        .speed(0.02),
                );
                ui.end_row();
            });
        });
    ui.small(
        "the medium is baked on the CPU after each edit and marched on the GPU · U undo · M \
         mode · F5 save · F9 load",
    );
    if !edited {
        return None;
    }
    look.volume.sun_direction = direction(azimuth, elevation);
    Some(look)
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::logic::camera::SphericalCamera;
    use crate::logic::scene::Scene;
    use crate::programs::storm::world::Rebaked;
    use crate::programs::storm::{Editor, Mode, default_cloud};

    #[test]
    fn a_new_medium_is_baked_again_and_a_new_exposure_is_not() {
        let editor = Editor::new(&[default_cloud(0)], 0).unwrap();
        let scene = Scene::new(SphericalCamera::new(0.3, 0.25, 10.0));
        let mut world = World::new(
            scene,
            editor,
            Vec::new(),
            "unused.json".into(),
            Mode::Render,
        );
        assert!(world.bake_if_stale().medium, "the first bake");
        assert_eq!(world.bake_if_stale(), Rebaked::default(), "nothing changed");
        let first = world.baked().unwrap().sun_depth.clone();
        world.set_look(RenderLook {
            exposure: 3.0,
            ..world.look
        });
        assert_eq!(
            world.bake_if_stale(),
            Rebaked::default(),
            "the exposure is the march's only"
        );
        let mut look = world.look;
        look.volume.sun_direction = direction(90.0, 30.0);
        world.set_look(look);
        assert!(world.bake_if_stale().medium, "a new sun");
        assert_ne!(world.baked().unwrap().sun_depth, first);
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
