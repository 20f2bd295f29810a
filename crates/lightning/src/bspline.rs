//! Open uniform B-splines in 3-D: order k (degree k - 1), a clamped knot vector so
//! the curve starts at the first control point and ends at the last.

use glam::Vec3;

use crate::{LightningError, Result};

#[derive(Clone, Debug, PartialEq)]
pub struct BSpline {
    pub control: Vec<Vec3>,
    pub order: usize,
}

impl BSpline {
    pub fn new(control: Vec<Vec3>, order: usize) -> Result<Self> {
        if order < 2 {
            return Err(LightningError::Order(order));
        }
        if control.len() < order {
            return Err(LightningError::TooFewControlPoints {
                order,
                given: control.len(),
            });
        }
        for p in &control {
            crate::error::point("control point", *p)?;
        }
        Ok(Self { control, order })
    }

    fn knots(&self) -> Vec<f32> {
        let (n, k) = (self.control.len(), self.order);
        let interior = n - k;
        (0..n + k)
            .map(|i| {
                if i < k {
                    0.0
                } else if i >= n {
                    1.0
                } else {
                    (i - k + 1) as f32 / (interior + 1) as f32
                }
            })
            .collect()
    }

    /// The point at parameter `u` in [0, 1] (de Boor's algorithm).
    pub fn point(&self, u: f32) -> Vec3 {
        let (n, k) = (self.control.len(), self.order);
        let knots = self.knots();
        let u = u.clamp(0.0, 1.0);
        let span = if u >= 1.0 {
            n - 1
        } else {
            (k - 1..n).rfind(|&i| knots[i] <= u).unwrap_or(k - 1)
        };
        let mut d: Vec<Vec3> = (0..k).map(|j| self.control[span + 1 - k + j]).collect();
        for r in 1..k {
            for j in (r..k).rev() {
                let i = span + 1 - k + j;
                let denominator = knots[i + k - r] - knots[i];
                let alpha = if denominator > 0.0 {
                    (u - knots[i]) / denominator
                } else {
                    0.0
                };
                d[j] = d[j - 1] * (1.0 - alpha) + d[j] * alpha;
            }
        }
        d[k - 1]
    }

    /// `resolution + 1` points evenly spaced in the parameter, ends included.
    pub fn sample(&self, resolution: usize) -> Vec<Vec3> {
        let steps = resolution.max(1);
        (0..=steps)
            .map(|i| self.point(i as f32 / steps as f32))
            .collect()
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn clamped_ends_and_straight_lines() {
        let s = BSpline::new(
            vec![
                Vec3::ZERO,
                Vec3::new(1.0, 1.0, 0.0),
                Vec3::new(2.0, 0.0, 1.0),
                Vec3::new(3.0, 2.0, 2.0),
            ],
            3,
        )
        .unwrap();
        assert!(s.point(0.0).abs_diff_eq(Vec3::ZERO, 1e-6));
        assert!(s.point(1.0).abs_diff_eq(Vec3::new(3.0, 2.0, 2.0), 1e-6));
        let line =
            BSpline::new(vec![Vec3::ZERO, Vec3::X, Vec3::X * 2.0, Vec3::X * 3.0], 4).unwrap();
        for p in line.sample(10) {
            assert!(p.y.abs() < 1e-6 && p.z.abs() < 1e-6);
        }
    }

    #[test]
    fn order_two_is_the_control_polygon() {
        let s = BSpline::new(vec![Vec3::ZERO, Vec3::Y, Vec3::new(1.0, 1.0, 0.0)], 2).unwrap();
        assert!(s.point(0.5).abs_diff_eq(Vec3::Y, 1e-6));
    }

    #[test]
    fn bad_splines() {
        assert_eq!(
            BSpline::new(vec![Vec3::ZERO; 2], 3),
            Err(LightningError::TooFewControlPoints { order: 3, given: 2 })
        );
        assert_eq!(
            BSpline::new(vec![Vec3::ZERO; 4], 1),
            Err(LightningError::Order(1))
        );
    }
}
