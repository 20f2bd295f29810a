//! bolt: prints a lightning bolt of any model as JSON, OBJ lines or glTF.

use std::process::ExitCode;

use clap::Parser;
use frankenlab::programs::bolt::{BoltArgs, run};
use frankenlab::shell::stdout::print_clap;

fn main() -> ExitCode {
    let args = match BoltArgs::try_parse() {
        Ok(args) => args,
        Err(e) => return ExitCode::from(print_clap(&e)),
    };
    frankenlab::shell::run::finish("bolt", run(&args))
}
