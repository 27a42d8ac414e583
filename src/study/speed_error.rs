//! `mcdem study speed-error`: every setting of a case run and timed, its stress–strain curve
//! compared with the reference setting's, the work–precision table, page and plot
//! (docs/speed-error.md).

use std::path::{Path, PathBuf};
use std::sync::atomic::{AtomicUsize, Ordering};
use std::sync::Mutex;
use std::time::Instant;

use crate::analysis::compare::{compare_branch, compare_curves};
use crate::analysis::curve::{Curve, Table};
use crate::calibrate::runner::{last_line, logged_command, shell_word, shown_path};
use crate::plot::{save_styled, Figure, Series, Style};

use super::case::{Case, Setting};

/// Points of the common grid of the curve comparisons.
pub const GRID: usize = 400;

/// What one setting's run gave.
#[derive(Clone, Debug)]
pub struct Outcome {
    /// The setting's name.
    pub name: String,
    /// The command line of the run (shell-quoted).
    pub command: String,
    /// Best wall time of the repeats, s (NaN when the run failed).
    pub wall_s: f64,
    /// CPU time (user + system) of the run with the best wall time, s.
    pub cpu_s: f64,
    /// The run's (strain, stress) curve from the compaction CSV; `None` when the run or its table
    /// failed.
    pub curve: Option<Curve>,
    /// The largest contact-stiffness ratio C = Δt/(2/ω_max) of the run (the compaction CSV's
    /// `dt_over_2_omega`), NaN without that column.
    pub c_max: f64,
    /// The quasi-static checks of the run ([`Checks`]).
    pub checks: Checks,
    /// Why the run or its table failed.
    pub error: Option<String>,
    /// The timings were taken from an earlier study of the same command (its `.done` file), not run
    /// again.
    pub reused: bool,
}

/// What a run's compaction CSV says about the run beyond its curve: whether every particle stayed
/// between the plates, and how quasi-static the loading was. NaN where the table lacks the column.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Checks {
    /// The largest `behind_plates` of the run: centres squeezed through a plate (issue 14: 0 in
    /// every run of results/).
    pub behind_plates: f64,
    /// The largest inertial number I = (|v|/H)·d̄·√(ρ̄/p) on the loading branch at strain ≥ the
    /// case's `error_from` (quasi-static: I ≪ 10⁻³).
    pub inertial_max: f64,
    /// The largest kinetic/elastic energy ratio there (`ke_ratio`).
    pub ke_ratio_max: f64,
}

impl Checks {
    /// No table: every check unknown.
    pub const UNKNOWN: Checks = Checks {
        behind_plates: f64::NAN,
        inertial_max: f64::NAN,
        ke_ratio_max: f64::NAN,
    };

    /// The checks of a compaction table (`origin` names it in messages); columns it lacks give
    /// NaN. The loading branch is the rows up to the largest `x_column` value.
    pub fn of(table: &Table, x_column: &str, from: f64, origin: &str) -> Checks {
        let col = |name: &str| table.column(name, origin).ok();
        let max_over = |k: Option<usize>, keep: &dyn Fn(usize) -> bool| {
            k.map_or(f64::NAN, |k| {
                (0..table.rows.len())
                    .filter(|&i| keep(i))
                    .map(|i| table.rows[i][k])
                    .filter(|v| v.is_finite())
                    .fold(f64::NAN, f64::max)
            })
        };
        let loading = col(x_column).map(|x| {
            let peak = (0..table.rows.len())
                .max_by(|&a, &b| table.rows[a][x].total_cmp(&table.rows[b][x]))
                .unwrap_or(0);
            (x, peak)
        });
        let on_loading =
            |i: usize| loading.is_some_and(|(x, peak)| i <= peak && table.rows[i][x] >= from);
        Checks {
            behind_plates: max_over(col("behind_plates"), &|_| true),
            inertial_max: max_over(col("inertial_number"), &on_loading),
            ke_ratio_max: max_over(col("ke_ratio"), &on_loading),
        }
    }

    /// The largest of each check over `runs` (an ensemble's members).
    pub fn worst(runs: impl IntoIterator<Item = Checks>) -> Checks {
        runs.into_iter().fold(Checks::UNKNOWN, |a, b| Checks {
            behind_plates: a.behind_plates.max(b.behind_plates),
            inertial_max: a.inertial_max.max(b.inertial_max),
            ke_ratio_max: a.ke_ratio_max.max(b.ke_ratio_max),
        })
    }
}

/// One row of the report: a setting against the reference.
#[derive(Clone, Debug, PartialEq)]
pub struct Row {
    /// The setting's name.
    pub setting: String,
    /// The command line of the run (shell-quoted).
    pub command: String,
    /// Best wall time of the repeats, s.
    pub wall_s: f64,
    /// Wall time over the baseline's.
    pub time_ratio: f64,
    /// CPU time (user + system) of the run, s: less disturbed than the wall time when the
    /// machine is shared.
    pub cpu_s: f64,
    /// CPU time over the baseline's.
    pub cpu_ratio: f64,
    /// R² of the loading branch against the reference's (docs/model.md Eq. 15), on 400 points.
    pub r2_loading: f64,
    /// R² of the unloading branch against the reference's, on 400 points.
    pub r2_unloading: f64,
    /// Largest |Δy|/|y_ref| on the loading branch for x ≥ error_from.
    pub max_rel_err: f64,
    /// |peak − peak_ref|/peak_ref.
    pub peak_rel_err: f64,
    /// |x_end − x_end,ref|: the residual strain after unloading (absolute, strain units).
    pub residual_strain_err: f64,
    /// The largest C = Δt/(2/ω_max) during the run; C ≥ 1 is beyond the stable time step, and
    /// such a row is kept off the front and the goal.
    pub c_max: f64,
    /// The run's quasi-static checks (an ensemble: the worst member's).
    pub checks: Checks,
    /// On the Pareto front of ([`Row::time_s`], max_rel_err).
    pub front: bool,
    /// Why the row has no errors (a failed run, C ≥ 1), or `reference`; empty otherwise.
    pub note: String,
}

impl Row {
    /// Whether the run stayed within its stable time step (C < 1), or is not known to have
    /// left it (no C column).
    pub fn stable(&self) -> bool {
        self.c_max.is_nan() || self.c_max < 1.0
    }

    /// The time the front and the goal compare: the run's CPU time when it has one (the cases
    /// run one thread, where it equals the wall time on a quiet machine, while on a shared one
    /// the wall time mostly measures the other work), else its wall time.
    pub fn time_s(&self) -> f64 {
        if self.cpu_s.is_finite() {
            self.cpu_s
        } else {
            self.wall_s
        }
    }
}

/// Options of a study run.
#[derive(Clone, Debug)]
pub struct Options {
    /// The folder of the study's outputs (`runs/`, `report.csv`, `report.md`,
    /// `work-precision.png`).
    pub out: PathBuf,
    /// The mcdem executable (default: this one).
    pub exe: Option<PathBuf>,
    /// Runs at a time (1 to 64): each run's CPU time is its own child's, so it stays exact.
    pub jobs: usize,
}

/// The errors of `b` against the reference `a`: (R² loading, R² unloading, max relative error
/// for x ≥ `from`, peak error, residual-strain error). NaN where a branch is missing.
pub fn errors(a: &Curve, b: &Curve, from: f64) -> Result<[f64; 5], String> {
    let (load, unload) = compare_curves(a, b, GRID)?;
    let r2_u = unload.as_ref().map_or(f64::NAN, |m| m.r_squared);
    let (al, au) = a.split_at_peak();
    let (bl, bu) = b.split_at_peak();
    let above = |c: &Curve| {
        let keep: Vec<usize> = (0..c.x.len()).filter(|&k| c.x[k] >= from).collect();
        Curve {
            x: keep.iter().map(|&k| c.x[k]).collect(),
            y: keep.iter().map(|&k| c.y[k]).collect(),
        }
    };
    // Loading only: on unloading the stress falls to zero within a small strain, where a
    // relative error says nothing (R² unloading measures that branch).
    let max_rel = compare_branch(&above(&al), &above(&bl), GRID)
        .map_err(|e| format!("loading above x = {from}: {e}"))?
        .max_rel
        .0;
    let peak = |c: &Curve| c.y.iter().fold(f64::NEG_INFINITY, |m, &v| m.max(v));
    let (pa, pb) = (peak(a), peak(b));
    let peak_err = (pb - pa).abs() / pa.abs();
    let residual = if au.x.len() >= 2 && bu.x.len() >= 2 {
        (b.x[b.x.len() - 1] - a.x[a.x.len() - 1]).abs()
    } else {
        f64::NAN
    };
    Ok([load.r_squared, r2_u, max_rel, peak_err, residual])
}

/// The indices of the rows on the Pareto front of (wall time, error): no other row is at least
/// as fast and at least as accurate, and strictly better in one.
pub fn pareto_front(points: &[(f64, f64)]) -> Vec<bool> {
    points
        .iter()
        .map(|&(t, e)| {
            t.is_finite()
                && e.is_finite()
                && !points.iter().any(|&(t2, e2)| {
                    t2.is_finite() && e2.is_finite() && t2 <= t && e2 <= e && (t2 < t || e2 < e)
                })
        })
        .collect()
}

/// Marks the rows on the time–error front ([`pareto_front`]), leaving out the reference (its
/// error is zero by definition) and unstable rows (C ≥ 1).
pub(super) fn mark_front(case: &Case, rows: &mut [Row]) {
    let points: Vec<(f64, f64)> = rows
        .iter()
        .map(|r| {
            if r.setting == case.reference || r.c_max >= 1.0 {
                (f64::NAN, f64::NAN)
            } else {
                (r.time_s(), r.max_rel_err)
            }
        })
        .collect();
    for (r, f) in rows.iter_mut().zip(pareto_front(&points)) {
        r.front = f;
    }
}

fn command_words(case: &Case, s: &Setting, runs: &Path) -> Vec<String> {
    let mut w = vec![
        "run".to_string(),
        shown_path(&case.deck),
        "--progress".into(),
        "off".into(),
        "--threads".into(),
        case.threads.to_string(),
        "--compaction-csv".into(),
        shown_path(&runs.join(format!("{}.csv", s.name))),
    ];
    // The setting's variables first: a deck's `index` variables keep the first definition.
    let mut vars: Vec<(String, String)> = s.vars.clone();
    for (k, v) in &case.vars {
        if !vars.iter().any(|(n, _)| n == k) {
            vars.push((k.clone(), v.clone()));
        }
    }
    if !case.out_var.is_empty() {
        vars.push((case.out_var.clone(), shown_path(&runs.join(&s.name))));
    }
    for (k, v) in vars {
        w.extend(["-var".to_string(), k, v]);
    }
    w
}

/// The file `NAME.ext` of a run in `runs`: the setting's name with the extension appended, never
/// replacing a part of the name (`dt=0.5e-9` is not `dt=0` + `.5e-9`).
fn run_file(runs: &Path, name: &str, ext: &str) -> PathBuf {
    runs.join(format!("{name}.{ext}"))
}

/// Run (or reuse) one setting: `repeat` runs, the best wall time.
pub(super) fn run_setting(case: &Case, exe: &Path, s: &Setting, runs: &Path) -> Outcome {
    let words = command_words(case, s, runs);
    let command = std::iter::once(shell_word(&shown_path(exe)))
        .chain(words.iter().map(|w| shell_word(w)))
        .collect::<Vec<_>>()
        .join(" ");
    let done = run_file(runs, &s.name, "done");
    let csv = run_file(runs, &s.name, "csv");
    let log_path = run_file(runs, &s.name, "log");
    let fail = |e: String, wall: f64| Outcome {
        name: s.name.clone(),
        command: command.clone(),
        wall_s: wall,
        cpu_s: f64::NAN,
        c_max: f64::NAN,
        checks: Checks::UNKNOWN,
        curve: None,
        error: Some(e),
        reused: false,
    };
    // Reuse a finished run of the same command (the study is rerun to add settings).
    let previous = std::fs::read_to_string(&done).ok().and_then(|t| {
        let mut lines = t.lines();
        let cmd = lines.next()?.to_string();
        let wall: f64 = lines.next()?.strip_prefix("wall_s ")?.parse().ok()?;
        let cpu: f64 = lines
            .next()
            .and_then(|l| l.strip_prefix("cpu_s "))
            .and_then(|v| v.parse().ok())
            .unwrap_or(f64::NAN);
        (cmd == command).then_some((wall, cpu))
    });
    let (wall, cpu, reused) = match previous {
        Some((w, c)) => (w, c, true),
        None => {
            let _ = std::fs::remove_file(&done);
            let mut best = f64::INFINITY;
            let mut best_cpu = f64::NAN;
            for _ in 0..case.repeat {
                let mut child = match logged_command(exe, &words, &log_path) {
                    Ok(c) => c,
                    Err(e) => return fail(e, f64::NAN),
                };
                let start = Instant::now();
                let status = child.spawn().and_then(wait_with_cpu);
                let wall = start.elapsed().as_secs_f64();
                match status {
                    Ok((st, cpu)) if st.success() => {
                        if wall < best {
                            best = wall;
                            best_cpu = cpu;
                        }
                    }
                    Ok((st, _)) => {
                        let last = last_line(&log_path);
                        return fail(format!("the run failed ({st}): {last}"), wall);
                    }
                    Err(e) => {
                        return fail(format!("cannot start {}: {e}", exe.display()), f64::NAN)
                    }
                }
            }
            let _ = std::fs::write(
                &done,
                format!("{command}\nwall_s {best:.4}\ncpu_s {best_cpu:.4}\n"),
            );
            (best, best_cpu, false)
        }
    };
    let origin = csv.display().to_string();
    let table = match Table::load(&csv) {
        Ok(t) => t,
        Err(e) => return fail(e, wall),
    };
    let c_max = table.column(C_COLUMN, &origin).map_or(f64::NAN, |k| {
        table
            .rows
            .iter()
            .map(|r| r[k])
            .filter(|v| v.is_finite())
            .fold(f64::NAN, f64::max)
    });
    let checks = Checks::of(&table, &case.x_column, case.error_from, &origin);
    match table.curve(&case.x_column, &case.y_column, &origin) {
        Ok(curve) => Outcome {
            name: s.name.clone(),
            command,
            wall_s: wall,
            cpu_s: cpu,
            curve: Some(curve),
            c_max,
            checks,
            error: None,
            reused,
        },
        Err(e) => fail(e, wall),
    }
}

/// The compaction CSV's column of the contact-stiffness ratio C.
const C_COLUMN: &str = "dt_over_2_omega";

/// Run the study: every setting, then `report.csv`, `report.md` and `work-precision.png` in
/// `opts.out`. Returns the rows.
pub fn study(case: &Case, opts: &Options) -> Result<Vec<Row>, String> {
    super::case::check_deck(&case.file, &case.deck)?;
    let exe = match &opts.exe {
        Some(e) => e.clone(),
        None => {
            std::env::current_exe().map_err(|e| format!("cannot find the mcdem executable: {e}"))?
        }
    };
    let runs = opts.out.join("runs");
    crate::output::create_folder(&runs)
        .map_err(|e| format!("cannot create {}: {e}", runs.display()))?;
    let load_before = load_average();
    if let Some(e) = &case.ensemble {
        return super::ensemble::study(case, e, &exe, &runs, &opts.out, load_before, opts.jobs);
    }
    let outcomes = run_all(case, &exe, &case.settings, &runs, opts.jobs);
    let load_after = load_average();
    let find = |name: &str| {
        outcomes
            .iter()
            .find(|o| o.name == name)
            .expect("setting exists")
    };
    let reference = find(&case.reference);
    let ref_curve = reference.curve.as_ref().ok_or_else(|| {
        format!(
            "the reference setting '{}' failed: {}",
            case.reference,
            reference.error.clone().unwrap_or_default()
        )
    })?;
    let base_wall = find(&case.baseline).wall_s;
    let base_cpu = find(&case.baseline).cpu_s;
    let mut rows: Vec<Row> = outcomes
        .iter()
        .map(|o| {
            let mut row = Row {
                setting: o.name.clone(),
                command: o.command.clone(),
                wall_s: o.wall_s,
                time_ratio: o.wall_s / base_wall,
                cpu_s: o.cpu_s,
                cpu_ratio: o.cpu_s / base_cpu,
                r2_loading: f64::NAN,
                r2_unloading: f64::NAN,
                max_rel_err: f64::NAN,
                peak_rel_err: f64::NAN,
                residual_strain_err: f64::NAN,
                c_max: o.c_max,
                checks: o.checks,
                front: false,
                note: o.error.clone().unwrap_or_default(),
            };
            if o.c_max >= 1.0 {
                row.note = format!(
                    "unstable: C reached {:.2} (> 1) during the run; off the front",
                    o.c_max
                );
            }
            if let Some(c) = &o.curve {
                match errors(ref_curve, c, case.error_from) {
                    Ok([r2l, r2u, rel, peak, res]) => {
                        row.r2_loading = r2l;
                        row.r2_unloading = r2u;
                        row.max_rel_err = rel;
                        row.peak_rel_err = peak;
                        row.residual_strain_err = res;
                    }
                    Err(e) => row.note = e,
                }
            }
            if o.name == case.reference {
                row.note = "reference".into();
            }
            row
        })
        .collect();
    mark_front(case, &mut rows);
    write_csv(case, &rows, &opts.out.join("report.csv"))?;
    super::report::write_page(
        case,
        &rows,
        (load_before, load_after),
        &opts.out.join("report.md"),
    )?;
    plot(case, &rows, &opts.out.join("work-precision.png"))?;
    Ok(rows)
}

/// Run (or reuse) every setting, `jobs` at a time, in the order given (a worker takes the next
/// one when its run ends); prints a line per finished run. The outcomes are in `settings`' order.
pub(super) fn run_all(
    case: &Case,
    exe: &Path,
    settings: &[Setting],
    runs: &Path,
    jobs: usize,
) -> Vec<Outcome> {
    let next = AtomicUsize::new(0);
    let finished = AtomicUsize::new(0);
    let slots: Mutex<Vec<Option<Outcome>>> = Mutex::new(vec![None; settings.len()]);
    std::thread::scope(|scope| {
        for _ in 0..jobs.clamp(1, settings.len().max(1)) {
            scope.spawn(|| loop {
                let k = next.fetch_add(1, Ordering::SeqCst);
                let Some(s) = settings.get(k) else { break };
                let o = run_setting(case, exe, s, runs);
                let n = finished.fetch_add(1, Ordering::SeqCst) + 1;
                println!(
                    "study {n}/{}: {:<32} {}",
                    settings.len(),
                    s.name,
                    match (&o.error, o.reused) {
                        (Some(e), _) => format!("FAILED: {e}"),
                        (None, true) => format!("{:.2} s, CPU {:.2} s (reused)", o.wall_s, o.cpu_s),
                        (None, false) => format!("{:.2} s, CPU {:.2} s", o.wall_s, o.cpu_s),
                    }
                );
                slots.lock().unwrap_or_else(|p| p.into_inner())[k] = Some(o);
            });
        }
    });
    slots
        .into_inner()
        .unwrap_or_else(|p| p.into_inner())
        .into_iter()
        .map(|o| o.expect("every setting ran"))
        .collect()
}

/// Wait for a child and return its exit status with its own CPU time (user + system, s), from
/// wait4's resource usage: exact when several runs go at once, where the difference of
/// getrusage(RUSAGE_CHILDREN) would mix them.
fn wait_with_cpu(child: std::process::Child) -> std::io::Result<(std::process::ExitStatus, f64)> {
    use std::os::unix::process::ExitStatusExt;
    let pid = child.id() as libc::pid_t;
    let mut status: libc::c_int = 0;
    // SAFETY: wait4 only writes the status and the struct it is given; the child is ours and
    // is reaped here once (std's Child does not wait on drop).
    let mut u: libc::rusage = unsafe { std::mem::zeroed() };
    loop {
        let r = unsafe { libc::wait4(pid, &mut status, 0, &mut u) };
        if r == pid {
            break;
        }
        let e = std::io::Error::last_os_error();
        if e.kind() != std::io::ErrorKind::Interrupted {
            return Err(e);
        }
    }
    let t = |v: libc::timeval| v.tv_sec as f64 + v.tv_usec as f64 * 1e-6;
    Ok((
        std::process::ExitStatus::from_raw(status),
        t(u.ru_utime) + t(u.ru_stime),
    ))
}

/// The 1-minute load average (Linux), NaN elsewhere.
pub fn load_average() -> f64 {
    std::fs::read_to_string("/proc/loadavg")
        .ok()
        .and_then(|t| t.split_whitespace().next().and_then(|w| w.parse().ok()))
        .unwrap_or(f64::NAN)
}

/// The report's columns (issue 16), then the CPU times, the stability and quasi-static checks,
/// the front flag and the note.
pub const COLUMNS: [&str; 19] = [
    "material",
    "case",
    "setting",
    "command",
    "wall_s",
    "time_ratio",
    "r2_loading",
    "r2_unloading",
    "max_rel_err",
    "peak_rel_err",
    "residual_strain_err",
    "cpu_s",
    "cpu_ratio",
    "c_max",
    "behind_plates",
    "inertial_max",
    "ke_ratio_max",
    "front",
    "note",
];

pub(super) fn write_csv(case: &Case, rows: &[Row], path: &Path) -> Result<(), String> {
    let mut w = csv::Writer::from_path(path).map_err(|e| format!("{}: {e}", path.display()))?;
    let f = |x: f64| {
        if x.is_finite() {
            format!("{x:.6e}")
        } else {
            "nan".into()
        }
    };
    w.write_record(COLUMNS).map_err(|e| e.to_string())?;
    for r in rows {
        w.write_record([
            case.material.clone(),
            case.case.clone(),
            r.setting.clone(),
            r.command.clone(),
            f(r.wall_s),
            f(r.time_ratio),
            f(r.r2_loading),
            f(r.r2_unloading),
            f(r.max_rel_err),
            f(r.peak_rel_err),
            f(r.residual_strain_err),
            f(r.cpu_s),
            f(r.cpu_ratio),
            f(r.c_max),
            f(r.checks.behind_plates),
            f(r.checks.inertial_max),
            f(r.checks.ke_ratio_max),
            if r.front { "yes" } else { "no" }.into(),
            r.note.clone(),
        ])
        .map_err(|e| e.to_string())?;
    }
    w.flush().map_err(|e| e.to_string())
}

pub(super) fn plot(case: &Case, rows: &[Row], path: &Path) -> Result<(), String> {
    let ok: Vec<&Row> = rows
        .iter()
        .filter(|r| {
            r.time_s() > 0.0 && r.max_rel_err > 0.0 && r.setting != case.reference && r.stable()
        })
        .collect();
    if ok.is_empty() {
        return Ok(());
    }
    let mut front: Vec<(f64, f64)> = ok
        .iter()
        .filter(|r| r.front)
        .map(|r| (r.time_s(), r.max_rel_err))
        .collect();
    front.sort_by(|a, b| a.0.total_cmp(&b.0));
    let fig = Figure {
        title: format!("{} {}: work against precision", case.material, case.case),
        x_label: "CPU time of the run (s)".into(),
        y_label: format!(
            "largest relative error of {} for strain ≥ {}",
            case.y_column, case.error_from
        ),
        series: vec![
            Series {
                label: "settings".into(),
                points: ok.iter().map(|r| (r.time_s(), r.max_rel_err)).collect(),
            },
            Series {
                label: "Pareto front".into(),
                points: front,
            },
        ],
    };
    let style = Style {
        log_x: true,
        log_y: true,
        markers: vec![0],
        ..Style::default()
    };
    save_styled(&fig, path, &style)
}

#[cfg(test)]
mod tests {
    use super::*;

    fn loop_curve(scale: f64, residual: f64) -> Curve {
        // Loading y = s·x² to x = 0.5, unloading straight down to y = 0 at x = 0.5 − residual.
        let mut x: Vec<f64> = (0..=50).map(|k| 0.01 * k as f64).collect();
        let mut y: Vec<f64> = x.iter().map(|&v| scale * v * v).collect();
        for k in 1..=10 {
            let t = k as f64 / 10.0;
            x.push(0.5 - residual * t);
            y.push(scale * 0.25 * (1.0 - t));
        }
        Curve { x, y }
    }

    #[test]
    fn errors_of_a_scaled_curve() {
        let a = loop_curve(1.0, 0.02);
        let b = loop_curve(1.01, 0.025);
        let [r2l, r2u, rel, peak, res] = errors(&a, &b, 0.1).unwrap();
        // 1 % everywhere: the relative error and the peak error are 0.01.
        assert!((rel - 0.01).abs() < 1e-9, "{rel}");
        assert!((peak - 0.01).abs() < 1e-12, "{peak}");
        assert!((res - 0.005).abs() < 1e-12, "{res}");
        assert!(r2l < 1.0 && r2l > 0.999);
        assert!(r2u < 1.0);
        let [r2l, _, rel, peak, res] = errors(&a, &a, 0.1).unwrap();
        assert_eq!((r2l, rel, peak, res), (1.0, 0.0, 0.0, 0.0));
    }

    #[test]
    fn run_files_keep_a_dotted_name() {
        let r = Path::new("runs");
        assert_eq!(
            run_file(r, "dt=0.5e-9@m2", "done"),
            Path::new("runs/dt=0.5e-9@m2.done")
        );
        assert_eq!(
            run_file(r, "adapt=0.45", "csv"),
            Path::new("runs/adapt=0.45.csv")
        );
    }

    #[test]
    fn the_front_keeps_what_nothing_beats() {
        let p = [
            (1.0, 0.1),
            (2.0, 0.01),
            (3.0, 0.05),
            (0.5, 0.5),
            (2.0, 0.02),
            (f64::NAN, 0.0),
        ];
        assert_eq!(pareto_front(&p), [true, true, false, true, false, false]);
    }
}
