//! Meshing figures for docs/PERFORMANCE.md, in one run: a grown cloud of about 1,000
//! balls on a 128-cell grid meshed from scratch, then one ball added (incremental
//! re-meshing of the chunks it touches), and marching-cubes throughput.
//!
//! `cargo bench -p clouds --bench remesh`

use std::time::Instant;

use clouds::{Cloud, FieldFunction, GrowthParams, Mesher, Metaball, grow};
use glam::Vec3;

fn median(mut v: Vec<f64>) -> f64 {
    v.sort_by(f64::total_cmp);
    v[v.len() / 2]
}

fn main() {
    let mut cloud = Cloud::new(FieldFunction::Wyvill);
    cloud.grid = 128;
    cloud.seed = 3;
    for k in 0..8 {
        let a = k as f32 * 0.8;
        cloud.balls.push(Metaball {
            center: Vec3::new(a.cos() * 1.8, (k % 2) as f32 * 0.6, a.sin() * 1.2),
            radius: 1.0,
        });
    }
    let params = GrowthParams {
        share: 0.02,
        factor: 0.5,
    };
    let mut round = 0;
    while cloud.balls.len() < 1000 {
        let mesher = Mesher::new(&cloud).unwrap();
        cloud
            .balls
            .extend(grow(&cloud, &mesher.mesh(), params, round));
        round += 1;
    }
    let mut full = Vec::new();
    let mut cells = 0u64;
    let mut triangles = 0usize;
    for _ in 0..5 {
        let started = Instant::now();
        let mesher = Mesher::new(&cloud).unwrap();
        let mesh = mesher.mesh();
        full.push(started.elapsed().as_secs_f64() * 1000.0);
        triangles = mesh.triangle_count();
        let (lo, hi) = cloud.bounds();
        let extent = (hi - lo) / mesher.cell();
        cells = (extent.x as u64 + 2) * (extent.y as u64 + 2) * (extent.z as u64 + 2);
    }
    let mut mesher = Mesher::new(&cloud).unwrap();
    let mut one = Vec::new();
    let mut chunks = 0;
    for k in 0..9 {
        let ball = Metaball {
            center: cloud.balls[k * 37].center,
            radius: 0.3,
        };
        let started = Instant::now();
        chunks = mesher.add(&[ball]).unwrap();
        let _mesh = mesher.mesh();
        one.push(started.elapsed().as_secs_f64() * 1000.0);
    }
    let full_ms = median(full);
    println!(
        "cloud: {} balls, grid {} cells along the longest side, {} triangles",
        cloud.balls.len(),
        cloud.grid,
        triangles
    );
    println!("| measure | ms (median) |\n|---|---|");
    println!("| full mesh (field, marching cubes, mesh assembly), all cores | {full_ms:.1} |");
    println!(
        "| one ball added: {chunks} chunks re-meshed, then the whole mesh assembled | {:.1} |",
        median(one)
    );
    println!(
        "\nthroughput: {:.1} M cells/s, {:.2} M triangles/s (full mesh, all cores)",
        cells as f64 / full_ms / 1000.0,
        triangles as f64 / full_ms / 1000.0
    );
}
