//! `mcdem calibrate CASE.toml`: fit deck variables (β, a Young's-modulus scale, friction, …) so
//! that compaction runs match target points or curves (docs/calibrating.md).
//!
//! * [`case`]: the case file;
//! * [`objective`]: a run's loading branch, the x-mappings, R² and relative errors, J;
//! * [`search`]: Brent root finding, Brent minimisation, bounded Nelder–Mead;
//! * [`runner`]: evaluations as `mcdem run` subprocesses, in parallel, cached;
//! * [`report`]: sensitivity, `result.toml`, the overlay plot, the LIGGGHTS confirmation.

pub mod case;
pub mod objective;
pub mod report;
pub mod runner;
pub mod search;

use std::path::PathBuf;

use case::{Case, Method};
use objective::satisfied;
use runner::{round7, Runner};
use search::{brent_min, brent_root, gauss_newton, nelder_mead, Outcome, Residuals, Stop, Value};

/// Options of one calibration.
#[derive(Clone, Debug)]
pub struct Options {
    /// Output folder.
    pub out: PathBuf,
    /// Parallel evaluations (overrides the case's `search.jobs`).
    pub jobs: Option<usize>,
    /// Rerun the best point in LIGGGHTS with the plugin.
    pub confirm_liggghts: bool,
    /// The `mcdem` executable the evaluations run (default: this one).
    pub exe: Option<PathBuf>,
}

/// What a calibration found.
#[derive(Clone, Debug)]
pub struct Fit {
    /// The method the search used (`auto` resolved).
    pub method: Method,
    /// Why the search stopped.
    pub stop: Stop,
    /// Fitted values, in case order.
    pub values: Vec<f64>,
    /// Index (into the runner's records) of the best evaluation.
    pub best: usize,
    /// Unique points the search evaluated (sensitivity runs not included).
    pub search_evaluations: usize,
    /// Wall-clock time of the search (sensitivity runs not included), s.
    pub search_wall_s: f64,
}

/// The method's name in outputs.
pub fn method_name(m: Method) -> &'static str {
    match m {
        Method::Auto => "auto",
        Method::Root => "brent-root",
        Method::Brent => "brent-min",
        Method::NelderMead => "nelder-mead",
        Method::GaussNewton => "gauss-newton",
    }
}

/// Run the search of `case` with `runner`.
pub fn fit(case: &Case, runner: &mut Runner) -> Result<Fit, String> {
    let method = case.method();
    let params = &case.parameters;
    let s = &case.search;
    let n = params.len();
    if s.max_evaluations < n + 1 {
        return Err(format!(
            "{}: search.max_evaluations {} is below the {} points of the first simplex",
            case.file.display(),
            s.max_evaluations,
            n + 1
        ));
    }
    let values_of = |t: &[f64]| -> Vec<f64> {
        params
            .iter()
            .zip(t)
            .map(|(p, &t)| round7(p.value(t)))
            .collect()
    };
    let root = method == Method::Root;
    let runner_jobs = runner.jobs();
    let mut setup_error: Option<String> = None;
    let outcome: Outcome = {
        let mut first_batch = true;
        // Scores of the points (unit coordinates); once the first batch has failed entirely,
        // nothing more is run.
        let mut scores = |pts: &[Vec<f64>]| -> Vec<Option<objective::Score>> {
            if setup_error.is_some() {
                return vec![None; pts.len()];
            }
            let values: Vec<Vec<f64>> = pts.iter().map(|t| values_of(t)).collect();
            let slots = runner.evaluate(&values);
            if std::mem::take(&mut first_batch)
                && slots
                    .iter()
                    .all(|&r| !runner.records[r].score.objective.is_finite())
            {
                setup_error = runner.records[slots[0]].score.error.clone();
            }
            slots
                .iter()
                .map(|&r| Some(runner.records[r].score.clone()))
                .collect()
        };
        let done = |score: &objective::Score| satisfied(score, s.r2_target, s.point_tolerance);
        let mut batch = |pts: &[Vec<f64>]| -> Vec<Value> {
            scores(pts)
                .iter()
                .map(|score| match score {
                    // Stopped: end the search at once.
                    None => Value {
                        f: f64::NAN,
                        done: true,
                    },
                    Some(score) => Value {
                        f: if root {
                            score.residual()
                        } else {
                            score.objective
                        },
                        done: done(score),
                    },
                })
                .collect()
        };
        let start: Vec<Option<f64>> = params.iter().map(|p| p.start.map(|x| p.unit(x))).collect();
        let x0: Vec<f64> = start.iter().map(|t| t.unwrap_or(0.5)).collect();
        let tol_n = |i: usize, t: f64| params[i].unit_tolerance(t, s.tolerance);
        let tol_1 = |t: f64| params[0].unit_tolerance(t, s.tolerance);
        match method {
            Method::Root => brent_root(&mut batch, start[0], &tol_1, s.max_evaluations),
            Method::Brent => brent_min(&mut batch, start[0], &tol_1, s.max_evaluations),
            Method::GaussNewton => {
                let mut residual_batch = |pts: &[Vec<f64>]| -> Vec<Residuals> {
                    scores(pts)
                        .iter()
                        .map(|score| match score {
                            None => Residuals {
                                r: Vec::new(),
                                done: true,
                            },
                            Some(score) => Residuals {
                                r: score.residuals(&case.targets),
                                done: done(score),
                            },
                        })
                        .collect()
                };
                gauss_newton(
                    &mut residual_batch,
                    &x0,
                    &tol_n,
                    s.max_evaluations,
                    runner_jobs,
                )
            }
            _ => nelder_mead(&mut batch, &x0, &tol_n, s.max_evaluations),
        }
    };
    if let Some(e) = setup_error {
        return Err(format!(
            "every first evaluation failed, the search is stopped: {e}"
        ));
    }
    let values = values_of(&outcome.best);
    let best = runner
        .records
        .iter()
        .position(|r| r.values == values)
        .ok_or("the search evaluated no point")?;
    Ok(Fit {
        method,
        stop: outcome.stop,
        values,
        best,
        search_evaluations: runner.records.len(),
        search_wall_s: runner.started.elapsed().as_secs_f64(),
    })
}

/// `mcdem calibrate`: fit, sensitivity, outputs, optional LIGGGHTS confirmation.
pub fn calibrate(case: &Case, opts: &Options) -> Result<(), String> {
    crate::study::case::check_deck(&case.file, &case.deck)?;
    let exe = match &opts.exe {
        Some(e) => e.clone(),
        None => {
            std::env::current_exe().map_err(|e| format!("cannot find the mcdem executable: {e}"))?
        }
    };
    let jobs = opts.jobs.unwrap_or(case.search.jobs).max(1);
    crate::output::create_folder(&opts.out)
        .map_err(|e| format!("cannot create {}: {e}", opts.out.display()))?;
    let mut runner = Runner::new(case, exe, &opts.out, jobs)?;
    let method = case.method();
    println!(
        "calibrate {}: deck {}, {} parameter{} ({}), {} target{}, {} ({} job{}, {} thread{} each), output {}",
        case.file.display(),
        case.deck.display(),
        case.parameters.len(),
        if case.parameters.len() == 1 { "" } else { "s" },
        case.parameters
            .iter()
            .map(|p| format!("{} in [{}, {}]", p.name, p.lower, p.upper))
            .collect::<Vec<_>>()
            .join(", "),
        case.targets.len(),
        if case.targets.len() == 1 { "" } else { "s" },
        method_name(method),
        jobs,
        if jobs == 1 { "" } else { "s" },
        case.threads,
        if case.threads == 1 { "" } else { "s" },
        opts.out.display()
    );
    let fit = fit(case, &mut runner)?;
    let best = runner.records[fit.best].clone();
    let sensitivity = if case.search.sensitivity {
        println!("sensitivity: each parameter at its bounds, the others at the best");
        Some(report::sensitivity(case, &mut runner, &fit))
    } else {
        None
    };
    let confirm = if opts.confirm_liggghts {
        Some(report::confirm_liggghts(case, &opts.out, &fit)?)
    } else {
        None
    };
    let total_wall = runner.started.elapsed().as_secs_f64();
    report::overlay(case, &best, &opts.out.join("overlay.png"))?;
    if let Some(s) = &sensitivity {
        report::write_sensitivity(case, s, &opts.out.join("sensitivity.csv"))?;
    }
    let found = report::Calibration {
        case,
        fit: &fit,
        runner: &runner,
        sensitivity: sensitivity.as_deref(),
        confirm: confirm.as_ref(),
        total_wall_s: total_wall,
    };
    report::write_result(&found, &opts.out.join("result.toml"))?;
    report::print_summary(&found);
    let failed_target = matches!(fit.stop, Stop::NoRoot(_)) || !best.score.objective.is_finite();
    if failed_target {
        return Err(format!(
            "no fit: {}{}",
            fit.stop,
            best.score
                .error
                .as_ref()
                .map(|e| format!(" ({e})"))
                .unwrap_or_default()
        ));
    }
    Ok(())
}
