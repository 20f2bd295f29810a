//! frankenlab: real-time lightning and lab effects on raw Vulkan.
//!
//! The renderer and app loop shared by the programs in `src/bin/`: scenes are plain
//! data ([`scene`]), cameras and lights are plain maths ([`camera`], [`light`]), and
//! [`renderer`] turns them into Vulkan commands through the `gpu` crate. Programs run
//! in a window ([`windowed`]) or offscreen to PNG ([`headless`]); [`app::run`] picks.

pub mod app;
pub mod beam;
pub mod bolt_cli;
pub mod camera;
pub mod cli;
pub mod context;
pub mod exercise;
pub mod glow;
pub mod headless;
pub mod input;
pub mod light;
pub mod material;
pub mod png;
pub mod random;
pub mod renderer;
pub mod scene;
pub mod scenes;
pub mod session;
pub mod shaders;
pub mod window_keys;
pub mod windowed;
