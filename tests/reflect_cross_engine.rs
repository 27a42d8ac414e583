//! `fix wall/reflect` in both engines on tests/liggghts/wall_reflect.in: two fines shot at the
//! plates of a compaction (the top plate moving, its face a variable on `f_top[9]`). Without
//! the faces (mcdem, `-var reflect 0`) both centres pass their plate, which shows the scene
//! tests something; with them, both fines stay between the plates in mcdem and in LIGGGHTS +
//! the launcher's wall/reflect, and the two engines' series agree to 1e-9 of each column's
//! range.
//!
//! tests/liggghts/embedded_fine.in: a 12.8 µm fine pinned by the bottom face under a 159 µm
//! particle that the top plate presses onto it, until the large particle swallows the fine
//! (overlap beyond 2·R_f, where the law keeps the force of full embedding; before, the run
//! stopped there). The fine stays above the plate in both engines, which agree to 1e-9 of each
//! column's range, the face's load (f_keep[1], averaged over 100 steps) included; that load is
//! what the top plate carries beyond the bottom plate (with the particles' momentum, the
//! averaged forces balance to 1e-3 of the load).
//!
//! The launcher is `$MCDEM_LIGGGHTS`, else liggghts-plugin/build/liggghts-mcdem; the LIGGGHTS
//! part is skipped when it is missing, unless MCDEM_REQUIRE_LIGGGHTS=1.

mod common;

use std::process::Command;

use common::{launcher, repo};

/// Runs the deck in `engine` ("mcdem" or "liggghts") and reads its table (header skipped).
fn run(engine: &str, reflect: &str) -> Vec<Vec<f64>> {
    run_deck("wall_reflect", engine, reflect)
}

/// Runs tests/liggghts/`name`.in in `engine` and reads its table `name`_`reflect`.txt.
fn run_deck(name: &str, engine: &str, reflect: &str) -> Vec<Vec<f64>> {
    run_sided(name, engine, reflect, "off", "no")
}

/// [`run_deck`] with the plates' `one_sided` setting `sided` (on|off) and the faces'
/// `inelastic` (yes|no).
fn run_sided(
    name: &str,
    engine: &str,
    reflect: &str,
    sided: &str,
    inelastic: &str,
) -> Vec<Vec<f64>> {
    let dir = common::scratch(
        "reflect",
        &format!("{name}-{engine}-{reflect}-{sided}-{inelastic}"),
    );
    let decks = repo().join("tests/liggghts");
    let deck = decks.join(format!("{name}.in"));
    let mut cmd = match engine {
        "mcdem" => {
            let mut c = Command::new(env!("CARGO_BIN_EXE_mcdem"));
            c.arg("run").arg(&deck).args(["--progress", "off"]);
            c
        }
        _ => {
            let mut c =
                Command::new(launcher("skipped the LIGGGHTS part").expect("checked by the caller"));
            c.arg("-in").arg(&deck).args(["-log", "log.liggghts"]);
            c
        }
    };
    cmd.current_dir(&dir)
        .arg("-var")
        .arg("deckdir")
        .arg(&decks)
        .args(["-var", "reflect", reflect, "-var", "sided", sided])
        .args(["-var", "inelastic", inelastic]);
    let out = cmd.output().expect("run the engine");
    common::assert_ran(&out, engine);
    let text = std::fs::read_to_string(dir.join(format!("{name}_{reflect}.txt"))).unwrap();
    let _ = std::fs::remove_dir_all(&dir);
    common::table_rows(&text)
}

// Columns: step z1 vz1 z2 vz2 ztop fz_bottom fz_top.
const Z1: usize = 1;
const Z2: usize = 3;
const ZTOP: usize = 5;

/// Every column of the two engines' tables agrees to `tol` of the column's largest magnitude.
fn assert_tables_agree(ours: &[Vec<f64>], theirs: &[Vec<f64>], tol: f64) {
    assert_eq!(theirs.len(), ours.len(), "number of rows");
    for c in 1..ours[0].len() {
        let range = ours.iter().map(|r| r[c].abs()).fold(0.0, f64::max);
        for (a, b) in ours.iter().zip(theirs) {
            assert_eq!(a[0], b[0], "steps");
            assert!(
                (a[c] - b[c]).abs() <= tol * range,
                "column {c} at step {}: mcdem {} vs LIGGGHTS {} (range {range})",
                a[0],
                a[c],
                b[c]
            );
        }
    }
}

/// Every row: fine 1 above the bottom plate, fine 2 below the top plate.
fn inside(rows: &[Vec<f64>]) -> bool {
    rows.iter().all(|r| r[Z1] >= 0.0 && r[Z2] <= r[ZTOP])
}

#[test]
fn fines_pushed_at_the_plates_stay_between_them_in_both_engines() {
    let free = run("mcdem", "0");
    let last = free.last().unwrap();
    assert!(
        last[Z1] < 0.0 && last[Z2] > last[ZTOP],
        "without wall/reflect both fines should pass their plates (z1 {}, z2 {}, top {})",
        last[Z1],
        last[Z2],
        last[ZTOP]
    );
    let ours = run("mcdem", "1");
    assert_eq!(ours.len(), 30, "rows every 10 steps of 300");
    assert!(inside(&ours), "mcdem: a fine passed a plate");
    // The fines came back: the reflection mirrors the two-sided contact, so each leaves its
    // plate as fast as it left through it without the face.
    let back = ours.last().unwrap();
    assert!(back[Z1] > 5e-5 && back[Z2] < back[ZTOP] - 5e-5, "{back:?}");
    assert!((back[2] + last[2]).abs() <= 1e-9 * last[2].abs());

    let Some(_) = launcher("skipped the LIGGGHTS part") else {
        return;
    };
    let theirs = run("liggghts", "1");
    assert!(inside(&theirs), "LIGGGHTS: a fine passed a plate");
    assert_eq!(theirs.len(), ours.len(), "number of rows");
    assert_tables_agree(&ours, &theirs, 1e-9);
}

// Columns of embedded_fine.in: step z_fine z_large ztop fz_bottom fz_top fz_bottom_face
// fz_bottom_mean fz_top_mean pz.
const FINE: usize = 1;
const LARGE: usize = 2;
const TOP: usize = 3;
const FACE: usize = 6;
const BOTTOM_MEAN: usize = 7;
const TOP_MEAN: usize = 8;
const PZ: usize = 9;
const DT: f64 = 1e-9;
const RF: f64 = 1.28e-5;
const RB: f64 = 1.59e-4;

/// Every row of embedded_fine.in: the fine's centre above the bottom plate, the large
/// particle's below the top plate.
fn both_between_plates(rows: &[Vec<f64>]) -> bool {
    rows.iter().all(|r| r[FINE] >= 0.0 && r[LARGE] <= r[TOP])
}

/// The overlap of the fine with the large particle (they stay on one vertical line).
fn fine_overlap(r: &[f64]) -> f64 {
    RF + RB - (r[LARGE] - r[FINE])
}

#[test]
fn a_fine_swallowed_by_a_large_particle_stays_above_the_plate_in_both_engines() {
    let free = run_deck("embedded_fine", "mcdem", "0");
    assert!(
        free.iter().any(|r| r[FINE] < 0.0),
        "without wall/reflect the fine should pass the bottom plate"
    );
    let ours = run_deck("embedded_fine", "mcdem", "1");
    assert_eq!(ours.len(), 600, "rows every 100 steps of 60000");
    assert!(both_between_plates(&ours), "mcdem: a centre passed a plate");
    // The fine ends wholly inside the large particle (overlap 3.7·R_f at the end, > 2·R_f),
    // and the large particle rests on the plate itself (overlap beyond R_f).
    let last = ours.last().unwrap();
    assert!(fine_overlap(last) > 2.3 * RF, "{}", fine_overlap(last));
    assert!(last[LARGE] < RB - RF, "{}", last[LARGE]);
    // The face carries the load the bottom plate cannot. Momentum over each 100-step window
    // (no gravity; pair forces cancel): Δp_z/(100·dt) = −(top + bottom + face), all three the
    // forces on the structure averaged over the window. Measured over the 381 rows with face
    // load: within 3.2e-4 of the top load (the ends of the trapezoid rule); without the face
    // term the balance is off by up to 55 % of it.
    let mut carried = 0;
    let mut worst_without = 0.0f64;
    for w in ours.windows(2) {
        let (prev, r) = (&w[0], &w[1]);
        if r[FACE] >= -1e-3 {
            continue;
        }
        carried += 1;
        let dp = (r[PZ] - prev[PZ]) / (100.0 * DT);
        let balance = (r[TOP_MEAN] + r[BOTTOM_MEAN] + r[FACE] + dp) / r[TOP_MEAN];
        assert!(
            balance.abs() <= 1e-3,
            "step {}: top {} N, bottom {} N, face {} N, dp/dt {dp} N: off by {balance} of the top load",
            r[0],
            r[TOP_MEAN],
            r[BOTTOM_MEAN],
            r[FACE]
        );
        worst_without = worst_without.max(((balance * r[TOP_MEAN] - r[FACE]) / r[TOP_MEAN]).abs());
    }
    assert!(carried > 300, "the face carried load in {carried} rows");
    assert!(worst_without > 0.3, "{worst_without}");
    assert!(last[FACE] < -0.5 * last[TOP_MEAN], "{last:?}");
    assert!(free.iter().all(|r| r[FACE] == 0.0), "no face, no face load");

    let Some(_) = launcher("skipped the LIGGGHTS part") else {
        return;
    };
    let theirs = run_deck("embedded_fine", "liggghts", "1");
    assert_eq!(theirs.len(), ours.len(), "number of rows");
    assert!(
        both_between_plates(&theirs),
        "LIGGGHTS: a centre passed a plate"
    );
    assert_tables_agree(&ours, &theirs, 1e-9);
}

/// Runs inputs/decks/compaction.in (MCC-A 0.6 mm, strain 0.75 in 20 000 steps, no unloading,
/// reflecting faces) in `engine` with `escale`; returns the print table's rows and, for mcdem,
/// the --compaction-csv table.
fn compaction(
    engine: &str,
    escale: &str,
) -> (Vec<Vec<f64>>, Option<mcdem::analysis::curve::Table>) {
    let dir = common::scratch("reflect", &format!("compaction-{engine}-{escale}"));
    let deck = repo().join("inputs/decks/compaction.in");
    let mut cmd = match engine {
        "mcdem" => {
            let mut c = Command::new(env!("CARGO_BIN_EXE_mcdem"));
            c.arg("run")
                .arg(&deck)
                .args(["--progress", "off", "--threads", "1"]);
            c.arg("--compaction-csv").arg(dir.join("run.csv"));
            c
        }
        _ => {
            let mut c =
                Command::new(launcher("skipped the LIGGGHTS part").expect("checked by the caller"));
            c.arg("-in").arg(&deck).args(["-log", "log.liggghts"]);
            c
        }
    };
    cmd.current_dir(&dir).arg("-var").arg("root").arg(repo());
    for (k, v) in [
        ("material", "mcc-a"),
        ("edge", "0.6"),
        ("strain", "0.75"),
        ("nload", "20000"),
        ("unload", "0"),
        ("reflect", "1"),
        ("escale", escale),
        // No re-sorting in either engine: each sorts its own way, and a different order of the
        // sums is a round-off seed that this chaotic case grows past 1e-4 by ε 0.57 (measured
        // 2.9e-4 of the peak with both sorting every 1000 steps).
        ("sort", "0"),
    ] {
        cmd.args(["-var", k, v]);
    }
    cmd.arg("-var").arg("out").arg(dir.join("run"));
    let out = cmd.output().expect("run the engine");
    common::assert_ran_clean(&out, engine);
    let text = std::fs::read_to_string(dir.join("run.print.txt")).unwrap();
    let rows = common::table_rows(&text);
    let csv = (engine == "mcdem")
        .then(|| mcdem::analysis::curve::Table::load(&dir.join("run.csv")).unwrap());
    let _ = std::fs::remove_dir_all(&dir);
    (rows, csv)
}

// Columns of the compaction deck's print: time H strain eng true sigma_top sigma_bottom D_nom
// kinetic sigma_top_faces.
const C_TIME: usize = 0;
const C_STRAIN: usize = 2;
const C_TOP: usize = 5;
const C_FACES: usize = 9;

/// The plate stress with the faces' load (docs/compaction.md "Plate stress") in both engines, on
/// a compaction fast and deep enough that fines reach the top face (face load up to 0.4 MPa of
/// 30 MPa). mcdem's --compaction-csv has the deck's own sigma_top and sigma_top_faces (1e-9).
/// mcdem against LIGGGHTS + plugin, relative to the largest sigma_top: up to strain 0.66 within
/// 1e-4 for both the stress and its face part (measured 2.4e-5 and 1.2e-5); beyond, a trapped
/// fine at the top face stays in one engine and comes free in the other (measured: LIGGGHTS
/// 1.24 % above mcdem at 0.75; LIGGGHTS with escale 1 + 1e-12 lands on mcdem's branch, 4e-4):
/// within 2 %.
#[test]
fn plate_stress_with_the_face_load_in_both_engines() {
    let (ours, csv) = compaction("mcdem", "1");
    let csv = csv.unwrap();
    let (t, top, faces) = (
        csv.column("time_s", "csv").unwrap(),
        csv.column("sigma_top_Pa", "csv").unwrap(),
        csv.column("sigma_top_faces_Pa", "csv").unwrap(),
    );
    let mut matched = 0;
    for r in &ours {
        let Some(c) = csv.rows.iter().find(|c| (c[t] - r[C_TIME]).abs() < 1e-12) else {
            continue;
        };
        matched += 1;
        assert!(
            (c[top] - r[C_TOP]).abs() <= 1e-9 * r[C_TOP].abs(),
            "{c:?} {r:?}"
        );
        assert!(
            (c[faces] - r[C_FACES]).abs() <= 1e-9 * r[C_TOP].abs(),
            "{c:?} {r:?}"
        );
    }
    assert_eq!(matched, ours.len(), "every print row in the csv");
    let peak_face = ours.iter().map(|r| r[C_FACES]).fold(0.0, f64::max);
    assert!(peak_face > 1e5, "the faces carry load: {peak_face} Pa");
    let behind = csv.column("behind_plates", "csv").unwrap();
    assert!(
        csv.rows.iter().all(|c| c[behind] == 0.0),
        "a centre passed a plate"
    );

    let Some(_) = launcher("skipped the LIGGGHTS part") else {
        return;
    };
    let (theirs, _) = compaction("liggghts", "1");
    assert_eq!(theirs.len(), ours.len(), "rows");
    let scale = ours.iter().map(|r| r[C_TOP].abs()).fold(0.0, f64::max);
    for (a, b) in ours.iter().zip(&theirs) {
        let tol = if a[C_STRAIN] <= 0.66 { 1e-4 } else { 2e-2 };
        for c in [C_TOP, C_FACES] {
            assert!(
                (a[c] - b[c]).abs() <= tol * scale,
                "strain {}: column {c} mcdem {} vs LIGGGHTS {} (largest sigma_top {scale})",
                a[C_STRAIN],
                a[c],
                b[c]
            );
        }
    }
}

/// One-sided plates (`one_sided on`) on tests/liggghts/wall_reflect.in without the faces: the
/// contact of a centre behind a plate is mirrored to the plate's front, so the force pushes the
/// fine back instead of on through. Fine 1 (600 m/s into the fixed plate) is stopped with its
/// centre behind the plane and held there, the plastic overlap it keeps being beyond R (it
/// would be pushed on through with two-sided plates); both engines agree to 1e-9 of each
/// column's range (the mirrored contact's kinematics in the plugin are LIGGGHTS' own).
#[test]
fn one_sided_plates_push_a_centre_back_in_both_engines() {
    let two = run_sided("wall_reflect", "mcdem", "0", "off", "no");
    let one = run_sided("wall_reflect", "mcdem", "0", "on", "no");
    assert_eq!(one.len(), 30, "rows every 10 steps of 300");
    let (r, last_two, last_one) = (1e-5, two.last().unwrap(), one.last().unwrap());
    assert!(
        last_two[Z1] < -r,
        "two-sided: fine 1 passes ({})",
        last_two[Z1]
    );
    // one-sided: the centre went behind the plane but the sphere never got through
    assert!(
        one.iter().any(|row| row[Z1] < -0.2 * r),
        "the centre crossed the plane"
    );
    assert!(
        one.iter().all(|row| row[Z1] > -r),
        "fine 1 never wholly behind the plate"
    );
    assert!(
        last_one[2].abs() < 10.0,
        "fine 1 stopped: vz {}",
        last_one[2]
    );

    let Some(_) = launcher("skipped the LIGGGHTS part") else {
        return;
    };
    let theirs = run_sided("wall_reflect", "liggghts", "0", "on", "no");
    assert_eq!(theirs.len(), one.len(), "number of rows");
    for c in 1..one[0].len() {
        let range = one.iter().map(|row| row[c].abs()).fold(0.0, f64::max);
        for (a, b) in one.iter().zip(&theirs) {
            assert!(
                (a[c] - b[c]).abs() <= 1e-9 * range,
                "column {c} at step {}: mcdem {} vs LIGGGHTS {} (range {range})",
                a[0],
                a[c],
                b[c]
            );
        }
    }
}

/// The quiet plates of the calibration (docs/compaction.md "Inelastic faces"): one-sided
/// plates and inelastic faces on tests/liggghts/embedded_fine.in. The face still holds the
/// fine's centre above the bottom plate while the large particle swallows it (its centre within
/// 0.05 R_f of the plane at the end), but takes only the fine's outward velocity away instead
/// of reversing it. Both engines agree to 1e-9 of each column's range.
#[test]
fn inelastic_faces_and_one_sided_plates_hold_the_fine_in_both_engines() {
    let ours = run_sided("embedded_fine", "mcdem", "1", "on", "yes");
    assert_eq!(ours.len(), 600, "rows every 100 steps of 60000");
    assert!(both_between_plates(&ours), "mcdem: a centre passed a plate");
    let last = ours.last().unwrap();
    assert!(fine_overlap(last) > 2.3 * RF, "{}", fine_overlap(last));
    assert!(
        last[FINE] < 0.05 * RF,
        "the fine stays at the plate: {}",
        last[FINE]
    );
    assert!(
        last[FACE] < -0.1 * last[TOP_MEAN],
        "the face carries load: {last:?}"
    );
    let Some(_) = launcher("skipped the LIGGGHTS part") else {
        return;
    };
    let theirs = run_sided("embedded_fine", "liggghts", "1", "on", "yes");
    assert!(
        both_between_plates(&theirs),
        "LIGGGHTS: a centre passed a plate"
    );
    assert_tables_agree(&ours, &theirs, 1e-9);
}
