//! ex4: the climbing glow, and two laser beams at every level while it glows.

fn main() -> std::process::ExitCode {
    frankenlab::shell::run::<frankenlab::programs::tower_show::Ex4>()
}
