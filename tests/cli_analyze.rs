//! `mcdem analyze` end to end on a synthetic table: loading rows built from the Heckel equation
//! (density) and the Kawakita equation (plate distance), then an unloading branch crossing zero
//! pressure between two rows. The printed table must give back P_y, A, a and 1/b (to the printed
//! digits; the fits themselves are checked to 1e-9 in src/analysis/compaction.rs), the in-die
//! recovery and the work of the loop computed here by hand, and write SVG plots; bad input stops
//! with one line naming the file and the column.

#[macro_use]
mod common;

use std::path::PathBuf;
use std::process::Command;

fn dir(name: &str) -> PathBuf {
    common::scratch("analyze", name)
}

const H0: f64 = 1.0e-3;
const AREA: f64 = 1.0e-6;
const PY: f64 = 72.5; // MPa
const A: f64 = 0.61;
const KA: f64 = 0.412;
const KB: f64 = 0.0375; // 1/MPa

/// (H, P in Pa, D) rows: loading at P = 1..=60 MPa, then unloading.
fn rows() -> Vec<(f64, f64, f64)> {
    let mut r = vec![(H0, 0.0, 1.0 - (-A).exp())];
    for k in 1..=60 {
        let p = k as f64;
        let c = KA * KB * p / (1.0 + KB * p);
        r.push((H0 * (1.0 - c), p * 1e6, 1.0 - (-(p / PY + A)).exp()));
    }
    let (hmin, _, dmax) = r[60];
    // Unloading: +2 µm per row, P 60 → 30 → 6 → −6 MPa (zero crossing halfway in the last step).
    for (k, p) in [30.0, 6.0, -6.0].iter().enumerate() {
        r.push((hmin + 2e-6 * (k + 1) as f64, p * 1e6, dmax));
    }
    r
}

fn write_table(path: &std::path::Path, with_density: bool) {
    let mut s = String::from(if with_density {
        "H0_m,H_m,sigma_top_Pa,D_nom\n"
    } else {
        "H0_m,H_m,sigma_top_Pa\n"
    });
    for (h, p, d) in rows() {
        if with_density {
            s.push_str(&format!("{H0:e},{h:.17e},{p:.17e},{d:.17e}\n"));
        } else {
            s.push_str(&format!("{H0:e},{h:.17e},{p:.17e}\n"));
        }
    }
    std::fs::write(path, s).unwrap();
}

fn value(table: &str, quantity: &str) -> f64 {
    let line = table
        .lines()
        .find(|l| l.starts_with(&format!("| {quantity} |")))
        .unwrap_or_else(|| panic!("no '{quantity}' row in\n{table}"));
    let v = line.split('|').nth(2).unwrap().trim();
    v.split_whitespace()
        .next()
        .unwrap()
        .parse()
        .unwrap_or_else(|_| panic!("{line}"))
}

#[test]
fn analysis_of_a_synthetic_compaction() {
    let d = dir("synthetic");
    let csv = d.join("synthetic.csv");
    write_table(&csv, true);
    let out = Command::new(env!("CARGO_BIN_EXE_mcdem"))
        .arg("analyze")
        .arg(&csv)
        .args(["--area", "1e-6", "--format", "svg", "--r2-min", "0.999999"])
        .arg("--out-dir")
        .arg(d.join("out"))
        .output()
        .unwrap();
    let stdout = String::from_utf8_lossy(&out.stdout);
    common::assert_ran(&out, "mcdem analyze");
    assert_eq!(value(&stdout, "Heckel yield pressure P_y (D_nom)"), 72.50);
    assert_eq!(value(&stdout, "Heckel A (D_nom)"), 0.6100);
    assert_eq!(value(&stdout, "Kawakita a"), 0.4120);
    assert_eq!(value(&stdout, "Kawakita a, whole loading"), 0.4120);
    let inv_b = stdout
        .lines()
        .find(|l| l.starts_with("| Kawakita b (1/b) |"))
        .and_then(|l| l.split('(').nth(2))
        .and_then(|v| v.split(')').next())
        .unwrap();
    assert_eq!(inv_b, format!("{:.2}", 1.0 / KB));

    // By hand: the release is halfway between the last two rows (P 6 → −6 MPa).
    let r = rows();
    let hmin = r[60].0;
    let h_release = hmin + 2e-6 * 2.5;
    let recovery = 100.0 * (h_release - hmin) / hmin;
    assert_eq!(
        value(&stdout, "elastic recovery in the die"),
        (recovery * 1e3).round() / 1e3
    );
    let mut total = 0.0;
    for k in 0..60 {
        let (x0, x1) = (H0 - r[k].0, H0 - r[k + 1].0);
        total += 0.5 * (r[k].1 + r[k + 1].1) * AREA * (x1 - x0);
    }
    // Unloading: 60→30, 30→6 MPa over 2 µm each, then 6→0 MPa over 1 µm.
    let elastic =
        (0.5 * (60.0 + 30.0) * 2e-6 + 0.5 * (30.0 + 6.0) * 2e-6 + 0.5 * 6.0 * 1e-6) * 1e6 * AREA;
    let mj = |v: f64| (v * 1e3 * 1e4).round() / 1e4;
    assert_eq!(value(&stdout, "work of compaction: total"), mj(total));
    assert_eq!(value(&stdout, "work of compaction: elastic"), mj(elastic));
    assert_eq!(
        value(&stdout, "work of compaction: plastic"),
        mj(total - elastic)
    );
    assert!(stdout.contains("| tablet tensile strength | – |"));
    assert!(stdout.contains("| elastic recovery out of the die | – |"));
    for f in ["heckel", "kawakita", "density", "force"] {
        let svg = std::fs::read_to_string(d.join(format!("out/synthetic-{f}.svg"))).unwrap();
        assert!(svg.starts_with("<svg"), "{f}");
        assert!(
            !svg.contains("e-2<") && !svg.contains("e0<"),
            "{f}: scientific tick labels"
        );
    }
    let table = std::fs::read_to_string(d.join("out/synthetic.analysis.csv")).unwrap();
    assert_eq!(table.lines().count(), 1 + r.len());

    // Out-of-die recovery from a given ejected height.
    let out = Command::new(env!("CARGO_BIN_EXE_mcdem"))
        .arg("analyze")
        .arg(&csv)
        .args(["--ejected-height", &format!("{:e}", hmin * 1.05)])
        .output()
        .unwrap();
    let stdout = String::from_utf8_lossy(&out.stdout);
    assert_eq!(value(&stdout, "elastic recovery out of the die"), 5.0);
    let _ = std::fs::remove_dir_all(&d);
}

#[test]
fn missing_column_and_bad_option_are_one_line_errors() {
    let d = dir("errors");
    let csv = d.join("no-density.csv");
    write_table(&csv, false);
    let out = mcdem_output!("analyze", &csv);
    common::assert_one_line_failure(&out, &["no-density.csv", "no column 'D_nom'"]);
    let good = d.join("good.csv");
    write_table(&good, true);
    let out = mcdem_output!("analyze", &good, "--area=-1");
    common::assert_one_line_failure(&out, &["--area"]);
    // Before: 0 and 1 became 2 silently.
    for n in ["0", "1"] {
        let out = mcdem_output!("analyze", &good, "--min-points", n);
        common::assert_one_line_failure(&out, &["--min-points", "allowed >= 2"]);
    }
    let _ = std::fs::remove_dir_all(&d);
}
