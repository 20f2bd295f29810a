//! ex5b: a branching spark between the spheres, regenerated every 0.25 s.

fn main() -> std::process::ExitCode {
    frankenlab::shell::run::<frankenlab::programs::sparks::Ex5b>()
}
