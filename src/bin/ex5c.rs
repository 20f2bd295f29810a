//! ex5c: the branching spark switching on and off at random.

fn main() -> std::process::ExitCode {
    frankenlab::shell::run::<frankenlab::programs::sparks::Ex5c>()
}
