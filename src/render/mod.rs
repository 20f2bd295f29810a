//! Rendering passes over the `gpu` crate, safe Rust: the frame a program records
//! into ([`frame`]) and the raster pass that draws a scene ([`raster`]).

pub mod frame;
mod gpu_mesh;
pub mod raster;
pub mod shaders;
pub mod uniforms;

pub use frame::{Frame, GpuSetup};
pub use raster::RasterPass;
