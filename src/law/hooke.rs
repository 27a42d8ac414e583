//! LIGGGHTS' `model hooke`: a linear spring whose stiffness is chosen per contact so that a
//! Hertzian contact hit at the characteristic velocity v_c would reach the same maximum overlap
//! (LIGGGHTS' normal_model_hooke, with its defaults: no viscous or Stokes damping, kt = kn,
//! tangential damping on). In this law's terms it is the linear exponent (n = 1), elastic
//! (k2 = k1), without adhesion or the multi-contact term, with k1 from
//! [`hooke_stiffness`] instead of a given `LoadingStiffness`:
//!
//! * F_n = k·δ − γ_n·v_n, k = 16/15·√R*·E*·(15·m*·v_c²/(16·√R*·E*))^(1/5);
//! * γ_n = √(4·m*·k·ln²e/(ln²e + π²)) (= 2|β_e|√(m*·k), [`super::damping::damping_coefficient`]);
//! * k_t = k, γ_t = γ_n (the tangential model reads them).
//!
//! R* and m* are those of the pair (R_i and m_i against a wall); E* is Eq. 2.

use super::pair::{PairKind, PairLaw};
use super::params::{Exponent, Material, Options, PairCoefficients, ParamError};
use super::table::{Need, CHARACTERISTIC_VELOCITY, OVERLAP_EXPONENT, PAIR_PARAMS};

/// Hooke's k, N/m, for E* (Pa), √R* (m^½), m* (kg) and the characteristic velocity v_c (m/s).
#[inline]
pub fn hooke_stiffness(
    effective_youngs_modulus: f64,
    sqrt_effective_radius: f64,
    effective_mass: f64,
    characteristic_velocity: f64,
) -> f64 {
    let ye = effective_youngs_modulus * sqrt_effective_radius;
    let v2 = characteristic_velocity * characteristic_velocity;
    16.0 / 15.0 * ye * (15.0 * effective_mass * v2 / (16.0 * ye)).powf(0.2)
}

impl PairLaw {
    /// LIGGGHTS `model hooke` for two materials: `coefficients` as for `model hertz`
    /// ([`PairCoefficients::hertz`]: restitution, friction, rolling friction; elastic, no
    /// adhesion, β = 0, no `LoadingStiffness`), `options` with the linear exponent,
    /// `characteristic_velocity` (LIGGGHTS' `characteristicVelocity`, m/s) > 0.
    pub fn hooke(
        material_i: &Material,
        material_j: &Material,
        coefficients: &PairCoefficients,
        options: &Options,
        kind: PairKind,
        characteristic_velocity: f64,
    ) -> Result<PairLaw, ParamError> {
        CHARACTERISTIC_VELOCITY.check(characteristic_velocity)?;
        if options.exponent != Exponent::Linear {
            return Err(ParamError {
                name: OVERLAP_EXPONENT.name,
                value: 1.5,
                allowed: "1 (model hooke is linear)".into(),
            });
        }
        // Model hooke reads the coefficients of model hertz only: the others keep the
        // defaults of the table (k comes from characteristicVelocity, not LoadingStiffness).
        let c = coefficients;
        for p in PAIR_PARAMS
            .iter()
            .filter(|p| matches!(p.need, Need::Mcdem | Need::Optional | Need::LinearExponent))
        {
            let (value, default) = ((p.get)(c), p.default.unwrap_or(0.0));
            if value != default {
                return Err(ParamError {
                    name: p.name,
                    value,
                    allowed: format!("{default} (model hooke does not use {})", p.symbol).into(),
                });
            }
        }
        // The linear exponent's check wants a positive LoadingStiffness: pass one, keep 0.
        let mut placeholder = *c;
        placeholder.loading_stiffness = 1.0;
        let mut law = PairLaw::new(material_i, material_j, &placeholder, options, kind)?;
        law.coefficients.loading_stiffness = 0.0;
        law.characteristic_velocity = characteristic_velocity;
        Ok(law)
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::law::{ContactHistory, ContactInput};
    use nalgebra::Vector3;

    /// E = 5 MPa and ν.
    fn material(poissons_ratio: f64) -> Material {
        Material {
            youngs_modulus: 5e6,
            poissons_ratio,
        }
    }

    /// The options of model hooke: the linear exponent.
    const LINEAR: Options = Options {
        exponent: Exponent::Linear,
        ..Options::DEFAULT
    };

    fn law(kind: PairKind) -> PairLaw {
        let m = material(0.45);
        let c = PairCoefficients::hertz(0.7, 0.5);
        PairLaw::hooke(&m, &m, &c, &LINEAR, kind, 2.0).unwrap()
    }

    /// k, γ_n, k_t and the force against the formulas written out by hand, for a pair and a
    /// wall contact (R = 5 mm, ρ = 2500 kg/m³, E = 5 MPa, ν = 0.45, e = 0.7, v_c = 2 m/s: the
    /// meshGran example's particles).
    #[test]
    fn hooke_force_is_the_linear_spring_of_liggghts() {
        let r = 0.005;
        let m = 2500.0 * 4.0 / 3.0 * std::f64::consts::PI * r * r * r;
        for (kind, reff, meff) in [
            (PairKind::Particle, r / 2.0, m / 2.0),
            (PairKind::Wall, r, m),
        ] {
            let l = law(kind);
            let ye = 1.0 / (2.0 * (1.0 - 0.45f64 * 0.45) / 5e6);
            let k = 16.0 / 15.0
                * reff.sqrt()
                * ye
                * (15.0 * meff * 4.0 / (16.0 * reff.sqrt() * ye)).powf(0.2);
            let ln = 0.7f64.ln();
            let gn = (4.0 * meff * k * ln * ln / (ln * ln + std::f64::consts::PI.powi(2))).sqrt();
            let c = l.contact_constants(r, r, m, m);
            assert!((c.loading_stiffness / k - 1.0).abs() < 1e-14, "{kind:?}");
            let mut h = ContactHistory::default();
            // i above j, moving down at 0.1 m/s: approaching, v_n = −0.1 m/s.
            let (delta, vn) = (1e-5, -0.1);
            let input = ContactInput {
                radius_i: r,
                radius_j: r,
                mass_i: m,
                mass_j: m,
                overlap: delta,
                normal: Vector3::z(),
                velocity_i: Vector3::new(0.0, 0.0, vn),
                dt: 1e-5,
                ..ContactInput::default()
            };
            let out = l.evaluate(&input, &mut h).unwrap();
            assert!((out.kt / k - 1.0).abs() < 1e-14 && (out.gammat / gn - 1.0).abs() < 1e-12);
            let want = k * delta - gn * vn;
            assert!(
                (out.normal_force / want - 1.0).abs() < 1e-12,
                "{kind:?}: {} against {want}",
                out.normal_force
            );
        }
    }

    #[test]
    fn hooke_refuses_what_it_cannot_be() {
        let m = material(0.3);
        let c = PairCoefficients::hertz(0.7, 0.5);
        let k = PairKind::Particle;
        assert!(PairLaw::hooke(&m, &m, &c, &LINEAR, k, 0.0).is_err());
        assert!(PairLaw::hooke(&m, &m, &c, &Options::DEFAULT, k, 1.0).is_err());
        let mut plastic = c;
        plastic.unloading_stiffness = 2.0;
        let e = PairLaw::hooke(&m, &m, &plastic, &LINEAR, k, 1.0).unwrap_err();
        assert_eq!(e.name, "UnloadingStiffness");
    }
}
