//! The lagged particle stress trace on a periodic fcc lattice held fixed (docs/model.md §17 T8):
//! every contact force follows the explicit-lag iterates F⁽ᵏ⁾ = F_H(1 − g^(k+1))/(1 − g).

mod engine_support;

use engine_support::*;
use mcdem::engine::{EngineError, Simulation};
use mcdem::law::Options;

/// [`fcc_cells`] with the default options.
fn fcc(delta: f64, beta: f64) -> (Simulation, f64) {
    fcc_cells(delta, beta, |p, w| laws(p, w, &Options::default()))
}

#[test]
fn fcc_lattice_follows_the_explicit_lag_iterates() {
    for (delta, f_model, g_model, f_total_model) in [
        (10e-6, 4.226414e-2, 0.111150, 4.754924e-2),
        (30e-6, 0.2196109, 0.298350, 0.3129921),
    ] {
        let beta = 1.3;
        let (mut sim, _) = fcc(delta, beta);
        let (f_hertz, g) = fcc_expected(delta, beta);
        assert!(close(f_hertz, f_model, 1e-6, f_model));
        assert!(close(g, g_model, 1e-5, 1.0));
        let arm = R - delta / 2.0;
        sim.setup().unwrap();
        assert_eq!(sim.contact_count(), 32 * 12 / 2);
        let mut k = 0;
        loop {
            // pass k: every particle has 12 equal contacts, S_i = 12·l·F⁽ᵏ⁾
            let want = f_hertz * (1.0 - g.powi(k + 1)) / (1.0 - g);
            for &s in sim.stress_sum() {
                let f = s / (12.0 * arm);
                assert!(
                    close(f, want, 1e-9, want),
                    "δ = {delta:e}, pass {k}: F = {f:e}, expected {want:e}"
                );
            }
            let stats = sim.gain_stats();
            assert!(close(stats.max, g, 1e-12, 1.0) && close(stats.mean, g, 1e-12, 1.0));
            if k == 60 {
                break;
            }
            sim.step().unwrap();
            k += 1;
        }
        let f_total = f_hertz / (1.0 - g);
        assert!(close(f_total, f_total_model, 1e-6, f_total_model));
        let trace = sim.stress_sum()[0] / (4.0 / 3.0 * std::f64::consts::PI * R.powi(3));
        if delta == 10e-6 {
            assert!(close(trace, 1.294076e7, 1e-6, 1.294076e7), "T = {trace:e}");
        }
        // the trace used in the last step is the previous step's
        let t_used = sim.stress_trace()[0];
        assert!(close(t_used, trace, 1e-12, trace));
        let report = sim.timestep_report();
        println!("δ = {delta:e}: {report}");
        assert!(report.contact.unwrap() < report.rayleigh.unwrap());
    }
}

/// A second set-up in the same step (LIGGGHTS' set-up of the next `run`) restarts S without
/// moving T, so the iterates continue unchanged.
#[test]
fn setup_in_the_same_step_keeps_the_trace() {
    let (mut a, _) = fcc(10e-6, 1.3);
    let (mut b, _) = fcc(10e-6, 1.3);
    a.setup().unwrap();
    b.setup().unwrap();
    for _ in 0..5 {
        a.step().unwrap();
        b.step().unwrap();
        b.setup().unwrap();
    }
    assert_eq!(a.stress_sum(), b.stress_sum());
    assert_eq!(a.stress_trace(), b.stress_trace());
}

/// The gain limit stops the run with the particle and the step.
#[test]
fn gain_above_limit_is_an_error() {
    let (mut sim, _) = fcc(30e-6, 6.0);
    match sim.setup() {
        Err(EngineError::Gain { id, step, gain, .. }) => {
            assert_eq!(step, 0);
            assert!(id >= 1 && gain > 0.95, "{id} {gain}");
        }
        other => panic!("{other:?}"),
    }
}
