//! The integration tests, one module a concern, linked into one test binary: twelve
//! binaries each linking the whole program and its dependencies cost the test
//! command's build more than the tests take to run (docs/PERFORMANCE.md, "The test
//! command"). The window tests (`tests/windowed.rs`) stay a binary of their own, so
//! that nothing else runs beside them while they drive Xvfb.

#[path = "../support/mod.rs"]
mod support;

mod bolt;
mod cli;
mod controls;
mod ex1_render;
mod field_bake;
mod glow_render;
mod gpu_features;
mod hardening;
mod hardening_second;
mod overlay;
mod raytrace;
mod shader_variants;
mod shell;
mod spark_render;
mod storm;
mod storm_render;
mod storm_spline;
mod storm_vdb;
mod storm_volume;
mod volume_reference;
