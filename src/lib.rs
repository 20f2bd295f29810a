//! frankenlab: real-time lightning and lab effects on raw Vulkan.
//!
//! - [`logic`]: pure logic with no Vulkan (cameras, input, lights, materials, the
//!   scene as data, the exercises' animation helpers), unit tested.
//! - [`render`]: rendering passes over the `gpu` crate, such as the [`render::RasterPass`]
//!   that draws a scene.
//! - [`shell`]: the command line, the [`shell::Program`] interface, the one frame loop
//!   and its outputs (offscreen PNGs, a window, a benchmark).
//! - [`programs`]: one module per program; each binary in `src/bin/` hands one of them
//!   to [`shell::run()`].

pub mod logic;
pub mod programs;
pub mod render;
pub mod shell;
