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
    /// `height` pixels, its far plane pushed out when the camera is far from the
    /// spherical camera's target: to four times the distance of the farther of the two
    /// cameras, so that what the camera was framed on stays in view however far it
    /// zooms out.
    pub fn of(rig: &CameraRig, width: u32, height: u32) -> Self {
        let target = rig.spherical.target;
        let distance = rig.spherical.radius.max(rig.eye().distance(target));
        Self {
            view: rig.view(),
            projection: Projection::reaching(4.0 * distance).matrix(width, height),
            eye: rig.eye(),
        }
    }

    pub fn view_proj(&self) -> Mat4 {
        self.projection * self.view
    }

    /// The ray from the eye through pixel position (`x`, `y`) of a `width` x `height`
    /// output (y down, as window cursors count): its origin and unit direction.
    pub fn ray(&self, x: f32, y: f32, width: u32, height: u32) -> (Vec3, Vec3) {
        let ndc_x = 2.0 * x / width.max(1) as f32 - 1.0;
        let ndc_y = 2.0 * y / height.max(1) as f32 - 1.0;
        let inverse = self.view_proj().inverse();
        let near = inverse.project_point3(Vec3::new(ndc_x, ndc_y, 0.0));
        let far = inverse.project_point3(Vec3::new(ndc_x, ndc_y, 1.0));
        (self.eye, (far - near).normalize_or(Vec3::NEG_Z))
    }

    /// The direction the camera looks in (the ray through the middle of the output).
    pub fn forward(&self) -> Vec3 {
        self.ray(0.5, 0.5, 1, 1).1
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::logic::camera::SphericalCamera;
    use glam::Vec4Swizzles;

    #[test]
    fn the_ray_through_a_points_pixel_passes_through_the_point() {
        let rig = CameraRig::new(SphericalCamera::new(0.4, 0.3, 9.0));
        let view = CameraView::of(&rig, 640, 360);
        let point = Vec3::new(1.0, 0.5, -2.0);
        let clip = view.view_proj() * point.extend(1.0);
        let ndc = clip.xyz() / clip.w;
        let (x, y) = ((ndc.x + 1.0) * 320.0, (ndc.y + 1.0) * 180.0);
        let (origin, direction) = view.ray(x, y, 640, 360);
        let to_point = point - origin;
        let off = (to_point - direction * to_point.dot(direction)).length();
        assert!(off < 1e-3, "the ray misses the point by {off}");
        assert!((direction.length() - 1.0).abs() < 1e-5);
        assert!(
            view.forward().dot(-rig.eye().normalize()) > 0.999,
            "it looks at the origin"
        );
    }
}
