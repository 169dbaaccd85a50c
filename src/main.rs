//! The `hitch` command line. Each capability of the library is a subcommand;
//! subcommands live in `src/cli/<name>.rs`, one file each.
#![forbid(unsafe_code)]

mod cli;

use clap::Parser;
use std::io::ErrorKind;
use std::process::ExitCode;

/// What a failed write to standard output means for the process: a closed
/// pipe (`hitch … | head`) ends the program quietly with success, as Unix
/// tools do; any other failure (a full disk) is a one-line error.
fn output_failure(kind: Option<ErrorKind>, text: &str) -> ExitCode {
    if kind == Some(ErrorKind::BrokenPipe) || text.contains("Broken pipe") {
        return ExitCode::SUCCESS;
    }
    eprintln!("error: writing the output: {text}");
    ExitCode::FAILURE
}

fn main() -> ExitCode {
    // `println!` panics when standard output fails; turn that panic into
    // the quiet exit or the one-line error above instead of a backtrace.
    let default_hook = std::panic::take_hook();
    std::panic::set_hook(Box::new(move |info| {
        let payload = info.payload();
        let msg = payload
            .downcast_ref::<String>()
            .map(String::as_str)
            .or_else(|| payload.downcast_ref::<&str>().copied())
            .unwrap_or("");
        if let Some(rest) = msg.strip_prefix("failed printing to stdout: ") {
            let code = output_failure(None, rest);
            std::process::exit(if code == ExitCode::SUCCESS { 0 } else { 1 });
        }
        default_hook(info);
    }));
    let args = cli::Cli::parse();
    match cli::run(args) {
        Ok(()) => ExitCode::SUCCESS,
        Err(e) => {
            if let Some(io) = e.chain().find_map(|c| c.downcast_ref::<std::io::Error>())
                && io.kind() == ErrorKind::BrokenPipe
            {
                return output_failure(Some(io.kind()), &io.to_string());
            }
            eprintln!("error: {e:#}");
            ExitCode::FAILURE
        }
    }
}
