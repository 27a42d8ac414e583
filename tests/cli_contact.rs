//! `mcdem contact` end to end: the README's example, its CSV and plot, and clear errors that
//! leave no output behind.

mod common;

use std::path::Path;
use std::process::{Command, Output};

use common::scratch;

fn mcdem() -> Command {
    Command::new(env!("CARGO_BIN_EXE_mcdem"))
}

fn root() -> &'static Path {
    Path::new(env!("CARGO_MANIFEST_DIR"))
}

#[test]
fn readme_example_writes_the_loop() {
    let dir = scratch("cli", "loop");
    let csv = dir.join("loop.csv");
    let png = dir.join("loop.png");
    let out = mcdem()
        .args(["contact", "--material"])
        .arg(root().join("inputs/materials/mcc-a.toml"))
        .args([
            "--radius",
            "1e-4",
            "--radius2",
            "1e-4",
            "--path",
            "0,5e-6,4.2e-6,6e-6",
        ])
        .args(["--increment", "1e-9", "--out"])
        .arg(&csv)
        .arg("--plot")
        .arg(&png)
        .output()
        .unwrap();
    common::assert_ran(&out, "mcdem contact");
    let stdout = String::from_utf8_lossy(&out.stdout);
    assert!(stdout.contains("options: exponent=3/2"), "{stdout}");
    let mut reader = csv::Reader::from_path(&csv).unwrap();
    let headers = reader.headers().unwrap().clone();
    let col = |name: &str| headers.iter().position(|h| h == name).unwrap();
    let (d, f, b) = (col("delta"), col("fn"), col("branch"));
    let rows: Vec<csv::StringRecord> = reader.records().map(|r| r.unwrap()).collect();
    assert_eq!(rows.len(), 5000 + 800 + 1800 + 1);
    let delta = |k: usize| rows[k][d].parse::<f64>().unwrap();
    // docs/model.md T3: 1.494263e-2 N at the peak (5 µm, step 5000), adhesive at 4.2 µm (step 5800).
    assert_eq!((delta(5000), delta(5800)), (5e-6, 4.2e-6));
    let peak: f64 = rows[5000][f].parse().unwrap();
    assert!((peak - 1.494263e-2).abs() < 5e-9, "{peak}");
    assert_eq!(&rows[5800][b], "adhesive");
    let end: f64 = rows.last().unwrap()[f].parse().unwrap();
    assert!((end - 1.964260e-2).abs() < 5e-9, "{end}");
    let png_bytes = std::fs::read(&png).unwrap();
    assert_eq!(&png_bytes[1..4], b"PNG");
}

#[test]
fn wall_contact_and_svg() {
    let dir = scratch("cli", "wall");
    let out = mcdem()
        .args(["contact", "--wall", "--material"])
        .arg(root().join("inputs/materials/mcc-p.toml"))
        .args([
            "--radius",
            "5e-5",
            "--path",
            "0,2e-6,0",
            "--increment",
            "1e-8",
            "--out",
        ])
        .arg(dir.join("w.csv"))
        .arg("--plot")
        .arg(dir.join("w.svg"))
        .output()
        .unwrap();
    common::assert_ran(&out, "mcdem contact --wall");
    let svg = std::fs::read_to_string(dir.join("w.svg")).unwrap();
    assert!(svg.contains("<svg"));
    let csv = std::fs::read_to_string(dir.join("w.csv")).unwrap();
    assert!(csv.lines().count() == 402 && csv.contains(",loading,"));
}

/// `mcdem contact --material MATERIAL ARGS --out CSV`.
fn contact(material: &Path, args: &[&str], csv: &Path) -> Output {
    mcdem()
        .args(["contact", "--material"])
        .arg(material)
        .args(args)
        .arg("--out")
        .arg(csv)
        .output()
        .unwrap()
}

#[test]
fn bad_arguments_fail_clearly_and_write_nothing() {
    let dir = scratch("cli", "bad");
    let csv = dir.join("never.csv");
    let material = root().join("inputs/materials/mcc-a.toml");
    // Unknown flag: clap's usage error.
    let out = mcdem().args(["contact", "--bogus"]).output().unwrap();
    assert!(!out.status.success());
    // An option value the law's table does not have: clap names the flag and the table's
    // values.
    let out = contact(
        &material,
        &[
            "--radius",
            "1e-4",
            "--path",
            "0,1e-6",
            "--reset",
            "sometimes",
        ],
        &csv,
    );
    let err = common::failure(&out);
    assert!(
        err.contains("--reset")
            && err.contains("self_consistent")
            && err.contains("liggghts_linear_bug"),
        "{err}"
    );
    // Negative radius.
    let out = contact(&material, &["--radius", "-1", "--path", "0,1e-6"], &csv);
    assert!(common::failure(&out).contains("--radius"));
    // A bad material value names the parameter and its range.
    let bad = dir.join("bad.toml");
    let text = std::fs::read_to_string(&material).unwrap().replace(
        "coefficientPlasticityDepth = 0.99",
        "coefficientPlasticityDepth = 1.5",
    );
    std::fs::write(&bad, text).unwrap();
    let out = contact(&bad, &["--radius", "1e-4", "--path", "0,1e-6"], &csv);
    let err = common::failure(&out);
    assert!(
        err.contains("coefficientPlasticityDepth") && err.contains("(0, 1)"),
        "{err}"
    );
    // An overlap beyond the law's range stops the run, and no partial CSV remains.
    let out = contact(
        &material,
        &[
            "--radius",
            "1e-4",
            "--path",
            "0,3e-4",
            "--increment",
            "1e-6",
        ],
        &csv,
    );
    assert!(common::failure(&out).contains("beyond the law's range"));
    let left: Vec<_> = std::fs::read_dir(&dir)
        .unwrap()
        .map(|e| e.unwrap().file_name().to_string_lossy().into_owned())
        .filter(|n| n != "bad.toml")
        .collect();
    assert!(left.is_empty(), "left behind: {left:?}");
    // Unknown key in a material file.
    std::fs::write(&bad, "youngsModulus = 1e8\nfoo = 1\n").unwrap();
    let out = contact(&bad, &["--radius", "1e-4", "--path", "0,1e-6"], &csv);
    assert!(common::failure(&out).contains("foo"));
}

#[test]
fn bad_flag_values_are_named_as_flags() {
    let dir = scratch("cli", "flags");
    let csv = dir.join("never.csv");
    let material = root().join("inputs/materials/mcc-a.toml");
    let base = ["--radius", "1e-4", "--path", "0,1e-6"];
    // A NaN trace is the flag's fault, not the law's (before: "non-finite contact force").
    for flag in ["--trace-i", "--trace-j"] {
        let out = contact(&material, &[&base[..], &[flag, "nan"]].concat(), &csv);
        common::assert_one_line_failure(&out, &[flag, "NaN", "finite"]);
    }
    // --beta is not the material file's value (before: "mcc-a.toml: parameter
    // multicontactPrefactor = inf").
    let out = contact(&material, &[&base[..], &["--beta", "inf"]].concat(), &csv);
    let err = common::failure(&out);
    assert!(
        err.contains("--beta = inf") && !err.contains("mcc-a.toml"),
        "{err}"
    );
    // A tiny increment: the step count in a short number, not a saturated integer and the
    // increment in 300 decimals.
    let out = contact(
        &material,
        &[&base[..], &["--increment", "1e-300"]].concat(),
        &csv,
    );
    let err = common::failure(&out);
    assert!(
        err.contains("steps of --increment 1e-300 m")
            && err.contains("e293 steps")
            && err.len() < 200,
        "{err}"
    );
    assert!(!csv.exists());
}
