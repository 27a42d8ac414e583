//! `run N`: the run's bounds and set-up, the steps (with the `every` commands), and what the
//! executor does at the end of each step (fix outputs, dumps, thermo, the stability watch).

use std::time::Instant;

use crate::deck::command::*;
use crate::deck::format::format_g;
use crate::deck::DeckError;
use crate::engine::THREADS_MIN_PARTICLES;

use crate::run::output;
use crate::run::progress::Reporter;

use super::state::*;
use super::{err, Executor};

impl Executor<'_> {
    pub(super) fn run_command(&mut self, s: &Statement, r: &Run) -> Result<(), DeckError> {
        let clock = Instant::now();
        self.liggghts_refusals();
        if self.st.sim.is_none() {
            self.st.build().map_err(|m| self.st.property_error(s, m))?;
            self.choose_threads().map_err(|m| err(s, m))?;
            self.open_compaction().map_err(|m| err(s, m))?;
        } else {
            self.st
                .check_laws_unchanged()
                .map_err(|m| self.st.property_error(s, m))?;
        }
        let step0 = self.st.step();
        let n = if r.upto {
            if r.steps < step0 {
                return Err(err(
                    s,
                    format!(
                        "run {} upto: the current step {step0} is already past it",
                        r.steps
                    ),
                ));
            }
            r.steps - step0
        } else {
            r.steps
        };
        let n = match self.st.opts.budget {
            Some(b) if n > b.max_run_steps => {
                self.note(
                    "budget",
                    &format!("the budget cuts runs to {} steps", b.max_run_steps),
                );
                b.max_run_steps
            }
            _ => n,
        };
        let stop = step0.checked_add(n).ok_or_else(|| {
            err(
                s,
                format!("run {n}: the last step would be past {}", u64::MAX),
            )
        })?;
        let bounds = (r.start.unwrap_or(step0), r.stop.unwrap_or(stop));
        if bounds.0 > step0 || bounds.1 < stop {
            return Err(err(
                s,
                format!(
                    "run start {} / stop {}: start must be <= {step0} and stop >= {stop}",
                    bounds.0, bounds.1
                ),
            ));
        }
        if !r.pre {
            self.note("pre", "run pre no: the engine still does its set-up (neighbour lists and forces without history update)");
        }
        self.st.first_step.get_or_insert(bounds.0);
        self.st.run = Some(RunInfo {
            start: step0,
            stop,
            bounds,
            clock: None,
        });
        let time0 = self.st.sim.as_ref().map_or(0.0, |x| x.time());
        let builds0 = self.st.sim.as_ref().map_or(0, |x| x.neighbor_builds());
        let sorts0 = self.st.sim.as_ref().map_or(0, |x| x.sorts());
        let profile0 = self.st.sim.as_ref().map(|x| x.pass_profile());
        let sweeps0 = self.st.sim.as_ref().map(|x| x.sweep_stats());
        self.adapt_atoms(s, true)?;
        {
            let sim = self.st.sim.as_mut().expect("built above");
            sim.setup().map_err(|e| err(s, e.to_string()))?;
        }
        self.gain_warning();
        self.adapt_start(s)?;
        self.st.check_timestep(s)?;
        self.stability_start();
        self.check_reflect_variables(s)?;
        let sim = self.st.sim.as_ref().expect("built above");
        let (kernel, timestep) = (sim.kernel_config(), sim.timestep_report());
        if self.st.kernel_said.is_none() {
            let types = &sim.particles.atom_type;
            for line in sim.laws().describe(|t| types.contains(&t)) {
                self.say(&format!("mcdem law, {line}"));
            }
        }
        if self.st.kernel_said != Some(kernel) {
            self.say(&format!("mcdem {kernel}"));
            self.st.kernel_said = Some(kernel);
        }
        self.say(&format!("mcdem {timestep}"));
        self.say(&format!(
            "Setting up run of {n} steps ({}:{})",
            s.file, s.line
        ));
        self.end_of_step(s, true)?;
        self.thermo_header();
        self.thermo_line(s)?;
        self.gain_line();
        self.record_compaction(s)?;
        let label = format!("{}:{}", s.file, s.line);
        self.progress = Some(Reporter::new(self.st.opts.progress, label, n));
        // `Loop time` is the steps only, as in LAMMPS and LIGGGHTS; the set-up above (the
        // neighbour build, the first force evaluation, the first thermo line) is reported apart
        let setup = clock.elapsed();
        let loop_clock = Instant::now();
        if let Some(run) = self.st.run.as_mut() {
            run.clock = Some(loop_clock);
        }
        let result = self.steps(s, r, n);
        if let Some(p) = self.progress.take() {
            p.finish();
        }
        let n = result?;
        let looped = loop_clock.elapsed();
        let elapsed = clock.elapsed();
        let natoms = self.st.parts().len();
        let builds = self.st.sim.as_ref().map_or(0, |x| x.neighbor_builds()) - builds0;
        if r.post {
            self.say(&format!(
                "Loop time of {} on 1 procs for {n} steps with {natoms} atoms ({:.1} ns per particle-step)",
                format_g(looped.as_secs_f64(), 6),
                if n > 0 && natoms > 0 { looped.as_secs_f64() * 1e9 / (n as f64 * natoms as f64) } else { 0.0 },
            ));
            self.say(&format!(
                "Setup time of {} (neighbour lists, first forces; not in the loop time)",
                format_g(setup.as_secs_f64(), 6)
            ));
            if let Some(sim) = self.st.sim.as_ref() {
                if sim.evaluation().mode == crate::law::EvalMode::Consistent {
                    let (a, b) = (sweeps0.unwrap_or_default(), sim.sweep_stats());
                    let passes = b.passes - a.passes;
                    let line = format!(
                        "Multi-contact sweeps (mc_eval consistent) = {:.2} per force evaluation over {passes} evaluations (max {} in the whole simulation)",
                        if passes > 0 { (b.sweeps - a.sweeps) as f64 / passes as f64 } else { 0.0 },
                        b.max_sweeps
                    );
                    self.say(&line);
                }
            }
            self.adapt_summary();
            if let Some(sim) = self.st.sim.as_ref().filter(|x| x.threads() > 1) {
                let line =
                    thread_profile(&profile0.unwrap_or_default(), &sim.pass_profile(), elapsed);
                self.say(&line);
            }
            let sorts = self.st.sim.as_ref().map_or(0, |x| x.sorts()) - sorts0;
            if sorts > 0 {
                // (at neighbour rebuilds on or after every `atom_modify sort` interval)
                self.say(&format!("Spatial re-sorts = {sorts}"));
            }
            self.say(&format!("Neighbor list builds = {builds}\n"));
            self.reflect_summary();
        }
        self.record_stage(n, time0, elapsed);
        self.st.runs += 1;
        self.st.steps += n;
        self.st.particle_steps += n as f64 * natoms as f64;
        self.st.run_time += elapsed;
        self.st.builds_before += builds;
        self.st.run = None;
        Ok(())
    }

    /// The steps of a run: `n`, or fewer when a `fix halt` with `error continue` ends it (the
    /// number done is returned).
    pub(super) fn steps(&mut self, s: &Statement, r: &Run, n: u64) -> Result<u64, DeckError> {
        let every = self.st.thermo.every;
        let budget = self.st.opts.budget;
        for k in 1..=n {
            if let Some(b) = budget {
                let spent = if self.st.steps + k > b.max_total_steps {
                    Some(format!("{} steps in all", b.max_total_steps))
                } else if self.started.elapsed() > b.max_wall {
                    Some(format!("{:?} of wall time", b.max_wall))
                } else {
                    None
                };
                if let Some(what) = spent {
                    return Err(err(
                        s,
                        format!("the deck's budget ({what}) is spent at step {k} of {n}"),
                    ));
                }
            }
            self.fill_before_step(s)?;
            self.adapt_atoms(s, false)?;
            self.advance(s)?;
            self.st.heat_step();
            self.gain_warning();
            self.end_of_step(s, false)?;
            let halted = self.halt_check(s)?;
            let step = self.st.step();
            let output = k == n || halted.is_some() || (every > 0 && step % every == 0);
            if output {
                self.thermo_line(s)?;
                self.gain_line();
                self.record_compaction(s)?;
            }
            let due = self.adapt_due(k);
            let estimate = self.watch_stability(s, output || due)?;
            self.adapt_after_step(s, estimate)?;
            if let Some(m) = halted {
                if !m.is_empty() {
                    self.say(&m);
                }
                if let Some(p) = &mut self.progress {
                    p.tick(k);
                }
                return Ok(k);
            }
            if let Some(signal) = crate::run::signal::pending() {
                return Err(err(
                    s,
                    format!(
                        "interrupted by {} at step {step} ({k} of the run's {n} steps done)",
                        crate::run::signal::name(signal)
                    ),
                ));
            }
            if let Some((m, cmds)) = &r.every {
                if k % m == 0 && k < n {
                    self.interp.queue(&s.file, s.line, cmds);
                    while let Some(c) = self.interp.next_pending(&self.st)? {
                        self.execute(&c, true)?;
                    }
                }
            }
            if let Some(p) = &mut self.progress {
                p.tick(k);
            }
        }
        Ok(n)
    }

    /// Per-step outputs in LIGGGHTS' order: fixes (ave/time, print) in creation order, then
    /// dumps. `setup`: the set-up of a run (fix print does not print then).
    pub(super) fn end_of_step(&mut self, s: &Statement, setup: bool) -> Result<(), DeckError> {
        self.momentum_step(setup);
        let step = self.st.step();
        let run_err =
            |origin: &Origin, what: &str, m: String| err(s, format!("{what} ({origin}): {m}"));
        for k in 0..self.st.fixes.len() {
            match &self.st.fixes[k].kind {
                FixKind::AveTime(a) if a.nvalid == step => {
                    let values: Vec<OutputRef> = a.spec.values.clone();
                    let mut v = Vec::with_capacity(values.len());
                    for r in &values {
                        let x = self.st.output_value(&self.interp, r).map_err(|m| {
                            let f = &self.st.fixes[k];
                            run_err(&f.origin, &format!("fix ave/time {}", f.id), m)
                        })?;
                        v.push(x);
                    }
                    let f = &mut self.st.fixes[k];
                    let FixKind::AveTime(a) = &mut f.kind else {
                        unreachable!()
                    };
                    if let Some(row) = a.sample(step, &v) {
                        if let Some(file) = &mut a.file {
                            file.write_str(&row)
                                .map_err(|e| err(s, format!("fix ave/time {}: {e}", f.id)))?;
                        }
                    }
                }
                FixKind::CheckTimestep {
                    spec: FixStyle::CheckTimestep { every, .. },
                    ..
                } if !setup && step % every == 0 => self.check_timestep(s, k)?,
                FixKind::Print(p) if !setup && step % p.spec.every == 0 => {
                    let text = self
                        .interp
                        .substitute(&p.spec.text, &self.st)
                        .map_err(|m| {
                            let f = &self.st.fixes[k];
                            run_err(&f.origin, &format!("fix print {}", f.id), m)
                        })?;
                    let screen = p.spec.to.screen;
                    {
                        let f = &mut self.st.fixes[k];
                        let FixKind::Print(p) = &mut f.kind else {
                            unreachable!()
                        };
                        if let Some(file) = &mut p.file {
                            file.write_str(&format!("{text}\n"))
                                .map_err(|e| err(s, format!("fix print {}: {e}", f.id)))?;
                        }
                    }
                    if screen {
                        self.say(&text);
                    }
                }
                _ => {}
            }
        }
        for k in 0..self.st.dumps.len() {
            let d = &self.st.dumps[k];
            if step % d.dump.every == 0 && d.last != Some(step) {
                let path = output::snapshot_name(&d.dump.file, step);
                let text = self
                    .st
                    .dump_text(d, step)
                    .map_err(|m| err(s, format!("dump {}: {m}", d.dump.id)))?;
                let cannot = |path: &std::path::Path, e: std::io::Error| {
                    err(
                        s,
                        format!("dump {}: cannot write {}: {e}", d.dump.id, path.display()),
                    )
                };
                // A text dump without '*' collects every snapshot in one file (LAMMPS).
                let append = matches!(d.dump.style, DumpStyle::Custom(_))
                    && !d.dump.file.contains('*')
                    && d.last.is_some();
                if append {
                    use std::io::Write as _;
                    std::fs::OpenOptions::new()
                        .append(true)
                        .open(&path)
                        .and_then(|mut f| f.write_all(text.as_bytes()))
                        .map_err(|e| cannot(&path, e))?;
                } else {
                    output::write_atomically(&path, &text).map_err(|e| cannot(&path, e))?;
                }
                let mut written = vec![path];
                if let DumpStyle::CustomVtk(_) = d.dump.style {
                    let b = bounding_box_name(&d.dump.file, step);
                    let text = self.st.bounding_box_vtk().map_err(|m| err(s, m))?;
                    output::write_atomically(&b, &text).map_err(|e| cannot(&b, e))?;
                    written.push(b);
                }
                self.st.dumps[k].last = Some(step);
                for path in written {
                    if !self.st.outputs.contains(&path) {
                        self.st.outputs.push(path);
                    }
                }
            }
        }
        Ok(())
    }
}

impl Executor<'_> {
    /// `--threads auto` at the first run: two threads (at most the cores) from
    /// [`THREADS_MIN_PARTICLES`] particles, else one; either choice, and a count above one on a
    /// smaller deck, is said in a note.
    fn choose_threads(&mut self) -> Result<(), String> {
        let Some(sim) = self.st.sim.as_mut() else {
            return Ok(());
        };
        let n = sim.particles.len();
        let asked = self.st.opts.threads;
        let text = if asked == 0 {
            let cores = std::thread::available_parallelism().map_or(1, |c| c.get());
            let threads = if n >= THREADS_MIN_PARTICLES {
                cores.min(2)
            } else {
                1
            };
            sim.set_threads(threads).map_err(|e| e.to_string())?;
            if n >= THREADS_MIN_PARTICLES {
                format!("--threads auto: {threads} threads for {n} particles")
            } else {
                format!(
                    "--threads auto: 1 thread for {n} particles (below {THREADS_MIN_PARTICLES} a second thread does not pay on two cores)"
                )
            }
        } else if asked > 1 && n < THREADS_MIN_PARTICLES {
            format!(
                "--threads {asked} on {n} particles: below {THREADS_MIN_PARTICLES} a second thread may not pay (--threads auto would take 1)"
            )
        } else {
            return Ok(());
        };
        self.note("threads", &text);
        Ok(())
    }
}

/// The line of a threaded run saying where its loop time went (the difference of two profiles).
fn thread_profile(
    a: &crate::engine::PassProfile,
    b: &crate::engine::PassProfile,
    elapsed: std::time::Duration,
) -> String {
    let s = |x: std::time::Duration, y: std::time::Duration| x.saturating_sub(y).as_secs_f64();
    let loop_time = elapsed.as_secs_f64();
    let passes = s(b.passes, a.passes);
    let pairs = s(b.pairs, a.pairs);
    let reduction = s(b.reduction, a.reduction);
    let walls = s(b.walls, a.walls);
    let pct = |x: f64| {
        if loop_time > 0.0 {
            100.0 * x / loop_time
        } else {
            0.0
        }
    };
    format!(
        "Threads: pair loop and mesh contacts {:.1} % of the loop time, reduction {:.1} %, plane walls {:.1} %, the rest of the force evaluations {:.1} %, outside them (integration, neighbour lists, output) {:.1} %; the first thread waited for the others {:.1} % (in all team rounds)",
        pct(pairs),
        pct(reduction),
        pct(walls),
        pct(passes - pairs - reduction - walls),
        pct(loop_time - passes),
        pct(s(b.waited, a.waited))
    )
}

/// LIGGGHTS' (3.8) name of the box file written with a `custom/vtk` snapshot: `boundingBox_`
/// where the step goes (`post/d_*.vtk` at step 100 → `post/d_boundingBox_100.vtk`), or
/// `_boundingBox` before the extension of a name without `*` (`d.vtk` → `d_boundingBox.vtk`).
pub(crate) fn bounding_box_name(pattern: &str, step: u64) -> std::path::PathBuf {
    if pattern.contains('*') {
        return pattern
            .replacen('*', &format!("boundingBox_{step}"), 1)
            .into();
    }
    let name_start = pattern.rfind('/').map_or(0, |k| k + 1);
    match pattern[name_start..].rfind('.') {
        Some(k) => {
            let k = name_start + k;
            format!("{}_boundingBox{}", &pattern[..k], &pattern[k..]).into()
        }
        None => format!("{pattern}_boundingBox").into(),
    }
}
