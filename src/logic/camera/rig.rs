use glam::{Mat4, Vec3};

use super::{SphericalCamera, YawPitchRollCamera};

/// Which of the two cameras is looking.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub enum ActiveCamera {
    Spherical,
    YawPitchRoll,
}

/// Both cameras of an exercise and which one is active (C switches). Each keeps its
/// own state; the yaw-pitch-roll camera starts where the spherical one starts, looking
/// at the origin, so the first switch does not jump.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct CameraRig {
    pub spherical: SphericalCamera,
    pub ypr: YawPitchRollCamera,
    pub active: ActiveCamera,
}

impl CameraRig {
    pub fn new(spherical: SphericalCamera) -> Self {
        Self {
            spherical,
            ypr: YawPitchRollCamera::looking_at(spherical.eye(), spherical.target),
            active: ActiveCamera::Spherical,
        }
    }

    pub fn switch(&mut self) {
        self.active = match self.active {
            ActiveCamera::Spherical => ActiveCamera::YawPitchRoll,
            ActiveCamera::YawPitchRoll => ActiveCamera::Spherical,
        };
    }

    pub fn view(&self) -> Mat4 {
        match self.active {
            ActiveCamera::Spherical => self.spherical.view(),
            ActiveCamera::YawPitchRoll => self.ypr.view(),
        }
    }

    pub fn eye(&self) -> Vec3 {
        match self.active {
            ActiveCamera::Spherical => self.spherical.eye(),
            ActiveCamera::YawPitchRoll => self.ypr.position,
        }
    }

    /// For the window title.
    pub fn name(&self) -> &'static str {
        match self.active {
            ActiveCamera::Spherical => "spherical camera",
            ActiveCamera::YawPitchRoll => "yaw-pitch-roll camera",
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn switching_starts_from_the_same_view() {
        let mut rig = CameraRig::new(SphericalCamera::new(0.4, 0.3, 10.0));
        let before = rig.view();
        rig.switch();
        assert_eq!(rig.active, ActiveCamera::YawPitchRoll);
        assert!(rig.view().abs_diff_eq(before, 1e-4));
        rig.switch();
        assert_eq!(rig.active, ActiveCamera::Spherical);
    }
}
