//! The on-screen overlay, drawn with egui over every window frame (and headless
//! frames with `--ui`): a corner panel with the program, the device, the frame rate,
//! the camera and the keys that matter; a help window that H toggles; and the
//! program's own panels (`Program::ui`).

use gpu::OverlayFrame;

use crate::shell::program::Program;

/// What the corner panel shows.
pub struct Status {
    pub program: &'static str,
    pub device: String,
    /// Frames a second and the frame time (measured in a window, the simulated rate
    /// headless, so that `--ui` frames stay deterministic).
    pub rate: String,
    pub camera: String,
}

/// The keys the corner panel lists.
const KEYS: &str = "H help · Esc quit · C camera · O outline · F12 screenshot";

/// The help window: every key of docs/CONTROLS.md in brief.
const HELP: [(&str, &str); 14] = [
    ("Escape", "quit"),
    ("C", "spherical / yaw-pitch-roll camera"),
    ("O", "outline / fill"),
    ("L / K", "axes / light markers on or off"),
    ("F1 F2 F3", "polygon mode fill / line / point"),
    ("F4", "60 FPS cap on or off"),
    ("F12", "screenshot"),
    ("arrows", "turn the camera"),
    ("Ctrl or Z + Up/Down", "camera in and out"),
    ("Shift or S + arrows", "free camera: roll, slide"),
    ("Alt or X + arrows", "move the light"),
    ("drag", "grab the world"),
    ("wheel", "camera in and out"),
    ("H", "this help"),
];

/// The overlay's egui state across frames.
pub struct Ui {
    ctx: egui::Context,
    help: bool,
    /// Whether the last frame showed the help (`None` before the first frame).
    shown_help: Option<bool>,
}

impl Default for Ui {
    fn default() -> Self {
        Self::new()
    }
}

impl Ui {
    /// Without animations: a panel is whole in the frame it first appears in, so a
    /// headless frame does not depend on how many came before it.
    pub fn new() -> Self {
        let ctx = egui::Context::default();
        ctx.all_styles_mut(|style| style.animation_time = 0.0);
        Self {
            ctx,
            help: false,
            shown_help: None,
        }
    }

    pub fn context(&self) -> &egui::Context {
        &self.ctx
    }

    /// Whether the overlay has something at `x`, `y` (window pixels) in the frame
    /// laid out last.
    pub fn covers(&self, x: f32, y: f32) -> bool {
        let points = self.ctx.pixels_per_point();
        self.ctx
            .layer_id_at(egui::pos2(x / points, y / points))
            .is_some_and(|layer| layer.order != egui::Order::Background)
    }

    pub fn toggle_help(&mut self) {
        self.help = !self.help;
    }

    /// Lays out one frame for `raw` (its size, time and input) and tessellates it;
    /// also returns what egui asks of the platform (cursor, clipboard).
    pub fn frame<P: Program>(
        &mut self,
        raw: egui::RawInput,
        status: &Status,
        program: &mut P,
    ) -> (OverlayFrame, egui::PlatformOutput) {
        let help = self.help;
        // egui sizes a panel in the pass it first appears in and shows it in the next:
        // a frame where the corner panel or the help appears takes two passes, so it
        // shows them whole.
        let appears = self.shown_help != Some(help);
        self.shown_help = Some(help);
        let full = self.ctx.run_ui(raw, |ui| {
            let ctx = ui.ctx().clone();
            if appears && ctx.current_pass_index() == 0 {
                ctx.request_discard("a panel appears");
            }
            corner(&ctx, status);
            if help {
                help_window(&ctx);
            }
            program.ui(&ctx);
        });
        let primitives = self.ctx.tessellate(full.shapes, full.pixels_per_point);
        (
            OverlayFrame {
                textures: full.textures_delta,
                primitives,
                pixels_per_point: full.pixels_per_point,
            },
            full.platform_output,
        )
    }
}

/// The corner panel's camera line.
pub fn camera_line(name: &str, eye: glam::Vec3) -> String {
    format!("{name}, eye ({:.1}, {:.1}, {:.1})", eye.x, eye.y, eye.z)
}

/// The raw input of a headless frame: the output's size and the simulated time,
/// no events (scripts drive the controls, not the overlay).
pub fn headless_input(width: u32, height: u32, time: f64, fps: f64) -> egui::RawInput {
    egui::RawInput {
        screen_rect: Some(egui::Rect::from_min_size(
            egui::Pos2::ZERO,
            egui::vec2(width as f32, height as f32),
        )),
        time: Some(time),
        predicted_dt: (1.0 / fps) as f32,
        focused: true,
        ..Default::default()
    }
}

fn corner(ctx: &egui::Context, status: &Status) {
    egui::Area::new(egui::Id::new("status"))
        .anchor(egui::Align2::LEFT_TOP, egui::vec2(8.0, 8.0))
        .movable(false)
        .show(ctx, |ui| {
            egui::Frame::popup(ui.style()).show(ui, |ui| {
                ui.strong(status.program);
                ui.label(&status.device);
                ui.label(&status.rate);
                ui.label(&status.camera);
                ui.small(KEYS);
            });
        });
}

fn help_window(ctx: &egui::Context) {
    egui::Window::new("Keys and mouse")
        .anchor(egui::Align2::RIGHT_TOP, egui::vec2(-8.0, 8.0))
        .collapsible(false)
        .resizable(false)
        .show(ctx, |ui| {
            egui::Grid::new("help").striped(true).show(ui, |ui| {
                for (keys, what) in HELP {
                    ui.strong(keys);
                    ui.label(what);
                    ui.end_row();
                }
            });
        });
}
