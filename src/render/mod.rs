//! Rendering passes over the `gpu` crate, safe Rust: the frame a program records
//! into ([`frame`]), the raster pass that draws a scene ([`raster`]), and the
//! lightning paper's renderer as a compute pass ([`bolt_trace`]).

mod bolt_plan;
pub mod bolt_trace;
mod composite;
pub mod field_bake;
pub mod frame;
mod gpu_mesh;
pub mod interface;
pub mod raster;
pub mod refine;
pub mod shaders;
pub mod spark_glow;
pub mod uniforms;
pub mod volume_pass;

pub use frame::{Frame, GpuSetup};
pub use raster::RasterPass;
