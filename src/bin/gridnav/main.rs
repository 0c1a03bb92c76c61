//! The `gridnav` command: parses flags, builds validated queries, calls the
//! library, prints and writes the results. No algorithm lives here.
//!
//! Exit status: 0 on success, 1 when `gridnav scen` finds a mismatch, 2 on
//! bad input (the error chain is printed, no output file is half-written).

mod cli;
mod commands;

use std::io::Write;
use std::process::ExitCode;

use clap::Parser;

fn main() -> ExitCode {
    let cli = cli::Cli::parse();
    match commands::run(&cli) {
        Ok((code, text)) => {
            // A closed pipe (`gridnav | head`) is not an error of ours.
            if !cli.main.quiet {
                let _ = std::io::stdout().lock().write_all(text.as_bytes());
            }
            code
        }
        Err(e) => {
            // The chain in the user's words: an operating-system error
            // without its number, a parser's without Rust type names.
            let mut message = String::new();
            for (i, cause) in e.chain().enumerate() {
                if i > 0 {
                    message.push_str(": ");
                }
                match cause.downcast_ref::<std::io::Error>() {
                    Some(io) => message.push_str(&gridnav::error::io_words(io)),
                    None => message.push_str(&cause.to_string()),
                }
                // gridnav's I/O error already says what the system said.
                if matches!(
                    cause.downcast_ref::<gridnav::Error>(),
                    Some(gridnav::Error::Io { .. })
                ) {
                    break;
                }
            }
            eprintln!("error: {}", gridnav::error::plain(&message));
            ExitCode::from(2)
        }
    }
}
