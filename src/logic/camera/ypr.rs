use glam::{Mat4, Quat, Vec3};

use super::spherical::wrap_angle;

/// A free-flying camera: a position and an orientation built from yaw (about the
/// world's y axis), then pitch (about the camera's x axis), then roll (about its
/// viewing axis). At zero angles it looks down -z with +y up.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct YawPitchRollCamera {
    pub position: Vec3,
    pub yaw: f32,
    pub pitch: f32,
    pub roll: f32,
}

impl YawPitchRollCamera {
    /// A camera at `position` looking at `target` with no roll.
    pub fn looking_at(position: Vec3, target: Vec3) -> Self {
        let d = (target - position).normalize_or(Vec3::NEG_Z);
        Self {
            position,
            yaw: (-d.x).atan2(-d.z),
            pitch: d.y.clamp(-1.0, 1.0).asin(),
            roll: 0.0,
        }
    }

    pub fn orientation(&self) -> Quat {
        Quat::from_rotation_y(self.yaw)
            * Quat::from_rotation_x(self.pitch)
            * Quat::from_rotation_z(self.roll)
    }

    pub fn forward(&self) -> Vec3 {
        self.orientation() * Vec3::NEG_Z
    }

    pub fn right(&self) -> Vec3 {
        self.orientation() * Vec3::X
    }

    pub fn up(&self) -> Vec3 {
        self.orientation() * Vec3::Y
    }

    /// Moves along the camera's own axes: `forward`, `right` and `up` distances.
    pub fn translate_local(&mut self, forward: f32, right: f32, up: f32) {
        self.position += forward * self.forward() + right * self.right() + up * self.up();
    }

    pub fn view(&self) -> Mat4 {
        Mat4::from_rotation_translation(self.orientation(), self.position).inverse()
    }

    /// Keeps every value finite: angles wrapped, the position within `MAX_DISTANCE`
    /// of the origin on each axis.
    pub fn clamp(&mut self) {
        self.yaw = wrap_angle(self.yaw);
        self.pitch = wrap_angle(self.pitch);
        self.roll = wrap_angle(self.roll);
        self.position = Vec3::from_array(self.position.to_array().map(|c| {
            if c.is_nan() {
                0.0
            } else {
                c.clamp(-MAX_DISTANCE, MAX_DISTANCE)
            }
        }));
    }
}

/// The farthest a free-flying camera goes from the origin along any axis.
pub const MAX_DISTANCE: f32 = 1.0e4;

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn zero_angles_look_down_minus_z() {
        let c = YawPitchRollCamera {
            position: Vec3::ZERO,
            yaw: 0.0,
            pitch: 0.0,
            roll: 0.0,
        };
        assert!(c.forward().abs_diff_eq(Vec3::NEG_Z, 1e-6));
        assert!(c.right().abs_diff_eq(Vec3::X, 1e-6));
        assert!(c.up().abs_diff_eq(Vec3::Y, 1e-6));
    }

    #[test]
    fn looking_at_points_the_camera_at_the_target() {
        let c = YawPitchRollCamera::looking_at(Vec3::new(3.0, 4.0, 10.0), Vec3::ZERO);
        let expected = (Vec3::ZERO - c.position).normalize();
        assert!(c.forward().abs_diff_eq(expected, 1e-5));
        let target_in_view = c.view().transform_point3(Vec3::ZERO);
        assert!(
            target_in_view.x.abs() < 1e-4
                && target_in_view.y.abs() < 1e-4
                && target_in_view.z < 0.0
        );
    }

    #[test]
    fn positive_yaw_turns_left_and_positive_pitch_looks_up() {
        let mut c = YawPitchRollCamera::looking_at(Vec3::ZERO, Vec3::NEG_Z);
        c.yaw = 0.3;
        assert!(c.forward().x < 0.0, "yaw + turns towards -x (left)");
        c.yaw = 0.0;
        c.pitch = 0.3;
        assert!(c.forward().y > 0.0);
    }

    #[test]
    fn roll_turns_the_up_vector_about_the_view_axis() {
        let mut c = YawPitchRollCamera::looking_at(Vec3::ZERO, Vec3::NEG_Z);
        c.roll = 0.4;
        assert!(c.forward().abs_diff_eq(Vec3::NEG_Z, 1e-6));
        assert!(c.up().x < 0.0 && c.right().y > 0.0);
    }

    #[test]
    fn local_moves_follow_the_camera_frame() {
        let mut c = YawPitchRollCamera::looking_at(Vec3::ZERO, Vec3::NEG_X);
        c.translate_local(2.0, 0.0, 0.0);
        assert!(c.position.abs_diff_eq(Vec3::new(-2.0, 0.0, 0.0), 1e-5));
        c.translate_local(0.0, 1.0, 0.5);
        assert!(c.position.abs_diff_eq(Vec3::new(-2.0, 0.5, -1.0), 1e-5));
    }
}
