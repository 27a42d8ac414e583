//! The time-step stability of an explicit run (docs/model.md §12): the normal tangent stiffness a
//! contact adds to ω²_max, the contact-stiffness ratio C = Δt/(2/ω_max), and the verdict both
//! engines draw from it while a run goes on (warn, or stop with the step, the pair and the figure).
//!
//! An engine adds [`PairLaw::contact_stiffness`] over the contacts of each particle, amplifies
//! the sum by the particle's multi-contact feedback ([`particle_stiffness`]: Kᵢ), takes
//! ω²_max = maxᵢ Kᵢ/mᵢ and C = [`stability_ratio`], and asks [`stability_verdict`].

use super::gain::GAIN_LIMIT;
use super::normal::unloading_coefficient;
use super::pair::{ContactConstants, PairKind, PairLaw};
use super::params::{Exponent, Material, WallMode};

/// C at or above this stops a run: leapfrog is unstable on the stiffest particle (without
/// damping; with the damping of e ≈ 0.35 the limit is about 0.73, docs/model.md §12).
pub const STABILITY_LIMIT: f64 = 1.0;

/// C above this, and above the C a run started with, draws a warning: half the undamped limit,
/// below the damped one.
pub const STABILITY_WARNING: f64 = 0.5;

impl PairLaw {
    /// Normal tangent stiffness of one contact for the time-step estimate, N/m:
    /// k_c = max(n·k₂*·δ^(n−1), 2E*√(R*δ)) (n = 1: max(k₂*, k₁)) plus the multi-contact term's
    /// ∂F_mc/∂δ = β·ν·c·π·R*·P with P = (T_i + T_j)/3 ≥ 0 (walls: 2T_i/3 with `mc_wall mirror`,
    /// else 0). `max_overlap` is the contact's δ_max; traces in Pa (compression positive).
    pub fn timestep_stiffness(
        &self,
        c: &ContactConstants,
        overlap: f64,
        max_overlap: f64,
        trace_i: f64,
        trace_j: f64,
    ) -> f64 {
        let k2s = if c.plastic {
            unloading_coefficient(c, max_overlap.max(overlap))
        } else {
            c.loading_stiffness
        };
        let base = match self.options.exponent {
            Exponent::ThreeHalves => (1.5 * k2s * overlap.sqrt())
                .max(2.0 * self.effective_youngs_modulus * (c.effective_radius * overlap).sqrt()),
            Exponent::Linear => k2s.max(c.loading_stiffness),
        };
        let traces = match (self.kind, self.options.mc_wall) {
            (PairKind::Particle, _) => trace_i + trace_j,
            (PairKind::Wall, WallMode::Mirror) => 2.0 * trace_i,
            (PairKind::Wall, WallMode::Off) => 0.0,
        };
        // β·ν·c·π/3 × R* × (T_i + T_j) = β·ν·c·π·R*·P
        base + self.multicontact_trace_prefactor * c.effective_radius * traces.max(0.0)
    }
}

impl PairLaw {
    /// [`PairLaw::timestep_stiffness`] of a contact given by its radii (`radius_j` is ignored
    /// against a wall), overlap and δ_max, N/m: the per-contact constants are made here. Both
    /// engines call this (`Simulation::contact_stability`, `mcdem_contact_stiffness` of the C
    /// ABI), so a contact's k_c has one definition.
    pub fn contact_stiffness(
        &self,
        radius_i: f64,
        radius_j: f64,
        overlap: f64,
        max_overlap: f64,
        trace_i: f64,
        trace_j: f64,
    ) -> f64 {
        let radius_j = if self.kind == PairKind::Wall {
            0.0
        } else {
            radius_j
        };
        // k_c reads no mass: any will do.
        let c = self.contact_constants(radius_i, radius_j, 1.0, 1.0);
        self.timestep_stiffness(&c, overlap, max_overlap, trace_i, trace_j)
    }
}

/// Kᵢ of a particle from the sum of its contacts' [`PairLaw::timestep_stiffness`] and its
/// multi-contact gain gᵢ: the sum divided by 1 − gᵢ (gᵢ capped at 0.95), N/m.
#[inline]
pub fn particle_stiffness(stiffness_sum: f64, gain: f64) -> f64 {
    stiffness_sum / (1.0 - gain.clamp(0.0, GAIN_LIMIT))
}

/// Rayleigh time step Δt_R = π·R·√(ρ/G)/(0.1631ν + 0.8766), s, with G = E/(2(1+ν)), of a
/// particle of radius `radius` (m) and density `density` (kg/m³) made of `material`.
pub fn rayleigh_timestep(radius: f64, density: f64, material: &Material) -> f64 {
    let nu = material.poissons_ratio;
    let shear = material.youngs_modulus / (2.0 * (1.0 + nu));
    std::f64::consts::PI * radius * (density / shear).sqrt() / (0.1631 * nu + 0.8766)
}

/// LIGGGHTS' Hertz collision-time estimate t_H = 2.87·(m²/(R·E*²·v))^(1/5), s, for a mass m
/// (kg), radius R (m), effective modulus E* (Pa) and impact velocity v (m/s); infinite for
/// v = 0. (`fix check/timestep/gran` evaluates it with a particle's full mass, half its radius
/// and twice the fastest particle's speed, as LIGGGHTS does.)
pub fn hertz_time(mass: f64, radius: f64, effective_youngs_modulus: f64, velocity: f64) -> f64 {
    let e2 = effective_youngs_modulus * effective_youngs_modulus;
    2.87 * (mass * mass / (radius * e2 * velocity)).powf(0.2)
}

impl PairLaw {
    /// `fix check/timestep/gran`'s Hertz time of a particle of radius `radius` (m) and
    /// density `density` (kg/m³) against its own type at `speed` (m/s): [`hertz_time`] with the
    /// particle's full mass, half its radius and this law's E*, as LIGGGHTS evaluates it.
    pub fn liggghts_hertz_time(&self, radius: f64, density: f64, speed: f64) -> f64 {
        let mass = 4.0 / 3.0 * std::f64::consts::PI * radius * radius * radius * density;
        hertz_time(mass, 0.5 * radius, self.effective_youngs_modulus, speed)
    }
}

/// Both engines refuse a run whose time step `dt` exceeds `rayleigh`, the smallest Rayleigh
/// time step of its particles (docs/model.md §12): the message, or None when `dt` is allowed.
pub fn rayleigh_refusal(dt: f64, rayleigh: f64) -> Option<String> {
    (dt > rayleigh).then(|| {
        format!(
            "the time step {dt:.3e} s is larger than the Rayleigh time step {rayleigh:.3e} s of the smallest particle ({:.0} % of it): explicit DEM needs a fraction of it (typically 10-30 %); lower the time step",
            100.0 * dt / rayleigh
        )
    })
}

/// C = Δt/(2/ω_max) from the time step (s) and ω²_max = maxᵢ Kᵢ/mᵢ (s⁻²).
#[inline]
pub fn stability_ratio(dt: f64, omega_sq_max: f64) -> f64 {
    0.5 * dt * omega_sq_max.sqrt()
}

/// What an engine does with the contact-stiffness ratio C of the current contacts.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum StabilityVerdict {
    /// C at most max([`STABILITY_WARNING`], the C the run started with).
    Ok,
    /// Above that, below [`STABILITY_LIMIT`]: warn (once) with [`stability_message`].
    Warn,
    /// At or above [`STABILITY_LIMIT`]: stop with [`stability_message`].
    Stop,
}

/// The verdict on the ratio `ratio` = Δt/(2/ω_max) when the run started at `start` (its C at
/// the start, 0 without contacts then).
#[inline]
pub fn stability_verdict(ratio: f64, start: f64) -> StabilityVerdict {
    if ratio >= STABILITY_LIMIT {
        StabilityVerdict::Stop
    } else if ratio > STABILITY_WARNING.max(start) {
        StabilityVerdict::Warn
    } else {
        StabilityVerdict::Ok
    }
}

/// The message of a warning or a stop: C = `ratio` at `step` with the time step `dt` (s), the
/// run having started at C = `start`; `particle` is the particle with the largest Kᵢ/mᵢ and
/// `partner` the other side of its stiffest contact (a particle id, None for a wall). Empty for
/// [`StabilityVerdict::Ok`].
pub fn stability_message(
    verdict: StabilityVerdict,
    ratio: f64,
    start: f64,
    dt: f64,
    step: u64,
    particle: u64,
    partner: Option<u64>,
) -> String {
    let pair = match partner {
        Some(j) => format!("particles {particle} and {j}"),
        None => format!("particle {particle} and a wall"),
    };
    let two_over_omega = dt / ratio;
    match verdict {
        StabilityVerdict::Ok => String::new(),
        StabilityVerdict::Stop => format!(
            "the time step {dt:.3e} s reached C = {ratio:.2} of 2/omega_max = {two_over_omega:.3e} s \
             at step {step} (the stiffest contact of the stiffest particle: {pair}): the \
             integration is unstable from C = {STABILITY_LIMIT}; lower the time step to C = \
             0.1-0.2 of the stiffest state of the run (docs/model.md §12)"
        ),
        StabilityVerdict::Warn => format!(
            "the time step {dt:.3e} s is at C = {ratio:.2} of 2/omega_max = {two_over_omega:.3e} s \
             at step {step} (the stiffest contact of the stiffest particle: {pair}), above the \
             C = {start:.2} of the run's start and above {STABILITY_WARNING}: the contacts have \
             stiffened; the run stops at C = {STABILITY_LIMIT} (docs/model.md §12)"
        ),
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn verdict_thresholds() {
        assert_eq!(stability_verdict(0.3, 0.01), StabilityVerdict::Ok);
        assert_eq!(stability_verdict(0.5, 0.01), StabilityVerdict::Ok);
        assert_eq!(stability_verdict(0.51, 0.01), StabilityVerdict::Warn);
        // a run that started at C = 0.7 warns only above 0.7
        assert_eq!(stability_verdict(0.69, 0.7), StabilityVerdict::Ok);
        assert_eq!(stability_verdict(0.71, 0.7), StabilityVerdict::Warn);
        assert_eq!(stability_verdict(1.0, 0.01), StabilityVerdict::Stop);
        assert_eq!(stability_verdict(f64::NAN, 0.01), StabilityVerdict::Ok);
        let m = stability_message(StabilityVerdict::Stop, 2.0, 0.1, 1e-8, 40, 3, Some(9));
        assert!(
            m.starts_with("the time step 1.000e-8 s reached C = 2.00 of 2/omega_max = 5.000e-9 s at step 40 (the stiffest contact of the stiffest particle: particles 3 and 9)"),
            "{m}"
        );
        let m = stability_message(StabilityVerdict::Warn, 0.6, 0.1, 1e-8, 40, 3, None);
        assert!(m.contains("particle 3 and a wall"), "{m}");
    }

    #[test]
    fn rayleigh_refusal_above_the_step_only() {
        let m = Material {
            youngs_modulus: 2.58e8,
            poissons_ratio: 0.3,
        };
        // docs/hard-cases.md: R = 100 µm, ρ = 1541.1 kg/m³ → 1.338e-6 s
        let t = rayleigh_timestep(1e-4, 1541.1, &m);
        assert!((t / 1.3377e-6 - 1.0).abs() < 1e-4, "{t}");
        assert_eq!(rayleigh_refusal(t, t), None);
        let text = rayleigh_refusal(2.0 * t, t).expect("refused");
        assert!(
            text.contains("is larger than the Rayleigh time step 1.338e-6 s"),
            "{text}"
        );
        assert!(text.contains("(200 % of it)"), "{text}");
    }
}
