//! The `h2hev` binary: parse, run, map errors to exit codes.
//!
//! Exit codes: 0 success; 1 a study finished but some missions failed (see
//! its failures.csv); 2 an error in an input file, a parameter or a run;
//! 64 a usage error (the command line itself: unknown option, bad value).

mod cli;
mod commands;

use clap::Parser;
use std::process::ExitCode;

/// Exit code of a command line clap refuses (sysexits' EX_USAGE).
const USAGE_ERROR: u8 = 64;

fn main() -> ExitCode {
    let cli = match cli::Cli::try_parse() {
        Ok(cli) => cli,
        Err(e) if !e.use_stderr() => {
            // --help and --version: print them and succeed.
            let _ = e.print();
            return ExitCode::SUCCESS;
        }
        Err(e) => {
            let _ = e.print();
            return ExitCode::from(USAGE_ERROR);
        }
    };
    match commands::run(cli) {
        Ok(code) => code,
        Err(e) => {
            eprintln!("error: {e:#}");
            ExitCode::from(2)
        }
    }
}
