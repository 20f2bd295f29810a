//! The shapes a DBM scene is made of: targets, obstacles and start regions.

use glam::Vec3;

/// A metaball field (the clouds crate's modified Wyvill profile, kept here so that
/// the lightning crate needs no other): the inside is where the sum reaches
/// `threshold`.
#[derive(Clone, Debug, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
pub struct Field {
    /// Ball centres and radii.
    pub balls: Vec<(Vec3, f32)>,
    pub threshold: f32,
}

impl Field {
    /// The modified Wyvill field: sum over balls of (1 - (d/r)^2)^3 within each ball's
    /// radius.
    pub fn value(&self, p: Vec3) -> f32 {
        self.balls
            .iter()
            .map(|&(c, r)| {
                let q = p.distance_squared(c) / (r * r);
                if q < 1.0 { (1.0 - q).powi(3) } else { 0.0 }
            })
            .sum()
    }

    /// A lower bound of the distance from `p` to the inside, from the nearest ball
    /// (0 inside).
    pub fn distance(&self, p: Vec3) -> f32 {
        if self.value(p) >= self.threshold {
            return 0.0;
        }
        self.balls
            .iter()
            .map(|&(c, r)| (p.distance(c) - r).max(0.0))
            .fold(f32::INFINITY, f32::min)
    }

    /// The mean ball radius (the field's size scale).
    fn scale(&self) -> f32 {
        let n = self.balls.len().max(1) as f32;
        self.balls.iter().map(|b| b.1).sum::<f32>() / n
    }
}

/// A solid: what a bolt strikes, never enters, or starts inside.
#[derive(Clone, Debug, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
#[cfg_attr(feature = "serde", serde(rename_all = "lowercase"))]
pub enum Shape {
    /// Everything at or below the height `y`: the ground.
    Ground {
        y: f32,
    },
    Sphere {
        centre: Vec3,
        radius: f32,
    },
    /// An axis-aligned box.
    Box {
        min: Vec3,
        max: Vec3,
    },
    /// One point (a target only).
    Point {
        at: Vec3,
    },
    /// A metaball field's inside.
    Field(Field),
}

impl Shape {
    /// The distance from `p` to the solid (0 inside); for a field, a lower bound.
    pub fn distance(&self, p: Vec3) -> f32 {
        match self {
            Self::Ground { y } => (p.y - y).max(0.0),
            Self::Sphere { centre, radius } => (p.distance(*centre) - radius).max(0.0),
            Self::Box { min, max } => (p.clamp(*min, *max) - p).length(),
            Self::Point { at } => p.distance(*at),
            Self::Field(f) => f.distance(p),
        }
    }

    /// Whether `p` is inside (a point has no inside).
    pub fn contains(&self, p: Vec3) -> bool {
        match self {
            Self::Field(f) => f.value(p) >= f.threshold,
            Self::Point { .. } => false,
            _ => self.distance(p) == 0.0,
        }
    }

    /// The point of the solid nearest `p` (on its surface when `p` is outside; for a
    /// field, a step towards the nearest ball).
    pub fn closest_point(&self, p: Vec3) -> Vec3 {
        match self {
            Self::Ground { y } => Vec3::new(p.x, p.y.min(*y), p.z),
            Self::Sphere { centre, radius } => {
                let d = p - *centre;
                if d.length() <= *radius {
                    p
                } else {
                    *centre + d.normalize_or_zero() * *radius
                }
            }
            Self::Box { min, max } => p.clamp(*min, *max),
            Self::Point { at } => *at,
            Self::Field(f) => {
                let distance = f.distance(p);
                let nearest = f
                    .balls
                    .iter()
                    .min_by(|a, b| (p.distance(a.0) - a.1).total_cmp(&(p.distance(b.0) - b.1)))
                    .map_or(p, |b| b.0);
                p + (nearest - p).normalize_or_zero() * distance
            }
        }
    }

    /// The potential this shape, held at 1, makes at `p` on its own: 1 on and in it,
    /// falling off as an isolated conductor's does, s / (s + d) with s its size (exact
    /// for a sphere, R / |p - c|). The ground is 1 everywhere: its pull comes from the
    /// pattern's images in it (see `fslg`).
    pub fn potential(&self, p: Vec3, cell: f32) -> f32 {
        let size = match self {
            Self::Ground { .. } => return 1.0,
            Self::Sphere { radius, .. } => *radius,
            Self::Box { min, max } => 0.5 * (*max - *min).min_element(),
            Self::Point { .. } => cell,
            Self::Field(f) => f.scale(),
        }
        .max(cell);
        size / (size + self.distance(p))
    }

    /// The bounds of a finite solid (`None` for the ground).
    pub fn bounds(&self) -> Option<(Vec3, Vec3)> {
        match self {
            Self::Ground { .. } => None,
            Self::Sphere { centre, radius } => Some((
                *centre - Vec3::splat(*radius),
                *centre + Vec3::splat(*radius),
            )),
            Self::Box { min, max } => Some((*min, *max)),
            Self::Point { at } => Some((*at, *at)),
            Self::Field(f) => f.balls.iter().fold(None, |acc, &(c, r)| {
                let (lo, hi) = (c - Vec3::splat(r), c + Vec3::splat(r));
                Some(acc.map_or((lo, hi), |(a, b): (Vec3, Vec3)| (a.min(lo), b.max(hi))))
            }),
        }
    }

    /// Every number finite, every size positive.
    pub(crate) fn check(&self, what: &'static str) -> crate::Result<()> {
        use crate::error::{finite, positive};
        let point = |p: Vec3| -> crate::Result<()> {
            for c in p.to_array() {
                finite(what, c)?;
            }
            Ok(())
        };
        match self {
            Self::Ground { y } => {
                finite(what, *y)?;
            }
            Self::Sphere { centre, radius } => {
                point(*centre)?;
                positive("a sphere's radius", *radius)?;
            }
            Self::Box { min, max } => {
                point(*min)?;
                point(*max)?;
                positive("a box's shortest side", (*max - *min).min_element())?;
            }
            Self::Point { at } => point(*at)?,
            Self::Field(f) => {
                if f.balls.is_empty() {
                    return Err(crate::LightningError::NoTarget);
                }
                for &(c, r) in &f.balls {
                    point(c)?;
                    positive("a field ball's radius", r)?;
                }
                positive("a field's threshold", f.threshold)?;
            }
        }
        Ok(())
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn distances_and_insides() {
        let s = Shape::Sphere {
            centre: Vec3::ZERO,
            radius: 1.0,
        };
        assert_eq!(s.distance(Vec3::new(3.0, 0.0, 0.0)), 2.0);
        assert!(s.contains(Vec3::new(0.5, 0.0, 0.0)));
        assert!((s.potential(Vec3::new(2.0, 0.0, 0.0), 0.1) - 0.5).abs() < 1e-6);
        let b = Shape::Box {
            min: Vec3::ZERO,
            max: Vec3::ONE,
        };
        assert_eq!(b.distance(Vec3::new(0.5, 3.0, 0.5)), 2.0);
        assert_eq!(
            b.closest_point(Vec3::new(0.5, 3.0, 0.5)),
            Vec3::new(0.5, 1.0, 0.5)
        );
        let g = Shape::Ground { y: -1.0 };
        assert!(g.contains(Vec3::new(5.0, -2.0, 0.0)));
        assert_eq!(g.potential(Vec3::new(0.0, 9.0, 0.0), 0.1), 1.0);
        let f = Shape::Field(Field {
            balls: vec![(Vec3::ZERO, 1.0)],
            threshold: 0.5,
        });
        assert!(f.contains(Vec3::ZERO));
        assert!(!f.contains(Vec3::new(0.9, 0.0, 0.0)));
        assert!(f.distance(Vec3::new(3.0, 0.0, 0.0)) > 1.9);
        assert!(!Shape::Point { at: Vec3::ZERO }.contains(Vec3::ZERO));
    }
}
