//! `mcdem plot FILE... --out PLOT`: overlay curves (stress–strain loops: loading and unloading)
//! from table files — mcdem's CSV (`--compaction-csv`), LIGGGHTS `fix print` or `fix ave/time`
//! output — into a PNG or SVG, and print per curve its peak, its end point and, with `--at`,
//! its loading-branch values at given x next to those of the first curve.

use std::path::PathBuf;

use clap::Args;

use crate::analysis::curve::{Curve, Table};
use crate::plot::labels::{axis_label, default_scale, value_unit};
use crate::plot::ticks::number;
use crate::plot::{self, Figure, Series, Style};

/// Arguments of `mcdem plot`.
#[derive(Args, Debug)]
pub struct PlotArgs {
    /// Table files, one curve each (CSV with a header row, LIGGGHTS fix print or ave/time)
    #[arg(required = true)]
    pub files: Vec<PathBuf>,
    /// Output plot (.png or .svg)
    #[arg(long, short)]
    pub out: PathBuf,
    /// x column, by name or 1-based number; once for all files or once per file
    #[arg(long, default_value = "strain")]
    pub x: Vec<String>,
    /// y column, by name or 1-based number; once for all files or once per file
    #[arg(long, default_value = "sigma_top_Pa")]
    pub y: Vec<String>,
    /// Legend label of each file, in order (default: the run's name, i.e. the file name without
    /// extension, and the column when the curves plot different columns)
    #[arg(long)]
    pub label: Vec<String>,
    /// Factor applied to x (e.g. 100 for percent; default: stresses in MPa, all else as written)
    #[arg(long)]
    pub x_scale: Option<f64>,
    /// Factor applied to y (e.g. 1e-6 for Pa → MPa; default: stresses in MPa, all else as
    /// written)
    #[arg(long)]
    pub y_scale: Option<f64>,
    /// x-axis label (default: the column's description and plotted unit)
    #[arg(long)]
    pub x_label: Option<String>,
    /// y-axis label (default: the column's description and plotted unit)
    #[arg(long)]
    pub y_label: Option<String>,
    /// Plot title
    #[arg(long, default_value = "")]
    pub title: String,
    /// Logarithmic y axis (points with y ≤ 0 are not drawn)
    #[arg(long)]
    pub log_y: bool,
    /// Palette index per curve, comma-separated (curves of one colour: same run family)
    #[arg(long, value_delimiter = ',')]
    pub colors: Vec<usize>,
    /// 1-based numbers of the curves drawn dashed, comma-separated
    #[arg(long, value_delimiter = ',')]
    pub dashed: Vec<usize>,
    /// Image size WIDTHxHEIGHT in pixels
    #[arg(long, default_value = "960x640")]
    pub size: String,
    /// Print the loading-branch y of every curve at these x (scaled units), comma-separated,
    /// with the ratio to the first curve
    #[arg(long, value_delimiter = ',')]
    pub at: Vec<f64>,
}

fn parse_size(s: &str) -> Result<(u32, u32), String> {
    let (w, h) = s
        .split_once('x')
        .ok_or_else(|| format!("--size {s}: expected WIDTHxHEIGHT"))?;
    let p = |v: &str| {
        v.trim()
            .parse::<u32>()
            .ok()
            .filter(|n| (100..=4000).contains(n))
            .ok_or_else(|| format!("--size {s}: sizes are integers in 100..4000"))
    };
    Ok((p(w)?, p(h)?))
}

/// Largest y and the x where it occurs.
fn peak(c: &Curve) -> (f64, f64) {
    (0..c.y.len())
        .max_by(|&a, &b| c.y[a].total_cmp(&c.y[b]))
        .map_or((f64::NAN, f64::NAN), |k| (c.y[k], c.x[k]))
}

/// The column of file `k` from a list given once or once per file.
fn per_file<'a>(list: &'a [String], k: usize, files: usize, what: &str) -> Result<&'a str, String> {
    match list.len() {
        1 => Ok(&list[0]),
        n if n == files => Ok(&list[k]),
        n => Err(format!(
            "{n} --{what} for {files} files: give one for all files or one per file"
        )),
    }
}

/// Run `mcdem plot`.
pub fn run(args: &PlotArgs) -> Result<(), String> {
    let nf = args.files.len();
    if !args.label.is_empty() && args.label.len() != args.files.len() {
        return Err(format!(
            "{} --label for {} files: give one per file or none",
            args.label.len(),
            args.files.len()
        ));
    }
    if let Some(&k) = args
        .dashed
        .iter()
        .find(|&&k| k == 0 || k > args.files.len())
    {
        return Err(format!(
            "--dashed {k}: curves are numbered 1..{}",
            args.files.len()
        ));
    }
    let size = parse_size(&args.size)?;
    if let Some(x) = args.at.iter().find(|x| !x.is_finite()) {
        return Err(format!("--at {x}: the positions must be finite numbers"));
    }
    let x_scale = args.x_scale.unwrap_or_else(|| default_scale(&args.x[0]));
    let y_scale = args.y_scale.unwrap_or_else(|| default_scale(&args.y[0]));
    for (what, s) in [("--x-scale", x_scale), ("--y-scale", y_scale)] {
        if !(s.is_finite() && s != 0.0) {
            return Err(format!(
                "{what} {s}: the factor must be finite and non-zero"
            ));
        }
    }
    let (x_unit, y_unit) = (
        value_unit(&args.x[0], x_scale),
        value_unit(&args.y[0], y_scale),
    );
    let with_unit = |v: f64, unit: &str| {
        if unit.is_empty() {
            number(v)
        } else {
            format!("{} {unit}", number(v))
        }
    };
    let columns_differ = args.y.len() > 1 && args.y.iter().any(|y| *y != args.y[0]);
    let mut curves = Vec::new();
    let mut series = Vec::new();
    for (k, path) in args.files.iter().enumerate() {
        let origin = path.display().to_string();
        let (xc, yc) = (
            per_file(&args.x, k, nf, "x")?,
            per_file(&args.y, k, nf, "y")?,
        );
        let c = Table::load(path)?.curve(xc, yc, &origin)?;
        let c = Curve {
            x: c.x.iter().map(|v| v * x_scale).collect(),
            y: c.y.iter().map(|v| v * y_scale).collect(),
        };
        let label = args.label.get(k).cloned().unwrap_or_else(|| {
            let run = path
                .file_stem()
                .map_or(origin.clone(), |n| n.to_string_lossy().into_owned());
            if columns_differ {
                format!("{run}: {yc}")
            } else {
                run
            }
        });
        let (py, px) = peak(&c);
        let n = c.x.len();
        println!(
            "{label}: {n} points, peak {yc} = {} at {xc} = {}, largest {xc} = {}, last point ({}, {})",
            with_unit(py, &y_unit),
            with_unit(px, &x_unit),
            with_unit(c.x.iter().copied().fold(f64::NEG_INFINITY, f64::max), &x_unit),
            with_unit(c.x[n - 1], &x_unit),
            with_unit(c.y[n - 1], &y_unit),
        );
        series.push(Series {
            label: label.clone(),
            points: c.x.iter().copied().zip(c.y.iter().copied()).collect(),
        });
        curves.push((label, c));
    }
    if !args.at.is_empty() {
        let loading: Vec<Curve> = curves.iter().map(|(_, c)| c.split_at_peak().0).collect();
        for &x in &args.at {
            let first = loading[0].interpolate(x);
            let mut line = format!("at {} = {x}:", args.x[0]);
            for (k, (label, _)) in curves.iter().enumerate() {
                match loading[k].interpolate(x) {
                    Some(y) => {
                        line.push_str(&format!(" {label} {}", with_unit(y, &y_unit)));
                        if k > 0 {
                            if let Some(f) = first.filter(|f| *f != 0.0) {
                                line.push_str(&format!(" ({:+.2} %)", 100.0 * (y / f - 1.0)));
                            }
                        }
                    }
                    None => line.push_str(&format!(" {label} -")),
                }
                if k + 1 < curves.len() {
                    line.push(';');
                }
            }
            println!("{line}");
        }
    }
    let axis = |columns: &[String], scale: f64| {
        let mut names: Vec<String> = columns.iter().map(|c| axis_label(c, scale)).collect();
        names.dedup();
        names.join(", ")
    };
    let fig = Figure {
        title: args.title.clone(),
        x_label: args
            .x_label
            .clone()
            .unwrap_or_else(|| axis(&args.x, x_scale)),
        y_label: args
            .y_label
            .clone()
            .unwrap_or_else(|| axis(&args.y, y_scale)),
        series,
    };
    let style = Style {
        log_y: args.log_y,
        colors: (!args.colors.is_empty()).then(|| args.colors.clone()),
        dashed: args.dashed.iter().map(|k| k - 1).collect(),
        markers: Vec::new(),
        size,
        ..Style::default()
    };
    plot::save_styled(&fig, &args.out, &style)?;
    println!("wrote {}", args.out.display());
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn sizes_and_peaks() {
        assert_eq!(parse_size("800x600").unwrap(), (800, 600));
        assert!(parse_size("800").is_err());
        assert!(parse_size("10x600").is_err());
        let c = Curve {
            x: vec![0.0, 0.5, 1.0, 0.9],
            y: vec![0.0, 1.0, 4.0, 0.0],
        };
        assert_eq!(peak(&c), (4.0, 1.0));
    }
}
