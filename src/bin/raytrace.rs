//! raytrace: lightning bolts rendered as the Atkinson-Chamberlain paper does.

use std::process::ExitCode;

use clap::Parser;
use frankenlab::programs::raytrace::{BadInput, RaytraceArgs, run};
use frankenlab::shell::stdout::{StdoutClosed, print_clap};

fn main() -> ExitCode {
    let args = match RaytraceArgs::try_parse() {
        Ok(args) => args,
        Err(e) => return ExitCode::from(print_clap(&e)),
    };
    frankenlab::shell::signals::install();
    match run(&args) {
        Ok(()) => ExitCode::SUCCESS,
        Err(e) if e.is::<StdoutClosed>() => ExitCode::SUCCESS,
        Err(e) => {
            frankenlab::shell::stdout::note(format_args!("raytrace: error: {e:#}"));
            let bad = e.is::<BadInput>() || e.is::<frankenlab::shell::context::EnvError>();
            let interrupted = e.is::<frankenlab::shell::signals::Interrupted>();
            ExitCode::from(if bad {
                2
            } else if interrupted {
                130
            } else {
                1
            })
        }
    }
}
