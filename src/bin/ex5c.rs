//! ex5c: the branching spark on and off for random times in [0.25, 0.5] s, regenerated every 0.2 s while on.

use frankenlab::scenes::sparks::{SparkKind, SparkShow};

fn main() -> std::process::ExitCode {
    frankenlab::app::run(SparkShow::new(SparkKind::Blinking))
}
