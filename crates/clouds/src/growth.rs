//! Growth rounds, as the seed describes them: on a random share of the mesh's
//! triangles, a smaller metaball at a random point of the triangle. Seeded: the same
//! cloud, mesh, parameters and round give the same balls.

use rand::{RngExt, SeedableRng};

use crate::cloud::{Cloud, Metaball};
use crate::mesh::CloudMesh;

#[derive(Clone, Copy, Debug, PartialEq)]
pub struct GrowthParams {
    /// The share of triangles that grow a ball, 0 to 1.
    pub share: f32,
    /// A new ball's radius is this times the radius of the ball nearest to it (below 1).
    pub factor: f32,
}

impl Default for GrowthParams {
    fn default() -> Self {
        Self {
            share: 0.02,
            factor: 0.6,
        }
    }
}

/// The balls growth round `round` adds to `cloud` whose mesh is `mesh`.
pub fn grow(cloud: &Cloud, mesh: &CloudMesh, params: GrowthParams, round: u64) -> Vec<Metaball> {
    let mut rng =
        rand_pcg::Pcg64Mcg::seed_from_u64(cloud.seed ^ round.wrapping_mul(0x9E37_79B9_7F4A_7C15));
    let mut added = Vec::new();
    for t in 0..mesh.triangle_count() {
        if rng.random::<f32>() >= params.share {
            continue;
        }
        let [a, b, c] = mesh.triangle(t);
        let (u, v): (f32, f32) = (rng.random(), rng.random());
        let su = u.sqrt();
        let point = a * (1.0 - su) + b * (su * (1.0 - v)) + c * (su * v);
        let nearest = cloud
            .balls
            .iter()
            .min_by(|p, q| {
                let d = |m: &Metaball| (m.center - point).length() - m.radius;
                d(p).total_cmp(&d(q))
            })
            .map_or(1.0, |m| m.radius);
        added.push(Metaball {
            center: point,
            radius: nearest * params.factor,
        });
    }
    added
}
