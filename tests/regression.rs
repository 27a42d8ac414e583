//! The regression suite: every case in tests/cases/*.toml, run by the same driver as
//! `mcdem validate` (src/analysis/validate.rs): mcdem against LIGGGHTS with the plugin (1 and 2
//! MPI ranks where the case says so) and against the stored reference output.
//!
//! Regenerate the stored references (tests/reference/) after an intended change of results:
//! `MCDEM_BLESS=1 cargo test --release --test regression`.
//! LIGGGHTS runs need the plugin built (`make -C liggghts-plugin`); without it they are skipped
//! unless MCDEM_REQUIRE_LIGGGHTS=1 (as in tests/run-all.sh and CI).

use std::path::{Path, PathBuf};

use mcdem::analysis::validate::{markdown_report, run_case, Engines};

#[test]
fn regression_cases() {
    let root = Path::new(env!("CARGO_MANIFEST_DIR"));
    let launcher = std::env::var_os("MCDEM_LIGGGHTS")
        .map(PathBuf::from)
        .unwrap_or_else(|| root.join("liggghts-plugin/build/liggghts-mcdem"));
    let engines = Engines {
        mcdem: PathBuf::from(env!("CARGO_BIN_EXE_mcdem")),
        liggghts: launcher.exists().then_some(launcher),
        // Ranks yield the core while they wait for messages: on a busy machine busy-polling
        // ranks are much slower (a 2-rank compaction test: 14 s against 9 s).
        mpirun: "mpirun --allow-run-as-root --mca mpi_yield_when_idle 1 -np"
            .split(' ')
            .map(String::from)
            .collect(),
        require_liggghts: std::env::var("MCDEM_REQUIRE_LIGGGHTS").as_deref() == Ok("1"),
    };
    let bless = std::env::var_os("MCDEM_BLESS").is_some();
    let work = std::env::temp_dir().join(format!("mcdem-regression-{}", std::process::id()));
    let mut cases: Vec<PathBuf> = std::fs::read_dir(root.join("tests/cases"))
        .unwrap()
        .map(|e| e.unwrap().path())
        .filter(|p| p.extension().is_some_and(|e| e == "toml"))
        .collect();
    cases.sort();
    assert!(!cases.is_empty(), "no cases in tests/cases");
    let mut reports = Vec::new();
    for case in &cases {
        let r = run_case(case, &engines, &work, bless)
            .unwrap_or_else(|e| panic!("{}: {e}", case.display()));
        assert!(
            !r.checks.is_empty() || bless,
            "{}: nothing was compared",
            case.display()
        );
        reports.push(r);
    }
    let report = markdown_report(&reports);
    println!("{report}");
    let failed: Vec<String> = reports
        .iter()
        .flat_map(|r| {
            r.checks.iter().filter(|c| !c.pass).map(move |c| {
                format!(
                    "{}: {} = {:e} (limit {:e})",
                    r.name, c.what, c.value, c.limit
                )
            })
        })
        .collect();
    assert!(
        failed.is_empty(),
        "cases missing their tolerance:\n{}",
        failed.join("\n")
    );
    let _ = std::fs::remove_dir_all(&work);
}
