//! ex5a: a spark between two spheres on pulsing posts, regenerated every 0.25 s.

fn main() -> std::process::ExitCode {
    frankenlab::shell::run::<frankenlab::programs::sparks::Ex5a>()
}
