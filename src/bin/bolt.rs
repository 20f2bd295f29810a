//! bolt: prints a lightning bolt of any model as JSON or OBJ lines.

use std::io::Write;
use std::process::ExitCode;

use clap::Parser;
use frankenlab::programs::bolt::BoltArgs;
use frankenlab::shell::stdout::print_clap;

fn main() -> ExitCode {
    let args = match BoltArgs::try_parse() {
        Ok(args) => args,
        Err(e) => return ExitCode::from(print_clap(&e)),
    };
    let text = match args.text() {
        Ok(text) => text,
        Err(e) => {
            frankenlab::shell::stdout::note(format_args!("bolt: {e}"));
            return ExitCode::from(2);
        }
    };
    match std::io::stdout().lock().write_all(text.as_bytes()) {
        Ok(()) => ExitCode::SUCCESS,
        Err(e) if e.kind() == std::io::ErrorKind::BrokenPipe => ExitCode::SUCCESS,
        Err(e) => {
            frankenlab::shell::stdout::note(format_args!("bolt: writing the bolt: {e}"));
            ExitCode::from(1)
        }
    }
}
