//! The lanes law (`PairLaw::evaluate_lanes`) against the scalar law: every lane it does not
//! hand back to the scalar law must equal the scalar result bit for bit, and it must hand back
//! exactly the contacts on the scalar law's rare paths (no contact, adhesive reset, errors).

mod common;

use common::*;
use mcdem::law::lanes::{LaneContact, LaneInput, LaneOutput, LANES};
use mcdem::law::{
    Branch, ContactConstants, ContactHistory, ContactInput, ContactOutput, LawError, Options,
    PairCoefficients, PairLaw, Tangential,
};
use nalgebra::Vector3;
use proptest::prelude::*;

fn coefficients(k2: f64, beta: f64, pull_off: f64) -> PairCoefficients {
    PairCoefficients {
        coefficient_restitution: 0.352,
        coefficient_friction: 0.5,
        coefficient_rolling_friction: 0.1,
        unloading_stiffness: k2,
        adhesion_stiffness: 0.5,
        plasticity_depth: 0.9,
        pull_off_force: pull_off,
        multicontact_prefactor: beta,
        loading_stiffness: 0.0,
    }
}

/// One contact: the scalar law's input, constants and stored history.
#[derive(Clone, Debug)]
struct Case {
    input: ContactInput<'static>,
    constants: ContactConstants,
    history: ContactHistory,
}

fn lane_input(cases: &[Case]) -> LaneInput {
    let mut lanes = LaneInput::default();
    for (l, c) in cases.iter().enumerate() {
        let i = &c.input;
        lanes.set(
            l,
            &LaneContact {
                normal: i.normal,
                overlap: i.overlap,
                radius_i: i.radius_i,
                radius_j: i.radius_j,
                relative_velocity: i.velocity_i - i.velocity_j,
                omega_i: i.omega_i,
                omega_j: i.omega_j,
                trace_i: i.trace_i,
                trace_j: i.trace_j,
                constants: &c.constants,
                history: &c.history,
            },
        );
    }
    lanes
}

fn bits(v: &Vector3<f64>) -> [u64; 3] {
    [v.x.to_bits(), v.y.to_bits(), v.z.to_bits()]
}

fn history_bits(h: &ContactHistory) -> [u64; 7] {
    h.as_slice().map(f64::to_bits)
}

/// Lane `l` against the scalar result `scalar` (with `after`, the history the scalar law left).
/// `embedded`: the overlap is at least the smaller diameter, which the lanes hand to the scalar
/// law (it evaluates such a contact at full embedding, docs/model.md §4).
fn check_lane(
    out: &LaneOutput,
    l: usize,
    scalar: &Result<ContactOutput, LawError>,
    after: &ContactHistory,
    update: bool,
    embedded: bool,
) -> Result<(), TestCaseError> {
    let rare = embedded
        || match scalar {
            Err(_) => true,
            Ok(s) => matches!(s.branch, Branch::None | Branch::Adhesive),
        };
    prop_assert_eq!(
        out.scalar.lane(l),
        rare,
        "lane {} handed to the scalar law: {}, scalar result {:?}",
        l,
        out.scalar.lane(l),
        scalar
    );
    if rare {
        return Ok(());
    }
    let s = scalar.as_ref().unwrap();
    prop_assert_eq!(
        bits(&out.force_i.lane(l)),
        bits(&s.force_i),
        "force, lane {}",
        l
    );
    prop_assert_eq!(
        bits(&out.torque_i.lane(l)),
        bits(&s.torque_i),
        "torque i, lane {}",
        l
    );
    prop_assert_eq!(
        bits(&out.torque_j.lane(l)),
        bits(&s.torque_j),
        "torque j, lane {}",
        l
    );
    prop_assert_eq!(
        out.stress_i.0[l].to_bits(),
        s.stress_i.to_bits(),
        "S_i, lane {}",
        l
    );
    prop_assert_eq!(
        out.stress_j.0[l].to_bits(),
        s.stress_j.to_bits(),
        "S_j, lane {}",
        l
    );
    if update {
        prop_assert_eq!(
            history_bits(&out.history(l)),
            history_bits(after),
            "history, lane {}",
            l
        );
    }
    Ok(())
}

/// A random contact: overlap and δ_max as fractions, ξ, v_i, ω_i, [θ, φ, R_i, R_j, T_i, T_j] and
/// the zero-ω switches.
type Raw = (f64, f64, [f64; 3], [f64; 3], [f64; 3], [f64; 6], [f64; 2]);

fn contact() -> impl Strategy<Value = Raw> {
    let overlap = prop_oneof![
        8 => 0.0f64..0.6,
        1 => -0.1f64..=0.0,
        1 => 1.9f64..2.2,
    ];
    (
        overlap,
        0.0f64..2.5,
        prop::array::uniform3(-4e-6f64..4e-6),
        prop::array::uniform3(-0.1f64..0.1),
        prop::array::uniform3(-50.0f64..50.0),
        // theta, phi, radius i, radius j, trace i, trace j
        (
            0.0f64..3.1,
            0.0f64..6.2,
            2e-5f64..2e-4,
            2e-5f64..2e-4,
            -1e7f64..1e8,
            -1e7f64..1e8,
        )
            .prop_map(|(a, b, c, d, e, f)| [a, b, c, d, e, f]),
        // a zero angular velocity for some lanes (CDT's w = 0 case)
        prop::array::uniform2(prop_oneof![3 => Just(1.0), 1 => Just(0.0)]),
    )
        .prop_map(|(o, m, xi, v, w, g, z)| {
            (o, m, xi, v, [w[0] * z[0], w[1] * z[0], w[2] * z[1]], g, z)
        })
}

fn case(
    law: &PairLaw,
    update: bool,
    (overlap_fraction, max_fraction, xi, v, w, g, _): Raw,
) -> Case {
    let [theta, phi, ri, rj, ti, tj] = g;
    let overlap = overlap_fraction * ri.min(rj);
    let input = ContactInput {
        normal: Vector3::new(
            theta.sin() * phi.cos(),
            theta.sin() * phi.sin(),
            theta.cos(),
        ),
        velocity_i: Vector3::from(v),
        velocity_j: Vector3::new(0.01, 0.0, -0.02),
        omega_i: Vector3::from(w),
        omega_j: if w == [0.0; 3] {
            Vector3::zeros()
        } else {
            Vector3::new(3.0, -1.0, 0.5)
        },
        trace_i: ti,
        trace_j: tj,
        dt: 1e-7,
        update_history: update,
        ..contact_input(overlap, ri, rj)
    };
    Case {
        constants: law.contact_constants(ri, rj, mass(ri), mass(rj)),
        history: ContactHistory {
            max_overlap: max_fraction * overlap.max(0.0),
            tangential_displacement: xi,
            // an EPSD2 torque of ±8e-6 N·m: some lanes above their cap μ_r R* |F_n|, some below
            rolling_torque: xi.map(|x| 2.0 * x),
        },
        input,
    }
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(256))]

    #[test]
    fn lanes_equal_the_scalar_law(
        rolling in 0..3usize, update in any::<bool>(),
        beta in prop::sample::select(vec![0.0, 1.3]),
        k2 in prop::sample::select(vec![1.0, 5.0, 120.0]),
        pull_off in prop::sample::select(vec![0.0, 1e-4]),
        contacts in prop::array::uniform4(contact()),
    ) {
        let options = [Options::DEFAULT, Options::DEFAULT_CDT, Options::DEFAULT_EPSD2][rolling];
        let law = law(coefficients(k2, beta, pull_off), options);
        prop_assert!(law.supports_lanes());
        let cases: Vec<Case> = contacts.iter().map(|&c| case(&law, update, c)).collect();
        let out = law.evaluate_lanes(&lane_input(&cases), 1e-7, update);
        for (l, c) in cases.iter().enumerate() {
            let mut after = c.history;
            let scalar = law.evaluate_with_constants(&c.constants, &c.input, &mut after);
            let embedded = c.input.overlap >= 2.0 * c.input.radius_i.min(c.input.radius_j);
            check_lane(&out, l, &scalar, &after, update, embedded)?;
        }
    }

    /// `model hertz` as `mcdem run` builds it (restitution and friction only, k2 = k1, no
    /// adhesion, β or pull-off force), without rolling friction, with CDT and with EPSD2.
    #[test]
    fn lanes_equal_the_scalar_hertz_law(
        rolling in 0..3usize, update in any::<bool>(),
        restitution in 0.051f64..1.0, // (0.05, 1]: see PairCoefficients::validate
        contacts in prop::array::uniform4(contact()),
        more in prop::array::uniform4(contact()),
    ) {
        let options = [Options::DEFAULT, Options::DEFAULT_CDT, Options::DEFAULT_EPSD2][rolling];
        let mut coef = PairCoefficients::hertz(restitution, 0.5);
        coef.coefficient_rolling_friction = 0.1;
        let law = law(coef, options);
        prop_assert!(law.supports_lanes());
        let cases: Vec<Case> = contacts.iter().chain(more.iter())
            .map(|&c| case(&law, update, c)).collect();
        let out = law.evaluate_lanes(&lane_input(&cases), 1e-7, update);
        for (l, c) in cases.iter().enumerate() {
            let mut after = c.history;
            let scalar = law.evaluate_with_constants(&c.constants, &c.input, &mut after);
            if let Ok(s) = &scalar {
                prop_assert!(matches!(s.branch, Branch::None | Branch::Elastic));
            }
            let embedded = c.input.overlap >= 2.0 * c.input.radius_i.min(c.input.radius_j);
            check_lane(&out, l, &scalar, &after, update, embedded)?;
        }
    }
}

#[test]
fn laws_the_lanes_do_not_serve_hand_every_lane_back() {
    let o = Options::DEFAULT;
    let no_history = law(
        coefficients(120.0, 0.0, 0.0),
        Options {
            tangential: Tangential::NoHistory,
            ..o
        },
    );
    let wall = wall_law(coefficients(120.0, 0.0, 0.0), o);
    for l in [&no_history, &wall] {
        assert!(!l.supports_lanes());
        let out = l.evaluate_lanes(&LaneInput::default(), 1e-7, true);
        assert!((0..LANES).all(|l| out.scalar.lane(l)));
    }
}

/// [`LANES`] contacts driven through load / unload / reload / pull-off cycles at different phases,
/// each lane carrying its own history from step to step (the scalar law for the lanes handed
/// back), against one scalar evolution per lane: equal bit for bit over the whole path.
#[test]
fn lanes_follow_the_scalar_law_over_cycles() {
    follow_cycles(
        &law(paper_coefficients(0.5, 1.3), Options::DEFAULT_CDT),
        true,
    );
}

/// [`lanes_follow_the_scalar_law_over_cycles`] for `model hertz` (k2 = k1) with CDT rolling
/// friction: the lanes hand back only the separated contacts.
#[test]
fn hertz_lanes_follow_the_scalar_law_over_cycles() {
    let mut coef = PairCoefficients::hertz(0.5, 0.5);
    coef.coefficient_rolling_friction = 0.1;
    follow_cycles(&law(coef, Options::DEFAULT_CDT), false);
}

/// `adhesive`: the law has an adhesive branch (whose resets the lanes hand back too).
fn follow_cycles(law: &PairLaw, adhesive: bool) {
    let radii: [f64; LANES] = std::array::from_fn(|l| R * [1.0, 0.8, 1.2, 0.6][l % 4]);
    let steps = 4000;
    let mut lane_hist = [ContactHistory::default(); LANES];
    let mut scalar_hist = lane_hist;
    let mut handed_back = 0;
    for step in 0..steps {
        let cases: Vec<Case> = (0..LANES)
            .map(|l| {
                let t = step as f64 / steps as f64 * 2.0 * std::f64::consts::PI;
                let phase = l as f64 * 0.7;
                // overlap 0 → 6 µm → (below zero: separation) and back
                let overlap = 3.2e-6 * (1.0 - (t + phase).cos()) - 0.4e-6;
                let ri = radii[l];
                let input = ContactInput {
                    normal: Vector3::new(0.6, 0.0, 0.8),
                    velocity_i: Vector3::new(0.003 * (t * 3.0).sin(), 0.002, -0.01),
                    velocity_j: Vector3::zeros(),
                    omega_i: Vector3::new(0.0, 5.0 * t.cos(), 1.0),
                    omega_j: Vector3::new(1.0, 0.0, 0.0),
                    trace_i: 2e7,
                    trace_j: 3e7 * t.sin(),
                    dt: 1e-7,
                    update_history: true,
                    ..contact_input(overlap, ri, R)
                };
                Case {
                    constants: law.contact_constants(ri, R, mass(ri), mass(R)),
                    history: lane_hist[l],
                    input,
                }
            })
            .collect();
        let out = law.evaluate_lanes(&lane_input(&cases), 1e-7, true);
        for (l, c) in cases.iter().enumerate() {
            let scalar = law.evaluate_with_constants(&c.constants, &c.input, &mut scalar_hist[l]);
            if out.scalar.lane(l) {
                handed_back += 1;
                assert!(
                    adhesive || c.input.overlap <= 0.0,
                    "step {step} lane {l}: an elastic contact handed back"
                );
                law.evaluate_with_constants(&c.constants, &c.input, &mut lane_hist[l])
                    .unwrap();
            } else {
                let s = scalar.unwrap();
                assert_eq!(
                    bits(&out.force_i.lane(l)),
                    bits(&s.force_i),
                    "step {step} lane {l}"
                );
                assert_eq!(
                    bits(&out.torque_i.lane(l)),
                    bits(&s.torque_i),
                    "step {step} lane {l}"
                );
                lane_hist[l] = out.history(l);
            }
            assert_eq!(
                history_bits(&lane_hist[l]),
                history_bits(&scalar_hist[l]),
                "step {step} lane {l}"
            );
        }
    }
    // The path visits the rare branches (separation, adhesive reset) but mostly stays in lanes.
    assert!(
        handed_back > 0 && handed_back < steps * LANES / 2,
        "{handed_back}"
    );
}
