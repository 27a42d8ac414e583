//! docs/tutorial.md cannot rot: its shell blocks are extracted from the file and run, in order,
//! in an empty folder, with `mcdem` (this build) and the LIGGGHTS launcher on PATH and a short
//! loading (`NLOAD`). Blocks tagged ```` ```sh liggghts ```` need the launcher: they are skipped
//! when it is not built, unless MCDEM_REQUIRE_LIGGGHTS=1 (CI), which makes that an error. The
//! launcher is `$MCDEM_LIGGGHTS`, else liggghts-plugin/build/liggghts-mcdem.
//!
//! Then the outputs the tutorial promises are checked: the packing, the run tables, the
//! calibration meeting its point (|error| ≤ 1 %), the analysis table with a Heckel yield pressure
//! and a Kawakita a, its plots, and (with LIGGGHTS) the two engines' curves agreeing (R² of the
//! loading branch ≥ 0.99).

mod common;

use std::path::Path;
use std::process::Command;

use common::{launcher, repo};

/// Loading steps of the test's run (the tutorial's default is 40 000).
const NLOAD: &str = "8000";

/// The shell blocks of a markdown text: (needs LIGGGHTS, script).
fn shell_blocks(text: &str) -> Vec<(bool, String)> {
    let mut blocks = Vec::new();
    let mut current: Option<(bool, String)> = None;
    for line in text.lines() {
        match &mut current {
            None => {
                if let Some(info) = line.strip_prefix("```sh") {
                    current = Some((info.trim() == "liggghts", String::new()));
                }
            }
            Some((_, body)) => {
                if line.starts_with("```") {
                    blocks.push(current.take().unwrap());
                } else {
                    body.push_str(line);
                    body.push('\n');
                }
            }
        }
    }
    assert!(current.is_none(), "unclosed code block in docs/tutorial.md");
    blocks
}

fn read(dir: &Path, name: &str) -> String {
    std::fs::read_to_string(dir.join(name)).unwrap_or_else(|e| panic!("{name}: {e}"))
}

#[test]
fn every_command_of_the_tutorial_runs() {
    let text = std::fs::read_to_string(repo().join("docs/tutorial.md")).unwrap();
    let blocks = shell_blocks(&text);
    assert!(blocks.len() >= 8, "{} shell blocks", blocks.len());
    let lig = launcher("skipping the tutorial's LIGGGHTS blocks");
    let dir = std::env::temp_dir().join(format!("mcdem-tutorial-{}", std::process::id()));
    let _ = std::fs::remove_dir_all(&dir);
    std::fs::create_dir_all(&dir).unwrap();

    // One bin folder with `mcdem` and `liggghts-mcdem` first on PATH.
    let bin = dir.join("bin");
    std::fs::create_dir_all(&bin).unwrap();
    std::os::unix::fs::symlink(env!("CARGO_BIN_EXE_mcdem"), bin.join("mcdem")).unwrap();
    if let Some(l) = &lig {
        std::os::unix::fs::symlink(l, bin.join("liggghts-mcdem")).unwrap();
    }
    let path = format!(
        "{}:{}",
        bin.display(),
        std::env::var("PATH").unwrap_or_default()
    );
    let work = dir.join("work");
    std::fs::create_dir_all(&work).unwrap();

    let mut script = String::from("set -euo pipefail\n");
    for (k, (needs_liggghts, body)) in blocks.iter().enumerate() {
        if *needs_liggghts && lig.is_none() {
            continue;
        }
        script.push_str(&format!("echo '== tutorial block {}'\n{body}", k + 1));
    }
    let out = Command::new("bash")
        .arg("-c")
        .arg(&script)
        .current_dir(&work)
        .env("PATH", &path)
        .env("NLOAD", NLOAD)
        .output()
        .expect("run bash");
    let stdout = String::from_utf8_lossy(&out.stdout);
    assert!(
        out.status.success(),
        "the tutorial's commands failed:\n{}\n--- stderr\n{}",
        stdout
            .lines()
            .rev()
            .take(40)
            .collect::<Vec<_>>()
            .into_iter()
            .rev()
            .collect::<Vec<_>>()
            .join("\n"),
        String::from_utf8_lossy(&out.stderr)
    );

    for f in [
        "powder.data",
        "powder-top.stl",
        "powder-material.in",
        "powder.csv",
        "powder.print.txt",
        "analysis/powder.analysis.csv",
        "analysis/powder-heckel.png",
        "analysis/powder-kawakita.png",
        "analysis/powder-density.png",
        "analysis/powder-force.png",
        "calibration/result.toml",
        "calibration/evaluations.csv",
    ] {
        assert!(work.join(f).is_file(), "{f} was not written");
    }
    let summary = read(&work, "powder.summary.txt");
    let particles: usize = summary
        .lines()
        .find_map(|l| l.strip_prefix("particles = "))
        .and_then(|v| v.parse().ok())
        .expect("particle count");
    assert!((50..400).contains(&particles), "{particles} particles");
    // The calibration met its point: "result: -var beta B (...); die: S MPa, error E %".
    let (result, error) = common::number_after(&stdout, "result: -var beta", "error ");
    assert!(error.abs() <= 1.0, "{result}");
    let table = read(&work, "analysis/powder.analysis.md");
    let value = |quantity: &str| -> f64 {
        let line = table
            .lines()
            .find(|l| l.starts_with(&format!("| {quantity}")))
            .unwrap_or_else(|| panic!("no '{quantity}' row in\n{table}"));
        line.split('|')
            .nth(2)
            .unwrap()
            .trim()
            .parse()
            .unwrap_or_else(|_| panic!("{line}"))
    };
    let py = value("Heckel yield pressure P_y (D_nom)");
    let a = value("Kawakita a");
    let er = value("elastic recovery in the die");
    let w = value("work of compaction: total");
    // Loose physical bounds a wrong unit or sign would break (the short run is far from
    // quasi-static): P_y in MPa, a a fraction, recovery in %, work in mJ and positive.
    assert!(py > 1.0 && py < 1000.0, "P_y = {py} MPa");
    assert!(a > 0.0 && a < 1.0, "a = {a}");
    assert!(er > 0.0 && er < 50.0, "elastic recovery {er} %");
    assert!(w > 0.0 && w < 100.0, "work {w} mJ");

    if lig.is_some() {
        assert!(work.join("powder-lig.print.txt").is_file());
        assert!(work.join("engines.png").is_file() && work.join("stress.png").is_file());
        // mcdem compare's loading R²
        let (_, r2) = common::number_after(&stdout, "loading", "R2 = ");
        assert!(r2 >= 0.99, "mcdem and LIGGGHTS differ: loading R2 = {r2}");
        assert!(work.join("analysis/powder-liggghts.analysis.md").is_file());
    }
    let _ = std::fs::remove_dir_all(&dir);
}

#[test]
fn shell_blocks_are_found_with_their_tags() {
    let md = "text\n```sh\necho a\n```\n```text\nno\n```\n```sh liggghts\necho b\n```\n";
    assert_eq!(
        shell_blocks(md),
        [
            (false, "echo a\n".to_string()),
            (true, "echo b\n".to_string())
        ]
    );
}
