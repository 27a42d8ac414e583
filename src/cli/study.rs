//! `mcdem study speed-error CASE.toml --out DIR`: the work–precision study of a deck's levers
//! (mcdem::study, docs/speed-error.md).

use std::path::PathBuf;

use clap::{Args, Subcommand};

use crate::study::case::Case;
use crate::study::report::fastest_within_goal;
use crate::study::speed_error::{study, Options};

/// Arguments of `mcdem study`.
#[derive(Args, Debug)]
pub struct StudyArgs {
    /// The study to run.
    #[command(subcommand)]
    pub kind: StudyKind,
}

/// The studies.
#[derive(Subcommand, Debug)]
pub enum StudyKind {
    /// Time every setting of a case's levers (time step, plate speed, mass scaling, …) and
    /// compare its stress–strain curve with the reference setting's: report.csv, report.md,
    /// work-precision.png
    SpeedError {
        /// Case file (TOML): deck, fixed vars, reference, baseline, [[setting]]s and/or [grid]
        case: PathBuf,
        /// Output folder; finished runs in DIR/runs/ are reused when their command is the same
        #[arg(long)]
        out: PathBuf,
        /// Runs at a time, 1 to 64 (each one thread of its own with the case's `threads = 1`)
        #[arg(long, default_value_t = 1, value_parser = clap::value_parser!(u16).range(1..=64))]
        jobs: u16,
    },
}

/// Run `mcdem study`.
pub fn run(args: &StudyArgs) -> Result<(), String> {
    match &args.kind {
        StudyKind::SpeedError { case, out, jobs } => {
            let case = Case::load(case)?;
            let rows = study(
                &case,
                &Options {
                    out: out.clone(),
                    exe: None,
                    jobs: usize::from(*jobs),
                },
            )?;
            match fastest_within_goal(&case, &rows) {
                Some(r) => println!(
                    "study: fastest within the goal: {} (CPU {:.2} s, {:.3} of {}'s); report in {}",
                    r.setting,
                    r.time_s(),
                    r.cpu_ratio,
                    case.baseline,
                    out.join("report.md").display()
                ),
                None => println!(
                    "study: no setting within the goal; report in {}",
                    out.join("report.md").display()
                ),
            }
            Ok(())
        }
    }
}
