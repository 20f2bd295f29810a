//! The command-line face of the dielectric breakdown model (`bolt --model dbm`):
//! the grid, eta, the solver, and the scene's target, obstacles and attractors.

use clap::ValueEnum;
use glam::Vec3;
use lightning::dbm::{Attractor, DbmParams, Shape, Solver, Start};

#[derive(Clone, Copy, Debug, PartialEq, Eq, ValueEnum)]
pub enum SolverName {
    /// Fast simulation of Laplacian growth: point charges, no solve
    Fslg,
    /// Conjugate gradients on the grid, every --solve-every steps
    Laplace,
}

/// `bolt --model dbm`'s own options.
#[derive(clap::Args, Clone, Debug, PartialEq)]
pub struct DbmFlags {
    /// dbm: cells along the grid's longest side (4 to 256; 128 with the Laplace solve)
    #[arg(long, value_name = "N", default_value_t = DbmParams::default().grid)]
    pub grid: u32,
    /// dbm: the growth exponent (0 to 10; higher is straighter)
    #[arg(long, value_name = "E", default_value_t = DbmParams::default().eta, allow_hyphen_values = true)]
    pub eta: f32,
    /// dbm: what the bolt strikes: `ground` or `ground:Y`, `point:X,Y,Z`,
    /// `sphere:X,Y,Z,R` or `box:X0,Y0,Z0,X1,Y1,Z1`
    #[arg(long, value_name = "SHAPE", default_value = "ground", value_parser = shape, allow_hyphen_values = true)]
    pub target: Shape,
    /// dbm: a solid the bolt grows around: sphere:X,Y,Z,R or box:X0,Y0,Z0,X1,Y1,Z1;
    /// repeatable
    #[arg(long = "obstacle", value_name = "SHAPE", value_parser = shape, allow_hyphen_values = true)]
    pub obstacles: Vec<Shape>,
    /// dbm: a point of raised potential, `X,Y,Z`, `X,Y,Z,STRENGTH` or
    /// `X,Y,Z,STRENGTH,RADIUS` (strength 1.5 and radius 0.1 unless given); repeatable
    #[arg(long = "attractor", value_name = "X,Y,Z[,S[,R]]", value_parser = attractor, allow_hyphen_values = true)]
    pub attractors: Vec<Attractor>,
    /// dbm: how the potential is found
    #[arg(long, value_enum, default_value_t = SolverName::Fslg)]
    pub solver: SolverName,
    /// dbm, laplace: growth steps between solves
    #[arg(long, value_name = "N", default_value_t = DbmParams::default().solve_every,
          value_parser = clap::value_parser!(u32).range(1..=10_000))]
    pub solve_every: u32,
}

fn numbers(text: &str) -> Result<Vec<f32>, String> {
    text.split(',')
        .map(|p| {
            p.trim()
                .parse::<f32>()
                .map_err(|_| format!("expected a number, got {p:?}"))
        })
        .collect()
}

/// `ground`, `ground:Y`, `point:X,Y,Z`, `sphere:X,Y,Z,R` or `box:X0,Y0,Z0,X1,Y1,Z1`.
pub fn shape(text: &str) -> Result<Shape, String> {
    let (kind, rest) = text.split_once(':').unwrap_or((text, ""));
    let v = if rest.is_empty() {
        Vec::new()
    } else {
        numbers(rest)?
    };
    let at = |k: usize| Vec3::new(v[k], v[k + 1], v[k + 2]);
    match (kind, v.len()) {
        ("ground", 0) => Ok(Shape::Ground { y: 0.0 }),
        ("ground", 1) => Ok(Shape::Ground { y: v[0] }),
        ("point", 3) => Ok(Shape::Point { at: at(0) }),
        ("sphere", 4) => Ok(Shape::Sphere {
            centre: at(0),
            radius: v[3],
        }),
        ("box", 6) => Ok(Shape::Box {
            min: at(0).min(at(3)),
            max: at(0).max(at(3)),
        }),
        _ => Err(format!(
            "expected ground[:Y], point:X,Y,Z, sphere:X,Y,Z,R or box:X0,Y0,Z0,X1,Y1,Z1, got {text:?}"
        )),
    }
}

fn attractor(text: &str) -> Result<Attractor, String> {
    let v = numbers(text)?;
    if !(3..=5).contains(&v.len()) {
        return Err(format!("expected X,Y,Z[,STRENGTH[,RADIUS]], got {text:?}"));
    }
    Ok(Attractor {
        at: Vec3::new(v[0], v[1], v[2]),
        strength: v.get(3).copied().unwrap_or(1.5),
        radius: v.get(4).copied().unwrap_or(0.1),
    })
}

impl DbmFlags {
    /// The model's parameters, from `start` (the default's unless given) with the
    /// main channel's `radius`.
    pub fn params(&self, start: Option<Vec3>, radius: Option<f32>) -> DbmParams {
        let d = DbmParams::default();
        DbmParams {
            start: start.map_or(d.start.clone(), Start::Point),
            target: self.target.clone(),
            obstacles: self.obstacles.clone(),
            attractors: self.attractors.clone(),
            grid: self.grid,
            eta: self.eta,
            solver: match self.solver {
                SolverName::Fslg => Solver::Fslg,
                SolverName::Laplace => Solver::Laplace,
            },
            solve_every: self.solve_every,
            radius: radius.unwrap_or(d.radius),
            ..d
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn shapes_parse_and_bad_ones_say_what_is_expected() {
        assert_eq!(shape("ground").unwrap(), Shape::Ground { y: 0.0 });
        assert_eq!(shape("ground:-1").unwrap(), Shape::Ground { y: -1.0 });
        assert_eq!(
            shape("box:1,1,1,0,0,0").unwrap(),
            Shape::Box {
                min: Vec3::ZERO,
                max: Vec3::ONE
            }
        );
        assert!(matches!(
            shape("sphere:0,1,0,0.5").unwrap(),
            Shape::Sphere { .. }
        ));
        for bad in ["cone:1", "sphere:1,2,3", "point:a,b,c", "box:1"] {
            assert!(shape(bad).unwrap_err().contains("expected"), "{bad}");
        }
        assert_eq!(attractor("1,2,3").unwrap().strength, 1.5);
        assert!(attractor("1,2").is_err());
    }
}
