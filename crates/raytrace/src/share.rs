//! Light shared among neighbours (`shared_light`): each lit pixel casts its own
//! `light_samples` shadow rays, and its light is the mean of the estimates of the
//! pixels of the 3 x 3 window around it that see the same surface, itself included: up
//! to nine times the samples for the cost of one pixel's, the noise smoothed over three
//! pixels. A sliding window, so the grain keeps no grid. The compute shader's second
//! pass shares them the same way, in the same order.

use glam::Vec3;

use crate::scene::{Hit, Primitive, Scene};

/// The surface `hit` lies on, as a number: its primitive and, on a box, which face (a
/// box's faces are not one smooth surface). Pixels share light only on one surface.
pub fn surface_key(scene: &Scene, hit: &Hit) -> u32 {
    let face = match scene.primitives[hit.primitive] {
        Primitive::Box { .. } => face(hit.normal),
        Primitive::Sphere { .. } | Primitive::Plane { .. } => 0,
    };
    hit.primitive as u32 * 8 + face
}

/// The face of a box whose normal is `n`: its axis times 2, plus 1 facing +.
fn face(n: Vec3) -> u32 {
    let a = n.abs();
    let (axis, c) = if a.x >= a.y && a.x >= a.z {
        (0, n.x)
    } else if a.y >= a.z {
        (1, n.y)
    } else {
        (2, n.z)
    };
    axis * 2 + u32::from(c > 0.0)
}

/// The mean light sum per sample at pixel (i, j) of an image `width` x `height` whose
/// pixels' surfaces and sums are `lit` (`None` where a pixel sees no surface): over the
/// window's pixels on the surface `key`, rows top to bottom, each left to right.
pub fn shared_mean(
    lit: &[Option<(u32, f32)>],
    (width, height): (u32, u32),
    (i, j): (u32, u32),
    key: u32,
    samples: u32,
) -> f32 {
    let (mut sum, mut count) = (0.0f32, 0u32);
    for y in j.saturating_sub(1)..(j + 2).min(height) {
        for x in i.saturating_sub(1)..(i + 2).min(width) {
            if let Some((k, s)) = lit[(y * width + x) as usize]
                && k == key
            {
                sum += s;
                count += 1;
            }
        }
    }
    sum / (count.max(1) * samples) as f32
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn box_faces_are_surfaces_of_their_own() {
        assert_eq!(face(Vec3::X), 1);
        assert_eq!(face(Vec3::NEG_X), 0);
        assert_eq!(face(Vec3::new(0.1, -0.9, 0.2)), 2);
        assert_eq!(face(Vec3::Z), 5);
    }

    #[test]
    fn light_is_shared_on_one_surface_within_the_window() {
        // 4 x 3 pixels: surface 8 everywhere but (1, 0), which is surface 16, and
        // (3, 2), which sees nothing.
        let mut lit: Vec<Option<(u32, f32)>> = (0..12).map(|n| Some((8, n as f32))).collect();
        lit[1] = Some((16, 100.0));
        lit[11] = None;
        // Around (0, 0): (0, 0), (0, 1) and (1, 1) on surface 8: (0 + 4 + 5) / 3.
        assert_eq!(shared_mean(&lit, (4, 3), (0, 0), 8, 1), 3.0);
        assert_eq!(shared_mean(&lit, (4, 3), (1, 0), 16, 2), 50.0);
        // Around (2, 1): (2, 0), (3, 0), (1, 1), (2, 1), (3, 1), (1, 2), (2, 2).
        assert_eq!(shared_mean(&lit, (4, 3), (2, 1), 8, 1), 42.0 / 7.0);
    }
}
