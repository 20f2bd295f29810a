//! What the bolt lights: spheres, planes and boxes with a diffuse colour.

use glam::Vec3;

/// A surface of the scene. Every kind can be a target of the paper's bolt model
/// (the point of it closest to the bolt's start is struck).
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum Primitive {
    Sphere {
        centre: Vec3,
        radius: f32,
        albedo: Vec3,
    },
    /// The points x with normal . x = offset; one-sided only in its normal.
    Plane {
        normal: Vec3,
        offset: f32,
        albedo: Vec3,
    },
    Box {
        min: Vec3,
        max: Vec3,
        albedo: Vec3,
    },
}

/// Where a ray met the scene.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Hit {
    pub t: f32,
    pub point: Vec3,
    /// Facing the ray.
    pub normal: Vec3,
    pub albedo: Vec3,
    /// Which of the scene's primitives.
    pub primitive: usize,
}

/// Rays closer than this to their origin do not hit (shadow rays start on surfaces).
pub const EPSILON: f32 = 1e-3;

impl Primitive {
    pub fn albedo(&self) -> Vec3 {
        match *self {
            Self::Sphere { albedo, .. } | Self::Plane { albedo, .. } | Self::Box { albedo, .. } => {
                albedo
            }
        }
    }

    /// The nearest t > EPSILON where `origin + t dir` meets the surface, with the
    /// outward normal there.
    pub fn intersect(&self, origin: Vec3, dir: Vec3) -> Option<(f32, Vec3)> {
        match *self {
            Self::Sphere { centre, radius, .. } => {
                let oc = origin - centre;
                let b = oc.dot(dir);
                let c = oc.dot(oc) - radius * radius;
                let disc = b * b - c;
                if disc < 0.0 {
                    return None;
                }
                let root = disc.sqrt();
                let t = if -b - root > EPSILON {
                    -b - root
                } else {
                    -b + root
                };
                (t > EPSILON).then(|| (t, (origin + dir * t - centre) / radius))
            }
            Self::Plane { normal, offset, .. } => {
                let denom = normal.dot(dir);
                if denom.abs() < 1e-9 {
                    return None;
                }
                let t = (offset - normal.dot(origin)) / denom;
                (t > EPSILON).then_some((t, normal))
            }
            Self::Box { min, max, .. } => {
                let inv = dir.recip();
                let t0 = (min - origin) * inv;
                let t1 = (max - origin) * inv;
                let near = t0.min(t1);
                let far = t0.max(t1);
                let t_near = near.max_element();
                let t_far = far.min_element();
                if t_near > t_far || t_far <= EPSILON {
                    return None;
                }
                let t = if t_near > EPSILON { t_near } else { t_far };
                let p = origin + dir * t;
                let centre = (min + max) * 0.5;
                let half = (max - min) * 0.5;
                let local = (p - centre) / half.max(Vec3::splat(1e-9));
                let a = local.abs();
                let normal = if a.x >= a.y && a.x >= a.z {
                    Vec3::X * local.x.signum()
                } else if a.y >= a.z {
                    Vec3::Y * local.y.signum()
                } else {
                    Vec3::Z * local.z.signum()
                };
                Some((t, normal))
            }
        }
    }

    /// The point of the surface closest to `p` (where a bolt from `p` strikes).
    pub fn closest_point(&self, p: Vec3) -> Vec3 {
        match *self {
            Self::Sphere { centre, radius, .. } => {
                centre + (p - centre).normalize_or(Vec3::Y) * radius
            }
            Self::Plane { normal, offset, .. } => p - normal * (normal.dot(p) - offset),
            Self::Box { min, max, .. } => {
                let inside = p.clamp(min, max);
                if inside != p {
                    return inside;
                }
                // Inside: out through the nearest face.
                let to_min = p - min;
                let to_max = max - p;
                let mut best = (to_min.x, Vec3::new(min.x, p.y, p.z));
                for (d, q) in [
                    (to_max.x, Vec3::new(max.x, p.y, p.z)),
                    (to_min.y, Vec3::new(p.x, min.y, p.z)),
                    (to_max.y, Vec3::new(p.x, max.y, p.z)),
                    (to_min.z, Vec3::new(p.x, p.y, min.z)),
                    (to_max.z, Vec3::new(p.x, p.y, max.z)),
                ] {
                    if d < best.0 {
                        best = (d, q);
                    }
                }
                best.1
            }
        }
    }
}

/// The primitives and the light that reaches everything (a dim sky).
#[derive(Clone, Debug, PartialEq)]
pub struct Scene {
    pub primitives: Vec<Primitive>,
    pub ambient: Vec3,
}

impl Scene {
    pub fn empty() -> Self {
        Self {
            primitives: Vec::new(),
            ambient: Vec3::ZERO,
        }
    }

    /// The nearest surface along the ray.
    pub fn hit(&self, origin: Vec3, dir: Vec3) -> Option<Hit> {
        let mut best: Option<Hit> = None;
        for (primitive, p) in self.primitives.iter().enumerate() {
            if let Some((t, normal)) = p.intersect(origin, dir)
                && best.is_none_or(|b| t < b.t)
            {
                let normal = if normal.dot(dir) > 0.0 {
                    -normal
                } else {
                    normal
                };
                best = Some(Hit {
                    t,
                    point: origin + dir * t,
                    normal,
                    albedo: p.albedo(),
                    primitive,
                });
            }
        }
        best
    }

    /// The paper's two-strike figure: a ground plane, two spheres and a box.
    pub fn paper() -> Self {
        let grey = Vec3::splat(0.55);
        Self {
            primitives: vec![
                Primitive::Plane {
                    normal: Vec3::Y,
                    offset: 0.0,
                    albedo: Vec3::new(0.35, 0.36, 0.4),
                },
                Primitive::Sphere {
                    centre: Vec3::new(-1.6, 0.6, 0.0),
                    radius: 0.6,
                    albedo: grey,
                },
                Primitive::Sphere {
                    centre: Vec3::new(1.5, 0.8, -0.6),
                    radius: 0.8,
                    albedo: Vec3::new(0.6, 0.5, 0.45),
                },
                Primitive::Box {
                    min: Vec3::new(-0.2, 0.0, 1.0),
                    max: Vec3::new(0.6, 0.5, 1.8),
                    albedo: Vec3::new(0.45, 0.5, 0.6),
                },
            ],
            ambient: Vec3::splat(0.02),
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn rays_hit_each_kind() {
        let s = Primitive::Sphere {
            centre: Vec3::new(0.0, 0.0, -5.0),
            radius: 1.0,
            albedo: Vec3::ONE,
        };
        let (t, n) = s.intersect(Vec3::ZERO, Vec3::NEG_Z).unwrap();
        assert!((t - 4.0).abs() < 1e-5 && (n - Vec3::Z).length() < 1e-5);
        let p = Primitive::Plane {
            normal: Vec3::Y,
            offset: 0.0,
            albedo: Vec3::ONE,
        };
        let (t, _) = p.intersect(Vec3::Y * 2.0, Vec3::NEG_Y).unwrap();
        assert!((t - 2.0).abs() < 1e-6);
        let b = Primitive::Box {
            min: Vec3::splat(-1.0),
            max: Vec3::splat(1.0),
            albedo: Vec3::ONE,
        };
        let (t, n) = b.intersect(Vec3::new(0.0, 0.0, 5.0), Vec3::NEG_Z).unwrap();
        assert!((t - 4.0).abs() < 1e-5 && n == Vec3::Z);
        assert!(b.intersect(Vec3::new(3.0, 0.0, 5.0), Vec3::NEG_Z).is_none());
    }

    #[test]
    fn closest_points_on_every_kind() {
        let above = Vec3::new(0.3, 4.0, 0.2);
        for p in Scene::paper().primitives {
            let q = p.closest_point(above);
            assert!(q.y < above.y, "{p:?}");
        }
        let b = Primitive::Box {
            min: Vec3::ZERO,
            max: Vec3::ONE,
            albedo: Vec3::ONE,
        };
        assert_eq!(
            b.closest_point(Vec3::new(0.5, 3.0, 0.5)),
            Vec3::new(0.5, 1.0, 0.5)
        );
    }
}
