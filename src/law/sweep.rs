//! The in-step ("consistent") evaluation of the multi-contact term (docs/model.md §11.3): the
//! traces T_i that enter F_mc in a step are the fixed point u = b + M·u of Eq. 36, found by
//! warm-started Jacobi sweeps, instead of the previous step's traces (the lagged default).
//!
//! The law gives each contact's elastic normal force as an affine function of the two traces
//! ([`PairLaw::trace_link`]); one sweep evaluates every link at the current u
//! ([`TraceLink::stress_contributions`]), sums S_i, and relaxes u towards S_i/V_i
//! ([`relax`]); [`Evaluation::converged`] is the stopping rule. The engines only loop.

use std::fmt;

use super::contact::{NormalInput, NormalOutput};
use super::pair::{ContactConstants, PairKind, PairLaw};
use super::params::{Options, ParamError, PressureMode, VolumeMode};
use super::stress::{branch_length, trace_contribution};

/// Which traces the multi-contact term of a step uses.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
#[repr(u8)]
pub enum EvalMode {
    /// The previous step's traces (docs/model.md Eq. 23; the default).
    Lagged,
    /// The traces of the step itself, by Jacobi sweeps (docs/model.md §11.3).
    Consistent,
}

/// How the multi-contact term is evaluated in time, with the sweep parameters of the
/// consistent mode (ignored in the lagged mode). `Evaluation::default()` is lagged with the
/// suggested sweep parameters of docs/model.md §11.3.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Evaluation {
    /// `mc_eval`: lagged or consistent.
    pub mode: EvalMode,
    /// `mc_tol`: relative tolerance of the sweeps, dimensionless, in [1e-15, 1e-3]. A pass has
    /// converged when max_i |u_new,i − u_i| ≤ tol·max(max_i |u_i|, T_floor).
    pub tolerance: f64,
    /// `mc_sweeps`: the most sweeps one force evaluation may take, k_max, in 1..=1000.
    pub max_sweeps: u32,
    /// `mc_relax`: relaxation factor ω_r (u += ω_r·(u_new − u)), dimensionless, in (0, 2).
    pub relaxation: f64,
    /// `mc_floor`: the trace scale below which the tolerance is absolute, T_floor, Pa, ≥ 0.
    pub trace_floor: f64,
}

impl Evaluation {
    /// Lagged, with tol 1e-10, k_max 20, ω_r 1 and T_floor 1 Pa for the consistent mode.
    pub const DEFAULT: Evaluation = Evaluation {
        mode: EvalMode::Lagged,
        tolerance: 1e-10,
        max_sweeps: 20,
        relaxation: 1.0,
        trace_floor: 1.0,
    };

    /// Limits of the parameters (checked by [`Evaluation::validate`]).
    pub const TOLERANCE_RANGE: (f64, f64) = (1e-15, 1e-3);
    /// Largest allowed `mc_sweeps` (k_max); the smallest is 1.
    pub const MAX_SWEEPS_LIMIT: u32 = 1000;

    /// Check every parameter and the combination with the law's options; the error names the
    /// parameter by its deck name.
    pub fn validate(&self, options: &Options) -> Result<(), ParamError> {
        use super::table::{MC_FLOOR, MC_RELAX, MC_SWEEPS, MC_TOL};
        let (lo, hi) = Self::TOLERANCE_RANGE;
        let sweeps = self.max_sweeps as f64;
        let (t, r, f) = (self.tolerance, self.relaxation, self.trace_floor);
        for (row, value, ok) in [
            (MC_TOL, t, (lo..=hi).contains(&t)),
            (
                MC_SWEEPS,
                sweeps,
                (1.0..=Self::MAX_SWEEPS_LIMIT as f64).contains(&sweeps),
            ),
            (MC_RELAX, r, r > 0.0 && r < 2.0),
            (MC_FLOOR, f, f >= 0.0),
        ] {
            check(row.name, value, row.allowed(), |_| ok)?;
        }
        if self.mode == EvalMode::Consistent && options.pressure == PressureMode::Lateral {
            return Err(ParamError {
                name: super::table::MC_EVAL.name,
                value: f64::NAN,
                allowed: "lagged with the lateral pressure (the consistent sweeps solve for the \
                          scalar traces of the trace variant only)"
                    .into(),
            });
        }
        if self.mode == EvalMode::Consistent && options.mc_volume != VolumeMode::Sphere {
            return Err(ParamError {
                name: super::table::MC_EVAL.name,
                value: f64::NAN,
                allowed: "lagged with mc_volume lens|local (the consistent sweeps solve with the \
                          sphere volume only)"
                    .into(),
            });
        }
        Ok(())
    }

    /// The deck words of the mode.
    pub fn mode_name(&self) -> &'static str {
        super::table::MC_EVAL.name_of(self.mode as u8)
    }

    /// For the run's law line: `mc_eval=lagged`, or the mode with its sweep parameters.
    pub fn describe(&self) -> String {
        match self.mode {
            EvalMode::Lagged => "mc_eval=lagged".into(),
            EvalMode::Consistent => format!(
                "mc_eval=consistent mc_tol={:e} mc_sweeps={} mc_relax={} mc_floor={}",
                self.tolerance, self.max_sweeps, self.relaxation, self.trace_floor
            ),
        }
    }

    /// The stopping rule of a sweep: the largest change `max_change` = max_i |u_new,i − u_i|
    /// against tol·max(`max_trace` = max_i |u_i|, T_floor).
    #[inline]
    pub fn converged(&self, max_change: f64, max_trace: f64) -> bool {
        max_change <= self.tolerance * max_trace.max(self.trace_floor)
    }

    /// The tolerance in Pa for the largest trace `max_trace` (for messages).
    pub fn threshold(&self, max_trace: f64) -> f64 {
        self.tolerance * max_trace.max(self.trace_floor)
    }
}

impl Default for Evaluation {
    fn default() -> Self {
        Evaluation::DEFAULT
    }
}

impl fmt::Display for EvalMode {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(super::table::MC_EVAL.name_of(*self as u8))
    }
}

fn check(
    name: &'static str,
    value: f64,
    allowed: String,
    ok: impl Fn(f64) -> bool,
) -> Result<(), ParamError> {
    if value.is_finite() && ok(value) {
        Ok(())
    } else {
        Err(ParamError {
            name,
            value,
            allowed: allowed.into(),
        })
    }
}

/// One contact's elastic normal force as an affine function of the traces of its particles
/// (docs/model.md Eq. 36): F_n,el = F_hys + F0 + F_mc with F_mc = `slope`·(u_i + u_j) (a wall
/// with `mc_wall mirror`: `slope`·2u_i), clamped at ≥ 0 with `clamp_pressure on`.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct TraceLink {
    /// F_hys + F0, N (does not depend on the traces).
    pub base: f64,
    /// ∂F_mc/∂(u_i + u_j) = β·ν·c·A/3, m² (0 without a multi-contact term on this contact).
    pub slope: f64,
    /// Branch length l_i, m.
    pub arm_i: f64,
    /// Branch length l_j, m (0 for a wall).
    pub arm_j: f64,
    /// A wall contact (the pressure is the mirror's, from u_i alone).
    pub wall: bool,
    /// `clamp_pressure on`.
    pub clamp: bool,
}

impl TraceLink {
    /// F_mc at traces `u_i`, `u_j` (u_j ignored for a wall), N.
    #[inline(always)]
    pub fn multicontact_force(&self, u_i: f64, u_j: f64) -> f64 {
        let traces = if self.wall { u_i + u_i } else { u_i + u_j };
        let traces = if self.clamp { traces.max(0.0) } else { traces };
        self.slope * traces
    }

    /// F_hys + F0 + F_mc at traces `u_i`, `u_j`, N.
    #[inline(always)]
    pub fn elastic_force(&self, u_i: f64, u_j: f64) -> f64 {
        self.base + self.multicontact_force(u_i, u_j)
    }

    /// (l_i·F_n,el, l_j·F_n,el) at traces `u_i`, `u_j`: the contact's terms of S_i and S_j
    /// (docs/model.md Eq. 22), N·m.
    #[inline(always)]
    pub fn stress_contributions(&self, u_i: f64, u_j: f64) -> (f64, f64) {
        let f = self.elastic_force(u_i, u_j);
        (
            trace_contribution(self.arm_i, f),
            trace_contribution(self.arm_j, f),
        )
    }
}

/// One relaxation step u ← u + ω_r·(u_new − u).
#[inline(always)]
pub fn relax(u: f64, u_new: f64, relaxation: f64) -> f64 {
    u + relaxation * (u_new - u)
}

impl PairLaw {
    /// The [`TraceLink`] of a contact from its normal input and the output of
    /// [`PairLaw::evaluate_normal`] for it (any traces: only F_hys + F0 is taken from the
    /// output). A separated contact ([`crate::law::Branch::None`]) gives the zero link.
    pub fn trace_link(
        &self,
        c: &ContactConstants,
        input: &NormalInput,
        output: &NormalOutput,
    ) -> TraceLink {
        let wall = self.kind == PairKind::Wall;
        let delta = input.overlap;
        if output.branch == super::Branch::None {
            return TraceLink {
                wall,
                ..TraceLink::default()
            };
        }
        let opts = &self.options;
        // β·ν·c·π/3 × A/π, as the trace variant of the law folds it (Eqs. 18–20).
        let slope = self
            .multicontact_area_over_pi(opts, wall, c, input, delta)
            .map_or(0.0, |area_pi| self.multicontact_trace_prefactor * area_pi);
        TraceLink {
            base: output.hysteretic_force,
            slope,
            arm_i: branch_length(input.radius_i, delta, wall),
            arm_j: if wall {
                0.0
            } else {
                branch_length(input.radius_j, delta, false)
            },
            wall,
            clamp: opts.clamp_pressure,
        }
    }
}
