//! `mcdem calibrate` end to end on a tiny compaction (inputs/decks/compaction.in, the 0.6 mm
//! MCC-A packing, 10 000 loading steps to strain 0.4: about 0.5 s of CPU per run). The targets
//! are made by mcdem at β = 1.0; the calibration must recover β. Also: a rerun with the same
//! output folder runs nothing, and broken cases stop with one line.

mod common;

use std::path::{Path, PathBuf};
use std::process::Command;
use std::sync::{Mutex, OnceLock};

use common::{launcher, scratch};
use mcdem::analysis::curve::Table;

/// The deck and its fixed variables (as -var words and as the case's [vars] table).
const DECK: &str = "inputs/decks/compaction.in";
const VARS: [(&str, &str); 6] = [
    ("material", "mcc-a"),
    ("edge", "0.6"),
    ("nload", "10000"),
    ("every", "250"),
    ("strain", "0.4"),
    ("slow", "1"),
];

/// One calibration at a time (each runs two mcdem processes).
static HEAVY: Mutex<()> = Mutex::new(());
static TARGET: OnceLock<PathBuf> = OnceLock::new();

fn mcdem() -> Command {
    let mut c = Command::new(env!("CARGO_BIN_EXE_mcdem"));
    c.current_dir(env!("CARGO_MANIFEST_DIR"));
    c
}

/// The β = 1.0 run's compaction table (made once).
fn target() -> &'static Path {
    TARGET.get_or_init(|| {
        let dir = scratch("calibrate", "target");
        let csv = dir.join("beta1.csv");
        let mut c = mcdem();
        c.args([
            "run",
            DECK,
            "--progress",
            "off",
            "--quiet",
            "--compaction-csv",
        ])
        .arg(&csv);
        for (n, v) in VARS {
            c.args(["-var", n, v]);
        }
        c.args(["-var", "beta", "1.0", "-var", "out"])
            .arg(dir.join("beta1"));
        let out = c.output().unwrap();
        common::assert_ran(&out, "mcdem run (the target)");
        csv
    })
}

fn case_text(targets: &str, search: &str) -> String {
    let vars: Vec<String> = VARS.iter().map(|(n, v)| format!("{n} = \"{v}\"")).collect();
    format!(
        "deck = \"{DECK}\"\n[vars]\n{}\n[[parameter]]\nname = \"beta\"\nlower = 0\nupper = 3\n{targets}\n[search]\n{search}\n",
        vars.join("\n")
    )
}

fn calibrate(case: &Path, out: &Path) -> (bool, String, String) {
    let o = mcdem()
        .arg("calibrate")
        .arg(case)
        .arg("--out")
        .arg(out)
        .output()
        .unwrap();
    common::outcome(&o)
}

/// Write `text` to `case`, calibrate it into `out`, and return result.toml and the standard
/// output; the run must succeed.
fn calibrate_ok(case: &Path, text: &str, out: &Path) -> (toml::Table, String) {
    std::fs::write(case, text).unwrap();
    let (ok, stdout, stderr) = calibrate(case, out);
    assert!(ok, "{stdout}\n{stderr}");
    (result(out), stdout)
}

fn result(out: &Path) -> toml::Table {
    let text = std::fs::read_to_string(out.join("result.toml")).unwrap();
    text.parse::<toml::Table>().unwrap()
}

fn beta(r: &toml::Table) -> f64 {
    r["parameters"]["beta"].as_float().unwrap()
}

fn int(r: &toml::Table, key: &str) -> i64 {
    r[key].as_integer().unwrap()
}

#[test]
fn beta_from_one_point_by_root_finding_and_a_cached_rerun() {
    let _heavy = HEAVY.lock().unwrap_or_else(|e| e.into_inner());
    let table = Table::load(target()).unwrap();
    let curve = table.curve("strain", "sigma_top_Pa", "target").unwrap();
    let value = curve.split_at_peak().0.interpolate(0.35).unwrap();
    let dir = scratch("calibrate", "root");
    let case = dir.join("point.toml");
    let point = format!(
        "[[target]]\nkind = \"point\"\nname = \"cal\"\nx = 0.35\nvalue = {value:e}\nmapping = \"strain_current\"\ny = \"sigma_top\""
    );
    let out = dir.join("out");
    let (r, stdout) = calibrate_ok(&case, &case_text(&point, "point_tolerance = 2e-4"), &out);
    assert_eq!(r["method"].as_str(), Some("brent-root"));
    let b = beta(&r);
    assert!((b - 1.0).abs() < 0.02, "beta {b}\n{stdout}");
    // The bracket is the bounds, then secant/inverse quadratic steps on a near-linear residual.
    assert!(int(&r, "search_evaluations") <= 8, "{stdout}");
    assert!(r["deck_line"].as_str().unwrap().starts_with("-var beta "));
    // The sensitivity runs are the bracket's bounds: nothing more to run.
    assert_eq!(
        int(&r, "evaluations"),
        int(&r, "search_evaluations"),
        "{stdout}"
    );
    let change = r["sensitivity"]["beta"]["cal"]["relative_change"]
        .as_float()
        .unwrap();
    assert!(change > 0.05 && change < 0.5, "{change}");
    let evals = std::fs::read_to_string(out.join("evaluations.csv")).unwrap();
    let header = evals.lines().next().unwrap();
    assert!(header.starts_with(
        "index,beta,objective,sim_cal,rel_cal,behind_plates_max,gain_max,wall_s,cached"
    ));
    assert_eq!(evals.lines().count() as i64, 1 + int(&r, "evaluations"));
    assert!(out.join("overlay.png").exists() && out.join("sensitivity.csv").exists());
    // One console line per evaluation, and the summary.
    assert_eq!(
        stdout.lines().filter(|l| l.starts_with("eval ")).count() as i64,
        int(&r, "evaluations")
    );
    assert!(stdout.contains("result: -var beta"), "{stdout}");

    // The same case and folder again: every evaluation comes from the cache.
    let (ok, stdout2, stderr2) = calibrate(&case, &out);
    assert!(ok, "{stdout2}\n{stderr2}");
    let r2 = result(&out);
    assert_eq!(int(&r2, "runs"), 0, "{stdout2}");
    assert_eq!(beta(&r2), b);

    // --confirm liggghts: the best point rerun in LIGGGHTS with the plugin, scored on its fix
    // print table (the engines agree to within the chaos of the packing).
    let Some(launcher) = launcher("skipping --confirm liggghts") else {
        return;
    };
    let o = mcdem()
        .arg("calibrate")
        .arg(&case)
        .arg("--out")
        .arg(&out)
        .args(["--confirm", "liggghts"])
        .env("MCDEM_LIGGGHTS", &launcher)
        .output()
        .unwrap();
    let stdout3 = String::from_utf8_lossy(&o.stdout);
    common::assert_ran(&o, "mcdem calibrate (cached rerun)");
    let r3 = result(&out);
    assert_eq!(int(&r3, "runs"), 0);
    let confirm = r3["confirm_liggghts"].as_table().unwrap();
    // Measured: -0.003 % (mcdem: -0.015 %).
    let e = confirm["metrics"]["cal"]["relative_error"]
        .as_float()
        .unwrap();
    assert!(
        e.abs() < 0.01,
        "LIGGGHTS at the fitted beta: error {e}\n{stdout3}"
    );
    assert!(confirm["command"].as_str().unwrap().contains(" -var beta "));
    assert!(
        stdout3.contains("LIGGGHTS + plugin at the best point"),
        "{stdout3}"
    );
}

#[test]
fn beta_from_the_loading_curve_by_brent_minimisation() {
    let _heavy = HEAVY.lock().unwrap_or_else(|e| e.into_inner());
    let dir = scratch("calibrate", "curve");
    let case = dir.join("curve.toml");
    let curve = format!(
        "[[target]]\nkind = \"curve\"\nname = \"loading\"\nfile = \"{}\"\nx_column = \"strain\"\ny_column = \"sigma_top_Pa\"\nmapping = \"strain_current\"\ny = \"sigma_top\"",
        target().display()
    );
    // R² 0.999 is met far from β = 1 (the β term moves the curve by a few per cent): search to
    // the parameter tolerance instead.
    let search = "r2_target = 1.0\ntolerance = 1e-2\nsensitivity = false";
    let (r, stdout) = calibrate_ok(&case, &case_text(&curve, search), &dir.join("out"));
    assert_eq!(r["method"].as_str(), Some("brent-min"));
    let b = beta(&r);
    assert!((b - 1.0).abs() < 0.02, "beta {b}\n{stdout}");
    assert!(int(&r, "search_evaluations") <= 15, "{stdout}");
    let r2 = r["metrics"]["loading"]["r_squared"].as_float().unwrap();
    assert!(r2 > 0.9999, "{r2}");
}

#[test]
fn an_ensemble_on_loading_and_unloading() {
    let _heavy = HEAVY.lock().unwrap_or_else(|e| e.into_inner());
    let dir = scratch("calibrate", "ensemble");
    let case = dir.join("ensemble.toml");
    let target = |name: &str, branch: &str| {
        format!(
            "[[target]]\nkind = \"curve\"\nname = \"{name}\"\nfile = \"{}\"\nx_column = \"strain\"\ny_column = \"sigma_top_Pa\"\nbranch = \"{branch}\"\nmapping = \"strain_current\"\ny = \"sigma_top\"\n",
            target().display()
        )
    };
    let targets = format!(
        "{}{}[ensemble]\nvar = \"mscale\"\nvalues = [1, 1.000000000001]\n",
        target("loading", "loading"),
        target("unloading", "unloading")
    );
    let search =
        "r2_target = 1.0\nmax_evaluations = 4\nsensitivity = false\nmethod = \"gauss-newton\"";
    let out = dir.join("out");
    let (r, stdout) = calibrate_ok(&case, &case_text(&targets, search), &out);
    // Every evaluation is two runs, the members listed in evaluations.csv.
    assert_eq!(int(&r, "runs"), 2 * int(&r, "evaluations"), "{stdout}");
    let evals = std::fs::read_to_string(out.join("evaluations.csv")).unwrap();
    let header = evals.lines().next().unwrap();
    assert!(
        header.contains("r2_unloading") && header.ends_with(",members_mscale"),
        "{header}"
    );
    let r2 = r["metrics"]["unloading"]["r_squared"].as_float().unwrap();
    assert!(r2 > 0.99, "unloading R² {r2}\n{stdout}");
}

#[test]
fn broken_cases_stop_with_one_line() {
    let dir = scratch("calibrate", "errors");
    let case = dir.join("bad.toml");
    let point = "[[target]]\nkind = \"point\"\nx = 0.35\nvalue = 1e7\nmapping = \"strain\"\ny = \"sigma_top\"";
    std::fs::write(&case, case_text(point, "")).unwrap();
    let (ok, stdout, stderr) = calibrate(&case, &dir.join("out"));
    assert!(!ok && stdout.is_empty());
    assert_eq!(stderr.lines().count(), 1, "{stderr}");
    assert!(
        stderr.contains("bad.toml: [[target]] 1 (target1): mapping: 'strain' is not one of strain_eng, strain_true, strain_current, strain_die, density_nominal, density_corrected"),
        "{stderr}"
    );
    // A deck that cannot be read is named before any evaluation runs (before: the first
    // evaluations ran and failed, "every first evaluation failed").
    let missing = case_text(point, "").replace(DECK, "no-such-deck.in");
    std::fs::write(&case, missing.replace("\"strain\"", "\"strain_current\"")).unwrap();
    let (ok, stdout, stderr) = calibrate(&case, &dir.join("out"));
    assert!(!ok && !stdout.contains("eval "), "{stdout}");
    assert!(
        stderr.contains("bad.toml: deck = 'no-such-deck.in': No such file"),
        "{stderr}"
    );
    // A target beyond the runs' largest strain: the first evaluations fail, the search stops
    // with the reason instead of running on.
    let _heavy = HEAVY.lock().unwrap_or_else(|e| e.into_inner());
    let far = point
        .replace("\"strain\"", "\"strain_current\"")
        .replace("0.35", "0.5");
    std::fs::write(&case, case_text(&far, "")).unwrap();
    let (ok, stdout, stderr) = calibrate(&case, &dir.join("out"));
    assert!(!ok);
    assert_eq!(
        stdout.lines().filter(|l| l.starts_with("eval ")).count(),
        2,
        "{stdout}"
    );
    assert!(
        stderr.contains("every first evaluation failed")
            && stderr.contains("strain_current = 0.5 is outside the run's loading branch"),
        "{stderr}"
    );
}
