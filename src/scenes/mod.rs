//! Scene descriptions of the exercises, as plain data.

pub mod towers;
