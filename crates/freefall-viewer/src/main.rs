//! `freefall-viewer`: see `freefall_viewer::cli::Cli` for the flags.

use clap::Parser;
use freefall_viewer::cli::Cli;
use freefall_viewer::error::ViewerError;
use freefall_viewer::{headless, windowed};
use std::process::ExitCode;

fn run(cli: &Cli) -> Result<(), ViewerError> {
    let settings = cli.settings()?;
    if cli.headless {
        let options = cli.headless_options()?;
        let report = headless::run(settings, &options)?;
        if let Some(ms) = report.ms_per_frame {
            println!(
                "{} petals, {}x{}, MSAA {}x, {}: {:.2} ms/frame ({:.1} fps), {:?} update, CPU update {:.2} ms, GPU update {}, GPU {}",
                report.petals_drawn,
                options.size.0,
                options.size.1,
                report.msaa,
                report.adapter,
                ms,
                1000.0 / ms,
                report.update,
                report.cpu_update_ms.unwrap_or(0.0),
                report
                    .gpu_update_ms
                    .map_or("n/a".to_owned(), |g| format!("{g:.3} ms")),
                report
                    .gpu_ms
                    .map_or("n/a".to_owned(), |g| format!("{g:.2} ms"))
            );
        }
        if let Some(path) = &options.screenshot {
            eprintln!("freefall-viewer: wrote {}", path.display());
        }
        Ok(())
    } else {
        windowed::run(settings, cli.window_options()?)
    }
}

fn main() -> ExitCode {
    let cli = match Cli::try_parse() {
        Ok(cli) => cli,
        Err(e) if !e.use_stderr() => {
            // --help and --version.
            let _ = e.print();
            return ExitCode::SUCCESS;
        }
        Err(e) => {
            // One line: clap's first line, without its "error: " prefix.
            let text = e.to_string();
            let line = text.lines().next().unwrap_or("invalid arguments");
            eprintln!(
                "freefall-viewer: {} (see --help)",
                line.trim_start_matches("error: ")
            );
            return ExitCode::from(2);
        }
    };
    match run(&cli) {
        Ok(()) => ExitCode::SUCCESS,
        Err(e) => {
            eprintln!("freefall-viewer: {e}");
            ExitCode::FAILURE
        }
    }
}
