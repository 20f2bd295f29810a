//! raytrace: lightning bolts rendered as the Atkinson-Chamberlain paper does.

use std::process::ExitCode;

use clap::Parser;
use frankenlab::programs::raytrace::{RaytraceArgs, run};
use frankenlab::shell::stdout::print_clap;

fn main() -> ExitCode {
    let args = match RaytraceArgs::try_parse() {
        Ok(args) => args,
        Err(e) => return ExitCode::from(print_clap(&e)),
    };
    frankenlab::shell::signals::install();
    frankenlab::shell::run::finish("raytrace", run(&args))
}
