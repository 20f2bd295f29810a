//! SPIR-V of every shader in `shaders/`, compiled by `build.rs`.

include!(concat!(env!("OUT_DIR"), "/shaders.rs"));
