//! The C++ client (abi_test.cpp) gets, through the C ABI, exactly what the Rust law gives when
//! called directly, and the docs/model.md §17 values.

use mcdem::law::{Branch, ContactHistory, NormalInput, Options};
use mcdem_abi_test::*;
use nalgebra::Vector3;

#[path = "../../tests/common/mod.rs"]
mod common;

use common::{contact_input, law, mass, R};

fn close(a: f64, b: f64, rel: f64) -> bool {
    (a - b).abs() <= rel * a.abs().max(b.abs())
}

#[test]
fn defaults_and_layout_seen_from_cpp() {
    assert_eq!(unsafe { mcdem_cpp_defaults_ok() }, 1);
    assert_eq!(unsafe { mcdem_cpp_history_layout() }, 1);
    assert_eq!(unsafe { mcdem_cpp_normal_history_layout() }, 1);
}

#[test]
fn invalid_parameter_is_reported_with_its_name() {
    let (status, text) =
        with_message(|buffer, len| unsafe { mcdem_cpp_invalid_restitution(buffer, len) });
    assert_eq!(status, 1, "MCDEM_ERR_INVALID_PARAMETER");
    assert!(
        text.contains("coefficientRestitution") && text.contains("(0.05, 1]"),
        "{text}"
    );
}

#[test]
fn overlap_beyond_range_is_a_numerical_error() {
    let (status, text) =
        with_message(|buffer, len| unsafe { mcdem_cpp_overlap_error(buffer, len) });
    assert_eq!(status, 2, "MCDEM_ERR_NUMERICAL");
    assert!(text.contains("beyond the law's range"));
}

#[test]
fn t3_path_equals_the_rust_law() {
    let path = [
        2e-6, 5e-6, 4.8e-6, 4.6e-6, 4.4e-6, 4.2e-6, 4.2e-6, 4.3e-6, 4.6e-6, 4.878e-6, 5e-6, 6e-6,
    ];
    let n = path.len();
    let (mut f, mut b, mut d) = (vec![0.0; n], vec![0i32; n], vec![0.0; n]);
    let (status, text) = with_message(|buffer, len| unsafe {
        mcdem_cpp_t3_path(
            path.as_ptr(),
            n as i32,
            f.as_mut_ptr(),
            b.as_mut_ptr(),
            d.as_mut_ptr(),
            buffer,
            len,
        )
    });
    assert_eq!(status, 0, "{text}");
    let law = law(common::paper_coefficients(1.0, 0.0), Options::default());
    let mut h = ContactHistory::default();
    for k in 0..n {
        let inp = contact_input(path[k], R, R);
        let out = law.evaluate(&inp, &mut h).unwrap();
        assert_eq!(f[k], out.normal_force, "force at step {k}");
        assert_eq!(b[k], out.branch as i32);
        assert_eq!(d[k], h.max_overlap);
    }
    // docs/model.md T3 printed values.
    assert!(close(f[1], 1.494263e-2, 5e-7));
    assert!(close(f[5], -5.751962e-3, 5e-7));
    assert_eq!(b[5], Branch::Adhesive as i32);
    assert!(close(d[5], 4.878027e-6, 5e-7));
    assert!(close(f[6], -5.331010e-3, 5e-7));
    assert!(close(f[11], 1.964260e-2, 5e-7));
}

#[test]
fn t11_tangential_and_rolling_through_the_abi() {
    let mut v = [0.0; 15];
    let mut slip = 0;
    let (status, text) = with_message(|buffer, len| unsafe {
        mcdem_cpp_t11(v.as_mut_ptr(), &mut slip, buffer, len)
    });
    assert_eq!(status, 0, "{text}");
    assert_eq!(slip, 9074);
    // LIGGGHTS' printed values (10 significant digits).
    let expected = [
        (0, 2.473809498e-4),
        (1, 2.467972727e-8),
        (2, 2.467972727e-8),
        (3, 1.173496404e-3),
        (6, 2.098900926e-3),
        (9, 2.097556590e-3),
        (12, 2.076103396e-3),
        (13, 2.643524993e-7),
        (14, 1.512550531e-7),
    ];
    for (k, e) in expected {
        assert!(close(v[k], e, 5e-10), "value {k}: {} vs {e}", v[k]);
    }
}

/// `rolling_friction epsd2` through the ABI (the rolling torque lives in mcdem_history): the same
/// bits as the Rust law, the torque growing to its cap μ_r R* |F_n| and staying there.
#[test]
fn epsd2_through_the_abi_equals_the_rust_law() {
    let n = 400;
    let w = 4000.0;
    let (mut m, mut ti, mut tj) = (vec![0.0; n], vec![0.0; n], vec![0.0; n]);
    let (status, text) = with_message(|buffer, len| unsafe {
        mcdem_cpp_epsd2(
            n as i32,
            w,
            m.as_mut_ptr(),
            ti.as_mut_ptr(),
            tj.as_mut_ptr(),
            buffer,
            len,
        )
    });
    assert_eq!(status, 0, "{text}");
    let options = Options {
        rolling: mcdem::law::Rolling::Epsd2,
        ..Options::default()
    };
    let law = law(common::paper_coefficients(0.352, 0.0), options);
    let mut h = ContactHistory::default();
    let mut last = None;
    for k in 0..n {
        let mut inp = contact_input(2e-6, R, R);
        inp.omega_i = Vector3::new(0.0, w, 0.0);
        let out = law.evaluate(&inp, &mut h).unwrap();
        assert_eq!(
            m[k].to_bits(),
            h.rolling_torque[1].to_bits(),
            "M at step {k}"
        );
        assert_eq!(
            ti[k].to_bits(),
            out.torque_i.y.to_bits(),
            "tau_i at step {k}"
        );
        assert_eq!(
            tj[k].to_bits(),
            out.torque_j.y.to_bits(),
            "tau_j at step {k}"
        );
        last = Some(out.normal_force);
    }
    // at rest apart from the spin: the cap is reached within the 400 steps and holds
    let cap = 0.3 * (R / 2.0) * last.unwrap().abs();
    assert!(
        (m[n - 1] - cap).abs() <= 1e-12 * cap,
        "{} vs cap {cap}",
        m[n - 1]
    );
    assert!(
        m[0] > 0.0 && m[0] < 0.1 * cap,
        "the first step loads the spring: {}",
        m[0]
    );
}

/// The plugin's gain check through the ABI: the law's g, verdict and message (the same text as
/// mcdem run's).
#[test]
fn gain_check_from_cpp() {
    use mcdem::law::gain::{gain_message, gain_verdict, particle_gain, GainVerdict};
    let r = 1e-4;
    let volume = 4.0 / 3.0 * std::f64::consts::PI * r * r * r;
    for (g, verdict) in [(0.3, 0), (0.7, 1), (0.951, 2), (1.2, 2)] {
        let sum = 1.5 * g * volume;
        let (mut gain, mut ties) = (0.0, 0);
        let (v, text) = with_message(|buffer, len| unsafe {
            mcdem_cpp_gain_check(sum, r, 17, 4000, &mut gain, &mut ties, buffer, len)
        });
        assert_eq!(gain, particle_gain(sum, r));
        assert!(close(gain, g, 1e-12), "{gain}");
        assert_eq!(ties, 1);
        assert_eq!(v, verdict, "g = {g}");
        let expected = match gain_verdict(gain) {
            GainVerdict::Ok => String::new(),
            other => gain_message(other, gain, 17, 4000),
        };
        assert_eq!(if v == 0 { String::new() } else { text }, expected);
    }
}

/// The plugin's stability watch through the ABI: the law's contact stiffness, K with the gain, C
/// and the verdict with mcdem run's message.
#[test]
fn stability_check_from_cpp() {
    use mcdem::law::timestep::{
        particle_stiffness, stability_message, stability_ratio, stability_verdict,
    };
    let law = common::law(common::paper_coefficients(0.352, 1.3), Options::default());
    let m = mass(R);
    let c = law.contact_constants(R, R, m, m);
    let (overlap, delta_max, ti, tj, gain) = (5e-6, 6e-6, 2e7, 3e7, 0.3);
    let k = law.timestep_stiffness(&c, overlap, delta_max, ti, tj);
    for dt in [1e-9, 2e-8, 1e-7] {
        let (mut stiffness, mut ratio) = (0.0, 0.0);
        let (v, text) = with_message(|buffer, len| unsafe {
            mcdem_cpp_stability(
                overlap,
                delta_max,
                ti,
                tj,
                gain,
                dt,
                &mut stiffness,
                &mut ratio,
                buffer,
                len,
            )
        });
        assert!(close(stiffness, k, 1e-14), "{stiffness} {k}");
        let expected = stability_ratio(dt, particle_stiffness(k, gain) / m);
        assert!(close(ratio, expected, 1e-14), "{ratio} {expected}");
        let verdict = stability_verdict(expected, 0.1);
        assert_eq!(v, verdict as i32, "dt {dt}: C = {ratio}");
        let expected = stability_message(verdict, ratio, 0.1, dt, 500, 3, Some(8));
        assert_eq!(if v == 0 { String::new() } else { text }, expected);
    }
}

#[test]
fn t9_wall_force_from_cpp() {
    let f = unsafe { mcdem_cpp_wall_force(2e-6) };
    assert!(close(f, 1.065624e-2, 5e-7), "{f}");
}

#[test]
fn lean_normal_call_equals_the_rust_law_and_keeps_its_constants_current() {
    // loading, unloading into adhesion, reloading; R_j changes at step 6 (mid-contact)
    let path = [
        1e-6, 3e-6, 5e-6, 4.5e-6, 4.2e-6, 4.4e-6, 4.6e-6, 5.2e-6, 6e-6,
    ];
    let (n, change) = (path.len(), 6);
    const L: usize = mcdem::ffi::bindings::MCDEM_NORMAL_HISTORY_LEN as usize;
    let (mut probe, mut f, mut h) = (vec![0.0; n], vec![0.0; n], vec![0.0; n * L]);
    let (status, text) = with_message(|buffer, len| unsafe {
        mcdem_cpp_normal_path(
            path.as_ptr(),
            n as i32,
            change as i32,
            probe.as_mut_ptr(),
            f.as_mut_ptr(),
            h.as_mut_ptr(),
            buffer,
            len,
        )
    });
    assert_eq!(
        status, 0,
        "{} (2: update_history 0 changed the history)",
        text
    );
    let coefficients = common::paper_coefficients(0.352, 1.3);
    let law = law(coefficients, Options::default());
    let mut delta_max = 0.0;
    for k in 0..n {
        let rj = if k < change { R } else { 0.8 * R };
        // the constants made afresh at every call: what the cache must reproduce
        let c = law.contact_constants(R, rj, mass(R), mass(rj));
        let input = NormalInput {
            overlap: path[k],
            radius_i: R,
            radius_j: rj,
            normal_velocity: -0.01,
            trace_i: 1e6,
            trace_j: 2e6,
            stress: None,
            normal: Vector3::zeros(),
        };
        let out = law.evaluate_normal(&c, &input, delta_max).unwrap();
        assert_eq!(probe[k], out.normal_force, "probe force at step {k}");
        assert_eq!(f[k], out.normal_force, "force at step {k}");
        delta_max = out.max_overlap;
        let r = law.radius_constants(R, rj);
        let expected = [
            delta_max,
            r.radius_sum,
            r.radius_product,
            r.effective_radius,
            r.sqrt_effective_radius,
            r.unloading_slope,
        ];
        assert_eq!(&h[k * L..(k + 1) * L], &expected, "history at step {k}");
    }
    assert!(f[change] != f[change - 1] && f[change] > 0.0);
}

/// The law's table seen from C++: every setting listed and its default accepted, options set by
/// name, the option line of mcdem run.
#[test]
fn settings_by_name_through_the_table() {
    let (n, text) = with_message(|buffer, len| unsafe { mcdem_cpp_settings(buffer, len) });
    assert_eq!(n as usize, mcdem::law::table::SETTINGS.len());
    let o = Options {
        k2_mode: mcdem::law::K2Mode::Constant,
        limit_force: true,
        ..Options::default()
    };
    assert_eq!(text, o.describe());
}

/// A bad value or name: MCDEM_ERR_INVALID_PARAMETER, the message naming the setting and what it
/// takes, the options untouched.
#[test]
fn a_bad_setting_names_the_key_and_the_values() {
    for (name, value, want) in [
        (c"reset", c"sometimes", "reset 'sometimes': the value must be one of liggghts|self_consistent|liggghts_linear_bug"),
        (c"limitForce", c"maybe", "limitForce 'maybe': the value must be on or off"),
        (c"k2mode", c"constant", "'k2mode' is not a setting of the mcdem law (settings: overlap_exponent k2_mode"),
    ] {
        let (status, text) = with_message(|buffer, len| unsafe { mcdem_cpp_option_error(name.as_ptr(), value.as_ptr(), buffer, len) });
        assert_eq!(status, 1, "MCDEM_ERR_INVALID_PARAMETER");
        assert!(text.starts_with(want), "{text}");
    }
}

/// Every parameter set by its name from the list gives a valid law; an unknown name is refused
/// with the list.
#[test]
fn parameters_by_name_through_the_table() {
    let mut count = 0;
    let (status, text) = with_message(|buffer, len| unsafe {
        mcdem_cpp_parameters_by_name(&mut count, buffer, len)
    });
    assert_eq!(count, 11);
    assert_eq!(status, 1, "{text}");
    assert!(
        text.starts_with("'youngModulus' is not a parameter of the mcdem law (parameters: youngsModulus poissonsRatio coefficientRestitution"),
        "{}",
        text
    );
}
