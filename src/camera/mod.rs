//! Cameras: plain maths, no Vulkan.

mod projection;
mod spherical;

pub use projection::Projection;
pub use spherical::SphericalCamera;
