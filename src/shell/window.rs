//! The windowed run: a winit window whose swapchain is the frame loop's output,
//! recreated on resize (lavapipe never reports OUT_OF_DATE on resize, so the window's
//! resize event is acted on too) and after a suboptimal acquire or present; nothing
//! rendered while the window has no area; a frame limiter for the 60 FPS cap (FIFO is
//! not vsync-limited under Xvfb); F12 reads the presented frame back when its slot
//! comes round again, with no wait.

use std::sync::Arc;
use std::time::{Duration, Instant};

use anyhow::{Context, bail};
use gpu::{PresentPreference, Surface, ValidationLog, vk};
use winit::application::ApplicationHandler;
use winit::dpi::PhysicalSize;
use winit::event::{DeviceEvent, DeviceId, ElementState, WindowEvent};
use winit::event_loop::{ActiveEventLoop, ControlFlow, EventLoop};
use winit::window::{Window, WindowId};

use crate::logic::input::{AppCommand, InputEvent, Script};
use crate::shell::cli::Common;
use crate::shell::context;
use crate::shell::frame_loop::{Finished, FrameLoop, FrameView, Output};
use crate::shell::overlay::{self, Status, Ui};
use crate::shell::program::Program;
use crate::shell::session::Session;
use crate::shell::swapchain_output::SwapchainOutput;
use crate::shell::{screenshot, signals, stdout, window_keys};

const TITLE_INTERVAL: Duration = Duration::from_millis(500);
const CAPPED_FRAME: Duration = Duration::from_nanos(1_000_000_000 / 60);

/// Runs `program` in a window until Escape, the window closes or `--frames` frames
/// are presented.
pub fn run<P: Program>(program: P, common: &Common, script: Script) -> anyhow::Result<()> {
    let has_display = ["DISPLAY", "WAYLAND_DISPLAY"]
        .iter()
        .any(|v| std::env::var_os(v).is_some_and(|s| !s.is_empty()));
    let headless_hint = format!(
        "run it headless instead: {} --headless --out DIR (PNG frames)",
        P::NAME
    );
    if !has_display {
        bail!("no display found (neither DISPLAY nor WAYLAND_DISPLAY is set); {headless_hint}");
    }
    let event_loop =
        EventLoop::new().with_context(|| format!("cannot open the display; {headless_hint}"))?;
    event_loop.set_control_flow(ControlFlow::Poll);
    let mut app = App {
        session: Session::new(program, common.at, script, false),
        common,
        state: None,
        error: None,
        log: None,
        started: Instant::now(),
        last_frame: None,
        frames_presented: 0,
        screenshots: Vec::new(),
        title: TitleStats::default(),
        wheel_echo: window_keys::WheelEcho::default(),
    };
    event_loop.run_app(&mut app)?;
    app.state = None;
    if let Some(e) = app.error {
        return Err(e);
    }
    match &app.log {
        Some(log) => crate::shell::run::check_validation(log),
        None => Ok(()),
    }
}

struct App<'a, P: Program> {
    session: Session<P>,
    common: &'a Common,
    state: Option<WindowState<P>>,
    error: Option<anyhow::Error>,
    log: Option<Arc<ValidationLog>>,
    started: Instant,
    last_frame: Option<Instant>,
    frames_presented: u32,
    /// Serials of the frames F12 asked for, not yet read back.
    screenshots: Vec<u64>,
    title: TitleStats,
    wheel_echo: window_keys::WheelEcho,
}

impl<P: Program> App<'_, P> {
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
            AppCommand::ToggleHelp => {
                if let Some(state) = self.state.as_mut() {
                    state.ui.toggle_help();
                }
            }
            AppCommand::FpsCap(capped) => {
                if let Some(state) = self.state.as_mut() {
                    state.output.present = if capped {
                        PresentPreference::Fifo
                    } else {
                        PresentPreference::Unlimited
                    };
                    state.output.needs_recreate = true;
                }
            }
        }
    }

    fn size(&self) -> (u32, u32) {
        match &self.state {
            Some(state) => {
                let size = state.window.inner_size();
                (size.width.max(1), size.height.max(1))
            }
            None => (self.common.width(), self.common.height()),
        }
    }

    /// Screenshots among `finished` frames are written out. A screenshot that cannot
    /// be written (a read-only folder, a full disk, stdout gone) is reported and the
    /// session goes on.
    fn deliver(&mut self, finished: Vec<Finished>) {
        for frame in finished {
            let Some(image) = frame.image else {
                continue;
            };
            self.screenshots.retain(|s| *s != frame.serial);
            let dir = self.common.screenshot_dir();
            let written = screenshot::write_next(&dir, P::NAME, &image)
                .and_then(|path| stdout::say(format!("screenshot: {}", path.display())));
            if let Err(e) = written
                && !e.is::<stdout::StdoutClosed>()
            {
                crate::shell::stdout::note(format_args!(
                    "{}: the screenshot was not saved: {e:#}",
                    P::NAME
                ));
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

        let (width, height) = self.size();
        for command in self
            .session
            .advance_to(self.started.elapsed().as_secs_f64(), width, height)
        {
            self.command(event_loop, command);
        }
        let Some(state) = self.state.as_mut() else {
            return Ok(());
        };
        let finished = state.recreate_if_needed(&self.session.program)?;
        let extent = state.frame_loop.extent();
        let view = FrameView {
            camera: self.session.camera_view(extent.width, extent.height),
            light: self.session.light,
            view: self.session.controls.view,
        };
        let readback = std::mem::take(&mut state.screenshot_requested);
        let status = Status {
            program: P::NAME,
            device: state.frame_loop.device().info().name.clone(),
            rate: if self.title.shown.is_empty() {
                "measuring the frame rate".into()
            } else {
                self.title.shown.clone()
            },
            camera: overlay::camera_line(self.session.controls.rig.name(), view.camera.eye),
        };
        let raw = state.egui.take_egui_input(&state.window);
        let (mut ui, platform) = state.ui.frame(raw, &status, &mut self.session.program);
        state.egui.handle_platform_output(&state.window, platform);
        let step = state.frame_loop.frame(
            &mut self.session.program,
            &mut state.output,
            &view,
            readback,
            Some(&mut ui),
        )?;
        if step.submitted.is_none() && state.output.swapchain().is_none() {
            // Minimised: wait for a resize rather than spinning.
            std::thread::sleep(Duration::from_millis(10));
        }
        let presented = step.submitted.is_some();
        if let (Some(serial), true) = (step.submitted, readback) {
            self.screenshots.push(serial);
        }
        let window = state.window.clone();
        self.deliver(finished.into_iter().chain(step.finished).collect());
        if presented {
            self.frames_presented += 1;
            if let Some(stats) = frame_time.and_then(|t| self.title.frame(t)) {
                let camera = self.session.controls.rig.name();
                window.set_title(&format!("{} | {camera} | {stats}", P::NAME));
                self.title.shown = stats;
            }
            if self
                .common
                .frames
                .is_some_and(|n| self.frames_presented >= n)
            {
                event_loop.exit();
            }
        }
        Ok(())
    }

    /// Reads back the screenshots still in flight before the window goes.
    fn close(&mut self) -> anyhow::Result<()> {
        if let Some(state) = self.state.as_mut() {
            let finished = state.frame_loop.finish()?;
            self.deliver(finished);
        }
        Ok(())
    }
}

impl<P: Program> ApplicationHandler for App<'_, P> {
    fn resumed(&mut self, event_loop: &ActiveEventLoop) {
        if self.state.is_some() {
            return;
        }
        let attributes = Window::default_attributes()
            .with_title(P::NAME)
            .with_inner_size(PhysicalSize::new(self.common.width(), self.common.height()));
        let result = event_loop
            .create_window(attributes)
            .context("creating the window")
            .and_then(|window| WindowState::new(Arc::new(window), &self.session.program));
        match result {
            Ok(state) => {
                self.log = Some(state.log.clone());
                self.state = Some(state);
            }
            Err(e) => self.fail(event_loop, e),
        }
    }

    fn window_event(&mut self, event_loop: &ActiveEventLoop, _id: WindowId, event: WindowEvent) {
        // What the overlay takes (a click, drag or wheel on a panel) goes no further.
        let taken = self.state.as_mut().is_some_and(|s| s.overlay_takes(&event));
        let input = match event {
            WindowEvent::CloseRequested => {
                event_loop.exit();
                None
            }
            WindowEvent::Resized(_) => {
                if let Some(state) = self.state.as_mut() {
                    state.output.needs_recreate = true;
                }
                None
            }
            WindowEvent::Focused(false) => {
                self.session.controls.release_all();
                None
            }
            // winit makes up a press for each key held when the window gains focus
            // (and a release when it loses it); a key pressed as the focus arrives
            // came twice, a real press after the made-up one, and a one-shot command
            // (F5, F6, U) ran twice. Focus loss releases every key already
            // (`Focused(false)`), so the made-up events are dropped.
            WindowEvent::KeyboardInput {
                is_synthetic: true, ..
            } => None,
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
            WindowEvent::MouseWheel { delta, .. } => {
                self.wheel_echo.keep(delta).then(|| InputEvent::Wheel {
                    dy: window_keys::wheel(delta),
                })
            }
            WindowEvent::RedrawRequested => {
                if let Err(e) = self.redraw(event_loop) {
                    self.fail(event_loop, e);
                }
                None
            }
            _ => None,
        };
        let (width, height) = self.size();
        let input = input.filter(|_| !taken);
        if let Some(command) = input.and_then(|e| self.session.handle(e, width, height)) {
            self.command(event_loop, command);
        }
    }

    fn device_event(
        &mut self,
        _event_loop: &ActiveEventLoop,
        _device: DeviceId,
        event: DeviceEvent,
    ) {
        if let DeviceEvent::Button { button, state } = event {
            self.wheel_echo
                .raw_button(button, state == ElementState::Pressed);
        }
    }

    fn about_to_wait(&mut self, event_loop: &ActiveEventLoop) {
        if signals::stop_requested() {
            event_loop.exit();
        } else if let Some(state) = &self.state {
            state.window.request_redraw();
        }
    }

    fn exiting(&mut self, _event_loop: &ActiveEventLoop) {
        if let Err(e) = self.close() {
            self.error.get_or_insert(e);
        }
    }
}

/// Frames per second and frame time, averaged over about half a second.
#[derive(Default)]
struct TitleStats {
    since: Option<Instant>,
    frames: u32,
    total: Duration,
    /// The last figures shown (the overlay shows them too).
    shown: String,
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

/// Everything tied to the window. Fields drop in order: the frame loop (which waits
/// for the GPU), then the swapchain before its surface, and the window last.
struct WindowState<P: Program> {
    frame_loop: FrameLoop<P>,
    ui: Ui,
    egui: egui_winit::State,
    /// The cursor in window pixels.
    cursor: (f32, f32),
    /// A button went down on the overlay: the drag is the overlay's until it is up.
    overlay_drag: bool,
    output: SwapchainOutput,
    log: Arc<ValidationLog>,
    window: Arc<Window>,
    screenshot_requested: bool,
}

impl<P: Program> WindowState<P> {
    fn new(window: Arc<Window>, program: &P) -> anyhow::Result<Self> {
        let instance = context::create_instance(
            Surface::required_extensions(window.as_ref())?,
            context::Validation::from_env()?,
        )?;
        let log = instance.validation_log().clone();
        let surface = Surface::new(&instance, window.as_ref())?;
        let device = context::create_device(&instance, Some(&surface), P::NAME, &P::REQUIREMENTS)?;
        let output = SwapchainOutput::new(&device, surface, window.clone())?;
        let settings = context::Settings {
            interactive: true,
            ..context::Settings::choose(&device, None)?
        };
        stdout::note(format_args!("{}: {}", P::NAME, settings.describe(&device)));
        let extent = Output::extent(&output);
        let extent = vk::Extent2D {
            width: extent.width.max(1),
            height: extent.height.max(1),
        };
        let frame_loop = FrameLoop::new(&device, program, output.format(), extent, settings, true)?;
        let ui = Ui::new();
        let egui = egui_winit::State::new(
            ui.context().clone(),
            egui::ViewportId::ROOT,
            window.as_ref(),
            Some(window.scale_factor() as f32),
            None,
            None,
        );
        Ok(Self {
            frame_loop,
            ui,
            egui,
            cursor: (-1.0, -1.0),
            overlay_drag: false,
            output,
            log,
            window,
            screenshot_requested: false,
        })
    }

    /// Hands `event` to egui and says whether the overlay keeps it: keys egui takes
    /// (a focused text field), pointer input that lands on a panel, and a drag that
    /// began on one until its button is up. The pointer is judged against the panels
    /// laid out last, not by egui's own answer, which lags behind the events that
    /// arrive between two frames.
    fn overlay_takes(&mut self, event: &WindowEvent) -> bool {
        let consumed = self.egui.on_window_event(&self.window, event).consumed;
        let over = self.ui.covers(self.cursor.0, self.cursor.1);
        match event {
            WindowEvent::CursorMoved { position, .. } => {
                self.cursor = (position.x as f32, position.y as f32);
                self.overlay_drag
            }
            WindowEvent::MouseInput { state, .. } => match state {
                ElementState::Pressed => {
                    self.overlay_drag = over;
                    over
                }
                ElementState::Released => std::mem::take(&mut self.overlay_drag),
            },
            WindowEvent::MouseWheel { .. } => over,
            WindowEvent::KeyboardInput { .. } => consumed,
            _ => false,
        }
    }

    /// Recreates the swapchain and the targets when a resize, F4 or a suboptimal or
    /// out-of-date swapchain asked for it. Returns the frames finished on the way.
    fn recreate_if_needed(&mut self, program: &P) -> anyhow::Result<Vec<Finished>> {
        if !std::mem::take(&mut self.output.needs_recreate) {
            return Ok(Vec::new());
        }
        let finished = self.frame_loop.finish()?;
        self.frame_loop.device().wait_idle()?;
        self.output.recreate()?;
        let mut more = Vec::new();
        if let Some(swapchain) = self.output.swapchain()
            && swapchain.extent() != self.frame_loop.extent()
        {
            more = self.frame_loop.resize(program, swapchain.extent())?;
        }
        Ok(finished.into_iter().chain(more).collect())
    }
}
