//! ex2: the red glow that climbs the towers, level by level, one second each.

fn main() -> std::process::ExitCode {
    frankenlab::app::run(frankenlab::scenes::show::TowerShow::ex2())
}
