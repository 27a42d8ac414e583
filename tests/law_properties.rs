//! Property tests of the contact law (issue 2): Hertz limit, dissipation over closed cycles,
//! continuity across branch switches, finiteness over the whole parameter range.

mod common;

use common::*;
use mcdem::law::normal::pow_n;
use mcdem::law::{
    Branch, ContactHistory, ContactInput, ContactOutput, Exponent, LawError, Material, NormalInput,
    Options, PairCoefficients, PairKind, PairLaw, ResetMode, Rolling, Tangential,
};
use nalgebra::Vector3;
use proptest::prelude::*;

/// The law at a contact with no history: [`contact_input`]`(overlap, ri, rj)`.
fn fresh(law: &PairLaw, overlap: f64, ri: f64, rj: f64) -> Result<ContactOutput, LawError> {
    law.evaluate(
        &contact_input(overlap, ri, rj),
        &mut ContactHistory::default(),
    )
}

/// A random overlap path: `legs` turning points (fractions of `span`) visited in steps of `step`.
fn path(turns: &[f64], span: f64, steps_per_leg: usize) -> Vec<f64> {
    let mut out = vec![0.0];
    let mut at = 0.0;
    for &t in turns {
        let target = t * span;
        for k in 1..=steps_per_leg {
            out.push(at + (target - at) * k as f64 / steps_per_leg as f64);
        }
        at = target;
    }
    out
}

fn coefficients(k2: f64, kc: f64, phi: f64, beta: f64) -> PairCoefficients {
    PairCoefficients {
        coefficient_restitution: 0.352,
        coefficient_friction: 0.5,
        coefficient_rolling_friction: 0.1,
        unloading_stiffness: k2,
        adhesion_stiffness: kc,
        plasticity_depth: phi,
        pull_off_force: 0.0,
        multicontact_prefactor: beta,
        loading_stiffness: 0.0,
    }
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(64))]

    /// With k2 = k1 the law is Hertz exactly (LIGGGHTS' kn·δ with kn = 4/3 E*√(R*δ), bit for
    /// bit), on any path, with or without adhesion settings.
    #[test]
    fn elastic_limit_is_hertz(turns in prop::collection::vec(0.0f64..1.0, 1..6),
                              kc in 0.0f64..2.0, ri in 2e-5f64..2e-4, rj in 2e-5f64..2e-4) {
        let law = law(coefficients(1.0, kc, 0.5, 0.0), Options::default());
        let c = law.contact_constants(ri, rj, mass(ri), mass(rj));
        let mut h = ContactHistory::default();
        for d in path(&turns, 0.5 * ri.min(rj), 50) {
            let out = law.evaluate(&contact_input(d, ri, rj), &mut h).unwrap();
            let kn = 4.0 / 3.0 * law.effective_youngs_modulus * (c.effective_radius * d).sqrt();
            let expected = if d > 0.0 { kn * d } else { 0.0 };
            prop_assert_eq!(out.normal_force, expected);
            if d > 0.0 {
                prop_assert_eq!(out.kn, kn);
            }
            prop_assert!(d <= 0.0 || out.branch == Branch::Elastic);
        }
    }

    /// The work put into a contact over a closed cycle (from first touch back to separation) is
    /// never negative: the law only dissipates.
    #[test]
    fn closed_cycles_dissipate(turns in prop::collection::vec(0.05f64..1.0, 1..6),
                               k2 in 1.0f64..200.0, kc in 0.0f64..1.0, phi in 0.01f64..0.99,
                               self_consistent in any::<bool>()) {
        let o = Options {
            reset: if self_consistent { ResetMode::SelfConsistent } else { ResetMode::Liggghts },
            ..Options::default()
        };
        let law = law(coefficients(k2, kc, phi, 0.0), o);
        let mut turns = turns;
        turns.push(0.0);
        let mut h = ContactHistory::default();
        let (mut work, mut last_d, mut last_f) = (0.0, 0.0, 0.0);
        let mut scale = 0.0f64;
        for d in path(&turns, 0.2 * R, 400) {
            let f = law.evaluate(&contact_input(d, R, R), &mut h).unwrap().normal_force;
            work += 0.5 * (f + last_f) * (d - last_d);
            scale = scale.max(f.abs() * d.abs());
            last_d = d;
            last_f = f;
        }
        prop_assert!(work >= -1e-9 * scale, "work {work:e} J over a closed cycle (scale {scale:e})");
    }

    /// Between consecutive steps the force changes by at most the steepest tangent (n k2 δ^(n−1))
    /// times the step, except right after an adhesive reset (the documented jump of Eq. 16).
    #[test]
    fn force_is_continuous_across_branches(turns in prop::collection::vec(0.0f64..1.0, 1..8),
                                           k2 in 1.0f64..200.0, kc in 0.0f64..1.0,
                                           phi in 0.005f64..0.99) {
        let law = law(coefficients(k2, kc, phi, 0.0), Options::default());
        let c = law.contact_constants(R, R, mass(R), mass(R));
        let span = 0.2 * R;
        let steepest = 1.5 * c.unloading_stiffness_max.max(c.adhesion_stiffness) * span.sqrt();
        let mut h = ContactHistory::default();
        let (mut last_d, mut last_f, mut last_branch) = (0.0, 0.0, Branch::None);
        for d in path(&turns, span, 300) {
            let out = law.evaluate(&contact_input(d, R, R), &mut h).unwrap();
            if last_branch != Branch::Adhesive {
                let bound = steepest * (d - last_d).abs() * (1.0 + 1e-9) + 1e-15;
                prop_assert!((out.normal_force - last_f).abs() <= bound,
                    "jump {:e} N at δ = {d:e} ({:?} → {:?}), bound {bound:e}",
                    out.normal_force - last_f, last_branch, out.branch);
            }
            last_d = d;
            last_f = out.normal_force;
            last_branch = out.branch;
        }
    }

    /// Every output stays finite for δ up to 2R*, k2/k1 up to 1e4, ν = 0, zero velocities.
    #[test]
    fn finite_over_the_range(turns in prop::collection::vec(0.0f64..1.0, 1..5),
                             k2 in 1.0f64..1e4, kc in 0.0f64..10.0, phi in 0.001f64..0.999,
                             nu in prop::sample::select(vec![0.0, 0.1, 0.3, 0.499]),
                             beta in 0.0f64..3.0, trace in -1e8f64..1e9,
                             ri in 1e-6f64..1e-3, rj in 1e-6f64..1e-3, wall in any::<bool>()) {
        let m = Material { youngs_modulus: 2.58e8, poissons_ratio: nu };
        let kind = if wall { PairKind::Wall } else { PairKind::Particle };
        let o = Options { rolling: mcdem::law::Rolling::Cdt, ..Options::default() };
        let law = PairLaw::new(&m, &m, &coefficients(k2, kc, phi, beta), &o, kind).unwrap();
        let c = law.contact_constants(ri, rj, mass(ri), mass(rj));
        // Walls: the law's range ends at R_i; particles: 2R* < 2 min(R_i, R_j).
        let span = if wall { 0.999 * ri } else { 2.0 * c.effective_radius };
        let mut h = ContactHistory::default();
        for d in path(&turns, span, 40) {
            let mut inp = contact_input(d, ri, rj);
            inp.trace_i = trace;
            inp.trace_j = trace;
            inp.omega_i = Vector3::new(0.0, 0.0, 1.0);
            let out = law.evaluate(&inp, &mut h).unwrap();
            prop_assert!(out.normal_force.is_finite() && out.kn.is_finite() && out.kt.is_finite()
                && out.gamman.is_finite() && out.stress_i.is_finite()
                && out.force_i.iter().all(|v| v.is_finite())
                && out.torque_i.iter().all(|v| v.is_finite()));
            prop_assert!(h.max_overlap.is_finite());
        }
    }
}

#[test]
fn overlap_beyond_the_range_is_an_error() {
    let law = law(paper_coefficients(0.352, 1.3), Options::default());
    let err = fresh(&law, 2.0 * R, R, R).unwrap_err();
    assert!(
        err.message.contains("beyond the law's range"),
        "{}",
        err.message
    );
    let wall_law = wall_law(paper_coefficients(0.352, 0.0), Options::default());
    // a wall's range is δ < 2R (a one-sided wall gives R < δ < 2R while the centre is behind
    // its plane): evaluated there, with no stress (the branch length is clamped at 0)
    let behind = fresh(&wall_law, 1.5 * R, R, R).unwrap();
    let front = fresh(&wall_law, 0.9 * R, R, R).unwrap();
    assert!(behind.force_i.norm() > front.force_i.norm() && front.force_i.norm() > 0.0);
    assert_eq!(behind.stress_i, 0.0);
    assert!(front.stress_i > 0.0);
    assert!(fresh(&wall_law, 2.0 * R, R, R).is_err());
    assert!(fresh(&law, f64::NAN, R, R).is_err());
}

/// A fine wholly inside a large particle (MCC-A's 12.8 µm and 159 µm radii, 2·R_f ≤ δ <
/// R_f + R_b): the law is evaluated at the overlap of full embedding, δ = 2·R_f. Pressed in
/// further, the force no longer grows (the state the deck tests/liggghts/embedded_fine.in
/// reaches); pulled back out, the contact unloads from δ_max = 2·R_f on its k2 branch. Before,
/// such an overlap stopped the run ("beyond the law's range").
#[test]
fn an_embedded_fine_keeps_the_force_of_full_embedding() {
    let (rf, rb) = (12.8e-6, 159e-6);
    let law = law(paper_coefficients(0.352, 1.3), Options::default());
    let at = |h: &mut ContactHistory, d: f64| {
        let mut inp = contact_input(d, rf, rb);
        inp.trace_i = 3.0e7;
        inp.trace_j = 1.5e7;
        law.evaluate(&inp, h).unwrap()
    };
    // Virgin loading to just below full embedding, then on to it and beyond.
    let mut h = ContactHistory::default();
    let steps = 4000;
    for k in 1..=steps {
        at(&mut h, 2.0 * rf * (1.0 - 1e-6) * k as f64 / steps as f64);
    }
    let below = at(&mut h, 2.0 * rf * (1.0 - 1e-12));
    let full = at(&mut h, 2.0 * rf);
    assert!(full.normal_force > 0.0 && full.normal_force.is_finite());
    assert!((full.normal_force - below.normal_force).abs() <= 1e-6 * full.normal_force);
    for d in [2.0 * rf * 1.001, 3.0 * rf, rb, rf + rb * 0.999] {
        let out = at(&mut h, d);
        assert_eq!(out.normal_force, full.normal_force, "overlap {d:e}");
        assert_eq!(out.kt, full.kt, "overlap {d:e}");
        assert_eq!(h.max_overlap, 2.0 * rf, "δ_max at overlap {d:e}");
        // kn·δ is the CDT force LIGGGHTS forms from its own (actual) overlap.
        assert!((out.kn * d - full.kn * 2.0 * rf).abs() <= 1e-12 * full.kn * 2.0 * rf);
    }
    // Back out of the large particle: the k2 branch from δ_max = 2·R_f, below the plateau.
    let back = at(&mut h, 1.9 * rf);
    assert_eq!(back.branch, Branch::Saturated);
    assert!(back.normal_force > 0.0 && back.normal_force < full.normal_force);
    // Centres meeting (δ = R_f + R_b) is still an error; so are equal spheres at δ = 2R (their
    // centres meet there).
    let err = fresh(&law, rf + rb, rf, rb).unwrap_err();
    assert!(
        err.message.contains("centres would meet"),
        "{}",
        err.message
    );
}

#[test]
fn evaluation_without_history_update_has_no_side_effects() {
    let law = law(paper_coefficients(0.352, 0.0), Options::default());
    let mut h = ContactHistory::default();
    let mut inp = contact_input(5e-6, R, R);
    inp.velocity_j = Vector3::new(0.0, 0.01, 0.0);
    law.evaluate(&inp, &mut h).unwrap();
    let before = h;
    inp.overlap = 4.2e-6;
    inp.update_history = false;
    let a = law.evaluate(&inp, &mut h).unwrap();
    let b = law.evaluate(&inp, &mut h).unwrap();
    assert_eq!(h, before);
    assert_eq!(a, b);
    assert_eq!(a.branch, Branch::Adhesive);
    // As a flat LIGGGHTS history array.
    assert_eq!(h.as_slice()[0], h.max_overlap);
    assert_eq!(&h.as_slice()[1..4], &h.tangential_displacement);
    assert_eq!(&h.as_slice()[4..], &h.rolling_torque);
}

#[test]
fn epsd2_keeps_its_torque_in_the_history_and_drops_it_at_separation() {
    let mut c = paper_coefficients(0.352, 0.0);
    c.coefficient_rolling_friction = 0.3;
    let options = Options {
        rolling: Rolling::Epsd2,
        ..Options::default()
    };
    let law = law(c, options);
    assert!(law.needs_history() && law.makes_torque());
    let mut h = ContactHistory::default();
    let mut inp = contact_input(2e-6, R, R);
    inp.dt = 1e-8;
    inp.omega_i = Vector3::new(0.0, 20.0, 0.0);
    let first = law.evaluate(&inp, &mut h).unwrap();
    let m1 = Vector3::from(h.rolling_torque);
    // k_r = k_t R*^2 loaded by the relative rotation of one step (the normal is x: ω_y rolls)
    let kr = first.kt * (R / 2.0) * (R / 2.0);
    assert!(
        (m1.y - kr * 20.0 * 1e-8).abs() <= 1e-12 * m1.y.abs(),
        "{m1}"
    );
    // i gets −M, j +M, on top of the tangential torques (zero here: no sliding velocity yet)
    let second = law.evaluate(&inp, &mut h).unwrap();
    let m2 = Vector3::from(h.rolling_torque);
    assert!((m2.y - 2.0 * m1.y).abs() <= 1e-12 * m2.y.abs());
    let tangential_i = second.torque_i + m2;
    let tangential_j = second.torque_j - m2;
    assert!((tangential_i - tangential_j).norm() <= 1e-9 * m2.norm().max(tangential_i.norm()));
    // without a history update nothing is stored
    inp.update_history = false;
    law.evaluate(&inp, &mut h).unwrap();
    assert_eq!(Vector3::from(h.rolling_torque), m2);
    // separation drops it
    inp.update_history = true;
    inp.overlap = -1e-7;
    law.evaluate(&inp, &mut h).unwrap();
    assert_eq!(h.rolling_torque, [0.0; 3]);
}

#[test]
fn parameters_are_validated_with_their_names() {
    let mut c = paper_coefficients(0.352, 1.3);
    let check = |c: &PairCoefficients, name: &str| {
        let e = PairLaw::new(
            &particle(),
            &particle(),
            c,
            &Options::default(),
            PairKind::Particle,
        )
        .unwrap_err();
        assert_eq!(e.name, name);
        assert!(
            e.to_string().contains(name) && e.to_string().contains("allowed"),
            "{e}"
        );
    };
    c.coefficient_restitution = 0.05;
    check(&c, "coefficientRestitution");
    c.coefficient_restitution = f64::NAN;
    check(&c, "coefficientRestitution");
    c = paper_coefficients(0.352, 1.3);
    c.unloading_stiffness = 0.9;
    check(&c, "UnloadingStiffness");
    c = paper_coefficients(0.352, 1.3);
    c.plasticity_depth = 1.0;
    check(&c, "coefficientPlasticityDepth");
    c = paper_coefficients(0.352, -1.0);
    check(&c, "multicontactPrefactor");
    c = paper_coefficients(0.352, 1.3);
    c.coefficient_friction = f64::INFINITY;
    check(&c, "coefficientFriction");
    c = paper_coefficients(0.352, 1.3);
    c.loading_stiffness = 10.0;
    check(&c, "LoadingStiffness");
    // ν = 0.5 is allowed, as in LIGGGHTS (0 <= poissonsRatio <= 0.5); above it is refused.
    let incompressible = Material {
        youngs_modulus: 2.58e8,
        poissons_ratio: 0.5,
    };
    assert!(PairLaw::new(
        &incompressible,
        &particle(),
        &paper_coefficients(0.352, 1.3),
        &Options::default(),
        PairKind::Particle,
    )
    .is_ok());
    let bad = Material {
        youngs_modulus: 2.58e8,
        poissons_ratio: 0.5000001,
    };
    let e = PairLaw::new(
        &bad,
        &particle(),
        &paper_coefficients(0.352, 1.3),
        &Options::default(),
        PairKind::Particle,
    )
    .unwrap_err();
    assert_eq!(e.name, "poissonsRatio");
    let linear = Options {
        exponent: Exponent::Linear,
        ..Options::default()
    };
    let e = PairLaw::new(
        &particle(),
        &particle(),
        &paper_coefficients(0.352, 1.3),
        &linear,
        PairKind::Particle,
    )
    .unwrap_err();
    assert_eq!(e.name, "LoadingStiffness");
}

#[test]
fn plastic_overlap_matches_the_zero_force_point() {
    // On the un/reloading branch F = k2*(δⁿ − δ0ⁿ): F(δ0) = 0.
    let law = law(paper_coefficients(1.0, 0.0), Options::default());
    let c = law.contact_constants(R, R, mass(R), mass(R));
    let mut h = ContactHistory::default();
    law.evaluate(&contact_input(8e-6, R, R), &mut h).unwrap();
    let d0 = mcdem::law::normal::plastic_overlap(Exponent::ThreeHalves, &c, h.max_overlap);
    let k2s = mcdem::law::normal::unloading_coefficient(&c, h.max_overlap);
    let f = law
        .evaluate(&contact_input(d0, R, R), &mut h.clone())
        .unwrap();
    assert!(f.normal_force.abs() <= 1e-12 * k2s * pow_n(Exponent::ThreeHalves, 8e-6));
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(256))]

    /// The instances compiled for the default options (with and without CDT, particle and wall)
    /// give bit for bit what the general instance gives, on every branch: loading, un/reloading,
    /// adhesive reset, saturation, sticking and sliding, with and without history update.
    #[test]
    fn specialised_instances_equal_the_general_one(
        wall in any::<bool>(), cdt in any::<bool>(), update in any::<bool>(),
        overlap_fraction in 0.0f64..0.6, max_fraction in 0.0f64..2.5,
        xi in prop::array::uniform3(-4e-6f64..4e-6),
        v in prop::array::uniform3(-0.1f64..0.1), w in prop::array::uniform3(-50.0f64..50.0),
        theta in 0.0f64..3.1, phi in 0.0f64..6.2, ri in 2e-5f64..2e-4, rj in 2e-5f64..2e-4,
        traces in prop::array::uniform2(-1e7f64..1e8), beta in prop::sample::select(vec![0.0, 1.3]),
        k2 in prop::sample::select(vec![1.0, 5.0, 120.0]),
    ) {
        let options = if cdt { Options::DEFAULT_CDT } else { Options::DEFAULT };
        let kind = if wall { PairKind::Wall } else { PairKind::Particle };
        let other = if wall { common::wall() } else { particle() };
        let law = PairLaw::new(&particle(), &other, &coefficients(k2, 0.5, 0.9, beta), &options,
                               kind).unwrap();
        let c = law.contact_constants(ri, rj, mass(ri), mass(rj));
        let overlap = overlap_fraction * ri.min(rj);
        let normal = Vector3::new(theta.sin() * phi.cos(), theta.sin() * phi.sin(), theta.cos());
        let input = ContactInput {
            normal,
            velocity_i: Vector3::from(v),
            velocity_j: Vector3::new(0.01, 0.0, -0.02),
            omega_i: Vector3::from(w),
            omega_j: Vector3::new(3.0, -1.0, 0.5),
            trace_i: traces[0],
            trace_j: traces[1],
            dt: 1e-7,
            update_history: update,
            ..contact_input(overlap, ri, rj)
        };
        let start = ContactHistory {
            max_overlap: max_fraction * overlap,
            tangential_displacement: xi,
            ..Default::default()
        };
        let (mut h_fixed, mut h_general) = (start, start);
        let fixed = law.evaluate_with_constants(&c, &input, &mut h_fixed);
        let general = law.evaluate_with_constants_general(&c, &input, &mut h_general);
        prop_assert_eq!(fixed, general);
        prop_assert_eq!(h_fixed, h_general);

        // The normal part alone, with tangential and rolling off as the LIGGGHTS plugin sets them.
        let plugin_options = Options { tangential: Tangential::Off, rolling: Rolling::Off, ..options };
        let law = PairLaw::new(&particle(), &other, &coefficients(k2, 0.5, 0.9, beta),
                               &plugin_options, kind).unwrap();
        let normal_input = NormalInput {
            overlap,
            radius_i: ri,
            radius_j: rj,
            normal_velocity: input.velocity_i.dot(&normal),
            trace_i: traces[0],
            trace_j: traces[1],
            stress: None,
            normal,
        };
        let fixed = law.evaluate_normal(&c, &normal_input, start.max_overlap);
        let general = law.evaluate_normal_general(&c, &normal_input, start.max_overlap);
        prop_assert_eq!(fixed, general);
    }
}
