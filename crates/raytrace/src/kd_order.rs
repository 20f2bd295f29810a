//! The light pool's order: a k-d tree's leaves, left to right. Each half of the points
//! (split at the median along the longest axis of their box), then each half of each
//! half, and so on, lies together in the order, so every aligned run whose length is
//! the pool's size over a power of two is a compact cell of space. A pixel's light
//! samples are stratified over equal runs of the pool (`LightSampler::index`), and
//! strata that are compact in space hold points whose light differs little, where
//! runs along the bolt's segment order jump from the main channel to a branch.

use glam::Vec3;

/// Puts `points` in k-d order (deterministically: ties keep no particular order, but
/// the same input always gives the same output).
pub fn kd_order(points: &mut [Vec3]) {
    if points.len() < 2 {
        return;
    }
    let (lo, hi) = points.iter().fold(
        (Vec3::splat(f32::INFINITY), Vec3::splat(f32::NEG_INFINITY)),
        |(lo, hi), p| (lo.min(*p), hi.max(*p)),
    );
    let extent = hi - lo;
    let axis = if extent.x >= extent.y && extent.x >= extent.z {
        0
    } else if extent.y >= extent.z {
        1
    } else {
        2
    };
    let mid = points.len() / 2;
    points.select_nth_unstable_by(mid, |a, b| a[axis].total_cmp(&b[axis]));
    let (left, right) = points.split_at_mut(mid);
    kd_order(left);
    kd_order(right);
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn points_on_a_line_come_in_order_along_it() {
        let mut points: Vec<Vec3> = [5, 1, 7, 0, 3, 6, 2, 4]
            .map(|x| Vec3::new(x as f32, 0.5 * x as f32, 0.0))
            .to_vec();
        kd_order(&mut points);
        let xs: Vec<f32> = points.iter().map(|p| p.x).collect();
        assert_eq!(xs, [0.0, 1.0, 2.0, 3.0, 4.0, 5.0, 6.0, 7.0]);
    }

    #[test]
    fn each_half_is_a_cell_of_its_own() {
        // Two clusters far apart along z, interleaved in the input, each spread along
        // x: the first half of the order is one cluster, the second the other.
        let clusters = || -> Vec<Vec3> {
            (0..64)
                .map(|i| Vec3::new((i / 2) as f32 * 0.01, 0.0, (i % 2) as f32 * 10.0))
                .collect()
        };
        let mut points = clusters();
        kd_order(&mut points);
        assert!(points[..32].iter().all(|p| p.z == 0.0));
        assert!(points[32..].iter().all(|p| p.z == 10.0));
        let mut again = clusters();
        kd_order(&mut again);
        assert_eq!(points, again, "deterministic");
    }
}
