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
}

impl FrameUniforms {
    pub fn new(view_proj: Mat4, eye: Vec3, lights: [PointLight; 3]) -> Self {
        Self {
            view_proj: view_proj.to_cols_array_2d(),
            camera_position: eye.extend(1.0).to_array(),
            lights: lights.map(|l| GpuLight {
                position: l.position.extend(1.0).to_array(),
                color: l.color.extend(1.0).to_array(),
            }),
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
        assert_eq!(std::mem::size_of::<FrameUniforms>(), 64 + 16 + 3 * 32);
        assert_eq!(
            std::mem::size_of::<DrawPush>(),
            128,
            "the guaranteed push-constant minimum"
        );
    }
}
