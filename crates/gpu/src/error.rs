use ash::vk;

/// Everything that can go wrong below the renderer.
#[derive(Debug, thiserror::Error)]
pub enum GpuError {
    #[error(
        "the Vulkan loader (libvulkan.so.1) could not be loaded: {0}; install libvulkan1 and a driver such as mesa-vulkan-drivers"
    )]
    Loader(#[from] ash::LoadingError),
    #[error("Vulkan call failed: {0}")]
    Vulkan(#[from] vk::Result),
    #[error(
        "no Vulkan device found; install a driver (mesa-vulkan-drivers gives lavapipe, a CPU device)"
    )]
    NoDevice,
    #[error("no Vulkan device has {wanted}; devices: {available}")]
    DeviceNotFound { wanted: String, available: String },
    #[error("device {name:?} lacks what frankenlab needs: {missing}")]
    Unsupported { name: String, missing: String },
    #[error(
        "the Khronos validation layer was requested but is not installed (package vulkan-validationlayers)"
    )]
    NoValidationLayer,
    #[error("memory allocation failed: {0}")]
    Allocation(#[from] gpu_allocator::AllocationError),
    #[error("window system: {0}")]
    Window(#[from] raw_window_handle::HandleError),
    #[error("invalid SPIR-V: {0}")]
    Spirv(std::io::Error),
    #[error(
        "{what}: {bytes} bytes, more than one buffer descriptor of this device may span ({most} bytes)"
    )]
    TooLarge {
        what: &'static str,
        bytes: u64,
        most: u64,
    },
    #[error("{0}")]
    Invalid(String),
}

pub type Result<T, E = GpuError> = std::result::Result<T, E>;
