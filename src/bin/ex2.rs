//! ex2: the towers of ex1 with a red glow that climbs them, level by level.

fn main() -> std::process::ExitCode {
    frankenlab::shell::run::<frankenlab::programs::tower_show::Ex2>()
}
