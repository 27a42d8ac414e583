//! Pair constants (docs/model.md §3): effective moduli per type pair, and the per-contact constants
//! that depend on the radii and masses (R*, m*, k1, k2, kc, δ*_max).

use super::contact::NormalInput;
use super::damping::{log_damping_factor, SQRT_FIVE_SIXTHS};
use super::multicontact::{area_over_pi, combine_factor};
use super::normal::pow_n;
use super::params::{
    Exponent, K2Mode, Material, Options, PairCoefficients, ParamError, Rolling, Tangential,
    WallMode,
};
use super::sweep::Evaluation;

/// Whether a pair law describes two particles or a particle against a wall.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum PairKind {
    /// Particle–particle contact: both radii and masses enter R* and m*.
    Particle,
    /// Particle–wall contact: R* = R_i, m* = m_i, the wall immovable.
    Wall,
}

/// A validated law for one type pair (or particle type × wall type), with the constants that do
/// not depend on the particles' sizes. Immutable and cheap to share between threads.
#[derive(Clone, Debug, PartialEq)]
pub struct PairLaw {
    /// Particle pair or particle–wall.
    pub kind: PairKind,
    /// The law's options (docs/model.md decisions table).
    pub options: Options,
    /// The pair's coefficients (restitution, friction, stiffness ratios, β, …).
    pub coefficients: PairCoefficients,
    /// Effective Young's modulus E*, Pa (Eq. 2).
    pub effective_youngs_modulus: f64,
    /// Effective shear modulus G*, Pa (Eq. 3).
    pub effective_shear_modulus: f64,
    /// Pair Poisson ratio ν_eq of the multi-contact term (Eq. 5).
    pub poisson_eq: f64,
    /// Log-damping factor β_e = ln e/√(ln²e + π²) (Eq. 25), ≤ 0.
    pub damping_factor: f64,
    /// γ_n = this × (m*·√(R*δ))^½ for the exponent 3/2: −2√(5/6)·β_e·√(2E*) (Eq. 26 rearranged).
    pub damping_normal_prefactor: f64,
    /// γ_t = this × (m*·√(R*δ))^½: −2√(5/6)·β_e·√(8G*).
    pub damping_tangential_prefactor: f64,
    /// β·ν_eq·c·π/3 with c the combination factor (1 for the sum, ½ for the average):
    /// F_mc = this × (A/π)·(T_i + T_j) in the trace variant (Eqs. 18–20 folded).
    pub multicontact_trace_prefactor: f64,
    /// β·ν_eq·c: the gain numerator of a contact side is this × A × l (docs/model.md Eq. 37).
    pub multicontact_gain_prefactor: f64,
    /// Lagged or consistent evaluation of the multi-contact term in time, with the sweep
    /// parameters (docs/model.md §11.3): read by the engines, not by a contact evaluation.
    pub evaluation: Evaluation,
    /// LIGGGHTS `model hooke`'s characteristic velocity, m/s: when > 0, k1 of each contact is
    /// Hooke's stiffness from R*, m* and E* ([`super::hooke::hooke_stiffness`]); 0 for every
    /// other law. Set by [`PairLaw::hooke`].
    pub characteristic_velocity: f64,
    /// The size-independent parts of the per-contact constants (see [`PairLaw::contact_constants`]).
    scaling: ContactScaling,
}

/// δ*_max = `saturation`·R* (Eq. 8 with k2/(k2−k1) = (k2/k1)/((k2/k1)−1)), (δ*_max)ⁿ =
/// `saturation_power`·R*ⁿ and (k2−k1)/δ*_max = `slope`·k1/R*; infinite / zero when the law cannot
/// saturate (elastic, or constant k2).
#[derive(Clone, Copy, Debug, PartialEq)]
struct ContactScaling {
    plastic: bool,
    saturation: f64,
    saturation_power: f64,
    slope: f64,
}

impl PairLaw {
    /// Validate the inputs and precompute the pair constants.
    pub fn new(
        material_i: &Material,
        material_j: &Material,
        coefficients: &PairCoefficients,
        options: &Options,
        kind: PairKind,
    ) -> Result<PairLaw, ParamError> {
        material_i.validate()?;
        material_j.validate()?;
        coefficients.validate(options.exponent)?;
        let (ei, ni) = (material_i.youngs_modulus, material_i.poissons_ratio);
        let (ej, nj) = (material_j.youngs_modulus, material_j.poissons_ratio);
        let effective_youngs_modulus = 1.0 / ((1.0 - ni * ni) / ei + (1.0 - nj * nj) / ej);
        let effective_shear_modulus =
            1.0 / (2.0 * (2.0 - ni) * (1.0 + ni) / ei + 2.0 * (2.0 - nj) * (1.0 + nj) / ej);
        let poisson_eq = if ni + nj > 0.0 {
            2.0 * ni * nj / (ni + nj)
        } else {
            0.0
        };
        let ratio = coefficients.unloading_stiffness;
        let plastic = ratio > 1.0;
        let scaling = if plastic && options.k2_mode == K2Mode::Growing {
            let saturation = ratio / (ratio - 1.0) * coefficients.plasticity_depth * 2.0;
            ContactScaling {
                plastic,
                saturation,
                saturation_power: pow_n(options.exponent, saturation),
                slope: (ratio - 1.0) / saturation,
            }
        } else {
            ContactScaling {
                plastic,
                saturation: f64::INFINITY,
                saturation_power: f64::INFINITY,
                slope: 0.0,
            }
        };
        let damping_factor = log_damping_factor(coefficients.coefficient_restitution);
        let hertz_damping = -2.0 * SQRT_FIVE_SIXTHS * damping_factor;
        Ok(PairLaw {
            kind,
            options: *options,
            coefficients: *coefficients,
            effective_youngs_modulus,
            effective_shear_modulus,
            poisson_eq,
            damping_factor,
            damping_normal_prefactor: hertz_damping * (2.0 * effective_youngs_modulus).sqrt(),
            damping_tangential_prefactor: hertz_damping * (8.0 * effective_shear_modulus).sqrt(),
            multicontact_trace_prefactor: coefficients.multicontact_prefactor
                * poisson_eq
                * combine_factor(options.mc_combine)
                * (std::f64::consts::PI / 3.0),
            multicontact_gain_prefactor: coefficients.multicontact_prefactor
                * poisson_eq
                * combine_factor(options.mc_combine),
            evaluation: Evaluation::DEFAULT,
            characteristic_velocity: 0.0,
            scaling,
        })
    }

    /// This law with the time evaluation `evaluation` of its multi-contact term, validated
    /// against the law's options ([`Evaluation::validate`]).
    pub fn with_evaluation(mut self, evaluation: Evaluation) -> Result<PairLaw, ParamError> {
        evaluation.validate(&self.options)?;
        self.evaluation = evaluation;
        Ok(self)
    }

    /// Whether this law's contacts have a multi-contact term and feed the gain: β > 0, and for a
    /// wall law `mc_wall mirror` (docs/model.md §5). An inactive law's contacts return zero
    /// gain numerators.
    #[inline]
    pub fn multicontact_active(&self) -> bool {
        self.coefficients.multicontact_prefactor > 0.0
            && (self.kind == PairKind::Particle || self.options.mc_wall == WallMode::Mirror)
    }

    /// A/π of a contact's multi-contact term (Hertz: R*·δ; lens: the intersection circle's a²,
    /// [`area_over_pi`]) at the overlap `delta` the law is evaluated at, or None where the term
    /// is off: β = 0, or a wall contact with `mc_wall off`. `options` and `wall` are the
    /// evaluation's (a compiled instance of the law may fix them).
    #[inline(always)]
    pub(crate) fn multicontact_area_over_pi(
        &self,
        options: &Options,
        wall: bool,
        c: &ContactConstants,
        input: &NormalInput,
        delta: f64,
    ) -> Option<f64> {
        let off = self.coefficients.multicontact_prefactor == 0.0
            || (wall && options.mc_wall == WallMode::Off);
        (!off).then(|| {
            area_over_pi(
                options.mc_area,
                c.effective_radius,
                input.radius_i,
                input.radius_j,
                delta,
                wall,
            )
        })
    }

    /// Whether the law's contacts keep a history: a hysteretic normal law (k2 > k1: δ_max) or
    /// `tangential history` (the tangential displacement).
    pub fn needs_history(&self) -> bool {
        self.coefficients.unloading_stiffness > 1.0
            || self.options.tangential == Tangential::History
            || self.options.rolling == Rolling::Epsd2
    }

    /// Whether the law produces torques (any tangential force or rolling resistance).
    pub fn makes_torque(&self) -> bool {
        self.options.tangential != Tangential::Off || self.options.rolling != Rolling::Off
    }

    /// The law in one line, as `mcdem run` prints each distinct law: E*, the pair coefficients,
    /// the options and the evaluation of the multi-contact term.
    pub fn describe(&self) -> String {
        let c = &self.coefficients;
        format!(
            "E* {:.4e} Pa, e {}, mu {}, mu_r {}, k2/k1 {}, kc/k1 {}, phi_f {}, F0 {} N, beta {}; {} {}",
            self.effective_youngs_modulus,
            c.coefficient_restitution,
            c.coefficient_friction,
            c.coefficient_rolling_friction,
            c.unloading_stiffness,
            c.adhesion_stiffness,
            c.plasticity_depth,
            c.pull_off_force,
            c.multicontact_prefactor,
            self.options.describe(),
            self.evaluation.describe()
        )
    }

    /// Per-contact constants for particle radii `radius_i`, `radius_j` (m) and masses (kg).
    /// For walls `radius_j` and `mass_j` are ignored; `mass_j <= 0` means an immovable partner.
    #[inline(always)]
    pub fn contact_constants(
        &self,
        radius_i: f64,
        radius_j: f64,
        mass_i: f64,
        mass_j: f64,
    ) -> ContactConstants {
        self.constants_from_radii(&self.radius_constants(radius_i, radius_j), mass_i, mass_j)
    }

    /// The part of the per-contact constants that costs a division or a square root (R*, √R*,
    /// the slope of k2*), with the radii it belongs to; see [`RadiusConstants`].
    #[inline(always)]
    pub fn radius_constants(&self, radius_i: f64, radius_j: f64) -> RadiusConstants {
        self.radius_constants_for(self.kind, self.options.exponent, radius_i, radius_j)
    }

    /// [`PairLaw::radius_constants`] with the law's kind and exponent given (by a compiled
    /// instance that fixes them).
    #[inline(always)]
    pub(crate) fn radius_constants_for(
        &self,
        kind: PairKind,
        exponent: Exponent,
        radius_i: f64,
        radius_j: f64,
    ) -> RadiusConstants {
        let effective_radius = match kind {
            PairKind::Wall => radius_i,
            PairKind::Particle => radius_i * radius_j / (radius_i + radius_j),
        };
        let sqrt_effective_radius = effective_radius.sqrt();
        // Eq. 10's slope (k2 − k1)/δ*_max = `slope`·k1/R*, so that the law multiplies.
        let unloading_slope = if self.scaling.saturation.is_finite() {
            self.scaling.slope * self.loading_stiffness(exponent, sqrt_effective_radius)
                / effective_radius
        } else {
            0.0
        };
        RadiusConstants {
            radius_sum: radius_i + radius_j,
            radius_product: radius_i * radius_j,
            effective_radius,
            sqrt_effective_radius,
            unloading_slope,
        }
    }

    /// k1 = 4/3·E*·√R* (n = 3/2) or the given k1 (n = 1), N·m^-n (Eq. 6).
    #[inline(always)]
    fn loading_stiffness(&self, exponent: Exponent, sqrt_effective_radius: f64) -> f64 {
        match exponent {
            Exponent::ThreeHalves => {
                4.0 / 3.0 * self.effective_youngs_modulus * sqrt_effective_radius
            }
            Exponent::Linear => self.coefficients.loading_stiffness,
        }
    }

    /// The per-contact constants from their radius part (see [`PairLaw::contact_constants`]):
    /// multiplications only.
    #[inline(always)]
    pub fn constants_from_radii(
        &self,
        r: &RadiusConstants,
        mass_i: f64,
        mass_j: f64,
    ) -> ContactConstants {
        self.constants_from_radii_for(self.kind, self.options.exponent, r, mass_i, mass_j)
    }

    /// [`PairLaw::constants_from_radii`] with the law's kind and exponent given.
    #[inline(always)]
    pub(crate) fn constants_from_radii_for(
        &self,
        kind: PairKind,
        exponent: Exponent,
        r: &RadiusConstants,
        mass_i: f64,
        mass_j: f64,
    ) -> ContactConstants {
        let effective_mass = match kind {
            PairKind::Wall => mass_i,
            PairKind::Particle => {
                if mass_j > 0.0 {
                    mass_i * mass_j / (mass_i + mass_j)
                } else {
                    mass_i
                }
            }
        };
        let c = &self.coefficients;
        let k = &self.scaling;
        let (effective_radius, sqrt_effective_radius) =
            (r.effective_radius, r.sqrt_effective_radius);
        let loading = if self.characteristic_velocity > 0.0 {
            super::hooke::hooke_stiffness(
                self.effective_youngs_modulus,
                sqrt_effective_radius,
                effective_mass,
                self.characteristic_velocity,
            )
        } else {
            self.loading_stiffness(exponent, sqrt_effective_radius)
        };
        // R*ⁿ
        let radius_power = match exponent {
            Exponent::ThreeHalves => effective_radius * sqrt_effective_radius,
            Exponent::Linear => effective_radius,
        };
        let unloading_max = c.unloading_stiffness * loading;
        // Eq. 8: δ*_max = k2/(k2−k1)·φ_f·2R*; infinite (no saturation) for an elastic law or in
        // constant-k2 mode.
        let (saturation_overlap, saturation_power) = if k.saturation.is_finite() {
            (
                k.saturation * effective_radius,
                k.saturation_power * radius_power,
            )
        } else {
            (f64::INFINITY, f64::INFINITY)
        };
        ContactConstants {
            effective_radius,
            sqrt_effective_radius,
            saturation_power,
            effective_mass,
            loading_stiffness: loading,
            unloading_stiffness_max: unloading_max,
            adhesion_stiffness: c.adhesion_stiffness * loading,
            saturation_overlap,
            unloading_slope: r.unloading_slope,
            plastic: k.plastic,
        }
    }
}

/// The radius part of a contact's constants, for callers that cannot keep [`ContactConstants`]
/// but can store a few numbers per contact (the LIGGGHTS plugin, in LIGGGHTS' contact history):
/// R*, √R* and the slope of k2* cost a division, a square root and a division, the rest of the
/// constants follow by multiplication ([`PairLaw::constants_from_radii`]). Valid for the radii
/// whose sum and product it records ([`RadiusConstants::matches`]); all zero matches no contact.
#[repr(C)]
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct RadiusConstants {
    /// R_i + R_j, m (R_j as given: 0 for a wall).
    pub radius_sum: f64,
    /// R_i·R_j, m².
    pub radius_product: f64,
    /// R*, m.
    pub effective_radius: f64,
    /// √R*, m^½.
    pub sqrt_effective_radius: f64,
    /// (k2 − k1)/δ*_max, N·m^-(n+1) (0 when the law cannot saturate).
    pub unloading_slope: f64,
}

impl RadiusConstants {
    /// Whether these constants were computed for the radii `radius_i`, `radius_j` (either
    /// order; a NaN radius matches nothing).
    #[inline(always)]
    pub fn matches(&self, radius_i: f64, radius_j: f64) -> bool {
        self.radius_sum == radius_i + radius_j && self.radius_product == radius_i * radius_j
    }
}

/// Constants of one contact (depend on the two radii and masses).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct ContactConstants {
    /// R*, m (Eq. 1; R_i for walls).
    pub effective_radius: f64,
    /// √R*, m^½.
    pub sqrt_effective_radius: f64,
    /// (δ*_max)ⁿ, m^n; infinite when the law cannot saturate.
    pub saturation_power: f64,
    /// m*, kg (Eq. 4).
    pub effective_mass: f64,
    /// k1, N·m^-n (Eq. 6).
    pub loading_stiffness: f64,
    /// k2 = (k2/k1)·k1, the ceiling of k2*, N·m^-n.
    pub unloading_stiffness_max: f64,
    /// kc = (kc/k1)·k1, N·m^-n.
    pub adhesion_stiffness: f64,
    /// δ*_max, m (Eq. 8); infinite when the law cannot saturate.
    pub saturation_overlap: f64,
    /// (k2 − k1)/δ*_max, N·m^-(n+1): k2* = k1 + this·δ_max below saturation (Eq. 10); 0 when
    /// the law cannot saturate.
    pub unloading_slope: f64,
    /// k2 > k1: the law is hysteretic (otherwise purely elastic, no history).
    pub plastic: bool,
}

impl ContactConstants {
    /// The constants of a list entry without a law (every value NaN, not plastic): a contact
    /// there stops the run before they are read.
    pub const UNDEFINED: ContactConstants = ContactConstants {
        effective_radius: f64::NAN,
        sqrt_effective_radius: f64::NAN,
        saturation_power: f64::NAN,
        effective_mass: f64::NAN,
        loading_stiffness: f64::NAN,
        unloading_stiffness_max: f64::NAN,
        adhesion_stiffness: f64::NAN,
        saturation_overlap: f64::NAN,
        unloading_slope: f64::NAN,
        plastic: false,
    };
}
