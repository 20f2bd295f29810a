//! The dielectric breakdown model's costs, one core: FSLG and the Laplace solve side
//! by side on the same scene, and how time and memory grow with the grid.
//!
//! `cargo bench -p lightning --bench dbm` (the Laplace solve at 128 cells takes a few
//! minutes; `-- --quick` leaves it out)
//!
//! The scene: a cloud-to-ground strike from (0, 4, 0) with a sphere of radius 0.6 at
//! (0, 2, 0) in its way, eta 3 (2,100 to 2,800 pattern cells at 128 cells), and at
//! 128 cells eta 3.5 as well (about 1,500).

use std::time::Instant;

use glam::Vec3;
use lightning::dbm::{DbmParams, Shape, Solver, dbm};

fn scene(grid: u32, solver: Solver, solve_every: u32) -> DbmParams {
    scene_at(grid, 3.0, solver, solve_every)
}

fn scene_at(grid: u32, eta: f32, solver: Solver, solve_every: u32) -> DbmParams {
    DbmParams {
        obstacles: vec![Shape::Sphere {
            centre: Vec3::new(0.0, 2.0, 0.0),
            radius: 0.6,
        }],
        grid,
        eta,
        solver,
        solve_every,
        ..DbmParams::default()
    }
}

/// The process's peak resident memory so far, in MiB (Linux).
fn peak_mib() -> f64 {
    std::fs::read_to_string("/proc/self/status")
        .ok()
        .and_then(|s| {
            s.lines()
                .find(|l| l.starts_with("VmHWM:"))
                .and_then(|l| l.split_whitespace().nth(1)?.parse::<f64>().ok())
        })
        .map_or(f64::NAN, |kib| kib / 1024.0)
}

fn median(mut v: Vec<f64>) -> f64 {
    v.sort_by(f64::total_cmp);
    v[v.len() / 2]
}

/// Runs `params` for `seeds`, printing each and returning the median time (s) and
/// the median pattern cells.
fn run(label: &str, params: &DbmParams, seeds: u64) -> (f64, f64) {
    let mut times = Vec::new();
    let mut cells = Vec::new();
    for seed in 0..seeds {
        let started = Instant::now();
        let grown = dbm(params, seed).expect("the bench scene grows");
        let s = started.elapsed().as_secs_f64();
        let iterations: usize = grown.solves.iter().sum();
        println!(
            "{label} seed {seed}: {s:.3} s, {} cells, {} segments, grid {:?}, {} solves ({iterations} iterations), peak {:.0} MiB",
            grown.cells,
            grown.bolt.segments.len(),
            grown.dims,
            grown.solves.len(),
            peak_mib()
        );
        times.push(s);
        cells.push(grown.cells as f64);
    }
    (median(times), median(cells))
}

fn main() {
    let quick = std::env::args().any(|a| a == "--quick");
    let mut summary = Vec::new();
    for grid in [32, 64, 128, 256] {
        let seeds = if grid == 256 { 3 } else { 5 };
        let (t, c) = run(
            &format!("fslg {grid}"),
            &scene(grid, Solver::Fslg, 8),
            seeds,
        );
        summary.push(format!("fslg {grid}: median {t:.3} s, median {c:.0} cells"));
    }
    // The workload: about 1,500 pattern cells at 128 cells (eta 3.5 and 4 grow
    // about that many on this scene).
    for eta in [3.5, 4.0] {
        let (t, c) = run(
            &format!("fslg 128 eta {eta}"),
            &scene_at(128, eta, Solver::Fslg, 8),
            5,
        );
        summary.push(format!(
            "fslg 128 eta {eta}: median {t:.3} s, median {c:.0} cells"
        ));
    }
    for grid in [32, 64] {
        let (t, c) = run(
            &format!("laplace {grid}"),
            &scene(grid, Solver::Laplace, 8),
            3,
        );
        let (f, fc) = run(
            &format!("fslg {grid} (paired)"),
            &scene(grid, Solver::Fslg, 8),
            3,
        );
        summary.push(format!(
            "grid {grid}: laplace (every 8 steps) {t:.3} s, {c:.0} cells; fslg {f:.3} s, {fc:.0} cells; laplace / fslg {:.0}x",
            t / f
        ));
    }
    if !quick {
        let (t, c) = run("laplace 128", &scene(128, Solver::Laplace, 32), 1);
        let (f, fc) = run("fslg 128 (paired)", &scene(128, Solver::Fslg, 8), 1);
        summary.push(format!(
            "grid 128: laplace (every 32 steps) {t:.1} s, {c:.0} cells; fslg {f:.3} s, {fc:.0} cells; laplace / fslg {:.0}x",
            t / f
        ));
    }
    println!("\nsummary");
    for line in summary {
        println!("{line}");
    }
}
