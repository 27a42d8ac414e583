//! The set-up shared by the contact benchmark and the timing examples (`#[path]`-included):
//! the MODEL.md §17 particle material and the paper's Table 3 pair coefficients for MCC-A.

#![allow(dead_code)]

use mcdem::law::{Material, PairCoefficients};

/// E = 2.58e8 Pa, ν = 0.3 (MODEL.md §17).
pub fn particle() -> Material {
    Material {
        youngs_modulus: 2.58e8,
        poissons_ratio: 0.3,
    }
}

/// Table 3 ratios with e = 0.352, μ = 0.561, μ_r = 0.3 and β = 1.3.
pub fn paper_coefficients() -> PairCoefficients {
    PairCoefficients {
        coefficient_restitution: 0.352,
        coefficient_friction: 0.561,
        coefficient_rolling_friction: 0.3,
        unloading_stiffness: 120.0,
        adhesion_stiffness: 0.5,
        plasticity_depth: 0.99,
        pull_off_force: 0.0,
        multicontact_prefactor: 1.3,
        loading_stiffness: 0.0,
    }
}
