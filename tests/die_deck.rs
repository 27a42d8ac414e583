//! The die workflow across engines: `write_data` files that LIGGGHTS 3.8 and mcdem read back
//! unchanged (tests/die/*.in), and the die press from one filled state in both engines.
//!
//! The LIGGGHTS parts are skipped when stock `liggghts` is not installed (the plugin launcher
//! for `model mcdem`), unless MCDEM_REQUIRE_LIGGGHTS=1.

mod common;

use std::path::Path;
use std::process::Command;

fn liggghts_available() -> bool {
    let found = Command::new("liggghts")
        .args(["-log", "none", "-h"])
        .current_dir(std::env::temp_dir())
        .output()
        .map(|o| o.status.success() || !o.stdout.is_empty())
        .unwrap_or(false);
    if !found && std::env::var("MCDEM_REQUIRE_LIGGGHTS").as_deref() == Ok("1") {
        panic!("liggghts is not installed and MCDEM_REQUIRE_LIGGGHTS=1");
    }
    found
}

fn mcdem(dir: &Path, deck: &Path, vars: &[(&str, &str)]) -> String {
    let mut c = Command::new(env!("CARGO_BIN_EXE_mcdem"));
    c.current_dir(dir)
        .args(["run", "--progress", "off", "--threads", "1"])
        .arg(deck);
    for (k, v) in vars {
        c.args(["-var", k, v]);
    }
    let out = c.output().unwrap();
    let text = String::from_utf8_lossy(&out.stdout).into_owned();
    assert!(
        out.status.success(),
        "mcdem run {}: {text}{}",
        deck.display(),
        String::from_utf8_lossy(&out.stderr)
    );
    text
}

fn liggghts(program: &Path, dir: &Path, deck: &Path, vars: &[(&str, &str)]) -> String {
    let mut c = Command::new(program);
    c.current_dir(dir)
        .arg("-in")
        .arg(deck)
        .args(["-log", "none"]);
    for (k, v) in vars {
        c.args(["-var", k, v]);
    }
    let out = c.output().unwrap();
    let text = String::from_utf8_lossy(&out.stdout).into_owned();
    assert!(
        out.status.success() && !text.contains("ERROR"),
        "{} -in {}: {text}",
        program.display(),
        deck.display()
    );
    text
}

/// A data file without its title line (which names the engine and the step).
fn body(path: &Path) -> String {
    let text = std::fs::read_to_string(path).unwrap();
    text.split_once('\n').unwrap().1.to_string()
}

/// The numbers of a data file's lines after the title, line by line.
fn numbers(path: &Path) -> Vec<Vec<f64>> {
    body(path)
        .lines()
        .map(|l| {
            l.split_whitespace()
                .filter_map(|w| w.parse().ok())
                .collect()
        })
        .collect()
}

#[test]
fn write_data_files_cross_between_engines_unchanged() {
    let dir = common::scratch("die", "write-data");
    let deck = common::repo().join("tests/die/two_atoms.in");
    let copy = common::repo().join("tests/die/copy_data.in");
    mcdem(&dir, &deck, &[("out", "mcdem.data")]);
    // mcdem reads its own file and writes it again unchanged.
    mcdem(&dir, &copy, &[("in", "mcdem.data"), ("out", "mcdem2.data")]);
    assert_eq!(
        body(&dir.join("mcdem.data")),
        body(&dir.join("mcdem2.data"))
    );
    let text = std::fs::read_to_string(dir.join("mcdem.data")).unwrap();
    assert!(text.contains(" 0 0 1\n"), "the image flag in z: {text}");
    if !liggghts_available() {
        eprintln!("skipped: liggghts not installed");
        return;
    }
    let stock = Path::new("liggghts");
    liggghts(stock, &dir, &deck, &[("out", "liggghts.data")]);
    // The same file layout; the numbers after the collision agree to rounding.
    let (a, b) = (
        numbers(&dir.join("mcdem.data")),
        numbers(&dir.join("liggghts.data")),
    );
    assert_eq!(a.len(), b.len());
    for (la, lb) in a.iter().zip(&b) {
        assert_eq!(la.len(), lb.len());
        for (x, y) in la.iter().zip(lb) {
            assert!(
                (x - y).abs() <= 1e-12 * x.abs().max(1e-3),
                "{x} against {y}"
            );
        }
    }
    // Each engine reads the other's file and writes it again byte for byte.
    liggghts(
        stock,
        &dir,
        &copy,
        &[("in", "mcdem.data"), ("out", "mcdem-via-liggghts.data")],
    );
    assert_eq!(
        body(&dir.join("mcdem.data")),
        body(&dir.join("mcdem-via-liggghts.data"))
    );
    mcdem(
        &dir,
        &copy,
        &[("in", "liggghts.data"), ("out", "liggghts-via-mcdem.data")],
    );
    assert_eq!(
        body(&dir.join("liggghts.data")),
        body(&dir.join("liggghts-via-mcdem.data"))
    );
}
