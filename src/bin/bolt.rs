//! bolt: prints a lightning bolt of any model as JSON, OBJ lines or glTF.

use std::io::{IsTerminal, Write};
use std::process::ExitCode;

use clap::Parser;
use frankenlab::programs::bolt::BoltArgs;
use frankenlab::shell::stdout::{note, print_clap};

fn main() -> ExitCode {
    let args = match BoltArgs::try_parse() {
        Ok(args) => args,
        Err(e) => return ExitCode::from(print_clap(&e)),
    };
    let binary = args.format().is_ok_and(|f| f.is_binary());
    if binary && args.out.is_none() && std::io::stdout().is_terminal() {
        note(format_args!(
            "bolt: binary glTF is not written to a terminal: redirect stdout or give --out FILE"
        ));
        return ExitCode::from(2);
    }
    let bytes = match args.output() {
        Ok(bytes) => bytes,
        Err(e) => {
            note(format_args!("bolt: {e}"));
            return ExitCode::from(2);
        }
    };
    let written = match &args.out {
        Some(path) => frankenlab::shell::files::write_bytes(path, &bytes),
        None => std::io::stdout()
            .lock()
            .write_all(&bytes)
            .map_err(anyhow::Error::from),
    };
    match written {
        Ok(()) => ExitCode::SUCCESS,
        Err(e)
            if e.downcast_ref::<std::io::Error>()
                .is_some_and(|e| e.kind() == std::io::ErrorKind::BrokenPipe) =>
        {
            ExitCode::SUCCESS
        }
        Err(e) => {
            note(format_args!("bolt: writing the bolt: {e:#}"));
            ExitCode::from(1)
        }
    }
}
