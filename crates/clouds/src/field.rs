//! The three field functions of the seed, each a profile of a = r / S (S the ball's
//! support radius) normalised so that a lone ball of radius R is, at the function's
//! default threshold, a sphere of radius R.

use serde::{Deserialize, Serialize};

#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, Serialize, Deserialize)]
#[serde(rename_all = "kebab-case")]
pub enum FieldFunction {
    /// R^2 / r^2: infinite support, cut where it falls to 1/16 of the threshold
    /// (4 R), which moves a lone ball's surface by nothing and merged ones' slightly.
    InverseSquare,
    /// Wyvill's soft object: 1 - 4/9 a^6 + 17/9 a^4 - 22/9 a^2 for a < 1, else 0.
    Wyvill,
    /// The modified Wyvill: (1 - a^2)^3 for a < 1, else 0.
    ModifiedWyvill,
}

impl FieldFunction {
    /// The threshold clouds use unless they give one.
    pub fn default_threshold(self) -> f32 {
        match self {
            Self::InverseSquare => 1.0,
            Self::Wyvill | Self::ModifiedWyvill => 0.5,
        }
    }

    /// The profile at a^2 = `a2` (0 from a = 1 on).
    pub fn profile(self, a2: f32) -> f32 {
        match self {
            Self::InverseSquare => {
                if a2 >= 1.0 {
                    0.0
                } else {
                    1.0 / (16.0 * a2.max(1e-12))
                }
            }
            Self::Wyvill => {
                if a2 >= 1.0 {
                    0.0
                } else {
                    let a4 = a2 * a2;
                    1.0 - 4.0 / 9.0 * a4 * a2 + 17.0 / 9.0 * a4 - 22.0 / 9.0 * a2
                }
            }
            Self::ModifiedWyvill => {
                if a2 >= 1.0 {
                    0.0
                } else {
                    let b = 1.0 - a2;
                    b * b * b
                }
            }
        }
    }

    /// The support radius of a ball of radius `radius`: where the profile, at the
    /// default threshold, crosses it at `radius`.
    pub fn support(self, radius: f32) -> f32 {
        radius / self.surface_fraction()
    }

    /// a0 with profile(a0^2) = default threshold.
    fn surface_fraction(self) -> f32 {
        match self {
            // R^2/r^2 = 1 at r = R; support 4R: a0 = 1/4, profile(1/16) = 1.
            Self::InverseSquare => 0.25,
            // Wyvill's polynomial is exactly 1/2 at a = 1/2.
            Self::Wyvill => 0.5,
            // (1 - a^2)^3 = 1/2.
            Self::ModifiedWyvill => (1.0 - 0.5f32.cbrt()).sqrt(),
        }
    }

    /// The field of a ball of radius `radius` at distance squared `r2` from its centre.
    pub fn value(self, radius: f32, r2: f32) -> f32 {
        let support = self.support(radius);
        self.profile(r2 / (support * support))
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_lone_ball_crosses_its_threshold_at_its_radius() {
        for f in [
            FieldFunction::InverseSquare,
            FieldFunction::Wyvill,
            FieldFunction::ModifiedWyvill,
        ] {
            let at = f.value(2.0, 4.0);
            assert!((at - f.default_threshold()).abs() < 1e-4, "{f:?}: {at}");
            assert!(f.value(2.0, 3.9) > f.default_threshold());
            assert!(f.value(2.0, 4.1) < f.default_threshold());
            assert_eq!(f.value(2.0, f.support(2.0).powi(2) * 1.01), 0.0, "{f:?}");
        }
    }
}
