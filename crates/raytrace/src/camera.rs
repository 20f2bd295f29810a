use glam::Vec3;

/// A pinhole camera: eye, target, up and the vertical field of view in degrees.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Camera {
    pub eye: Vec3,
    pub target: Vec3,
    pub up: Vec3,
    pub fovy_deg: f32,
}

#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum CameraError {
    #[error("the camera's eye, target and up must be finite")]
    NotFinite,
    #[error("the camera's eye and target are the same point")]
    NoDirection,
    #[error("the camera's eye and target are too far apart to measure in f32")]
    TooFar,
    #[error("the camera's forward and up directions are parallel")]
    UpParallel,
    #[error("the field of view must be between 0 and 180 degrees, got {0}")]
    FieldOfView(f32),
}

/// The camera's orthonormal frame and the half-extent of the image plane at distance 1.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Basis {
    pub forward: Vec3,
    pub right: Vec3,
    pub up: Vec3,
    /// tan(fovy / 2).
    pub tan_half: f32,
}

impl Camera {
    pub fn basis(&self) -> Result<Basis, CameraError> {
        if !(self.eye.is_finite() && self.target.is_finite() && self.up.is_finite()) {
            return Err(CameraError::NotFinite);
        }
        if !(self.fovy_deg > 0.0 && self.fovy_deg < 180.0) {
            return Err(CameraError::FieldOfView(self.fovy_deg));
        }
        let towards = self.target - self.eye;
        if !towards.is_finite() {
            return Err(CameraError::TooFar);
        }
        let forward = direction(towards);
        if forward == Vec3::ZERO {
            return Err(CameraError::NoDirection);
        }
        // Up matters only as a direction: scaled first, so that a huge or tiny one
        // neither overflows nor vanishes.
        let right = forward.cross(direction(self.up));
        if right.length() < 1e-6 {
            return Err(CameraError::UpParallel);
        }
        let right = right.normalize();
        Ok(Basis {
            forward,
            right,
            up: right.cross(forward),
            tan_half: (self.fovy_deg.to_radians() * 0.5).tan(),
        })
    }
}

/// `v` as a unit vector (zero for zero), scaled by its largest component first so
/// that its squared length cannot overflow or underflow.
fn direction(v: Vec3) -> Vec3 {
    let scale = v.abs().max_element();
    if scale > 0.0 {
        (v / scale).normalize_or_zero()
    } else {
        Vec3::ZERO
    }
}

impl Basis {
    /// The ray direction of pixel (i, j), j counted from the top:
    /// x = (2(i + 0.5)/W - 1) aspect tan, y = (1 - 2(j + 0.5)/H) tan,
    /// direction normalize(forward + x right + y up).
    pub fn ray(&self, i: u32, j: u32, width: u32, height: u32) -> Vec3 {
        self.through(i as f32 + 0.5, j as f32 + 0.5, width, height)
            .normalize()
    }

    /// The direction, not normalized, through the point (u, v) of the image plane in
    /// pixels from the image's top left corner (a pixel's centre is at its index plus
    /// a half).
    pub fn through(&self, u: f32, v: f32, width: u32, height: u32) -> Vec3 {
        let aspect = width as f32 / height as f32;
        let x = (2.0 * u / width as f32 - 1.0) * aspect * self.tan_half;
        let y = (1.0 - 2.0 * v / height as f32) * self.tan_half;
        self.forward + x * self.right + y * self.up
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn camera(up: Vec3) -> Camera {
        Camera {
            eye: Vec3::new(0.0, 0.0, 5.0),
            target: Vec3::ZERO,
            up,
            fovy_deg: 90.0,
        }
    }

    #[test]
    fn the_centre_ray_looks_at_the_target_and_corners_spread() {
        let b = camera(Vec3::Y).basis().unwrap();
        let centre = b.ray(50, 50, 101, 101);
        assert!((centre - Vec3::NEG_Z).length() < 1e-6);
        let top_left = b.ray(0, 0, 100, 100);
        assert!(top_left.x < 0.0 && top_left.y > 0.0);
    }

    #[test]
    fn bad_cameras_are_errors() {
        assert_eq!(camera(Vec3::Z).basis(), Err(CameraError::UpParallel));
        assert_eq!(camera(Vec3::ZERO).basis(), Err(CameraError::UpParallel));
        let mut c = camera(Vec3::Y);
        c.fovy_deg = 180.0;
        assert!(c.basis().is_err());
        c.fovy_deg = f32::NAN;
        assert!(c.basis().is_err());
        let mut c = camera(Vec3::Y);
        c.target = c.eye;
        assert_eq!(c.basis(), Err(CameraError::NoDirection));
        c.eye = Vec3::splat(3e38);
        c.target = Vec3::splat(-3e38);
        assert_eq!(c.basis(), Err(CameraError::TooFar));
    }

    /// Only the directions of up and of eye to target count, however large or small
    /// (a huge up had given a basis of NaN, and a black image).
    #[test]
    fn extreme_magnitudes_give_the_same_frame() {
        let unit = camera(Vec3::Y).basis().unwrap();
        for up in [Vec3::Y * 1e30, Vec3::Y * 1e-30] {
            let b = camera(up).basis().unwrap();
            assert!((b.up - unit.up).length() < 1e-6, "{up}: {b:?}");
        }
        let mut far = camera(Vec3::Y);
        far.eye = Vec3::new(0.0, 0.0, 1e30);
        let b = far.basis().unwrap();
        assert!((b.forward - Vec3::NEG_Z).length() < 1e-6, "{b:?}");
    }
}
