//! ex1: four towers of stacked tori on a green plane, lit by three point lights.

fn main() -> std::process::ExitCode {
    frankenlab::shell::run::<frankenlab::programs::towers::Ex1>()
}
