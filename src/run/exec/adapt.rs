//! The adaptive time step (`fix dt/adapt/mcdem`, docs/model.md §12 "Adaptive time step") and
//! `fix halt` (LAMMPS) during a run.
//!
//! Δt changes only between two steps, after the step's final half kick and its outputs: each
//! step uses one Δt for both half kicks, the drift and the wall motion (velocity Verlet with a
//! per-step Δt, as LAMMPS' `fix dt/reset` changes it at the end of a step). After step k the
//! estimate 2/ω_max of the contacts the step produced gives C_k = Δt_k/(2/ω_max), the figure
//! the promise is about, and the target of the next steps. The estimate is the stability
//! watch's (exec/stability.rs), made on the fix's steps as well, so its verdict (warn, stop at
//! C ≥ 1) applies to every estimate.

use crate::deck::command::*;
use crate::deck::format::format_g;
use crate::deck::DeckError;
use crate::engine::ContactStability;

use super::state::*;
use super::{err, Executor};

/// What a `dt/adapt/mcdem` fix keeps between steps and runs.
#[derive(Clone, Debug)]
pub(crate) struct AdaptState {
    spec: DtAdapt,
    /// The Δt aimed at since the last estimate, s.
    target: Option<f64>,
    /// The smallest Rayleigh step of the current run, s.
    rayleigh: Option<f64>,
    /// 2/ω_max at the last estimate, s.
    previous: Option<f64>,
    /// The settings were printed.
    said: bool,
    run: AdaptStats,
}

/// One run's record of the adaptive time step.
#[derive(Clone, Copy, Debug, Default)]
struct AdaptStats {
    /// Estimates made after a step.
    estimates: u64,
    /// The largest C = Δt_k/(2/ω_max) after a step, and its step.
    c_max: f64,
    c_max_step: u64,
    /// Estimates with C above the promised fraction.
    above: u64,
    /// Steps, the sum and the range of their Δt.
    steps: u64,
    dt_sum: f64,
    dt_min: f64,
    dt_max: f64,
}

impl AdaptState {
    /// The lever as the run's header prints it.
    fn describe(&self, id: &str) -> String {
        let (d, r) = (&self.spec, &self.spec.rule);
        let bound = |b: Option<f64>| b.map_or("none".to_string(), |t| format!("{t:.3e} s"));
        let every = if d.every == 0 {
            "at the start of each run only (a fixed fraction of the stable estimate)".to_string()
        } else {
            format!(
                "every {} steps and at every neighbour-list build and output",
                d.every
            )
        };
        format!(
            "mcdem fix dt/adapt/mcdem {id}: adaptive time step, C = dt/(2/omega_max) <= {} promised, aimed at {}, estimated {every}; dt up by at most {} % a step (down at once), at most {} x Rayleigh; min {}, max {}",
            format_g(r.fraction, 6),
            format_g(r.fraction * (1.0 - r.margin), 6),
            format_g(100.0 * r.growth, 6),
            format_g(r.rayleigh, 6),
            bound(r.min),
            bound(r.max),
        )
    }
}

impl Executor<'_> {
    /// The deck state of a new `dt/adapt/mcdem` fix (one per deck).
    pub(super) fn adapt_kind(&self, d: &DtAdapt) -> Result<FixKind, String> {
        if let Some(f) = self
            .st
            .fixes
            .iter()
            .find(|f| matches!(f.kind, FixKind::DtAdapt(_)))
        {
            return Err(format!(
                "fix dt/adapt/mcdem {} already sets the time step: one adaptive time step per deck (unfix it first)",
                f.id
            ));
        }
        if let Some(f) = self.st.fixes.iter().find(|f| {
            matches!(
                f.kind,
                FixKind::MoveLinear { .. } | FixKind::MoveRotate { .. }
            )
        }) {
            return Err(format!(
                "fix dt/adapt/mcdem cannot be used with fix move {} (its prescribed positions count elapsed steps, as in LAMMPS)",
                f.id
            ));
        }
        Ok(FixKind::DtAdapt(AdaptState {
            spec: *d,
            target: None,
            rayleigh: None,
            previous: None,
            said: false,
            run: AdaptStats::default(),
        }))
    }

    fn adapt_index(&self) -> Option<usize> {
        self.st
            .fixes
            .iter()
            .position(|f| matches!(f.kind, FixKind::DtAdapt(_)))
    }

    /// At the start of a run, after the set-up and before the time-step check: Δt lowered to
    /// the target of the current contacts if above it (with `every 0` set to it), the settings
    /// printed at the first run.
    pub(super) fn adapt_start(&mut self, s: &Statement) -> Result<(), DeckError> {
        let Some(i) = self.adapt_index() else {
            return Ok(());
        };
        let sim = self.st.sim.as_mut().expect("built before a run");
        let (contact, rayleigh) = (sim.contact_timestep(), sim.rayleigh_timestep());
        let id = self.st.fixes[i].id.clone();
        let FixKind::DtAdapt(a) = &mut self.st.fixes[i].kind else {
            unreachable!()
        };
        a.rayleigh = rayleigh;
        a.target = a.spec.rule.target(contact, None, rayleigh);
        a.previous = contact;
        a.run = AdaptStats {
            dt_min: f64::INFINITY,
            ..AdaptStats::default()
        };
        // down to the target at once; up from the deck's (or the last run's) step by the
        // bounded growth, step by step; `every 0`: the target itself, held for the run
        if let Some(t) = a.target {
            if t < sim.timestep() || a.spec.every == 0 {
                sim.adapt_timestep(t).map_err(|e| err(s, e.to_string()))?;
            }
        }
        if !a.said {
            a.said = true;
            let line = a.describe(&id);
            self.say(&line);
        }
        Ok(())
    }

    /// Whether step `k` of the run is due for an estimate of the adaptive time step (the
    /// stability watch then makes it, and its verdict applies).
    pub(super) fn adapt_due(&self, k: u64) -> bool {
        self.st.fixes.iter().any(
            |f| matches!(&f.kind, FixKind::DtAdapt(a) if a.spec.every > 0 && k % a.spec.every == 0),
        )
    }

    /// After step `k` of the run (its outputs and the stability watch done; `estimate`: the
    /// watch's estimate if it made one, always on a step [`Executor::adapt_due`]): the record,
    /// a new target, the next step's Δt.
    pub(super) fn adapt_after_step(
        &mut self,
        s: &Statement,
        estimate: Option<Option<ContactStability>>,
    ) -> Result<(), DeckError> {
        let Some(i) = self.adapt_index() else {
            return Ok(());
        };
        let sim = self.st.sim.as_mut().expect("built before a run");
        let FixKind::DtAdapt(a) = &mut self.st.fixes[i].kind else {
            unreachable!()
        };
        let dt = sim.timestep();
        let r = &mut a.run;
        r.steps += 1;
        r.dt_sum += dt;
        r.dt_min = r.dt_min.min(dt);
        r.dt_max = r.dt_max.max(dt);
        if let Some(e) = estimate {
            r.estimates += 1;
            if let Some(c) = e {
                let ratio = dt / c.two_over_omega;
                if ratio > r.c_max {
                    r.c_max = ratio;
                    r.c_max_step = sim.current_step();
                }
                if ratio > a.spec.rule.fraction {
                    r.above += 1;
                }
            }
            if a.spec.every > 0 {
                let contact = e.map(|c| c.two_over_omega);
                a.target = a.spec.rule.target(contact, a.previous, a.rayleigh);
                a.previous = contact;
            }
        }
        if a.spec.every > 0 {
            if let Some(t) = a.target {
                let next = a.spec.rule.next(dt, t);
                if next != dt {
                    sim.adapt_timestep(next)
                        .map_err(|e| err(s, e.to_string()))?;
                }
            }
        }
        Ok(())
    }

    /// The run's line on the adaptive time step (at the end of a run, with `post yes`).
    pub(super) fn adapt_summary(&mut self) {
        let Some(i) = self.adapt_index() else {
            return;
        };
        let f = &self.st.fixes[i];
        let FixKind::DtAdapt(a) = &f.kind else {
            unreachable!()
        };
        let r = a.run;
        if r.steps == 0 {
            return;
        }
        let mut line = format!(
            "dt/adapt/mcdem {}: {} steps at dt {:.3e} to {:.3e} s (mean {:.3e} s); C = dt/(2/omega_max) after a step at most {} (step {}) over {} estimates, {} promised",
            f.id,
            r.steps,
            r.dt_min,
            r.dt_max,
            r.dt_sum / r.steps as f64,
            format_g(r.c_max, 4),
            r.c_max_step,
            r.estimates,
            format_g(a.spec.rule.fraction, 6),
        );
        if r.above > 0 {
            line.push_str(&format!(
                "; WARNING: above it at {} estimates (the contacts stiffened faster than the margin allows: raise margin or lower every)",
                r.above
            ));
        }
        self.say(&line);
    }

    /// `fix halt` after a step: the message of the first condition that holds (`error
    /// continue`: the run ends after this step's outputs), or the error (`error hard`).
    pub(super) fn halt_check(&mut self, s: &Statement) -> Result<Option<String>, DeckError> {
        let step = self.st.step();
        for f in &self.st.fixes {
            let FixKind::Halt(h) = &f.kind else { continue };
            if step % h.every != 0 {
                continue;
            }
            let x = self
                .interp
                .variables()
                .evaluate(&h.variable, &self.st)
                .map_err(|e| err(s, format!("fix halt {} ({}): {e}", f.id, f.origin)))?;
            if !h.operator.holds(x, h.value) {
                continue;
            }
            let m = format!(
                "fix halt {}: v_{} = {} {} {} at step {step}",
                f.id,
                h.variable,
                format_g(x, 10),
                h.operator.symbol(),
                format_g(h.value, 10)
            );
            if h.hard {
                return Err(err(s, format!("{m} (error hard: the deck stops)")));
            }
            return Ok(Some(if h.message {
                format!("{m}: the run ends (error continue)")
            } else {
                String::new()
            }));
        }
        Ok(None)
    }
}
