//! ex5b: the branching spark, regenerated every 0.25 s.

use frankenlab::scenes::sparks::{SparkKind, SparkShow};

fn main() -> std::process::ExitCode {
    frankenlab::app::run(SparkShow::new(SparkKind::Branching))
}
