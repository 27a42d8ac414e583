//! `mcdem analyze CSV`: a compaction curve read the way a formulation scientist reads it —
//! relative density against pressure, Heckel, Kawakita, elastic recovery, work of compaction —
//! as a table on the console (and `NAME.analysis.md`, `NAME.analysis.csv`, plots with
//! `--out-dir`). Values in the field's units: MPa, %, mJ. The formulas are in
//! `crate::analysis::compaction` and docs/analysis.md.

use std::fmt::Write as _;
use std::io::Write as _;
use std::path::{Path, PathBuf};

use clap::Args;

use crate::analysis::compaction::{
    heckel, heckel_ordinate, kawakita, kawakita_whole, release_point, turning_point, work, Heckel,
    Kawakita, LineFit, RangeOptions, Work,
};
use crate::analysis::curve::Table;
use crate::output::AtomicFile;
use crate::plot::{self, Figure, Series, Style};

/// Arguments of `mcdem analyze`.
#[derive(Args, Debug)]
pub struct AnalyzeArgs {
    /// Compaction table: `mcdem run --compaction-csv` output, or any table with the columns
    /// H_m, D_nom and the pressure column (the compaction deck's fix print file has them)
    pub csv: PathBuf,
    /// Pressure column (Pa): the top plate (upper punch) stress by default
    #[arg(long, default_value = "sigma_top_Pa")]
    pub pressure: String,
    /// Punch (plate) area in m² for forces and work (default: H0², the square cross-section of
    /// the study's cubic RVEs, whose box edge equals the initial plate distance)
    #[arg(long)]
    pub area: Option<f64>,
    /// Tablet height after ejection, m (an RVE has no ejection; with this the out-of-die elastic
    /// recovery is computed)
    #[arg(long)]
    pub ejected_height: Option<f64>,
    /// Heckel and Kawakita: smallest R² of the linear range chosen
    #[arg(long, default_value_t = 0.999)]
    pub r2_min: f64,
    /// Heckel and Kawakita: fewest points of the linear range chosen
    #[arg(long, default_value_t = 5)]
    pub min_points: usize,
    /// Write NAME.analysis.md, NAME.analysis.csv and the plots NAME-density, NAME-heckel,
    /// NAME-kawakita and NAME-force here
    #[arg(long)]
    pub out_dir: Option<PathBuf>,
    /// Base name of the output files and the run's name in plot legends (default: the file stem)
    #[arg(long)]
    pub name: Option<String>,
    /// Plot format
    #[arg(long, default_value = "png", value_parser = ["png", "svg"])]
    pub format: String,
}

/// Why the tablet tensile strength is not computed.
pub const TENSILE_STRENGTH_NOTE: &str = "not computed: the RVE is periodic in x and y, so no tablet with free surfaces exists to load diametrically, and the contact law's tension (the adhesive branch k_c, pull-off force F0) is not calibrated against fracture; a tensile strength needs an ejected tablet, a breaking test and a calibrated bond model";

/// Why the out-of-die elastic recovery needs `--ejected-height`.
pub const OUT_OF_DIE_NOTE: &str = "not computed: it needs the tablet height after ejection and relaxation, which a compaction table does not contain (an RVE is never ejected: its periodic box keeps the lateral stress locked in); give --ejected-height";

/// One compaction curve in SI units, in table order.
struct Curve {
    h0: f64,
    h: Vec<f64>,
    p: Vec<f64>,
    d_nom: Vec<f64>,
    d_corr: Option<Vec<f64>>,
}

fn column(t: &Table, name: &str, origin: &str) -> Result<Vec<f64>, String> {
    let k = t.column(name, origin)?;
    let v: Vec<f64> = t.rows.iter().map(|r| r[k]).collect();
    if let Some(row) = v.iter().position(|x| !x.is_finite()) {
        return Err(format!(
            "{origin}: column {name}, data row {}: not a finite number",
            row + 1
        ));
    }
    Ok(v)
}

fn read_curve(t: &Table, pressure: &str, origin: &str) -> Result<Curve, String> {
    let h = column(t, "H_m", origin)?;
    let p = column(t, pressure, origin)?;
    let d_nom = column(t, "D_nom", origin)?;
    let d_corr = t
        .columns
        .iter()
        .any(|c| c == "D_corr")
        .then(|| column(t, "D_corr", origin))
        .transpose()?;
    // H0: the column of --compaction-csv; else from the first row's strain ε = (H0 − H)/H
    // (the compaction deck's fix print, whose first row is one output interval in); else the
    // first H.
    let has = |name: &str| t.columns.iter().any(|c| c == name);
    let h0 = if has("H0_m") {
        column(t, "H0_m", origin)?[0]
    } else if has("strain") {
        h[0] * (1.0 + column(t, "strain", origin)?[0])
    } else {
        h[0]
    };
    if h0.is_nan() || h0 <= 0.0 || h.iter().any(|&v| v <= 0.0) {
        return Err(format!(
            "{origin}: plate distances H_m (and H0_m) must be > 0 m"
        ));
    }
    if h.len() < 3 {
        return Err(format!(
            "{origin}: {} rows; a compaction needs at least 3",
            h.len()
        ));
    }
    Ok(Curve {
        h0,
        h,
        p,
        d_nom,
        d_corr,
    })
}

/// Everything `mcdem analyze` computes.
struct Analysis {
    peak: usize,
    release: Option<(f64, usize)>,
    area: f64,
    area_default: bool,
    heckel_nom: Option<Heckel>,
    heckel_corr: Option<Heckel>,
    kawakita: Option<Kawakita>,
    /// Kawakita over the whole loading branch (any R²).
    kawakita_all: Option<Kawakita>,
    work: Work,
    in_die: Option<f64>,
    out_of_die: Option<f64>,
}

fn analyze(c: &Curve, args: &AnalyzeArgs) -> Result<Analysis, String> {
    let peak = turning_point(&c.h).expect("rows checked");
    let area_default = args.area.is_none();
    let area = args.area.unwrap_or(c.h0 * c.h0);
    if !(area.is_finite() && area > 0.0) {
        return Err(format!("--area = {area} must be a positive area in m^2"));
    }
    if !(args.r2_min > 0.0 && args.r2_min <= 1.0) {
        return Err(format!(
            "--r2-min = {} is out of range: allowed (0, 1]",
            args.r2_min
        ));
    }
    if let Some(he) = args.ejected_height {
        if !(he.is_finite() && he > 0.0) {
            return Err(format!(
                "--ejected-height = {he} must be a positive length in m"
            ));
        }
    }
    if args.min_points < 2 {
        return Err(format!(
            "--min-points = {} is out of range: allowed >= 2 (a line through fewer points is no fit)",
            args.min_points
        ));
    }
    let opts = RangeOptions {
        r2_min: args.r2_min,
        min_points: args.min_points,
    };
    let load = 0..peak + 1;
    let p_mpa: Vec<f64> = c.p[load.clone()].iter().map(|p| p * 1e-6).collect();
    let heckel_nom = heckel(&p_mpa, &c.d_nom[load.clone()], opts);
    let heckel_corr = c
        .d_corr
        .as_ref()
        .and_then(|d| heckel(&p_mpa, &d[load.clone()], opts));
    let reduction: Vec<f64> = c.h[load].iter().map(|h| (c.h0 - h) / c.h0).collect();
    let kawakita_all = kawakita_whole(&p_mpa, &reduction);
    let kawakita = kawakita(&p_mpa, &reduction, opts);
    let release = release_point(&c.h, &c.p, peak);
    let x: Vec<f64> = c.h.iter().map(|h| c.h0 - h).collect();
    let f: Vec<f64> = c.p.iter().map(|p| p * area).collect();
    let work = work(&x, &f, peak, release.map(|r| r.1));
    let h_min = c.h[peak];
    Ok(Analysis {
        peak,
        release,
        area,
        area_default,
        heckel_nom,
        heckel_corr,
        kawakita,
        kawakita_all,
        work,
        in_die: release.map(|(hr, _)| (hr - h_min) / h_min),
        out_of_die: args.ejected_height.map(|he| (he - h_min) / h_min),
    })
}

fn heckel_rows(out: &mut String, which: &str, h: &Option<Heckel>) {
    match h {
        Some(h) => {
            let _ = writeln!(
                out,
                "| Heckel yield pressure P_y ({which}) | {:.2} | MPa | 1/K of ln(1/(1−D)) = K·P + A over P = {:.2}–{:.2} MPa (D = {:.3}–{:.3}), {} points, R² = {:.5}; chosen automatically: the widest linear range |",
                h.yield_pressure,
                h.pressure_range.0,
                h.pressure_range.1,
                h.density_range.0,
                h.density_range.1,
                h.fit.points,
                h.fit.r_squared
            );
            let _ = writeln!(
                out,
                "| Heckel A ({which}) | {:.4} | – | intercept; {} loading rows left out (P ≤ 0 or D outside (0, 1)) |",
                h.fit.intercept, h.excluded
            );
        }
        None => {
            let _ = writeln!(
                out,
                "| Heckel yield pressure P_y ({which}) | – | MPa | no linear range found (R² threshold or too few points with P > 0 and D < 1) |"
            );
        }
    }
}

fn kawakita_rows(out: &mut String, which: &str, k: &Option<Kawakita>, how: &str) {
    match k {
        Some(k) => {
            let _ = writeln!(
                out,
                "| Kawakita a{which} | {:.4} | – | P/C = P/a + 1/(a·b), C = (H0 − H)/H0, over P = {:.2}–{:.2} MPa ({} points), R² = {:.5}: {how} |",
                k.a, k.pressure_range.0, k.pressure_range.1, k.fit.points, k.fit.r_squared
            );
            let _ = writeln!(
                out,
                "| Kawakita b (1/b){which} | {:.5} ({:.2}) | 1/MPa (MPa) | 1/b: the pressure at which C = a/2 |",
                k.b,
                1.0 / k.b
            );
        }
        None => {
            let _ = writeln!(
                out,
                "| Kawakita a, b{which} | – | – | no fit over {how} (R² threshold, too few rows with P > 0, or an intercept ≤ 0) |"
            );
        }
    }
}

fn report(c: &Curve, a: &Analysis, args: &AnalyzeArgs, origin: &str) -> String {
    let n = c.h.len();
    let mut s = String::new();
    let _ = writeln!(
        s,
        "mcdem analyze: {origin}: {n} rows, {} loading (to the smallest plate distance), {} unloading; pressure column {}",
        a.peak + 1,
        n - a.peak - 1,
        args.pressure
    );
    let _ = writeln!(
        s,
        "plate area {:.6e} m²{}; H0 = {:.6} mm, H_min = {:.6} mm\n",
        a.area,
        if a.area_default {
            " (H0², the square cross-section of a cubic RVE; --area to change)"
        } else {
            ""
        },
        c.h0 * 1e3,
        c.h[a.peak] * 1e3
    );
    let _ = writeln!(s, "| quantity | value | unit | how |\n|---|---|---|---|");
    let peak_p = c.p[..=a.peak]
        .iter()
        .copied()
        .fold(f64::NEG_INFINITY, f64::max);
    let _ = writeln!(
        s,
        "| largest pressure | {:.2} | MPa | largest {} on loading |",
        peak_p * 1e-6,
        args.pressure
    );
    let corr = |k: usize| {
        c.d_corr
            .as_ref()
            .map_or("–".to_string(), |d| format!("{:.4}", d[k]))
    };
    let _ = writeln!(
        s,
        "| relative density at the start, nominal / corrected | {:.4} / {} | – | D_nom = solid volume / box volume; D_corr without the contact lenses and plate caps |",
        c.d_nom[0],
        corr(0)
    );
    let _ = writeln!(
        s,
        "| relative density at the largest compression, nominal / corrected | {:.4} / {} | – | |",
        c.d_nom[a.peak],
        corr(a.peak)
    );
    heckel_rows(&mut s, "D_nom", &a.heckel_nom);
    if c.d_corr.is_some() {
        heckel_rows(&mut s, "D_corr", &a.heckel_corr);
    }
    kawakita_rows(
        &mut s,
        "",
        &a.kawakita,
        "the widest linear range, chosen automatically",
    );
    kawakita_rows(
        &mut s,
        ", whole loading",
        &a.kawakita_all,
        "every loading row with P > 0 (Kawakita's own use)",
    );
    match (a.in_die, a.release) {
        (Some(er), Some((hr, _))) => {
            let _ = writeln!(
                s,
                "| elastic recovery in the die | {:.3} | % | (H_release − H_min)/H_min, H_release = {:.6} mm where the unloading pressure reaches 0 (interpolated) |",
                100.0 * er,
                hr * 1e3
            );
        }
        _ => {
            let last = c.p[n - 1];
            let _ = writeln!(
                s,
                "| elastic recovery in the die | – | % | not computed: unloading did not reach zero pressure (last {:.3} MPa) |",
                last * 1e-6
            );
        }
    }
    match (a.out_of_die, args.ejected_height) {
        (Some(er), Some(he)) => {
            let _ = writeln!(
                s,
                "| elastic recovery out of the die | {:.3} | % | (H_ejected − H_min)/H_min with H_ejected = {:.6} mm (--ejected-height) |",
                100.0 * er,
                he * 1e3
            );
        }
        _ => {
            let _ = writeln!(
                s,
                "| elastic recovery out of the die | – | % | {OUT_OF_DIE_NOTE} |"
            );
        }
    }
    let w = &a.work;
    let released = if a.release.is_some() {
        "down to zero force"
    } else {
        "over the rows written (no zero crossing: a lower bound)"
    };
    let _ = writeln!(
        s,
        "| work of compaction: total | {:.4} | mJ | ∫F dx on loading, F = P·area, x = H0 − H |",
        w.total * 1e3
    );
    let _ = writeln!(
        s,
        "| work of compaction: elastic | {:.4} | mJ | ∫F dx returned on unloading, {released} |",
        w.elastic * 1e3
    );
    let _ = writeln!(
        s,
        "| work of compaction: plastic | {:.4} | mJ | total − elastic |",
        w.plastic * 1e3
    );
    if w.total > 0.0 {
        let _ = writeln!(
            s,
            "| plasticity (plastic / total work) | {:.2} | % | |",
            100.0 * w.plastic / w.total
        );
    }
    let _ = writeln!(
        s,
        "| tablet tensile strength | – | MPa | {TENSILE_STRENGTH_NOTE} |"
    );
    s
}

fn table_csv(c: &Curve, a: &Analysis) -> String {
    let mut s = String::from(
        "row,branch,H_mm,displacement_mm,P_MPa,force_N,D_nom,D_corr,heckel_nom,heckel_corr,kawakita_C,kawakita_P_over_C_MPa\n",
    );
    for k in 0..c.h.len() {
        let cc = (c.h0 - c.h[k]) / c.h0;
        let p = c.p[k] * 1e-6;
        let dc = c.d_corr.as_ref().map_or(f64::NAN, |d| d[k]);
        let num = |v: f64| {
            if v.is_finite() {
                format!("{v:.9e}")
            } else {
                "NaN".into()
            }
        };
        let _ = writeln!(
            s,
            "{},{},{},{},{},{},{},{},{},{},{},{}",
            k + 1,
            if k <= a.peak { "loading" } else { "unloading" },
            num(c.h[k] * 1e3),
            num((c.h0 - c.h[k]) * 1e3),
            num(p),
            num(c.p[k] * a.area),
            num(c.d_nom[k]),
            num(dc),
            num(if c.d_nom[k] < 1.0 {
                heckel_ordinate(c.d_nom[k])
            } else {
                f64::NAN
            }),
            num(if dc < 1.0 {
                heckel_ordinate(dc)
            } else {
                f64::NAN
            }),
            num(cc),
            num(if cc > 0.0 { p / cc } else { f64::NAN }),
        );
    }
    s
}

fn write_text(path: &Path, text: &str) -> Result<(), String> {
    let mut f = AtomicFile::create(path).map_err(|e| e.to_string())?;
    f.write_all(text.as_bytes()).map_err(|e| e.to_string())?;
    f.commit()
        .map_err(|e| format!("cannot write {}: {e}", path.display()))
}

fn points(x: impl Iterator<Item = f64>, y: impl Iterator<Item = f64>) -> Vec<(f64, f64)> {
    x.zip(y)
        .filter(|p| p.0.is_finite() && p.1.is_finite())
        .collect()
}

/// The straight line `fit` over the pressures `(p0, p1)` it was fitted on.
fn fit_series(label: String, fit: &LineFit, (p0, p1): (f64, f64)) -> Series {
    let f = |p: f64| fit.slope * p + fit.intercept;
    Series {
        label,
        points: vec![(p0, f(p0)), (p1, f(p1))],
    }
}

/// A figure against the pressure in MPa.
fn pressure_figure(title: String, y_label: &str, series: Vec<Series>) -> Figure {
    Figure {
        title,
        x_label: "pressure P (MPa)".into(),
        y_label: y_label.into(),
        series,
    }
}

fn figures(c: &Curve, a: &Analysis, name: &str) -> Vec<(&'static str, Figure, Style)> {
    let mpa: Vec<f64> = c.p.iter().map(|p| p * 1e-6).collect();
    let load = ..=a.peak;
    let mut out = Vec::new();

    let mut density = vec![Series {
        label: format!("{name}: D_nom"),
        points: points(mpa.iter().copied(), c.d_nom.iter().copied()),
    }];
    if let Some(d) = &c.d_corr {
        density.push(Series {
            label: format!("{name}: D_corr"),
            points: points(mpa.iter().copied(), d.iter().copied()),
        });
    }
    out.push((
        "density",
        pressure_figure(
            format!("{name}: relative density against pressure"),
            "relative density D (–)",
            density,
        ),
        Style {
            dashed: vec![1],
            legend_lower_right: true,
            ..Style::default()
        },
    ));

    let ord = |d: f64| {
        if d < 1.0 {
            heckel_ordinate(d)
        } else {
            f64::NAN
        }
    };
    // (series, colour, dashed): D_nom and its fit in colour 0, D_corr and its fit in colour 1.
    let mut parts: Vec<(Series, usize, bool)> = Vec::new();
    let densities = [
        (Some(&c.d_nom), &a.heckel_nom, "D_nom"),
        (c.d_corr.as_ref(), &a.heckel_corr, "D_corr"),
    ];
    for (color, (d, h, which)) in densities.into_iter().enumerate() {
        let Some(d) = d else { continue };
        let data = Series {
            label: format!("{name}: {which}"),
            points: points(mpa[load].iter().copied(), d[load].iter().map(|&d| ord(d))),
        };
        parts.push((data, color, false));
        if let Some(h) = h {
            let label = format!("fit, P_y = {:.1} MPa", h.yield_pressure);
            parts.push((fit_series(label, &h.fit, h.pressure_range), color, true));
        }
    }
    let dashed = (0..parts.len()).filter(|&k| parts[k].2).collect();
    let colors = parts.iter().map(|p| p.1).collect();
    out.push((
        "heckel",
        pressure_figure(
            format!("{name}: Heckel plot"),
            "ln(1/(1 − D)) (–)",
            parts.into_iter().map(|p| p.0).collect(),
        ),
        Style {
            dashed,
            colors: Some(colors),
            ..Style::default()
        },
    ));

    let mut kawakita_series = vec![Series {
        label: name.to_string(),
        points: points(
            mpa[load].iter().copied(),
            (0..=a.peak).map(|k| {
                let cc = (c.h0 - c.h[k]) / c.h0;
                if cc > 0.0 && mpa[k] > 0.0 {
                    mpa[k] / cc
                } else {
                    f64::NAN
                }
            }),
        ),
    }];
    if let Some(k) = &a.kawakita {
        let label = format!("fit, a = {:.3}, 1/b = {:.1} MPa", k.a, 1.0 / k.b);
        kawakita_series.push(fit_series(label, &k.fit, k.pressure_range));
    }
    out.push((
        "kawakita",
        pressure_figure(
            format!("{name}: Kawakita plot"),
            "P/C (MPa)",
            kawakita_series,
        ),
        Style {
            dashed: vec![1],
            colors: Some(vec![0, 1]),
            ..Style::default()
        },
    ));

    out.push((
        "force",
        Figure {
            title: format!("{name}: force against punch displacement"),
            x_label: "punch displacement H0 − H (mm)".into(),
            y_label: "punch force F (N)".into(),
            series: vec![Series {
                label: name.to_string(),
                points: points(
                    c.h.iter().map(|h| (c.h0 - h) * 1e3),
                    c.p.iter().map(|p| p * a.area),
                ),
            }],
        },
        Style::default(),
    ));
    out
}

/// Run `mcdem analyze`.
pub fn run(args: &AnalyzeArgs) -> Result<(), String> {
    let origin = args.csv.display().to_string();
    let table = Table::load(&args.csv)?;
    let curve = read_curve(&table, &args.pressure, &origin)?;
    let analysis = analyze(&curve, args)?;
    let text = report(&curve, &analysis, args, &origin);
    print!("{text}");
    if let Some(dir) = &args.out_dir {
        crate::output::create_folder(dir)
            .map_err(|e| format!("cannot create {}: {e}", dir.display()))?;
        let name = args.name.clone().unwrap_or_else(|| {
            args.csv
                .file_stem()
                .map_or("compaction".into(), |s| s.to_string_lossy().into_owned())
        });
        let md = dir.join(format!("{name}.analysis.md"));
        write_text(&md, &text)?;
        let csv = dir.join(format!("{name}.analysis.csv"));
        write_text(&csv, &table_csv(&curve, &analysis))?;
        println!("\nwrote {}, {}", md.display(), csv.display());
        for (kind, fig, style) in figures(&curve, &analysis, &name) {
            let path = dir.join(format!("{name}-{kind}.{}", args.format));
            plot::save_styled(&fig, &path, &style)?;
            println!("wrote {}", path.display());
        }
    }
    Ok(())
}
