//! Light shared in 2 x 2 quads of pixels: each lit pixel casts `light_samples` shadow
//! rays, and its light is the mean of the estimates of the pixels of its quad that lie
//! on the same surface, itself included: up to four times the samples for the cost of
//! one pixel's. The compute shader shares them the same way, in the same order.

use crate::scene::Hit;

/// Where pixel (i, j) of an image `width` wide draws its light samples from: its
/// quad's number, which seeds the samples, and its slot in the quad (0 to 3, left to
/// right, then top to bottom), which places them. Unshared, each pixel is a quad of its
/// own, in slot 0.
pub fn quad_slot(i: u32, j: u32, width: u32, shared: bool) -> (u32, u32) {
    if shared {
        (
            (j / 2) * width.div_ceil(2) + i / 2,
            (i & 1) | ((j & 1) << 1),
        )
    } else {
        (j * width + i, 0)
    }
}

/// Whether two hits are on the same smooth surface: the same primitive, facing within
/// about 25 degrees (a box's faces are not one surface).
pub fn same_surface(a: &Hit, b: &Hit) -> bool {
    a.primitive == b.primitive && a.normal.dot(b.normal) > 0.9
}

/// The mean of the light sums of `mates` (the quad's lit pixels, in slot order) that
/// share `me`'s surface, per sample: `samples` each.
pub fn shared_light<'a>(
    me: &Hit,
    mates: impl IntoIterator<Item = &'a (Hit, f32)>,
    samples: u32,
) -> f32 {
    let (sum, count) = mates
        .into_iter()
        .filter(|(hit, _)| same_surface(me, hit))
        .fold((0.0f32, 0u32), |(s, n), (_, sum)| (s + sum, n + 1));
    sum / (count.max(1) * samples) as f32
}

#[cfg(test)]
mod tests {
    use glam::Vec3;

    use super::*;

    fn hit(primitive: usize, normal: Vec3) -> Hit {
        Hit {
            t: 1.0,
            point: Vec3::ZERO,
            normal,
            albedo: Vec3::ONE,
            primitive,
        }
    }

    #[test]
    fn quads_tile_the_image() {
        assert_eq!(quad_slot(0, 0, 5, true), (0, 0));
        assert_eq!(quad_slot(1, 0, 5, true), (0, 1));
        assert_eq!(quad_slot(0, 1, 5, true), (0, 2));
        assert_eq!(quad_slot(1, 1, 5, true), (0, 3));
        assert_eq!(
            quad_slot(4, 1, 5, true),
            (2, 2),
            "the last, half-empty quad"
        );
        assert_eq!(quad_slot(0, 2, 5, true), (3, 0));
        assert_eq!(quad_slot(4, 2, 5, false), (14, 0));
    }

    #[test]
    fn light_is_shared_on_one_surface_only() {
        let ground = hit(0, Vec3::Y);
        let mates = [
            (ground, 4.0),
            (hit(0, Vec3::Y), 8.0),
            (hit(1, Vec3::Y), 100.0),
            (hit(0, Vec3::X), 100.0),
        ];
        assert_eq!(shared_light(&ground, &mates, 2), 3.0);
        assert_eq!(shared_light(&mates[2].0, &mates, 2), 50.0);
        assert_eq!(
            shared_light(&ground, Some(&mates[1]), 4),
            2.0,
            "unshared: its own"
        );
    }
}
