//! bolt: prints a lightning bolt of any model as JSON or OBJ lines.

use std::io::Write;
use std::process::ExitCode;

use frankenlab::bolt_cli::{Request, USAGE, run};

fn main() -> ExitCode {
    let args: Vec<String> = std::env::args().skip(1).collect();
    match run(&args) {
        Ok(Request::Help) => {
            println!("{USAGE}");
            ExitCode::SUCCESS
        }
        Ok(Request::Bolt { text }) => match std::io::stdout().lock().write_all(text.as_bytes()) {
            Ok(()) => ExitCode::SUCCESS,
            Err(e) => {
                eprintln!("bolt: writing the bolt: {e}");
                ExitCode::from(1)
            }
        },
        Err(message) => {
            eprintln!("bolt: {message}\n\n{USAGE}");
            ExitCode::from(2)
        }
    }
}
