//! Instance and device creation shared by the headless and windowed runs.

use std::ffi::CStr;
use std::sync::Arc;

use gpu::{GpuError, Instance, InstanceDesc};

/// `FRANKENLAB_VALIDATION=1` requires the validation layer, `0` turns it off; unset,
/// debug builds use it when it is installed.
pub const VALIDATION_ENV: &str = "FRANKENLAB_VALIDATION";

/// Whether the Khronos validation layer runs.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Validation {
    /// Must run: an error if the layer is not installed (tests).
    Required,
    /// Runs when installed.
    IfInstalled,
    Off,
}

impl Validation {
    /// The choice from `FRANKENLAB_VALIDATION`, else on in debug builds.
    pub fn from_env() -> Self {
        match std::env::var(VALIDATION_ENV).ok().as_deref() {
            Some("1" | "true" | "on") => Self::Required,
            Some("0" | "false" | "off") => Self::Off,
            _ if cfg!(debug_assertions) => Self::IfInstalled,
            _ => Self::Off,
        }
    }
}

pub fn create_instance(
    extensions: Vec<&'static CStr>,
    validation: Validation,
) -> Result<Arc<Instance>, GpuError> {
    let required = validation == Validation::Required;
    let wanted = validation != Validation::Off;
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
