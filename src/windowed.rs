//! The windowed run: winit window, swapchain recreated on resize (lavapipe never
//! reports OUT_OF_DATE on resize, so the window's resize event is acted on too),
//! nothing rendered while the window has no area.

use std::sync::Arc;
use std::time::{Duration, Instant};

use anyhow::{Context, bail};
use gpu::{
    Acquired, Device, Frames, ImageUse, PresentPreference, RenderTargets, Surface, Swapchain,
    ValidationLog, vk,
};
use winit::application::ApplicationHandler;
use winit::dpi::PhysicalSize;
use winit::event::{ElementState, WindowEvent};
use winit::event_loop::{ActiveEventLoop, ControlFlow, EventLoop};
use winit::keyboard::{Key, NamedKey};
use winit::window::{Window, WindowId};

use crate::camera::Projection;
use crate::cli::Options;
use crate::context;
use crate::exercise::Exercise;
use crate::renderer::{CameraView, Renderer};
use crate::scene::{Scene, ViewOptions};

const TITLE_INTERVAL: Duration = Duration::from_millis(500);

pub fn run(exercise: &mut dyn Exercise, options: &Options) -> anyhow::Result<()> {
    let has_display = ["DISPLAY", "WAYLAND_DISPLAY"]
        .iter()
        .any(|v| std::env::var_os(v).is_some_and(|s| !s.is_empty()));
    let headless_hint = format!(
        "run it headless instead: {} --headless --out DIR (PNG frames)",
        exercise.name()
    );
    if !has_display {
        bail!("no display found (neither DISPLAY nor WAYLAND_DISPLAY is set); {headless_hint}");
    }
    let event_loop =
        EventLoop::new().with_context(|| format!("cannot open the display; {headless_hint}"))?;
    event_loop.set_control_flow(ControlFlow::Poll);
    let scene = exercise.scene(options.seed)?;
    let mut app = App {
        exercise,
        options,
        scene,
        view: ViewOptions::default(),
        state: None,
        error: None,
        log: None,
        started: Instant::now(),
        frames_drawn: 0,
        title: TitleStats::default(),
    };
    event_loop.run_app(&mut app)?;
    app.state = None;
    if let Some(e) = app.error {
        return Err(e);
    }
    match &app.log {
        Some(log) => crate::app::check_validation(log),
        None => Ok(()),
    }
}

struct App<'a> {
    exercise: &'a mut dyn Exercise,
    options: &'a Options,
    scene: Scene,
    view: ViewOptions,
    state: Option<WindowState>,
    error: Option<anyhow::Error>,
    log: Option<Arc<ValidationLog>>,
    started: Instant,
    frames_drawn: u32,
    title: TitleStats,
}

impl App<'_> {
    fn fail(&mut self, event_loop: &ActiveEventLoop, error: anyhow::Error) {
        self.error.get_or_insert(error);
        event_loop.exit();
    }

    fn redraw(&mut self, event_loop: &ActiveEventLoop) -> anyhow::Result<()> {
        let time = self.options.at + self.started.elapsed().as_secs_f64();
        self.exercise.update(&mut self.scene, time);
        let Some(state) = self.state.as_mut() else {
            return Ok(());
        };
        let frame_started = Instant::now();
        if state.draw(&self.scene, &self.view)? {
            self.frames_drawn += 1;
            if let Some(title) = self.title.frame(frame_started.elapsed()) {
                state.window.set_title(&format!(
                    "{} | spherical camera | {title}",
                    self.exercise.name()
                ));
            }
            if self.options.frames.is_some_and(|n| self.frames_drawn >= n) {
                event_loop.exit();
            }
        }
        Ok(())
    }
}

impl ApplicationHandler for App<'_> {
    fn resumed(&mut self, event_loop: &ActiveEventLoop) {
        if self.state.is_some() {
            return;
        }
        let attributes = Window::default_attributes()
            .with_title(self.exercise.name())
            .with_inner_size(PhysicalSize::new(self.options.width, self.options.height));
        let result = event_loop
            .create_window(attributes)
            .context("creating the window")
            .and_then(|window| WindowState::new(Arc::new(window), &self.scene));
        match result {
            Ok(state) => {
                self.log = Some(state.log.clone());
                self.state = Some(state);
            }
            Err(e) => self.fail(event_loop, e),
        }
    }

    fn window_event(&mut self, event_loop: &ActiveEventLoop, _id: WindowId, event: WindowEvent) {
        match event {
            WindowEvent::CloseRequested => event_loop.exit(),
            WindowEvent::Resized(_) => {
                if let Some(state) = self.state.as_mut() {
                    state.needs_recreate = true;
                }
            }
            WindowEvent::KeyboardInput { event, .. }
                if event.state == ElementState::Pressed
                    && event.logical_key == Key::Named(NamedKey::Escape) =>
            {
                event_loop.exit();
            }
            WindowEvent::RedrawRequested => {
                if let Err(e) = self.redraw(event_loop) {
                    self.fail(event_loop, e);
                }
            }
            _ => {}
        }
    }

    fn about_to_wait(&mut self, _event_loop: &ActiveEventLoop) {
        if let Some(state) = &self.state {
            state.window.request_redraw();
        }
    }
}

/// Frames per second and frame time, averaged over about half a second.
#[derive(Default)]
struct TitleStats {
    since: Option<Instant>,
    frames: u32,
    busy: Duration,
}

impl TitleStats {
    fn frame(&mut self, frame_time: Duration) -> Option<String> {
        let since = *self.since.get_or_insert_with(Instant::now);
        self.frames += 1;
        self.busy += frame_time;
        let elapsed = since.elapsed();
        if elapsed < TITLE_INTERVAL {
            return None;
        }
        let fps = f64::from(self.frames) / elapsed.as_secs_f64();
        let ms = elapsed.as_secs_f64() * 1000.0 / f64::from(self.frames);
        *self = Self::default();
        Some(format!("{fps:.1} FPS | {ms:.2} ms"))
    }
}

/// Everything tied to the window. Fields drop in order: the renderer and targets,
/// then the swapchain before its surface, the device, and the window last.
struct WindowState {
    renderer: Renderer,
    targets: Option<RenderTargets>,
    swapchain: Option<Swapchain>,
    frames: Frames,
    surface: Surface,
    device: Arc<Device>,
    log: Arc<ValidationLog>,
    window: Arc<Window>,
    needs_recreate: bool,
    present: PresentPreference,
    samples: vk::SampleCountFlags,
}

impl WindowState {
    fn new(window: Arc<Window>, scene: &Scene) -> anyhow::Result<Self> {
        let instance = context::create_instance(
            Surface::required_extensions(window.as_ref())?,
            context::Validation::from_env(),
        )?;
        let log = instance.validation_log().clone();
        let surface = Surface::new(&instance, window.as_ref())?;
        let device = Device::new(&instance, Some(&surface))?;
        let present = PresentPreference::Fifo;
        let swapchain = Swapchain::new(&device, &surface, extent_of(&window), present, None)?;
        let format = swapchain
            .as_ref()
            .map_or(vk::Format::B8G8R8A8_SRGB, Swapchain::format);
        let samples = context::msaa_samples(&device, None);
        let targets = match &swapchain {
            Some(s) => Some(RenderTargets::new(&device, s.extent(), format, samples)?),
            None => None,
        };
        let renderer = Renderer::new(&device, scene, format, samples)?;
        let frames = Frames::new(&device)?;
        Ok(Self {
            renderer,
            targets,
            swapchain,
            frames,
            surface,
            device,
            log,
            window,
            needs_recreate: false,
            present,
            samples,
        })
    }

    fn recreate(&mut self) -> anyhow::Result<()> {
        self.device.wait_idle()?;
        self.targets = None;
        let swapchain = Swapchain::new(
            &self.device,
            &self.surface,
            extent_of(&self.window),
            self.present,
            self.swapchain.as_ref(),
        )?;
        self.swapchain = swapchain;
        if let Some(s) = &self.swapchain {
            self.targets = Some(RenderTargets::new(
                &self.device,
                s.extent(),
                s.format(),
                self.samples,
            )?);
        }
        Ok(())
    }

    /// Draws and presents one frame; `false` when nothing could be drawn (no area,
    /// or the swapchain had to be recreated first).
    fn draw(&mut self, scene: &Scene, view: &ViewOptions) -> anyhow::Result<bool> {
        if self.needs_recreate {
            self.needs_recreate = false;
            self.recreate()?;
        }
        let (Some(swapchain), Some(targets)) = (&self.swapchain, &self.targets) else {
            // Minimised: wait for a resize rather than spinning.
            std::thread::sleep(Duration::from_millis(10));
            return Ok(false);
        };
        self.frames.wait()?;
        let index = match swapchain.acquire(self.frames.acquire_semaphore())? {
            Acquired::Image(index) => index,
            Acquired::OutOfDate => {
                self.needs_recreate = true;
                return Ok(false);
            }
        };
        let extent = swapchain.extent();
        let camera = CameraView {
            view: scene.camera.view(),
            projection: Projection::default().matrix(extent.width, extent.height),
            eye: scene.camera.eye(),
        };
        let slot = self.frames.index();
        let recorder = self.frames.record()?;
        self.renderer.record_frame(
            &recorder,
            slot,
            targets,
            swapchain.image(index),
            ImageUse::Present,
            scene,
            &camera,
            view,
        )?;
        self.frames
            .submit(true, Some(swapchain.render_finished(index)))?;
        if swapchain.present(index)? {
            self.needs_recreate = true;
        }
        Ok(true)
    }
}

impl Drop for WindowState {
    fn drop(&mut self) {
        let _ = self.device.wait_idle();
    }
}

fn extent_of(window: &Window) -> vk::Extent2D {
    let size = window.inner_size();
    vk::Extent2D {
        width: size.width,
        height: size.height,
    }
}
