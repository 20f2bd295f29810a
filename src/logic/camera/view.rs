use glam::{Mat4, Vec3};

use super::{CameraRig, Projection};

/// Where the camera is and how it projects, for one frame.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct CameraView {
    pub view: Mat4,
    pub projection: Mat4,
    pub eye: Vec3,
}

impl CameraView {
    /// The rig's active camera seen through the default projection at `width` x
    /// `height` pixels.
    pub fn of(rig: &CameraRig, width: u32, height: u32) -> Self {
        Self {
            view: rig.view(),
            projection: Projection::default().matrix(width, height),
            eye: rig.eye(),
        }
    }

    pub fn view_proj(&self) -> Mat4 {
        self.projection * self.view
    }
}
