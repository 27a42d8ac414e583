//! Ensembles of a speed–error study (`[ensemble]` of the case, docs/speed-error.md): every
//! setting run as K members that differ in one deck variable; each setting's ensemble-mean
//! curve and its standard error, and the difference of the means from the reference's in per
//! cent and in units of the combined standard error.

use std::fmt::Write as _;
use std::path::Path;

use crate::analysis::compare::{metrics, RELATIVE_FLOOR};
use crate::analysis::curve::Curve;
use crate::plot::{save_styled, Figure, Series, Style};

use super::case::{Case, Ensemble, Setting};
use super::report::GOAL_PEAK;
use super::speed_error::{mark_front, run_all, write_csv, Outcome, Row, GRID};

/// A setting is as good as the reference when its mean differs by less than this many combined
/// standard errors (and by less than the tolerance).
pub const Z_GOAL: f64 = 2.0;

/// An ensemble reference counts as converged when its check's mean peak differs from it by less
/// than this (results/speed-error/README.md: halving Δt from the check).
pub const CONVERGED_PEAK: f64 = 3e-3;

/// Mean and standard error of the mean (sample standard deviation over √K) of `v`; the error
/// is NaN for fewer than two values.
pub fn mean_se(v: &[f64]) -> (f64, f64) {
    let k = v.len() as f64;
    let mean = v.iter().sum::<f64>() / k;
    if v.len() < 2 {
        return (mean, f64::NAN);
    }
    let var = v.iter().map(|x| (x - mean).powi(2)).sum::<f64>() / (k - 1.0);
    (mean, (var / k).sqrt())
}

/// One setting's ensemble: the loading branch's mean and standard error on a common strain
/// grid, and the members' peak stresses and residual strains.
#[derive(Clone, Debug, PartialEq)]
pub struct Stats {
    /// The common strain grid.
    pub x: Vec<f64>,
    /// The members' mean stress at each grid point.
    pub mean: Vec<f64>,
    /// Its standard error.
    pub se: Vec<f64>,
    /// Each member's largest stress.
    pub peaks: Vec<f64>,
    /// Each member's last strain (where unloading ended).
    pub residuals: Vec<f64>,
    /// The standard error of the mean peak stress (NaN for one member until [`pool`] fills it).
    pub peak_se: f64,
    /// The standard errors of a single-member setting were estimated by [`pool`].
    pub pooled: bool,
}

/// Give every single-member setting the spread the others show: at each grid point and for the
/// peak, the pooled variance Σ(K_i − 1)·s_i² / Σ(K_i − 1) over the settings with two or more
/// members (assumes the members' spread does not depend on the setting). Settings with one
/// member get se = √(pooled variance); nothing changes when no setting has two members.
pub fn pool(all: &mut [Stats]) {
    let dof: f64 = all
        .iter()
        .filter(|s| s.peaks.len() >= 2)
        .map(|s| s.peaks.len() as f64 - 1.0)
        .sum();
    if dof == 0.0 {
        return;
    }
    let var = |s: &Stats, se: f64| se * se * s.peaks.len() as f64 * (s.peaks.len() as f64 - 1.0);
    let n = all.iter().map(|s| s.x.len()).min().unwrap_or(0);
    let mut grid = vec![0.0; n];
    let mut peak = 0.0;
    for s in all.iter().filter(|s| s.peaks.len() >= 2) {
        for (g, &se) in grid.iter_mut().zip(&s.se) {
            *g += var(s, se);
        }
        peak += var(s, s.peak_se);
    }
    for s in all.iter_mut().filter(|s| s.peaks.len() == 1) {
        s.se = grid.iter().map(|g| (g / dof).sqrt()).collect();
        s.peak_se = (peak / dof).sqrt();
        s.pooled = true;
    }
}

/// The statistics of `members` on the grid `x` (inside every member's loading branch).
pub fn stats(members: &[Curve], x: &[f64]) -> Result<Stats, String> {
    let loading: Vec<Curve> = members.iter().map(|c| c.split_at_peak().0).collect();
    let mut mean = Vec::with_capacity(x.len());
    let mut se = Vec::with_capacity(x.len());
    for &xi in x {
        let v: Vec<f64> = loading
            .iter()
            .map(|c| c.interpolate(xi))
            .collect::<Option<_>>()
            .ok_or_else(|| format!("strain {xi} is outside a member's loading branch"))?;
        let (m, s) = mean_se(&v);
        mean.push(m);
        se.push(s);
    }
    let peaks: Vec<f64> = members
        .iter()
        .map(|c| c.y.iter().fold(f64::NEG_INFINITY, |m, &v| m.max(v)))
        .collect();
    Ok(Stats {
        x: x.to_vec(),
        mean,
        se,
        peaks: peaks.clone(),
        residuals: members.iter().map(|c| c.x[c.x.len() - 1]).collect(),
        peak_se: mean_se(&peaks).1,
        pooled: false,
    })
}

/// `n` points over the strain range every curve's loading branch covers.
pub fn common_grid(curves: &[&Curve], n: usize) -> Result<Vec<f64>, String> {
    let (mut lo, mut hi) = (f64::NEG_INFINITY, f64::INFINITY);
    for c in curves {
        let l = c.split_at_peak().0;
        let (a, b) =
            l.x.iter()
                .fold((f64::INFINITY, f64::NEG_INFINITY), |(a, b), &v| {
                    (a.min(v), b.max(v))
                });
        lo = lo.max(a);
        hi = hi.min(b);
    }
    if hi.partial_cmp(&lo) != Some(std::cmp::Ordering::Greater) {
        return Err("the members' loading branches share no strain range".into());
    }
    Ok((0..n)
        .map(|k| lo + (hi - lo) * k as f64 / (n - 1) as f64)
        .collect())
}

/// A setting's ensemble against the reference's.
#[derive(Clone, Debug, PartialEq)]
pub struct Versus {
    /// Mean and standard error of the members' peak stresses.
    pub peak: (f64, f64),
    /// |mean peak − reference mean peak| / reference mean peak.
    pub peak_rel_err: f64,
    /// The same difference over the combined standard error √(se² + se_ref²).
    pub peak_z: f64,
    /// The combined standard error of the peak over the reference mean peak.
    pub peak_rel_se: f64,
    /// Largest relative difference of the mean loading curves at strain ≥ `from`.
    pub max_rel_err: f64,
    /// Largest |difference of the means| / combined standard error at strain ≥ `from`.
    pub max_z: f64,
    /// The largest combined standard error relative to the reference mean at strain ≥ `from`.
    pub max_rel_se: f64,
    /// R² of the mean loading curve against the reference's (Eq. 15).
    pub r2_loading: f64,
    /// Mean residual strain minus the reference's (absolute) and in combined standard errors.
    pub residual: (f64, f64),
}

fn z(d: f64, a: f64, b: f64) -> f64 {
    let s = (a * a + b * b).sqrt();
    if d == 0.0 {
        0.0
    } else {
        d.abs() / s
    }
}

/// `b` against the reference `a` (same grid), over strains ≥ `from`.
pub fn versus(a: &Stats, b: &Stats, from: f64) -> Versus {
    let floor = RELATIVE_FLOOR * a.mean.iter().fold(0.0f64, |m, v| m.max(v.abs()));
    let (mut max_rel, mut max_z, mut max_rel_se) = (0.0f64, 0.0f64, 0.0f64);
    for k in 0..a.x.len() {
        if a.x[k] < from {
            continue;
        }
        let d = b.mean[k] - a.mean[k];
        let den = a.mean[k].abs().max(floor);
        max_rel = max_rel.max(d.abs() / den);
        max_z = max_z.max(z(d, a.se[k], b.se[k]));
        max_rel_se = max_rel_se.max((a.se[k].powi(2) + b.se[k].powi(2)).sqrt() / den);
    }
    let (pa, sa) = (mean_se(&a.peaks).0, a.peak_se);
    let (pb, sb) = (mean_se(&b.peaks).0, b.peak_se);
    let (ra, rsa) = mean_se(&a.residuals);
    let (rb, rsb) = mean_se(&b.residuals);
    Versus {
        peak: (pb, sb),
        peak_rel_err: (pb - pa).abs() / pa.abs(),
        peak_z: z(pb - pa, sa, sb),
        peak_rel_se: (sa * sa + sb * sb).sqrt() / pa.abs(),
        max_rel_err: max_rel,
        max_z,
        max_rel_se,
        r2_loading: metrics(&a.x, &a.mean, &b.mean).r_squared,
        residual: ((rb - ra).abs(), z(rb - ra, rsa, rsb)),
    }
}

/// Whether a setting is as good as the reference: the means differ by less than
/// [`Z_GOAL`] combined standard errors and less than the tolerance [`GOAL_PEAK`], at the peak.
pub fn as_good(v: &Versus) -> bool {
    v.peak_z < Z_GOAL && v.peak_rel_err <= GOAL_PEAK
}

/// The verdict of the page: `yes` (as good, and the ensembles are large enough to see a
/// difference of the tolerance: [`Z_GOAL`] combined standard errors ≤ [`GOAL_PEAK`]),
/// `inconclusive` (as good, but the standard errors are too large to tell a difference of the
/// tolerance), `no` otherwise.
pub fn verdict(v: &Versus) -> &'static str {
    if !as_good(v) {
        "no"
    } else if Z_GOAL * v.peak_rel_se <= GOAL_PEAK {
        "yes"
    } else {
        "inconclusive"
    }
}

/// Member `k` of setting `s`: its name `NAME@mK` and the ensemble variable set.
pub fn member(s: &Setting, e: &Ensemble, k: usize) -> Setting {
    let mut vars = s.vars.clone();
    vars.push((e.var.clone(), e.values[k].clone()));
    Setting {
        name: format!("{}@m{}", s.name, k + 1),
        vars,
        members: None,
    }
}

/// Two members with identical curves: the ensemble variable changed nothing.
fn identical(members: &[Curve]) -> Option<(usize, usize)> {
    for i in 0..members.len() {
        for j in i + 1..members.len() {
            if members[i] == members[j] {
                return Some((i, j));
            }
        }
    }
    None
}

struct Done {
    outcomes: Vec<Outcome>,
    stats: Option<Stats>,
}

/// Run every setting's members, write `report.csv`, `report.md`, `ensemble.csv`,
/// `work-precision.png` and `ensemble.png`; errors when two members of a setting give the same
/// curve (the members are not different runs).
pub fn study(
    case: &Case,
    e: &Ensemble,
    exe: &Path,
    runs: &Path,
    out: &Path,
    load_before: f64,
    jobs: usize,
) -> Result<Vec<Row>, String> {
    let count = |s: &Setting| s.members.unwrap_or(e.values.len());
    let runs_list: Vec<Setting> = case
        .settings
        .iter()
        .flat_map(|s| (0..count(s)).map(move |k| member(s, e, k)))
        .collect();
    let mut outcomes = run_all(case, exe, &runs_list, runs, jobs).into_iter();
    let all: Vec<Vec<Outcome>> = case
        .settings
        .iter()
        .map(|s| outcomes.by_ref().take(count(s)).collect())
        .collect();
    let load_after = super::speed_error::load_average();
    let curves: Vec<&Curve> = all
        .iter()
        .flatten()
        .filter_map(|o| o.curve.as_ref())
        .collect();
    let grid = common_grid(&curves, GRID)?;
    let mut done = Vec::new();
    for (s, outcomes) in case.settings.iter().zip(all) {
        let ok: Vec<Curve> = outcomes.iter().filter_map(|o| o.curve.clone()).collect();
        if let Some((i, j)) = identical(&ok) {
            return Err(format!(
                "setting '{}': members {} and {} gave identical curves: the ensemble variable '{}' does not change the run",
                s.name,
                i + 1,
                j + 1,
                e.var
            ));
        }
        let stats = if ok.len() == outcomes.len() {
            Some(stats(&ok, &grid)?)
        } else {
            None
        };
        done.push(Done { outcomes, stats });
    }
    let mut pooled: Vec<Stats> = done.iter().filter_map(|d| d.stats.clone()).collect();
    pool(&mut pooled);
    let mut it = pooled.into_iter();
    for d in done.iter_mut().filter(|d| d.stats.is_some()) {
        d.stats = it.next();
    }
    let index = |name: &str| case.settings.iter().position(|s| s.name == name).unwrap();
    let reference = done[index(&case.reference)]
        .stats
        .clone()
        .ok_or_else(|| format!("a member of the reference '{}' failed", case.reference))?;
    let mean_of =
        |d: &Done, f: fn(&Outcome) -> f64| mean_se(&d.outcomes.iter().map(f).collect::<Vec<_>>()).0;
    let base = &done[index(&case.baseline)];
    let (base_wall, base_cpu) = (mean_of(base, |o| o.wall_s), mean_of(base, |o| o.cpu_s));
    write_reference_mean(case, &reference, &out.join("reference-mean.csv"))?;
    let mut rows = Vec::new();
    let mut vs = Vec::new();
    for (s, d) in case.settings.iter().zip(&done) {
        let wall = mean_of(d, |o| o.wall_s);
        let cpu = mean_of(d, |o| o.cpu_s);
        let c_max = d.outcomes.iter().map(|o| o.c_max).fold(f64::NAN, f64::max);
        let v = d
            .stats
            .as_ref()
            .map(|st| versus(&reference, st, case.error_from));
        let failed: Vec<String> = d.outcomes.iter().filter_map(|o| o.error.clone()).collect();
        let note = if s.name == case.reference {
            "reference".to_string()
        } else if !failed.is_empty() {
            format!("{} member(s) failed: {}", failed.len(), failed[0])
        } else if c_max >= 1.0 {
            format!("unstable: C reached {c_max:.2} (> 1) during the run; off the front")
        } else {
            String::new()
        };
        rows.push(Row {
            setting: s.name.clone(),
            command: d.outcomes[0].command.clone(),
            wall_s: wall,
            time_ratio: wall / base_wall,
            cpu_s: cpu,
            cpu_ratio: cpu / base_cpu,
            r2_loading: v.as_ref().map_or(f64::NAN, |v| v.r2_loading),
            r2_unloading: f64::NAN,
            max_rel_err: v.as_ref().map_or(f64::NAN, |v| v.max_rel_err),
            peak_rel_err: v.as_ref().map_or(f64::NAN, |v| v.peak_rel_err),
            residual_strain_err: v.as_ref().map_or(f64::NAN, |v| v.residual.0),
            c_max,
            checks: super::speed_error::Checks::worst(d.outcomes.iter().map(|o| o.checks)),
            front: false,
            note,
        });
        vs.push(v);
    }
    mark_front(case, &mut rows);
    write_csv(case, &rows, &out.join("report.csv"))?;
    let report = EnsembleReport {
        case,
        e,
        rows: &rows,
        vs: &vs,
    };
    write_ensemble_csv(&report, &out.join("ensemble.csv"))?;
    super::report::write_page(
        case,
        &rows,
        (load_before, load_after),
        &out.join("report.md"),
    )?;
    append_page(&report, &out.join("report.md"))?;
    super::speed_error::plot(case, &rows, &out.join("work-precision.png"))?;
    plot_means(case, &reference, &done, &out.join("ensemble.png"))?;
    Ok(rows)
}

/// The columns of `ensemble.csv`.
pub const ENSEMBLE_COLUMNS: [&str; 15] = [
    "setting",
    "members",
    "cpu_s_mean",
    "cpu_ratio",
    "peak_mean_Pa",
    "peak_se_Pa",
    "peak_rel_err",
    "peak_z",
    "peak_rel_se",
    "max_rel_err",
    "max_z",
    "max_rel_se",
    "residual_strain_err",
    "residual_z",
    "verdict",
];

/// What `ensemble.csv` and the page's ensemble section are written from: the case, its
/// ensemble, the report's rows and each setting's means against the reference's (None: failed).
struct EnsembleReport<'a> {
    case: &'a Case,
    e: &'a Ensemble,
    rows: &'a [Row],
    vs: &'a [Option<Versus>],
}

fn f(x: f64) -> String {
    if x.is_finite() {
        format!("{x:.6e}")
    } else if x.is_infinite() {
        "inf".into()
    } else {
        "nan".into()
    }
}

fn write_ensemble_csv(o: &EnsembleReport, path: &Path) -> Result<(), String> {
    let EnsembleReport { case, e, rows, vs } = *o;
    let mut w = csv::Writer::from_path(path).map_err(|err| format!("{}: {err}", path.display()))?;
    w.write_record(ENSEMBLE_COLUMNS)
        .map_err(|err| err.to_string())?;
    for ((r, v), s) in rows.iter().zip(vs).zip(&case.settings) {
        let n = f64::NAN;
        let v = v.clone().unwrap_or(Versus {
            peak: (n, n),
            peak_rel_err: n,
            peak_z: n,
            peak_rel_se: n,
            max_rel_err: n,
            max_z: n,
            max_rel_se: n,
            r2_loading: n,
            residual: (n, n),
        });
        w.write_record([
            r.setting.clone(),
            s.members.unwrap_or(e.values.len()).to_string(),
            f(r.cpu_s),
            f(r.cpu_ratio),
            f(v.peak.0),
            f(v.peak.1),
            f(v.peak_rel_err),
            f(v.peak_z),
            f(v.peak_rel_se),
            f(v.max_rel_err),
            f(v.max_z),
            f(v.max_rel_se),
            f(v.residual.0),
            f(v.residual.1),
            if v.peak_z.is_nan() || !r.stable() {
                "no"
            } else {
                verdict(&v)
            }
            .into(),
        ])
        .map_err(|err| err.to_string())?;
    }
    w.flush().map_err(|err| err.to_string())
}

/// Write the reference's ensemble-mean loading curve and its standard error (`x_column`,
/// `y_column`, `y_column` + `_se`): the curve other engines' runs are compared with
/// (results/speed-error/engines.sh).
fn write_reference_mean(case: &Case, r: &Stats, path: &Path) -> Result<(), String> {
    let mut w = csv::Writer::from_path(path).map_err(|err| format!("{}: {err}", path.display()))?;
    let se = format!("{}_se", case.y_column);
    w.write_record([case.x_column.as_str(), case.y_column.as_str(), se.as_str()])
        .map_err(|err| err.to_string())?;
    for k in 0..r.x.len() {
        w.write_record([f(r.x[k]), f(r.mean[k]), f(r.se[k])])
            .map_err(|err| err.to_string())?;
    }
    w.flush().map_err(|err| err.to_string())
}

/// The page's sentence on the reference's convergence for ensembles: the check's mean peak
/// against the reference's, in per cent and in combined standard errors. Converged when the
/// difference is below [`CONVERGED_PEAK`] or within noise ([`Z_GOAL`] combined standard errors)
/// while the noise itself is below the tolerance [`GOAL_PEAK`].
pub fn convergence_sentence(check: &str, v: &Versus) -> String {
    let within_noise = v.peak_z < Z_GOAL && Z_GOAL * v.peak_rel_se <= GOAL_PEAK;
    let verdict = if v.peak_rel_err < CONVERGED_PEAK {
        format!("converged (below {} %)", 100.0 * CONVERGED_PEAK)
    } else if within_noise {
        format!(
            "converged within noise (above {} % but below 2 combined standard errors)",
            100.0 * CONVERGED_PEAK
        )
    } else if v.peak_z < Z_GOAL {
        "**not shown converged** (within 2 combined standard errors, but these exceed the tolerance: more members needed)".into()
    } else {
        "**not converged**".into()
    };
    format!(
        "**The reference's convergence (ensembles)**: the check `{check}` has a mean peak {:.3} % from the reference's (combined standard error {:.3} %, z {:.2}); the largest difference of the mean loading curves at the studied strains is {:.3} % (largest combined se {:.3} %). The reference is {verdict}.",
        100.0 * v.peak_rel_err,
        100.0 * v.peak_rel_se,
        v.peak_z,
        100.0 * v.max_rel_err,
        100.0 * v.max_rel_se,
    )
}

fn append_page(o: &EnsembleReport, path: &Path) -> Result<(), String> {
    let EnsembleReport { case, e, rows, vs } = *o;
    let mut s =
        std::fs::read_to_string(path).map_err(|err| format!("{}: {err}", path.display()))?;
    let _ = writeln!(
        s,
        "\n## Ensembles\n\nEvery setting ran as {} members (fewer where the column `members` says: the first ones) that differ only in the deck variable `{}` ({}). The table above compares the ensemble-mean curves (times: the members' mean). Below, the difference of each setting's mean from the reference's mean, in per cent and in units of the combined standard error z = |Δ|/√(se² + se_ref²). A setting is *as good as the reference* when at the peak z < {Z_GOAL} and the difference ≤ {} %; the verdict is `yes` when moreover {Z_GOAL} combined standard errors are within that tolerance (the ensembles can see a difference of that size), `inconclusive` when they are not.\n",
        e.values.len(),
        e.var,
        e.values.iter().map(|v| format!("`{v}`")).collect::<Vec<_>>().join(", "),
        100.0 * GOAL_PEAK
    );
    if let Some((_, Some(v))) = case
        .settings
        .iter()
        .zip(vs)
        .find(|(st, _)| Some(st.name.as_str()) == case.check.as_deref())
    {
        let _ = writeln!(
            s,
            "{}\n",
            convergence_sentence(case.check.as_deref().unwrap_or(""), v)
        );
    }
    let _ = writeln!(s, "| setting | members | CPU ratio | peak mean (MPa) | peak se (MPa) | peak mean − reference's | combined se | peak z | largest diff of means (ε ≥ {}) | largest z | largest combined se | residual strain diff | residual z | verdict |", case.error_from);
    let _ = writeln!(
        s,
        "|---|---:|---:|---:|---:|---:|---:|---:|---:|---:|---:|---:|---|---|"
    );
    let ref_peak = case
        .settings
        .iter()
        .zip(vs)
        .find(|(st, _)| st.name == case.reference)
        .and_then(|(_, v)| v.as_ref().map(|v| v.peak.0))
        .unwrap_or(f64::NAN);
    let g = |x: f64, d: usize| {
        if x.is_finite() {
            format!("{x:.d$}")
        } else {
            "–".into()
        }
    };
    let p = |x: f64| {
        if x.is_finite() {
            format!("{:.3} %", 100.0 * x)
        } else {
            "–".into()
        }
    };
    for ((r, v), st) in rows.iter().zip(vs).zip(&case.settings) {
        let k = st.members.unwrap_or(e.values.len());
        match v {
            Some(v) => {
                let _ = writeln!(
                    s,
                    "| `{}` | {} | {} | {} | {} | {} | {} | {} | {} | {} | {} | {} | {} | {} |",
                    r.setting,
                    if k == 1 {
                        "1 (se pooled)".to_string()
                    } else {
                        k.to_string()
                    },
                    g(r.cpu_ratio, 3),
                    g(v.peak.0 * 1e-6, 3),
                    g(v.peak.1 * 1e-6, 4),
                    p(v.peak.0 / ref_peak - 1.0),
                    p(v.peak_rel_se),
                    g(v.peak_z, 2),
                    p(v.max_rel_err),
                    g(v.max_z, 2),
                    p(v.max_rel_se),
                    g(v.residual.0, 5),
                    g(v.residual.1, 2),
                    if r.stable() { verdict(v) } else { "no" }
                );
            }
            None => {
                let _ = writeln!(
                    s,
                    "| `{}` | {} | {} | – | – | – | – | – | – | – | – | – | – | {} |",
                    r.setting,
                    k,
                    g(r.cpu_ratio, 3),
                    r.note.replace('|', "/")
                );
            }
        }
    }
    let _ = writeln!(s, "\nThe largest z over the curve is taken over {GRID} correlated points and exceeds 2 more often than a single point would; the verdict uses the peak. ![ensemble means](ensemble.png)\n\nMembers' runs: `runs/SETTING@mK.*`; the columns in `ensemble.csv`.");
    std::fs::write(path, s).map_err(|err| format!("cannot write {}: {err}", path.display()))
}

fn plot_means(case: &Case, reference: &Stats, done: &[Done], path: &Path) -> Result<(), String> {
    let mut series = Vec::new();
    let mut dashed = Vec::new();
    let mut colors = Vec::new();
    let rel = |k: usize| reference.mean[k].abs().max(1e-30);
    for (n, (s, d)) in case.settings.iter().zip(done).enumerate() {
        let Some(st) = &d.stats else { continue };
        let keep: Vec<usize> = (0..st.x.len())
            .filter(|&k| st.x[k] >= case.error_from)
            .collect();
        let band = |sign: f64| -> Vec<(f64, f64)> {
            keep.iter()
                .map(|&k| {
                    let c = (st.se[k].powi(2) + reference.se[k].powi(2)).sqrt();
                    (
                        st.x[k],
                        100.0 * (st.mean[k] - reference.mean[k] + sign * Z_GOAL * c) / rel(k),
                    )
                })
                .collect()
        };
        let c = n % 6;
        series.push(Series {
            label: s.name.clone(),
            points: band(0.0),
        });
        colors.push(c);
        let label = if s.name != case.reference {
            format!("{} ± {Z_GOAL} combined se", s.name)
        } else {
            format!("± {Z_GOAL} se of the reference")
        };
        // the band's two edges, dashed in the setting's colour (one label for both)
        for (label, sign) in [(label, 1.0), (String::new(), -1.0)] {
            dashed.push(series.len());
            series.push(Series {
                label,
                points: band(sign),
            });
            colors.push(c);
        }
    }
    let fig = Figure {
        title: format!(
            "{} {}: ensemble means against the reference's",
            case.material, case.case
        ),
        x_label: case.x_column.clone(),
        y_label: format!(
            "(mean − reference mean) / reference mean of {} (%)",
            case.y_column
        ),
        series,
    };
    let style = Style {
        colors: Some(colors),
        dashed,
        ..Style::default()
    };
    save_styled(&fig, path, &style)
}

#[cfg(test)]
mod tests {
    use super::*;

    fn line(slope: f64, end: f64) -> Curve {
        // Loading y = slope·x to x = 1, unloading to y = 0 at x = end.
        let mut x: Vec<f64> = (0..=10).map(|k| 0.1 * k as f64).collect();
        let mut y: Vec<f64> = x.iter().map(|&v| slope * v).collect();
        x.push(end);
        y.push(0.0);
        Curve { x, y }
    }

    #[test]
    fn mean_and_standard_error_by_hand() {
        // 1, 2, 3: mean 2, sample sd 1, se 1/√3.
        let (m, s) = mean_se(&[1.0, 2.0, 3.0]);
        assert_eq!(m, 2.0);
        assert!((s - 1.0 / 3f64.sqrt()).abs() < 1e-15);
        assert!(mean_se(&[4.0]).1.is_nan());
    }

    #[test]
    fn ensemble_against_reference_by_hand() {
        // Reference members: slopes 1, 2, 3 (mean 2x, se x/√3, peak mean 2, se 1/√3);
        // setting: slopes 2.1, 2.2, 2.3 (mean 2.2x, se 0.1x/√3, peak 2.2).
        // Residual strains 0.7, 0.8, 0.9 and 0.6, 0.7, 0.8: Δ 0.1, se 0.1/√3 each.
        let a: Vec<Curve> = [(1.0, 0.7), (2.0, 0.8), (3.0, 0.9)]
            .iter()
            .map(|&(s, e)| line(s, e))
            .collect();
        let b: Vec<Curve> = [(2.1, 0.6), (2.2, 0.7), (2.3, 0.8)]
            .iter()
            .map(|&(s, e)| line(s, e))
            .collect();
        let all: Vec<&Curve> = a.iter().chain(&b).collect();
        let x = common_grid(&all, 11).unwrap();
        assert_eq!((x[0], x[10]), (0.0, 1.0));
        let sa = stats(&a, &x).unwrap();
        let sb = stats(&b, &x).unwrap();
        assert!((sa.mean[5] - 1.0).abs() < 1e-12);
        assert!((sa.se[5] - 0.5 / 3f64.sqrt()).abs() < 1e-12);
        let v = versus(&sa, &sb, 0.1);
        // Δ = 0.2x, combined se = x·√(1 + 0.01)/√3: z = 0.2·√3/√1.01 everywhere, 10 %.
        let z = 0.2 * 3f64.sqrt() / 1.01f64.sqrt();
        assert!((v.peak_rel_err - 0.1).abs() < 1e-12, "{v:?}");
        assert!((v.peak_z - z).abs() < 1e-12, "{v:?}");
        assert!((v.max_z - z).abs() < 1e-9, "{v:?}");
        assert!((v.max_rel_err - 0.1).abs() < 1e-9, "{v:?}");
        assert!((v.residual.0 - 0.1).abs() < 1e-12);
        assert!((v.residual.1 - 1.5f64.sqrt()).abs() < 1e-12, "{v:?}");
        // z < 2 but 10 % > 1 %: not as good; against itself: as good.
        assert!(!as_good(&v));
        assert_eq!(verdict(&v), "no");
        // Peak combined se: √(1/3 + 0.01/3)/2 = 29 % of the peak.
        assert!((v.peak_rel_se - (1.01f64 / 3.0).sqrt() / 2.0).abs() < 1e-12);
        let same = versus(&sa, &sa, 0.1);
        // Against itself as good, but a 29 % standard error cannot tell 1 %.
        assert_eq!(verdict(&same), "inconclusive");
        assert_eq!(
            (same.peak_z, same.max_rel_err, same.r2_loading),
            (0.0, 0.0, 1.0)
        );
        assert!(as_good(&same));
    }

    #[test]
    fn a_single_member_gets_the_pooled_spread() {
        let x = [0.2, 0.4];
        let two = stats(&[line(1.0, 0.5), line(1.2, 0.5)], &x).unwrap();
        let four = stats(
            &[
                line(1.0, 0.5),
                line(1.1, 0.5),
                line(0.9, 0.5),
                line(1.0, 0.5),
            ],
            &x,
        )
        .unwrap();
        let one = stats(&[line(1.05, 0.5)], &x).unwrap();
        assert!(one.peak_se.is_nan() && one.se[0].is_nan());
        let mut all = vec![two.clone(), one, four.clone()];
        pool(&mut all);
        // Peaks = slopes: sample variances 0.02 (two members) and 0.02/3 (four); pooled over
        // 1 + 3 degrees of freedom: (0.02 + 3·0.02/3)/4 = 0.01.
        let pooled = 0.1;
        assert!(
            (all[1].peak_se - pooled).abs() < 1e-12,
            "{} {pooled}",
            all[1].peak_se
        );
        assert!(all[1].pooled && !all[0].pooled);
        assert_eq!(
            (all[0].peak_se, all[2].peak_se),
            (two.peak_se, four.peak_se)
        );
        assert!(all[1].se.iter().all(|v| v.is_finite()));
    }

    #[test]
    fn identical_members_are_found() {
        let a = [line(1.0, 0.9), line(2.0, 0.9), line(1.0, 0.9)];
        assert_eq!(identical(&a), Some((0, 2)));
        assert_eq!(identical(&a[..2]), None);
    }

    #[test]
    fn the_convergence_sentence_weighs_the_noise() {
        let v = |err: f64, se: f64| Versus {
            peak: (1.0 + err, se),
            peak_rel_err: err,
            peak_z: err / se,
            peak_rel_se: se,
            max_rel_err: 2.0 * err,
            max_z: 1.0,
            max_rel_se: se,
            r2_loading: 1.0,
            residual: (0.0, 0.0),
        };
        assert!(convergence_sentence("c", &v(0.002, 0.001)).contains("converged (below 0.3 %)"));
        // 0.5 % off, se 0.3 %: z 1.7, and 2 se = 0.6 % ≤ 1 %: within noise.
        assert!(convergence_sentence("c", &v(0.005, 0.003)).contains("converged within noise"));
        // 0.5 % off, se 0.1 %: z 5.
        assert!(convergence_sentence("c", &v(0.005, 0.001)).contains("**not converged**"));
        // 0.5 % off, se 0.6 %: too noisy to tell.
        assert!(convergence_sentence("c", &v(0.005, 0.006)).contains("**not shown converged**"));
    }
}
