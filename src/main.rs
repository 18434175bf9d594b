//! The `cutfold` command line: argument parsing and dispatch only. Each
//! command lives in `src/cli/`; everything it computes comes from the
//! library.

mod cli;

use clap::Parser;
use std::process::ExitCode;

fn main() -> ExitCode {
    match cli::args::Cli::try_parse() {
        Ok(c) => cli::run(c.command),
        Err(e) => {
            // Help and version go to stdout with status 0; usage errors to
            // stderr with the input-error status.
            let code = if e.use_stderr() {
                cli::exit::INPUT
            } else {
                cli::exit::OK
            };
            let _ = e.print();
            ExitCode::from(code)
        }
    }
}
