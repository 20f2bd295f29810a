use std::ffi::CStr;
use std::sync::Arc;

use ash::{khr, vk};
use raw_window_handle::{HasDisplayHandle, HasWindowHandle};

use crate::{Instance, Result};

/// A window's Vulkan surface.
pub struct Surface {
    _instance: Arc<Instance>,
    pub(crate) loader: khr::surface::Instance,
    pub(crate) raw: vk::SurfaceKHR,
}

impl Surface {
    /// The instance extensions a surface for this display needs.
    pub fn required_extensions(display: &impl HasDisplayHandle) -> Result<Vec<&'static CStr>> {
        let raw = display.display_handle()?.as_raw();
        let names = ash_window::enumerate_required_extensions(raw)?;
        // SAFETY: ash-window returns pointers to 'static extension name constants.
        Ok(names
            .iter()
            .map(|&p| unsafe { CStr::from_ptr(p) })
            .collect())
    }

    pub fn new(
        instance: &Arc<Instance>,
        window: &(impl HasDisplayHandle + HasWindowHandle),
    ) -> Result<Self> {
        let display = window.display_handle()?.as_raw();
        let window = window.window_handle()?.as_raw();
        // SAFETY: the handles are valid while the window lives; the program keeps the
        // window alive longer than the surface.
        let raw = unsafe {
            ash_window::create_surface(&instance.entry, &instance.raw, display, window, None)?
        };
        Ok(Self {
            _instance: instance.clone(),
            loader: khr::surface::Instance::new(&instance.entry, &instance.raw),
            raw,
        })
    }

    pub(crate) fn supports(&self, physical: vk::PhysicalDevice, family: u32) -> Result<bool> {
        // SAFETY: plain query.
        Ok(unsafe {
            self.loader
                .get_physical_device_surface_support(physical, family, self.raw)?
        })
    }
}

impl Drop for Surface {
    fn drop(&mut self) {
        // SAFETY: swapchains built on the surface are dropped before it.
        unsafe { self.loader.destroy_surface(self.raw, None) };
    }
}
