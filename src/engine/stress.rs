//! The lagged particle stress trace (docs/model.md Eqs. 22–23) and the multi-contact feedback gain
//! (Eq. 37), with the pass semantics of the LIGGGHTS plugin.
//!
//! Each force evaluation ("pass") accumulates S_i = Σ_c l_ic·F_n,el,c over the particle and
//! wall contacts of i. The first pass of a new step sets T_i = S_i/V_i from the previous pass
//! and restarts S; a second pass in the same step (the set-up of a following `run`)
//! restarts S without moving T. So T = 0 in the very first pass, and the T used at step n
//! comes from the forces of step n − 1.

use crate::law::gain::{
    gain_message, gain_ties, gain_verdict, particle_gain, particle_gain_with_volume, GainVerdict,
};
use crate::law::multicontact::Stress;
use crate::law::stress::{
    particle_stress, particle_volume, stress_volume, tensor_contribution, volume_terms,
};
use crate::law::VolumeMode;

use super::error::EngineError;

pub use crate::law::gain::GAIN_LIMIT;

/// Per-particle sums besides S_i and the gain numerator, for the law variants `mc_volume lens|local`
/// (the volume sums W_i, Z_i of [`volume_terms`]) and `pressure lateral` (Σ l·F_n,el n⊗n, the
/// stress tensor times V_i): eight values per particle, [W, Z, xx, yy, zz, xy, xz, yz].
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct StressExtras {
    /// The stress volume of every particle (the pair laws' `mc_volume`).
    pub volume: VolumeMode,
    /// Accumulate the stress tensor (some law has `pressure lateral`).
    pub tensor: bool,
}

impl Default for StressExtras {
    fn default() -> Self {
        StressExtras {
            volume: VolumeMode::Sphere,
            tensor: false,
        }
    }
}

/// Values per particle of the extra sums ([`StressExtras`]).
pub(crate) const EXTRA: usize = 8;

impl StressExtras {
    /// Whether any extra sum is kept (not with the default options).
    #[inline(always)]
    pub fn any(&self) -> bool {
        self.volume != VolumeMode::Sphere || self.tensor
    }

    /// Add one contact side's terms to a particle's extra sums `sums` ([`EXTRA`] values):
    /// radius `radius`, partner radius `partner` (ignored for a wall), overlap, normal, and the
    /// side's trace contribution `stress` = l·F_n,el.
    #[inline]
    #[allow(clippy::too_many_arguments)]
    pub(crate) fn add(
        &self,
        sums: &mut [f64],
        radius: f64,
        partner: f64,
        overlap: f64,
        wall: bool,
        normal: &nalgebra::Vector3<f64>,
        stress: f64,
    ) {
        let w = volume_terms(self.volume, radius, partner, overlap, wall);
        sums[0] += w[0];
        sums[1] += w[1];
        if self.tensor {
            let t = tensor_contribution(stress, normal);
            for k in 0..6 {
                sums[2 + k] += t[k];
            }
        }
    }
}

/// Gain statistics of the last pass.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct GainStats {
    /// max_i g_i.
    pub max: f64,
    /// Mean of g_i over all particles.
    pub mean: f64,
    /// Id of the particle with the largest gain (0 if there is none); of several that tie
    /// (`law::gain::gain_ties`), the lowest.
    pub max_id: u64,
}

#[derive(Clone, Debug, Default)]
pub(crate) struct StressTrace {
    /// T_i used by the current pass, Pa.
    pub(crate) trace: Vec<f64>,
    /// S_i of the current pass, N·m.
    pub(crate) sum: Vec<f64>,
    /// Σ β·ν·l·A of the current pass, m³.
    pub(crate) gain_sum: Vec<f64>,
    /// g_i of the last pass.
    pub(crate) gain: Vec<f64>,
    /// Which extra sums are kept.
    pub(crate) extras: StressExtras,
    /// The extra sums of the current pass, [`EXTRA`] per particle (empty unless `extras.any()`).
    pub(crate) extra_sum: Vec<f64>,
    /// σ_i used by the current pass (elastic normal part, Pa; empty unless `extras.tensor`).
    pub(crate) tensor: Vec<Stress>,
    pub(crate) stats: GainStats,
    /// The law's first warning on the gain, until the caller takes it.
    pub(crate) warning: Option<String>,
    /// Whether the law has warned (once per simulation).
    warned: bool,
    last_pass_step: Option<u64>,
}

impl StressTrace {
    pub(crate) fn resize(&mut self, n: usize) {
        self.trace.resize(n, 0.0);
        self.sum.resize(n, 0.0);
        self.gain_sum.resize(n, 0.0);
        self.gain.resize(n, 0.0);
        let extra = if self.extras.any() { EXTRA * n } else { 0 };
        self.extra_sum.resize(extra, 0.0);
        self.tensor
            .resize(if self.extras.tensor { n } else { 0 }, [0.0; 6]);
    }

    /// The stress volume V_i of particle i from the current extra sums.
    #[inline]
    fn volume(&self, i: usize, radius: f64) -> f64 {
        let w = &self.extra_sum[EXTRA * i..EXTRA * i + 2];
        stress_volume(self.extras.volume, radius, [w[0], w[1]])
    }

    /// Start a pass at `step`.
    pub(crate) fn begin_pass(&mut self, step: u64, radius: &[f64]) {
        self.resize(radius.len());
        if self.last_pass_step != Some(step) {
            if self.extras.any() {
                for (i, &r) in radius.iter().enumerate() {
                    let v = self.volume(i, r);
                    self.trace[i] = particle_stress(self.sum[i], v);
                    if self.extras.tensor {
                        let e = &self.extra_sum[EXTRA * i + 2..EXTRA * i + 8];
                        self.tensor[i] = std::array::from_fn(|k| particle_stress(e[k], v));
                    }
                }
            } else {
                for ((t, s), r) in self.trace.iter_mut().zip(&self.sum).zip(radius) {
                    *t = particle_stress(*s, particle_volume(*r));
                }
            }
        }
        self.sum.fill(0.0);
        self.extra_sum.fill(0.0);
        self.gain_sum.fill(0.0);
        self.last_pass_step = Some(step);
    }

    /// Finish a pass: g_i from the law (`particle_gain`), the largest and the law's verdict on
    /// it (`gain_verdict`): an error when it says stop, the first warning kept for the caller.
    pub(crate) fn end_pass(
        &mut self,
        step: u64,
        id: &[u64],
        radius: &[f64],
    ) -> Result<(), EngineError> {
        let n = radius.len();
        let part = particle_gains(
            self.extras,
            &self.gain_sum[..n],
            &self.extra_sum,
            radius,
            &mut self.gain[..n],
            0,
        );
        self.close_pass(step, id, &[part])
    }

    /// The end of [`StressTrace::end_pass`] once g_i of every particle is set (by
    /// [`particle_gains`], on the team's threads a range each, with that range's [`GainPart`]):
    /// the mean, the largest (of several that tie, the lowest id, as `largest_gain`; only the
    /// ranges whose largest ties with it are searched) and the law's verdict. One part of all
    /// particles gives the one-thread figures bit for bit.
    pub(crate) fn close_pass(
        &mut self,
        step: u64,
        id: &[u64],
        parts: &[GainPart],
    ) -> Result<(), EngineError> {
        let n = id.len();
        let mut stats = GainStats::default();
        let total = parts.iter().fold(0.0, |t, p| t + p.sum);
        if n > 0 {
            stats.mean = total / n as f64;
        }
        // (never NaN: f64::max passes a NaN over)
        stats.max = parts.iter().fold(0.0f64, |m, p| m.max(p.max));
        if stats.max > 0.0 {
            stats.max_id = parts
                .iter()
                .filter(|p| gain_ties(p.max, stats.max))
                .filter_map(|p| {
                    self.gain[p.range.clone()]
                        .iter()
                        .zip(&id[p.range.clone()])
                        .filter(|(&g, _)| gain_ties(g, stats.max))
                        .map(|(_, &id)| id)
                        .min()
                })
                .min()
                .unwrap_or(0);
        }
        self.stats = stats;
        match gain_verdict(stats.max) {
            GainVerdict::Ok => Ok(()),
            GainVerdict::Warn => {
                if !self.warned {
                    self.warned = true;
                    self.warning = Some(gain_message(
                        GainVerdict::Warn,
                        stats.max,
                        stats.max_id,
                        step,
                    ));
                }
                Ok(())
            }
            GainVerdict::Stop => Err(EngineError::Gain {
                id: stats.max_id,
                step,
                gain: stats.max,
                message: gain_message(GainVerdict::Stop, stats.max, stats.max_id, step),
            }),
        }
    }

    /// Forget everything (T = 0 at the next pass).
    pub(crate) fn clear(&mut self) {
        self.trace.fill(0.0);
        self.sum.fill(0.0);
        self.gain_sum.fill(0.0);
        self.gain.fill(0.0);
        self.extra_sum.fill(0.0);
        self.tensor.fill([0.0; 6]);
        self.last_pass_step = None;
    }
}

/// A range of particles' share of the gain statistics: Σ g_i in index order and max g_i
/// (`f64::max` from 0, as `largest_gain`).
#[derive(Clone, Debug, PartialEq)]
pub(crate) struct GainPart {
    /// The particles.
    pub(crate) range: std::ops::Range<usize>,
    /// Σ g_i.
    pub(crate) sum: f64,
    /// max(0, max g_i).
    pub(crate) max: f64,
}

/// g_i of the particles `start..start + gain.len()` from their sums of the pass: `gain_sum`,
/// `radius` and `gain` of the range, `extra_sum` its [`EXTRA`] values per particle (read only
/// with `extras.any()`); returns the range's [`GainPart`].
pub(crate) fn particle_gains(
    extras: StressExtras,
    gain_sum: &[f64],
    extra_sum: &[f64],
    radius: &[f64],
    gain: &mut [f64],
    start: usize,
) -> GainPart {
    let (mut sum, mut max) = (0.0, 0.0f64);
    for (i, ((g, &s), &r)) in gain.iter_mut().zip(gain_sum).zip(radius).enumerate() {
        *g = if extras.any() {
            let w = &extra_sum[EXTRA * i..EXTRA * i + 2];
            particle_gain_with_volume(s, stress_volume(extras.volume, r, [w[0], w[1]]))
        } else {
            particle_gain(s, r)
        };
        sum += *g;
        max = max.max(*g);
    }
    GainPart {
        range: start..start + gain.len(),
        sum,
        max,
    }
}
