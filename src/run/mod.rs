//! `mcdem run`: execute a LIGGGHTS input deck with the Rust engine.
//!
//! The [`crate::deck`] interpreter yields one typed command at a time; the executor builds the
//! scene from the set-up commands, creates the engine [`crate::engine::Simulation`] at the first
//! `run` (when the box, the laws, the time step and the skin are all known), and advances it
//! for each `run N`, producing LIGGGHTS-compatible outputs:
//!
//! * thermo lines on the screen (`thermo`, `thermo_style custom`, `thermo_modify norm/format`);
//! * `fix ave/time` files (`# Time-averaged data for fix ID` / `# TimeStep v_a ...` then
//!   `step value ...` rows with `%g`), `fix print` files and screen lines;
//! * `dump custom/vtk` (legacy ASCII VTK POLYDATA, one vertex per particle, point data arrays
//!   named like the columns), `dump mesh/vtk` (triangles with cell data `meshid`, `area`, `v`)
//!   and `dump mesh/stl` (ASCII STL).
//!
//! Tables (`fix ave/time`, `fix print`, `--compaction-csv`) are written under their final name
//! as the run goes, whole lines handed to the operating system at every output step (a stale
//! file of the same name is replaced when the fix opens it). A run that fails, is interrupted
//! (SIGINT, SIGTERM: see [`signal`]) or is killed keeps them readable up to its last output
//! step; the screen says where it stopped. Snapshot files (dumps) are written whole under
//! `NAME.partial` and renamed, so a snapshot is never half written.
//!
//! What differs from LIGGGHTS, and why, is in the notes the executor prints once per deck
//! (for example `boundary m` runs as `f`, `neigh_modify delay/every/check` are fixed at
//! `0 1 yes`, `run pre no` still does a set-up).

pub mod compaction;
mod context;
mod exec;
pub mod fuzz;
pub mod laws;
pub mod output;
mod progress;
pub mod signal;

use std::fmt;
use std::path::Path;
use std::time::Duration;

use crate::deck::DeckError;

pub use exec::Executor;

/// How to report the progress of long runs.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub enum Progress {
    /// A progress bar when stdout is a terminal, plain lines on stderr otherwise.
    #[default]
    Auto,
    /// Always the progress bar.
    Bar,
    /// Plain progress lines on stderr.
    Plain,
    /// Nothing.
    Off,
}

/// Options of [`run_deck`].
#[derive(Clone, Debug, PartialEq)]
pub struct RunOptions {
    /// How to report the progress of the run (`--progress auto|bar|plain|off`).
    pub progress: Progress,
    /// Threads for the pair loop and the integration (1: none; 0: auto, chosen at the first
    /// run from the particle count, [`crate::engine::THREADS_MIN_PARTICLES`]).
    pub threads: usize,
    /// Whether the pair loop may evaluate eight contacts at a time (same results, faster).
    pub lanes: crate::engine::LaneChoice,
    /// Which contacts count where flat regions of a mesh meet (`--mesh-seams once|liggghts`).
    pub mesh_seams: crate::engine::SeamRule,
    /// No screen output (thermo, print, notes, summary) on stdout.
    pub quiet: bool,
    /// Write the compaction table ([`compaction`]) to this CSV file at every thermo output.
    pub compaction_csv: Option<std::path::PathBuf>,
    /// `-log FILE`: a log file that copies the screen output (and the echoed commands), as
    /// LIGGGHTS' log.liggghts; none by default (LIGGGHTS writes log.liggghts unless `-log none`).
    pub log: Option<std::path::PathBuf>,
    /// `-echo`: where commands are echoed before they run (LIGGGHTS' default: the log).
    pub echo: crate::deck::Echo,
    /// Limits on what one deck may do (atoms, steps, wall time); none by default. The fuzzer
    /// (tests/fuzz_decks.rs) sets them so that no input runs long; a deck that reaches one
    /// stops with an error naming the limit (runs are cut).
    pub budget: Option<Budget>,
}

/// Limits on one deck's work ([`RunOptions::budget`]); reaching one is an error, except that
/// a longer `run` is cut to `max_run_steps`.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Budget {
    /// Most particles that may exist at a time.
    pub max_atoms: usize,
    /// Most steps one `run` takes: a longer one is cut to it, and the deck goes on.
    pub max_run_steps: u64,
    /// Most steps all runs of the deck may take together.
    pub max_total_steps: u64,
    /// Most wall time for the whole deck (checked at every deck line and every step).
    pub max_wall: Duration,
}

impl Default for RunOptions {
    fn default() -> Self {
        RunOptions {
            progress: Progress::Auto,
            threads: 1,
            lanes: crate::engine::LaneChoice::Auto,
            mesh_seams: crate::engine::SeamRule::Once,
            quiet: false,
            compaction_csv: None,
            log: None,
            echo: crate::deck::Echo::Log,
            budget: None,
        }
    }
}

/// What a deck did.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct RunSummary {
    /// Number of `run` commands executed.
    pub runs: usize,
    /// Time steps advanced in total.
    pub steps: u64,
    /// Particles at the end.
    pub particles: usize,
    /// Wall time spent in runs (set-up and stepping).
    pub run_time: Duration,
    /// Wall time of the whole deck.
    pub wall_time: Duration,
    /// Run time per particle and step, ns (0 without steps).
    pub ns_per_particle_step: f64,
    /// Neighbour-list builds in all runs.
    pub neighbor_builds: u64,
    /// The output files written (final names).
    pub outputs: Vec<std::path::PathBuf>,
    /// Sweep counts of `mc_eval consistent` (None in the lagged mode).
    pub sweeps: Option<crate::engine::SweepStats>,
    /// The runs grouped by the deck's `label`s, in order (empty when the deck has none).
    pub stages: Vec<StageTime>,
}

/// The consecutive runs under one deck `label` (the last label the script passed or jumped
/// to): a stage of a workflow such as fill, settle, press, hold, unload.
#[derive(Clone, Debug, PartialEq)]
pub struct StageTime {
    /// The label; `start` for runs before the first label.
    pub label: String,
    /// `run` commands in the stage.
    pub runs: usize,
    /// Time steps advanced.
    pub steps: u64,
    /// Simulated time at the start of the stage's first run, s.
    pub time_start: f64,
    /// Simulated time at the end of its last run, s.
    pub time_end: f64,
    /// Wall time in the stage's runs (set-up and stepping).
    pub wall: Duration,
}

impl fmt::Display for StageTime {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        write!(
            f,
            "stage {}: {} run{}, {} steps, simulated {} -> {} s ({} s), wall {:.3} s",
            self.label,
            self.runs,
            if self.runs == 1 { "" } else { "s" },
            self.steps,
            crate::deck::format::format_g(self.time_start, 6),
            crate::deck::format::format_g(self.time_end, 6),
            crate::deck::format::format_g(self.time_end - self.time_start, 6),
            self.wall.as_secs_f64()
        )
    }
}

impl fmt::Display for RunSummary {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        write!(
            f,
            "{} run{}, {} steps, {} particles, wall time {:.3} s ({:.3} s in runs), {:.1} ns per particle-step, {} neighbour rebuilds, {} output file{}",
            self.runs,
            if self.runs == 1 { "" } else { "s" },
            self.steps,
            self.particles,
            self.wall_time.as_secs_f64(),
            self.run_time.as_secs_f64(),
            self.ns_per_particle_step,
            self.neighbor_builds,
            self.outputs.len(),
            if self.outputs.len() == 1 { "" } else { "s" },
        )?;
        if let Some(s) = &self.sweeps {
            write!(
                f,
                ", multi-contact sweeps (mc_eval consistent) per force evaluation: mean {:.2}, max {} over {} evaluations",
                s.mean(),
                s.max_sweeps,
                s.passes
            )?;
        }
        Ok(())
    }
}

/// Run the deck at `path` with `-var NAME VALUE` pairs `vars`; screen output goes to stdout.
/// Relative file names in the deck are relative to the current directory, as in LIGGGHTS.
pub fn run_deck(
    path: &Path,
    vars: &[(String, String)],
    opts: &RunOptions,
) -> Result<RunSummary, DeckError> {
    let interp = crate::deck::Interpreter::from_file(path, vars)?;
    let mut stdout = std::io::stdout();
    let mut sink = std::io::sink();
    let screen: &mut dyn std::io::Write = if opts.quiet { &mut sink } else { &mut stdout };
    Executor::new(interp, opts.clone(), screen).run()
}

/// [`run_deck`] on deck text, with screen output into `screen` (for tests and embedding).
pub fn run_deck_text(
    name: &str,
    text: &str,
    vars: &[(String, String)],
    opts: &RunOptions,
    screen: &mut dyn std::io::Write,
) -> Result<RunSummary, DeckError> {
    let interp = crate::deck::Interpreter::from_text(name, text, vars)?;
    Executor::new(interp, opts.clone(), screen).run()
}

#[cfg(test)]
mod tests;
