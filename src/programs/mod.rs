//! The programs, one module each (a family of exercises shares one): the binaries
//! in `src/bin/` hand them to `shell::run`.
//!
//! - ex1 is [`towers`];
//! - ex2, ex3 and ex4 (the climbing glow and the beams) are [`tower_show`];
//! - ex5a, ex5b and ex5c are [`sparks`];
//! - the `bolt` command-line program (no rendering) is [`bolt`];
//! - the glTF options and writer that bolt, storm and raytrace share are [`gltf`];
//! - the bolt files that raytrace and storm read are [`files`];
//! - the lightning paper's renderer, `raytrace`, is [`raytrace`];
//! - the metaball clouds of `storm` are [`storm`].

pub mod bolt;
pub mod dbm_flags;
pub mod files;
pub mod gltf;
pub mod raytrace;
pub mod sparks;
pub mod storm;
pub mod tower_show;
pub mod towers;
