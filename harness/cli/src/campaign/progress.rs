//! The progress of a campaign on stderr ([`Progress`]): one indicatif bar
//! with a `failures: N` message, lines printed above it, and, when stderr
//! is not a terminal (the bar is then hidden), a plain line every 10 s.

use std::fmt;
use std::io::IsTerminal;
use std::time::{Duration, Instant};

use indicatif::{ProgressBar, ProgressDrawTarget, ProgressStyle};

/// What a campaign counts on its bar.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Unit {
    /// Cases (`ivisnav fuzz`): positions drawn as plain numbers.
    Cases,
    /// Vectors (`ivisnav fuzz-fp`): positions drawn with thousands
    /// separators.
    Vectors,
}

impl Unit {
    /// As it reads after a count: `cases`, `vectors`.
    pub fn name(self) -> &'static str {
        match self {
            Unit::Cases => "cases",
            Unit::Vectors => "vectors",
        }
    }

    fn template(self) -> &'static str {
        match self {
            Unit::Cases => {
                "{elapsed_precise} [{bar:32}] {pos}/{len} cases  {per_sec}  ETA {eta}  {msg}"
            }
            Unit::Vectors => {
                "{elapsed_precise} [{bar:32}] {human_pos}/{human_len} vectors  {per_sec}  ETA {eta}  {msg}"
            }
        }
    }
}

impl fmt::Display for Unit {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(self.name())
    }
}

/// The progress reporter of a campaign: the bar on stderr (drawn only on a
/// terminal) and the campaign's lines on stderr.
///
/// It is `Sync`: worker threads may [`Progress::inc`] it through a shared
/// reference while the collecting thread sets the failures and prints.
#[derive(Debug)]
pub struct Progress {
    bar: ProgressBar,
    campaign: &'static str,
    unit: Unit,
    len: u64,
    plain: bool,
    last_plain: Instant,
}

impl Progress {
    /// The bar of `len` units of the campaign `campaign` (the prefix of its
    /// lines, e.g. `ivisnav fuzz`), at 0 and with no message yet.
    pub fn new(campaign: &'static str, unit: Unit, len: u64) -> Progress {
        let bar = ProgressBar::with_draw_target(Some(len), ProgressDrawTarget::stderr());
        bar.set_style(
            ProgressStyle::with_template(unit.template())
                .unwrap_or_else(|_| ProgressStyle::default_bar())
                .progress_chars("=> "),
        );
        Progress {
            bar,
            campaign,
            unit,
            len,
            plain: !std::io::stderr().is_terminal(),
            last_plain: Instant::now(),
        }
    }

    /// Starts the bar at `pos` (what a resumed campaign has done) with the
    /// message `failures: <failures>`, the rate and ETA counted from there.
    pub fn starting_at(self, pos: u64, failures: u64) -> Progress {
        self.bar.set_position(pos);
        self.set_failures(failures);
        self.bar.reset_eta();
        self
    }

    /// Sets the message to `failures: <n>`.
    pub fn set_failures(&self, n: u64) {
        self.bar.set_message(format!("failures: {n}"));
    }

    /// Adds `n` units done (from any thread).
    pub fn inc(&self, n: u64) {
        self.bar.inc(n);
    }

    /// `done` units are done, `failures` of them failed: moves the bar and
    /// its message, and when stderr is not a terminal prints
    /// `<campaign>: <done> of <len> <unit>, <failures> failures` at most
    /// every 10 s.
    pub fn advance(&mut self, done: u64, failures: u64) {
        self.bar.set_position(done);
        self.set_failures(failures);
        if self.plain && self.last_plain.elapsed() >= Duration::from_secs(10) {
            eprintln!(
                "{}: {done} of {} {}, {failures} failures",
                self.campaign, self.len, self.unit
            );
            self.last_plain = Instant::now();
        }
    }

    /// Prints `<campaign>: <msg>` on stderr, above the bar.
    pub fn say(&self, msg: impl fmt::Display) {
        self.bar.suspend(|| eprintln!("{}: {msg}", self.campaign));
    }

    /// Removes the bar (before the summary).
    pub fn finish(self) {
        self.bar.finish_and_clear();
    }
}
