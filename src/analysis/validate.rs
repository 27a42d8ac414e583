//! The cross-engine harness: a case file names a deck, the output file and columns to compare,
//! the engines and rank counts, and a tolerance. [`run_case`] runs the deck in mcdem and in
//! LIGGGHTS with the plugin (serially and under MPI), compares every run with mcdem's and with
//! the stored reference output, and times both engines.
//!
//! ```toml
//! description = "two spheres, head-on load/unload/reload/pull-off"
//! deck = "../liggghts/two_particle_normal.in"   # relative to the case file
//! vars = { v = "0.005" }                        # -var NAME VALUE for both engines
//! output = "normal_force.txt"                   # the file the deck writes
//! x = "step"
//! y = ["f1x_N", "f2x_N"]
//! engines = ["mcdem", "liggghts"]
//! ranks = [1, 2]                                # LIGGGHTS rank counts
//! compare = "series"                            # row by row at equal x, or "curve" (R²)
//! tolerance = 1e-9                              # series: max|Δy| / max|y_ref|
//! # r2 = 0.99                                   # curve: loading (and unloading) R² at least
//! reference = "../reference/two_particle_normal.txt"   # stored mcdem output (optional)
//! ```
//! `deckdir` is always passed as a variable: the deck's folder, for `include` and data files;
//! `${casedir}` in a variable's value becomes the case file's folder.

use std::collections::BTreeMap;
use std::path::{Path, PathBuf};
use std::process::Command;
use std::time::Instant;

use serde::Deserialize;

use super::compare::compare_curves;
use super::curve::{Curve, Table};
use super::screen::Screen;

/// How two outputs are compared.
#[derive(Clone, Copy, Debug, Deserialize, PartialEq, Eq)]
#[serde(rename_all = "lowercase")]
pub enum CompareKind {
    /// Row by row at equal x: max |Δy| / max |y_reference| ≤ tolerance.
    Series,
    /// As curves on a common grid: loading and unloading R² ≥ r2.
    Curve,
}

/// One regression / validation case.
#[derive(Clone, Debug, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Case {
    /// One line saying what the case exercises (`description`).
    #[serde(default)]
    pub description: String,
    /// The deck (`deck`), relative to the case file (resolved by [`Case::load`]).
    pub deck: PathBuf,
    /// `-var NAME VALUE` pairs passed to both engines (`vars`); `${casedir}` becomes the case
    /// file's folder.
    #[serde(default)]
    pub vars: BTreeMap<String, String>,
    /// The file the deck writes and the runs are compared on (`output`), relative to the run
    /// folder.
    pub output: String,
    /// The column of the x (`x`), e.g. `step`.
    pub x: String,
    /// The columns compared (`y`), each against `x`.
    pub y: Vec<String>,
    /// The engines to run (`engines`): `mcdem` and/or `liggghts` (default both).
    #[serde(default = "default_engines")]
    pub engines: Vec<String>,
    /// LIGGGHTS MPI rank counts (`ranks`, default `[1]`); mcdem runs once.
    #[serde(default = "default_ranks")]
    pub ranks: Vec<u32>,
    /// Row by row or as curves (`compare = "series"|"curve"`).
    pub compare: CompareKind,
    /// `series`: the largest allowed max |Δy| / max |y_reference| (`tolerance`); required there.
    #[serde(default)]
    pub tolerance: Option<f64>,
    /// `curve`: the smallest allowed loading (and unloading) R² (`r2`); required there.
    #[serde(default)]
    pub r2: Option<f64>,
    /// A stored output of the first engine to compare with (`reference`); `--bless` rewrites it.
    #[serde(default)]
    pub reference: Option<PathBuf>,
    /// Extra decks/runs that must give the same output as this one (e.g. a deck split into
    /// several `run` segments): compared with the same rule.
    #[serde(default)]
    pub same_as: Vec<PathBuf>,
}

fn default_engines() -> Vec<String> {
    vec!["mcdem".into(), "liggghts".into()]
}
/// The most LIGGGHTS MPI ranks a case may ask for.
pub const MAX_RANKS: u32 = 256;

fn default_ranks() -> Vec<u32> {
    vec![1]
}

impl Case {
    /// Read a case file; relative paths in it are resolved against its folder.
    pub fn load(path: &Path) -> Result<Case, String> {
        let text = std::fs::read_to_string(path)
            .map_err(|e| format!("cannot read case {}: {e}", path.display()))?;
        let mut case: Case =
            toml::from_str(&text).map_err(|e| format!("{}: {e}", path.display()))?;
        // (the folder of a bare file name is "", which does not canonicalize)
        let base = match path.parent() {
            Some(p) if !p.as_os_str().is_empty() => p,
            _ => Path::new("."),
        };
        // `${casedir}` in a variable's value is the case file's folder (absolute), so that a
        // deck can find files independently of the run folder.
        let casedir = base
            .canonicalize()
            .map_err(|e| format!("{}: {e}", path.display()))?;
        for v in case.vars.values_mut() {
            *v = v.replace("${casedir}", &casedir.display().to_string());
        }
        case.deck = base.join(&case.deck);
        crate::study::case::check_deck(path, &case.deck)?;
        case.reference = case.reference.map(|r| base.join(r));
        case.same_as = case.same_as.iter().map(|d| base.join(d)).collect();
        match case.compare {
            CompareKind::Series if case.tolerance.is_none() => {
                return Err(format!(
                    "{}: compare = \"series\" needs a tolerance",
                    path.display()
                ))
            }
            CompareKind::Curve if case.r2.is_none() => {
                return Err(format!("{}: compare = \"curve\" needs r2", path.display()))
            }
            _ => {}
        }
        for e in &case.engines {
            if e != "mcdem" && e != "liggghts" {
                return Err(format!(
                    "{}: unknown engine '{e}' (allowed: mcdem, liggghts)",
                    path.display()
                ));
            }
        }
        // Checked before any run: a bad value would otherwise show only after the engines ran
        // (or start an MPI job of that many ranks).
        let bad = |what: String| Err(format!("{}: {what}", path.display()));
        if case.engines.is_empty() && case.same_as.is_empty() {
            return bad("engines = []: the case runs no engine (allowed: mcdem, liggghts)".into());
        }
        if case.y.is_empty() {
            return bad("y = []: name at least one column to compare".into());
        }
        if let Some(r) = case.ranks.iter().find(|r| !(1..=MAX_RANKS).contains(*r)) {
            return bad(format!(
                "ranks: {r} is out of range: allowed 1..={MAX_RANKS}"
            ));
        }
        if let Some(t) = case.tolerance.filter(|t| !(t.is_finite() && *t >= 0.0)) {
            return bad(format!("tolerance = {t} is out of range: allowed >= 0"));
        }
        if let Some(r) = case.r2.filter(|r| !(*r > 0.0 && *r <= 1.0)) {
            return bad(format!("r2 = {r} is out of range: allowed (0, 1]"));
        }
        Ok(case)
    }
}

/// Where the engines are.
#[derive(Clone, Debug)]
pub struct Engines {
    /// The `mcdem` executable.
    pub mcdem: PathBuf,
    /// The LIGGGHTS launcher with the plugin (`liggghts-plugin/build/liggghts-mcdem`), if built.
    pub liggghts: Option<PathBuf>,
    /// `mpirun` arguments before the rank count.
    pub mpirun: Vec<String>,
    /// Without LIGGGHTS, fail (true) or run only the mcdem parts of the cases (false).
    pub require_liggghts: bool,
}

/// One run of a case.
#[derive(Clone, Debug)]
pub struct RunResult {
    /// "mcdem", "liggghts 1 rank", …
    pub label: String,
    /// The output file, read back.
    pub table: Table,
    /// Wall-clock time of the run, s.
    pub wall_seconds: f64,
    /// Nanoseconds per particle-step as the engine reports it (sum of its loops), if found.
    pub ns_per_particle_step: Option<f64>,
    /// The command line that made it.
    pub command: String,
}

/// The comparison of one run with the base run or the reference.
#[derive(Clone, Debug)]
pub struct Check {
    /// Which two runs were compared, e.g. "liggghts 2 ranks vs mcdem".
    pub what: String,
    /// Series: the largest relative difference; curve: the smallest R².
    pub value: f64,
    /// The tolerance (series) or the required R² (curve) the value is held to.
    pub limit: f64,
    /// The value is within the limit.
    pub pass: bool,
}

/// Everything a case produced.
#[derive(Clone, Debug)]
pub struct CaseReport {
    /// The case file's name without its extension.
    pub name: String,
    /// The case's description.
    pub description: String,
    /// Every run made (the `same_as` decks last); the first (the first engine, one rank) is the
    /// base of the comparisons.
    pub runs: Vec<RunResult>,
    /// Every run against the base, LIGGGHTS on more ranks against LIGGGHTS serial, and the first
    /// run against the stored reference.
    pub checks: Vec<Check>,
}

impl CaseReport {
    /// Every check passed.
    pub fn passed(&self) -> bool {
        self.checks.iter().all(|c| c.pass)
    }
}

/// ns per particle-step of the runs' loops: the `Loop time of T on P procs for N steps with M
/// atoms` lines that both engines print, ΣT / Σ(N·M), so that the two figures time the same
/// thing (the steps, not the set-up). An mcdem screen without those lines falls back to its
/// closing summary's figure (wall time in runs, set-up included).
fn parse_ns(screen: &str) -> Option<f64> {
    let mut total = 0.0;
    let mut work = 0.0;
    for line in screen.lines().filter(|l| l.starts_with("Loop time of")) {
        let w: Vec<&str> = line.split_whitespace().collect();
        let number = |k: usize| w.get(k).and_then(|v| v.parse::<f64>().ok());
        // (a line of another form is skipped, not taken as the end of the figure)
        if let (Some(t), Some(n), Some(m)) = (number(3), number(8), number(11)) {
            total += t;
            work += n * m;
        }
    }
    if work > 0.0 {
        return Some(total / work * 1e9);
    }
    // mcdem: "… 115.3 ns per particle-step …" in its closing summary (the last such line).
    let line = screen
        .lines()
        .rev()
        .find(|l| l.starts_with("mcdem run:") && l.contains("ns per particle-step"))?;
    let before = line.split(" ns per particle-step").next()?;
    before.rsplit([' ', '(']).next()?.parse().ok()
}

/// `command` with the folder `mcdem validate` runs in written as `$ROOT`, so that a report
/// names no folder of the machine that made it.
fn portable_command(command: &str) -> String {
    match std::env::current_dir().and_then(|d| d.canonicalize()) {
        Ok(dir) => command.replace(&format!("{}/", dir.display()), "$ROOT/"),
        Err(_) => command.to_string(),
    }
}

fn run_engine(
    engines: &Engines,
    case: &Case,
    deck: &Path,
    engine: &str,
    ranks: u32,
    dir: &Path,
) -> Result<RunResult, String> {
    std::fs::create_dir_all(dir).map_err(|e| format!("cannot create {}: {e}", dir.display()))?;
    let deck = deck
        .canonicalize()
        .map_err(|e| format!("deck {}: {e}", deck.display()))?;
    let deckdir = deck.parent().unwrap().to_path_buf();
    let mut vars: Vec<(String, String)> = vec![("deckdir".into(), deckdir.display().to_string())];
    vars.extend(case.vars.iter().map(|(k, v)| (k.clone(), v.clone())));
    let (mut cmd, label) = match engine {
        "mcdem" => {
            let mut c = Command::new(&engines.mcdem);
            c.arg("run").arg(&deck).args(["--progress", "off"]);
            (c, "mcdem".to_string())
        }
        _ => {
            let launcher = engines
                .liggghts
                .as_ref()
                .ok_or("LIGGGHTS with the plugin is not built (make -C liggghts-plugin), or --liggghts names no launcher file")?;
            let mut c = if ranks > 1 {
                let mut c = Command::new(&engines.mpirun[0]);
                c.args(&engines.mpirun[1..])
                    .arg(ranks.to_string())
                    .arg(launcher);
                c
            } else {
                Command::new(launcher)
            };
            c.arg("-in").arg(&deck).args(["-log", "log.liggghts"]);
            (
                c,
                format!("liggghts {ranks} rank{}", if ranks > 1 { "s" } else { "" }),
            )
        }
    };
    for (k, v) in &vars {
        cmd.arg("-var").arg(k).arg(v);
    }
    cmd.current_dir(dir);
    let command = portable_command(&format!("{cmd:?}").replace('"', ""));
    let start = Instant::now();
    let out = cmd.output().map_err(|e| {
        format!(
            "{label}: cannot start {}: {e}",
            cmd.get_program().to_string_lossy()
        )
    })?;
    let wall_seconds = start.elapsed().as_secs_f64();
    let screen = Screen::of(&out, &dir.join("screen.txt"));
    if screen.failed {
        let first = screen
            .first_error(|l| l.contains("ERROR") || l.contains("error"))
            .unwrap_or("");
        return Err(format!("{label} failed on {}: {first}", deck.display()));
    }
    let table = Table::load(&dir.join(&case.output))?;
    Ok(RunResult {
        label,
        table,
        wall_seconds,
        ns_per_particle_step: parse_ns(&screen.text),
        command,
    })
}

/// Compare `other` with `base` by the case's rule.
pub fn compare_tables(
    case: &Case,
    base: &Table,
    other: &Table,
    what: &str,
) -> Result<Check, String> {
    let mut worst: f64 = match case.compare {
        CompareKind::Series => 0.0,
        CompareKind::Curve => f64::INFINITY,
    };
    for y in &case.y {
        let a = base.curve(&case.x, y, "reference")?;
        let b = other.curve(&case.x, y, what)?;
        match case.compare {
            CompareKind::Series => worst = worst.max(series_difference(&a, &b)?),
            CompareKind::Curve => {
                let (l, u) = compare_curves(&a, &b, 200)?;
                worst = worst.min(l.r_squared);
                if let Some(u) = u {
                    worst = worst.min(u.r_squared);
                }
            }
        }
    }
    let (limit, pass) = match case.compare {
        CompareKind::Series => {
            let t = case.tolerance.unwrap_or(0.0);
            (t, worst <= t)
        }
        CompareKind::Curve => {
            let r = case.r2.unwrap_or(1.0);
            (r, worst >= r)
        }
    };
    Ok(Check {
        what: what.to_string(),
        value: worst,
        limit,
        pass,
    })
}

/// Largest |y_b − y_a| at equal x, relative to max |y_a|. Both must have the same x values.
pub fn series_difference(a: &Curve, b: &Curve) -> Result<f64, String> {
    if a.x.len() != b.x.len() {
        return Err(format!(
            "the series have {} and {} rows",
            a.x.len(),
            b.x.len()
        ));
    }
    let scale =
        a.y.iter()
            .fold(0.0f64, |m, v| m.max(v.abs()))
            .max(f64::MIN_POSITIVE);
    let mut worst: f64 = 0.0;
    for k in 0..a.x.len() {
        if a.x[k] != b.x[k] {
            return Err(format!("row {}: x = {} against {}", k + 1, a.x[k], b.x[k]));
        }
        worst = worst.max((b.y[k] - a.y[k]).abs() / scale);
    }
    Ok(worst)
}

/// Run one case in `work` (a scratch folder). With `bless`, the mcdem output replaces the
/// stored reference instead of being compared with it.
pub fn run_case(
    case_path: &Path,
    engines: &Engines,
    work: &Path,
    bless: bool,
) -> Result<CaseReport, String> {
    let case = Case::load(case_path)?;
    let name = case_path
        .file_stem()
        .map(|s| s.to_string_lossy().into_owned())
        .unwrap_or_default();
    let mut runs = Vec::new();
    let mut checks = Vec::new();
    let dir = work.join(&name);
    for engine in &case.engines {
        if engine == "liggghts" && engines.liggghts.is_none() && !engines.require_liggghts {
            eprintln!("{name}: LIGGGHTS with the plugin is not built; its runs are skipped");
            continue;
        }
        let ranks: Vec<u32> = if engine == "mcdem" {
            vec![1]
        } else {
            case.ranks.clone()
        };
        for r in ranks {
            let sub = dir.join(format!("{engine}-{r}"));
            runs.push(run_engine(engines, &case, &case.deck, engine, r, &sub)?);
        }
    }
    for (k, extra) in case.same_as.iter().enumerate() {
        let sub = dir.join(format!("same-as-{k}"));
        let mut r = run_engine(engines, &case, extra, "mcdem", 1, &sub)?;
        r.label = format!("mcdem {}", extra.file_name().unwrap().to_string_lossy());
        runs.push(r);
    }
    let base = runs.first().ok_or("the case runs no engine")?.table.clone();
    for r in runs.iter().skip(1) {
        checks.push(compare_tables(
            &case,
            &base,
            &r.table,
            &format!("{} vs {}", r.label, runs[0].label),
        )?);
    }
    // LIGGGHTS serial against LIGGGHTS on more ranks.
    let lig: Vec<&RunResult> = runs
        .iter()
        .filter(|r| r.label.starts_with("liggghts"))
        .collect();
    for r in lig.iter().skip(1) {
        checks.push(compare_tables(
            &case,
            &lig[0].table,
            &r.table,
            &format!("{} vs {}", r.label, lig[0].label),
        )?);
    }
    if let Some(reference) = &case.reference {
        let mine = dir
            .join(format!("{}-1", case.engines[0]))
            .join(&case.output);
        if bless {
            std::fs::copy(&mine, reference)
                .map_err(|e| format!("cannot store reference {}: {e}", reference.display()))?;
        } else {
            let stored = Table::load(reference)?;
            checks.push(compare_tables(
                &case,
                &stored,
                &runs[0].table,
                &format!("{} vs stored reference", runs[0].label),
            )?);
        }
    }
    Ok(CaseReport {
        name,
        description: case.description,
        runs,
        checks,
    })
}

/// A Markdown report of several cases.
pub fn markdown_report(reports: &[CaseReport]) -> String {
    let mut s = String::from("# mcdem validation report\n\n");
    let checks = reports.iter().flat_map(|r| {
        r.checks.iter().map(|c| {
            [
                r.name.clone(),
                c.what.clone(),
                format!("{:.3e}", c.value),
                format!("{:.3e}", c.limit),
                if c.pass { "pass" } else { "**FAIL**" }.into(),
            ]
        })
    });
    s.push_str(&markdown_table(
        &["case", "check", "value", "limit", "result"],
        checks,
    ));
    s.push_str("\n## Runs and speed (same machine, same session)\n\n");
    let runs = reports.iter().flat_map(|r| {
        r.runs.iter().map(|run| {
            [
                r.name.clone(),
                run.label.clone(),
                format!("{:.3}", run.wall_seconds),
                run.ns_per_particle_step
                    .map_or("–".into(), |v| format!("{v:.1}")),
                format!("`{}`", run.command),
            ]
        })
    });
    s.push_str(&markdown_table(
        &[
            "case",
            "run",
            "wall time (s)",
            "ns per particle-step",
            "command",
        ],
        runs,
    ));
    s.push_str(
        "\n`$ROOT` is the folder `mcdem validate` ran in; each command runs in its run folder.\n",
    );
    s
}

/// A Markdown table: the header row, the separator, one row per item of `rows`.
fn markdown_table<const N: usize>(
    header: &[&str; N],
    rows: impl Iterator<Item = [String; N]>,
) -> String {
    let mut s = format!("| {} |\n|{}\n", header.join(" | "), "---|".repeat(N));
    for row in rows {
        s.push_str(&format!("| {} |\n", row.join(" | ")));
    }
    s
}

/// The same results as CSV rows: case, check, value, limit, pass.
pub fn csv_report(reports: &[CaseReport]) -> String {
    let mut s = String::from("case,check,value,limit,pass\n");
    for r in reports {
        for c in &r.checks {
            s.push_str(&format!(
                "{},{},{:e},{:e},{}\n",
                r.name, c.what, c.value, c.limit, c.pass
            ));
        }
    }
    s
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Values no run can satisfy are refused when the case is read, before any engine runs.
    #[test]
    fn bad_case_values_are_refused_at_load() {
        let dir = std::env::temp_dir().join(format!("mcdem-validate-case-{}", std::process::id()));
        std::fs::create_dir_all(&dir).unwrap();
        let path = dir.join("c.toml");
        let good = "deck = \"d.in\"\noutput = \"o.txt\"\nx = \"step\"\ny = [\"f\"]\nengines = [\"mcdem\", \"liggghts\"]\nranks = [1, 2]\ncompare = \"series\"\ntolerance = 1e-9\n";
        std::fs::write(&path, good).unwrap();
        std::fs::write(dir.join("d.in"), "units si\n").unwrap();
        assert!(Case::load(&path).is_ok());
        for (from, to, says) in [
            (
                "ranks = [1, 2]",
                "ranks = [0]",
                "ranks: 0 is out of range: allowed 1..=256",
            ),
            (
                "ranks = [1, 2]",
                "ranks = [1, 100000]",
                "ranks: 100000 is out of range",
            ),
            (
                "tolerance = 1e-9",
                "tolerance = nan",
                "tolerance = NaN is out of range",
            ),
            (
                "tolerance = 1e-9",
                "tolerance = -1",
                "tolerance = -1 is out of range",
            ),
            ("y = [\"f\"]", "y = []", "y = []"),
            (
                "engines = [\"mcdem\", \"liggghts\"]",
                "engines = []",
                "runs no engine",
            ),
            (
                "compare = \"series\"\ntolerance = 1e-9",
                "compare = \"curve\"\nr2 = 2",
                "r2 = 2 is out of range: allowed (0, 1]",
            ),
            ("deck = \"d.in\"", "deck = \"e.in\"", "e.in': No such file"),
        ] {
            std::fs::write(&path, good.replace(from, to)).unwrap();
            let e = Case::load(&path).unwrap_err();
            assert!(e.contains("c.toml: ") && e.contains(says), "{to}: {e}");
        }
        let _ = std::fs::remove_dir_all(&dir);
    }

    #[test]
    fn commands_name_no_folder_of_the_machine() {
        let here = std::env::current_dir().unwrap().canonicalize().unwrap();
        let c = format!(
            "cd out && {0}/target/release/mcdem run {0}/inputs/a.in",
            here.display()
        );
        assert_eq!(
            portable_command(&c),
            "cd out && $ROOT/target/release/mcdem run $ROOT/inputs/a.in"
        );
    }

    #[test]
    fn markdown_report_text() {
        let run = |label: &str, ns| RunResult {
            label: label.into(),
            table: Table {
                columns: vec![],
                rows: vec![],
            },
            wall_seconds: 1.5,
            ns_per_particle_step: ns,
            command: "mcdem run a.in".into(),
        };
        let check = |pass| Check {
            what: "liggghts vs mcdem".into(),
            value: 1e-3,
            limit: 2e-3,
            pass,
        };
        let r = CaseReport {
            name: "a".into(),
            description: String::new(),
            runs: vec![run("mcdem", Some(12.34)), run("liggghts", None)],
            checks: vec![check(true), check(false)],
        };
        assert_eq!(
            markdown_report(&[r]),
            "# mcdem validation report\n\n\
             | case | check | value | limit | result |\n|---|---|---|---|---|\n\
             | a | liggghts vs mcdem | 1.000e-3 | 2.000e-3 | pass |\n\
             | a | liggghts vs mcdem | 1.000e-3 | 2.000e-3 | **FAIL** |\n\
             \n## Runs and speed (same machine, same session)\n\n\
             | case | run | wall time (s) | ns per particle-step | command |\n|---|---|---|---|---|\n\
             | a | mcdem | 1.500 | 12.3 | `mcdem run a.in` |\n\
             | a | liggghts | 1.500 | – | `mcdem run a.in` |\n\
             \n`$ROOT` is the folder `mcdem validate` ran in; each command runs in its run folder.\n"
        );
    }

    #[test]
    fn speed_lines_of_both_engines() {
        let m = "thermo\nmcdem run: 4 runs, 141000 steps, 2 particles, wall time 0.033 s (0.033 s in runs), 115.3 ns per particle-step, 4 neighbour rebuilds\n";
        assert_eq!(parse_ns(m), Some(115.3));
        let l = "Loop time of 2 on 1 procs for 1000 steps with 100 atoms\nLoop time of 2 on 1 procs for 1000 steps with 100 atoms\n";
        assert!((parse_ns(l).unwrap() - 20_000.0).abs() < 1e-9);
        // mcdem's own Loop time lines win over its summary (which includes the set-up)
        let both = format!("Loop time of 0.5 on 1 procs for 1000 steps with 100 atoms (5000 ns per particle-step)\n{m}");
        assert!((parse_ns(&both).unwrap() - 5000.0).abs() < 1e-9);
        // a Loop time line of another form does not hide the others
        let odd = format!("Loop time of ? on 1 procs\n{l}");
        assert!((parse_ns(&odd).unwrap() - 20_000.0).abs() < 1e-9);
    }

    #[test]
    fn series_difference_is_relative_to_the_reference_range() {
        let a = Curve {
            x: vec![0.0, 1.0, 2.0],
            y: vec![0.0, 2.0, -4.0],
        };
        let b = Curve {
            x: vec![0.0, 1.0, 2.0],
            y: vec![0.0, 2.0, -3.0],
        };
        assert_eq!(series_difference(&a, &b).unwrap(), 0.25);
        let c = Curve {
            x: vec![0.0, 1.0],
            y: vec![0.0, 1.0],
        };
        assert!(series_difference(&a, &c).is_err());
    }
}
