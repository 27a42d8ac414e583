//! The compaction deck (inputs/decks/compaction.in) end to end on the smallest packing, a
//! short stroke: `mcdem run --compaction-csv` writes a consistent table (header, H0, the three
//! strains, densities, the plate stresses agreeing with the deck's own fix print), and the run
//! ends unloaded (sigma_top <= 0). When the LIGGGHTS launcher is built, the same deck runs
//! there unchanged and its axial curve must match mcdem's (R² of paper Eq. 15 ≥ 0.999), and the
//! multi-contact gain the plugin reports must be mcdem's.
//!
//! The launcher is `$MCDEM_LIGGGHTS`, else liggghts-plugin/build/liggghts-mcdem; that part is
//! skipped when it is missing, unless MCDEM_REQUIRE_LIGGGHTS=1.

mod common;

use std::path::Path;
use std::process::Command;

use common::{launcher, repo, scratch};
use mcdem::analysis::compare::compare_curves;
use mcdem::analysis::curve::Table;

/// MCC-A, 0.6 mm, 10 % strain in 6000 steps (a fast, non-quasi-static stroke: this checks the
/// bookkeeping, not the physics).
const VARS: [(&str, &str); 6] = [
    ("material", "mcc-a"),
    ("edge", "0.6"),
    ("strain", "0.1"),
    ("nload", "6000"),
    ("every", "200"),
    ("chunk", "200"),
];

fn deck_args(cmd: &mut Command, out: &Path) {
    cmd.arg("-var").arg("root").arg(repo());
    for (k, v) in VARS {
        cmd.args(["-var", k, v]);
    }
    cmd.arg("-var").arg("out").arg(out);
}

/// The gain lines an engine printed (`law::gain::gain_report`): (max, particle, mean) each.
fn gain_lines(screen: &str) -> Vec<(f64, u64, f64)> {
    screen
        .lines()
        .filter_map(|l| l.trim().strip_prefix("multi-contact gain: max "))
        .map(|rest| {
            let w: Vec<&str> = rest.split_whitespace().collect();
            // "G (particle ID), mean M (limit 0.95)"
            (
                w[0].parse().unwrap(),
                w[2].trim_end_matches("),").parse().unwrap(),
                w[4].parse().unwrap(),
            )
        })
        .collect()
}

#[test]
fn compaction_deck_in_both_engines() {
    let dir = scratch("compaction", "deck");
    let deck = repo().join("inputs/decks/compaction.in");
    let csv = dir.join("run.csv");
    let mut cmd = Command::new(env!("CARGO_BIN_EXE_mcdem"));
    cmd.current_dir(&dir)
        .arg("run")
        .arg(&deck)
        .args(["--progress", "off", "--compaction-csv"])
        .arg(&csv);
    deck_args(&mut cmd, &dir.join("mcdem"));
    let out_mcdem = cmd.output().expect("run mcdem");
    let out = &out_mcdem;
    common::assert_ran(out, "mcdem run");

    let t = Table::load(&csv).unwrap();
    assert_eq!(t.columns, mcdem::run::compaction::COLUMNS);
    let (h0, h) = (common::column(&t, "H0_m"), common::column(&t, "H_m"));
    let (eps, eng, tru) = (
        common::column(&t, "strain"),
        common::column(&t, "eng_strain"),
        common::column(&t, "true_strain"),
    );
    let dnom = common::column(&t, "D_nom");
    assert!((h0[0] - 0.6e-3).abs() < 1e-12 && (h[0] - 0.6e-3).abs() < 1e-12);
    assert!(
        (dnom[0] - 0.59).abs() < 1e-6,
        "D_nom at the start {}",
        dnom[0]
    );
    for k in 0..t.rows.len() {
        assert!((eps[k] - (h0[k] - h[k]) / h[k]).abs() < 1e-9);
        assert!((eng[k] - (1.0 - h[k] / h0[k])).abs() < 1e-9);
        assert!((tru[k] - (h0[k] / h[k]).ln()).abs() < 1e-9);
        // D_nom = D0 (1 + eps) while no particle is behind a plate.
        assert!((dnom[k] - 0.59 * (1.0 + eps[k])).abs() < 1e-6);
    }
    let peak = eps.iter().cloned().fold(0.0, f64::max);
    assert!((peak - 0.1).abs() < 1e-6, "peak strain {peak}");
    let top = common::column(&t, "sigma_top_Pa");
    assert!(*top.last().unwrap() <= 0.0, "the run ends unloaded");
    assert!(top.iter().cloned().fold(0.0, f64::max) > 1e5);
    for name in ["D_corr", "coordination", "gain_max", "dt_over_2_omega"] {
        assert!(
            common::column(&t, name)
                .iter()
                .all(|v| v.is_finite() && *v >= 0.0),
            "{name}"
        );
    }

    // The deck's own fix print (both engines write it): the same axial curve.
    let print = Table::load(&dir.join("mcdem.print.txt")).unwrap();
    let ours = t.curve("strain", "sigma_top_Pa", "csv").unwrap();
    let printed = print.curve("strain", "sigma_top_Pa", "print").unwrap();
    let (loading, _) = compare_curves(&ours, &printed, 100).unwrap();
    assert!(loading.r_squared > 1.0 - 1e-9, "{loading:?}");

    let Some(launcher) = launcher("skipped the LIGGGHTS part") else {
        return;
    };
    let mut cmd = Command::new(&launcher);
    cmd.current_dir(&dir)
        .arg("-in")
        .arg(&deck)
        .args(["-log", "log.liggghts"]);
    deck_args(&mut cmd, &dir.join("liggghts"));
    let out = cmd.output().expect("run liggghts-mcdem");
    let stdout = common::assert_ran_clean(&out, "liggghts-mcdem");
    // The plugin reports the gain as mcdem does: the same line at the set-up and at every
    // thermo step of the loading run (1 + nload/every lines; the unloading may take a chunk more
    // in one engine). Step 0 is the same packing in both: the same figures and particle.
    let ours = gain_lines(&String::from_utf8_lossy(&out_mcdem.stdout));
    let theirs = gain_lines(&stdout);
    let loading = 1 + 6000 / 200;
    assert!(
        ours.len() >= loading && theirs.len() >= loading,
        "gain lines: mcdem {}, LIGGGHTS {}\n{stdout}",
        ours.len(),
        theirs.len()
    );
    assert_eq!(ours[0], theirs[0], "the gain at the set-up");
    assert!(
        ours[0].0 > 0.0,
        "the packing starts with contacts: {:?}",
        ours[0]
    );
    let peak = ours[..loading].iter().map(|g| g.0).fold(0.0, f64::max);
    for (k, (a, b)) in ours[..loading].iter().zip(&theirs[..loading]).enumerate() {
        // printed to 4 decimals; the engines' overlaps part by round-off during the stroke
        let tol = 1.5e-4 + 0.02 * peak;
        assert!(
            (a.0 - b.0).abs() <= tol && (a.2 - b.2).abs() <= tol,
            "gain line {k}: mcdem {a:?}, LIGGGHTS {b:?} (tolerance {tol})"
        );
    }

    let lig = Table::load(&dir.join("liggghts.print.txt")).unwrap();
    let theirs = lig.curve("strain", "sigma_top_Pa", "liggghts").unwrap();
    let (loading, _) = compare_curves(&printed, &theirs, 100).unwrap();
    assert!(
        loading.r_squared > 0.999,
        "mcdem against LIGGGHTS: {loading:?}"
    );
    let _ = std::fs::remove_dir_all(&dir);
}
