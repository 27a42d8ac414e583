//! The reference values of docs/model.md §17 (T1–T12), reproduced through the public law API.
//! Values are compared to within half a unit of their last printed digit (`assert_printed`).

mod common;

use common::*;
use mcdem::law::normal::{hysteretic_force, plastic_overlap, pull_off_point};
use mcdem::law::stability::{consistent_amplification, lagged_amplification, simulate_lagged};
use mcdem::law::stress::{branch_length, particle_volume, trace_contribution};
use mcdem::law::{
    multicontact, Branch, ContactHistory, ContactInput, Exponent, K2Mode, Options,
    PairCoefficients, PairLaw, PressureMode, ResetMode, Rolling,
};
use nalgebra::Vector3;

fn input(overlap: f64) -> ContactInput<'static> {
    contact_input(overlap, R, R)
}

#[test]
fn common_setup_constants() {
    let law = law(PairCoefficients::hertz(0.352, 0.5), Options::default());
    assert_printed(law.effective_youngs_modulus, "1.417582e8");
    assert_printed(law.effective_shear_modulus, "2.918552e7");
    let c = law.contact_constants(R, R, mass(R), mass(R));
    assert_printed(c.loading_stiffness, "1.336510e6");
    assert_printed(c.effective_radius, "5e-5");
    assert_printed(particle_volume(R), "4.188790e-12");
    assert_printed(mass(R), "6.455345e-9");
    assert_printed(c.effective_mass, "3.227672e-9");
}

#[test]
fn t1_hertz_with_damping() {
    let law = law(PairCoefficients::hertz(0.352, 0.5), Options::default());
    assert_printed(law.damping_factor, "-0.315392");
    let mut inp = input(2e-6);
    inp.velocity_j = Vector3::new(0.1, 0.0, 0.0); // j approaches i at 0.1 m/s: v_n = −0.1
    let mut h = ContactHistory::default();
    let out = law.evaluate(&inp, &mut h).unwrap();
    assert_printed(out.sn, "2.835165e3");
    assert_printed(out.kt, "2.334842e3");
    assert_printed(out.gamman, "1.741903e-3");
    assert_printed(out.gammat, "1.580752e-3");
    assert_printed(out.elastic_normal_force, "3.780220e-3");
    assert_printed(out.damping_force, "1.741903e-4");
    assert_printed(out.normal_force, "3.954410e-3");
    assert_eq!(out.branch, Branch::Elastic);
    for (delta, printed) in [
        (4e-6, "1.089922455e-2"),
        (10e-6, "4.252461730e-2"),
        (20e-6, "1.198508047e-1"),
    ] {
        let mut inp = input(delta);
        inp.velocity_j = Vector3::new(0.1, 0.0, 0.0);
        let out = law.evaluate(&inp, &mut ContactHistory::default()).unwrap();
        assert_printed(out.normal_force, printed);
    }
}

/// T2: Luding's n = 1 law driven step by step (Δδ = 1e-10 m).
fn t2_law() -> PairLaw {
    let c = PairCoefficients {
        coefficient_restitution: 1.0,
        coefficient_friction: 0.0,
        coefficient_rolling_friction: 0.0,
        unloading_stiffness: 5.0,
        adhesion_stiffness: 0.5,
        plasticity_depth: 0.05,
        pull_off_force: 0.0,
        multicontact_prefactor: 0.0,
        loading_stiffness: 1000.0,
    };
    let o = Options {
        exponent: Exponent::Linear,
        ..Options::default()
    };
    law(c, o)
}

/// Drive a contact through `legs` (targets in units of 1e-10 m), checking `(position, force)`
/// pairs when the step lands on them, in order. Returns the history at the end.
fn drive(law: &PairLaw, legs: &[i64], checks: &[(usize, i64, &str)]) -> ContactHistory {
    let mut h = ContactHistory::default();
    let mut k: i64 = 0;
    let mut checked = 0;
    for (leg, &target) in legs.iter().enumerate() {
        while k != target {
            k += if target > k { 1 } else { -1 };
            let out = law.evaluate(&input(k as f64 * 1e-10), &mut h).unwrap();
            for &(l, at, printed) in checks {
                if l == leg && at == k {
                    assert_printed(out.normal_force, printed);
                    checked += 1;
                }
            }
        }
    }
    assert_eq!(checked, checks.len(), "every check point was reached");
    h
}

#[test]
fn t2_luding_loop() {
    let law = t2_law();
    let c = law.contact_constants(R, R, mass(R), mass(R));
    assert_printed(c.saturation_overlap, "6.25e-6");
    // Legs: load to 3 µm, unload to 1.8, reload to 2.6, unload to 1.6 (δ_max check), then on.
    let checks = [
        (0, 10_000, "1.000e-3"),
        (0, 30_000, "3.000e-3"),
        (1, 25_000, "1.540e-3"),
        (1, 20_000, "8.0e-5"),
        (1, 18_000, "-5.04e-4"),
        (2, 21_000, "3.72e-4"),
        (2, 26_000, "1.832e-3"),
        (3, 21_000, "3.72e-4"),
        (3, 16_000, "-8.00e-4"),
    ];
    let h = drive(&law, &[30_000, 18_000, 26_000, 16_000], &checks);
    assert_printed(h.max_overlap, "2.895194e-6");
    // At 3 µm: k2* = 2920 N/m and δ0 = 1.97260e-6 m.
    assert_printed(mcdem::law::normal::unloading_coefficient(&c, 3e-6), "2920");
    assert_printed(plastic_overlap(Exponent::Linear, &c, 3e-6), "1.97260e-6");
    // Continue: 1.1 µm, 0.1 µm, then separation clears the history.
    let mut h = h;
    let mut last = 0.0;
    for k in (-4_000..16_000).rev() {
        let out = law.evaluate(&input(k as f64 * 1e-10), &mut h).unwrap();
        if k == 11_000 {
            assert_printed(out.normal_force, "-5.50e-4");
        }
        if k == 1_000 {
            assert_printed(out.normal_force, "-5.0e-5");
        }
        last = out.normal_force;
    }
    assert_eq!(last, 0.0);
    assert_eq!(h, ContactHistory::default());
}

#[test]
fn t2_luding_saturation() {
    let law = t2_law();
    let checks = [
        (0, 60_000, "6.000e-3"),
        (0, 62_500, "6.250e-3"),
        (0, 65_000, "7.500e-3"),
        (0, 80_000, "1.500e-2"),
        (1, 70_000, "1.000e-2"),
        (1, 50_000, "0.0"),
        (2, 60_000, "5.000e-3"),
    ];
    drive(&law, &[80_000, 50_000, 60_000], &checks);
}

fn t3_law(reset: ResetMode) -> PairLaw {
    let o = Options {
        reset,
        ..Options::default()
    };
    law(paper_coefficients(1.0, 0.0), o)
}

#[test]
fn t3_paper_law() {
    let law = t3_law(ResetMode::Liggghts);
    let c = law.contact_constants(R, R, mass(R), mass(R));
    assert_printed(c.saturation_overlap, "9.983193e-5");
    let k1 = c.loading_stiffness;
    let n = Exponent::ThreeHalves;
    assert_printed(
        mcdem::law::normal::unloading_coefficient(&c, 2e-6) / k1,
        "3.384007",
    );
    assert_printed(
        mcdem::law::normal::unloading_coefficient(&c, 5e-6) / k1,
        "6.960017",
    );
    assert_printed(plastic_overlap(n, &c, 5e-6), "4.508805e-6");
    let (d_min, f_min) = pull_off_point(n, &c, 5e-6);
    assert_printed(d_min, "4.305020e-6");
    assert_printed(f_min, "-5.969044e-3");
    assert_printed(f_min / 1.494263e-2, "-0.3995");

    let mut h = ContactHistory::default();
    let mut at = |delta: f64| law.evaluate(&input(delta), &mut h).unwrap();
    let rows: [(f64, &str, Branch); 7] = [
        (2e-6, "3.780220e-3", Branch::Loading),
        (5e-6, "1.494263e-2", Branch::Loading),
        (4.8e-6, "8.765396e-3", Branch::Unloading),
        (4.6e-6, "2.715550e-3", Branch::Unloading),
        (4.4e-6, "-3.204167e-3", Branch::Unloading),
        (4.2e-6, "-5.751962e-3", Branch::Adhesive),
        (4.2e-6, "-5.331010e-3", Branch::Unloading),
    ];
    for (delta, printed, branch) in rows {
        let out = at(delta);
        assert_printed(out.normal_force, printed);
        assert_eq!(out.branch, branch, "branch at {delta:e}");
        if printed == "-5.751962e-3" {
            assert_printed(out.max_overlap, "4.878027e-6");
        }
    }
    let out = at(4.3e-6);
    assert_printed(out.normal_force, "-2.514592e-3");
    assert_printed(out.unloading_coefficient / k1, "6.814624");
    assert_printed(plastic_overlap(n, &c, out.max_overlap), "4.388310e-6");
    for (delta, printed) in [
        (4.6e-6, "6.130825e-3"),
        (4.878e-6, "1.439839e-2"),
        (5.0e-6, "1.494263e-2"),
        (6.0e-6, "1.964260e-2"),
    ] {
        assert_printed(at(delta).normal_force, printed);
    }
}

#[test]
fn t3_self_consistent_reset_is_continuous() {
    let law = t3_law(ResetMode::SelfConsistent);
    let mut h = ContactHistory::default();
    for delta in [2e-6, 5e-6, 4.8e-6, 4.6e-6, 4.4e-6] {
        law.evaluate(&input(delta), &mut h).unwrap();
    }
    let first = law.evaluate(&input(4.2e-6), &mut h).unwrap();
    assert_eq!(first.branch, Branch::Adhesive);
    assert_printed(h.max_overlap, "4.892398e-6");
    let again = law.evaluate(&input(4.2e-6), &mut h).unwrap();
    assert_rel(again.normal_force, first.normal_force, 1e-9);
}

#[test]
fn t4_saturation_three_halves() {
    let mut coefficients = paper_coefficients(1.0, 0.0);
    coefficients.plasticity_depth = 0.01;
    let law = law(coefficients, Options::default());
    let c = law.contact_constants(R, R, mass(R), mass(R));
    assert_printed(c.saturation_overlap, "1.008403e-6");
    let mut h = ContactHistory::default();
    let out = law.evaluate(&input(0.5e-6), &mut h).unwrap();
    assert_printed(out.normal_force, "4.725275e-4");
    assert_printed(
        mcdem::law::normal::unloading_coefficient(&c, 0.5e-6) / c.loading_stiffness,
        "60.0042",
    );
    assert_printed(
        law.evaluate(&input(1.0e-6), &mut h).unwrap().normal_force,
        "1.336510e-3",
    );
    let out = law.evaluate(&input(1.5e-6), &mut h).unwrap();
    assert_printed(out.normal_force, "1.335854e-1");
    assert_eq!(out.branch, Branch::Saturated);
    assert_printed(
        plastic_overlap(Exponent::ThreeHalves, &c, 1.5e-6),
        "1.002793e-6",
    );
    for (delta, printed) in [
        (2.0e-6, "2.925728e-1"),
        (1.99e-6, "2.891748e-1"),
        (1.9e-6, "2.589797e-1"),
    ] {
        assert_printed(
            law.evaluate(&input(delta), &mut h).unwrap().normal_force,
            printed,
        );
    }
}

#[test]
fn t5_elastic_limit() {
    let mut coefficients = paper_coefficients(1.0, 0.0);
    coefficients.unloading_stiffness = 1.0;
    let law = law(coefficients, Options::default());
    let c = law.contact_constants(R, R, mass(R), mass(R));
    assert!(!c.plastic);
    let mut h = ContactHistory::default();
    let out = law.evaluate(&input(2e-6), &mut h).unwrap();
    assert_printed(out.normal_force, "3.780220e-3");
    assert_eq!(out.branch, Branch::Elastic);
    // Unloading retraces the loading curve: no hysteresis.
    law.evaluate(&input(5e-6), &mut h).unwrap();
    assert_printed(
        law.evaluate(&input(2e-6), &mut h).unwrap().normal_force,
        "3.780220e-3",
    );
    // Direct call of the hysteretic function with the same constants.
    let f = hysteretic_force(
        Exponent::ThreeHalves,
        ResetMode::Liggghts,
        &c,
        0.0,
        2e-6,
        0.0,
    );
    assert_printed(f.force, "3.780220e-3");
}

#[test]
fn t6_multicontact_term() {
    let area = multicontact::contact_area(5e-5, 2e-6);
    assert_printed(area, "3.141593e-10");
    let p = multicontact::trace_pressure(3.0 * 10e6, 3.0 * 20e6);
    assert_printed(p, "3.0e7");
    assert_printed(
        multicontact::multicontact_force(1.3, 0.3, area, p),
        "3.675663e-3",
    );
    // Through the full evaluation (elastic law, β = 1.3): F = Hertz + F_mc.
    let mut coefficients = PairCoefficients::hertz(1.0, 0.5);
    coefficients.multicontact_prefactor = 1.3;
    let law = law(coefficients, Options::default());
    let mut inp = input(2e-6);
    inp.trace_i = 3.0 * 10e6;
    inp.trace_j = 3.0 * 20e6;
    let out = law.evaluate(&inp, &mut ContactHistory::default()).unwrap();
    assert_printed(out.multicontact_force, "3.675663e-3");
    assert_printed(out.hysteretic_force, "3.780220e-3");
    // Anisotropic σ = diag(5, 5, 20) MPa.
    let s = [5e6, 5e6, 20e6, 0.0, 0.0, 0.0];
    for normal in [
        Vector3::z(),
        Vector3::x(),
        Vector3::new(1.0, 2.0, 3.0).normalize(),
    ] {
        assert_printed(multicontact::trace_pressure(30e6, 30e6), "2.0e7");
        let _ = normal;
    }
    assert_printed(
        multicontact::lateral_pressure(&s, &s, &Vector3::z()),
        "1.0e7",
    );
    assert_printed(
        multicontact::lateral_pressure(&s, &s, &Vector3::x()),
        "2.5e7",
    );
    // Isotropic: both variants equal 2p.
    let iso = [7e6, 7e6, 7e6, 0.0, 0.0, 0.0];
    let n = Vector3::new(0.3, -0.4, 0.5).normalize();
    assert_rel(multicontact::lateral_pressure(&iso, &iso, &n), 14e6, 1e-12);
    assert_rel(multicontact::trace_pressure(21e6, 21e6), 14e6, 1e-12);
    // Lateral variant through the full evaluation.
    let o = Options {
        pressure: PressureMode::Lateral,
        ..Options::default()
    };
    let law_lat = common::law(coefficients, o);
    let mut inp = input(2e-6);
    inp.normal = Vector3::z();
    inp.stress = Some((&s, &s));
    let out = law_lat
        .evaluate(&inp, &mut ContactHistory::default())
        .unwrap();
    assert_rel(out.multicontact_force, 1.3 * 0.3 * area * 1.0e7, 1e-12);
    inp.stress = None;
    assert!(law_lat
        .evaluate(&inp, &mut ContactHistory::default())
        .is_err());
}

#[test]
fn t7_particle_stress_assembly() {
    let l = branch_length(R, 2e-6, false);
    assert_printed(l, "9.9e-5");
    let s = 2.0 * trace_contribution(l, 0.01);
    assert_printed(s, "1.98e-6");
    let trace = s / particle_volume(R);
    assert_printed(trace, "4.726902e5");
    assert_printed(trace / 3.0, "1.575634e5");
    // Damping does not enter the stress contribution: only the elastic force does.
    let law = law(paper_coefficients(0.352, 0.0), Options::default());
    let still = law
        .evaluate(&input(2e-6), &mut ContactHistory::default())
        .unwrap();
    let mut moving = input(2e-6);
    moving.velocity_j = Vector3::new(0.3, 0.0, 0.0);
    let moving = law
        .evaluate(&moving, &mut ContactHistory::default())
        .unwrap();
    assert!(moving.damping_force.abs() > 0.0);
    assert_eq!(moving.stress_i, still.stress_i);
    assert_eq!(moving.stress_j, still.stress_j);
    assert_rel(still.stress_i, l * still.elastic_normal_force, 1e-15);
}

/// T8: a periodic fcc lattice under isotropic affine compression, all 12 contacts equal.
/// The explicit-lag iteration T⁽ᵏ⁾ → F⁽ᵏ⁺¹⁾ is run through the full contact evaluation.
fn fcc_iterates(delta: f64, steps: usize) -> (Vec<f64>, f64) {
    let law = law(paper_coefficients(0.352, 1.3), Options::default());
    let v = particle_volume(R);
    let mut trace = 0.0;
    let mut forces = Vec::new();
    for _ in 0..steps {
        let mut inp = input(delta);
        inp.trace_i = trace;
        inp.trace_j = trace;
        let out = law.evaluate(&inp, &mut ContactHistory::default()).unwrap();
        forces.push(out.normal_force);
        trace = 12.0 * out.stress_i / v;
    }
    (forces, trace)
}

#[test]
fn t8_fcc_lattice_explicit_lag() {
    let v = particle_volume(R);
    let area = multicontact::contact_area(5e-5, 10e-6);
    let gain = 8.0 * 1.3 * 0.3 * area * branch_length(R, 10e-6, false) / v;
    assert_printed(gain, "0.111150");
    let (forces, trace) = fcc_iterates(10e-6, 200);
    assert_printed(forces[0], "4.226414e-2");
    for (k, printed) in ["4.226414e-2", "4.696180e-2", "4.748395e-2", "4.754198e-2"]
        .iter()
        .enumerate()
    {
        assert_printed(forces[k], printed);
    }
    let f = *forces.last().unwrap();
    assert_printed(f, "4.754924e-2");
    assert_printed(f - forces[0], "5.285098e-3");
    assert_printed(trace, "1.294076e7");
    assert_printed(2.0 * trace / 3.0, "8.627174e6");
    let d = 2.0 * R - 10e-6;
    assert_printed(2.0 * 2f64.sqrt() * f / (d * d), "3.725473e6");
    // Geometric convergence at rate g.
    for k in 1..6 {
        let ratio = (forces[k + 1] - forces[k]) / (forces[k] - forces[k - 1]);
        assert_rel(ratio, gain, 1e-9);
    }

    let (forces, _) = fcc_iterates(30e-6, 400);
    let area = multicontact::contact_area(5e-5, 30e-6);
    let gain = 8.0 * 1.3 * 0.3 * area * branch_length(R, 30e-6, false) / v;
    assert_printed(gain, "0.298350");
    assert_printed(forces[0], "0.2196109");
    let f = *forces.last().unwrap();
    assert_printed(f, "0.3129921");
    let d = 2.0 * R - 30e-6;
    assert_printed(2.0 * 2f64.sqrt() * f / (d * d), "3.063237e7");
}

#[test]
fn t9_wall() {
    let c = paper_coefficients(1.0, 0.0);
    let law = wall_law(c, Options::default());
    assert_printed(law.effective_youngs_modulus, "2.825662e8");
    let k = law.contact_constants(R, 0.0, mass(R), 0.0);
    assert_printed(k.loading_stiffness, "3.767549e6");
    assert_printed(k.saturation_overlap, "1.996639e-4");
    let mut inp = input(2e-6);
    inp.normal = Vector3::z();
    let out = law.evaluate(&inp, &mut ContactHistory::default()).unwrap();
    assert_printed(out.normal_force, "1.065624e-2");
    // Wall branch length R − δ; no MC term on walls by default even with β and a trace.
    assert_rel(out.stress_i, (R - 2e-6) * out.elastic_normal_force, 1e-15);
    assert_eq!(out.stress_j, 0.0);
    let c = paper_coefficients(1.0, 1.3);
    let law = wall_law(c, Options::default());
    inp.trace_i = 3e7;
    let out = law.evaluate(&inp, &mut ContactHistory::default()).unwrap();
    assert_eq!(out.multicontact_force, 0.0);
    // Mirror mode: P = 2T/3 and A = π R δ, with the pair's ν_eq (Eq. 5 of particle and wall).
    let o = Options {
        mc_wall: mcdem::law::WallMode::Mirror,
        ..Options::default()
    };
    let law = wall_law(c, o);
    let out = law.evaluate(&inp, &mut ContactHistory::default()).unwrap();
    assert_printed(law.poisson_eq, "0.304918");
    assert_rel(
        out.multicontact_force,
        1.3 * law.poisson_eq * std::f64::consts::PI * R * 2e-6 * 2.0 * 3e7 / 3.0,
        1e-12,
    );
}

#[test]
fn t10_constant_k2_versus_liggghts_edinburgh() {
    let o = Options {
        k2_mode: K2Mode::Constant,
        reset: ResetMode::LiggghtsLinearBug,
        ..Options::default()
    };
    let law = law(paper_coefficients(1.0, 0.0), o);
    // v = 0.01 m/s, Δt = 1e-8 s: Δδ = 1e-10 m per step.
    let checks = [
        (0, 50_000, "1.494263e-2"),
        (1, 49_500, "-7.359526e-3"),
        (1, 42_000, "-5.751962e-3"),
        (2, 45_000, "-6.379121e-3"),
    ];
    drive(&law, &[50_000, 42_000, 45_000], &checks);
    let o = Options {
        k2_mode: K2Mode::Constant,
        reset: ResetMode::Liggghts,
        ..Options::default()
    };
    let law = self::law(paper_coefficients(1.0, 0.0), o);
    drive(
        &law,
        &[50_000, 42_000, 42_500],
        &[(2, 42_500, "1.170996e-2")],
    );
}

/// T11: LIGGGHTS `hertz tangential history rolling_friction cdt`, replayed step by step.
/// Particle 1 (i) fixed at the origin, particle 2 (j) at (1.98e-4, y, 0) moving with v_y =
/// 0.01 m/s for 12 000 steps, then rotating with ω_z = 100 rad/s for 3 steps.
#[test]
fn t11_tangential_history_and_cdt() {
    let mut c = PairCoefficients::hertz(0.352, 0.561);
    c.coefficient_rolling_friction = 0.3;
    let o = Options {
        rolling: Rolling::Cdt,
        ..Options::default()
    };
    let law = law(c, o);
    let dt = 1e-8;
    let mut h = ContactHistory::default();
    let mut slip_start = None;
    let mut y = 0.0;
    for step in 1..=12_003u32 {
        let moving = step <= 12_000;
        if moving {
            y = step as f64 * dt * 0.01;
        }
        let xj = Vector3::new(1.98e-4, y, 0.0);
        let dist = xj.norm();
        let inp = ContactInput {
            normal: -xj / dist,
            overlap: 2.0 * R - dist,
            velocity_j: if moving {
                Vector3::new(0.0, 0.01, 0.0)
            } else {
                Vector3::zeros()
            },
            omega_j: if moving {
                Vector3::zeros()
            } else {
                Vector3::new(0.0, 0.0, 100.0)
            },
            dt,
            ..input(0.0)
        };
        let out = law.evaluate(&inp, &mut h).unwrap();
        if out.sliding && slip_start.is_none() {
            slip_start = Some(step);
            assert_printed(inp.overlap, "1.997921e-6");
            assert_printed(0.561 * out.normal_force.abs(), "2.117352e-3");
        }
        match step {
            1000 => {
                assert_printed(out.force_i.y, "2.473809498e-4");
                assert_printed(out.torque_i.z, "2.467972727e-8");
                assert_printed(out.torque_j.z, "2.467972727e-8");
            }
            5000 => assert_printed(out.force_i.y, "1.173496404e-3"),
            9000 => assert_printed(out.force_i.y, "2.098900926e-3"),
            10_000 => {
                assert_printed(out.force_i.y, "2.097556590e-3");
                assert!(out.sliding);
            }
            12_001 => {
                assert_printed(out.force_i.y, "2.076103396e-3");
                assert_printed(out.torque_i.z, "2.643524993e-7");
                assert_printed(out.torque_j.z, "1.512550531e-7");
                assert_printed(inp.overlap, "1.99636367e-6");
                let cdt = 0.3
                    * out.kn
                    * inp.overlap
                    * law
                        .contact_constants(R, R, mass(R), mass(R))
                        .effective_radius;
                assert_printed(cdt, "5.654872e-8");
            }
            _ => {}
        }
    }
    assert_eq!(slip_start, Some(9074));
}

#[test]
fn t12_lagged_multicontact_instability() {
    let lagged = lagged_amplification(0.7, 0.315, 0.2);
    assert_printed(lagged, "1.022");
    assert!(consistent_amplification(0.7, 0.315, 0.2) < 1.0);
    // The recurrences themselves: the lagged one grows, the consistent one decays.
    assert!(simulate_lagged(0.7, 0.315, 0.2, 2000, false) > 1e6);
    assert!(simulate_lagged(0.7, 0.315, 0.2, 2000, true) < 1e-6);
    // Critical ω·Δt of docs/model.md §11.2 (ζ = 0.315): stable just below, unstable just above.
    for (g, critical) in [(0.7, 0.099), (0.8, 0.035)] {
        assert!(lagged_amplification(g, 0.315, critical * 0.9) <= 1.0 + 1e-12);
        assert!(lagged_amplification(g, 0.315, critical * 1.1) > 1.0);
    }
}
