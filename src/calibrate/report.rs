//! The outputs of a calibration: the sensitivity table, `result.toml`, the overlay plot, the
//! console summary, and the LIGGGHTS + plugin rerun of the best point (`--confirm liggghts`).

use std::path::{Path, PathBuf};
use std::process::{Command, Stdio};
use std::time::Instant;

use crate::analysis::curve::Table;
use crate::analysis::screen::Screen;
use crate::plot::{save_styled, Figure, Series, Style};
use crate::run::output::num;

use super::case::{Case, TargetKind};
use super::objective::{mapped_branch, score, target_points, Score};
use super::runner::{shell_word, Record, Runner};
use super::{method_name, Fit};

/// Below this relative change over its range a parameter is reported as barely identifiable.
pub const WEAK: f64 = 0.01;

/// One parameter's effect on one target over the parameter's range.
#[derive(Clone, Debug)]
pub struct SensitivityRow {
    /// The fitted parameter (its deck variable).
    pub parameter: String,
    /// The target's name.
    pub target: String,
    /// Evaluation indices (NNN) at the lower and the upper bound.
    pub evaluations: (usize, usize),
    /// Simulated value at the lower bound, the best point and the upper bound: the value itself
    /// for a point, the root mean square over the target's x for a curve.
    pub simulated: (f64, f64, f64),
    /// |Δ| between the bounds over the best: |y_up − y_low| / |y_best| for a point,
    /// RMS(y_up − y_low) / RMS(y_best) for a curve. NaN when a bound's run failed.
    pub relative_change: f64,
    /// The objective at the lower and the upper bound.
    pub objective: (f64, f64),
    /// Why the first of the three runs (lower bound, best, upper bound) without a value for the
    /// target failed; `None` when all three gave one.
    pub error: Option<String>,
}

fn rms(v: &[f64]) -> f64 {
    (v.iter().map(|x| x * x).sum::<f64>() / v.len().max(1) as f64).sqrt()
}

/// Run each parameter at its two bounds (the others at the best), all in one parallel batch, and
/// tabulate the change of each target's simulated values.
pub fn sensitivity(case: &Case, runner: &mut Runner, fit: &Fit) -> Vec<SensitivityRow> {
    let mut points = Vec::new();
    for (i, p) in case.parameters.iter().enumerate() {
        for bound in [p.lower, p.upper] {
            let mut v = fit.values.clone();
            v[i] = bound;
            points.push(v);
        }
    }
    let slots = runner.evaluate(&points);
    let best = runner.records[fit.best].clone();
    let mut rows = Vec::new();
    for (i, p) in case.parameters.iter().enumerate() {
        let (lo, hi) = (
            &runner.records[slots[2 * i]],
            &runner.records[slots[2 * i + 1]],
        );
        for (k, t) in case.targets.iter().enumerate() {
            let sims = [&lo.score, &best.score, &hi.score].map(|s| s.targets[k].clone());
            let error = [lo, &best, hi]
                .iter()
                .find_map(|r| r.score.targets[k].is_none().then(|| r.score.error.clone()))
                .flatten();
            let (simulated, relative_change) = match sims {
                [Some(a), Some(b), Some(c)] => {
                    let diff: Vec<f64> = c
                        .simulated
                        .iter()
                        .zip(&a.simulated)
                        .map(|(u, l)| u - l)
                        .collect();
                    (
                        (rms(&a.simulated), rms(&b.simulated), rms(&c.simulated)),
                        rms(&diff) / rms(&b.simulated),
                    )
                }
                _ => ((f64::NAN, f64::NAN, f64::NAN), f64::NAN),
            };
            rows.push(SensitivityRow {
                parameter: p.name.clone(),
                target: t.name.clone(),
                evaluations: (lo.index, hi.index),
                simulated,
                relative_change,
                objective: (lo.score.objective, hi.score.objective),
                error,
            });
        }
    }
    rows
}

/// Write `sensitivity.csv`.
pub fn write_sensitivity(_case: &Case, rows: &[SensitivityRow], path: &Path) -> Result<(), String> {
    let mut text = String::from(
        "parameter,target,eval_lower,eval_upper,sim_lower,sim_best,sim_upper,relative_change,objective_lower,objective_upper,weak\n",
    );
    for r in rows {
        text.push_str(&format!(
            "{},{},{},{},{},{},{},{},{},{},{}\n",
            r.parameter,
            r.target,
            r.evaluations.0,
            r.evaluations.1,
            num(r.simulated.0),
            num(r.simulated.1),
            num(r.simulated.2),
            num(r.relative_change),
            num(r.objective.0),
            num(r.objective.1),
            if r.relative_change < WEAK {
                "yes"
            } else {
                "no"
            }
        ));
    }
    crate::run::output::write_atomically(path, &text)
        .map_err(|e| format!("cannot write {}: {e}", path.display()))
}

/// The LIGGGHTS + plugin rerun of the best point.
#[derive(Clone, Debug)]
pub struct Confirmation {
    /// The LIGGGHTS command line that was run (shell-quoted).
    pub command: String,
    /// The deck's `fix print` file the rerun wrote (`PREFIX.print.txt`).
    pub print_file: PathBuf,
    /// Wall-clock time of the LIGGGHTS run, s.
    pub wall_s: f64,
    /// The rerun scored against the case's targets.
    pub score: Score,
    /// Curves compared on part of their range only.
    pub notes: Vec<String>,
}

/// The LIGGGHTS launcher: $MCDEM_LIGGGHTS or liggghts-plugin/build/liggghts-mcdem.
fn liggghts_launcher() -> Result<PathBuf, String> {
    if let Some(p) = std::env::var_os("MCDEM_LIGGGHTS") {
        let p = PathBuf::from(p);
        if p.exists() {
            return Ok(p);
        }
        return Err(format!("MCDEM_LIGGGHTS = {} does not exist", p.display()));
    }
    let p = PathBuf::from("liggghts-plugin/build/liggghts-mcdem");
    if p.exists() {
        Ok(p)
    } else {
        Err("LIGGGHTS with the plugin not found: build it (make -C liggghts-plugin, from the repository root) or set MCDEM_LIGGGHTS".into())
    }
}

/// Rerun the best point with LIGGGHTS and the plugin (`-in DECK -log PREFIX.log -var …
/// -var OUT PREFIX`) and
/// score its `PREFIX.print.txt` against the targets. Targets whose mapping or y needs a column
/// the print file lacks are reported as such; none comparable is an error.
pub fn confirm_liggghts(case: &Case, out: &Path, fit: &Fit) -> Result<Confirmation, String> {
    if case.out_var.is_empty() {
        return Err(
            "--confirm liggghts needs out_var (the deck variable of the output prefix)".into(),
        );
    }
    let launcher = liggghts_launcher()?;
    let dir = out.join("liggghts");
    std::fs::create_dir_all(&dir).map_err(|e| format!("cannot create {}: {e}", dir.display()))?;
    let prefix = dir.join("best");
    let mut words: Vec<String> = vec![
        "-in".into(),
        case.deck.display().to_string(),
        "-log".into(),
        prefix.with_extension("log").display().to_string(),
    ];
    // No `-screen none`: LIGGGHTS 3.8 writes to the screen unchecked in places (a deck's `if`,
    // the STL reader of fix mesh/surface) and crashes (SIGSEGV) with a null screen; the screen
    // output goes to best.screen.txt instead.
    for (n, v) in &case.vars {
        words.extend(["-var".into(), n.clone(), v.clone()]);
    }
    for (p, v) in case.parameters.iter().zip(&fit.values) {
        words.extend(["-var".into(), p.name.clone(), num(*v)]);
    }
    words.extend([
        "-var".into(),
        case.out_var.clone(),
        prefix.display().to_string(),
    ]);
    let command = std::iter::once(super::runner::shown_path(&launcher))
        .chain(words.iter().cloned())
        .map(|w| shell_word(&w))
        .collect::<Vec<_>>()
        .join(" ");
    println!("confirm: {command}");
    let print_file = PathBuf::from(format!("{}.print.txt", prefix.display()));
    let _ = std::fs::remove_file(&print_file);
    let start = Instant::now();
    let output = Command::new(&launcher)
        .args(&words)
        .stdin(Stdio::null())
        .output()
        .map_err(|e| format!("cannot start {}: {e}", launcher.display()))?;
    let wall_s = start.elapsed().as_secs_f64();
    let screen = Screen::of(&output, &dir.join("best.screen.txt"));
    if screen.failed {
        let first = screen
            .first_error(|l| l.contains("ERROR"))
            .unwrap_or("(see the log)");
        return Err(format!(
            "LIGGGHTS failed ({}): {first}; log {}",
            output.status,
            prefix.with_extension("log").display()
        ));
    }
    let table = Table::load(&print_file).map_err(|e| {
        format!(
            "{e} (the deck's fix print must write ${{{}}}.print.txt)",
            case.out_var
        )
    })?;
    // Compare curves on the x range the LIGGGHTS branch covers (it may end short of the target,
    // e.g. a deck whose print interval does not divide the loading steps), and say so.
    let origin = print_file.display().to_string();
    let mut notes = Vec::new();
    let targets: Vec<super::case::Target> = case
        .targets
        .iter()
        .map(|t| {
            let mut t = t.clone();
            if let TargetKind::Curve { curve, .. } = &mut t.kind {
                if let Ok(b) = mapped_branch(&table, &origin, t.mapping, t.y.column(), t.fill_density, t.branch) {
                    let (a, z) = (b.x[0], b.x[b.x.len() - 1]);
                    let (lo, hi) = (a.min(z), a.max(z));
                    let keep: Vec<usize> =
                        (0..curve.x.len()).filter(|&i| curve.x[i] >= lo && curve.x[i] <= hi).collect();
                    if keep.len() >= 3 && keep.len() < curve.x.len() {
                        notes.push(format!(
                            "{}: compared on {} of its {} points ({} {:.6}..{:.6}, the LIGGGHTS branch)",
                            t.name,
                            keep.len(),
                            curve.x.len(),
                            t.mapping.name(),
                            curve.x[keep[0]],
                            curve.x[keep[keep.len() - 1]]
                        ));
                        *curve = crate::analysis::curve::Curve {
                            x: keep.iter().map(|&i| curve.x[i]).collect(),
                            y: keep.iter().map(|&i| curve.y[i]).collect(),
                        };
                    }
                }
            }
            t
        })
        .collect();
    let score = score(&targets, &table, &origin);
    if score.targets.iter().all(|t| t.is_none()) {
        return Err(format!(
            "no target can be compared with LIGGGHTS: {}",
            score.error.clone().unwrap_or_default()
        ));
    }
    Ok(Confirmation {
        command,
        print_file,
        wall_s,
        score,
        notes,
    })
}

/// The overlay plot: each target (curves as lines, points as markers) and the best run's
/// loading branch under the target's mapping, stresses in MPa.
pub fn overlay(case: &Case, best: &Record, path: &Path) -> Result<(), String> {
    let table = Table::load(&best.csv)?;
    let origin = best.csv.display().to_string();
    let mut series = Vec::new();
    let mut style = Style::default();
    let mut colors = Vec::new();
    for (k, t) in case.targets.iter().enumerate() {
        let (xs, ys) = target_points(t);
        if matches!(t.kind, TargetKind::Point { .. }) {
            style.markers.push(series.len());
        }
        colors.push(2 * k);
        series.push(Series {
            label: format!("target {} ({})", t.name, t.y.name()),
            points: xs.iter().zip(&ys).map(|(&x, &y)| (x, y * 1e-6)).collect(),
        });
        if let Ok(branch) = mapped_branch(
            &table,
            &origin,
            t.mapping,
            t.y.column(),
            t.fill_density,
            t.branch,
        ) {
            style.dashed.push(series.len());
            colors.push(2 * k + 1);
            series.push(Series {
                label: format!("best run {:03} vs {}", best.index, t.mapping.name()),
                points: branch
                    .x
                    .iter()
                    .zip(&branch.y)
                    .map(|(&x, &y)| (x, y * 1e-6))
                    .collect(),
            });
        }
    }
    style.colors = Some(colors);
    let same_mapping = case
        .targets
        .iter()
        .all(|t| t.mapping == case.targets[0].mapping);
    let fit = case
        .parameters
        .iter()
        .zip(&best.values)
        .map(|(p, v)| format!("{} = {}", p.name, num(*v)))
        .collect::<Vec<_>>()
        .join(", ");
    let fig = Figure {
        title: format!("calibration: {fit}"),
        x_label: if same_mapping {
            case.targets[0].mapping.label().into()
        } else {
            "mapped x (see each target's mapping)".into()
        },
        y_label: "stress (MPa)".into(),
        series,
    };
    save_styled(&fig, path, &style)
}

fn metrics_table(case: &Case, score: &Score) -> toml::Table {
    let mut m = toml::Table::new();
    for (t, r) in case.targets.iter().zip(&score.targets) {
        let mut e = toml::Table::new();
        match r {
            Some(r) => {
                if let Some(r2) = r.r_squared {
                    e.insert("r_squared".into(), r2.into());
                }
                if let Some(rel) = r.relative_error {
                    e.insert("relative_error".into(), rel.into());
                    e.insert("simulated".into(), r.simulated[0].into());
                }
            }
            None => {
                e.insert(
                    "error".into(),
                    score.error.clone().unwrap_or_default().into(),
                );
            }
        }
        m.insert(t.name.clone(), e.into());
    }
    m
}

/// TOML keeps no NaN/inf in JSON-like consumers: write them as strings.
fn float(x: f64) -> toml::Value {
    if x.is_finite() {
        x.into()
    } else {
        num(x).into()
    }
}

/// The line of deck variables that reproduces the best point.
pub fn deck_line(case: &Case, values: &[f64]) -> String {
    case.parameters
        .iter()
        .zip(values)
        .map(|(p, v)| format!("-var {} {}", p.name, num(*v)))
        .collect::<Vec<_>>()
        .join(" ")
}

/// What a calibration found, for `result.toml` and the console summary.
#[derive(Clone, Copy)]
pub struct Calibration<'a> {
    /// The case.
    pub case: &'a Case,
    /// The fit.
    pub fit: &'a Fit,
    /// The runner with every evaluation's record.
    pub runner: &'a Runner<'a>,
    /// The sensitivity rows, if computed.
    pub sensitivity: Option<&'a [SensitivityRow]>,
    /// The LIGGGHTS confirmation, if run.
    pub confirm: Option<&'a Confirmation>,
    /// Wall time of the whole calibration, s.
    pub total_wall_s: f64,
}

/// Write `result.toml`.
pub fn write_result(found: &Calibration, path: &Path) -> Result<(), String> {
    let (case, fit, runner) = (found.case, found.fit, found.runner);
    let best = &runner.records[fit.best];
    let mut t = toml::Table::new();
    t.insert("case".into(), case.file.display().to_string().into());
    t.insert("deck".into(), case.deck.display().to_string().into());
    t.insert("method".into(), method_name(fit.method).into());
    t.insert("stop".into(), fit.stop.to_string().into());
    t.insert("deck_line".into(), deck_line(case, &fit.values).into());
    t.insert("objective".into(), float(best.score.objective));
    t.insert("best_evaluation".into(), (best.index as i64).into());
    t.insert(
        "search_evaluations".into(),
        (fit.search_evaluations as i64).into(),
    );
    t.insert("evaluations".into(), (runner.records.len() as i64).into());
    t.insert("runs".into(), (runner.runs as i64).into());
    t.insert(
        "cached".into(),
        (runner.records.iter().filter(|r| r.cached).count() as i64).into(),
    );
    t.insert("search_wall_s".into(), float(fit.search_wall_s));
    t.insert("wall_s".into(), float(found.total_wall_s));
    t.insert(
        "behind_plates_max".into(),
        float(best.score.behind_plates_max),
    );
    t.insert("gain_max".into(), float(best.score.gain_max));
    t.insert("command".into(), best.command.clone().into());
    let mut p = toml::Table::new();
    for (par, v) in case.parameters.iter().zip(&fit.values) {
        p.insert(par.name.clone(), (*v).into());
    }
    t.insert("parameters".into(), p.into());
    let mut fixed = toml::Table::new();
    for (n, v) in &case.vars {
        fixed.insert(n.clone(), v.clone().into());
    }
    t.insert("vars".into(), fixed.into());
    t.insert("metrics".into(), metrics_table(case, &best.score).into());
    if let Some(rows) = found.sensitivity {
        let mut s = toml::Table::new();
        for r in rows {
            let mut e = toml::Table::new();
            e.insert("relative_change".into(), float(r.relative_change));
            e.insert("weak".into(), (r.relative_change < WEAK).into());
            e.insert("objective_lower".into(), float(r.objective.0));
            e.insert("objective_upper".into(), float(r.objective.1));
            let entry = s
                .entry(r.parameter.clone())
                .or_insert_with(|| toml::Table::new().into());
            if let toml::Value::Table(tab) = entry {
                tab.insert(r.target.clone(), e.into());
            }
        }
        t.insert("sensitivity".into(), s.into());
    }
    if let Some(c) = found.confirm {
        let mut e = toml::Table::new();
        e.insert("command".into(), c.command.clone().into());
        e.insert("wall_s".into(), float(c.wall_s));
        e.insert("objective".into(), float(c.score.objective));
        e.insert("metrics".into(), metrics_table(case, &c.score).into());
        if !c.notes.is_empty() {
            e.insert(
                "notes".into(),
                toml::Value::Array(c.notes.iter().map(|n| n.clone().into()).collect()),
            );
        }
        t.insert("confirm_liggghts".into(), e.into());
    }
    let text = format!(
        "# mcdem calibrate {}: the fitted parameters; run them with the deck line below.\n{}",
        case.file.display(),
        toml::to_string(&t).map_err(|e| format!("cannot format result.toml: {e}"))?
    );
    crate::run::output::write_atomically(path, &text)
        .map_err(|e| format!("cannot write {}: {e}", path.display()))
}

fn describe(case: &Case, score: &Score) -> String {
    let mut parts = Vec::new();
    for (t, r) in case.targets.iter().zip(&score.targets) {
        match r {
            Some(r) => {
                if let Some(r2) = r.r_squared {
                    parts.push(format!("R²({}) = {r2:.6}", t.name));
                }
                if let Some(e) = r.relative_error {
                    parts.push(format!(
                        "{}: {:.4} MPa, error {:+.3} %",
                        t.name,
                        r.simulated[0] * 1e-6,
                        100.0 * e
                    ));
                }
            }
            None => parts.push(format!("{}: not compared", t.name)),
        }
    }
    parts.join(", ")
}

/// The console summary.
pub fn print_summary(found: &Calibration) {
    let (case, fit, runner) = (found.case, found.fit, found.runner);
    let best = &runner.records[fit.best];
    println!(
        "result: {} (evaluation {:03}), J = {:.4e}; {}",
        deck_line(case, &fit.values),
        best.index,
        best.score.objective,
        describe(case, &best.score)
    );
    println!(
        "  {}: {} after {} evaluations in {:.1} s; {} evaluations in all ({} run, {} cached), {:.1} s; behind_plates max {}, gain_max {}",
        method_name(fit.method),
        fit.stop,
        fit.search_evaluations,
        fit.search_wall_s,
        runner.records.len(),
        runner.runs,
        runner.records.iter().filter(|r| r.cached).count(),
        found.total_wall_s,
        num(best.score.behind_plates_max),
        num(best.score.gain_max)
    );
    if let Some(rows) = found.sensitivity {
        println!("  sensitivity (change of the simulated target over the parameter's range):");
        for r in rows {
            let warn = if r.relative_change < WEAK {
                "  WARNING: < 1 %, the targets hardly constrain this parameter"
            } else if r.relative_change.is_nan() {
                "  (a bound's run failed)"
            } else {
                ""
            };
            println!(
                "    {:<12} {:<16} {:>8.3} %  (J {:.3e} at the lower, {:.3e} at the upper bound){warn}",
                r.parameter,
                r.target,
                100.0 * r.relative_change,
                r.objective.0,
                r.objective.1
            );
            if let (Some(e), true) = (&r.error, r.relative_change.is_nan()) {
                println!("      {e}");
            }
        }
    }
    if let Some(c) = found.confirm {
        println!(
            "  LIGGGHTS + plugin at the best point: J = {:.4e}; {} ({:.1} s)",
            c.score.objective,
            describe(case, &c.score),
            c.wall_s
        );
        if let Some(e) = &c.score.error {
            println!("    {e}");
        }
        for n in &c.notes {
            println!("    {n}");
        }
    }
}
