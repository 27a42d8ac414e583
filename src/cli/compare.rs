//! `mcdem compare A B`: two curves on a common grid, loading and unloading separately.

use std::path::PathBuf;

use clap::Args;

use crate::analysis::compare::{compare_curves, Metrics};
use crate::analysis::curve::Table;
use crate::plot::labels::{axis_label, default_scale};
use crate::plot::{self, Figure, Series};

/// Arguments of `mcdem compare`.
#[derive(Args, Debug)]
pub struct CompareArgs {
    /// Reference curve file (CSV with a header row, LIGGGHTS fix ave/time or print output)
    pub reference: PathBuf,
    /// Curve compared with the reference
    pub other: PathBuf,
    /// x column, by name or 1-based number
    #[arg(long, default_value = "strain")]
    pub x: String,
    /// y column, by name or 1-based number
    #[arg(long, default_value = "stress")]
    pub y: String,
    /// x column in the second file when it is named differently (default: --x)
    #[arg(long)]
    pub x2: Option<String>,
    /// y column in the second file when it is named differently (default: --y)
    #[arg(long)]
    pub y2: Option<String>,
    /// Points of the common grid per branch (2 to 1000000)
    #[arg(long, default_value_t = 200)]
    pub points: usize,
    /// Overlay both curves in this .png or .svg file
    #[arg(long)]
    pub plot: Option<PathBuf>,
}

fn print_branch(name: &str, m: &Metrics) {
    println!(
        "{name:<10} R2 = {:.6}  RMSE = {:.6e}  max |diff| = {:.6e} at x = {:.6e}  max rel = {:.4e} at x = {:.6e}  ({} points on [{:.6e}, {:.6e}])",
        m.r_squared, m.rmse, m.max_abs.0, m.max_abs.1, m.max_rel.0, m.max_rel.1, m.points, m.x_range.0, m.x_range.1
    );
}

/// The largest `--points`: a finer grid than this resolves nothing a table file holds.
pub const MAX_POINTS: usize = 1_000_000;

/// Run `mcdem compare`.
pub fn run(args: &CompareArgs) -> Result<(), String> {
    if !(2..=MAX_POINTS).contains(&args.points) {
        return Err(format!(
            "--points {} is out of range: allowed 2..={MAX_POINTS}",
            args.points
        ));
    }
    let ra = args.reference.display().to_string();
    let rb = args.other.display().to_string();
    let a = Table::load(&args.reference)?.curve(&args.x, &args.y, &ra)?;
    let b = Table::load(&args.other)?.curve(
        args.x2.as_deref().unwrap_or(&args.x),
        args.y2.as_deref().unwrap_or(&args.y),
        &rb,
    )?;
    let (loading, unloading) =
        compare_curves(&a, &b, args.points).map_err(|e| format!("{ra} against {rb}: {e}"))?;
    println!("reference: {ra}\ncompared:  {rb}");
    print_branch("loading", &loading);
    match &unloading {
        Some(m) => print_branch("unloading", m),
        None => println!("unloading  (none: a curve has no unloading branch)"),
    }
    if let Some(path) = &args.plot {
        let run = |p: &std::path::Path| {
            p.file_stem().map_or(p.display().to_string(), |s| {
                s.to_string_lossy().into_owned()
            })
        };
        let (sx, sy) = (default_scale(&args.x), default_scale(&args.y));
        let scaled = |c: &crate::analysis::curve::Curve| -> Vec<(f64, f64)> {
            c.x.iter()
                .zip(&c.y)
                .map(|(x, y)| (x * sx, y * sy))
                .collect()
        };
        let fig = Figure {
            title: format!("{} against {}", run(&args.other), run(&args.reference)),
            x_label: axis_label(&args.x, sx),
            y_label: axis_label(&args.y, sy),
            series: vec![
                Series {
                    label: format!("{} (reference)", run(&args.reference)),
                    points: scaled(&a),
                },
                Series {
                    label: run(&args.other),
                    points: scaled(&b),
                },
            ],
        };
        plot::save(&fig, path)?;
    }
    Ok(())
}
