//! Scene descriptions of the exercises, as plain data.

pub mod show;
pub mod sparks;
pub mod towers;
