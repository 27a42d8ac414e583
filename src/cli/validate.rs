//! `mcdem validate CASE.toml...`: each case's deck in both engines (LIGGGHTS through the plugin,
//! serially and on more MPI ranks), curves compared, timings collected, a report written.

use std::path::PathBuf;

use clap::Args;

use crate::analysis::validate::{csv_report, markdown_report, run_case, Case, Engines};
use crate::output::AtomicFile;

/// Arguments of `mcdem validate`.
#[derive(Args, Debug)]
pub struct ValidateArgs {
    /// Case files (TOML: deck, output, columns, engines, ranks, tolerance; see tests/cases/)
    #[arg(required = true)]
    pub cases: Vec<PathBuf>,
    /// Results folder: report.md, report.csv and every run's outputs
    #[arg(long, default_value = "results/validation")]
    pub out: PathBuf,
    /// The LIGGGHTS launcher with the plugin
    #[arg(long, default_value = "liggghts-plugin/build/liggghts-mcdem")]
    pub liggghts: PathBuf,
    /// Store mcdem's outputs as the cases' references instead of comparing with them
    #[arg(long)]
    pub bless: bool,
}

/// Run `mcdem validate`; an error (non-zero exit) also when a case misses its tolerance.
pub fn run(args: &ValidateArgs) -> Result<(), String> {
    let engines = Engines {
        mcdem: std::env::current_exe()
            .map_err(|e| format!("cannot find the mcdem executable: {e}"))?,
        // A folder is no launcher (it would fail later with "Permission denied").
        liggghts: args.liggghts.is_file().then(|| {
            args.liggghts
                .canonicalize()
                .unwrap_or(args.liggghts.clone())
        }),
        // Ranks yield the core while they wait for messages: on a busy machine busy-polling
        // ranks are much slower (a 2-rank compaction test: 14 s against 9 s).
        mpirun: "mpirun --allow-run-as-root --mca mpi_yield_when_idle 1 -np"
            .split(' ')
            .map(String::from)
            .collect(),
        require_liggghts: true,
    };
    // Every case is read (and its deck found) before the first run or folder: a bad third
    // case does not wait for the first two to run.
    for case in &args.cases {
        Case::load(case)?;
    }
    crate::output::create_folder(&args.out)
        .map_err(|e| format!("cannot create {}: {e}", args.out.display()))?;
    let mut reports = Vec::new();
    for case in &args.cases {
        let r = run_case(case, &engines, &args.out, args.bless)?;
        for c in &r.checks {
            println!(
                "{:<28} {:<48} {:>11.3e} (limit {:.3e}) {}",
                r.name,
                c.what,
                c.value,
                c.limit,
                if c.pass { "pass" } else { "FAIL" }
            );
        }
        reports.push(r);
    }
    for (name, text) in [
        ("report.md", markdown_report(&reports)),
        ("report.csv", csv_report(&reports)),
    ] {
        let path = args.out.join(name);
        let mut f = AtomicFile::create(&path).map_err(|e| e.to_string())?;
        std::io::Write::write_all(&mut f, text.as_bytes()).map_err(|e| e.to_string())?;
        f.commit().map_err(|e| e.to_string())?;
    }
    println!("report: {}", args.out.join("report.md").display());
    let failed: Vec<&str> = reports
        .iter()
        .filter(|r| !r.passed())
        .map(|r| r.name.as_str())
        .collect();
    if failed.is_empty() {
        Ok(())
    } else {
        Err(format!(
            "cases missing their tolerance: {}",
            failed.join(", ")
        ))
    }
}
