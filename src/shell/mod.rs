//! The app shell: the command line, the program interface, the one frame loop over
//! its two outputs (an offscreen image or a window's swapchain), the session of
//! controls and script, and the headless, benchmark and windowed runs.

pub mod benchmark;
pub mod cli;
pub mod context;
pub mod files;
pub mod frame_loop;
pub mod headless;
pub mod input_file;
pub mod offscreen;
pub mod overlay;
pub mod program;
pub mod run;
pub mod screenshot;
pub mod session;
pub mod signals;
pub mod stdout;
pub mod swapchain_output;
pub mod video;
pub mod window;
pub mod window_keys;

pub use program::{InputContext, Modifiers, NoFlags, Program, Stage};
pub use run::run;
