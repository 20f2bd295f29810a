use std::ffi::{CStr, c_void};
use std::sync::Arc;

use ash::{ext::debug_utils, vk};

use crate::{GpuError, Result, ValidationLog};

const VALIDATION_LAYER: &CStr = c"VK_LAYER_KHRONOS_validation";

/// How to create the instance.
#[derive(Clone, Debug, Default)]
pub struct InstanceDesc {
    /// Enable the Khronos validation layer and a debug messenger that counts what it says.
    pub validation: bool,
    /// Also run the layer's synchronization validation (hazards between commands,
    /// frames and queue operations); only with `validation`.
    pub synchronization_validation: bool,
    /// Instance extensions a window surface needs (see `Surface::required_extensions`).
    pub extensions: Vec<&'static CStr>,
}

/// The Vulkan loader, the instance and, when validation is on, its debug messenger.
/// Dropped last: every device holds an `Arc` to it.
pub struct Instance {
    pub(crate) entry: ash::Entry,
    pub(crate) raw: ash::Instance,
    debug: Option<(debug_utils::Instance, vk::DebugUtilsMessengerEXT)>,
    log: Arc<ValidationLog>,
}

impl Instance {
    pub fn new(desc: &InstanceDesc) -> Result<Arc<Self>> {
        // SAFETY: loading libvulkan runs its initialisers; the loader is trusted.
        let entry = unsafe { ash::Entry::load()? };
        let log = Arc::new(ValidationLog::default());

        let mut layers = Vec::new();
        let mut extensions: Vec<*const i8> = desc.extensions.iter().map(|e| e.as_ptr()).collect();
        if desc.validation {
            // SAFETY: plain query.
            let available = unsafe { entry.enumerate_instance_layer_properties()? };
            let found = available
                .iter()
                .any(|layer| layer.layer_name_as_c_str() == Ok(VALIDATION_LAYER));
            if !found {
                return Err(GpuError::NoValidationLayer);
            }
            layers.push(VALIDATION_LAYER.as_ptr());
            extensions.push(debug_utils::NAME.as_ptr());
            if desc.synchronization_validation {
                extensions.push(ash::ext::validation_features::NAME.as_ptr());
            }
        }

        let app_info = vk::ApplicationInfo::default()
            .application_name(c"frankenlab")
            .engine_name(c"frankenlab")
            .api_version(vk::API_VERSION_1_3);
        let mut messenger_info = messenger_create_info(&log);
        let mut create_info = vk::InstanceCreateInfo::default()
            .application_info(&app_info)
            .enabled_layer_names(&layers)
            .enabled_extension_names(&extensions);
        let enabled_features = [vk::ValidationFeatureEnableEXT::SYNCHRONIZATION_VALIDATION];
        let mut features =
            vk::ValidationFeaturesEXT::default().enabled_validation_features(&enabled_features);
        if desc.validation {
            // Also catches messages from vkCreateInstance and vkDestroyInstance.
            create_info = create_info.push_next(&mut messenger_info);
            if desc.synchronization_validation {
                create_info = create_info.push_next(&mut features);
            }
        }
        // SAFETY: every pointer in create_info outlives the call.
        let raw = match unsafe { entry.create_instance(&create_info, None) } {
            Ok(raw) => raw,
            Err(vk::Result::ERROR_INCOMPATIBLE_DRIVER) => return Err(GpuError::NoDevice),
            Err(e) => return Err(e.into()),
        };

        let debug = if desc.validation {
            let loader = debug_utils::Instance::new(&entry, &raw);
            let info = messenger_create_info(&log);
            // SAFETY: the user data pointer is the ValidationLog, kept alive by `log`
            // until after the messenger is destroyed in Drop.
            match unsafe { loader.create_debug_utils_messenger(&info, None) } {
                Ok(messenger) => Some((loader, messenger)),
                Err(e) => {
                    // SAFETY: nothing was created from the instance yet.
                    unsafe { raw.destroy_instance(None) };
                    return Err(e.into());
                }
            }
        } else {
            None
        };

        Ok(Arc::new(Self {
            entry,
            raw,
            debug,
            log,
        }))
    }

    /// What the validation layer reported so far (always empty without validation).
    pub fn validation_log(&self) -> &Arc<ValidationLog> {
        &self.log
    }

    pub fn validation_enabled(&self) -> bool {
        self.debug.is_some()
    }
}

fn messenger_create_info(
    log: &Arc<ValidationLog>,
) -> vk::DebugUtilsMessengerCreateInfoEXT<'static> {
    vk::DebugUtilsMessengerCreateInfoEXT::default()
        .message_severity(
            vk::DebugUtilsMessageSeverityFlagsEXT::WARNING
                | vk::DebugUtilsMessageSeverityFlagsEXT::ERROR,
        )
        .message_type(
            vk::DebugUtilsMessageTypeFlagsEXT::GENERAL
                | vk::DebugUtilsMessageTypeFlagsEXT::VALIDATION
                | vk::DebugUtilsMessageTypeFlagsEXT::PERFORMANCE,
        )
        .pfn_user_callback(Some(on_message))
        .user_data(Arc::as_ptr(log) as *mut c_void)
}

/// The loader's own note that layers were enabled from the environment
/// (`VK_INSTANCE_LAYERS`, `VK_LOADER_LAYERS_ENABLE`): general, not a validation finding.
fn is_environment_note(types: vk::DebugUtilsMessageTypeFlagsEXT, message: &str) -> bool {
    types == vk::DebugUtilsMessageTypeFlagsEXT::GENERAL
        && (message.contains("VK_INSTANCE_LAYERS") || message.contains("VK_LOADER_LAYERS"))
}

unsafe extern "system" fn on_message(
    severity: vk::DebugUtilsMessageSeverityFlagsEXT,
    types: vk::DebugUtilsMessageTypeFlagsEXT,
    data: *const vk::DebugUtilsMessengerCallbackDataEXT<'_>,
    user_data: *mut c_void,
) -> vk::Bool32 {
    // SAFETY: the layer passes valid callback data; user_data is the ValidationLog
    // that outlives the messenger.
    let (message, log) = unsafe {
        let message = data
            .as_ref()
            .and_then(|d| d.message_as_c_str())
            .map(|m| m.to_string_lossy().into_owned())
            .unwrap_or_default();
        (message, &*(user_data as *const ValidationLog))
    };
    if is_environment_note(types, &message) {
        eprintln!("vulkan loader note: {message}");
        return vk::FALSE;
    }
    let is_error = severity.contains(vk::DebugUtilsMessageSeverityFlagsEXT::ERROR);
    eprintln!(
        "vulkan validation {}: {message}",
        if is_error { "error" } else { "warning" }
    );
    log.record(is_error, message);
    vk::FALSE
}

impl Drop for Instance {
    fn drop(&mut self) {
        // SAFETY: every device holds an Arc<Instance>, so all children are gone.
        unsafe {
            if let Some((loader, messenger)) = self.debug.take() {
                loader.destroy_debug_utils_messenger(messenger, None);
            }
            self.raw.destroy_instance(None);
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_loaders_note_on_environment_layers_is_not_a_finding() {
        let general = vk::DebugUtilsMessageTypeFlagsEXT::GENERAL;
        let note = "Layer VK_LAYER_KHRONOS_validation enabled because VK_INSTANCE_LAYERS is set";
        assert!(is_environment_note(general, note));
        assert!(!is_environment_note(
            vk::DebugUtilsMessageTypeFlagsEXT::VALIDATION,
            note
        ));
        assert!(!is_environment_note(
            general,
            "vkCreateDevice: something failed"
        ));
    }
}
