//! Particle size distributions given as x10/x50/x90 of the volume distribution Q3 (paper
//! Table 1), fitted by a two-piece log-normal or an RRSB law, optionally truncated, and the
//! particle count they imply in a box (docs/model.md §13.1).

use rand::Rng;

/// Φ⁻¹(0.9): the standard-normal quantile of x90 (and −x10).
const Z90: f64 = 1.281_551_565_544_600_4;

/// Standard normal cumulative distribution.
fn phi(t: f64) -> f64 {
    0.5 * libm::erfc(-t / std::f64::consts::SQRT_2)
}

/// A volume-based (Q3) size distribution, x in m.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum Distribution {
    /// ln x normal with median x50 and different spreads below and above it, so that it passes
    /// through x10, x50 and x90 exactly.
    TwoPieceLogNormal {
        /// Median diameter x50, m.
        x50: f64,
        /// Standard deviation of ln x below the median (ln(x50/x10)/Φ⁻¹(0.9)).
        sigma_low: f64,
        /// Standard deviation of ln x above the median (ln(x90/x50)/Φ⁻¹(0.9)).
        sigma_high: f64,
    },
    /// Rosin–Rammler–Sperling–Bennett Q3 = 1 − exp(−(x/x′)ⁿ) through x10 and x90.
    Rrsb {
        /// Characteristic diameter x′ (Q3(x′) = 1 − 1/e), m.
        scale: f64,
        /// Uniformity exponent n, > 0.
        exponent: f64,
    },
}

impl Distribution {
    /// The two-piece log-normal through x10 < x50 < x90 (m).
    pub fn two_piece_lognormal(x10: f64, x50: f64, x90: f64) -> Result<Self, String> {
        check_order(x10, x50, x90)?;
        Ok(Distribution::TwoPieceLogNormal {
            x50,
            sigma_low: (x50 / x10).ln() / Z90,
            sigma_high: (x90 / x50).ln() / Z90,
        })
    }

    /// The RRSB law through x10 and x90 (m).
    pub fn rrsb(x10: f64, x90: f64) -> Result<Self, String> {
        check_order(x10, 0.5 * (x10 + x90), x90)?;
        let (l10, l90) = (-(0.9f64).ln(), -(0.1f64).ln());
        let exponent = (l90 / l10).ln() / (x90 / x10).ln();
        Ok(Distribution::Rrsb {
            scale: x90 / l90.powf(1.0 / exponent),
            exponent,
        })
    }

    /// Q3(x): the volume fraction of particles smaller than x.
    pub fn cdf(&self, x: f64) -> f64 {
        if x <= 0.0 {
            return 0.0;
        }
        match *self {
            Distribution::TwoPieceLogNormal { .. } => {
                let (u, s) = self.log_normal_branch(x);
                phi(u / s)
            }
            Distribution::Rrsb { scale, exponent } => 1.0 - (-(x / scale).powf(exponent)).exp(),
        }
    }

    /// dQ3/d(ln x).
    pub fn density_ln(&self, x: f64) -> f64 {
        match *self {
            Distribution::TwoPieceLogNormal { .. } => {
                let (u, s) = self.log_normal_branch(x);
                (-0.5 * (u / s).powi(2)).exp() / (s * (2.0 * std::f64::consts::PI).sqrt())
            }
            Distribution::Rrsb { scale, exponent } => {
                let r = (x / scale).powf(exponent);
                exponent * r * (-r).exp()
            }
        }
    }

    /// A two-piece log-normal's u = ln(x/x50) at x and the σ of u's side of x50 (below:
    /// σ_low); NaNs for another distribution.
    fn log_normal_branch(&self, x: f64) -> (f64, f64) {
        match *self {
            Distribution::TwoPieceLogNormal {
                x50,
                sigma_low,
                sigma_high,
            } => {
                let u = (x / x50).ln();
                (u, if u < 0.0 { sigma_low } else { sigma_high })
            }
            Distribution::Rrsb { .. } => (f64::NAN, f64::NAN),
        }
    }

    /// A range that holds all but ~1e-12 of the volume.
    fn support(&self) -> (f64, f64) {
        match *self {
            Distribution::TwoPieceLogNormal {
                x50,
                sigma_low,
                sigma_high,
            } => (
                x50 * (-7.5 * sigma_low).exp(),
                x50 * (7.5 * sigma_high).exp(),
            ),
            Distribution::Rrsb { scale, exponent } => (
                scale * 1e-12f64.powf(1.0 / exponent),
                scale * 28f64.powf(1.0 / exponent),
            ),
        }
    }
}

fn check_order(x10: f64, x50: f64, x90: f64) -> Result<(), String> {
    if x10.is_finite() && x90.is_finite() && 0.0 < x10 && x10 < x50 && x50 < x90 {
        Ok(())
    } else {
        Err(format!(
            "size distribution x10 = {x10:e}, x50 = {x50:e}, x90 = {x90:e} m: need 0 < x10 < x50 < x90"
        ))
    }
}

/// Simpson intervals per integral (in ln x).
const INTERVALS: usize = 4000;

/// A distribution truncated to [lower, upper] (m) and renormalised there.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Truncated {
    /// The distribution before truncation.
    pub distribution: Distribution,
    /// Smallest diameter kept, m (at least the distribution's own lower end).
    pub lower: f64,
    /// Largest diameter kept, m (at most the distribution's own upper end).
    pub upper: f64,
}

impl Truncated {
    /// Truncate; `None` bounds mean "untruncated on that side".
    pub fn new(
        distribution: Distribution,
        lower: Option<f64>,
        upper: Option<f64>,
    ) -> Result<Self, String> {
        let (lo, hi) = distribution.support();
        let lower = lower.unwrap_or(lo).max(lo);
        let upper = upper.unwrap_or(hi).min(hi);
        if !(lower > 0.0 && upper > lower) {
            return Err(format!(
                "truncation [{lower:e}, {upper:e}] m leaves no particles of the distribution"
            ));
        }
        Ok(Truncated {
            distribution,
            lower,
            upper,
        })
    }

    /// Integral of f(x)·dQ3 over the truncation range, by Simpson's rule in ln x.
    fn integrate(&self, f: impl Fn(f64) -> f64) -> f64 {
        let (a, b) = (self.lower.ln(), self.upper.ln());
        let h = (b - a) / INTERVALS as f64;
        let g = |u: f64| {
            let x = u.exp();
            f(x) * self.distribution.density_ln(x)
        };
        let mut sum = g(a) + g(b);
        for k in 1..INTERVALS {
            sum += g(a + h * k as f64) * if k % 2 == 1 { 4.0 } else { 2.0 };
        }
        sum * h / 3.0
    }

    /// Volume fraction of the distribution inside the truncation range.
    pub fn mass_fraction(&self) -> f64 {
        self.distribution.cdf(self.upper) - self.distribution.cdf(self.lower)
    }

    /// Number of particles per m³ of solid: ∫ 6/(πx³) dQ3 over the range, renormalised.
    pub fn number_per_solid_volume(&self) -> f64 {
        let per = |x: f64| 6.0 / (std::f64::consts::PI * x * x * x);
        self.integrate(per) / self.mass_fraction()
    }

    /// Expected particle count in a box of volume `box_volume` (m³) at solid fraction `phi`.
    pub fn count(&self, box_volume: f64, solid_fraction: f64) -> f64 {
        solid_fraction * box_volume * self.number_per_solid_volume()
    }

    /// Number-weighted mean particle volume (m³) and the diameter of that volume (m).
    pub fn number_mean_volume_diameter(&self) -> f64 {
        let v = 1.0 / self.number_per_solid_volume();
        (6.0 * v / std::f64::consts::PI).cbrt()
    }

    /// `n` diameters drawn from the number distribution (q0 ∝ q3/x³) with `rng`.
    pub fn sample_diameters(&self, n: usize, rng: &mut impl Rng) -> Vec<f64> {
        // Cumulative number distribution on a grid in ln x, inverted by bisection + linear
        // interpolation.
        let (a, b) = (self.lower.ln(), self.upper.ln());
        let m = INTERVALS;
        let h = (b - a) / m as f64;
        let weight = |u: f64| {
            let x = u.exp();
            self.distribution.density_ln(x) / (x * x * x)
        };
        let mut cdf = Vec::with_capacity(m + 1);
        cdf.push(0.0);
        for k in 0..m {
            let (u0, u1) = (a + h * k as f64, a + h * (k + 1) as f64);
            let mid = 0.5 * (u0 + u1);
            let area = h / 6.0 * (weight(u0) + 4.0 * weight(mid) + weight(u1));
            cdf.push(cdf[k] + area);
        }
        let total = cdf[m];
        (0..n)
            .map(|_| {
                let target = rng.gen::<f64>() * total;
                let k = cdf.partition_point(|&c| c < target).clamp(1, m);
                let (c0, c1) = (cdf[k - 1], cdf[k]);
                let t = if c1 > c0 {
                    (target - c0) / (c1 - c0)
                } else {
                    0.5
                };
                (a + h * (k as f64 - 1.0 + t)).exp()
            })
            .collect()
    }
}

/// The lower truncation diameter (m) at which the distribution gives `target` particles in the
/// box (bisection on ln x between the support's bottom and x50 or the upper bound).
pub fn lower_cutoff_for_count(
    distribution: Distribution,
    upper: Option<f64>,
    box_volume: f64,
    solid_fraction: f64,
    target: f64,
) -> Result<f64, String> {
    let count = |lower: f64| -> Result<f64, String> {
        Ok(Truncated::new(distribution, Some(lower), upper)?.count(box_volume, solid_fraction))
    };
    let (mut lo, hi_support) = distribution.support();
    let mut hi = upper.unwrap_or(hi_support) * 0.999;
    if count(lo)? < target {
        return Err(format!(
            "even the untruncated distribution gives only {:.0} particles (< {target})",
            count(lo)?
        ));
    }
    if count(hi)? > target {
        return Err(format!(
            "no lower cut-off gives as few as {target} particles"
        ));
    }
    for _ in 0..100 {
        let mid = (lo * hi).sqrt();
        if count(mid)? > target {
            lo = mid;
        } else {
            hi = mid;
        }
    }
    Ok((lo * hi).sqrt())
}

#[cfg(test)]
mod tests {
    use super::*;
    use rand::SeedableRng;

    // docs/model.md §13.1: (0.8 mm)³ at 59 %.
    const BOX: f64 = 0.8e-3 * 0.8e-3 * 0.8e-3;
    const PHI: f64 = 0.59;

    fn mcc_a() -> Distribution {
        Distribution::two_piece_lognormal(82.9e-6, 224.6e-6, 379.3e-6).unwrap()
    }
    fn mcc_p() -> Distribution {
        Distribution::two_piece_lognormal(28.3e-6, 86.5e-6, 173.8e-6).unwrap()
    }

    #[test]
    fn fits_pass_through_the_quantiles() {
        for d in [mcc_a(), Distribution::rrsb(82.9e-6, 379.3e-6).unwrap()] {
            assert!((d.cdf(82.9e-6) - 0.1).abs() < 1e-12);
            assert!((d.cdf(379.3e-6) - 0.9).abs() < 1e-12);
        }
        assert!((mcc_a().cdf(224.6e-6) - 0.5).abs() < 1e-12);
    }

    #[test]
    fn counts_of_model_md_13_1() {
        let n = |d: Distribution, lower: Option<f64>| {
            Truncated::new(d, lower, None)
                .unwrap()
                .count(BOX, PHI)
                .round()
        };
        assert_eq!(n(mcc_a(), None), 779.0);
        assert_eq!(n(mcc_p(), None), 27_310.0);
        assert_eq!(n(mcc_a(), Some(82.9e-6)), 131.0);
        assert_eq!(n(mcc_p(), Some(28.3e-6)), 2_817.0);
        let rrsb_a = Distribution::rrsb(82.9e-6, 379.3e-6).unwrap();
        let rrsb_p = Distribution::rrsb(28.3e-6, 173.8e-6).unwrap();
        assert_eq!(n(rrsb_a, Some(10e-6)), 1_615.0);
        assert_eq!(n(rrsb_p, Some(10e-6)), 12_141.0);
        // Number-mean volume diameter of MCC-A with the fines cut to give 698 particles: docs/model.md
        // prints 93.8 µm; the exact value is (6·φV/(π·698))^(1/3) = 93.85 µm.
        let cut = lower_cutoff_for_count(mcc_a(), None, BOX, PHI, 698.0).unwrap();
        let d = Truncated::new(mcc_a(), Some(cut), None)
            .unwrap()
            .number_mean_volume_diameter();
        assert!((d - 93.85e-6).abs() < 0.01e-6, "{d:e}");
    }

    #[test]
    fn cutoffs_reproducing_the_paper_counts() {
        let a = lower_cutoff_for_count(mcc_a(), None, BOX, PHI, 698.0).unwrap();
        assert!((a - 13.8e-6).abs() < 0.05e-6, "{a:e}");
        let p = lower_cutoff_for_count(mcc_p(), None, BOX, PHI, 1193.0).unwrap();
        assert!((p - 44.4e-6).abs() < 0.05e-6, "{p:e}");
        let rrsb_a = Distribution::rrsb(82.9e-6, 379.3e-6).unwrap();
        let r = lower_cutoff_for_count(rrsb_a, None, BOX, PHI, 698.0).unwrap();
        assert!((r - 21.8e-6).abs() < 0.05e-6, "{r:e}");
    }

    #[test]
    fn sampling_follows_the_number_distribution() {
        let t = Truncated::new(mcc_a(), Some(82.9e-6), None).unwrap();
        let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(7);
        let d = t.sample_diameters(400_000, &mut rng);
        assert!(d.iter().all(|&x| x >= t.lower && x <= t.upper));
        // Mean particle volume of the sample ≈ 1/(number per solid volume).
        let mean_v: f64 = d
            .iter()
            .map(|x| std::f64::consts::PI / 6.0 * x * x * x)
            .sum::<f64>()
            / d.len() as f64;
        let expected = 1.0 / t.number_per_solid_volume();
        assert!(
            (mean_v / expected - 1.0).abs() < 0.01,
            "{mean_v:e} vs {expected:e}"
        );
        // Same seed, same sample.
        let mut again = rand_chacha::ChaCha8Rng::seed_from_u64(7);
        assert_eq!(t.sample_diameters(10, &mut again), d[..10].to_vec());
    }
}
