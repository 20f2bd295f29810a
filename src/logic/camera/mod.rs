//! Cameras: plain maths, no Vulkan.

mod projection;
mod rig;
mod spherical;
mod view;
mod ypr;

pub use projection::Projection;
pub use rig::{ActiveCamera, CameraRig};
pub use spherical::{MAX_RADIUS, SphericalCamera};
pub use view::CameraView;
pub use ypr::{MAX_DISTANCE, YawPitchRollCamera};
