//! `fix adapt N atom diameter v_NAME` (LAMMPS/LIGGGHTS `fix adapt`): every N steps, before the
//! step's forces, each atom of the fix's group gets the diameter the atom-style variable gives
//! for it. The density is kept, so the mass scales with the volume (as LAMMPS does for
//! `diameter`). In the variable, `c_ID` of a `compute property/atom` is that atom's value (0
//! outside the compute's group); every other reference is global. As in LAMMPS the change is
//! also made once at the set-up of each run (so a run of M steps makes 1 + ⌊M/N⌋ changes
//! when it starts on a multiple of N).

use crate::deck::command::*;
use crate::deck::expr::EvalContext;
use crate::deck::DeckError;

use super::state::*;
use super::{err, Executor};

/// The deck's state seen from one atom: per-atom computes give that atom's value.
struct AtomContext<'a> {
    st: &'a State,
    i: usize,
}

impl EvalContext for AtomContext<'_> {
    fn thermo(&self, keyword: &str) -> Result<f64, String> {
        self.st.thermo(keyword)
    }
    fn atom(&self, what: &str, id: u64) -> Result<f64, String> {
        self.st.atom(what, id)
    }
    fn fix(&self, id: &str, index: Option<usize>) -> Result<f64, String> {
        self.st.fix(id, index)
    }
    fn fix_atom(&self, id: &str, atom: u64, column: usize) -> Result<f64, String> {
        self.st.fix_atom(id, atom, column)
    }
    fn compute(&self, id: &str, index: Option<usize>) -> Result<f64, String> {
        if let Some(c) = self.st.computes.iter().find(|c| c.id == id) {
            if let ComputeStyle::PropertyAtom(col) = c.style {
                if let Some(k) = index {
                    return Err(format!(
                        "compute {id} (property/atom) has one attribute: write c_{id}, not c_{id}[{k}]"
                    ));
                }
                let mask = self.st.group_mask(&c.group)?;
                let p = self.st.parts();
                return Ok(if p.group[self.i] & mask != 0 {
                    self.st.column_value(col, self.i)
                } else {
                    0.0
                });
            }
        }
        self.st.compute(id, index)
    }
    fn group(&self, function: &str, args: &[String]) -> Result<f64, String> {
        self.st.group(function, args)
    }
    fn run_bounds(&self) -> Option<(u64, u64)> {
        self.st.run_bounds()
    }
}

impl Executor<'_> {
    /// Before a step: the `fix adapt` changes due on it; `setup`: at the set-up of a run
    /// (every fix adapt changes then).
    pub(super) fn adapt_atoms(&mut self, s: &Statement, setup: bool) -> Result<(), DeckError> {
        let next = self.st.step() + 1;
        let due: Vec<(String, u32, String)> = self
            .st
            .fixes
            .iter()
            .filter_map(|f| match &f.kind {
                FixKind::AdaptAtom {
                    mask,
                    every,
                    variable,
                } if setup || next % every == 0 => Some((f.id.clone(), *mask, variable.clone())),
                _ => None,
            })
            .collect();
        if due.is_empty() {
            return Ok(());
        }
        for (id, mask, variable) in due {
            let mut diameters = Vec::new();
            for i in 0..self.st.parts().len() {
                if self.st.parts().group[i] & mask == 0 {
                    continue;
                }
                let ctx = AtomContext { st: &self.st, i };
                let d = self
                    .interp
                    .variables()
                    .evaluate(&variable, &ctx)
                    .map_err(|e| err(s, format!("fix adapt {id}: {e}")))?;
                if !(d.is_finite() && d > 0.0) {
                    return Err(err(
                        s,
                        format!(
                            "fix adapt {id}: v_{variable} gives the diameter {d} for atom {} (allowed > 0 m)",
                            self.st.parts().id[i]
                        ),
                    ));
                }
                diameters.push((i, d));
            }
            let p = self.st.parts_mut();
            for (i, d) in diameters {
                let r = 0.5 * d;
                let ratio = r / p.radius[i];
                p.mass[i] *= ratio * ratio * ratio;
                p.radius[i] = r;
            }
        }
        if let Some(sim) = &mut self.st.sim {
            sim.particles_changed();
        }
        Ok(())
    }
}
