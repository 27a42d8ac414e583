//! `mcdem study speed-error` on a smoke case (MCC-A 0.6 mm RVE, far too few steps to be
//! quasi-static: this checks the harness, not the physics): the report's columns, the reference
//! against itself, the baseline's time ratio, the front, a failing setting kept as a row, and
//! finished runs reused when the study is rerun.

use std::path::{Path, PathBuf};
use std::process::Command;

use mcdem::study::speed_error::COLUMNS;

/// What both smoke cases share (MCC-A 0.6 mm RVE to 30 % strain): the deck, its `[vars]` and
/// the settings `ref` and `base`.
const SMOKE_VARS: &str = r#"material = "mcc-a"
deck = "{root}/inputs/decks/compaction.in"
[vars]
root = "{root}"
material = "mcc-a"
edge = 0.6
strain = 0.3
every = 100
chunk = 100
reflect = 0
"#;

const REF_AND_BASE: &str = r#"[[setting]]
name = "ref"
vars = { dt = "1e-9", nload = 4000 }
[[setting]]
name = "base"
vars = { dt = "2e-9", nload = 2000 }
"#;

/// A smoke case: its top-level `keys`, [`SMOKE_VARS`], the settings `before`, [`REF_AND_BASE`]
/// and the tables `after`, with `{root}` the repository.
fn smoke_case(keys: &str, before: &str, after: &str) -> String {
    format!("{keys}{SMOKE_VARS}{before}{REF_AND_BASE}{after}")
        .replace("{root}", env!("CARGO_MANIFEST_DIR"))
}

/// The study of `smoke_study_report`: a finer setting, the reference, the baseline, a broken
/// setting and a grid of two.
fn study_case() -> String {
    smoke_case(
        "case = \"smoke\"\nreference = \"ref\"\nbaseline = \"base\"\ncheck = \"fine\"\n",
        "[[setting]]\nname = \"fine\"\nvars = { dt = \"0.5e-9\", nload = 8000 }\n",
        r#"[[setting]]
name = "broken"
vars = { dt = "-1", nload = 2000 }
[grid]
nload = [1000, 2000]
dt = ["4e-9"]
"#,
    )
}

fn dir(name: &str) -> PathBuf {
    let d = Path::new(env!("CARGO_TARGET_TMPDIR")).join(name);
    let _ = std::fs::remove_dir_all(&d);
    std::fs::create_dir_all(&d).unwrap();
    d
}

fn study(d: &Path) -> String {
    study_jobs(d, 1)
}

/// `mcdem study speed-error case.toml --out out` in `d`, with the options `extra`.
fn run_study(d: &Path, extra: &[&str]) -> std::process::Output {
    Command::new(env!("CARGO_BIN_EXE_mcdem"))
        .current_dir(d)
        .args(["study", "speed-error", "case.toml", "--out", "out"])
        .args(extra)
        .output()
        .unwrap()
}

/// The study with `--jobs jobs` (runs at a time).
fn study_jobs(d: &Path, jobs: usize) -> String {
    let out = run_study(d, &["--jobs", &jobs.to_string()]);
    let stdout = String::from_utf8_lossy(&out.stdout).into_owned();
    assert!(
        out.status.success(),
        "{stdout}{}",
        String::from_utf8_lossy(&out.stderr)
    );
    stdout
}

#[test]
fn smoke_study_report() {
    let d = dir("study-smoke");
    std::fs::write(d.join("case.toml"), study_case()).unwrap();
    let first = study(&d);
    assert!(
        first.contains("study 4/6: broken") && first.contains("FAILED"),
        "{first}"
    );

    let mut r = csv::Reader::from_path(d.join("out/report.csv")).unwrap();
    assert_eq!(r.headers().unwrap().iter().collect::<Vec<_>>(), COLUMNS);
    let rows: Vec<csv::StringRecord> = r.records().map(|x| x.unwrap()).collect();
    assert_eq!(rows.len(), 6);
    let col = |name: &str| COLUMNS.iter().position(|c| *c == name).unwrap();
    let get = |row: &csv::StringRecord, name: &str| row[col(name)].parse::<f64>().unwrap();
    let by = |s: &str| rows.iter().find(|r| &r[col("setting")] == s).unwrap();
    // The reference against itself: no error; the baseline is the unit of time.
    let reference = by("ref");
    assert_eq!(get(reference, "r2_loading"), 1.0);
    assert_eq!(get(reference, "max_rel_err"), 0.0);
    assert_eq!(get(reference, "peak_rel_err"), 0.0);
    assert_eq!(get(by("base"), "time_ratio"), 1.0);
    // A coarser setting differs from the reference.
    let coarse = by("dt=4e-9,nload=1000");
    assert!(get(coarse, "max_rel_err") > 1e-4);
    assert!(get(coarse, "r2_loading") < 1.0);
    // The failed run is a row with its reason, off the front.
    let broken = by("broken");
    assert!(get(broken, "max_rel_err").is_nan());
    assert!(
        broken[col("note")].contains("the run failed"),
        "{:?}",
        broken
    );
    assert_eq!(&broken[col("front")], "no");
    // Front: no other (non-reference) row is both faster (CPU time, as the front counts it:
    // the wall time under load orders the rows otherwise) and more accurate.
    let pts: Vec<(f64, f64, bool)> = rows
        .iter()
        .filter(|r| &r[col("setting")] != "ref")
        .map(|r| {
            (
                get(r, "cpu_s"),
                get(r, "max_rel_err"),
                &r[col("front")] == "yes",
            )
        })
        .collect();
    for &(t, e, front) in &pts {
        if !e.is_finite() {
            continue;
        }
        let beaten = pts
            .iter()
            .any(|&(t2, e2, _)| t2 <= t && e2 <= e && (t2 < t || e2 < e));
        assert_eq!(front, !beaten, "{t} {e}");
    }
    let page = std::fs::read_to_string(d.join("out/report.md")).unwrap();
    assert!(page.contains("The reference's convergence"), "{page}");
    assert!(d.join("out/work-precision.png").is_file());

    // A rerun reuses every finished run (same commands) and writes the same table.
    let again = study(&d);
    assert_eq!(again.matches("(reused)").count(), 5, "{again}");
}

#[test]
fn the_repository_study_cases_parse() {
    let root = Path::new(env!("CARGO_MANIFEST_DIR"));
    let mut n = 0;
    for entry in std::fs::read_dir(root.join("inputs/study")).unwrap() {
        let path = entry.unwrap().path();
        if path.extension().and_then(|e| e.to_str()) != Some("toml") {
            continue;
        }
        let case = mcdem::study::case::Case::load(&path).unwrap();
        if let Some(e) = &case.ensemble {
            // An ensemble case: fewer settings, each run as K ≥ 2 members.
            assert!(e.values.len() >= 2, "{}", path.display());
            assert!(case.settings.len() >= 3, "{}", path.display());
        } else {
            assert!(case.settings.len() >= 10, "{}", path.display());
            assert!(
                case.check.is_some() && case.floor.is_some(),
                "{}",
                path.display()
            );
        }
        n += 1;
    }
    assert_eq!(n, 9);
}

/// A tiny ensemble: two settings, three members each that differ in `var` by 10⁻¹² (far too
/// few steps to be quasi-static: this checks the ensemble harness).
fn ensemble_case(var: &str) -> String {
    let keys =
        "case = \"ensemble-smoke\"\nreference = \"ref\"\ncheck = \"base\"\nbaseline = \"base\"\n";
    let ensemble = format!(
        "[ensemble]\nvar = \"{var}\"\nvalues = [\"1\", \"1.000000000001\", \"1.000000000002\"]\n"
    );
    smoke_case(keys, "", &ensemble)
}

#[test]
fn ensemble_members_are_different_runs_and_reported() {
    let d = dir("study-ensemble");
    std::fs::write(d.join("case.toml"), ensemble_case("escale")).unwrap();
    // Two runs at a time: the members finish in any order, each with its own CPU time.
    let first = study_jobs(&d, 2);
    assert!(first.contains("study 6/6: "), "{first}");
    for k in 1..=3 {
        assert!(first.contains(&format!("ref@m{k} ")), "{first}");
        assert!(first.contains(&format!("base@m{k} ")), "{first}");
    }
    // The members are different runs: their commands and their curves differ.
    let member =
        |k: usize| std::fs::read_to_string(d.join(format!("out/runs/ref@m{k}.csv"))).unwrap();
    assert_ne!(member(1), member(2));
    assert_ne!(member(2), member(3));
    let done = std::fs::read_to_string(d.join("out/runs/ref@m2.done")).unwrap();
    assert!(done.contains("-var escale 1.000000000001"), "{done}");

    let mut r = csv::Reader::from_path(d.join("out/ensemble.csv")).unwrap();
    let head: Vec<String> = r.headers().unwrap().iter().map(String::from).collect();
    let rows: Vec<csv::StringRecord> = r.records().map(|x| x.unwrap()).collect();
    assert_eq!(rows.len(), 2);
    let get = |row: &csv::StringRecord, name: &str| {
        row[head.iter().position(|c| c == name).unwrap()]
            .parse::<f64>()
            .unwrap()
    };
    let (reference, base) = (&rows[0], &rows[1]);
    assert_eq!(&reference[0], "ref");
    assert_eq!(get(reference, "members"), 3.0);
    // The reference against itself: no difference; its members spread (se > 0).
    assert_eq!(get(reference, "peak_rel_err"), 0.0);
    assert_eq!(get(reference, "peak_z"), 0.0);
    assert_eq!(
        &reference[head.iter().position(|c| c == "verdict").unwrap()],
        "yes"
    );
    assert!(get(reference, "peak_se_Pa") > 0.0);
    assert!(get(reference, "max_rel_se") > 0.0);
    // The coarse, fast setting differs, by a finite number of standard errors.
    assert!(get(base, "peak_rel_err") > 0.0);
    let z = get(base, "peak_z");
    assert!(z.is_finite() && z > 0.0, "{z}");
    assert_eq!(get(base, "cpu_ratio"), 1.0);
    let page = std::fs::read_to_string(d.join("out/report.md")).unwrap();
    assert!(
        page.contains("## Ensembles") && page.contains("`escale`"),
        "{page}"
    );
    assert!(
        page.contains("The reference's convergence (ensembles)**: the check `base`"),
        "{page}"
    );
    assert!(d.join("out/ensemble.png").is_file());
    // The reference's mean curve and standard error, for other engines' runs to compare with.
    let mean = std::fs::read_to_string(d.join("out/reference-mean.csv")).unwrap();
    assert!(
        mean.starts_with("strain,sigma_top_Pa,sigma_top_Pa_se\n"),
        "{mean}"
    );
    assert_eq!(mean.lines().count(), 401);
    let again = study(&d);
    assert_eq!(again.matches("(reused)").count(), 6, "{again}");
}

#[test]
fn an_ensemble_variable_the_deck_ignores_is_refused() {
    let d = dir("study-ensemble-same");
    std::fs::write(d.join("case.toml"), ensemble_case("unused_by_the_deck")).unwrap();
    let out = run_study(&d, &[]);
    let err = String::from_utf8_lossy(&out.stderr);
    assert!(!out.status.success());
    assert!(
        err.contains("members 1 and 2 gave identical curves")
            && err.contains("'unused_by_the_deck' does not change the run"),
        "{err}"
    );
}
