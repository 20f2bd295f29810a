//! Which screen tiles may see the scene. A tile that no primitive can cover and no
//! segment reaches is black to the last pixel (nothing hit, no channel, no glow), and
//! the GPU renderer fills it without shading it.

use glam::Vec3;

use crate::camera::Basis;
use crate::scene::{Primitive, Scene};
use crate::segments::TraceSegment;
use crate::tiles::{TILE, tile_range};

/// For each 16 x 16 tile of a `width` x `height` image seen from `eye`, row by row
/// (as `bin` lists them), whether a ray through one of its pixels may hit a primitive
/// of `scene`. A sphere, and a box by the sphere around it, is boxed on screen the way
/// a segment's reach is (`bin`'s margins included); a plane is seen from a tile when
/// a ray through one of the tile's corners, a pixel beyond its edge, heads towards it
/// (the rays of a tile span a convex cone, and how fast a ray nears the plane is
/// linear across it), or from everywhere when the eye lies on it.
pub fn seen_tiles(scene: &Scene, eye: Vec3, basis: &Basis, width: u32, height: u32) -> Vec<bool> {
    let tiles = (width.div_ceil(TILE), height.div_ceil(TILE));
    let mut seen = vec![false; (tiles.0 * tiles.1) as usize];
    let mut mark = |(x0, y0, x1, y1): (u32, u32, u32, u32)| {
        for ty in y0..=y1 {
            for tx in x0..=x1 {
                seen[(ty * tiles.0 + tx) as usize] = true;
            }
        }
    };
    for p in &scene.primitives {
        let bounds = match *p {
            Primitive::Sphere { centre, radius, .. } => Some((centre, radius)),
            Primitive::Box { min, max, .. } => {
                Some(((min + max) * 0.5, (max - min).length() * 0.5))
            }
            Primitive::Plane { normal, offset, .. } => {
                for ty in 0..tiles.1 {
                    for tx in 0..tiles.0 {
                        if sees_plane(normal, offset, eye, basis, (width, height), (tx, ty)) {
                            mark((tx, ty, tx, ty));
                        }
                    }
                }
                None
            }
        };
        if let Some((centre, radius)) = bounds {
            let sphere = TraceSegment {
                a: centre,
                b: centre,
                w: radius,
                reach: radius,
            };
            if let Some(range) = tile_range(&sphere, eye, basis, width, height, tiles, TILE) {
                mark(range);
            }
        }
    }
    seen
}

/// Whether a ray through tile (tx, ty) of a `width` x `height` image may hit the plane of
/// `normal` and `offset`.
fn sees_plane(
    normal: Vec3,
    offset: f32,
    eye: Vec3,
    basis: &Basis,
    (width, height): (u32, u32),
    (tx, ty): (u32, u32),
) -> bool {
    let side = normal.dot(eye) - offset;
    if side == 0.0 {
        return true;
    }
    let edges = |t: u32| [(t * TILE) as f32 - 1.0, ((t + 1) * TILE) as f32 + 1.0];
    edges(tx).into_iter().any(|u| {
        edges(ty)
            .into_iter()
            .any(|v| side * normal.dot(basis.through(u, v, width, height)) < 0.0)
    })
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::camera::Camera;

    /// Every pixel that hits a primitive lies in a seen tile, and from the paper's
    /// camera over a quarter of the tiles are sky.
    #[test]
    fn every_hit_is_in_a_seen_tile() {
        let scene = Scene::paper();
        for (eye, target) in [
            (Vec3::new(0.0, 2.4, 8.5), Vec3::new(0.0, 1.9, 0.0)),
            (Vec3::new(-0.2, 1.6, 3.2), Vec3::new(-1.5, 0.4, 0.0)),
            (Vec3::new(0.3, 0.05, 2.0), Vec3::new(0.0, 0.6, 0.0)),
            (Vec3::new(0.0, -2.0, 6.0), Vec3::new(0.0, 1.0, 0.0)),
        ] {
            let camera = Camera {
                eye,
                target,
                up: Vec3::Y,
                fovy_deg: 45.0,
            };
            let basis = camera.basis().unwrap();
            let (width, height) = (150, 110);
            let seen = seen_tiles(&scene, eye, &basis, width, height);
            let tiles_x = width.div_ceil(TILE);
            for j in 0..height {
                for i in 0..width {
                    if scene.hit(eye, basis.ray(i, j, width, height)).is_some() {
                        let tile = (j / TILE * tiles_x + i / TILE) as usize;
                        assert!(seen[tile], "pixel ({i}, {j}) from {eye}");
                    }
                }
            }
            if eye.z > 8.0 {
                let sky = seen.iter().filter(|s| !**s).count();
                assert!(
                    sky * 4 > seen.len(),
                    "the paper's sky: {sky} of {}",
                    seen.len()
                );
            }
        }
    }
}
