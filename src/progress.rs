//! The progress bar of a run: drawn on standard error when standard error is a terminal
//! and the log (standard output) is redirected, so that the two do not interleave.
//!
//! In a parallel run only the master draws it. Under mpirun the ranks' standard output is
//! a pseudo-terminal of the launcher and their standard error a pipe to it whatever the
//! user redirected, so the rule is applied to the launcher's own descriptors (mpirun, the
//! parent process on a single machine) and the bar is written, as plain terminal escapes,
//! into the pipe that mpirun copies to its standard error.

use std::io::{IsTerminal, Write};

use indicatif::{ProgressBar, ProgressDrawTarget, ProgressStyle, TermLike};

use crate::foam::parallel;

/// The bar of a run from `start` to `end`, or `None` where none is drawn.
pub fn progress_bar(start: f64, end: f64) -> Option<ProgressBar> {
    if end <= start || parallel::rank() != 0 {
        return None;
    }
    let pb = if parallel::par_run() {
        if !launcher_draws()? {
            return None;
        }
        ProgressBar::with_draw_target(Some(1000), ProgressDrawTarget::term_like(Box::new(Pipe)))
    } else {
        if !std::io::stderr().is_terminal() || std::io::stdout().is_terminal() {
            return None;
        }
        ProgressBar::new(1000)
    };
    pb.set_style(
        ProgressStyle::with_template("{spinner} [{elapsed_precise}] {wide_bar} {msg} (ETA {eta})")
            .unwrap_or_else(|_| ProgressStyle::default_bar()),
    );
    Some(pb)
}

/// Whether the launcher (the parent process) has a terminal as standard error and not as
/// standard output; `None` if its descriptors cannot be read.
fn launcher_draws() -> Option<bool> {
    let parent = std::os::unix::process::parent_id();
    let tty = |fd: u32| -> Option<bool> {
        let target = std::fs::read_link(format!("/proc/{parent}/fd/{fd}")).ok()?;
        let t = target.to_string_lossy();
        Some(t.starts_with("/dev/pts/") || t.starts_with("/dev/tty"))
    };
    Some(tty(2)? && !tty(1)?)
}

/// Standard error as a terminal of 100 columns (a pipe to a launcher that writes it to
/// its terminal).
#[derive(Debug)]
struct Pipe;

impl Pipe {
    fn put(&self, s: &str) -> std::io::Result<()> {
        std::io::stderr().write_all(s.as_bytes())
    }
}

impl TermLike for Pipe {
    fn width(&self) -> u16 {
        100
    }
    fn move_cursor_up(&self, n: usize) -> std::io::Result<()> {
        if n > 0 {
            self.put(&format!("\x1b[{n}A"))?;
        }
        Ok(())
    }
    fn move_cursor_down(&self, n: usize) -> std::io::Result<()> {
        if n > 0 {
            self.put(&format!("\x1b[{n}B"))?;
        }
        Ok(())
    }
    fn move_cursor_right(&self, n: usize) -> std::io::Result<()> {
        if n > 0 {
            self.put(&format!("\x1b[{n}C"))?;
        }
        Ok(())
    }
    fn move_cursor_left(&self, n: usize) -> std::io::Result<()> {
        if n > 0 {
            self.put(&format!("\x1b[{n}D"))?;
        }
        Ok(())
    }
    fn write_line(&self, s: &str) -> std::io::Result<()> {
        self.put(&format!("{s}\n"))
    }
    fn write_str(&self, s: &str) -> std::io::Result<()> {
        self.put(s)
    }
    fn clear_line(&self) -> std::io::Result<()> {
        self.put("\r\x1b[2K")
    }
    fn flush(&self) -> std::io::Result<()> {
        std::io::stderr().flush()
    }
}
