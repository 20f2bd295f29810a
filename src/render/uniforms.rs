//! The byte layouts shared with `shaders/frame.glsl` (std140 uniform block and the
//! 128-byte push-constant block).

use glam::{Mat4, Vec3};

use crate::logic::light::PointLight;
use crate::logic::material::Material;

#[repr(C)]
#[derive(Clone, Copy, Debug, bytemuck::Pod, bytemuck::Zeroable)]
pub struct GpuLight {
    pub position: [f32; 4],
    pub color: [f32; 4],
}

#[repr(C)]
#[derive(Clone, Copy, Debug, bytemuck::Pod, bytemuck::Zeroable)]
pub struct FrameUniforms {
    pub view_proj: [[f32; 4]; 4],
    pub camera_position: [f32; 4],
    pub lights: [GpuLight; 3],
    pub spark_lights: [GpuLight; MAX_SPARK_LIGHTS],
    pub spark_light_count: [i32; 4],
}

/// The most spark lights a frame has (`MAX_SPARK_LIGHTS` in frame.glsl).
pub const MAX_SPARK_LIGHTS: usize = 16;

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

#[repr(C)]
#[derive(Clone, Copy, Debug, bytemuck::Pod, bytemuck::Zeroable)]
pub struct DrawPush {
    pub model: [[f32; 4]; 4],
    pub ambient: [f32; 4],
    pub diffuse: [f32; 4],
    /// rgb, shininess in w.
    pub specular: [f32; 4],
    pub emission: [f32; 4],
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

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn layouts_match_the_shader() {
        assert_eq!(
            std::mem::size_of::<FrameUniforms>(),
            64 + 16 + 3 * 32 + MAX_SPARK_LIGHTS * 32 + 16
        );
        assert_eq!(
            std::mem::size_of::<DrawPush>(),
            128,
            "the guaranteed push-constant minimum"
        );
    }
}
