//! The multi-contact feedback gain of a particle (docs/model.md Eq. 37) and the verdict both
//! engines draw from it (§11.4 D1): go on, warn, or stop with one message.
//!
//! The law returns each contact's two gain numerators β·ν·c·A·l with its forces
//! (`NormalOutput::gain_i`, `gain_j`); an engine adds them up per particle over its particle
//! contacts (and wall contacts with `mc_wall mirror`), turns each sum into gᵢ with
//! [`particle_gain`], takes the largest (the particle named is the lowest id among the gains
//! that [`gain_ties`] with the largest, so that engines that round differently name the same
//! particle: [`largest_gain`]) and asks [`gain_verdict`] what to do. `mcdem run` and the LIGGGHTS plugin (through
//! `mcdem_particle_gain`, `mcdem_gain_ties` and `mcdem_gain_check` of the C ABI) call these same
//! functions.

use super::stress::particle_volume;

/// gᵢ at or above this stops a run: the model is ill-posed there (docs/model.md §11.1).
pub const GAIN_LIMIT: f64 = 0.95;

/// gᵢ above this draws a warning: with the lagged evaluation the critical ω·Δt of loading falls
/// from about 1.7 at g = 0.5 to 0.41 at 0.55 and 0.1 at 0.7 (docs/model.md §11.2).
pub const GAIN_WARNING: f64 = 0.5;

/// Relative difference below which two gains count as equal when naming the particle.
pub const GAIN_TIE: f64 = 1e-9;

/// gᵢ = 2·Σ_c β·ν·c·A_c·l_ic / (3Vᵢ) from the sum of the contacts' gain numerators (m³) and the
/// particle radius (m).
#[inline]
pub fn particle_gain(gain_sum: f64, radius: f64) -> f64 {
    particle_gain_with_volume(gain_sum, particle_volume(radius))
}

/// gᵢ = 2·Σ_c β·ν·c·A_c·l_ic / (3Vᵢ) with the particle's stress volume Vᵢ (m³) of the variant
/// `mc_volume` ([`super::stress::stress_volume`]; [`particle_gain`] is the sphere's).
#[inline]
pub fn particle_gain_with_volume(gain_sum: f64, volume: f64) -> f64 {
    2.0 * gain_sum / (3.0 * volume)
}

/// Whether `gain` ties with the largest gain `max` (within [`GAIN_TIE`] of it).
#[inline]
pub fn gain_ties(gain: f64, max: f64) -> bool {
    gain >= max - GAIN_TIE * max.abs()
}

/// The largest of the particles' gains `gains` and the particle named for it: of the ids `ids`
/// (one per gain) the lowest among the gains that [`gain_ties`] with the largest; (0, 0) when no
/// gain is positive.
pub fn largest_gain(gains: &[f64], ids: &[u64]) -> (f64, u64) {
    // (never NaN: f64::max passes a NaN over)
    let max = gains.iter().fold(0.0f64, |m, &g| m.max(g));
    if max <= 0.0 {
        return (max, 0);
    }
    let id = gains
        .iter()
        .zip(ids)
        .filter(|(&g, _)| gain_ties(g, max))
        .map(|(_, &id)| id)
        .min()
        .unwrap_or(0);
    (max, id)
}

/// What an engine does with the largest gain of a force evaluation.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum GainVerdict {
    /// Below [`GAIN_WARNING`] (or not a number: other checks catch those).
    Ok,
    /// Above [`GAIN_WARNING`], below [`GAIN_LIMIT`]: warn (once) with [`gain_message`].
    Warn,
    /// At or above [`GAIN_LIMIT`]: stop the run with [`gain_message`].
    Stop,
}

/// The verdict on the largest gain of a force evaluation.
#[inline]
pub fn gain_verdict(gain: f64) -> GainVerdict {
    if gain >= GAIN_LIMIT {
        GainVerdict::Stop
    } else if gain > GAIN_WARNING {
        GainVerdict::Warn
    } else {
        GainVerdict::Ok
    }
}

/// The message of a warning or a stop on the largest gain `gain` of the force evaluation at
/// `step`, reached by `particle` (its id); empty for [`GainVerdict::Ok`].
pub fn gain_message(verdict: GainVerdict, gain: f64, particle: u64, step: u64) -> String {
    match verdict {
        GainVerdict::Ok => String::new(),
        GainVerdict::Stop => format!(
            "multi-contact feedback gain g = {gain:.4} of particle {particle} at step {step} is at \
             or above {GAIN_LIMIT} (docs/model.md §11): the model is ill-posed there; lower the \
             multi-contact prefactor or the load"
        ),
        GainVerdict::Warn => format!(
            "multi-contact feedback gain g = {gain:.4} of particle {particle} at step {step} is \
             above {GAIN_WARNING}: the lagged evaluation is close to its stability limit there \
             (docs/model.md §11.2); the run stops at {GAIN_LIMIT}"
        ),
    }
}

/// The line both engines print after a thermo output when a law has a multi-contact term: the
/// largest gain `max` of the last force evaluation, the particle named for it ([`largest_gain`])
/// and the mean gain over all particles.
pub fn gain_report(max: f64, particle: u64, mean: f64) -> String {
    format!("multi-contact gain: max {max:.4} (particle {particle}), mean {mean:.4} (limit {GAIN_LIMIT})")
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn verdict_thresholds() {
        assert_eq!(gain_verdict(0.5), GainVerdict::Ok);
        assert_eq!(gain_verdict(0.5001), GainVerdict::Warn);
        assert_eq!(gain_verdict(0.9499), GainVerdict::Warn);
        assert_eq!(gain_verdict(0.95), GainVerdict::Stop);
        assert_eq!(gain_verdict(f64::NAN), GainVerdict::Ok);
        let m = gain_message(GainVerdict::Stop, 0.95, 3, 7);
        assert!(
            m.starts_with("multi-contact feedback gain g = 0.9500 of particle 3 at step 7 is at or above 0.95"),
            "{m}"
        );
        assert!(gain_message(GainVerdict::Ok, 0.1, 3, 7).is_empty());
        assert_eq!(
            gain_report(0.23761, 17, 0.0755),
            "multi-contact gain: max 0.2376 (particle 17), mean 0.0755 (limit 0.95)"
        );
    }

    #[test]
    fn gain_of_the_fcc_lattice() {
        // docs/model.md T8: 12 contacts at δ = 10 µm, R = 100 µm, β = 1.3, ν = 0.3:
        // each numerator β·ν·A·l with A = π·R*·δ, l = R − δ/2.
        let (r, d) = (1e-4, 1e-5);
        let numerator = 1.3 * 0.3 * std::f64::consts::PI * 0.5 * r * d * (r - d / 2.0);
        let g = particle_gain(12.0 * numerator, r);
        assert!((g - 0.111150).abs() < 1e-6, "{g}");
    }

    #[test]
    fn largest_names_the_lowest_id_of_a_tie() {
        let gains = [0.2, 0.5 * (1.0 - 1e-12), 0.1, 0.5];
        assert_eq!(largest_gain(&gains, &[7, 9, 3, 4]), (0.5, 4));
        assert_eq!(largest_gain(&gains, &[7, 2, 3, 4]), (0.5, 2));
        assert_eq!(largest_gain(&[0.0, 0.0], &[1, 2]), (0.0, 0));
        assert_eq!(largest_gain(&[], &[]), (0.0, 0));
    }

    #[test]
    fn ties() {
        assert!(gain_ties(0.96, 0.96));
        assert!(gain_ties(0.96 * (1.0 - 1e-12), 0.96));
        assert!(!gain_ties(0.96 * (1.0 - 1e-6), 0.96));
    }
}
