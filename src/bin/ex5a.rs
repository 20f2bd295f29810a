//! ex5a: a spark between two pewter spheres on pulsing blue posts, regenerated every 0.25 s.

use frankenlab::scenes::sparks::{SparkKind, SparkShow};

fn main() -> std::process::ExitCode {
    frankenlab::app::run(SparkShow::new(SparkKind::Single))
}
