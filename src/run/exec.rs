//! The executor: the dispatcher from each deck command to its executor method, the scene before
//! the first `run`, the engine after.
//!
//! The files follow the data flow deck → scene → engine → outputs:
//!
//! * this file: [`Executor`], its life (log, echo, summary, closing the outputs) and
//!   `execute`, the dispatcher (one arm per command);
//! * `state`: what the commands build ([`State`], the deck's fixes, dumps, thermo settings);
//! * `setup`: box, atoms, `set`, `group`, regions, neighbour settings;
//! * `fixes`: `fix` / `unfix` and the engine side of a fix; `reflect`: `fix wall/reflect`;
//! * `engine`: the law table and the engine from the scene, the time-step check;
//! * `run_cmd`: `run N` and the steps; `stability`: the time-step watch during a run;
//!   `adapt`: the adaptive time step (`fix dt/adapt/mcdem`) and `fix halt`;
//!   `timestep_check`: `fix check/timestep/gran`;
//! * `restart`: `write_restart`, `read_restart`, `reset_timestep`; `momentum`: `fix momentum`;
//! * `output_cmds`: `dump`, `print`, thermo, `fix ave/time` averaging, `--compaction-csv`.
//!
//! Adding a command: its variant in `deck/command.rs`, its parser in `deck/parse/`, its arm in
//! `execute` calling a method in the executor file of its family.

use std::collections::{HashMap, HashSet};
use std::io::Write;
use std::time::{Duration, Instant};

use crate::deck::command::*;
use crate::deck::{DeckError, Interpreter};
use crate::engine::{Particles, GROUP_ALL};

use super::compaction::CompactionLog;
use super::laws::Properties;
use super::progress::Reporter;
use super::{RunOptions, RunSummary};

mod adapt;
mod adapt_atom;
mod data_files;
mod engine;
mod fixes;
mod heat;
mod insert;
mod momentum;
mod output_cmds;
mod reflect;
mod restart;
mod run_cmd;
mod setup;
mod stability;
mod stages;
mod state;
mod stream;
mod timestep_check;

use state::*;
pub(crate) use state::{DumpEntry, FixEntry, FixKind, State};

/// LAMMPS' default time step for `units si`, s.
const DEFAULT_TIMESTEP: f64 = 1e-8;
/// LAMMPS' default neighbour skin for `units si`, m.
const DEFAULT_SKIN: f64 = 0.001;

/// Runs a deck: feeds the interpreter's statements to the commands.
pub struct Executor<'w> {
    interp: Interpreter,
    st: State,
    screen: &'w mut dyn Write,
    /// The log file (`-log`, `log` command): a copy of the screen output, line-buffered.
    log: Option<std::io::LineWriter<std::fs::File>>,
    /// Where commands are echoed (`-echo`, `echo` command).
    echo: crate::deck::Echo,
    progress: Option<Reporter>,
    started: Instant,
    /// `--compaction-csv`: the compaction table, opened at the first run.
    compaction: Option<CompactionLog>,
}

fn err(s: &Statement, message: impl Into<String>) -> DeckError {
    DeckError::at(s, message)
}

impl<'w> Executor<'w> {
    /// An executor for `interp`, writing screen output to `screen`.
    pub fn new(interp: Interpreter, opts: RunOptions, screen: &'w mut dyn Write) -> Executor<'w> {
        let mut groups = HashMap::new();
        groups.insert("all".to_string(), GROUP_ALL);
        Executor {
            interp,
            st: State {
                opts,
                temp_extra_dof: 3.0,
                boundary: [[BoundaryKind::Periodic; 2]; 3],
                soft: false,
                hard: false,
                regions: HashMap::new(),
                lattice: None,
                newton_pair: true,
                ghost_velocity: false,
                box_spec: None,
                groups,
                particles: Particles::default(),
                density: Vec::new(),
                sort: AtomSort {
                    every: 1000,
                    binsize: 0.0,
                },
                skin: DEFAULT_SKIN,
                dt: DEFAULT_TIMESTEP,
                props: Properties::default(),
                pair: None,
                pair_coeff: false,
                fixes: Vec::new(),
                computes: Vec::new(),
                thermo: ThermoSettings::default(),
                dumps: Vec::new(),
                sim: None,
                run: None,
                first_step: None,
                kernel_said: None,
                notes: HashSet::new(),
                outputs: Vec::new(),
                runs: 0,
                steps: 0,
                particle_steps: 0.0,
                run_time: Duration::ZERO,
                builds_before: 0,
                stability: Default::default(),
                dt_origin: None,
                stages: Vec::new(),
                clock0: (0, 0.0),
                restart_streams: Vec::new(),
            },
            screen,
            log: None,
            echo: crate::deck::Echo::Log,
            progress: None,
            started: Instant::now(),
            compaction: None,
        }
    }

    /// Open (or close, with `None`) the log file; a new file replaces an old one unless `append`.
    fn open_log(&mut self, path: Option<&std::path::Path>, append: bool) -> Result<(), String> {
        if let Some(mut old) = self.log.take() {
            let _ = old.flush();
        }
        if let Some(path) = path {
            // The log would overwrite (or grow) the deck or an include being read.
            let same = |script: &str| match (
                path.canonicalize(),
                std::path::Path::new(script).canonicalize(),
            ) {
                (Ok(a), Ok(b)) => a == b,
                _ => false,
            };
            if let Some(script) = self.interp.scripts().find(|s| same(s)) {
                let harm = if append { "append to" } else { "overwrite" };
                return Err(format!(
                    "the log file {} is the input script {script}, which it would {harm}; choose another name",
                    path.display()
                ));
            }
            let file = std::fs::OpenOptions::new()
                .create(true)
                .write(true)
                .append(append)
                .truncate(!append)
                .open(path)
                .map_err(|e| format!("cannot open the log file {}: {e}", path.display()))?;
            self.log = Some(std::io::LineWriter::new(file));
        }
        Ok(())
    }

    /// Execute the whole deck. On error the output files are kept as written (every line up to
    /// the last output step) and a screen line says at which step the run stopped.
    pub fn run(mut self) -> Result<RunSummary, DeckError> {
        self.echo = self.st.opts.echo;
        if let Some(b) = self.st.opts.budget {
            self.interp.set_deadline(Some(self.started + b.max_wall));
        }
        if let Some(path) = self.st.opts.log.clone() {
            self.open_log(Some(&path), false)
                .map_err(|message| DeckError {
                    file: "command line".into(),
                    line: 0,
                    command: "-log".into(),
                    message,
                })?;
        }
        let result = self.run_all();
        match result {
            Ok(()) => {
                let end = self.close_all();
                let end = end.and(self.close_compaction());
                let summary = self.summary();
                end?;
                let line = format!("mcdem run: {summary}");
                self.say(&line);
                for stage in &summary.stages {
                    self.say(&format!("mcdem run: {stage}"));
                }
                Ok(summary)
            }
            Err(e) => {
                let _ = self.close_all();
                let _ = self.close_compaction();
                // Where the run stopped, and what it kept (the error itself is the caller's
                // last line on stderr).
                if self.st.sim.is_some() {
                    let kept: Vec<String> = self
                        .st
                        .outputs
                        .iter()
                        .map(|p| p.display().to_string())
                        .collect();
                    let line = format!(
                        "mcdem run: stopped at step {}; output kept as written up to there: {}",
                        self.st.step(),
                        match kept.len() {
                            0 => "none".to_string(),
                            1..=6 => kept.join(", "),
                            n => format!("{} and {} more", kept[..5].join(", "), n - 5),
                        }
                    );
                    self.say(&line);
                }
                if let Some(log) = self.log.as_mut() {
                    let _ = writeln!(log, "ERROR: {e}");
                    let _ = log.flush();
                }
                Err(e)
            }
        }
    }

    fn run_all(&mut self) -> Result<(), DeckError> {
        while let Some(s) = self.interp.next_statement(&self.st)? {
            if self.echo.screen() {
                let text = s.text.clone();
                self.say_screen(&text);
            }
            if self.echo.log() {
                if let Some(log) = self.log.as_mut() {
                    let _ = writeln!(log, "{}", s.text);
                }
            }
            self.execute(&s, false)?;
        }
        Ok(())
    }

    fn summary(&self) -> RunSummary {
        let builds = self.st.sim.as_ref().map_or(0, |s| s.neighbor_builds());
        RunSummary {
            runs: self.st.runs,
            steps: self.st.steps,
            particles: self.st.parts().len(),
            run_time: self.st.run_time,
            wall_time: self.started.elapsed(),
            ns_per_particle_step: if self.st.particle_steps > 0.0 {
                self.st.run_time.as_secs_f64() * 1e9 / self.st.particle_steps
            } else {
                0.0
            },
            neighbor_builds: builds,
            outputs: self.st.outputs.clone(),
            sweeps: self.st.sim.as_ref().and_then(|s| {
                (s.evaluation().mode == crate::law::EvalMode::Consistent).then(|| s.sweep_stats())
            }),
            stages: if self
                .st
                .stages
                .iter()
                .any(|s| s.label != stages::BEFORE_LABELS)
            {
                self.st.stages.clone()
            } else {
                Vec::new()
            },
        }
    }

    fn close_all(&mut self) -> Result<(), DeckError> {
        let mut first_error = None;
        for f in std::mem::take(&mut self.st.fixes) {
            if let Err(e) = self.st.close_fix_files(f.kind) {
                first_error.get_or_insert(DeckError {
                    file: f.origin.file.to_string(),
                    line: f.origin.line,
                    command: format!("fix {}", f.style),
                    message: e,
                });
            }
        }
        match first_error {
            Some(e) => Err(e),
            None => Ok(()),
        }
    }

    /// Write a line to the screen (above the progress bar, if one is shown) and to the log.
    fn say(&mut self, text: &str) {
        if let Some(log) = self.log.as_mut() {
            let _ = writeln!(log, "{text}");
        }
        self.say_screen(text);
    }

    /// Write a line to the screen only.
    fn say_screen(&mut self, text: &str) {
        let screen = &mut *self.screen;
        let mut write = || {
            let _ = writeln!(screen, "{text}");
        };
        match &self.progress {
            Some(p) => p.suspend(write),
            None => write(),
        }
    }

    /// At a `run`: the settings with which LIGGGHTS 3.8 would stop here (its defaults are
    /// `newton on` and ghosts without velocities), noted once each. mcdem has no ghost atoms
    /// and computes each pair once whatever `newton` says, so it runs on.
    fn liggghts_refusals(&mut self) {
        let Some(model) = &self.st.pair else {
            return;
        };
        let history = model.tangential == TangentialModel::History
            || model.rolling == RollingModel::Epsd2
            || model.normal == NormalModel::Mcdem;
        if !self.st.ghost_velocity {
            self.note(
                "communicate",
                "no 'communicate single vel yes': LIGGGHTS stops at this run (\"Pair granular requires ghost atoms store velocity\"; ghosts carry no velocity by default); mcdem has no ghost atoms and runs on",
            );
        }
        if self.st.newton_pair && history {
            self.note(
                "newton",
                "newton pair on (the default without 'newton off'): LIGGGHTS stops at this run, the pair style keeping contact history (\"Pair granular with shear history requires newton pair off\"); mcdem computes each pair once either way and runs on",
            );
        }
    }

    fn note(&mut self, key: &str, text: &str) {
        if self.st.notes.insert(key.to_string()) {
            self.say(&format!("note: {text}"));
        }
    }

    /// The dispatcher: one arm per command, calling the method of its executor file (settings
    /// of one field are set here). `in_run`: a command of `run N every M`.
    fn execute(&mut self, s: &Statement, in_run: bool) -> Result<(), DeckError> {
        match &s.command {
            Command::Units | Command::AtomStyle(_) | Command::Communicate(None) => {}
            Command::Communicate(Some(v)) => self.st.ghost_velocity = *v,
            Command::AtomModify { sort } => {
                if let Some(sort) = sort {
                    self.st.sort = *sort;
                    if let Some(sim) = &mut self.st.sim {
                        sim.set_sort(engine::engine_sort(sort));
                    }
                }
            }
            Command::Newton(v) => self.st.newton_pair = *v,
            Command::Processors => self.note(
                "processors",
                "processors: mcdem runs in one process (threads: --threads)",
            ),
            Command::Boundary(b) => self.boundary(s, b)?,
            Command::SoftParticles(v) => self.st.soft = *v,
            Command::HardParticles(v) => self.st.hard = *v,
            Command::Region(r) => self.region(s, r)?,
            Command::Lattice { style, scale } => self.st.lattice = Some((*style, *scale)),
            Command::CreateAtomsLattice { atom_type, region } => {
                self.create_atoms_on_lattice(s, *atom_type, region.as_deref())?
            }
            Command::CreateBox { atom_types, region } => self.create_box(s, *atom_types, region)?,
            Command::ReadData { data, .. } => self.read_data(s, data)?,
            Command::WriteData { file } => self.write_data(s, file)?,
            Command::WriteRestart { file } => self.write_restart(s, file)?,
            Command::ReadRestart { file } => self.read_restart(s, file)?,
            Command::ResetTimestep(n) => self.reset_timestep(s, *n)?,
            Command::CreateAtoms {
                atom_type,
                position,
                lattice_units,
            } => {
                let a = self.st.length_unit(*lattice_units);
                self.create_atoms(s, *atom_type, position.map(|x| x * a))?
            }
            Command::Set(set) => self.set(s, set)?,
            Command::Group(g) => self.group(s, g)?,
            Command::Neighbor { skin } => self.neighbor(s, skin)?,
            Command::NeighModify(n) => self.neigh_modify(n),
            Command::PairStyle(m) => self.pair_style(s, m)?,
            Command::PairCoeff => self.pair_coeff(s)?,
            Command::Timestep(dt) => self.timestep(s, dt)?,
            Command::Fix(f) => self.fix(s, f)?,
            Command::Unfix(id) => self.unfix(s, id)?,
            Command::Compute(c) => self.compute(s, c)?,
            Command::ComputeModify { id, extra_dof } => self.compute_modify(s, id, extra_dof)?,
            Command::ThermoStyle(cols) => self.thermo_style(cols),
            Command::Thermo(n) => self.st.thermo.every = *n,
            Command::ThermoModify(t) => self.thermo_modify(s, t)?,
            Command::Dump(d) => self.dump(s, d)?,
            Command::Undump(id) => self.undump(s, id)?,
            Command::Run(r) => {
                if in_run {
                    return Err(err(
                        s,
                        "a run cannot be started from the commands of 'run every'",
                    ));
                }
                self.run_command(s, r)?;
            }
            Command::Print(p) => self.print(s, p)?,
            Command::Echo(e) => self.echo = *e,
            Command::Log { file, append } => self
                .open_log(file.as_deref(), *append)
                .map_err(|m| err(s, m))?,
            c if c.is_control() => unreachable!("the interpreter executes control commands"),
            _ => unreachable!(),
        }
        Ok(())
    }
}
