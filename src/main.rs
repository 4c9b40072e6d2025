//! `iaca`: the IACA Studio binary. With no subcommand it opens the desktop app;
//! `plan`, `compare`, `sweep`, `merge`, `check` and `render` are headless.

#[cfg(feature = "gui")]
mod app;
mod cli;
#[cfg(feature = "gui")]
mod render;

use std::process::ExitCode;

fn main() -> ExitCode {
    match cli::run() {
        Ok(code) => code,
        Err(err) => {
            eprintln!("error: {err:#}");
            ExitCode::FAILURE
        }
    }
}
