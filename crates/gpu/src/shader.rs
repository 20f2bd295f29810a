use std::sync::Arc;

use ash::vk;

use crate::{Device, GpuError, Result};

/// A SPIR-V shader module (the SPIR-V comes from `build.rs`).
pub struct ShaderModule {
    device: Arc<Device>,
    pub(crate) raw: vk::ShaderModule,
}

impl ShaderModule {
    pub fn new(device: &Arc<Device>, spirv: &[u8]) -> Result<Self> {
        let words =
            ash::util::read_spv(&mut std::io::Cursor::new(spirv)).map_err(GpuError::Spirv)?;
        let info = vk::ShaderModuleCreateInfo::default().code(&words);
        // SAFETY: read_spv checked the magic number and alignment.
        let raw = unsafe { device.raw.create_shader_module(&info, None)? };
        Ok(Self {
            device: device.clone(),
            raw,
        })
    }
}

impl Drop for ShaderModule {
    fn drop(&mut self) {
        // SAFETY: pipelines keep their own copy of the code.
        unsafe { self.device.raw.destroy_shader_module(self.raw, None) };
    }
}
