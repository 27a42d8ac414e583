//! Both engines report the multi-contact gain the same way: the fcc lattice of docs/model.md T8
//! at β = 11 (tests/hard-cases/gain-fcc-11.in: every particle has g = 0.9405) with the per-atom
//! fix `mcdemGain` defined. `mcdem run` and LIGGGHTS with the plugin print the same gain line,
//! and `f_mcdemGain[1]` (atom 1's g_i, LAMMPS' reading of a per-atom vector) is the same value
//! in both. The LIGGGHTS part needs the launcher (`$MCDEM_LIGGGHTS`, else
//! liggghts-plugin/build/liggghts-mcdem); it is skipped without it unless
//! MCDEM_REQUIRE_LIGGGHTS=1.

mod common;

use std::process::Command;

use common::{launcher, repo, scratch};

const LINE: &str = "multi-contact gain: max 0.9405 (particle 1), mean 0.9405 (limit 0.95)";

/// The hard case's deck with the per-atom fix and a print of atom 1's gain after the run.
fn deck() -> String {
    let text = std::fs::read_to_string(repo().join("tests/hard-cases/gain-fcc-11.in")).unwrap();
    let text = text.replace(
        "run 10",
        "fix mcdemGain all property/atom mcdemGain scalar no no no 0.\nrun 10",
    );
    format!("{text}variable g1 equal f_mcdemGain[1]\nprint \"gain of atom 1: ${{g1}}\"\n")
}

/// The value printed after `gain of atom 1: `.
fn printed_gain(screen: &str) -> f64 {
    let line = screen
        .lines()
        .find_map(|l| l.strip_prefix("gain of atom 1: "))
        .unwrap_or_else(|| panic!("no per-atom gain printed:\n{screen}"));
    line.trim().parse().unwrap()
}

#[test]
fn both_engines_report_the_same_gain() {
    let dir = scratch("gain-report", "fcc");
    let path = dir.join("gain.in");
    std::fs::write(&path, deck()).unwrap();
    let tests = repo().join("tests");

    let out = Command::new(env!("CARGO_BIN_EXE_mcdem"))
        .current_dir(&dir)
        .arg("run")
        .arg(&path)
        .args(["--progress", "off", "-var", "tests"])
        .arg(&tests)
        .output()
        .expect("run mcdem");
    let ours = String::from_utf8_lossy(&out.stdout).to_string();
    common::assert_ran(&out, "mcdem run");
    // the set-up and the thermo lines of steps 10 (the run's last)
    assert_eq!(ours.matches(LINE).count(), 2, "{ours}");
    let g_ours = printed_gain(&ours);
    assert!((g_ours - 0.9405).abs() < 5e-5, "{g_ours}");

    let Some(launcher) = launcher("skipped the LIGGGHTS part") else {
        return;
    };
    let out = Command::new(&launcher)
        .current_dir(&dir)
        .arg("-in")
        .arg(&path)
        .args(["-log", "log.liggghts", "-var", "tests"])
        .arg(&tests)
        .output()
        .expect("run liggghts-mcdem");
    let theirs = common::assert_ran_clean(&out, "liggghts-mcdem");
    assert_eq!(theirs.matches(LINE).count(), 2, "{theirs}");
    let g_theirs = printed_gain(&theirs);
    assert!(
        (g_theirs - g_ours).abs() <= 1e-9 * g_ours,
        "atom 1's gain: mcdem {g_ours}, LIGGGHTS {g_theirs}"
    );
    let _ = std::fs::remove_dir_all(&dir);
}
