//! Progress on stderr for work that takes more than about a second, drawn
//! only when stderr is a terminal (never in pipes, logs or tests).

use std::io::IsTerminal;
use std::ops::{ControlFlow, Range};
use std::time::Duration;

use indicatif::{ProgressBar, ProgressStyle};
use surface::smooth::Progress;

/// Pieces a batch is cut into, so that the bar can move.
const PIECES: usize = 64;
/// The smallest piece: enough points for every thread to get many chunks.
const MIN_PIECE: usize = 32_768;

fn visible() -> bool {
    std::io::stderr().is_terminal()
}

/// A spinner with a message, shown after a short delay; `None` when hidden.
pub(crate) struct Phase(Option<ProgressBar>);

impl Phase {
    pub(crate) fn start(message: &str) -> Self {
        if !visible() {
            return Self(None);
        }
        let bar = ProgressBar::new_spinner();
        bar.set_style(ProgressStyle::with_template("{spinner} {msg} {elapsed}").expect("a valid template"));
        bar.set_message(message.to_string());
        bar.enable_steady_tick(Duration::from_millis(120));
        Self(Some(bar))
    }
}

impl Drop for Phase {
    fn drop(&mut self) {
        if let Some(bar) = &self.0 {
            bar.finish_and_clear();
        }
    }
}

/// A bar over the steps of a smoothing run, fed by its observer; `None`
/// when hidden.
pub(crate) struct Steps(Option<ProgressBar>);

impl Steps {
    pub(crate) fn start(message: &str, total: usize) -> Self {
        if !visible() {
            return Self(None);
        }
        let bar = ProgressBar::new(total as u64);
        bar.set_style(
            ProgressStyle::with_template("{msg} [{bar:40}] {pos}/{len} steps ({eta})")
                .expect("a valid template")
                .progress_chars("=> "),
        );
        bar.set_message(message.to_string());
        Self(Some(bar))
    }

    /// Moves the bar to `p`; never stops the run (`SIGINT` ends the process).
    pub(crate) fn observe(&self, p: Progress) -> ControlFlow<()> {
        self.set(p.done, p.total);
        ControlFlow::Continue(())
    }

    /// Moves the bar to `done` of `total`.
    pub(crate) fn set(&self, done: usize, total: usize) {
        if let Some(bar) = &self.0 {
            bar.set_length(total as u64);
            bar.set_position(done as u64);
        }
    }
}

impl Drop for Steps {
    fn drop(&mut self) {
        if let Some(bar) = &self.0 {
            bar.finish_and_clear();
        }
    }
}

/// Runs `f` over `0..n` in consecutive ranges, with a bar over the whole
/// when stderr is a terminal (in one range otherwise, so that the parallel
/// batch inside `f` keeps both cores busy). Each query is independent, so
/// the results do not depend on the ranges.
pub(crate) fn batched<E>(
    n: usize,
    message: &str,
    mut f: impl FnMut(Range<usize>) -> Result<(), E>,
) -> Result<(), E> {
    let bar = visible().then(|| {
        let bar = ProgressBar::new(n as u64);
        bar.set_style(
            ProgressStyle::with_template("{msg} [{bar:40}] {pos}/{len} ({per_sec}, {eta})")
                .expect("a valid template")
                .progress_chars("=> "),
        );
        bar.set_message(message.to_string());
        bar
    });
    let step = if bar.is_some() {
        n.div_ceil(PIECES).max(MIN_PIECE)
    } else {
        n.max(1)
    };
    for start in (0..n).step_by(step) {
        let range = start..(start + step).min(n);
        f(range.clone())?;
        if let Some(bar) = &bar {
            bar.inc(range.len() as u64);
        }
    }
    if let Some(bar) = bar {
        bar.finish_and_clear();
    }
    Ok(())
}
