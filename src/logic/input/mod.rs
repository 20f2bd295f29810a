//! The keyboard and mouse interface (docs/CONTROLS.md) without Vulkan or winit: events,
//! the controls they drive, and timed scripts of them.

mod controls;
mod event;
pub mod script;

pub use controls::{AppCommand, Controls};
pub(crate) use event::with_keys;
pub use event::{InputEvent, Key, MouseButton};
pub use script::{Script, ScriptError, TimedEvent};
