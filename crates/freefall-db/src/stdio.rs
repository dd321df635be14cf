//! Standard output and error of the project's two binaries, `freefall` and
//! `freefall-viewer`: every write error is reported, none is a panic, and a closed
//! standard output is an error rather than a silent success. Here, in the crate that does
//! the project's file I/O (beside [`crate::atomic_write`]), so both binaries share one copy;
//! std only.

use std::io::{self, Write};
use std::process::ExitCode;

/// Exit status after a broken pipe: what a shell reports for a process ended by SIGPIPE
/// (128 + 13), the quiet end of `freefall … | head` that Unix tools have.
pub const BROKEN_PIPE_EXIT: u8 = 141;

/// Exit status after SIGINT, SIGTERM or SIGHUP (128 + SIGINT), once the temporaries of the
/// writes in progress are removed ([`crate::atomic_write::remove_temporaries`]).
pub const INTERRUPTED_EXIT: i32 = 130;

/// A failure to write to standard output. `main` ends quietly on a broken pipe (the reader
/// went away, as with `| head`) and reports anything else as an error.
#[derive(Debug)]
pub struct StdoutError(pub io::Error);

impl std::fmt::Display for StdoutError {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        write!(f, "cannot write to standard output: {}", self.0)
    }
}

impl std::error::Error for StdoutError {
    fn source(&self) -> Option<&(dyn std::error::Error + 'static)> {
        Some(&self.0)
    }
}

impl StdoutError {
    /// True when the reader closed the pipe.
    pub fn is_broken_pipe(&self) -> bool {
        self.0.kind() == io::ErrorKind::BrokenPipe
    }
}

/// Standard output as the process received it, taken by [`take_stdout`] before anything
/// else is opened: `None` when descriptor 1 was closed.
#[cfg(unix)]
static STDOUT: std::sync::OnceLock<Option<std::fs::File>> = std::sync::OnceLock::new();

/// Takes hold of standard output. Call first thing in `main`: Rust's `io::stdout` silently
/// discards writes when descriptor 1 is closed, and a file opened later could even be
/// given descriptor 1; a duplicate taken now reports every write error instead.
pub fn take_stdout() {
    #[cfg(unix)]
    {
        use std::os::fd::AsFd;
        let file = io::stdout()
            .as_fd()
            .try_clone_to_owned()
            .ok()
            .map(std::fs::File::from)
            .filter(|_| !reopened_by_the_runtime());
        let _ = STDOUT.set(file);
    }
}

/// True when descriptor 1 is the `/dev/null` that Rust's runtime opens (read-write) in
/// place of a closed standard output before `main`; a shell's `>/dev/null` opens it
/// write-only. Linux only (it reads `/proc/self`); elsewhere false.
#[cfg(unix)]
fn reopened_by_the_runtime() -> bool {
    let is_null = std::fs::read_link("/proc/self/fd/1")
        .is_ok_and(|target| target == std::path::Path::new("/dev/null"));
    if !is_null {
        return false;
    }
    let Ok(info) = std::fs::read_to_string("/proc/self/fdinfo/1") else {
        return false;
    };
    info.lines()
        .find_map(|l| l.strip_prefix("flags:"))
        .and_then(|f| u32::from_str_radix(f.trim(), 8).ok())
        .is_some_and(|flags| flags & 0o3 == 0o2)
}

/// Runs `f` with a buffered writer onto standard output and flushes it; every write error
/// (a full disk, a closed descriptor, a broken pipe) is returned, none is ignored.
pub fn with_stdout(f: impl FnOnce(&mut dyn Write) -> io::Result<()>) -> Result<(), StdoutError> {
    #[cfg(unix)]
    {
        let file = STDOUT
            .get()
            .ok_or_else(|| io::Error::other("standard output was not taken at start"))
            .and_then(|f| {
                f.as_ref().ok_or_else(|| {
                    io::Error::new(io::ErrorKind::NotConnected, "standard output is closed")
                })
            })
            .map_err(StdoutError)?;
        let mut out = io::BufWriter::new(file);
        f(&mut out).and_then(|()| out.flush()).map_err(StdoutError)
    }
    #[cfg(not(unix))]
    {
        let stdout = io::stdout();
        let mut out = io::BufWriter::new(stdout.lock());
        f(&mut out).and_then(|()| out.flush()).map_err(StdoutError)
    }
}

/// Writes one line to standard error. A failure there (a full disk, a closed descriptor)
/// cannot be reported anywhere, so it is ignored, never a panic as with `eprintln!`; the
/// exit status still tells what happened.
///
/// Control characters in `line` (from a file name, or a string read from a file) are
/// escaped, so the message stays one line and cannot drive the terminal.
pub fn say(line: &str) {
    let line = printable(line);
    let mut err = io::stderr().lock();
    let _ = writeln!(err, "{line}").and_then(|()| err.flush());
}

/// `text` with its control characters escaped (`\u{1b}`, `\r`, `\n`), so a string from a
/// file (or a file name) cannot move the cursor, recolour the terminal or forge a line.
pub fn printable(text: &str) -> String {
    text.chars()
        .map(|c| {
            if c.is_control() {
                c.escape_default().to_string()
            } else {
                c.to_string()
            }
        })
        .collect()
}

/// The exit status of a failed write to standard output: [`BROKEN_PIPE_EXIT`] quietly when
/// the reader went away, else failure, with `"{prefix}: {e}"` on standard error.
pub fn stdout_failure(prefix: &str, e: &StdoutError) -> ExitCode {
    if e.is_broken_pipe() {
        return ExitCode::from(BROKEN_PIPE_EXIT);
    }
    say(&format!("{prefix}: {e}"));
    ExitCode::FAILURE
}
