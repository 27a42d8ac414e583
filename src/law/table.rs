//! The one table of the law's parameters: for each, the LIGGGHTS name that the deck's
//! `fix property/global`, the material files, `mcdem deck-include` and the error messages use,
//! its SI unit, allowed range, default and meaning, and the field of [`Material`] or
//! [`PairCoefficients`] it sets. Readers look names up here; they keep no list of their own.

use super::params::{Exponent, Material, PairCoefficients, ParamError};

/// When a deck must give a pair coefficient (the deck reader maps it to the pair style's
/// models; the material files follow [`Param::default`]).
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Need {
    /// Always.
    Always,
    /// With a tangential model, or the mcdem normal model.
    Friction,
    /// With a rolling model.
    Rolling,
    /// With the mcdem normal model.
    Mcdem,
    /// Never: the default stands where it is not given (the mcdem normal model reads it).
    Optional,
    /// With the linear overlap exponent (and then only).
    LinearExponent,
}

/// One parameter: name, unit, range, default, meaning, and where it lives.
#[derive(Clone, Copy)]
pub struct Param<T> {
    /// The LIGGGHTS global-property name (`youngsModulus`, …).
    pub name: &'static str,
    /// The symbol of docs/model.md (`E`, `k2/k1`, …).
    pub symbol: &'static str,
    /// SI unit ("1" for a ratio).
    pub unit: &'static str,
    /// The allowed range, in words, as error messages say it.
    pub allowed: &'static str,
    /// Whether a value lies in the range (finite values only reach it).
    pub ok: fn(f64) -> bool,
    /// The value a material file or a deck may leave out; None: required.
    pub default: Option<f64>,
    /// When a deck must give it.
    pub need: Need,
    /// What it is.
    pub description: &'static str,
    /// The field's value.
    pub get: fn(&T) -> f64,
    /// Set the field.
    pub set: fn(&mut T, f64),
}

impl<T> Param<T> {
    /// Check `value` (finite and in the range); the error names the parameter and the range.
    pub fn check(&self, value: f64) -> Result<(), ParamError> {
        if value.is_finite() && (self.ok)(value) {
            Ok(())
        } else {
            Err(ParamError {
                name: self.name,
                value,
                allowed: self.allowed,
            })
        }
    }
}

/// A table row: name, symbol, unit, allowed range (in words, and as a test), default, when a
/// deck needs it, the struct field, description.
macro_rules! row {
    ($name:literal, $symbol:literal, $unit:literal, $allowed:literal, $ok:expr, $default:expr,
     $need:ident, $field:ident, $description:literal) => {
        Param {
            name: $name,
            symbol: $symbol,
            unit: $unit,
            allowed: $allowed,
            ok: $ok,
            default: $default,
            need: Need::$need,
            description: $description,
            get: |x| x.$field,
            set: |x, v| x.$field = v,
        }
    };
}

/// The per-atom-type elastic properties, in deck order. ν in [0, 0.5] as LIGGGHTS 3.8 ("0 <=
/// poissonsRatio <= 0.5 required"): ν = 0.5 (an incompressible solid) leaves every Hertz/Hooke
/// constant finite, E* = E/(1 − ν²) and G* = E/(2(2 − ν)(1 + ν)) included; nothing in the law
/// divides by 1 − 2ν.
#[rustfmt::skip]
pub const MATERIAL_PARAMS: [Param<Material>; 2] = [
    row!("youngsModulus", "E", "Pa", "> 0 Pa", |v| v > 0.0, None, Always, youngs_modulus, "Young's modulus"),
    row!("poissonsRatio", "ν", "1", "[0, 0.5]", |v| (0.0..=0.5).contains(&v), None, Always, poissons_ratio, "Poisson's ratio"),
];

/// The per-type-pair coefficients, in deck order (the order `mcdem deck-include` writes).
/// `LoadingStiffness`'s range is the 3/2 exponent's; [`check_pair`] holds the linear one's.
#[rustfmt::skip]
pub const PAIR_PARAMS: [Param<PairCoefficients>; 9] = [
    row!("coefficientRestitution", "e", "1", "(0.05, 1]", |v| v > 0.05 && v <= 1.0, None, Always,
         coefficient_restitution, "coefficient of restitution (sets the normal damping)"),
    row!("coefficientFriction", "μ", "1", ">= 0", |v| v >= 0.0, None, Friction,
         coefficient_friction, "sliding friction coefficient (Coulomb limit of the tangential force)"),
    row!("coefficientRollingFriction", "μ_r", "1", ">= 0", |v| v >= 0.0, Some(0.0), Rolling,
         coefficient_rolling_friction, "rolling friction coefficient (limit of the rolling torque)"),
    row!("UnloadingStiffness", "k2/k1", "1", ">= 1 (k2/k1)", |v| v >= 1.0, Some(1.0), Mcdem,
         unloading_stiffness, "unloading over loading stiffness (1: purely elastic)"),
    row!("coefficientAdhesionStiffness", "kc/k1", "1", ">= 0 (kc/k1)", |v| v >= 0.0, Some(0.0), Mcdem,
         adhesion_stiffness, "adhesion over loading stiffness"),
    row!("coefficientPlasticityDepth", "φ_f", "1", "(0, 1)", |v| v > 0.0 && v < 1.0, Some(0.5), Mcdem,
         plasticity_depth, "plasticity depth: the fraction of the largest overlap where k2 saturates"),
    row!("multicontactPrefactor", "β", "1", ">= 0", |v| v >= 0.0, Some(0.0), Mcdem,
         multicontact_prefactor, "prefactor of the multi-contact term β·ν·A·P (0: the pairwise law)"),
    row!("pullOffForce", "F0", "N", "finite (N)", |_| true, Some(0.0), Optional,
         pull_off_force, "pull-off force offset (attraction if < 0)"),
    row!("LoadingStiffness", "k1", "N/m", "0 (k1 = 4/3 E* sqrt(R*) is derived for the exponent 3/2)",
         |v| v == 0.0, Some(0.0), LinearExponent,
         loading_stiffness, "loading stiffness k1, given for the linear exponent only"),
];

/// The entry named `name`, if the table has one.
pub fn pair_param(name: &str) -> Option<&'static Param<PairCoefficients>> {
    PAIR_PARAMS.iter().find(|p| p.name == name)
}

/// The entry named `name`, if the table has one.
pub fn material_param(name: &str) -> Option<&'static Param<Material>> {
    MATERIAL_PARAMS.iter().find(|p| p.name == name)
}

/// Check every pair coefficient in table order, `LoadingStiffness` against the exponent's
/// range; the error names the first bad one.
pub fn check_pair(c: &PairCoefficients, exponent: Exponent) -> Result<(), ParamError> {
    for p in &PAIR_PARAMS {
        let v = (p.get)(c);
        if p.need == Need::LinearExponent && exponent == Exponent::Linear {
            Param {
                allowed: "> 0 N/m (required by the linear exponent)",
                ok: |v| v > 0.0,
                ..*p
            }
            .check(v)?;
        } else {
            p.check(v)?;
        }
    }
    Ok(())
}

/// Check both material parameters in table order; the error names the first bad one.
pub fn check_material(m: &Material) -> Result<(), ParamError> {
    MATERIAL_PARAMS.iter().try_for_each(|p| p.check((p.get)(m)))
}

/// `youngsModulus` (`mcdem deck-include` may write it as a scaled variable).
pub const YOUNGS_MODULUS: &Param<Material> = &MATERIAL_PARAMS[0];

/// `multicontactPrefactor` β (`mcdem deck-include --beta-variable`, `mcdem contact --beta`).
pub const MULTICONTACT_PREFACTOR: &Param<PairCoefficients> = &PAIR_PARAMS[6];

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_ranges_at_their_bounds() {
        let pair = |name: &str, v: f64, exponent| {
            let mut c = PairCoefficients::hertz(0.5, 0.5);
            c.loading_stiffness = if exponent == Exponent::Linear {
                1e3
            } else {
                0.0
            };
            let p = PAIR_PARAMS.iter().find(|p| p.name == name).unwrap();
            (p.set)(&mut c, v);
            check_pair(&c, exponent).is_ok()
        };
        let e = Exponent::ThreeHalves;
        assert!(!pair("coefficientRestitution", 0.05, e) && pair("coefficientRestitution", 1.0, e));
        assert!(!pair("UnloadingStiffness", 0.99, e) && pair("UnloadingStiffness", 1.0, e));
        assert!(!pair("coefficientPlasticityDepth", 1.0, e));
        assert!(!pair("multicontactPrefactor", -0.1, e) && !pair("pullOffForce", f64::NAN, e));
        assert!(
            !pair("LoadingStiffness", 1e3, e) && !pair("LoadingStiffness", 0.0, Exponent::Linear)
        );
        let nu = |v| {
            check_material(&Material {
                youngs_modulus: 1e9,
                poissons_ratio: v,
            })
            .is_ok()
        };
        assert!(nu(0.0) && nu(0.5) && !nu(0.51) && !nu(-0.01));
    }

    #[test]
    fn the_defaults_are_the_elastic_pair() {
        let hertz = PairCoefficients::hertz(0.5, 0.5);
        for p in &PAIR_PARAMS {
            if let Some(d) = p.default {
                assert_eq!((p.get)(&hertz), d, "{}", p.name);
            }
        }
    }
}
