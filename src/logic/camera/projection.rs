use glam::Mat4;

/// A perspective projection for Vulkan (y down, depth 0..1).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Projection {
    pub vertical_fov: f32,
    pub near: f32,
    pub far: f32,
}

impl Default for Projection {
    fn default() -> Self {
        Self {
            vertical_fov: 45f32.to_radians(),
            near: 0.1,
            far: DEFAULT_FAR,
        }
    }
}

/// The far plane of the default projection, and the least `Projection::reaching`
/// gives.
pub const DEFAULT_FAR: f32 = 200.0;

impl Projection {
    /// The default projection with its far plane at `distance` or farther (and its
    /// near plane moved out with it, keeping the depth precision of the default's
    /// ratio of 2,000), so that scenes larger than the default's reach stay in view.
    pub fn reaching(distance: f32) -> Self {
        let base = Self::default();
        let far = if distance.is_finite() {
            distance.max(DEFAULT_FAR)
        } else {
            DEFAULT_FAR
        };
        Self {
            near: base.near * far / DEFAULT_FAR,
            far,
            ..base
        }
    }

    pub fn matrix(&self, width: u32, height: u32) -> Mat4 {
        let aspect = width.max(1) as f32 / height.max(1) as f32;
        glam::camera::rh::proj::vulkan::perspective(self.vertical_fov, aspect, self.near, self.far)
    }
}

#[cfg(test)]
mod tests {
    use glam::Vec3;

    #[test]
    fn a_far_reach_moves_both_planes_out_and_a_near_one_keeps_the_default() {
        assert_eq!(Projection::reaching(50.0), Projection::default());
        let far = Projection::reaching(2000.0);
        assert_eq!(far.far, 2000.0);
        assert!((far.far / far.near - 2000.0).abs() < 1e-2);
        assert_eq!(Projection::reaching(f32::NAN), Projection::default());
    }

    use super::*;

    #[test]
    fn up_is_up_on_screen_and_depth_is_zero_to_one() {
        let p = Projection::default().matrix(1280, 720);
        let above = p.project_point3(Vec3::new(0.0, 1.0, -5.0));
        assert!(above.y < 0.0, "Vulkan NDC has y down");
        let near = p.project_point3(Vec3::new(0.0, 0.0, -0.1));
        let far = p.project_point3(Vec3::new(0.0, 0.0, -200.0));
        assert!(near.z.abs() < 1e-4 && (far.z - 1.0).abs() < 1e-4);
    }
}
