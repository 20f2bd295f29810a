//! ex3: the climbing glow, and a laser beam between two spheres while they glow.

fn main() -> std::process::ExitCode {
    frankenlab::shell::run::<frankenlab::programs::tower_show::Ex3>()
}
