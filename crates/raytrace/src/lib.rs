//! The renderer of Atkinson and Chamberlain's "Visual Simulation and Rendering of
//! Lightning", as plain Rust with no Vulkan. `frankenlab`'s compute shader
//! (`shaders/raytrace.comp`) implements the same formulas; this crate is its
//! reference, used by the tests and by `raytrace --cpu`.
//!
//! Per pixel, one ray from a pinhole [`Camera`]. For every segment, d is the shortest
//! distance between the ray (t >= 0) and the segment:
//! - channel: I = sum of exp(-(d/w)^6), w the segment's radius;
//! - glow: G = sum of 0.08 exp(-(d/W)^2), W = max(3w, 0.08);
//! - a segment behind the first surface the ray hits adds nothing, and one adds nothing
//!   beyond its [`reach`], where both terms fall under [`CUTOFF`] (a quarter of 1/255).
//!
//! The [`Scene`] (spheres, planes, boxes) is lit by the bolt: [`POOL`] points are
//! drawn along it, stratified in proportion to segment length (seeded), and put in
//! k-d order, so that runs of the pool are compact cells of space; each pixel takes
//! `light_samples` of them, stratified over those runs and placed by a Weyl
//! sequence from a hash of (seed, pixel) ([`LightSampler::index`]), casts a shadow
//! ray to each, and adds `light_power x cos / (1 + distance^2)` per unit of bolt
//! length; with `shared_light`, the pixels of a 2 x 2 quad on one surface share their
//! estimates ([`shared_light`]). The pixel is
//! `I x channel colour + G x glow colour + scene`, clamped to [0, 1] (or through a
//! filmic curve with `exposure`), 8 bits, linear unless `srgb`.
//!
//! [`bin`] sorts segments into 16 x 16 pixel tiles by the screen box of their reach,
//! so a pixel only visits the segments that can touch it.

mod camera;
mod cpu;
mod formulas;
mod growth;
mod kd_order;
mod light;
mod packed_pool;
mod params;
mod quad;
mod scene;
mod seen_tiles;
mod segments;
mod shadow;
mod tiles;
mod tone;

pub use camera::{Basis, Camera, CameraError};
pub use cpu::{Method, render};
pub use formulas::{
    CUTOFF, GLOW_PEAK, MIN_GLOW_WIDTH, channel, glow, glow_width, ray_segment, reach,
};
pub use growth::{Growth, arrival};
pub use light::{LightSampler, POOL, hash, unit_float};
pub use packed_pool::PackedPool;
pub use params::{CHANNEL_COLOR, GLOW_COLOR, RenderParams, TraceError};
pub use quad::{quad_slot, same_surface, shared_light};
pub use scene::{EPSILON, Hit, Primitive, Scene};
pub use seen_tiles::seen_tiles;
pub use segments::{CLIP_REACH, TraceSegment, clip_around, segments_of};
pub use tiles::{TILE, TileLists, bin, bin_cells, bin_tile_row, count_entries};
pub use tone::{FILMIC_SATURATION, encode, ppm};
