//! ex3: the glow, and a laser beam between two random spheres each frame while they glow.

fn main() -> std::process::ExitCode {
    frankenlab::app::run(frankenlab::scenes::show::TowerShow::ex3())
}
