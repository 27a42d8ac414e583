//! The searches, on unit coordinates t ∈ [0, 1] per parameter (the bounds mapped linearly or
//! logarithmically, see `Parameter::value`):
//!
//! * [`brent_root`]: Brent–Dekker root finding (bisection, secant, inverse quadratic
//!   interpolation; Brent 1973, ch. 4) on a signed residual, for one parameter and one point
//!   target: a near-linear residual is solved in 3–5 evaluations.
//! * [`brent_min`]: Brent's minimisation (golden section and parabolic interpolation; Brent 1973,
//!   ch. 5) for one parameter.
//! * [`gauss_newton`]: Gauss–Newton / Levenberg–Marquardt with Broyden updates on the residual
//!   vector of J (curves), for one or more parameters: few evaluations when the curve moves
//!   nearly linearly with the parameters.
//! * [`nelder_mead`]: Nelder–Mead simplex (Nelder & Mead 1965) for several parameters, a
//!   coordinate leaving [0, 1] put back on the bound.
//!
//! Each search asks for points in batches: the points of a batch are independent (the two first
//! points of a bracket, the first simplex, a shrink), so the caller may run them in parallel.
//! Every evaluation returns a value and whether it meets the stop targets; the searches also stop
//! at the parameter tolerance (`tol(i, t)`: the width in t of parameter i's tolerance at t) or
//! after `max_evaluations`.

/// What one evaluation tells a search.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Value {
    /// The objective (minimisation) or the signed residual (root finding); +∞/NaN for a failed
    /// evaluation.
    pub f: f64,
    /// The point meets the stop targets (R², point tolerance).
    pub done: bool,
}

/// Why a search stopped.
#[derive(Clone, Debug, PartialEq)]
pub enum Stop {
    /// An evaluation met the stop targets.
    Target,
    /// The parameters are known to the tolerance.
    Tolerance,
    /// The evaluation budget is spent.
    MaxEvaluations,
    /// Root finding: no sign change of the residual within the bounds (or a failed evaluation).
    NoRoot(String),
}

impl std::fmt::Display for Stop {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        match self {
            Stop::Target => write!(f, "stop targets met"),
            Stop::Tolerance => write!(f, "parameter tolerance reached"),
            Stop::MaxEvaluations => write!(f, "max_evaluations reached"),
            Stop::NoRoot(why) => write!(f, "no root: {why}"),
        }
    }
}

/// The result of a search.
#[derive(Clone, Debug, PartialEq)]
pub struct Outcome {
    /// The best point (unit coordinates).
    pub best: Vec<f64>,
    /// Its value.
    pub value: Value,
    /// Points evaluated (including repeats the caller may have cached).
    pub evaluations: usize,
    /// Why the search stopped.
    pub stop: Stop,
}

impl Outcome {
    /// The outcome with the `best` point found (none: NaNs in `n` coordinates) after
    /// `evaluations`.
    fn of(best: Option<(Vec<f64>, Value)>, n: usize, evaluations: usize, stop: Stop) -> Outcome {
        let (best, value) = best.unwrap_or((
            vec![f64::NAN; n],
            Value {
                f: f64::NAN,
                done: false,
            },
        ));
        Outcome {
            best,
            value,
            evaluations,
            stop,
        }
    }
}

/// A batch evaluator: values of the points, in order.
pub type Batch<'a> = dyn FnMut(&[Vec<f64>]) -> Vec<Value> + 'a;

/// Bookkeeping shared by the searches: the budget and the best point so far.
struct Tracker<'a, 'b> {
    eval: &'a mut Batch<'b>,
    count: usize,
    max: usize,
    best: Option<(Vec<f64>, Value)>,
    /// Rank of a value: |f| for roots, f for minima.
    root: bool,
}

impl<'a, 'b> Tracker<'a, 'b> {
    /// No evaluation yet; at most `max` of them; `root`: rank by |f| (else by f).
    fn new(eval: &'a mut Batch<'b>, max: usize, root: bool) -> Self {
        Tracker {
            eval,
            count: 0,
            max,
            best: None,
            root,
        }
    }

    fn rank(&self, v: &Value) -> f64 {
        let r = if self.root { v.f.abs() } else { v.f };
        if r.is_nan() {
            f64::INFINITY
        } else {
            r
        }
    }

    fn run(&mut self, points: &[Vec<f64>]) -> Vec<Value> {
        let values = (self.eval)(points);
        self.count += points.len();
        for (p, v) in points.iter().zip(&values) {
            let better = match &self.best {
                None => true,
                Some((_, b)) => {
                    (v.done && !b.done) || (v.done == b.done && self.rank(v) < self.rank(b))
                }
            };
            if better {
                self.best = Some((p.clone(), *v));
            }
        }
        values
    }

    fn spent(&self) -> bool {
        self.count >= self.max
    }

    fn any_done(values: &[Value]) -> bool {
        values.iter().any(|v| v.done)
    }

    fn outcome(self, stop: Stop) -> Outcome {
        Outcome::of(self.best, 1, self.count, stop)
    }
}

fn one(t: f64) -> Vec<f64> {
    vec![t]
}

/// Brent–Dekker root finding of a residual on t ∈ [0, 1]. The bracket is the two bounds
/// (evaluated together), or, from `start`, `start` and a point 0.1 further (together), widened by
/// secant steps within the bounds until the residual changes sign. `tol(t)`: absolute tolerance
/// in t at t; the root is bracketed to within ±tol/2 when the search stops on tolerance.
pub fn brent_root(
    eval: &mut Batch,
    start: Option<f64>,
    tol: &dyn Fn(f64) -> f64,
    max_evaluations: usize,
) -> Outcome {
    let mut tr = Tracker::new(eval, max_evaluations, true);
    // Bracket.
    let (mut a, mut fa, mut b, mut fb);
    match start {
        None => {
            let v = tr.run(&[one(0.0), one(1.0)]);
            if Tracker::any_done(&v) {
                return tr.outcome(Stop::Target);
            }
            (a, fa, b, fb) = (0.0, v[0].f, 1.0, v[1].f);
        }
        Some(s) => {
            let s = s.clamp(0.0, 1.0);
            let s2 = if s + 0.1 <= 1.0 { s + 0.1 } else { s - 0.1 };
            let v = tr.run(&[one(s), one(s2)]);
            if Tracker::any_done(&v) {
                return tr.outcome(Stop::Target);
            }
            let mut pts = vec![(s, v[0].f), (s2, v[1].f)];
            loop {
                if pts.iter().any(|p| !p.1.is_finite()) {
                    return tr.outcome(Stop::NoRoot("an evaluation failed".into()));
                }
                // Two points with a sign change?
                pts.sort_by(|p, q| p.0.total_cmp(&q.0));
                if let Some(w) = pts
                    .windows(2)
                    .find(|w| w[0].1 == 0.0 || w[1].1 == 0.0 || (w[0].1 < 0.0) != (w[1].1 < 0.0))
                {
                    (a, fa, b, fb) = (w[0].0, w[0].1, w[1].0, w[1].1);
                    break;
                }
                if tr.spent() {
                    return tr.outcome(Stop::MaxEvaluations);
                }
                // Secant through the two points of smallest |f|, the step limited to 4× their
                // distance and to the bounds; where it cannot move, the root is not in range.
                let mut by = pts.clone();
                by.sort_by(|p, q| p.1.abs().total_cmp(&q.1.abs()));
                let ((t1, f1), (t2, f2)) = (by[0], by[1]);
                let span = (t2 - t1).abs().max(1e-6);
                let mut next = if f1 != f2 {
                    t1 - f1 * (t1 - t2) / (f1 - f2)
                } else {
                    t1 + (t1 - t2)
                };
                next = next.clamp(t1 - 4.0 * span, t1 + 4.0 * span).clamp(0.0, 1.0);
                if pts.iter().any(|p| (p.0 - next).abs() < 1e-12) {
                    return tr.outcome(Stop::NoRoot(format!(
                        "the residual keeps its sign up to the bound t = {next} (it is {f1:+.4e} there)"
                    )));
                }
                let v = tr.run(&[one(next)]);
                if v[0].done {
                    return tr.outcome(Stop::Target);
                }
                pts.push((next, v[0].f));
            }
        }
    }
    if !(fa.is_finite() && fb.is_finite()) {
        return tr.outcome(Stop::NoRoot("an evaluation failed".into()));
    }
    if fa != 0.0 && fb != 0.0 && (fa < 0.0) == (fb < 0.0) {
        return tr.outcome(Stop::NoRoot(format!(
            "the residual has the same sign at t = {a} ({fa:+.4e}) and t = {b} ({fb:+.4e})"
        )));
    }
    if fa == 0.0 || fb == 0.0 {
        return tr.outcome(Stop::Target);
    }
    // Brent–Dekker (zeroin).
    let (mut c, mut fc) = (a, fa);
    let mut d = b - a;
    let mut e = d;
    loop {
        if (fb > 0.0) == (fc > 0.0) {
            c = a;
            fc = fa;
            d = b - a;
            e = d;
        }
        if fc.abs() < fb.abs() {
            a = b;
            b = c;
            c = a;
            fa = fb;
            fb = fc;
            fc = fa;
        }
        let tol1 = 2.0 * f64::EPSILON * b.abs() + 0.5 * tol(b);
        let xm = 0.5 * (c - b);
        if xm.abs() <= tol1 || fb == 0.0 {
            return tr.outcome(Stop::Tolerance);
        }
        if tr.spent() {
            return tr.outcome(Stop::MaxEvaluations);
        }
        if e.abs() >= tol1 && fa.abs() > fb.abs() {
            let s = fb / fa;
            let (mut p, mut q);
            if a == c {
                p = 2.0 * xm * s;
                q = 1.0 - s;
            } else {
                let qq = fa / fc;
                let r = fb / fc;
                p = s * (2.0 * xm * qq * (qq - r) - (b - a) * (r - 1.0));
                q = (qq - 1.0) * (r - 1.0) * (s - 1.0);
            }
            if p > 0.0 {
                q = -q;
            }
            p = p.abs();
            if 2.0 * p < (3.0 * xm * q - (tol1 * q).abs()).min((e * q).abs()) {
                e = d;
                d = p / q;
            } else {
                d = xm;
                e = d;
            }
        } else {
            d = xm;
            e = d;
        }
        a = b;
        fa = fb;
        b += if d.abs() > tol1 { d } else { tol1.copysign(xm) };
        let v = tr.run(&[one(b)]);
        if v[0].done {
            return tr.outcome(Stop::Target);
        }
        fb = v[0].f;
        if !fb.is_finite() {
            return tr.outcome(Stop::NoRoot(format!("the evaluation at t = {b} failed")));
        }
    }
}

/// The golden-section ratio (3 − √5)/2.
const GOLDEN: f64 = 0.381_966_011_250_105_1;

/// Brent's minimisation on t ∈ [0, 1]. The first two points (`start` or the golden point, and
/// the golden step from it) are evaluated together; they are Brent's first two evaluations.
/// Stops when the minimum is bracketed to about ±tol(t).
pub fn brent_min(
    eval: &mut Batch,
    start: Option<f64>,
    tol: &dyn Fn(f64) -> f64,
    max_evaluations: usize,
) -> Outcome {
    let mut tr = Tracker::new(eval, max_evaluations, false);
    let (mut a, mut b) = (0.0f64, 1.0f64);
    let x0 = start.unwrap_or(GOLDEN).clamp(0.0, 1.0);
    let (mut x, mut w, mut v) = (x0, x0, x0);
    let mut e: f64 = if x >= 0.5 { a - x } else { b - x };
    let mut d = GOLDEN * e;
    let u0 = x + d;
    let first = tr.run(&[one(x), one(u0)]);
    if Tracker::any_done(&first) {
        return tr.outcome(Stop::Target);
    }
    let big = |f: f64| if f.is_nan() { f64::INFINITY } else { f };
    let (mut fx, mut fw, mut fv) = (big(first[0].f), big(first[0].f), big(first[0].f));
    let mut pending = Some((u0, big(first[1].f)));
    loop {
        if let Some((u, fu)) = pending.take() {
            // Brent's update with the new point u.
            if fu <= fx {
                if u >= x {
                    a = x;
                } else {
                    b = x;
                }
                (v, fv) = (w, fw);
                (w, fw) = (x, fx);
                (x, fx) = (u, fu);
            } else {
                if u < x {
                    a = u;
                } else {
                    b = u;
                }
                if fu <= fw || w == x {
                    (v, fv) = (w, fw);
                    (w, fw) = (u, fu);
                } else if fu <= fv || v == x || v == w {
                    (v, fv) = (u, fu);
                }
            }
        }
        let xm = 0.5 * (a + b);
        let tol1 = 0.5 * tol(x) + 1e-12;
        let tol2 = 2.0 * tol1;
        if (x - xm).abs() <= tol2 - 0.5 * (b - a) {
            return tr.outcome(Stop::Tolerance);
        }
        if tr.spent() {
            return tr.outcome(Stop::MaxEvaluations);
        }
        let mut golden = true;
        if e.abs() > tol1 && fx.is_finite() && fw.is_finite() && fv.is_finite() {
            // Parabola through x, w, v.
            let r = (x - w) * (fx - fv);
            let mut q = (x - v) * (fx - fw);
            let mut p = (x - v) * q - (x - w) * r;
            q = 2.0 * (q - r);
            if q > 0.0 {
                p = -p;
            }
            q = q.abs();
            let etemp = e;
            if p.abs() < (0.5 * q * etemp).abs() && p > q * (a - x) && p < q * (b - x) {
                e = d;
                d = p / q;
                let u = x + d;
                if u - a < tol2 || b - u < tol2 {
                    d = tol1.copysign(xm - x);
                }
                golden = false;
            }
        }
        if golden {
            e = if x >= xm { a - x } else { b - x };
            d = GOLDEN * e;
        }
        let u = if d.abs() >= tol1 {
            x + d
        } else {
            x + tol1.copysign(d)
        };
        let value = tr.run(&[one(u)]);
        if value[0].done {
            return tr.outcome(Stop::Target);
        }
        pending = Some((u, big(value[0].f)));
    }
}

/// Project a coordinate onto [0, 1] (a vertex beyond a bound is put on it; a minimum on the
/// bound is reached, the simplex then searching along the bound).
fn fold(t: f64) -> f64 {
    t.clamp(0.0, 1.0)
}

/// Nelder–Mead on [0, 1]^n (reflection 1, expansion 2, contraction ½, shrink ½). The first
/// simplex is `start` (or the centre) and a step of 0.2 along each axis, evaluated together;
/// a shrink's n points are evaluated together. Stops when every vertex lies within tol(i, t) of
/// the best in every coordinate i.
pub fn nelder_mead(
    eval: &mut Batch,
    start: &[f64],
    tol: &dyn Fn(usize, f64) -> f64,
    max_evaluations: usize,
) -> Outcome {
    let n = start.len();
    let mut tr = Tracker::new(eval, max_evaluations, false);
    let x0: Vec<f64> = start.iter().map(|t| t.clamp(0.0, 1.0)).collect();
    let mut simplex: Vec<Vec<f64>> = vec![x0.clone()];
    for i in 0..n {
        let mut p = x0.clone();
        p[i] = if x0[i] + 0.2 <= 1.0 {
            x0[i] + 0.2
        } else {
            x0[i] - 0.2
        };
        simplex.push(p);
    }
    let big = |f: f64| if f.is_nan() { f64::INFINITY } else { f };
    let first = tr.run(&simplex);
    if Tracker::any_done(&first) {
        return tr.outcome(Stop::Target);
    }
    let mut values: Vec<f64> = first.iter().map(|v| big(v.f)).collect();
    let along = |c: &[f64], p: &[f64], k: f64| -> Vec<f64> {
        c.iter()
            .zip(p)
            .map(|(ci, pi)| fold(ci + k * (pi - ci)))
            .collect()
    };
    loop {
        let mut order: Vec<usize> = (0..=n).collect();
        order.sort_by(|&i, &j| values[i].total_cmp(&values[j]));
        simplex = order.iter().map(|&i| simplex[i].clone()).collect();
        values = order.iter().map(|&i| values[i]).collect();
        let best = simplex[0].clone();
        let small = simplex[1..]
            .iter()
            .all(|p| (0..n).all(|i| (p[i] - best[i]).abs() <= tol(i, best[i])));
        if small {
            return tr.outcome(Stop::Tolerance);
        }
        if tr.spent() {
            return tr.outcome(Stop::MaxEvaluations);
        }
        let centroid: Vec<f64> = (0..n)
            .map(|i| simplex[..n].iter().map(|p| p[i]).sum::<f64>() / n as f64)
            .collect();
        let worst = simplex[n].clone();
        let xr = along(&centroid, &worst, -1.0);
        let vr = tr.run(std::slice::from_ref(&xr))[0];
        if vr.done {
            return tr.outcome(Stop::Target);
        }
        let fr = big(vr.f);
        if fr < values[0] {
            if tr.spent() {
                simplex[n] = xr;
                values[n] = fr;
                continue;
            }
            let xe = along(&centroid, &worst, -2.0);
            let ve = tr.run(std::slice::from_ref(&xe))[0];
            if ve.done {
                return tr.outcome(Stop::Target);
            }
            let fe = big(ve.f);
            if fe < fr {
                simplex[n] = xe;
                values[n] = fe;
            } else {
                simplex[n] = xr;
                values[n] = fr;
            }
            continue;
        }
        if fr < values[n - 1] {
            simplex[n] = xr;
            values[n] = fr;
            continue;
        }
        if tr.spent() {
            continue;
        }
        // Contraction: outside (towards xr) when xr beats the worst, else inside.
        let (xc, accept_below) = if fr < values[n] {
            (along(&centroid, &worst, -0.5), fr)
        } else {
            (along(&centroid, &worst, 0.5), values[n])
        };
        let vc = tr.run(std::slice::from_ref(&xc))[0];
        if vc.done {
            return tr.outcome(Stop::Target);
        }
        let fc = big(vc.f);
        if fc <= accept_below {
            simplex[n] = xc;
            values[n] = fc;
            continue;
        }
        if tr.count + n > tr.max {
            return tr.outcome(Stop::MaxEvaluations);
        }
        // Shrink towards the best.
        let shrunk: Vec<Vec<f64>> = simplex[1..].iter().map(|p| along(&best, p, 0.5)).collect();
        let vs = tr.run(&shrunk);
        if Tracker::any_done(&vs) {
            return tr.outcome(Stop::Target);
        }
        for (k, (p, v)) in shrunk.into_iter().zip(vs).enumerate() {
            simplex[k + 1] = p;
            values[k + 1] = big(v.f);
        }
    }
}

/// What a least-squares evaluation tells a search: the residual vector r of J = Σ r² (empty for a
/// failed evaluation) and whether the point meets the stop targets.
#[derive(Clone, Debug, PartialEq)]
pub struct Residuals {
    /// The residuals r_k (empty for a failed evaluation).
    pub r: Vec<f64>,
    /// The point meets the stop targets (R² and point tolerances).
    pub done: bool,
}

/// A batch evaluator of residual vectors.
pub type ResidualBatch<'a> = dyn FnMut(&[Vec<f64>]) -> Vec<Residuals> + 'a;

fn sum_squares(r: &[f64]) -> f64 {
    if r.is_empty() {
        f64::INFINITY
    } else {
        r.iter().map(|v| v * v).sum()
    }
}

/// Gauss–Newton with a Levenberg–Marquardt damping on [0, 1]^n for least-squares targets
/// (curves: J = Σ w(1 − R²) is a sum of squared residuals). The Jacobian comes from forward
/// differences of 0.1 along each axis, the n + 1 points evaluated together, and is kept up to
/// date by Broyden's rank-one update from each step. A step that does not lower J raises the
/// damping. When the next step is within tol(i, t) in every coordinate (or two steps in a row
/// failed), the Jacobian is taken afresh by central differences of ±0.05 at the current point
/// (2n runs, together) unless it already is; the search stops when the step from a fresh
/// Jacobian is within the tolerance. With `width` ≥ 2 (parallel jobs) each step is run together
/// with the doubled step, and the better is taken. A residual near-linear in the parameters
/// takes about 3n + 3 evaluations.
pub fn gauss_newton(
    eval: &mut ResidualBatch,
    start: &[f64],
    tol: &dyn Fn(usize, f64) -> f64,
    max_evaluations: usize,
    width: usize,
) -> Outcome {
    let n = start.len();
    let mut count = 0usize;
    let mut best: Option<(Vec<f64>, Value)> = None;
    // Count a batch of evaluations and keep the best point; true: one meets the targets.
    let record = |points: &[Vec<f64>],
                  results: &[Residuals],
                  best: &mut Option<(Vec<f64>, Value)>,
                  count: &mut usize| {
        *count += points.len();
        for (p, res) in points.iter().zip(results) {
            let v = Value {
                f: sum_squares(&res.r),
                done: res.done,
            };
            let better = match best {
                None => true,
                Some((_, b)) => (v.done && !b.done) || (v.done == b.done && v.f < b.f),
            };
            if better {
                *best = Some((p.clone(), v));
            }
        }
        results.iter().any(|q| q.done)
    };
    let finish = |best, count, stop| Outcome::of(best, n, count, stop);
    let mut x: Vec<f64> = start.iter().map(|t| t.clamp(0.0, 1.0)).collect();
    let mut points = vec![x.clone()];
    let mut steps = Vec::with_capacity(n);
    for i in 0..n {
        let h = if x[i] + 0.1 <= 1.0 { 0.1 } else { -0.1 };
        let mut p = x.clone();
        p[i] += h;
        steps.push(h);
        points.push(p);
    }
    let first = eval(&points);
    if record(&points, &first, &mut best, &mut count) {
        return finish(best, count, Stop::Target);
    }
    let mut r = first[0].r.clone();
    let m = r.len();
    if m == 0 || first.iter().any(|f| f.r.len() != m) {
        return finish(
            best,
            count,
            Stop::NoRoot("an evaluation of the first differences failed".into()),
        );
    }
    // Jacobian, m × n, column-major in a flat vector.
    let mut jac = vec![0.0; m * n];
    for i in 0..n {
        for k in 0..m {
            jac[i * m + k] = (first[i + 1].r[k] - r[k]) / steps[i];
        }
    }
    let mut f = sum_squares(&r);
    let mut lambda = 0.0f64;
    // Whether the Jacobian comes from differences at the current x (no step accepted since).
    let mut fresh = true;
    let mut rejected = 0usize;
    loop {
        if count >= max_evaluations {
            return finish(best, count, Stop::MaxEvaluations);
        }
        // (JᵀJ + λ diag(JᵀJ)) δ = −Jᵀr.
        let mut a = nalgebra::DMatrix::<f64>::zeros(n, n);
        let mut g = nalgebra::DVector::<f64>::zeros(n);
        for i in 0..n {
            for j in 0..n {
                a[(i, j)] = (0..m).map(|k| jac[i * m + k] * jac[j * m + k]).sum();
            }
            g[i] = -(0..m).map(|k| jac[i * m + k] * r[k]).sum::<f64>();
        }
        for i in 0..n {
            let d = a[(i, i)].max(1e-12 * (1.0 + a.max()));
            a[(i, i)] += lambda * d + 1e-14 * (1.0 + a.max());
        }
        let Some(delta) = a.lu().solve(&g) else {
            return finish(
                best,
                count,
                Stop::NoRoot("the residuals do not depend on the parameters".into()),
            );
        };
        let x_new: Vec<f64> = (0..n).map(|i| (x[i] + delta[i]).clamp(0.0, 1.0)).collect();
        let step: Vec<f64> = (0..n).map(|i| x_new[i] - x[i]).collect();
        let small = (0..n).all(|i| step[i].abs() <= tol(i, x[i]));
        if (small || rejected >= 2) && !fresh {
            // Broyden's updates only correct the Jacobian along the steps taken: before stopping
            // (or after repeated failures) take it afresh at x by central differences of ±0.05
            // (2n runs, together; one-sided at a bound), which are free of the curvature error of
            // forward differences — in a narrow valley that error alone can stall the search.
            if count + 2 * n > max_evaluations {
                return finish(best, count, Stop::MaxEvaluations);
            }
            let mut pts = Vec::with_capacity(2 * n);
            let mut spans = Vec::with_capacity(n);
            for i in 0..n {
                let (lo, hi) = ((x[i] - 0.05).max(0.0), (x[i] + 0.05).min(1.0));
                for t in [lo, hi] {
                    let mut p = x.clone();
                    p[i] = t;
                    pts.push(p);
                }
                spans.push(hi - lo);
            }
            let res = eval(&pts);
            if record(&pts, &res, &mut best, &mut count) {
                return finish(best, count, Stop::Target);
            }
            if res.iter().all(|q| q.r.len() == m) {
                for i in 0..n {
                    for k in 0..m {
                        jac[i * m + k] = (res[2 * i + 1].r[k] - res[2 * i].r[k]) / spans[i];
                    }
                }
            }
            fresh = true;
            rejected = 0;
            lambda = 0.0;
            continue;
        }
        if small {
            return finish(best, count, Stop::Tolerance);
        }
        // With a second job free, the doubled step is run alongside (a line search for free in
        // wall time: in a narrow curved valley the steps fall short).
        let mut trial = vec![x_new.clone()];
        if width >= 2 && count + 2 <= max_evaluations {
            let x2: Vec<f64> = (0..n)
                .map(|i| (x[i] + 2.0 * step[i]).clamp(0.0, 1.0))
                .collect();
            if x2 != x_new {
                trial.push(x2);
            }
        }
        let results = eval(&trial);
        if record(&trial, &results, &mut best, &mut count) {
            return finish(best, count, Stop::Target);
        }
        // Broyden: J += (Δr − J s) sᵀ / sᵀs for each trial, s and Δr from the current x; then
        // the best trial, if it lowers J, becomes the current x.
        let mut next: Option<(Vec<f64>, Vec<f64>, f64)> = None;
        for (p, res) in trial.into_iter().zip(results) {
            if res.r.len() != m {
                continue;
            }
            let s: Vec<f64> = (0..n).map(|i| p[i] - x[i]).collect();
            let ss: f64 = s.iter().map(|v| v * v).sum();
            if ss > 0.0 {
                for k in 0..m {
                    let js: f64 = (0..n).map(|i| jac[i * m + k] * s[i]).sum();
                    let u = (res.r[k] - r[k] - js) / ss;
                    for i in 0..n {
                        jac[i * m + k] += u * s[i];
                    }
                }
            }
            let f_new = sum_squares(&res.r);
            if f_new < next.as_ref().map_or(f, |n| n.2) {
                next = Some((p, res.r, f_new));
            }
        }
        let improved = next.is_some();
        if let Some((p, rp, fp)) = next {
            x = p;
            r = rp;
            f = fp;
        }
        if improved {
            lambda = if lambda < 1e-3 { 0.0 } else { lambda / 10.0 };
            fresh = false;
            rejected = 0;
        } else {
            lambda = (lambda * 10.0).max(if lambda == 0.0 { 0.1 } else { 1.0 });
            rejected += 1;
        }
    }
}

#[cfg(test)]
#[path = "search_tests.rs"]
mod tests;
