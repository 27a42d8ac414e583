//! The time-step stability watched while a run goes on (docs/model.md §12): at every step that
//! rebuilt the neighbour lists and at every thermo output step, the contact-stiffness ratio
//! C = Δt/(2/ω_max) of the current contacts (stiffness from the law) and the law's verdict on it:
//! a warning once when C passes both the C the run started with and 0.5, a stop with the step,
//! the particle pair and the figure at C ≥ 1.

use crate::deck::command::Statement;
use crate::deck::DeckError;
use crate::engine::ContactStability;
use crate::law::timestep::{stability_message, stability_verdict, StabilityVerdict};

use super::{err, Executor};

/// What the watch remembers between steps.
#[derive(Clone, Copy, Debug, Default)]
pub(crate) struct StabilityWatch {
    /// C at the start of the current run (0 without contacts then).
    start: f64,
    /// Neighbour-list builds at the last look.
    builds: u64,
    /// Whether the warning was given (once per simulation).
    warned: bool,
}

impl Executor<'_> {
    /// At the start of a run (after its time-step check): remember its C.
    pub(super) fn stability_start(&mut self) {
        let Some(sim) = self.st.sim.as_ref() else {
            return;
        };
        let start = sim.contact_timestep().map_or(0.0, |t| sim.timestep() / t);
        let builds = sim.neighbor_builds();
        let w = &mut self.st.stability;
        w.start = start;
        w.builds = builds;
    }

    /// After a step (`output`: a thermo output step): the law's verdict on C when the step
    /// rebuilt the neighbour lists or wrote output. Returns the estimate when it made one
    /// (`Some(None)`: made, no contacts), for the adaptive time step to reuse.
    pub(super) fn watch_stability(
        &mut self,
        s: &Statement,
        output: bool,
    ) -> Result<Option<Option<ContactStability>>, DeckError> {
        let Some(sim) = self.st.sim.as_ref() else {
            return Ok(None);
        };
        let builds = sim.neighbor_builds();
        if builds == self.st.stability.builds && !output {
            return Ok(None);
        }
        self.st.stability.builds = builds;
        let Some(c) = sim.contact_stability() else {
            return Ok(Some(None));
        };
        let dt = sim.timestep();
        let ratio = dt / c.two_over_omega;
        let w = self.st.stability;
        let verdict = stability_verdict(ratio, w.start);
        let message = || {
            stability_message(
                verdict,
                ratio,
                w.start,
                dt,
                sim.current_step(),
                c.particle,
                c.partner,
            )
        };
        match verdict {
            StabilityVerdict::Ok => Ok(Some(Some(c))),
            StabilityVerdict::Warn if w.warned => Ok(Some(Some(c))),
            StabilityVerdict::Warn => {
                let m = message();
                self.st.stability.warned = true;
                self.say(&format!("WARNING: {m}"));
                Ok(Some(Some(c)))
            }
            StabilityVerdict::Stop => Err(err(s, message())),
        }
    }
}
