//! The raster scene's uniform block and push constants (laid out in
//! shaders/interface.rs, which asserts their offsets), made from lights and materials.

use glam::{Mat4, Vec3};

use crate::logic::light::PointLight;
use crate::logic::material::Material;

pub use super::interface::common::{DrawPush, FrameUniforms, GpuLight};

/// The most spark lights a frame has.
pub const MAX_SPARK_LIGHTS: usize = super::interface::common::MAX_SPARK_LIGHTS as usize;

fn gpu_light(l: &PointLight) -> GpuLight {
    GpuLight {
        position: l.position.extend(1.0).to_array(),
        color: l.color.extend(1.0).to_array(),
    }
}

impl FrameUniforms {
    /// The frame's camera and lights; of `spark_lights`, the first `MAX_SPARK_LIGHTS`.
    pub fn new(
        view_proj: Mat4,
        eye: Vec3,
        lights: [PointLight; 3],
        spark_lights: &[PointLight],
    ) -> Self {
        let mut sparks = [GpuLight {
            position: [0.0; 4],
            color: [0.0; 4],
        }; MAX_SPARK_LIGHTS];
        let count = spark_lights.len().min(MAX_SPARK_LIGHTS);
        for (slot, light) in sparks.iter_mut().zip(spark_lights) {
            *slot = gpu_light(light);
        }
        Self {
            view_proj: view_proj.to_cols_array_2d(),
            camera_position: eye.extend(1.0).to_array(),
            lights: lights.map(|l| gpu_light(&l)),
            spark_lights: sparks,
            spark_light_count: [count as i32, 0, 0, 0],
        }
    }
}

impl DrawPush {
    pub fn new(model: Mat4, material: &Material) -> Self {
        Self {
            model: model.to_cols_array_2d(),
            ambient: material.ambient.extend(0.0).to_array(),
            diffuse: material.diffuse.extend(0.0).to_array(),
            specular: material.specular.extend(material.shininess).to_array(),
            emission: material.emission.extend(0.0).to_array(),
        }
    }
}

// The draw's push constants fit the 128 bytes every device offers.
const _: () = assert!(std::mem::size_of::<DrawPush>() == 128);
