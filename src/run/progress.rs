//! Progress of long runs: an `indicatif` bar with ETA on a terminal, plain lines on stderr
//! otherwise. Nothing is shown for runs that finish within a couple of seconds.

use std::io::IsTerminal;
use std::time::{Duration, Instant};

use indicatif::{ProgressBar, ProgressDrawTarget, ProgressStyle};

use super::Progress;

/// Wall time before a run counts as long enough to report on.
const SHOW_AFTER: Duration = Duration::from_secs(2);
/// Interval of the plain progress lines.
const PLAIN_EVERY: Duration = Duration::from_secs(10);

/// Progress reporting for one `run` command.
pub(crate) struct Reporter {
    mode: Mode,
    label: String,
    total: u64,
    start: Instant,
    last_plain: Instant,
    bar: Option<ProgressBar>,
}

#[derive(Clone, Copy, PartialEq, Eq)]
enum Mode {
    Bar,
    Plain,
    Off,
}

impl Reporter {
    /// Start reporting a run of `total` steps described by `label` (`deck.in:42`).
    pub(crate) fn new(progress: Progress, label: String, total: u64) -> Reporter {
        let mode = match progress {
            Progress::Off => Mode::Off,
            Progress::Bar => Mode::Bar,
            Progress::Plain => Mode::Plain,
            Progress::Auto => {
                if std::io::stdout().is_terminal() {
                    Mode::Bar
                } else {
                    Mode::Plain
                }
            }
        };
        let now = Instant::now();
        Reporter {
            mode,
            label,
            total,
            start: now,
            last_plain: now,
            bar: None,
        }
    }

    /// Report that `done` of the steps are done. Cheap enough to call every step.
    #[inline]
    pub(crate) fn tick(&mut self, done: u64) {
        if self.mode == Mode::Off || done % 64 != 0 {
            return;
        }
        self.update(done);
    }

    fn update(&mut self, done: u64) {
        let elapsed = self.start.elapsed();
        match self.mode {
            Mode::Off => {}
            Mode::Bar => {
                if self.bar.is_none() && elapsed >= SHOW_AFTER && done < self.total {
                    let bar = ProgressBar::with_draw_target(
                        Some(self.total),
                        ProgressDrawTarget::stdout(),
                    );
                    bar.set_style(
                        ProgressStyle::with_template(
                            "{prefix} [{bar:40}] {pos}/{len} steps, {per_sec}, ETA {eta}",
                        )
                        .unwrap_or_else(|_| ProgressStyle::default_bar())
                        .progress_chars("=> "),
                    );
                    bar.set_prefix(format!("run ({})", self.label));
                    self.bar = Some(bar);
                }
                if let Some(bar) = &self.bar {
                    bar.set_position(done);
                }
            }
            Mode::Plain => {
                if elapsed >= SHOW_AFTER && self.last_plain.elapsed() >= PLAIN_EVERY {
                    self.last_plain = Instant::now();
                    let frac = done as f64 / self.total.max(1) as f64;
                    let eta = if frac > 0.0 {
                        elapsed.as_secs_f64() * (1.0 - frac) / frac
                    } else {
                        f64::NAN
                    };
                    eprintln!(
                        "progress: run ({}): step {done}/{} ({:.0}%), {:.1} s elapsed, ETA {:.0} s",
                        self.label,
                        self.total,
                        100.0 * frac,
                        elapsed.as_secs_f64(),
                        eta
                    );
                }
            }
        }
    }

    /// Run `f` (which writes to the screen) without garbling the bar.
    pub(crate) fn suspend<R>(&self, f: impl FnOnce() -> R) -> R {
        match &self.bar {
            Some(bar) => bar.suspend(f),
            None => f(),
        }
    }

    /// The run ended: remove the bar.
    pub(crate) fn finish(self) {
        if let Some(bar) = self.bar {
            bar.finish_and_clear();
        }
    }
}
