//! Meshing figures for docs/PERFORMANCE.md, in one run: a grown cloud of about 1,000
//! balls on a 128-cell grid meshed from scratch, then one ball added (incremental
//! re-meshing of the chunks it touches), and marching-cubes throughput on one core
//! beside the `fast-surface-nets` crate on the same field.
//!
//! Then the hostile tester's growth round (issue 27): 3,000 random balls of radius 0.5
//! in a 40-unit cube on a 300-cell grid, one round, against meshing its result from
//! scratch.
//!
//! `cargo bench -p clouds --features bench --bench remesh`

use std::time::Instant;

use clouds::{Changes, Cloud, FieldFunction, GrowthParams, Mesher, Metaball, Progress, grow};
use fast_surface_nets::ndshape::{RuntimeShape, Shape};
use fast_surface_nets::{SurfaceNetsBuffer, surface_nets};
use glam::Vec3;

fn median(mut v: Vec<f64>) -> f64 {
    v.sort_by(f64::total_cmp);
    v[v.len() / 2]
}

fn ms(started: Instant) -> f64 {
    started.elapsed().as_secs_f64() * 1000.0
}

fn grown_cloud() -> Cloud {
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
            .extend(grow(&cloud, &mesher.mesh(), params, round, &Progress::new()).unwrap());
        round += 1;
    }
    cloud
}

/// 3,000 balls of radius 0.5 at seeded random places in a 40-unit cube, grid 300.
fn scattered_cloud() -> Cloud {
    let mut cloud = Cloud::new(FieldFunction::Wyvill);
    cloud.grid = 300;
    cloud.seed = 11;
    let mut state = 0x2545_F491_4F6C_DD1Du64;
    let mut unit = || {
        state ^= state << 13;
        state ^= state >> 7;
        state ^= state << 17;
        (state >> 40) as f32 / (1u64 << 24) as f32
    };
    for _ in 0..3000 {
        let center = Vec3::new(unit(), unit(), unit()) * 40.0 - Vec3::splat(20.0);
        cloud.balls.push(Metaball {
            center,
            radius: 0.5,
        });
    }
    cloud
}

const ROUNDS: usize = 3;

/// One growth round on the scattered cloud (the new balls found and added) against
/// meshing the result from scratch, side by side.
fn growth_round() {
    let cloud = scattered_cloud();
    let params = GrowthParams {
        share: 0.015,
        factor: 0.5,
    };
    let (mut rounds, mut scratch, mut ratios, mut grown) = (Vec::new(), Vec::new(), Vec::new(), 0);
    for _ in 0..ROUNDS {
        let mut mesher = Mesher::new(&cloud).unwrap();
        let started = Instant::now();
        let balls = grow(mesher.cloud(), &mesher.mesh(), params, 1, &Progress::new()).unwrap();
        mesher = mesher.with_added(&balls, &Progress::new()).unwrap();
        let _ = mesher.mesh();
        rounds.push(ms(started));
        grown = mesher.cloud().balls.len();
        let started = Instant::now();
        let _ = Mesher::new(mesher.cloud()).unwrap().mesh();
        scratch.push(ms(started));
        ratios.push(rounds[rounds.len() - 1] / scratch[scratch.len() - 1]);
    }
    println!(
        "\nGrowth round on {} scattered balls (grid {}) giving {grown}:\n\n| measure | ms (median) |\n|---|---|",
        cloud.balls.len(),
        cloud.grid
    );
    println!(
        "| the round: mesh, new balls, added | {:.0} |",
        median(rounds)
    );
    println!(
        "| its result meshed from scratch | {:.0} |",
        median(scratch)
    );
    println!(
        "\nRound against scratch: {:.2} (the median of 3 side-by-side pairs' ratios)",
        median(ratios)
    );
}

fn main() {
    growth_round();
    let cloud = grown_cloud();
    let mut full = Vec::new();
    let mut triangles = 0;
    for _ in 0..9 {
        let started = Instant::now();
        let mesher = Mesher::new(&cloud).unwrap();
        let mesh = mesher.mesh();
        full.push(ms(started));
        triangles = mesh.triangle_count();
    }

    // One ball added: the field where it reaches, marching cubes on the chunks it
    // touches, and those chunks' parts of the mesh (what storm uploads); then, for
    // comparison, the whole mesh assembled as one.
    let mut mesher = Mesher::new(&cloud).unwrap();
    mesher.take_changes();
    let (mut parts, mut whole, mut chunks) = (Vec::new(), Vec::new(), 0);
    for k in 0..15 {
        let ball = Metaball {
            center: cloud.balls[k * 37].center,
            radius: 0.3,
        };
        let started = Instant::now();
        mesher.add(&[ball]).unwrap();
        let Changes::Chunks(changed) = mesher.take_changes() else {
            panic!("one ball inside the grid keeps the grid");
        };
        let meshes: Vec<_> = changed.iter().map(|&c| mesher.chunk_mesh(c)).collect();
        parts.push(ms(started));
        chunks = meshes.len();
        let started = Instant::now();
        let _mesh = mesher.mesh();
        whole.push(ms(started));
    }

    // Throughput on one core, on the same sampled field: our marching cubes (every
    // chunk re-meshed, then the mesh assembled) against fast-surface-nets.
    let one_core = rayon::ThreadPoolBuilder::new()
        .num_threads(1)
        .build()
        .unwrap();
    let mut mesher = Mesher::new(&cloud).unwrap();
    let (ours, theirs, ratio, their_triangles) = one_core.install(|| {
        let (mut ours, mut theirs, mut ratios) = (Vec::new(), Vec::new(), Vec::new());
        let threshold = mesher.threshold();
        let (values, dims) = mesher.field();
        let sdf: Vec<f32> = values.iter().map(|v| threshold - v).collect();
        let shape = RuntimeShape::<u32, 3>::new(dims);
        assert_eq!(shape.linearize([1, 0, 0]), 1, "x fastest, as ours");
        let mut buffer = SurfaceNetsBuffer::default();
        // Interleaved, so that the machine's slow spells hit both alike.
        for _ in 0..15 {
            let started = Instant::now();
            surface_nets(&sdf, &shape, [0; 3], dims.map(|d| d - 1), &mut buffer);
            theirs.push(ms(started));
            let started = Instant::now();
            mesher.set_threshold(threshold).unwrap();
            let _mesh = mesher.mesh();
            ours.push(ms(started));
            ratios.push(theirs[theirs.len() - 1] / ours[ours.len() - 1]);
        }
        (
            median(ours),
            median(theirs),
            median(ratios),
            buffer.indices.len() / 3,
        )
    });
    let (_, dims) = mesher.field();
    let cells: u64 = dims.iter().map(|&d| u64::from(d - 1)).product();

    let full_ms = median(full);
    println!(
        "cloud: {} balls, grid {} cells along the longest side ({dims:?} points), {triangles} triangles",
        cloud.balls.len(),
        cloud.grid,
    );
    println!("| measure | ms (median) |\n|---|---|");
    println!("| full mesh (field, marching cubes, mesh assembly), all cores | {full_ms:.1} |");
    println!(
        "| one ball added: field, marching cubes and the parts of the {chunks} chunks it touches | {:.2} |",
        median(parts)
    );
    println!(
        "| then the whole mesh assembled as one (OBJ export, growth) | {:.1} |",
        median(whole)
    );
    println!(
        "\nOne core, the same field of {cells} cells:\n\n| mesher | ms (median) | M cells/s | M triangles/s | triangles |\n|---|---|---|---|---|"
    );
    for (name, t, tris) in [
        ("marching cubes (clouds)", ours, triangles),
        (
            "surface nets (fast-surface-nets 0.2)",
            theirs,
            their_triangles,
        ),
    ] {
        println!(
            "| {name} | {t:.1} | {:.1} | {:.2} | {tris} |",
            cells as f64 / t / 1000.0,
            tris as f64 / t / 1000.0
        );
    }
    println!(
        "\nOurs against theirs, speed: {ratio:.2} (the median of the 15 side-by-side pairs' ratios)"
    );
}
