//! The windowed run: winit window, swapchain recreated on resize (lavapipe never
//! reports OUT_OF_DATE on resize, so the window's resize event is acted on too),
//! nothing rendered while the window has no area, a frame limiter for the 60 FPS cap
//! (FIFO is not vsync-limited under Xvfb), F12 screenshots of the presented image.

use std::path::Path;
use std::sync::Arc;
use std::time::{Duration, Instant};

use anyhow::{Context, bail};
use gpu::{
    Acquired, Device, Frames, ImageUse, PresentPreference, Readback, RenderTargets, Surface,
    Swapchain, ValidationLog, vk,
};
use winit::application::ApplicationHandler;
use winit::dpi::PhysicalSize;
use winit::event::{ElementState, WindowEvent};
use winit::event_loop::{ActiveEventLoop, ControlFlow, EventLoop};
use winit::window::{Window, WindowId};

use crate::cli::Options;
use crate::context;
use crate::exercise::Exercise;
use crate::input::{AppCommand, InputEvent, Script};
use crate::renderer::Renderer;
use crate::scene::{Scene, ViewOptions};
use crate::session::Session;
use crate::window_keys;

const TITLE_INTERVAL: Duration = Duration::from_millis(500);
const CAPPED_FRAME: Duration = Duration::from_nanos(1_000_000_000 / 60);

pub fn run(exercise: &mut dyn Exercise, options: &Options, script: Script) -> anyhow::Result<()> {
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
    let name = exercise.name();
    let session = Session::new(exercise, options.seed, options.at, script)?;
    let mut app = App {
        name,
        session,
        options,
        state: None,
        error: None,
        log: None,
        started: Instant::now(),
        last_frame: None,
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
    name: &'static str,
    session: Session<'a>,
    options: &'a Options,
    state: Option<WindowState>,
    error: Option<anyhow::Error>,
    log: Option<Arc<ValidationLog>>,
    started: Instant,
    last_frame: Option<Instant>,
    frames_drawn: u32,
    title: TitleStats,
}

impl App<'_> {
    fn fail(&mut self, event_loop: &ActiveEventLoop, error: anyhow::Error) {
        self.error.get_or_insert(error);
        event_loop.exit();
    }

    fn command(&mut self, event_loop: &ActiveEventLoop, command: AppCommand) {
        match command {
            AppCommand::Quit => event_loop.exit(),
            AppCommand::Screenshot => {
                if let Some(state) = self.state.as_mut() {
                    state.screenshot_requested = true;
                }
            }
            AppCommand::FpsCap(capped) => {
                if let Some(state) = self.state.as_mut() {
                    state.present = if capped {
                        PresentPreference::Fifo
                    } else {
                        PresentPreference::Unlimited
                    };
                    state.needs_recreate = true;
                }
            }
        }
    }

    fn redraw(&mut self, event_loop: &ActiveEventLoop) -> anyhow::Result<()> {
        if self.session.controls.fps_cap
            && let Some(last) = self.last_frame
        {
            let next = last + CAPPED_FRAME;
            let now = Instant::now();
            if next > now {
                std::thread::sleep(next - now);
            }
        }
        let frame_started = Instant::now();
        let frame_time = self.last_frame.map(|l| frame_started - l);
        self.last_frame = Some(frame_started);

        for command in self
            .session
            .advance_to(self.started.elapsed().as_secs_f64())
        {
            self.command(event_loop, command);
        }
        let Some(state) = self.state.as_mut() else {
            return Ok(());
        };
        let view = self.session.controls.view;
        let drawn = state.draw(&self.session, &view)?;
        if let Some(image) = drawn.screenshot {
            let dir = self.options.screenshot_dir();
            std::fs::create_dir_all(&dir).with_context(|| format!("creating {}", dir.display()))?;
            let path = crate::app::next_screenshot_path(Path::new(&dir), self.name);
            crate::png::write_rgba(&path, image.width(), image.height(), image.as_raw())?;
            println!("screenshot: {}", path.display());
        }
        if drawn.presented {
            self.frames_drawn += 1;
            if let Some(stats) = frame_time.and_then(|t| self.title.frame(t)) {
                let camera = self.session.controls.rig.name();
                state
                    .window
                    .set_title(&format!("{} | {camera} | {stats}", self.name));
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
            .with_title(self.name)
            .with_inner_size(PhysicalSize::new(self.options.width, self.options.height));
        let result = event_loop
            .create_window(attributes)
            .context("creating the window")
            .and_then(|window| WindowState::new(Arc::new(window), &self.session.scene));
        match result {
            Ok(state) => {
                self.log = Some(state.log.clone());
                self.state = Some(state);
            }
            Err(e) => self.fail(event_loop, e),
        }
    }

    fn window_event(&mut self, event_loop: &ActiveEventLoop, _id: WindowId, event: WindowEvent) {
        let input = match event {
            WindowEvent::CloseRequested => {
                event_loop.exit();
                None
            }
            WindowEvent::Resized(_) => {
                if let Some(state) = self.state.as_mut() {
                    state.needs_recreate = true;
                }
                None
            }
            WindowEvent::Focused(false) => {
                self.session.controls.release_all();
                None
            }
            WindowEvent::KeyboardInput { event, .. } => {
                window_keys::key(event.physical_key).map(|key| {
                    if event.state == ElementState::Pressed {
                        InputEvent::KeyDown(key)
                    } else {
                        InputEvent::KeyUp(key)
                    }
                })
            }
            WindowEvent::CursorMoved { position, .. } => Some(InputEvent::MouseMove {
                x: position.x as f32,
                y: position.y as f32,
            }),
            WindowEvent::MouseInput { state, button, .. } => {
                window_keys::button(button).map(|button| InputEvent::Button {
                    button,
                    pressed: state == ElementState::Pressed,
                })
            }
            WindowEvent::MouseWheel { delta, .. } => Some(InputEvent::Wheel {
                dy: window_keys::wheel(delta),
            }),
            WindowEvent::RedrawRequested => {
                if let Err(e) = self.redraw(event_loop) {
                    self.fail(event_loop, e);
                }
                None
            }
            _ => None,
        };
        if let Some(command) = input.and_then(|e| self.session.handle(e)) {
            self.command(event_loop, command);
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
    total: Duration,
}

impl TitleStats {
    fn frame(&mut self, frame_time: Duration) -> Option<String> {
        let since = *self.since.get_or_insert_with(Instant::now);
        self.frames += 1;
        self.total += frame_time;
        if since.elapsed() < TITLE_INTERVAL {
            return None;
        }
        let mean = self.total.as_secs_f64() / f64::from(self.frames);
        *self = Self::default();
        Some(format!("{:.1} FPS | {:.2} ms", 1.0 / mean, mean * 1000.0))
    }
}

struct Drawn {
    presented: bool,
    screenshot: Option<image::RgbaImage>,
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
    screenshot_requested: bool,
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
            screenshot_requested: false,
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

    /// Draws and presents one frame (nothing while the window has no area, or when
    /// the swapchain had to be recreated first), with a copy of it when F12 asked.
    fn draw(&mut self, session: &Session<'_>, view: &ViewOptions) -> anyhow::Result<Drawn> {
        let skipped = Drawn {
            presented: false,
            screenshot: None,
        };
        if self.needs_recreate {
            self.needs_recreate = false;
            self.recreate()?;
        }
        let (Some(swapchain), Some(targets)) = (&self.swapchain, &self.targets) else {
            // Minimised: wait for a resize rather than spinning.
            std::thread::sleep(Duration::from_millis(10));
            return Ok(skipped);
        };
        self.frames.wait()?;
        let index = match swapchain.acquire(self.frames.acquire_semaphore())? {
            Acquired::Image(index) => index,
            Acquired::OutOfDate => {
                self.needs_recreate = true;
                return Ok(skipped);
            }
        };
        let extent = swapchain.extent();
        let camera = session.camera_view(extent.width, extent.height);
        let output = swapchain.image(index);
        let readback = match std::mem::take(&mut self.screenshot_requested) {
            true => Some(Readback::new(&self.device, extent)?),
            false => None,
        };
        let slot = self.frames.index();
        let recorder = self.frames.record()?;
        let next = if readback.is_some() {
            ImageUse::CopySource
        } else {
            ImageUse::Present
        };
        self.renderer.record_frame(
            &recorder,
            slot,
            targets,
            output,
            next,
            &session.scene,
            &camera,
            view,
        )?;
        if let Some(readback) = &readback {
            readback.record_copy(&recorder, output);
            recorder.transition(output, ImageUse::CopySource, ImageUse::Present);
        }
        self.frames
            .submit(true, Some(swapchain.render_finished(index)))?;
        if swapchain.present(index)? {
            self.needs_recreate = true;
        }
        let screenshot = match readback {
            Some(readback) => {
                self.frames.wait_previous()?;
                Some(to_rgba(readback.rgba8(), extent, swapchain.format())?)
            }
            None => None,
        };
        Ok(Drawn {
            presented: true,
            screenshot,
        })
    }
}

impl Drop for WindowState {
    fn drop(&mut self) {
        let _ = self.device.wait_idle();
    }
}

/// Swapchain pixels as RGBA (swapchains are often BGRA).
fn to_rgba(
    mut pixels: Vec<u8>,
    extent: vk::Extent2D,
    format: vk::Format,
) -> anyhow::Result<image::RgbaImage> {
    if matches!(
        format,
        vk::Format::B8G8R8A8_SRGB | vk::Format::B8G8R8A8_UNORM
    ) {
        for p in pixels.chunks_exact_mut(4) {
            p.swap(0, 2);
        }
    }
    image::RgbaImage::from_raw(extent.width, extent.height, pixels)
        .context("screenshot size mismatch")
}

fn extent_of(window: &Window) -> vk::Extent2D {
    let size = window.inner_size();
    vk::Extent2D {
        width: size.width,
        height: size.height,
    }
}
