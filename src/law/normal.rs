//! The adhesive elastic–plastic hysteretic normal law (paper Eqs. 6–12, rebuilt in docs/model.md §4).

use super::pair::{ContactConstants, PairLaw};
use super::params::{Exponent, K2Mode, ResetMode};

/// Branch of the hysteretic law on which an evaluation landed (same codes as `mcdem_branch`).
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
#[repr(i32)]
pub enum Branch {
    /// No contact (δ ≤ 0).
    None = 0,
    /// Purely elastic law (k2 ≤ k1).
    Elastic = 1,
    /// Virgin loading, F = k1 δ^n.
    Loading = 2,
    /// Un/reloading on the k2* branch.
    Unloading = 3,
    /// Adhesive branch F = −kc δ^n (δ_max was reset).
    Adhesive = 4,
    /// Plastic overlap saturated (δ_max ≥ δ*_max): elastic with k2.
    Saturated = 5,
}

/// Result of the hysteretic law for one overlap.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct HystereticForce {
    /// F_hys + F0, N (repulsive positive).
    pub force: f64,
    /// The new δ_max (to be stored only when the history is updated), m.
    pub max_overlap: f64,
    /// The unloading/reloading coefficient k2* used, N·m^-n.
    pub unloading_coefficient: f64,
    /// Branch of the law the overlap landed on.
    pub branch: Branch,
}

/// max(stored, current) for δ_max; the current overlap is never NaN here (checked by the caller)
/// and a NaN stored value gives the current overlap, as `f64::max` would, in one comparison.
#[inline(always)]
fn larger(stored: f64, current: f64) -> f64 {
    if stored > current {
        stored
    } else {
        current
    }
}

/// δ^n.
#[inline(always)]
pub fn pow_n(exponent: Exponent, x: f64) -> f64 {
    match exponent {
        Exponent::ThreeHalves => x * x.sqrt(),
        Exponent::Linear => x,
    }
}

/// y^(1/n).
#[inline(always)]
pub fn root_n(exponent: Exponent, y: f64) -> f64 {
    match exponent {
        Exponent::ThreeHalves => (y * y).cbrt(),
        Exponent::Linear => y,
    }
}

/// k2*(δ_max) in the plastic-flow regime (Eq. 10): k1 + (k2 − k1)·δ_max/δ*_max.
/// With an infinite δ*_max (constant-k2 mode) this is k2.
#[inline(always)]
pub fn unloading_coefficient(c: &ContactConstants, max_overlap: f64) -> f64 {
    if c.saturation_overlap.is_finite() {
        if max_overlap >= c.saturation_overlap {
            c.unloading_stiffness_max
        } else {
            c.loading_stiffness + c.unloading_slope * max_overlap
        }
    } else {
        c.unloading_stiffness_max
    }
}

/// Plastic overlap δ0 (Eqs. 10–11): the overlap at which the un/reloading branch reaches zero
/// force (before adding F0).
pub fn plastic_overlap(exponent: Exponent, c: &ContactConstants, max_overlap: f64) -> f64 {
    if !c.plastic {
        return 0.0;
    }
    let k2s = unloading_coefficient(c, max_overlap);
    let reference = max_overlap.min(c.saturation_overlap);
    root_n(exponent, 1.0 - c.loading_stiffness / k2s) * reference
}

/// Energy a contact returns when unloaded from δ along its un/reloading branch
/// F = k2*·(δⁿ − δ0ⁿ) down to δ0 (hysteretic force only, no multi-contact term), J:
/// k2*·((δⁿ⁺¹ − δ0ⁿ⁺¹)/(n + 1) − δ0ⁿ·(δ − δ0)); zero at or below δ0.
pub fn recoverable_energy(exponent: Exponent, k2s: f64, delta: f64, delta0: f64) -> f64 {
    if delta <= delta0 {
        return 0.0;
    }
    let n = match exponent {
        Exponent::ThreeHalves => 1.5,
        Exponent::Linear => 1.0,
    };
    k2s * ((delta.powf(n + 1.0) - delta0.powf(n + 1.0)) / (n + 1.0)
        - delta0.powf(n) * (delta - delta0))
}

impl PairLaw {
    /// [`recoverable_energy`] of a contact with constants `c` at overlap `overlap` and stored
    /// δ_max `max_overlap` (m): along k2*(δ_max) down to δ0 (docs/model.md Eqs. 10–11), or the
    /// elastic branch (k1, δ0 = 0) without plastic flow, J.
    pub fn recoverable_energy(&self, c: &ContactConstants, overlap: f64, max_overlap: f64) -> f64 {
        let max_overlap = max_overlap.max(overlap);
        let exponent = self.options.exponent;
        let (k2s, d0) = if c.plastic {
            (
                unloading_coefficient(c, max_overlap),
                plastic_overlap(exponent, c, max_overlap),
            )
        } else {
            (c.loading_stiffness, 0.0)
        };
        recoverable_energy(exponent, k2s, overlap, d0)
    }
}

/// Pull-off point (Eq. 14): (δ_min, F_min) of the current un/reloading branch, for tests and
/// diagnostics (plastic-flow regime).
pub fn pull_off_point(exponent: Exponent, c: &ContactConstants, max_overlap: f64) -> (f64, f64) {
    let k2s = unloading_coefficient(c, max_overlap);
    let ratio = (k2s - c.loading_stiffness) / (k2s + c.adhesion_stiffness);
    let d_min = root_n(exponent, ratio) * max_overlap;
    (d_min, -c.adhesion_stiffness * pow_n(exponent, d_min))
}

/// Bisection steps of the self-consistent reset (relative width 2^-60 of the bracket).
const SELF_CONSISTENT_RESET_ITERATIONS: usize = 60;

/// New δ_max after the contact reached the adhesive branch at overlap `overlap` (Eq. 16).
/// (Rare: kept out of line, with the constants by value so that the caller's stay in registers.)
#[cold]
#[inline(never)]
fn reset_max_overlap(
    exponent: Exponent,
    reset: ResetMode,
    c: ContactConstants,
    overlap: f64,
    old_max: f64,
    k2s: f64,
) -> f64 {
    let k1 = c.loading_stiffness;
    let kc = c.adhesion_stiffness;
    match reset {
        ResetMode::Liggghts => root_n(exponent, (k2s + kc) / (k2s - k1)) * overlap,
        ResetMode::LiggghtsLinearBug => (k2s + kc) / (k2s - k1) * overlap,
        ResetMode::SelfConsistent => {
            // Solve g(x) = k2*(x)(δⁿ − xⁿ) + k1 xⁿ + kc δⁿ = 0 on (δ, min(δ_max, δ*_max)]:
            // g(δ) = (k1 + kc)δⁿ > 0 and g < 0 at the upper end (the point is adhesive there).
            let dn = pow_n(exponent, overlap);
            let g = |x: f64| {
                let xn = pow_n(exponent, x);
                unloading_coefficient(&c, x) * (dn - xn) + k1 * xn + kc * dn
            };
            let (mut lo, mut hi) = (overlap, old_max.min(c.saturation_overlap));
            if g(hi) > 0.0 {
                // Only reachable from the saturated regime, whose branch does not depend on δ_max:
                // fall back to the LIGGGHTS formula.
                return root_n(exponent, (k2s + kc) / (k2s - k1)) * overlap;
            }
            for _ in 0..SELF_CONSISTENT_RESET_ITERATIONS {
                let mid = 0.5 * (lo + hi);
                if g(mid) > 0.0 {
                    lo = mid;
                } else {
                    hi = mid;
                }
            }
            0.5 * (lo + hi)
        }
    }
}

/// The hysteretic force F_hys + F0 at overlap `overlap` (> 0), given the stored δ_max
/// (docs/model.md Eqs. 9–16). Pure: the caller stores `max_overlap` if it updates the history.
#[inline]
pub fn hysteretic_force(
    exponent: Exponent,
    reset: ResetMode,
    c: &ContactConstants,
    pull_off_force: f64,
    overlap: f64,
    stored_max_overlap: f64,
) -> HystereticForce {
    let dn = pow_n(exponent, overlap);
    let k2_mode = if c.saturation_overlap.is_finite() || !c.plastic {
        K2Mode::Growing
    } else {
        K2Mode::Constant
    };
    hysteretic_force_with_power(
        exponent,
        k2_mode,
        reset,
        c,
        pull_off_force,
        overlap,
        dn,
        stored_max_overlap,
    )
}

/// [`hysteretic_force`] with δⁿ computed by the caller (`overlap_power`) and the law's k2 mode
/// (which must be the one `c` was computed with).
#[inline(always)]
#[allow(clippy::too_many_arguments)]
pub fn hysteretic_force_with_power(
    exponent: Exponent,
    k2_mode: K2Mode,
    reset: ResetMode,
    c: &ContactConstants,
    pull_off_force: f64,
    overlap: f64,
    overlap_power: f64,
    stored_max_overlap: f64,
) -> HystereticForce {
    let k1 = c.loading_stiffness;
    let dn = overlap_power;
    if !c.plastic {
        return HystereticForce {
            force: k1 * dn + pull_off_force,
            max_overlap: larger(stored_max_overlap, overlap),
            unloading_coefficient: k1,
            branch: Branch::Elastic,
        };
    }
    let kc = c.adhesion_stiffness;
    let max_overlap = larger(stored_max_overlap, overlap); // Eq. 9
    let (k2s, force, branch, new_max);
    if max_overlap >= c.saturation_overlap {
        // Saturated regime (Eq. 11): δ0 frozen, elastic with k2 on loading and unloading.
        k2s = c.unloading_stiffness_max;
        let dsn = c.saturation_power;
        let trial = k2s * (dn - dsn) + k1 * dsn;
        if trial >= -kc * dn {
            (force, branch, new_max) = (trial, Branch::Saturated, max_overlap);
        } else {
            force = -kc * dn;
            branch = Branch::Adhesive;
            new_max = reset_max_overlap(exponent, reset, *c, overlap, max_overlap, k2s);
        }
    } else {
        // Plastic-flow regime (Eq. 10), branch selection of Eq. 13. Here δ_max < δ*_max, and
        // δ*_max is finite exactly when k2* grows (`growing`): k2* = k1 + slope·δ_max, else k2.
        k2s = match k2_mode {
            K2Mode::Growing => c.loading_stiffness + c.unloading_slope * max_overlap,
            K2Mode::Constant => c.unloading_stiffness_max,
        };
        if max_overlap == overlap {
            // Virgin loading, δ_max = δ: Eq. 12's trial is k2*·0 + k1·δⁿ = k1·δⁿ exactly, which
            // Eq. 13 puts on the loading branch. Decided here, so that the common case does not
            // pay for (δ_max)ⁿ.
            (force, branch, new_max) = (k1 * dn, Branch::Loading, max_overlap);
        } else {
            let dmn = pow_n(exponent, max_overlap);
            let trial = k2s * (dn - dmn) + k1 * dmn; // Eq. 12
            if trial >= k1 * dn {
                (force, branch, new_max) = (k1 * dn, Branch::Loading, max_overlap);
            } else if trial > -kc * dn {
                (force, branch, new_max) = (trial, Branch::Unloading, max_overlap);
            } else {
                force = -kc * dn;
                branch = Branch::Adhesive;
                new_max = reset_max_overlap(exponent, reset, *c, overlap, max_overlap, k2s);
            }
        }
    }
    HystereticForce {
        force: force + pull_off_force,
        max_overlap: new_max,
        unloading_coefficient: k2s,
        branch,
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn recoverable_energy_of_a_hertz_contact() {
        // Elastic Hertz (δ0 = 0): E = k·δ^(5/2)/(5/2).
        let e = recoverable_energy(Exponent::ThreeHalves, 3.0, 0.04, 0.0);
        assert!((e - 3.0 * 0.04f64.powf(2.5) / 2.5).abs() < 1e-15);
        assert_eq!(
            recoverable_energy(Exponent::ThreeHalves, 3.0, 0.01, 0.02),
            0.0
        );
        // Linear law: ½k(δ − δ0)².
        let e = recoverable_energy(Exponent::Linear, 2.0, 0.5, 0.2);
        assert!((e - 0.5 * 2.0 * 0.3 * 0.3).abs() < 1e-15);
    }
}
