//! Tests of `search.rs`.
use super::*;

/// A batch evaluator of `f` that counts evaluations and batch sizes.
fn counted<'a>(
    f: &'a dyn Fn(&[f64]) -> f64,
    done: &'a dyn Fn(f64) -> bool,
    calls: &'a mut Vec<usize>,
) -> impl FnMut(&[Vec<f64>]) -> Vec<Value> + 'a {
    move |pts: &[Vec<f64>]| {
        calls.push(pts.len());
        pts.iter()
            .map(|p| {
                let v = f(p);
                Value {
                    f: v,
                    done: done(v),
                }
            })
            .collect()
    }
}

#[test]
fn root_of_a_near_linear_residual_in_few_evaluations() {
    // Relative residual of a stress that rises with β like σ0·(1 + 0.15 β + 0.01 β²),
    // target at β = 1.3 on [0, 3]: t = β/3.
    let sigma = |b: f64| 1.0 + 0.15 * b + 0.01 * b * b;
    let f = |p: &[f64]| (sigma(3.0 * p[0]) - sigma(1.3)) / sigma(1.3);
    let never = |_: f64| false;
    let mut calls = Vec::new();
    let out = {
        let mut ev = counted(&f, &never, &mut calls);
        brent_root(&mut ev, None, &|_| 1e-3 / 3.0, 40)
    };
    assert_eq!(out.stop, Stop::Tolerance);
    assert!((3.0 * out.best[0] - 1.3).abs() < 1e-3, "{:?}", out);
    assert!(out.evaluations <= 6, "{} evaluations", out.evaluations);
    assert_eq!(calls[0], 2, "the bounds are evaluated together");
    // With the point tolerance as the stop target: fewer.
    let close = |v: f64| v.abs() <= 1e-3;
    let mut calls = Vec::new();
    let out = {
        let mut ev = counted(&f, &close, &mut calls);
        brent_root(&mut ev, None, &|_| 1e-3 / 3.0, 40)
    };
    assert_eq!(out.stop, Stop::Target);
    assert!(out.evaluations <= 4, "{} evaluations", out.evaluations);
}

#[test]
fn root_from_a_start_brackets_by_secant_steps() {
    // Root at t = 0.9, start at 0.1: the bracket has to be widened.
    let f = |p: &[f64]| (p[0] - 0.9) * (1.0 + p[0]);
    let never = |_: f64| false;
    let mut calls = Vec::new();
    let out = {
        let mut ev = counted(&f, &never, &mut calls);
        brent_root(&mut ev, Some(0.1), &|_| 1e-4, 40)
    };
    assert_eq!(out.stop, Stop::Tolerance);
    assert!((out.best[0] - 0.9).abs() < 1e-4, "{:?}", out);
    assert!(out.evaluations <= 9, "{} evaluations", out.evaluations);
    // No root in range: said so, no endless search.
    let g = |p: &[f64]| 1.0 + p[0];
    let mut calls = Vec::new();
    let out = {
        let mut ev = counted(&g, &never, &mut calls);
        brent_root(&mut ev, None, &|_| 1e-4, 40)
    };
    assert!(matches!(out.stop, Stop::NoRoot(_)), "{:?}", out.stop);
    assert_eq!(out.best, [0.0]);
    let mut calls = Vec::new();
    let out = {
        let mut ev = counted(&g, &never, &mut calls);
        brent_root(&mut ev, Some(0.5), &|_| 1e-4, 40)
    };
    assert!(matches!(out.stop, Stop::NoRoot(_)), "{:?}", out.stop);
    assert!(out.evaluations <= 6);
}

#[test]
fn minimum_of_a_one_parameter_fit() {
    // 1 − R²-like objective: quadratic near the minimum at β = 1 on [0, 3], a little skewed.
    let f = |p: &[f64]| {
        let b = 3.0 * p[0];
        let d = b - 1.0;
        0.004 * d * d * (1.0 + 0.3 * d)
    };
    let never = |_: f64| false;
    let mut calls = Vec::new();
    let out = {
        let mut ev = counted(&f, &never, &mut calls);
        // Tolerance 1e-3 relative on β: 1e-3·β/3 in t.
        brent_min(&mut ev, None, &|t| 1e-3 * (3.0 * t).max(0.03) / 3.0, 40)
    };
    assert_eq!(out.stop, Stop::Tolerance);
    assert!((3.0 * out.best[0] - 1.0).abs() < 2e-3, "{:?}", out);
    assert!(
        out.evaluations <= 15,
        "a 1-D fit in {} evaluations",
        out.evaluations
    );
    assert_eq!(calls[0], 2, "the first two points are evaluated together");
    // The minimum at a bound.
    let g = |p: &[f64]| (p[0] - 1.2) * (p[0] - 1.2);
    let mut calls = Vec::new();
    let out = {
        let mut ev = counted(&g, &never, &mut calls);
        brent_min(&mut ev, Some(0.5), &|_| 1e-3, 40)
    };
    assert!(out.best[0] > 0.997, "{:?}", out);
    assert!(out.evaluations <= 20, "{}", out.evaluations);
}

#[test]
fn nelder_mead_on_a_bounded_valley() {
    // A curved valley (Rosenbrock-like, scaled) with the minimum at (0.4, 0.6).
    let f = |p: &[f64]| {
        let (x, y) = (p[0] - 0.4, p[1] - 0.6);
        (y - 0.5 * x - x * x).powi(2) * 20.0 + x * x
    };
    let never = |_: f64| false;
    let mut calls = Vec::new();
    let out = {
        let mut ev = counted(&f, &never, &mut calls);
        nelder_mead(&mut ev, &[0.5, 0.5], &|_, _| 1e-3, 200)
    };
    assert_eq!(out.stop, Stop::Tolerance);
    assert!(
        (out.best[0] - 0.4).abs() < 5e-3 && (out.best[1] - 0.6).abs() < 5e-3,
        "{:?}",
        out
    );
    assert!(out.evaluations <= 120, "{} evaluations", out.evaluations);
    assert_eq!(calls[0], 3, "the first simplex is evaluated together");
    // The minimum outside the box: the search stays inside and ends at the bound.
    let g = |p: &[f64]| (p[0] + 0.5).powi(2) + (p[1] - 0.3).powi(2);
    let mut calls = Vec::new();
    let out = {
        let mut ev = counted(&g, &never, &mut calls);
        nelder_mead(&mut ev, &[0.5, 0.5], &|_, _| 1e-3, 200)
    };
    assert!(
        out.best[0] < 5e-3 && (out.best[1] - 0.3).abs() < 5e-3,
        "{:?}",
        out
    );
    // Stop targets end the search at once; the budget is respected.
    let close = |v: f64| v < 1e-2;
    let mut calls = Vec::new();
    let out = {
        let mut ev = counted(&f, &close, &mut calls);
        nelder_mead(&mut ev, &[0.5, 0.5], &|_, _| 1e-6, 200)
    };
    assert_eq!(out.stop, Stop::Target);
    assert!(out.value.f < 1e-2);
    let mut calls = Vec::new();
    let out = {
        let mut ev = counted(&f, &never, &mut calls);
        nelder_mead(&mut ev, &[0.5, 0.5], &|_, _| 1e-9, 12)
    };
    assert_eq!(out.stop, Stop::MaxEvaluations);
    assert!(out.evaluations <= 12);
}
/// Residuals of a curve y = (1 + a·x)·s·x² sampled at 20 x, against the curve at
/// (a, s) = (a0, s0); parameters on [0, 1] as (a/3, s/2).
fn curve_residuals(p: &[f64], a0: f64, s0: f64) -> Vec<f64> {
    let (a, sc) = (3.0 * p[0], if p.len() > 1 { 2.0 * p[1] } else { 1.0 });
    (1..=20)
        .map(|k| {
            let x = k as f64 / 20.0;
            ((1.0 + a * x) * sc * x * x - (1.0 + a0 * x) * s0 * x * x) * 0.3
        })
        .collect()
}

/// Evaluates the curve residuals (answer a = 1, s = 1), noting each batch's size in `batches`.
fn curve_batches(batches: &mut Vec<usize>) -> impl FnMut(&[Vec<f64>]) -> Vec<Residuals> + '_ {
    |pts: &[Vec<f64>]| {
        batches.push(pts.len());
        pts.iter()
            .map(|p| Residuals {
                r: curve_residuals(p, 1.0, 1.0),
                done: false,
            })
            .collect()
    }
}

#[test]
fn gauss_newton_fits_curves_in_few_evaluations() {
    let mut batches = Vec::new();
    // One parameter (s fixed at the answer): residuals linear in a.
    let out = gauss_newton(
        &mut curve_batches(&mut batches),
        &[0.5],
        &|_, t| 1e-3 * t.max(0.01),
        40,
        1,
    );
    assert_eq!(out.stop, Stop::Tolerance);
    assert!((3.0 * out.best[0] - 1.0).abs() < 1e-6, "{:?}", out);
    // 2 (start and difference), 1 step, 2 (central differences at the answer).
    assert!(out.evaluations <= 5, "{} evaluations", out.evaluations);
    assert_eq!(batches[0], 2, "the base point and its difference together");
    // Two parameters, a and s, bilinear residuals, from a poor start.
    let mut batches = Vec::new();
    let out = gauss_newton(
        &mut curve_batches(&mut batches),
        &[0.8, 0.8],
        &|_, t| 1e-3 * t.max(0.01),
        40,
        2,
    );
    assert_eq!(out.stop, Stop::Tolerance);
    assert!(
        (3.0 * out.best[0] - 1.0).abs() < 3e-3 && (2.0 * out.best[1] - 1.0).abs() < 3e-3,
        "{:?}",
        out
    );
    assert!(out.evaluations <= 15, "{} evaluations", out.evaluations);
    assert_eq!(batches[0], 3);
    // A failed evaluation is a rejected step, not the end.
    let mut calls = 0;
    let mut ev = |pts: &[Vec<f64>]| -> Vec<Residuals> {
        pts.iter()
            .map(|p| {
                calls += 1;
                Residuals {
                    r: if calls == 3 {
                        vec![]
                    } else {
                        curve_residuals(p, 1.0, 1.0)
                    },
                    done: false,
                }
            })
            .collect()
    };
    let out = gauss_newton(&mut ev, &[0.5], &|_, t| 1e-3 * t.max(0.01), 40, 1);
    assert!((3.0 * out.best[0] - 1.0).abs() < 1e-3, "{:?}", out);
}
