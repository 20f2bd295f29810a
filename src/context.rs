//! Instance and device creation shared by the headless and windowed runs.

use std::ffi::CStr;
use std::sync::Arc;

use gpu::{GpuError, Instance, InstanceDesc};

/// `FRANKENLAB_VALIDATION=1` requires the validation layer, `0` turns it off; unset,
/// debug builds use it when it is installed.
pub const VALIDATION_ENV: &str = "FRANKENLAB_VALIDATION";

pub fn create_instance(extensions: Vec<&'static CStr>) -> Result<Arc<Instance>, GpuError> {
    let choice = std::env::var(VALIDATION_ENV).ok();
    let required = matches!(choice.as_deref(), Some("1" | "true" | "on"));
    let off = matches!(choice.as_deref(), Some("0" | "false" | "off"));
    let wanted = required || (!off && cfg!(debug_assertions));
    let desc = InstanceDesc {
        validation: wanted,
        extensions,
    };
    match Instance::new(&desc) {
        Err(GpuError::NoValidationLayer) if !required => {
            eprintln!(
                "note: the Vulkan validation layer is not installed (vulkan-validationlayers); running without it"
            );
            Instance::new(&InstanceDesc {
                validation: false,
                ..desc
            })
        }
        other => other,
    }
}
