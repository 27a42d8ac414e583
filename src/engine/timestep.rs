//! Stable time-step estimates (docs/model.md §12).

use std::fmt;

pub use crate::law::timestep::rayleigh_timestep;

/// The time-step estimates of a scene, for printing and for refusing a too-large step.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct TimestepReport {
    /// The time step in use, s.
    pub dt: f64,
    /// Smallest Rayleigh time step over the particles (None without materials), s.
    pub rayleigh: Option<f64>,
    /// 2/ω_max of the current contacts (docs/model.md §12: Δt ≤ C·2/ω_max with C ≈ 0.1–0.2), s;
    /// None without contacts.
    pub contact: Option<f64>,
}

/// 2/ω_max of the current contacts with where it comes from (`Simulation::contact_stability`).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct ContactStability {
    /// 2/ω_max, s.
    pub two_over_omega: f64,
    /// Id of the particle with the largest K_i/m_i.
    pub particle: u64,
    /// The other side of that particle's stiffest contact: a particle id, None for a wall.
    pub partner: Option<u64>,
}

impl TimestepReport {
    /// dt as a fraction of the Rayleigh time step.
    pub fn rayleigh_fraction(&self) -> Option<f64> {
        self.rayleigh.map(|r| self.dt / r)
    }

    /// dt as a fraction of 2/ω_max (the C of docs/model.md §12).
    pub fn contact_fraction(&self) -> Option<f64> {
        self.contact.map(|c| self.dt / c)
    }
}

impl fmt::Display for TimestepReport {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        write!(f, "time step {:.3e} s", self.dt)?;
        match self.rayleigh {
            Some(r) => write!(f, "; Rayleigh {:.3e} s ({:.1} %)", r, 100.0 * self.dt / r)?,
            None => write!(f, "; Rayleigh n/a (no materials)")?,
        }
        match self.contact {
            Some(c) => write!(
                f,
                "; contact 2/omega_max {:.3e} s (C = {:.3})",
                c,
                self.dt / c
            ),
            None => write!(f, "; contact estimate n/a (no contacts)"),
        }
    }
}

/// An adaptive time step (`fix dt/adapt/mcdem`, docs/model.md §12 "Adaptive time step"): Δt
/// follows the current stable estimate 2/ω_max so that C = Δt/(2/ω_max) stays at most
/// `fraction`.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct AdaptiveTimestep {
    /// F, the promised ceiling of C.
    pub fraction: f64,
    /// The step aims at C = F·(1 − margin), leaving room for the contacts to stiffen between
    /// two estimates.
    pub margin: f64,
    /// Largest relative increase of Δt from one step to the next (decreases are not bounded:
    /// stability first).
    pub growth: f64,
    /// Δt at most this fraction of the smallest Rayleigh time step.
    pub rayleigh: f64,
    /// Lower bound of Δt, s (None: none). A bound that binds can break the promise; the run
    /// reports the C it reached.
    pub min: Option<f64>,
    /// Upper bound of Δt, s (None: none).
    pub max: Option<f64>,
}

impl AdaptiveTimestep {
    /// The rule for the ceiling `fraction` with the defaults of `fix dt/adapt/mcdem`: margin
    /// 0.1, growth 0.01, rayleigh 0.2, no bounds.
    pub fn new(fraction: f64) -> AdaptiveTimestep {
        AdaptiveTimestep {
            fraction,
            margin: 0.1,
            growth: 0.01,
            rayleigh: 0.2,
            min: None,
            max: None,
        }
    }

    /// The time step aimed at from the current contacts' 2/ω_max (`contact`, s; None without
    /// contacts), its value at the previous estimate (`previous`) and the smallest Rayleigh
    /// step (`rayleigh`, s): the smallest of F·(1 − margin)·2/ω_max·q, `rayleigh`·Δt_R and
    /// `max`, then at least `min`. q = min(1, contact/previous) extrapolates a stiffening over
    /// the last interval to the next one. None when none of the three upper limits exists.
    pub fn target(
        &self,
        contact: Option<f64>,
        previous: Option<f64>,
        rayleigh: Option<f64>,
    ) -> Option<f64> {
        let trend = |t: f64| match previous {
            Some(p) if p > 0.0 => (t / p).min(1.0),
            _ => 1.0,
        };
        let limits = [
            contact.map(|t| self.fraction * (1.0 - self.margin) * t * trend(t)),
            rayleigh.map(|t| self.rayleigh * t),
            self.max,
        ];
        let t = limits.into_iter().flatten().reduce(f64::min)?;
        Some(self.min.map_or(t, |m| t.max(m)))
    }

    /// The next step's Δt from the current `dt` and the `target`: down to the target at once,
    /// up by at most the factor 1 + `growth`.
    pub fn next(&self, dt: f64, target: f64) -> f64 {
        if target <= dt {
            target
        } else {
            target.min(dt * (1.0 + self.growth))
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::law::Material;

    #[test]
    fn adaptive_target_and_growth() {
        // the defaults: margin 0.1, growth 0.01
        let a = AdaptiveTimestep {
            rayleigh: 0.25,
            max: Some(1e-7),
            ..AdaptiveTimestep::new(0.2)
        };
        // contact-limited: 0.2 × 0.9 × 1e-8
        let t = a.target(Some(1e-8), None, Some(1e-6)).unwrap();
        assert!((t - 1.8e-9).abs() < 1e-24, "{t}");
        // stiffening by 10 % over the last interval: 10 % less again
        let t = a.target(Some(1e-8), Some(1.25e-8), Some(1e-6)).unwrap();
        assert!((t - 1.44e-9).abs() < 1e-22, "{t}");
        // softening is not extrapolated
        assert_eq!(
            a.target(Some(1e-8), Some(0.5e-8), None),
            a.target(Some(1e-8), None, None)
        );
        // Rayleigh-limited without contacts, max-limited without materials
        assert_eq!(a.target(None, None, Some(1e-7)), Some(2.5e-8));
        assert_eq!(a.target(None, None, None), Some(1e-7));
        let free = AdaptiveTimestep { max: None, ..a };
        assert_eq!(free.target(None, None, None), None);
        let floor = AdaptiveTimestep {
            min: Some(5e-9),
            ..a
        };
        assert_eq!(floor.target(Some(1e-8), None, None), Some(5e-9));
        // down at once, up by 1 % a step
        assert_eq!(a.next(2e-9, 1e-9), 1e-9);
        assert!((a.next(1e-9, 2e-9) - 1.01e-9).abs() < 1e-24);
        assert_eq!(a.next(1e-9, 1.005e-9), 1.005e-9);
    }

    #[test]
    fn rayleigh_matches_model_table() {
        // docs/model.md §13.2: MCC-A, d = x10 = 82.9 µm → 5.55e-7 s
        let m = Material {
            youngs_modulus: 2.58e8,
            poissons_ratio: 0.3,
        };
        let dt = rayleigh_timestep(82.9e-6 / 2.0, 1541.1, &m);
        assert!((dt / 5.55e-7 - 1.0).abs() < 5e-3, "{dt}");
    }
}
