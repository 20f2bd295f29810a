/// A mesh parameter that cannot make a valid mesh.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum MeshError {
    #[error("{name} must be a finite number greater than 0, got {value}")]
    NotPositive { name: &'static str, value: f32 },
    #[error("{name} must be at least {min}, got {value}")]
    TooFew {
        name: &'static str,
        min: u32,
        value: u32,
    },
    #[error("{name} must be at most {max}, got {value}")]
    TooMany {
        name: &'static str,
        max: u32,
        value: u32,
    },
    #[error("a path of {points} points has {} segments, but {radii} radii were given", points.saturating_sub(1))]
    PathShape { points: usize, radii: usize },
    #[error("segment {segment} of the path has no length, or a coordinate that is not finite")]
    SegmentLength { segment: usize },
    #[error(
        "the angle range must satisfy start < end <= start + 360 degrees, got {start} to {end} radians"
    )]
    AngleRange { start: f32, end: f32 },
}

pub(crate) fn positive(name: &'static str, value: f32) -> Result<f32, MeshError> {
    if value.is_finite() && value > 0.0 {
        Ok(value)
    } else {
        Err(MeshError::NotPositive { name, value })
    }
}

pub(crate) fn at_least(name: &'static str, min: u32, value: u32) -> Result<u32, MeshError> {
    if value >= min {
        Ok(value)
    } else {
        Err(MeshError::TooFew { name, min, value })
    }
}
