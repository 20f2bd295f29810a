//! The keyboard and mouse interface (SPEC section 2) without Vulkan or winit: events,
//! the controls they drive, and timed scripts of them.

mod controls;
mod event;
pub mod script;

pub use controls::{AppCommand, Controls};
pub use event::{InputEvent, Key, MouseButton};
pub use script::{Script, ScriptError, TimedEvent};
