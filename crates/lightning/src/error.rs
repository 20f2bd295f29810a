/// Why a set of parameters cannot make a bolt.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum LightningError {
    #[error("{name} must be a finite number, got {value}")]
    NotFinite { name: &'static str, value: f32 },
    #[error("{name} must be greater than 0, got {value}")]
    NotPositive { name: &'static str, value: f32 },
    #[error("{name} is a probability and must be in [0, 1], got {value}")]
    Probability { name: &'static str, value: f32 },
    #[error("{name} must be an angle in [0, 180] degrees, got {value}")]
    Angle { name: &'static str, value: f32 },
    #[error("the start and the end are the same point")]
    SameEnds,
    #[error("a B-spline of order {order} needs at least {order} control points, got {given}")]
    TooFewControlPoints { order: usize, given: usize },
    #[error("the B-spline order must be at least 2, got {0}")]
    Order(usize),
    #[error("{name} must be at least {min}, got {value}")]
    TooSmall {
        name: &'static str,
        min: usize,
        value: usize,
    },
    #[error("the bolt needs more than the segment budget of {budget} segments")]
    BudgetExceeded { budget: usize },
    #[error("no bolt in {attempts} attempts had between {min} and {max} branches")]
    BranchRange {
        min: usize,
        max: usize,
        attempts: usize,
    },
    #[error("the target list is empty")]
    NoTarget,
}

pub type Result<T> = std::result::Result<T, LightningError>;

pub(crate) fn finite(name: &'static str, value: f32) -> Result<f32> {
    if value.is_finite() {
        Ok(value)
    } else {
        Err(LightningError::NotFinite { name, value })
    }
}

pub(crate) fn positive(name: &'static str, value: f32) -> Result<f32> {
    finite(name, value)?;
    if value > 0.0 {
        Ok(value)
    } else {
        Err(LightningError::NotPositive { name, value })
    }
}

pub(crate) fn probability(name: &'static str, value: f32) -> Result<f32> {
    finite(name, value)?;
    if (0.0..=1.0).contains(&value) {
        Ok(value)
    } else {
        Err(LightningError::Probability { name, value })
    }
}

pub(crate) fn angle(name: &'static str, degrees: f32) -> Result<f32> {
    finite(name, degrees)?;
    if (0.0..=180.0).contains(&degrees) {
        Ok(degrees)
    } else {
        Err(LightningError::Angle {
            name,
            value: degrees,
        })
    }
}

pub(crate) fn point(name: &'static str, p: glam::Vec3) -> Result<glam::Vec3> {
    for c in p.to_array() {
        finite(name, c)?;
    }
    Ok(p)
}

/// A segment budget must allow at least one segment.
pub(crate) fn budget(budget: usize) -> Result<usize> {
    if budget == 0 {
        Err(LightningError::TooSmall {
            name: "segment budget",
            min: 1,
            value: 0,
        })
    } else {
        Ok(budget)
    }
}
