//! `freefall`: classify objects, integrate ODE models, synthesize trajectories and wind,
//! and build / inspect / verify segment databases. Run `freefall --help`.
//!
//! Every error is one line on stderr and a non-zero exit status; nothing panics on bad input.
//! Standard output is written through `output::with_stdout`: a failed write is an error, a
//! broken pipe ends quietly with status 141.

use clap::{Parser, Subcommand};
use std::io::IsTerminal;
use std::process::ExitCode;

mod bake;
mod body_flags;
mod classify;
mod db;
mod ode;
mod output;
mod synth;
mod wind;

/// The error type of every subcommand: printed as one line, exit status 1.
pub type CliResult = Result<(), Box<dyn std::error::Error>>;

#[derive(Parser)]
#[command(
    name = "freefall",
    version,
    about = "Realistic free fall of light objects: physics, synthesis, wind and the segment database"
)]
struct Cli {
    #[command(subcommand)]
    command: Command,
}

#[derive(Subcommand)]
enum Command {
    /// Dimensionless numbers (U, Re, I*, Fr) and the primitive motion of an object in a fluid.
    Classify(classify::Args),
    /// Integrate one of the 2D ODE models with RK4 and print one row per step.
    Ode(ode::Args),
    /// Synthesize a fall trajectory and print one row per frame.
    Synth(synth::Args),
    /// Synthesize a 1/f^β wind field (1D time series, 2D or 3D grid).
    Wind(wind::Args),
    /// Build, inspect and verify segment databases.
    Db(db::Args),
    /// Bake synthesized falls or a recorded petal storm into glTF, CSV or JSON.
    Bake(bake::Args),
}

/// A clap error as one line: its first line without the "error: " prefix, then its tips
/// ("to pass '-1' as a value, use '-- -1'"), then where to read more.
fn one_line(e: &clap::Error) -> String {
    let text = e.render().to_string();
    // The first paragraph is the message, continued on indented lines (the missing
    // arguments of "the following required arguments were not provided:").
    let mut out = text
        .split("\n\n")
        .next()
        .unwrap_or("invalid arguments")
        .lines()
        .map(str::trim)
        .filter(|l| !l.is_empty() && !l.starts_with("tip: "))
        .collect::<Vec<_>>()
        .join(" ")
        .trim_start_matches("error: ")
        .to_string();
    for tip in text.lines().filter_map(|l| l.trim().strip_prefix("tip: ")) {
        out.push_str("; ");
        out.push_str(tip);
    }
    // `--seed -1`: clap takes a negative number for a flag; the real cause is the sign.
    if e.kind() == clap::error::ErrorKind::UnknownArgument {
        if let Some(clap::error::ContextValue::String(arg)) =
            e.get(clap::error::ContextKind::InvalidArg)
        {
            if arg.starts_with('-') && arg.parse::<f64>().is_ok() {
                out.push_str(
                    "; a negative number is not a value of the flag before it (that flag \
                     takes only numbers >= 0)",
                );
            }
        }
    }
    out.push_str(" (see --help)");
    out
}

/// On SIGINT, SIGTERM and SIGHUP: remove the temporary files of the writes in progress
/// (a `db build` or `bake` output), then exit with status 130. Without it the signal's
/// default action would leave a `.NAME.XXXXXX.tmp` of up to tens of MB behind.
fn handle_termination() {
    // An error here (a handler already set) leaves the default action: nothing to report.
    let _ = ctrlc::set_handler(|| {
        freefall_db::atomic_write::remove_temporaries();
        std::process::exit(freefall_db::stdio::INTERRUPTED_EXIT);
    });
}

fn main() -> ExitCode {
    output::take_stdout();
    handle_termination();
    let cli = match Cli::try_parse() {
        Ok(cli) => cli,
        Err(e) if !e.use_stderr() => {
            // --help and --version are not errors, but they are output: /dev/full or a
            // closed standard output is a failure, not a silent success.
            let text = if std::io::stdout().is_terminal() {
                e.render().ansi().to_string()
            } else {
                e.render().to_string()
            };
            return match output::with_stdout(|o| o.write_all(text.as_bytes())) {
                Ok(()) => ExitCode::SUCCESS,
                Err(e) => freefall_db::stdio::stdout_failure("freefall: error", &e),
            };
        }
        Err(e) => {
            output::say(&format!("freefall: error: {}", one_line(&e)));
            return ExitCode::from(2);
        }
    };
    let result = match cli.command {
        Command::Classify(a) => classify::run(a),
        Command::Ode(a) => ode::run(a),
        Command::Synth(a) => synth::run(a),
        Command::Wind(a) => wind::run(a),
        Command::Db(a) => db::run(a),
        Command::Bake(a) => bake::run(a),
    };
    match result {
        Ok(()) => ExitCode::SUCCESS,
        Err(e) => {
            if let Some(e) = e.downcast_ref::<output::StdoutError>() {
                return freefall_db::stdio::stdout_failure("freefall: error", e);
            }
            output::say(&format!("freefall: error: {e}"));
            ExitCode::FAILURE
        }
    }
}
