//! ex1: four towers of stacked tori on a green plane, lit by three point lights.

fn main() -> std::process::ExitCode {
    frankenlab::app::run(frankenlab::scenes::towers::Towers)
}
