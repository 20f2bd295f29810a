//! Instance and device creation shared by the headless and windowed runs.

use std::ffi::CStr;
use std::sync::Arc;

use gpu::{Device, DeviceChoice, GpuError, Instance, InstanceDesc, Requirements, Surface, vk};

use crate::logic::detail::Detail;

/// `FRANKENLAB_VALIDATION=1` requires the validation layer, `0` turns it off; unset,
/// debug builds use it when it is installed.
pub const VALIDATION_ENV: &str = "FRANKENLAB_VALIDATION";

/// `FRANKENLAB_DEVICE` picks the device: a number is its index in the driver's list,
/// anything else its name, whole or its first words ("llvmpipe"), ignoring case.
pub const DEVICE_ENV: &str = "FRANKENLAB_DEVICE";

/// `FRANKENLAB_DEVICE` names no device: exit code 2.
#[derive(Debug, Clone, PartialEq, Eq, thiserror::Error)]
#[error("{DEVICE_ENV}={value:?}: no Vulkan device has {wanted}; devices: {available}")]
pub struct NoSuchDevice {
    pub value: String,
    pub wanted: String,
    pub available: String,
}

/// The device lacks what the program needs: exit code 2, naming all of it.
#[derive(Debug, Clone, PartialEq, Eq, thiserror::Error)]
#[error("{program} cannot run on {device:?}: it lacks {missing}")]
pub struct DeviceLacks {
    pub program: String,
    pub device: String,
    pub missing: String,
}

/// The device choice of `FRANKENLAB_DEVICE`, or the best device when it is unset.
pub fn device_choice() -> DeviceChoice {
    match std::env::var(DEVICE_ENV) {
        Ok(value) if !value.trim().is_empty() => DeviceChoice::parse(&value),
        _ => DeviceChoice::Best,
    }
}

/// The device for `program`, which needs `needs`, presenting to `surface` if given.
pub fn create_device(
    instance: &Arc<Instance>,
    surface: Option<&Surface>,
    program: &str,
    needs: &Requirements,
) -> anyhow::Result<Arc<Device>> {
    match Device::new(instance, surface, &device_choice(), needs) {
        Ok(device) => Ok(device),
        Err(GpuError::Unsupported { name, missing }) => Err(DeviceLacks {
            program: program.to_string(),
            device: name,
            missing,
        }
        .into()),
        Err(GpuError::DeviceNotFound { wanted, available }) => Err(NoSuchDevice {
            value: std::env::var(DEVICE_ENV).unwrap_or_default(),
            wanted,
            available,
        }
        .into()),
        Err(e) => Err(e.into()),
    }
}

/// `FRANKENLAB_MSAA=1|2|4` sets the MSAA sample count (capped by the device).
pub const MSAA_ENV: &str = "FRANKENLAB_MSAA";

/// The MSAA sample count to render with: `wanted` if given, else `FRANKENLAB_MSAA`,
/// else 4 on GPUs and 1 on CPU implementations such as lavapipe, where 4x MSAA makes
/// an ex1 frame several times slower (docs/PERFORMANCE.md). Capped by the device.
pub fn msaa_samples(
    device: &Device,
    wanted: Option<u32>,
) -> Result<vk::SampleCountFlags, EnvError> {
    let info = device.info();
    let wanted = match wanted.or(msaa_from_env()?) {
        Some(n) => n,
        None if info.kind == vk::PhysicalDeviceType::CPU => 1,
        None => 4,
    };
    let max = info.max_msaa_samples.as_raw();
    Ok(vk::SampleCountFlags::from_raw(
        [4, 2, 1]
            .into_iter()
            .find(|&n| n <= wanted && n <= max)
            .unwrap_or(1),
    ))
}

/// `FRANKENLAB_DETAIL=full|reduced` sets the detail (`Detail`: per-fragment or
/// per-vertex lighting, full or reduced meshes).
pub const DETAIL_ENV: &str = "FRANKENLAB_DETAIL";

/// What a device renders with, chosen by its type unless the environment says
/// otherwise, and printed once at start-up.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct Settings {
    pub samples: vk::SampleCountFlags,
    pub detail: Detail,
    /// `GpuSetup::interactive`.
    pub interactive: bool,
}

impl Settings {
    /// `msaa_samples(device, wanted)` and the detail from `FRANKENLAB_DETAIL`, else
    /// reduced on CPU implementations and full on GPUs.
    pub fn choose(device: &Device, wanted_samples: Option<u32>) -> Result<Self, EnvError> {
        let cpu = device.info().kind == vk::PhysicalDeviceType::CPU;
        Ok(Self {
            samples: msaa_samples(device, wanted_samples)?,
            detail: detail_from_env()?.unwrap_or(Detail::for_device(cpu)),
            interactive: false,
        })
    }

    /// The start-up line: the device and what was chosen for it.
    pub fn describe(&self, device: &Device) -> String {
        let info = device.info();
        let kind = if info.kind == vk::PhysicalDeviceType::CPU {
            "a CPU implementation"
        } else {
            "a GPU"
        };
        format!(
            "{} ({kind}): {}x MSAA, {} detail ({MSAA_ENV}=1|2|4 and {DETAIL_ENV}=full|reduced override)",
            info.name,
            self.samples.as_raw(),
            self.detail,
        )
    }
}

/// `FRANKENLAB_DETAIL`: full or reduced, or unset.
pub fn detail_from_env() -> Result<Option<Detail>, EnvError> {
    parse_detail(std::env::var(DETAIL_ENV).ok().as_deref())
}

fn parse_detail(value: Option<&str>) -> Result<Option<Detail>, EnvError> {
    match value.map(str::trim) {
        None | Some("") => Ok(None),
        Some(other) => Detail::parse(other).map(Some).ok_or_else(|| EnvError {
            name: DETAIL_ENV,
            value: other.to_string(),
            expected: "full or reduced",
        }),
    }
}

/// An environment variable with a value outside the documented ones: exit code 2.
#[derive(Debug, Clone, PartialEq, Eq, thiserror::Error)]
#[error("{name}={value:?} is not one of {expected}")]
pub struct EnvError {
    pub name: &'static str,
    pub value: String,
    pub expected: &'static str,
}

/// `FRANKENLAB_MSAA`: 1, 2 or 4, or unset.
pub fn msaa_from_env() -> Result<Option<u32>, EnvError> {
    parse_msaa(std::env::var(MSAA_ENV).ok().as_deref())
}

fn parse_msaa(value: Option<&str>) -> Result<Option<u32>, EnvError> {
    match value.map(str::trim) {
        None | Some("") => Ok(None),
        Some("1") => Ok(Some(1)),
        Some("2") => Ok(Some(2)),
        Some("4") => Ok(Some(4)),
        Some(other) => Err(EnvError {
            name: MSAA_ENV,
            value: other.to_string(),
            expected: "1, 2 or 4",
        }),
    }
}

/// Checks every environment variable the programs read, before anything runs.
pub fn check_environment() -> Result<(), EnvError> {
    Validation::from_env()?;
    msaa_from_env()?;
    detail_from_env()?;
    Ok(())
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
    /// The choice from `FRANKENLAB_VALIDATION` (1, true, on; 0, false, off), else on
    /// in debug builds; any other value is an error.
    pub fn from_env() -> Result<Self, EnvError> {
        Self::parse(std::env::var(VALIDATION_ENV).ok().as_deref())
    }

    fn parse(value: Option<&str>) -> Result<Self, EnvError> {
        match value.map(str::trim) {
            Some("1" | "true" | "on") => Ok(Self::Required),
            Some("0" | "false" | "off") => Ok(Self::Off),
            None | Some("") if cfg!(debug_assertions) => Ok(Self::IfInstalled),
            None | Some("") => Ok(Self::Off),
            Some(other) => Err(EnvError {
                name: VALIDATION_ENV,
                value: other.to_string(),
                expected: "1, true, on, 0, false or off",
            }),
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
            crate::shell::stdout::note(format_args!(
                "note: the Vulkan validation layer is not installed (vulkan-validationlayers); running without it"
            ));
            Instance::new(&InstanceDesc {
                validation: false,
                synchronization_validation: false,
                ..desc
            })
        }
        other => other,
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn only_documented_values_are_accepted() {
        assert_eq!(parse_detail(None), Ok(None));
        assert_eq!(parse_detail(Some("reduced")), Ok(Some(Detail::Reduced)));
        assert_eq!(parse_detail(Some("low")).unwrap_err().name, DETAIL_ENV);
        assert_eq!(parse_msaa(None), Ok(None));
        assert_eq!(parse_msaa(Some("4")), Ok(Some(4)));
        for bad in ["3", "8", "0", "four", "-1"] {
            let e = parse_msaa(Some(bad)).unwrap_err();
            assert!(e.to_string().contains("1, 2 or 4"), "{e}");
        }
        assert_eq!(Validation::parse(Some("on")), Ok(Validation::Required));
        assert_eq!(Validation::parse(Some("0")), Ok(Validation::Off));
        for bad in ["yes", "2", "maybe"] {
            assert!(Validation::parse(Some(bad)).is_err(), "{bad}");
        }
    }
}
