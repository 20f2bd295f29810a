//! storm: metaball clouds grown by repeated marching cubes (cloud mode).

fn main() -> std::process::ExitCode {
    frankenlab::shell::run::<frankenlab::programs::storm::Storm>()
}
