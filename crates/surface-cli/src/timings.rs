//! `--timings`: where a command's time goes, as one JSON line on stderr.
//!
//! Every subcommand splits its work into the same [`Stage`]s and records
//! how long each took; a stage the command does not have is 0. The line
//! also gives the whole process's time so far (`total_seconds`, from the
//! first line of `main`) and what no stage accounts for (`other_seconds`:
//! argument parsing, printing summaries), so that the stages can be
//! checked against the wall clock.
//!
//! ```text
//! {"command":"smooth","read_seconds":0.05,"weld_seconds":0.04,...,"total_seconds":0.31}
//! ```

use std::sync::OnceLock;
use std::time::{Duration, Instant};

use serde_json::{Map, Value};
use surface::LoadTimings;

/// When the process started (as near as `main` can tell).
static START: OnceLock<Instant> = OnceLock::new();

/// Records the process's start; called first thing in `main`.
pub(crate) fn mark_start() {
    START.get_or_init(Instant::now);
}

/// The option every subcommand has.
#[derive(Clone, Copy, Debug, clap::Args)]
pub(crate) struct Arg {
    /// Print how long each stage took (read, weld, connectivity, measures,
    /// setup, algorithm, write, total) as one JSON object on stderr.
    #[arg(long)]
    pub(crate) timings: bool,
}

/// The stages of a command, in the order they run.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub(crate) enum Stage {
    /// Reading and parsing the input files.
    Read,
    /// Merging corners into vertices.
    Weld,
    /// Deriving edges, incidences and components.
    Connectivity,
    /// Area, volume, centroid, box and degenerate counts.
    Measures,
    /// What the algorithm builds before it runs (the smoother's plan, the
    /// tree and its sign structures).
    Setup,
    /// The algorithm itself: smoothing, the queries, the curvatures.
    Algorithm,
    /// Writing the output (a file or standard output).
    Write,
}

impl Stage {
    const ALL: [Stage; 7] = [
        Stage::Read,
        Stage::Weld,
        Stage::Connectivity,
        Stage::Measures,
        Stage::Setup,
        Stage::Algorithm,
        Stage::Write,
    ];

    fn key(self) -> &'static str {
        match self {
            Stage::Read => "read_seconds",
            Stage::Weld => "weld_seconds",
            Stage::Connectivity => "connectivity_seconds",
            Stage::Measures => "measures_seconds",
            Stage::Setup => "setup_seconds",
            Stage::Algorithm => "algorithm_seconds",
            Stage::Write => "write_seconds",
        }
    }
}

/// The stage times of one command, and what else its line reports.
pub(crate) struct Timings {
    command: &'static str,
    enabled: bool,
    /// Time spent in each stage of [`Stage::ALL`], by its position there.
    spent: [Duration; 7],
    /// Further keys of the line (counts, rates).
    extra: Map<String, Value>,
}

impl Timings {
    /// Timings for `command`, printed by [`print`](Self::print) only when
    /// `arg` asks.
    pub(crate) fn new(command: &'static str, arg: Arg) -> Self {
        Self {
            command,
            enabled: arg.timings,
            spent: [Duration::ZERO; 7],
            extra: Map::new(),
        }
    }

    /// Adds `d` to `stage`.
    pub(crate) fn add(&mut self, stage: Stage, d: Duration) {
        let at = Stage::ALL.iter().position(|&s| s == stage).unwrap_or(0);
        self.spent[at] += d;
    }

    /// Runs `f`, adding its time to `stage`.
    pub(crate) fn time<T>(&mut self, stage: Stage, f: impl FnOnce() -> T) -> T {
        let start = Instant::now();
        let value = f();
        self.add(stage, start.elapsed());
        value
    }

    /// Adds the stages of a load.
    pub(crate) fn add_load(&mut self, load: &LoadTimings) {
        self.add(Stage::Read, load.read);
        self.add(Stage::Weld, load.weld);
        self.add(Stage::Connectivity, load.connectivity);
    }

    /// The time spent so far in `stage`.
    pub(crate) fn spent(&self, stage: Stage) -> Duration {
        let at = Stage::ALL.iter().position(|&s| s == stage).unwrap_or(0);
        self.spent[at]
    }

    /// Adds `key: value` to the line.
    pub(crate) fn note(&mut self, key: &str, value: impl Into<Value>) {
        self.extra.insert(key.to_string(), value.into());
    }

    /// The line, as a JSON object.
    fn line(&self) -> Value {
        let mut line = Map::new();
        line.insert("command".into(), self.command.into());
        for (stage, d) in Stage::ALL.iter().zip(self.spent) {
            line.insert(stage.key().into(), d.as_secs_f64().into());
        }
        let total = START.get().map_or(Duration::ZERO, Instant::elapsed);
        let staged: Duration = self.spent.iter().sum();
        line.insert(
            "other_seconds".into(),
            total.saturating_sub(staged).as_secs_f64().into(),
        );
        line.insert("total_seconds".into(), total.as_secs_f64().into());
        for (k, v) in &self.extra {
            line.insert(k.clone(), v.clone());
        }
        Value::Object(line)
    }

    /// Prints the line on stderr if `--timings` was given.
    pub(crate) fn print(&self) {
        if self.enabled {
            eprintln!("{}", self.line());
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn every_stage_is_on_the_line_and_total_covers_them() {
        mark_start();
        let mut t = Timings::new("info", Arg { timings: true });
        t.add(Stage::Weld, Duration::from_millis(3));
        t.add(Stage::Weld, Duration::from_millis(2));
        t.note("facets", 12);
        std::thread::sleep(Duration::from_millis(6));
        let line = t.line();
        assert_eq!(line["command"], "info");
        assert_eq!(line["weld_seconds"].as_f64(), Some(0.005));
        assert_eq!(line["read_seconds"].as_f64(), Some(0.0));
        for stage in Stage::ALL {
            assert!(line[stage.key()].is_f64(), "{}", stage.key());
        }
        let total = line["total_seconds"].as_f64().unwrap();
        let other = line["other_seconds"].as_f64().unwrap();
        assert!(total >= 0.005, "{total}");
        assert!((total - other - 0.005).abs() < 1e-9, "{total} {other}");
        assert_eq!(line["facets"], 12);
    }
}
