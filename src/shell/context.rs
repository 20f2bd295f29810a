//! Instance and device creation shared by the headless and windowed runs.

use std::ffi::CStr;
use std::sync::Arc;

use gpu::{Device, GpuError, Instance, InstanceDesc, vk};

/// `FRANKENLAB_VALIDATION=1` requires the validation layer, `0` turns it off; unset,
/// debug builds use it when it is installed.
pub const VALIDATION_ENV: &str = "FRANKENLAB_VALIDATION";

/// `FRANKENLAB_MSAA=1|2|4` sets the MSAA sample count (capped by the device).
pub const MSAA_ENV: &str = "FRANKENLAB_MSAA";

/// The MSAA sample count to render with: `wanted` if given, else `FRANKENLAB_MSAA`,
/// else 4 on GPUs and 1 on CPU implementations such as lavapipe, where 4x MSAA makes
/// an ex1 frame several times slower (docs/PERFORMANCE.md). Capped by the device.
pub fn msaa_samples(device: &Device, wanted: Option<u32>) -> vk::SampleCountFlags {
    let info = device.info();
    let from_env = || {
        std::env::var(MSAA_ENV)
            .ok()
            .and_then(|v| v.parse::<u32>().ok())
    };
    let wanted = match wanted.or_else(from_env) {
        Some(n) => n,
        None if info.kind == vk::PhysicalDeviceType::CPU => 1,
        None => 4,
    };
    let max = info.max_msaa_samples.as_raw();
    vk::SampleCountFlags::from_raw(
        [4, 2, 1]
            .into_iter()
            .find(|&n| n <= wanted && n <= max)
            .unwrap_or(1),
    )
}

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
    // Tests and FRANKENLAB_VALIDATION=1 also get synchronization validation, so
    // hazards between passes and frames fail them as other messages do.
    let desc = InstanceDesc {
        validation: wanted,
        synchronization_validation: required,
        extensions,
    };
    match Instance::new(&desc) {
        Err(GpuError::NoValidationLayer) if !required => {
            eprintln!(
                "note: the Vulkan validation layer is not installed (vulkan-validationlayers); running without it"
            );
            Instance::new(&InstanceDesc {
                validation: false,
                synchronization_validation: false,
                ..desc
            })
        }
        other => other,
    }
}
