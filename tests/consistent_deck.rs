//! `mc_eval consistent` on the compaction deck (inputs/decks/compaction.in):
//! * quasi-static loading (docs/model.md §11.4 D6): MCC-A, 0.8 mm, β = 1.3, strain 0.03 at the
//!   deck's default plate speed (12000 steps): the top-plate stress of the consistent run is
//!   within 1e-3 of the lagged run's at every output, and the run summary reports the sweeps;
//! * the LIGGGHTS plugin refuses `mc_eval consistent` with a message that names the option
//!   (it implements the lagged mode only), and accepts `mc_eval lagged`. Skipped when the
//!   launcher is not built, unless MCDEM_REQUIRE_LIGGGHTS=1.

mod common;

use std::path::Path;
use std::process::Command;

use common::{launcher, repo, scratch};
use mcdem::analysis::curve::Table;

/// The default plate speed: 150000 steps for strain 0.57, i.e. H0·(1 − 1/1.57); strain 0.03
/// (H0·(1 − 1/1.03)) at that speed takes 12033 steps.
const VARS: [(&str, &str); 7] = [
    ("material", "mcc-a"),
    ("edge", "0.8"),
    ("beta", "1.3"),
    ("strain", "0.03"),
    ("nload", "12000"),
    ("every", "1000"),
    ("unload", "0"),
];

fn run_mcdem(dir: &Path, mode: &str) -> (Table, String) {
    let csv = dir.join(format!("{mode}.csv"));
    let mut cmd = Command::new(env!("CARGO_BIN_EXE_mcdem"));
    cmd.current_dir(dir)
        .arg("run")
        .arg(repo().join("inputs/decks/compaction.in"))
        .args(["--progress", "off", "--compaction-csv"])
        .arg(&csv)
        .arg("-var")
        .arg("root")
        .arg(repo());
    for (k, v) in VARS {
        cmd.args(["-var", k, v]);
    }
    cmd.args(["-var", "mc_eval", mode])
        .arg("-var")
        .arg("out")
        .arg(dir.join(mode));
    let out = cmd.output().expect("run mcdem");
    let stdout = String::from_utf8_lossy(&out.stdout).to_string();
    common::assert_ran(&out, &format!("mcdem run ({mode})"));
    (Table::load(&csv).unwrap(), stdout)
}

#[test]
fn quasi_static_loading_consistent_agrees_with_lagged() {
    let dir = scratch("consistent", "d6");
    let (lagged, lagged_out) = run_mcdem(&dir, "lagged");
    let (consistent, out) = run_mcdem(&dir, "consistent");
    assert!(lagged_out.contains("mc_eval=lagged") && !lagged_out.contains("sweeps"));
    assert!(
        out.contains("mc_eval=consistent mc_tol=1e-10 mc_sweeps=20"),
        "{out}"
    );
    // the summary's sweep statistics
    let (summary, mean) = common::number_after(&out, "mcdem run:", "per force evaluation: mean ");
    println!("{summary}");
    assert!((1.0..=20.0).contains(&mean));

    let (sa, sb) = (
        common::column(&lagged, "sigma_top_Pa"),
        common::column(&consistent, "sigma_top_Pa"),
    );
    assert_eq!(
        common::column(&lagged, "strain"),
        common::column(&consistent, "strain")
    );
    assert_eq!(sa.len(), sb.len());
    assert!(sa.len() >= 12);
    let peak = sa.iter().cloned().fold(0.0, f64::max);
    let mut worst = 0.0f64;
    for (k, (a, b)) in sa.iter().zip(&sb).enumerate() {
        let rel = (a - b).abs() / a.abs().max(0.05 * peak);
        worst = worst.max(rel);
        assert!(
            rel <= 1e-3,
            "output {k}: sigma_top lagged {a:e} Pa, consistent {b:e} Pa (relative {rel:.3e} > 1e-3)"
        );
    }
    println!(
        "sigma_top: largest relative difference {worst:.3e} over {} outputs (peak {peak:e} Pa)",
        sa.len()
    );
    // the two runs are different computations (the test would notice a mode that did nothing)
    assert!(sa != sb, "lagged and consistent gave identical stresses");
}

#[test]
fn plugin_refuses_consistent_and_accepts_lagged() {
    let Some(lig) = launcher("skipped") else {
        return;
    };
    let dir = scratch("consistent", "plugin");
    for mode in ["consistent", "lagged"] {
        let out = Command::new(&lig)
            .current_dir(&dir)
            .arg("-in")
            .arg(repo().join("inputs/decks/compaction.in"))
            .arg("-var")
            .arg("root")
            .arg(repo())
            .args(["-var", "strain", "0.002", "-var", "nload", "20"])
            .args(["-var", "every", "10", "-var", "unload", "0"])
            .args(["-var", "mc_eval", mode])
            .arg("-var")
            .arg("out")
            .arg(dir.join(mode))
            .output()
            .expect("run LIGGGHTS");
        let text = format!(
            "{}{}",
            String::from_utf8_lossy(&out.stdout),
            String::from_utf8_lossy(&out.stderr)
        );
        if mode == "consistent" {
            assert!(!out.status.success(), "the plugin ran mc_eval consistent");
            assert!(
                text.contains("'mc_eval consistent'") && text.contains("mcdem run only"),
                "{text}"
            );
        } else {
            assert!(out.status.success(), "{text}");
            assert!(text.contains("mc_eval=lagged"), "{text}");
        }
    }
}

/// Bad sweep settings on the pair style stop the run at that deck line, naming the setting and
/// its range.
#[test]
fn bad_settings_name_the_deck_line() {
    let dir = scratch("consistent", "errors");
    let text = std::fs::read_to_string(repo().join("inputs/decks/compaction.in")).unwrap();
    let line = 1 + text
        .lines()
        .position(|l| l.starts_with("pair_style"))
        .unwrap();
    for (extra, mode, want) in [
        (
            "mc_tol 5",
            "consistent",
            "parameter mc_tol = 5 is out of range: allowed [1e-15, 1e-3]",
        ),
        (
            "mc_sweeps 2.5",
            "consistent",
            "mc_sweeps '2.5': the value must be an integer in 1..=1000",
        ),
        (
            "mc_relax 2",
            "lagged",
            "parameter mc_relax = 2 is out of range: allowed (0, 2)",
        ),
        (
            "mc_floor -1",
            "consistent",
            "parameter mc_floor = -1 is out of range",
        ),
        (
            "",
            "sometimes",
            "mc_eval 'sometimes': the value must be one of lagged|consistent",
        ),
    ] {
        let deck: String = text
            .lines()
            .map(|l| {
                if l.starts_with("pair_style") {
                    format!("{l} {extra}\n")
                } else {
                    format!("{l}\n")
                }
            })
            .collect();
        let path = dir.join("deck.in");
        std::fs::write(&path, deck).unwrap();
        let out = Command::new(env!("CARGO_BIN_EXE_mcdem"))
            .current_dir(&dir)
            .arg("run")
            .arg(&path)
            .args(["--progress", "off"])
            .arg("-var")
            .arg("root")
            .arg(repo())
            .args(["-var", "mc_eval", mode, "-var", "nload", "10"])
            .output()
            .unwrap();
        let stderr = String::from_utf8_lossy(&out.stderr);
        assert!(!out.status.success(), "{extra}: the run did not stop");
        assert!(
            stderr.contains(&format!("deck.in:{line}")) && stderr.contains(want),
            "{extra} / mc_eval {mode}: {stderr}"
        );
    }
}
