//! Shadow rays: whether a primitive meets the segment from a lit point to a point on
//! the bolt. The tests take the segment as it is, not as a direction and a distance,
//! so they need no division or square root; the compute shader's `occluded` runs the
//! same arithmetic.

use glam::Vec3;

use crate::scene::{EPSILON, Primitive, Scene};

impl Primitive {
    /// Whether the primitive meets the segment from `from` to `from + delta`.
    pub fn blocks(&self, from: Vec3, delta: Vec3) -> bool {
        match *self {
            Self::Sphere { centre, radius, .. } => {
                // With c the centre less `from`, the squared distance to the centre of
                // the point at s in [0, 1] along the segment, less r^2, is
                // f(s) = |delta|^2 s^2 - 2 t s + (|c|^2 - r^2), t = c . delta. It meets
                // the sphere when f is negative somewhere on [0, 1]: at its least
                // value |c|^2 - r^2 - t^2 / |delta|^2 when that lies inside, else at
                // an end.
                let c = centre - from;
                let w = c.dot(c) - radius * radius;
                let length2 = delta.dot(delta);
                let t = c.dot(delta);
                if t > 0.0 && t < length2 {
                    t * t > w * length2
                } else {
                    w.min(length2 - 2.0 * t + w) < 0.0
                }
            }
            Self::Plane { normal, offset, .. } => {
                // The two ends on its two sides.
                let w = normal.dot(from) - offset;
                w * (w + normal.dot(delta)) < 0.0
            }
            Self::Box { min, max, .. } => {
                // Separating axes: the box's three, and the segment's cross products
                // with them, for the segment's midpoint m and half h relative to the
                // box's centre (Ericson, Real-Time Collision Detection, 5.3.3).
                let h = delta * 0.5;
                let m = h - ((min + max) * 0.5 - from);
                let e = (max - min) * 0.5;
                let ah = h.abs();
                let apart = m.abs().cmpgt(e + ah).any()
                    || (m.y * h.z - m.z * h.y).abs() > e.y * ah.z + e.z * ah.y
                    || (m.z * h.x - m.x * h.z).abs() > e.x * ah.z + e.z * ah.x
                    || (m.x * h.y - m.y * h.x).abs() > e.x * ah.y + e.y * ah.x;
                !apart
            }
        }
    }
}

impl Scene {
    /// Whether something lies between `from` and `to`; points closer than EPSILON see
    /// each other.
    pub fn occluded(&self, from: Vec3, to: Vec3) -> bool {
        let delta = to - from;
        delta.dot(delta) > EPSILON * EPSILON
            && self.primitives.iter().any(|p| p.blocks(from, delta))
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::light::{hash, unit_float};

    fn point(seed: u32) -> Vec3 {
        let f = |k: u32| unit_float(hash(seed.wrapping_mul(3).wrapping_add(k))) * 6.0 - 3.0;
        Vec3::new(f(0), f(1), f(2))
    }

    /// The segment tests agree with the ray intersections they replace: a ray from
    /// `from` that hits before `to`. Only near-tangent segments may differ.
    #[test]
    fn segment_tests_agree_with_ray_hits() {
        let primitives = [
            Primitive::Sphere {
                centre: Vec3::new(0.3, -0.2, 0.1),
                radius: 1.1,
                albedo: Vec3::ONE,
            },
            Primitive::Plane {
                normal: Vec3::new(0.0, 0.6, 0.8),
                offset: 0.4,
                albedo: Vec3::ONE,
            },
            Primitive::Box {
                min: Vec3::new(-1.0, -0.5, -0.8),
                max: Vec3::new(0.7, 1.2, 0.4),
                albedo: Vec3::ONE,
            },
        ];
        for p in primitives {
            let (mut met, mut differ) = (0, 0);
            for i in 0..20_000u32 {
                let (from, to) = (point(2 * i), point(2 * i + 1));
                let delta = to - from;
                let distance = delta.length();
                // `intersect` skips hits within EPSILON of `from`; a `from` inside a
                // solid counts as met by both.
                let inside = match p {
                    Primitive::Sphere { centre, radius, .. } => from.distance(centre) < radius,
                    Primitive::Box { min, max, .. } => {
                        from.cmpge(min).all() && from.cmple(max).all()
                    }
                    Primitive::Plane { .. } => false,
                };
                let ray = inside
                    || p.intersect(from, delta / distance)
                        .is_some_and(|(t, _)| t < distance);
                let segment = p.blocks(from, delta);
                met += usize::from(segment);
                differ += usize::from(ray != segment);
            }
            assert!(met > 2000, "{p:?}: {met} of 20000 met");
            assert!(differ <= 4, "{p:?}: {differ} of 20000 differ");
        }
    }

    #[test]
    fn shadows() {
        let scene = Scene::paper();
        let under_sphere = Vec3::new(-1.6, 0.0, 0.0);
        assert!(scene.occluded(under_sphere + Vec3::Y * 0.001, Vec3::new(-1.6, 5.0, 0.0)));
        assert!(!scene.occluded(Vec3::new(-4.0, 0.001, 4.0), Vec3::new(-4.0, 5.0, 4.0)));
        let q = Vec3::new(0.2, 0.6, 1.4);
        assert!(
            !scene.occluded(q, q + Vec3::splat(EPSILON * 0.5)),
            "too close to block"
        );
    }
}
