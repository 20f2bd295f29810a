use glam::{Mat4, Vec3};

/// Psi stays this far (radians) from the poles so the view never flips.
pub const PSI_LIMIT: f32 = std::f32::consts::FRAC_PI_2 - 0.01;
pub const MIN_RADIUS: f32 = 0.1;
/// The farthest a spherical camera goes from the origin.
pub const MAX_RADIUS: f32 = 1.0e4;
/// Angles beyond this many radians are wrapped back into one turn.
pub const WRAP_ANGLE: f32 = 1.0e3;

/// `angle` back within one turn once it has grown past `WRAP_ANGLE` (the view is the
/// same; f32 keeps its precision); 0 if it is not finite.
pub fn wrap_angle(angle: f32) -> f32 {
    if !angle.is_finite() {
        0.0
    } else if angle.abs() > WRAP_ANGLE {
        angle.rem_euclid(std::f32::consts::TAU)
    } else {
        angle
    }
}

/// A camera on a sphere about its target (the origin unless `looking_at` moves it),
/// looking at it: `theta` turns about the y axis (0 on +z, increasing towards +x),
/// `psi` lifts above the xz plane, `radius` is the distance from the target.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct SphericalCamera {
    pub theta: f32,
    pub psi: f32,
    pub radius: f32,
    pub target: Vec3,
}

impl SphericalCamera {
    pub fn new(theta: f32, psi: f32, radius: f32) -> Self {
        let mut camera = Self {
            theta,
            psi,
            radius,
            target: Vec3::ZERO,
        };
        camera.clamp();
        camera
    }

    /// The camera orbiting `target` instead (a target that is not finite stays the
    /// origin).
    pub fn looking_at(mut self, target: Vec3) -> Self {
        self.target = if target.is_finite() {
            target
        } else {
            Vec3::ZERO
        };
        self
    }

    /// The camera that frames a sphere of `radius` about `centre` in a vertical field
    /// of view of `fov` radians, from the direction of `theta` and `psi`.
    pub fn framing(theta: f32, psi: f32, centre: Vec3, radius: f32, fov: f32) -> Self {
        // A tenth more than the distance at which the sphere just fits.
        let distance = 1.1 * radius / (0.5 * fov).sin();
        Self::new(theta, psi, distance).looking_at(centre)
    }

    /// Keeps psi short of the poles, the radius in [MIN_RADIUS, MAX_RADIUS] and every
    /// value finite, whatever the input did.
    pub fn clamp(&mut self) {
        self.theta = wrap_angle(self.theta);
        self.psi = if self.psi.is_nan() { 0.0 } else { self.psi }.clamp(-PSI_LIMIT, PSI_LIMIT);
        self.radius = if self.radius.is_nan() {
            MIN_RADIUS
        } else {
            self.radius
        }
        .clamp(MIN_RADIUS, MAX_RADIUS);
    }

    pub fn eye(&self) -> Vec3 {
        self.target
            + self.radius
                * Vec3::new(
                    self.psi.cos() * self.theta.sin(),
                    self.psi.sin(),
                    self.psi.cos() * self.theta.cos(),
                )
    }

    pub fn view(&self) -> Mat4 {
        glam::camera::rh::view::look_at_mat4(self.eye(), self.target, Vec3::Y)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_framing_camera_orbits_its_target_and_sees_the_whole_sphere() {
        let centre = Vec3::new(30.0, -2.0, 5.0);
        let fov = 45f32.to_radians();
        let c = SphericalCamera::framing(0.3, 0.25, centre, 40.0, fov);
        assert_eq!(c.target, centre);
        assert!((c.eye().distance(centre) - c.radius).abs() < 1e-3);
        assert!(
            c.radius * (0.5 * fov).sin() > 40.0,
            "the sphere fits the view"
        );
        let ahead = c.view().transform_point3(centre);
        assert!(ahead.x.abs() < 1e-3 && ahead.y.abs() < 1e-3 && ahead.z < 0.0);
    }

    #[test]
    fn eye_is_at_the_radius_and_the_view_looks_at_the_origin() {
        let c = SphericalCamera::new(0.7, 0.4, 5.0);
        assert!((c.eye().length() - 5.0).abs() < 1e-5);
        let origin_in_view = c.view().transform_point3(Vec3::ZERO);
        assert!(origin_in_view.x.abs() < 1e-5 && origin_in_view.y.abs() < 1e-5);
        assert!(
            (origin_in_view.z + 5.0).abs() < 1e-4,
            "origin is in front (-z)"
        );
    }

    #[test]
    fn clamps_psi_and_radius() {
        let c = SphericalCamera::new(0.0, 3.0, -1.0);
        assert_eq!(c.psi, PSI_LIMIT);
        assert_eq!(c.radius, MIN_RADIUS);
    }

    #[test]
    fn theta_zero_is_on_plus_z_and_psi_lifts() {
        let c = SphericalCamera::new(0.0, 0.0, 2.0);
        assert!(c.eye().abs_diff_eq(Vec3::new(0.0, 0.0, 2.0), 1e-6));
        assert!(SphericalCamera::new(0.0, 0.5, 2.0).eye().y > 0.0);
        assert!(SphericalCamera::new(0.5, 0.0, 2.0).eye().x > 0.0);
    }
}
