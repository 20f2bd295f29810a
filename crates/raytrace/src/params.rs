use glam::Vec3;

use crate::camera::{Camera, CameraError};
use crate::scene::Scene;
use crate::segments::TraceSegment;

/// The channel's colour unless told: white.
pub const CHANNEL_COLOR: Vec3 = Vec3::new(1.0, 1.0, 1.0);
/// The glow's colour unless told: a pale violet.
pub const GLOW_COLOR: Vec3 = Vec3::new(0.55, 0.5, 1.0);

/// Everything one image needs besides the segments.
#[derive(Clone, Debug, PartialEq)]
pub struct RenderParams {
    pub width: u32,
    pub height: u32,
    pub camera: Camera,
    pub channel_color: Vec3,
    pub glow_color: Vec3,
    /// `None` renders only the channel and glow, on black.
    pub scene: Option<Scene>,
    /// The bolt's light colour on the scene.
    pub light_color: Vec3,
    /// Light per unit of bolt length.
    pub light_power: f32,
    /// Points on the bolt each lit pixel samples (shadow rays).
    pub light_samples: u32,
    /// Each pixel's light is the mean of its 2 x 2 quad's estimates on the same
    /// surface (crate::quad): about the noise of four times `light_samples`, in grain
    /// of 2 x 2 pixels. Else (the default, as the paper) its own estimate alone.
    pub shared_light: bool,
    pub seed: u32,
    /// `Some(E)`: a filmic curve of the exposed value instead of clamping.
    pub exposure: Option<f32>,
    /// Encode to sRGB (else the 8-bit values are linear, as in the paper).
    pub srgb: bool,
}

/// The largest image side.
pub const MAX_SIDE: u32 = 16384;
/// The most light samples a pixel may take.
pub const MAX_LIGHT_SAMPLES: u32 = 1024;

#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum TraceError {
    #[error("the image size must be 1 to {MAX_SIDE} pixels a side, got {0}x{1}")]
    Size(u32, u32),
    #[error(transparent)]
    Camera(#[from] CameraError),
    #[error("{0} must be finite and 0 or more")]
    Colour(&'static str),
    #[error("light samples must be 1 to {MAX_LIGHT_SAMPLES}, got {0}")]
    LightSamples(u32),
    #[error("the exposure must be a finite number above 0, got {0}")]
    Exposure(f32),
    #[error(
        "segment {index} has a coordinate or radius that is not finite, or a radius of 0 or less"
    )]
    Segment { index: usize },
    #[error("{0} must be finite")]
    Scene(&'static str),
}

impl RenderParams {
    /// The paper's look: a white channel, a blue-violet glow, a bluish light.
    pub fn new(width: u32, height: u32, camera: Camera) -> Self {
        Self {
            width,
            height,
            camera,
            channel_color: CHANNEL_COLOR,
            glow_color: GLOW_COLOR,
            scene: None,
            light_color: Vec3::new(0.8, 0.82, 1.0),
            light_power: 1.5,
            light_samples: 16,
            shared_light: false,
            seed: 0,
            exposure: None,
            srgb: false,
        }
    }

    pub fn validate(&self, segments: &[TraceSegment]) -> Result<(), TraceError> {
        let side = 1..=MAX_SIDE;
        if !(side.contains(&self.width) && side.contains(&self.height)) {
            return Err(TraceError::Size(self.width, self.height));
        }
        self.camera.basis()?;
        let colour = |v: Vec3| v.is_finite() && v.min_element() >= 0.0;
        for (name, v) in [
            ("the channel colour", self.channel_color),
            ("the glow colour", self.glow_color),
            ("the light colour", self.light_color),
        ] {
            if !colour(v) {
                return Err(TraceError::Colour(name));
            }
        }
        if !(self.light_power.is_finite() && self.light_power >= 0.0) {
            return Err(TraceError::Colour("the light power"));
        }
        if !(1..=MAX_LIGHT_SAMPLES).contains(&self.light_samples) {
            return Err(TraceError::LightSamples(self.light_samples));
        }
        if let Some(e) = self.exposure
            && !(e.is_finite() && e > 0.0)
        {
            return Err(TraceError::Exposure(e));
        }
        for (index, s) in segments.iter().enumerate() {
            if !(s.a.is_finite() && s.b.is_finite() && s.w.is_finite() && s.w > 0.0) {
                return Err(TraceError::Segment { index });
            }
        }
        if let Some(scene) = &self.scene {
            if !scene.ambient.is_finite() {
                return Err(TraceError::Scene("the ambient light"));
            }
            for p in &scene.primitives {
                let finite = match *p {
                    crate::Primitive::Sphere {
                        centre,
                        radius,
                        albedo,
                    } => {
                        centre.is_finite()
                            && radius.is_finite()
                            && radius > 0.0
                            && albedo.is_finite()
                    }
                    crate::Primitive::Plane {
                        normal,
                        offset,
                        albedo,
                    } => {
                        normal.is_finite()
                            && normal.length() > 0.5
                            && offset.is_finite()
                            && albedo.is_finite()
                    }
                    crate::Primitive::Box { min, max, albedo } => {
                        min.is_finite() && max.is_finite() && albedo.is_finite()
                    }
                };
                if !finite {
                    return Err(TraceError::Scene("every primitive"));
                }
            }
        }
        Ok(())
    }
}
