//! From a run's table to the objective: the loading branch, the x-mapping of each target, the
//! simulated values at the targets' x, R² (paper Eq. 15) on curves, relative errors at points, and
//! J = Σ_curves w·(1 − R²) + Σ_points w·(relative error)².

use crate::analysis::compare::metrics;
use crate::analysis::curve::{Curve, Table};
use crate::study::ensemble::mean_se;

use super::case::{Branch, Mapping, Target, TargetKind};

/// Column of the plate distance in a run's table.
pub const H_COLUMN: &str = "H_m";

/// How one target compares with a run.
#[derive(Clone, Debug, PartialEq)]
pub struct TargetResult {
    /// Simulated values at the target's x (one for a point).
    pub simulated: Vec<f64>,
    /// R² of the simulated curve against the target (curves), paper Eq. 15.
    pub r_squared: Option<f64>,
    /// (simulated − target)/target (points).
    pub relative_error: Option<f64>,
    /// Residuals whose sum of squares is the target's term of J (unweighted): for a curve
    /// (y_sim − y)/√Σ(y − ȳ)² at each x (Σ r² = 1 − R²), for a point the relative error.
    pub residuals: Vec<f64>,
}

/// One run scored against every target.
#[derive(Clone, Debug, PartialEq)]
pub struct Score {
    /// J; +∞ when a target could not be evaluated.
    pub objective: f64,
    /// Per target, in case order; `None` where it failed.
    pub targets: Vec<Option<TargetResult>>,
    /// Why the objective is +∞ (first failure).
    pub error: Option<String>,
    /// Largest `behind_plates` of the run (NaN when the table has no such column).
    pub behind_plates_max: f64,
    /// Largest `gain_max` of the run (NaN when absent).
    pub gain_max: f64,
}

impl Score {
    /// A failed run.
    pub fn failed(n_targets: usize, error: String) -> Score {
        Score {
            objective: f64::INFINITY,
            targets: vec![None; n_targets],
            error: Some(error),
            behind_plates_max: f64::NAN,
            gain_max: f64::NAN,
        }
    }

    /// The residual vector r of J = Σ r² (each target's residuals times √w); empty when a
    /// target failed.
    pub fn residuals(&self, targets: &[Target]) -> Vec<f64> {
        if self.error.is_some() {
            return Vec::new();
        }
        let mut r = Vec::new();
        for (t, res) in targets.iter().zip(&self.targets) {
            match res {
                Some(res) => r.extend(res.residuals.iter().map(|v| v * t.weight.sqrt())),
                None => return Vec::new(),
            }
        }
        r
    }

    /// Signed relative residual of the first target when it is a point (root finding).
    pub fn residual(&self) -> f64 {
        self.targets
            .first()
            .and_then(|t| t.as_ref())
            .and_then(|t| t.relative_error)
            .unwrap_or(f64::NAN)
    }
}

fn column(table: &Table, name: &str, origin: &str, why: &str) -> Result<usize, String> {
    table
        .columns
        .iter()
        .position(|c| c == name)
        .ok_or_else(|| format!("{origin} has no column {name} ({why} needs it)"))
}

/// Rows of the loading branch: from the first row up to the smallest plate distance.
pub fn loading_rows(table: &Table, origin: &str) -> Result<std::ops::Range<usize>, String> {
    let h = column(table, H_COLUMN, origin, "the loading branch")?;
    let peak = (0..table.rows.len())
        .min_by(|&a, &b| table.rows[a][h].total_cmp(&table.rows[b][h]))
        .unwrap_or(0);
    Ok(0..peak + 1)
}

/// H0 of a table: its `H0_m` column (mcdem's compaction table), else the first row's H with the
/// row's own strain undone (`eng_strain` = 1 − H/H0, else `strain` = (H0 − H)/H: a LIGGGHTS
/// `fix print` table starts one output interval after the start), else the first row's H.
pub fn initial_height(table: &Table, h: usize) -> f64 {
    let col = |name: &str| table.columns.iter().position(|c| c == name);
    let first = &table.rows[0];
    if let Some(i) = col("H0_m") {
        first[i]
    } else if let Some(i) = col("eng_strain") {
        first[h] / (1.0 - first[i])
    } else if let Some(i) = col("strain") {
        first[h] * (1.0 + first[i])
    } else {
        first[h]
    }
}

/// Rows of the unloading branch: from the smallest plate distance to the end (empty when the
/// run ends there).
pub fn unloading_rows(table: &Table, origin: &str) -> Result<std::ops::Range<usize>, String> {
    let peak = loading_rows(table, origin)?.end - 1;
    Ok(if peak + 1 < table.rows.len() {
        peak..table.rows.len()
    } else {
        peak..peak
    })
}

/// A branch of `table` as (mapped x, y) with y the column `y_column`: the loading branch
/// (`branch` `Loading` or `All`), x strictly increasing (rows whose x does not exceed every
/// earlier x are left out), or the unloading branch (`Unloading`), x strictly decreasing (rows
/// whose x is not below every earlier x are left out). H0 from [`initial_height`].
pub fn mapped_branch(
    table: &Table,
    origin: &str,
    mapping: Mapping,
    y_column: &str,
    fill_density: Option<f64>,
    branch: Branch,
) -> Result<Curve, String> {
    let unloading = branch == Branch::Unloading;
    let rows = if unloading {
        unloading_rows(table, origin)?
    } else {
        loading_rows(table, origin)?
    };
    let why = format!("mapping {}", mapping.name());
    type RowMap = Box<dyn Fn(&[f64]) -> f64>;
    let x_of: RowMap = match mapping {
        Mapping::StrainEng | Mapping::StrainTrue | Mapping::StrainCurrent => {
            let h = column(table, H_COLUMN, origin, &why)?;
            let h0 = initial_height(table, h);
            if h0.is_nan() || h0 <= 0.0 {
                return Err(format!(
                    "{origin}: first plate distance H0 = {h0} is not > 0"
                ));
            }
            match mapping {
                Mapping::StrainEng => Box::new(move |r: &[f64]| 1.0 - r[h] / h0),
                Mapping::StrainTrue => Box::new(move |r: &[f64]| (h0 / r[h]).ln()),
                _ => Box::new(move |r: &[f64]| (h0 - r[h]) / r[h]),
            }
        }
        Mapping::StrainDie => {
            let d = column(table, "D_nom", origin, &why)?;
            let fill = fill_density.ok_or("mapping strain_die needs fill_density")?;
            Box::new(move |r: &[f64]| 1.0 - fill / r[d])
        }
        Mapping::DensityNominal => {
            let d = column(table, "D_nom", origin, &why)?;
            Box::new(move |r: &[f64]| r[d])
        }
        Mapping::DensityCorrected => {
            let d = column(table, "D_corr", origin, &why)?;
            Box::new(move |r: &[f64]| r[d])
        }
    };
    let yc = column(table, y_column, origin, "the target's y")?;
    let mut curve = Curve {
        x: Vec::new(),
        y: Vec::new(),
    };
    for r in &table.rows[rows] {
        let x = x_of(r);
        if !(x.is_finite() && r[yc].is_finite()) {
            continue;
        }
        let further = |last: f64| if unloading { x < last } else { x > last };
        if curve.x.last().map_or(true, |&last| further(last)) {
            curve.x.push(x);
            curve.y.push(r[yc]);
        }
    }
    if curve.x.len() < 2 {
        return Err(format!(
            "{origin}: fewer than two rows on the {} branch",
            if unloading { "unloading" } else { "loading" }
        ));
    }
    Ok(curve)
}

fn column_max(table: &Table, name: &str) -> f64 {
    match table.columns.iter().position(|c| c == name) {
        Some(i) => table
            .rows
            .iter()
            .map(|r| r[i])
            .fold(f64::NEG_INFINITY, f64::max),
        None => f64::NAN,
    }
}

/// The largest value of column `name` over the members' tables (NaN when none has it).
fn members_max(members: &[(&Table, &str)], name: &str) -> f64 {
    members
        .iter()
        .map(|(t, _)| column_max(t, name))
        .filter(|v| !v.is_nan())
        .fold(f64::NAN, f64::max)
}

/// The x values of a target (its curve's x, or its point's x) and the target values there.
pub fn target_points(target: &Target) -> (Vec<f64>, Vec<f64>) {
    match &target.kind {
        TargetKind::Point { x, value } => (vec![*x], vec![*value]),
        TargetKind::Curve { curve, .. } => (curve.x.clone(), curve.y.clone()),
    }
}

/// Score one target against a run's table.
pub fn score_target(target: &Target, table: &Table, origin: &str) -> Result<TargetResult, String> {
    Ok(target_result(target, simulate(target, table, origin)?))
}

/// The simulated values of a run at a target's x.
pub fn simulate(target: &Target, table: &Table, origin: &str) -> Result<Vec<f64>, String> {
    let branch = mapped_branch(
        table,
        origin,
        target.mapping,
        target.y.column(),
        target.fill_density,
        target.branch,
    )?;
    let (xs, _) = target_points(target);
    let unloading = target.branch == Branch::Unloading;
    let (first, last) = (branch.x[0], branch.x[branch.x.len() - 1]);
    let (lo, hi) = (first.min(last), first.max(last));
    // An unloading that ended (the run stops at the first output with no compressive plate
    // stress) has a free plate below its last x: the plate stress there is 0.
    let lifted = unloading
        && target.y == super::case::Quantity::SigmaTop
        && branch.y[branch.y.len() - 1] <= 0.0;
    let mut simulated = Vec::with_capacity(xs.len());
    // The ends of the branch are matched to within 1e-6 of its range (tables carry 10 digits).
    let slack = 1e-6 * (hi - lo);
    for &x in &xs {
        let at = if x < lo && x >= lo - slack {
            lo
        } else if x > hi && x <= hi + slack {
            hi
        } else {
            x
        };
        match branch.interpolate(at) {
            Some(v) => simulated.push(v),
            None if lifted && at < lo => simulated.push(0.0),
            None => {
                return Err(format!(
                    "target {}: {} = {x} is outside the run's {} branch [{lo:.6}, {hi:.6}]",
                    target.name,
                    target.mapping.name(),
                    if unloading { "unloading" } else { "loading" }
                ))
            }
        }
    }
    Ok(simulated)
}

/// A target compared with simulated values at its x.
pub fn target_result(target: &Target, simulated: Vec<f64>) -> TargetResult {
    let (xs, ys) = target_points(target);
    match target.kind {
        TargetKind::Point { value, .. } => {
            let e = (simulated[0] - value) / value;
            TargetResult {
                relative_error: Some(e),
                simulated,
                r_squared: None,
                residuals: vec![e],
            }
        }
        TargetKind::Curve { .. } => {
            let mean = ys.iter().sum::<f64>() / ys.len() as f64;
            let ss_tot: f64 = ys.iter().map(|y| (y - mean) * (y - mean)).sum();
            let scale = if ss_tot > 0.0 {
                1.0 / ss_tot.sqrt()
            } else {
                f64::INFINITY
            };
            TargetResult {
                r_squared: Some(metrics(&xs, &ys, &simulated).r_squared),
                residuals: simulated
                    .iter()
                    .zip(&ys)
                    .map(|(s, y)| (s - y) * scale)
                    .collect(),
                simulated,
                relative_error: None,
            }
        }
    }
}

/// Score a run's table against all targets.
pub fn score(targets: &[Target], table: &Table, origin: &str) -> Score {
    score_members(targets, &[(table, origin)])
}

/// Score an ensemble of runs (tables and their names) against all targets: each target's
/// simulated values are the members' mean at its x (one member: that run's values);
/// `behind_plates_max` and `gain_max` are the largest over the members.
pub fn score_members(targets: &[Target], members: &[(&Table, &str)]) -> Score {
    let mut objective = 0.0;
    let mut results = Vec::with_capacity(targets.len());
    let mut error = None;
    for t in targets {
        let sims: Result<Vec<Vec<f64>>, String> = members
            .iter()
            .map(|(table, origin)| simulate(t, table, origin))
            .collect();
        let mean = sims.map(|sims| {
            (0..sims[0].len())
                .map(|i| mean_se(&sims.iter().map(|s| s[i]).collect::<Vec<_>>()).0)
                .collect::<Vec<f64>>()
        });
        match mean.map(|m| target_result(t, m)) {
            Ok(r) => {
                objective += t.weight
                    * match (r.r_squared, r.relative_error) {
                        (Some(r2), _) => 1.0 - r2,
                        (_, Some(e)) => e * e,
                        _ => 0.0,
                    };
                results.push(Some(r));
            }
            Err(e) => {
                error.get_or_insert(e);
                results.push(None);
            }
        }
    }
    if error.is_some() || !objective.is_finite() {
        objective = f64::INFINITY;
    }
    Score {
        objective,
        targets: results,
        error,
        behind_plates_max: members_max(members, "behind_plates"),
        gain_max: members_max(members, "gain_max"),
    }
}

/// Whether a score meets the stop targets: every curve R² ≥ `r2_target`, every point
/// |relative error| ≤ `point_tolerance`.
pub fn satisfied(score: &Score, r2_target: f64, point_tolerance: f64) -> bool {
    score.error.is_none()
        && score.targets.iter().all(|t| match t {
            Some(TargetResult {
                r_squared: Some(r2),
                ..
            }) => *r2 >= r2_target,
            Some(TargetResult {
                relative_error: Some(e),
                ..
            }) => e.abs() <= point_tolerance,
            _ => false,
        })
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::calibrate::case::Quantity;

    /// A hand-made run: H0 = 1 mm compressed to 0.5 mm and back up to 0.6 mm.
    fn run() -> Table {
        let text = "\
H_m,sigma_top_Pa,mean_pressure_Pa,D_nom,D_corr,behind_plates,gain_max
1.0e-3,0,0,0.5,0.5,0,0
0.8e-3,1e6,0.5e6,0.625,0.62,0,0.1
0.5e-3,4e6,2e6,1.0,0.9,2,0.3
0.6e-3,1e6,0.5e6,0.8333,0.8,1,0.2
";
        Table::parse(text, "run.csv").unwrap()
    }

    fn point(mapping: Mapping, x: f64, value: f64, fill: Option<f64>) -> Target {
        Target {
            name: "p".into(),
            kind: TargetKind::Point { x, value },
            mapping,
            y: Quantity::SigmaTop,
            weight: 1.0,
            fill_density: fill,
            branch: Branch::Loading,
        }
    }

    /// The loading branch of the table `t` (run.csv) mapped so.
    fn loading(t: &Table, mapping: Mapping, column: &str, die: Option<f64>) -> Curve {
        mapped_branch(t, "run.csv", mapping, column, die, Branch::Loading).unwrap()
    }

    #[test]
    fn mappings_of_the_loading_branch() {
        let t = run();
        let eng = loading(&t, Mapping::StrainEng, "sigma_top_Pa", None);
        assert_eq!(eng.x.len(), 3, "loading branch stops at the smallest H");
        assert!((eng.x[1] - 0.2).abs() < 1e-12 && (eng.x[2] - 0.5).abs() < 1e-12);
        let tr = loading(&t, Mapping::StrainTrue, "sigma_top_Pa", None);
        assert!((tr.x[2] - 2f64.ln()).abs() < 1e-12);
        let cur = loading(&t, Mapping::StrainCurrent, "sigma_top_Pa", None);
        assert!((cur.x[1] - 0.25).abs() < 1e-12 && (cur.x[2] - 1.0).abs() < 1e-12);
        let die = loading(&t, Mapping::StrainDie, "sigma_top_Pa", Some(0.4));
        assert!((die.x[0] - 0.2).abs() < 1e-12 && (die.x[2] - 0.6).abs() < 1e-12);
        let dn = loading(&t, Mapping::DensityNominal, "mean_pressure_Pa", None);
        assert_eq!(dn.x, [0.5, 0.625, 1.0]);
        assert_eq!(dn.y, [0.0, 0.5e6, 2e6]);
        let dc = loading(&t, Mapping::DensityCorrected, "sigma_top_Pa", None);
        assert_eq!(dc.x, [0.5, 0.62, 0.9]);
    }

    #[test]
    fn points_interpolate_and_score() {
        let t = run();
        // strain_current 0.625 lies between 0.25 (1 MPa) and 1.0 (4 MPa): 2.5 MPa.
        let s = score(
            &[point(Mapping::StrainCurrent, 0.625, 2.0e6, None)],
            &t,
            "run.csv",
        );
        let r = s.targets[0].as_ref().unwrap();
        assert!((r.simulated[0] - 2.5e6).abs() < 1e-6);
        assert!((r.relative_error.unwrap() - 0.25).abs() < 1e-12);
        assert!((s.objective - 0.0625).abs() < 1e-12);
        assert_eq!(s.behind_plates_max, 2.0);
        assert_eq!(s.gain_max, 0.3);
        assert!(!satisfied(&s, 0.999, 1e-3));
        assert!(satisfied(&s, 0.999, 0.3));
    }

    #[test]
    fn a_target_beyond_the_run_is_an_infinite_objective() {
        let t = run();
        let s = score(&[point(Mapping::StrainEng, 0.7, 1e6, None)], &t, "run.csv");
        assert_eq!(s.objective, f64::INFINITY);
        let e = s.error.unwrap();
        assert!(
            e.contains("strain_eng = 0.7") && e.contains("outside"),
            "{e}"
        );
        // A LIGGGHTS print table starts after step 0: H0 from its first row's strain.
        let p = Table::parse(
            "time_s H_m strain eng_strain sigma_top_Pa\n1e-7 0.9e-3 0.111111111111 0.1 1\n2e-7 0.5e-3 1.0 0.5 2\n",
            "print.txt",
        )
        .unwrap();
        let b = mapped_branch(
            &p,
            "print.txt",
            Mapping::StrainCurrent,
            "sigma_top_Pa",
            None,
            Branch::Loading,
        )
        .unwrap();
        assert!(
            (b.x[1] - 1.0).abs() < 1e-12 && (b.x[0] - 1.0 / 9.0).abs() < 1e-12,
            "{:?}",
            b.x
        );
        // A column the table lacks (a LIGGGHTS print file has no D_corr) is named.
        let p = Table::parse("H_m,sigma_top_Pa\n1e-3,0\n0.9e-3,1\n", "print.txt").unwrap();
        let s = score(
            &[point(Mapping::DensityCorrected, 0.7, 1e6, None)],
            &p,
            "print.txt",
        );
        assert!(s.error.unwrap().contains("no column D_corr"));
    }

    #[test]
    fn unloading_branches_end_on_a_free_plate() {
        let t = run();
        let u = mapped_branch(
            &t,
            "run.csv",
            Mapping::StrainEng,
            "sigma_top_Pa",
            None,
            Branch::Unloading,
        )
        .unwrap();
        assert!((u.x[0] - 0.5).abs() < 1e-12 && (u.x[1] - 0.4).abs() < 1e-12);
        assert_eq!(u.y, [4e6, 1e6]);
        let curve = |x: Vec<f64>, y: Vec<f64>| Target {
            name: "u".into(),
            kind: TargetKind::Curve {
                file: "u.csv".into(),
                curve: Curve { x, y },
            },
            mapping: Mapping::StrainEng,
            y: Quantity::SigmaTop,
            weight: 1.0,
            fill_density: None,
            branch: Branch::Unloading,
        };
        // Halfway down the run's unloading: 2.5 MPa.
        let s = score(
            &[curve(vec![0.5, 0.45, 0.4], vec![4e6, 2.5e6, 1e6])],
            &t,
            "run.csv",
        );
        assert_eq!(s.targets[0].as_ref().unwrap().r_squared, Some(1.0));
        // Below the end of an unloading that still carries load: outside the branch.
        let below = [curve(vec![0.5, 0.4, 0.3], vec![4e6, 1e6, 0.0])];
        assert!(score(&below, &t, "run.csv")
            .error
            .unwrap()
            .contains("unloading branch"));
        // An unloading that ended at zero plate stress: the plate is free below its end.
        let lifted = Table::parse(
            "H_m,sigma_top_Pa\n1.0e-3,0\n0.5e-3,4e6\n0.6e-3,-1e3\n",
            "lifted.csv",
        )
        .unwrap();
        let s = score(&below, &lifted, "lifted.csv");
        let r = s.targets[0].as_ref().unwrap();
        assert_eq!(r.simulated[2], 0.0, "{:?}", s.error);
    }

    #[test]
    fn an_ensemble_scores_its_mean_curve() {
        let t = run();
        let mut t2 = run();
        for r in &mut t2.rows {
            r[1] *= 1.1;
            r[5] += 1.0;
        }
        let p = [point(Mapping::StrainCurrent, 0.625, 2.0e6, None)];
        let s = score_members(&p, &[(&t, "a.csv"), (&t2, "b.csv")]);
        let r = s.targets[0].as_ref().unwrap();
        // The members give 2.5 and 2.75 MPa: the mean 2.625 MPa.
        assert!((r.simulated[0] - 2.625e6).abs() < 1e-6);
        assert!((r.relative_error.unwrap() - 0.3125).abs() < 1e-12);
        assert_eq!(s.behind_plates_max, 3.0);
    }

    #[test]
    fn curves_score_by_r_squared() {
        let t = run();
        let exact = Target {
            name: "c".into(),
            kind: TargetKind::Curve {
                file: "c.csv".into(),
                curve: Curve {
                    x: vec![0.0, 0.2, 0.5],
                    y: vec![0.0, 1e6, 4e6],
                },
            },
            mapping: Mapping::StrainEng,
            y: Quantity::SigmaTop,
            weight: 2.0,
            fill_density: None,
            branch: Branch::Loading,
        };
        let s = score(std::slice::from_ref(&exact), &t, "run.csv");
        assert_eq!(s.targets[0].as_ref().unwrap().r_squared, Some(1.0));
        assert_eq!(s.objective, 0.0);
        let off_target = |exact: &Target| {
            let mut off = exact.clone();
            if let TargetKind::Curve { curve, .. } = &mut off.kind {
                curve.y = vec![0.0, 2e6, 4e6];
            }
            off
        };
        let s = score(&[off_target(&exact)], &t, "run.csv");
        // The target is the reference: Σres² = 1e12, Σ(y − ȳ)² = 8e12, R² = 7/8, J = 2·(1/8).
        let r2 = s.targets[0].as_ref().unwrap().r_squared.unwrap();
        assert!((r2 - 0.875).abs() < 1e-12, "{r2}");
        assert!((s.objective - 0.25).abs() < 1e-12);
        let off = [off_target(&exact)];
        let s = score(&off, &t, "run.csv");
        let r = s.residuals(&off);
        assert_eq!(r.len(), 3);
        assert!((r.iter().map(|v| v * v).sum::<f64>() - s.objective).abs() < 1e-12);
    }
}
