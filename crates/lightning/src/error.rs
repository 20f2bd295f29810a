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
    #[error("{name} must be at most {max}, got {value}")]
    TooLarge {
        name: &'static str,
        max: f32,
        value: f32,
    },
    #[error("{name} must be at most {max}, got {value}")]
    TooMany {
        name: &'static str,
        max: usize,
        value: usize,
    },
    #[error("the branch range's minimum {min} is above its maximum {max}")]
    BranchRangeOrder { min: usize, max: usize },
    #[error("the bolt came out with a non-finite coordinate (parameters too extreme)")]
    NonFiniteGeometry,
    #[error("a colour component must be a number from 0 to {max}, got {value}")]
    Color { max: f32, value: f32 },
    #[error("{what} is outside the grid's box")]
    DbmOutside { what: &'static str },
    #[error("{0}")]
    DbmStart(String),
    #[error("the target cannot be reached: obstacles wall it off from the start")]
    DbmUnreachable,
    #[error("the pattern grew to {cells} cells without reaching the target")]
    DbmCap { cells: usize },
}

/// The largest coordinate, length or radius a bolt's parameters may have: the
/// geometry (squared distances included) then stays finite in f32.
pub const MAX_MAGNITUDE: f32 = 1.0e6;

/// The largest segment budget: a bolt of this many segments takes about 0.8 GB.
pub const MAX_BUDGET: usize = 20_000_000;

pub type Result<T> = std::result::Result<T, LightningError>;

pub(crate) fn finite(name: &'static str, value: f32) -> Result<f32> {
    if value.is_finite() {
        Ok(value)
    } else {
        Err(LightningError::NotFinite { name, value })
    }
}

/// A length or radius: greater than 0, at most `MAX_MAGNITUDE`.
pub(crate) fn positive(name: &'static str, value: f32) -> Result<f32> {
    finite(name, value)?;
    if value <= 0.0 {
        Err(LightningError::NotPositive { name, value })
    } else if value > MAX_MAGNITUDE {
        Err(LightningError::TooLarge {
            name,
            max: MAX_MAGNITUDE,
            value,
        })
    } else {
        Ok(value)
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

/// A point with finite coordinates of at most `MAX_MAGNITUDE`.
pub(crate) fn point(name: &'static str, p: glam::Vec3) -> Result<glam::Vec3> {
    for c in p.to_array() {
        finite(name, c)?;
        if c.abs() > MAX_MAGNITUDE {
            return Err(LightningError::TooLarge {
                name,
                max: MAX_MAGNITUDE,
                value: c,
            });
        }
    }
    Ok(p)
}

/// A segment budget allows at least one segment and at most `MAX_BUDGET`.
pub(crate) fn budget(budget: usize) -> Result<usize> {
    if budget == 0 {
        Err(LightningError::TooSmall {
            name: "segment budget",
            min: 1,
            value: 0,
        })
    } else if budget > MAX_BUDGET {
        Err(LightningError::TooMany {
            name: "segment budget",
            max: MAX_BUDGET,
            value: budget,
        })
    } else {
        Ok(budget)
    }
}

/// A branch range `MIN,MAX` has MIN <= MAX (checked before any attempt).
pub(crate) fn branch_range(range: Option<(usize, usize)>) -> Result<()> {
    match range {
        Some((min, max)) if min > max => Err(LightningError::BranchRangeOrder { min, max }),
        _ => Ok(()),
    }
}
