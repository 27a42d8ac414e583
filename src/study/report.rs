//! The page of a speed–error study: what was run, the reference's own convergence, the table,
//! and the fastest setting that meets the accuracy goal.

use std::fmt::Write as _;
use std::path::Path;

use super::case::Case;
use super::speed_error::Row;

/// The accuracy goal the page checks (issue 16): R² on loading at least this …
pub const GOAL_R2: f64 = 0.999;
/// … and the peak stress within this relative error of the reference's.
pub const GOAL_PEAK: f64 = 0.01;
/// The reference counts as converged when its check changes it by less than this.
pub const CONVERGED: f64 = 1e-3;

fn g(x: f64, digits: usize) -> String {
    if x.is_finite() {
        format!("{x:.digits$}")
    } else {
        "–".into()
    }
}

fn sci(x: f64) -> String {
    if x.is_finite() {
        format!("{x:.1e}")
    } else {
        "–".into()
    }
}

fn pct(x: f64) -> String {
    if x.is_finite() {
        format!("{:.3} %", 100.0 * x)
    } else {
        "–".into()
    }
}

/// The setting that meets the goal at the least wall time, if any.
pub fn fastest_within_goal<'a>(case: &Case, rows: &'a [Row]) -> Option<&'a Row> {
    rows.iter()
        .filter(|r| {
            r.setting != case.reference
                && Some(r.setting.as_str()) != case.check.as_deref()
                && Some(r.setting.as_str()) != case.floor.as_deref()
        })
        .filter(|r| r.r2_loading >= GOAL_R2 && r.peak_rel_err <= GOAL_PEAK && r.stable())
        .min_by(|a, b| a.time_s().total_cmp(&b.time_s()))
}

/// Write `report.md`.
pub fn write_page(case: &Case, rows: &[Row], load: (f64, f64), path: &Path) -> Result<(), String> {
    let mut s = String::new();
    let _ = writeln!(
        s,
        "# Speed against error: {} {}\n",
        case.material, case.case
    );
    let _ = writeln!(
        s,
        "Written by `mcdem study speed-error {}`. Deck `{}`, {} thread(s), wall time the best of {} run(s) per setting; load average {} before and {} after the runs (the machine may be shared). Errors are those of `{}` against `{}` over the reference setting `{}`; the largest relative error is that of the loading branch at strain ≥ {}.\n",
        case.file.display(),
        case.deck.display(),
        case.threads,
        case.repeat,
        g(load.0, 2),
        g(load.1, 2),
        case.y_column,
        case.x_column,
        case.reference,
        case.error_from,
    );
    let fixed: Vec<String> = case
        .vars
        .iter()
        .map(|(k, v)| format!("`{k} {v}`"))
        .collect();
    let _ = writeln!(
        s,
        "Fixed deck variables: {}.\n",
        if fixed.is_empty() {
            "none".into()
        } else {
            fixed.join(", ")
        }
    );
    if let Some(check) = &case.check {
        if let Some(r) = rows.iter().find(|r| &r.setting == check) {
            let worst = r.max_rel_err.max(r.peak_rel_err);
            let _ = writeln!(
                s,
                "**The reference's convergence**: `{check}` (the reference's check: its time step or plate speed changed by a factor of two) differs from it by {} at most (peak {}, R² loading {}): the reference is {} (goal < {}).\n",
                pct(r.max_rel_err),
                pct(r.peak_rel_err),
                g(r.r2_loading, 6),
                if worst < CONVERGED { "converged" } else { "**not converged**" },
                pct(CONVERGED)
            );
        }
    }
    if let Some(floor) = &case.floor {
        if let Some(r) = rows.iter().find(|r| &r.setting == floor) {
            let _ = writeln!(
                s,
                "**The floor**: `{floor}` (the reference perturbed at round-off level) differs from the reference by {} at most (peak {}, R² loading {}). Two runs that differ only in round-off drift this far apart (a granular packing is chaotic), so no setting can be shown closer to the reference than this.\n",
                pct(r.max_rel_err),
                pct(r.peak_rel_err),
                g(r.r2_loading, 6),
            );
        }
    }
    match fastest_within_goal(case, rows) {
        Some(r) => {
            let _ = writeln!(
                s,
                "**Fastest setting (CPU time) within R² ≥ {GOAL_R2} and peak error ≤ {}**: `{}`, {} s, {} of the baseline `{}`'s CPU time (wall time: {}) ({}).\n",
                pct(GOAL_PEAK),
                r.setting,
                g(r.time_s(), 2),
                g(r.cpu_ratio, 3),
                case.baseline,
                g(r.time_ratio, 3),
                if r.cpu_ratio <= 0.1 { "within the goal of 1/10" } else { "not within 1/10" }
            );
        }
        None => {
            let _ = writeln!(
                s,
                "**No setting** reaches R² ≥ {GOAL_R2} and peak error ≤ {} against the reference.\n",
                pct(GOAL_PEAK)
            );
        }
    }
    let _ = writeln!(s, "| setting | wall (s) | time ratio | CPU (s) | CPU ratio | C max | behind plates | I max | kinetic/elastic max | R² loading | R² unloading | largest rel. error | peak error | residual strain error | front | note |");
    let _ = writeln!(
        s,
        "|---|---:|---:|---:|---:|---:|---:|---:|---:|---:|---:|---:|---:|---:|---|---|"
    );
    for r in rows {
        let _ = writeln!(
            s,
            "| `{}` | {} | {} | {} | {} | {} | {} | {} | {} | {} | {} | {} | {} | {} | {} | {} |",
            r.setting,
            g(r.wall_s, 2),
            g(r.time_ratio, 3),
            g(r.cpu_s, 2),
            g(r.cpu_ratio, 3),
            g(r.c_max, 3),
            g(r.checks.behind_plates, 0),
            sci(r.checks.inertial_max),
            sci(r.checks.ke_ratio_max),
            g(r.r2_loading, 6),
            g(r.r2_unloading, 6),
            pct(r.max_rel_err),
            pct(r.peak_rel_err),
            g(r.residual_strain_err, 5),
            if r.front { "yes" } else { "" },
            r.note.replace('|', "/"),
        );
    }
    let _ = writeln!(s, "\n![work against precision](work-precision.png)\n\nThe commands of every run are in `report.csv`.");
    std::fs::write(path, s).map_err(|e| format!("cannot write {}: {e}", path.display()))
}
