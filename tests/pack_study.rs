//! The compaction study's 0.8 mm packings (issue 5): regenerated with the arguments of
//! `inputs/packings/generate.sh`, they must have the paper's particle counts (±10 %), solid
//! fraction 0.59, and be byte-identical to the committed files (the golden files).
//!
//! After an intended change of the packing algorithm, regenerate the committed packings with
//! `inputs/packings/generate.sh` (all edges, both materials) and commit them with the change.

mod common;

use std::path::{Path, PathBuf};
use std::process::Command;

fn root() -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR"))
}

/// Run `mcdem pack` for `name` with `args` into a fresh folder; returns the folder.
fn regenerate(name: &str, material: &str, args: &[&str]) -> PathBuf {
    let dir = common::scratch("pack-study", name);
    let material = root()
        .join("inputs/materials")
        .join(format!("{material}.toml"));
    let out = Command::new(env!("CARGO_BIN_EXE_mcdem"))
        .arg("pack")
        .arg("--material")
        .arg(&material)
        .args(["--edge", "0.8e-3", "--seed", "1", "--out-dir"])
        .arg(&dir)
        .args(["--name", name])
        .args(args)
        .output()
        .expect("run mcdem pack");
    common::assert_ran(&out, "mcdem pack");
    dir
}

/// (particle count, solid fraction between the plates) of a data file with `Atoms` lines
/// id type d rho x y z.
fn count_and_fraction(data: &Path) -> (usize, f64) {
    let text = std::fs::read_to_string(data).unwrap();
    let mut lines = text.lines();
    let mut lengths = Vec::new();
    for line in lines.by_ref() {
        let w: Vec<&str> = line.split_whitespace().collect();
        if w.len() == 4 && w[3].ends_with("hi") {
            lengths.push(w[1].parse::<f64>().unwrap() - w[0].parse::<f64>().unwrap());
        }
        if line.trim() == "Atoms" {
            break;
        }
    }
    assert_eq!(lengths.len(), 3, "box bounds in {}", data.display());
    let mut n = 0;
    let mut solid = 0.0;
    for line in lines {
        let w: Vec<&str> = line.split_whitespace().collect();
        if w.len() >= 7 {
            let d: f64 = w[2].parse().unwrap();
            solid += std::f64::consts::PI / 6.0 * d * d * d;
            n += 1;
        }
    }
    // The plates are a cube's edge apart (the box extends --z-margin beyond them in z).
    (n, solid / (lengths[0] * lengths[1] * lengths[0]))
}

fn check(name: &str, material: &str, args: &[&str], paper_count: f64) {
    let dir = regenerate(name, material, args);
    let (n, fraction) = count_and_fraction(&dir.join(format!("{name}.data")));
    assert!(
        (n as f64 / paper_count - 1.0).abs() <= 0.10,
        "{name}: {n} particles, the paper has {paper_count}"
    );
    assert!(
        (fraction - 0.59).abs() < 1e-6,
        "{name}: solid fraction {fraction}"
    );
    let golden = root().join("inputs/packings");
    for suffix in [".data", "-bottom.stl", "-top.stl", ".summary.txt"] {
        let file = format!("{name}{suffix}");
        let new = std::fs::read(dir.join(&file)).unwrap();
        let old = std::fs::read(golden.join(&file))
            .unwrap_or_else(|e| panic!("golden file inputs/packings/{file}: {e}"));
        assert!(
            new == old,
            "{file} differs from the committed inputs/packings/{file}: if the packing algorithm \
             changed on purpose, run inputs/packings/generate.sh and commit the new packings"
        );
    }
    let _ = std::fs::remove_dir_all(&dir);
}

#[test]
fn mcc_a_0_8_mm() {
    check(
        "mcc-a-0.8",
        "mcc-a",
        &[
            "--z-margin",
            "0.2e-3",
            "--upper",
            "0.36e-3",
            "--match-count",
            "698",
        ],
        698.0,
    );
}

#[test]
fn mcc_p_0_8_mm() {
    check(
        "mcc-p-0.8",
        "mcc-p",
        &[
            "--z-margin",
            "0.14e-3",
            "--upper",
            "0.25e-3",
            "--match-count",
            "1193",
        ],
        1193.0,
    );
}

/// Bad `mcdem pack` arguments stop at once with one line naming the flag and its range, and
/// write nothing.
#[test]
fn bad_pack_arguments_fail_at_once() {
    let dir = common::scratch("pack-study", "bad");
    let material = root().join("inputs/materials/mcc-a.toml");
    let out_dir = dir.join("out");
    let pack_at = |edge: &str, args: &[&str]| {
        Command::new(env!("CARGO_BIN_EXE_mcdem"))
            .arg("pack")
            .arg("--material")
            .arg(&material)
            .args(["--edge", edge, "--upper", "0.36e-3", "--out-dir"])
            .arg(&out_dir)
            .args(args)
            .output()
            .unwrap()
    };
    let pack = |args: &[&str]| pack_at("0.8e-3", args);
    // Before: an abort (memory allocation failed), exit by a signal.
    let out = pack(&["--name", "p", "--count", "100000000000"]);
    common::assert_one_line_failure(&out, &["100000000000 particles", "allowed 1..=1000000"]);
    // A box whose PSD count is far too large: the same refusal.
    let out = pack_at("0.1", &["--name", "p"]);
    common::assert_one_line_failure(&out, &["particles", "allowed 1..=1000000"]);
    // Before: checked only after the packing was grown (here it fails to grow: one particle
    // does not fit the periodic box, and that was the message).
    let out = pack(&["--name", "p", "--count", "1", "--z-margin", "nan"]);
    common::assert_one_line_failure(&out, &["--z-margin = NaN"]);
    // Before: an empty name wrote hidden files `.data`, `-top.stl`, ….
    for name in ["", "sub/p"] {
        let out = pack(&["--name", name]);
        common::assert_one_line_failure(&out, &["--name"]);
    }
    assert!(!out_dir.exists());
    let _ = std::fs::remove_dir_all(&dir);
}
