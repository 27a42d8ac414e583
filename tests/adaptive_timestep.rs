//! The adaptive time step (`fix dt/adapt/mcdem`, docs/model.md §12 "Adaptive time step") and
//! `fix halt` in `mcdem run`:
//!
//! * the high-strain MCC-A compaction (inputs/decks/compaction.in, standing in for the 0.8 mm
//!   case: a 0.6 mm RVE, strain 0.71, a fast plate) with `adapt 0.15` keeps C = Δt/(2/ω_max) at
//!   or below the promised 0.15 in every row of its compaction CSV and reaches the target strain;
//! * the loading of tests/adaptive/compaction-316.in at the fixed Δt = 0.2 × Rayleigh is stopped
//!   by the stability watch, while the same deck with the adaptive step (`fraction 0.15`) runs
//!   to the end and its plate stress there lies within 3 % of a run at the fixed Δt = 0.5 ns
//!   (C ≤ 0.06; measured 2.0 %, as close as the fixed 1 ns run, 1.9 %: the lagged multi-contact
//!   term makes the curve converge at first order in Δt);
//! * a head-on elastic collision (tests/hard-physics/collision.in) with the adaptive step keeps
//!   velocity Verlet's second order: the errors fall with the fraction F as F² or faster.
//!
//! About 30 s of CPU in all (the 0.5 ns reference is two thirds of it).

mod common;

use std::path::Path;
use std::process::Command;

use common::{log_slope, repo, scratch};

struct Out {
    ok: bool,
    stdout: String,
    stderr: String,
}

fn mcdem(dir: &Path, deck: &Path, vars: &[(&str, &str)], csv: bool) -> Out {
    let mut c = Command::new(env!("CARGO_BIN_EXE_mcdem"));
    c.args(["run", "--progress", "off", "--threads", "1"])
        .arg(deck)
        .current_dir(dir);
    if csv {
        c.args(["--compaction-csv", "run.csv"]);
    }
    for (k, v) in vars {
        c.args(["-var", k, v]);
    }
    let o = c.output().unwrap();
    let out = Out {
        ok: o.status.success(),
        stdout: String::from_utf8_lossy(&o.stdout).into_owned(),
        stderr: String::from_utf8_lossy(&o.stderr).into_owned(),
    };
    assert!(!out.stderr.contains("panicked"), "{}", out.stderr);
    out
}

/// The columns `names` of a compaction CSV, one vector per column.
fn columns(path: &Path, names: &[&str]) -> Vec<Vec<f64>> {
    let text = std::fs::read_to_string(path).unwrap();
    let mut lines = text.lines();
    let head: Vec<&str> = lines.next().unwrap().split(',').collect();
    let idx: Vec<usize> = names
        .iter()
        .map(|n| {
            head.iter()
                .position(|h| h == n)
                .unwrap_or_else(|| panic!("{n}"))
        })
        .collect();
    let mut cols = vec![Vec::new(); names.len()];
    for l in lines {
        let f: Vec<&str> = l.split(',').collect();
        for (c, &i) in cols.iter_mut().zip(&idx) {
            c.push(f[i].parse::<f64>().unwrap_or(f64::NAN));
        }
    }
    cols
}

/// The largest finite value of `v` (0 if none).
fn finite_max(v: &[f64]) -> f64 {
    v.iter()
        .copied()
        .filter(|x| x.is_finite())
        .fold(0.0, f64::max)
}

#[test]
fn high_strain_compaction_keeps_its_promise() {
    let dir = scratch("adaptive", "high");
    let deck = repo().join("inputs/decks/compaction.in");
    let root = repo();
    let out = mcdem(
        &dir,
        &deck,
        &[
            ("root", root.to_str().unwrap()),
            ("material", "mcc-a"),
            ("edge", "0.6"),
            ("strain", "0.71"),
            ("nload", "20000"),
            ("adapt", "0.15"),
            ("out", "run"),
        ],
        true,
    );
    assert!(out.ok, "{}\n{}", out.stdout, out.stderr);
    assert!(
        out.stdout.contains(
            "fix dt/adapt/mcdem adt: adaptive time step, C = dt/(2/omega_max) <= 0.15 promised"
        ),
        "the header names the lever:\n{}",
        out.stdout
    );
    assert!(!out.stdout.contains("WARNING: above it"), "{}", out.stdout);
    let c = columns(
        &dir.join("run.csv"),
        &["step", "strain", "dt_s", "dt_over_2_omega"],
    );
    let worst = finite_max(&c[3]);
    assert!(
        worst <= 0.15,
        "C reached {worst} in the CSV (promised 0.15)"
    );
    assert!(
        worst > 0.1,
        "C at most {worst}: the step did not follow the contacts"
    );
    let peak = c[1].iter().copied().fold(0.0, f64::max);
    // the loading ends at the first step at or past the loading time: within one step of 0.71
    assert!((0.709..0.712).contains(&peak), "largest strain {peak}");
    let (lo, hi) = c[2]
        .iter()
        .fold((f64::INFINITY, 0.0_f64), |(a, b), &x| (a.min(x), b.max(x)));
    assert!(hi > 2.0 * lo, "dt between {lo} and {hi} s: not adaptive");
    assert!(
        out.stdout.contains("compaction: unloaded at"),
        "{}",
        out.stdout
    );
}

#[test]
fn adaptive_step_runs_where_the_fixed_one_goes_unstable() {
    let deck = repo().join("tests/adaptive/compaction-316.in");
    let tests = repo().join("tests");
    let t = tests.to_str().unwrap();
    // fixed 0.2 x Rayleigh: the stability watch stops it
    let dir = scratch("adaptive", "fixed");
    let fixed = mcdem(&dir, &deck, &[("tests", t)], false);
    assert!(!fixed.ok, "{}", fixed.stdout);
    assert!(
        fixed
            .stderr
            .contains("the time step 2.552e-8 s reached C = 1."),
        "{}",
        fixed.stderr
    );
    // adaptive from the same first step
    let dir_a = scratch("adaptive", "adapt");
    let adaptive = mcdem(&dir_a, &deck, &[("tests", t), ("adapt", "0.15")], true);
    assert!(adaptive.ok, "{}\n{}", adaptive.stdout, adaptive.stderr);
    assert!(
        adaptive.stdout.contains("fix halt end: v_t = "),
        "{}",
        adaptive.stdout
    );
    // the reference: 0.5 ns fixed (C at most 0.06 of 2/omega_max at the end)
    let dir_r = scratch("adaptive", "reference");
    let reference = mcdem(&dir_r, &deck, &[("tests", t), ("dt", "0.5e-9")], true);
    assert!(reference.ok, "{}", reference.stderr);
    let a = columns(
        &dir_a.join("run.csv"),
        &["strain", "sigma_top_Pa", "dt_over_2_omega", "time_s"],
    );
    let r = columns(
        &dir_r.join("run.csv"),
        &["strain", "sigma_top_Pa", "dt_over_2_omega", "time_s"],
    );
    let c = finite_max(&a[2]);
    assert!(c <= 0.15, "C {c}");
    let c_ref = finite_max(&r[2]);
    assert!(c_ref <= 0.06, "reference C {c_ref}");
    // both end at the loading time 1.6e-4 s (the adaptive run within one step past it)
    let (ta, tr) = (*a[3].last().unwrap(), *r[3].last().unwrap());
    assert!((ta - 1.6e-4) >= -1e-12 && ta - 1.6e-4 < 3e-8, "{ta}");
    assert!((tr / 1.6e-4 - 1.0).abs() < 1e-9, "{tr}");
    let (sa, sr) = (*a[1].last().unwrap(), *r[1].last().unwrap());
    let rel = (sa / sr - 1.0).abs();
    println!(
        "sigma_top at the end: adaptive {sa:.6e} Pa, 0.5 ns {sr:.6e} Pa ({:+.3} %)",
        100.0 * (sa / sr - 1.0)
    );
    assert!(
        rel < 0.03,
        "adaptive {sa} Pa against the 0.5 ns reference {sr} Pa"
    );
}

#[test]
fn collision_keeps_second_order() {
    let deck = repo().join("tests/hard-physics/collision.in");
    // Hertz without damping (the deck's defaults): E = KE + (2/5) k1 δ^(5/2) is conserved
    let (r, v, rho) = (1e-4_f64, 0.1_f64, 1541.1_f64);
    let m = 4.0 / 3.0 * std::f64::consts::PI * r.powi(3) * rho;
    let ke0 = m * v * v;
    let estar = 2.58e8 / (2.0 * (1.0 - 0.09));
    let k1 = 4.0 / 3.0 * estar * (r / 2.0).sqrt();
    let fractions = [0.00125, 0.0025, 0.005, 0.01];
    let (mut rebound, mut energy) = (Vec::new(), Vec::new());
    for f in fractions {
        let dir = scratch("adaptive", &format!("collision-{f}"));
        let fs = f.to_string();
        let out = mcdem(&dir, &deck, &[("adapt", &fs), ("every", "1")], false);
        assert!(out.ok, "{}", out.stderr);
        // dt moved: from the deck's 10 ns up to the Rayleigh cap and down in contact
        assert!(out.stdout.contains("fix halt end"), "{}", out.stdout);
        let last: Vec<f64> = out
            .stdout
            .lines()
            .find_map(|l| l.strip_prefix("collision: "))
            .unwrap()
            .split_whitespace()
            .filter_map(|w| w.parse().ok())
            .collect();
        assert_eq!(last[0], -last[1], "momentum");
        rebound.push((last[1] / v - 1.0).abs());
        let text = std::fs::read_to_string(dir.join("collision.txt")).unwrap();
        let mut worst: f64 = 0.0;
        let mut in_contact = 0;
        for l in text.lines().skip(1) {
            let row: Vec<f64> = l.split_whitespace().map(|w| w.parse().unwrap()).collect();
            let d = row[1].max(0.0);
            if d > 0.0 {
                in_contact += 1;
            }
            let e = row[4] + 0.4 * k1 * d * d * d.sqrt();
            worst = worst.max((e / ke0 - 1.0).abs());
        }
        assert!(in_contact > 20, "{in_contact} steps in contact");
        energy.push(worst);
    }
    let (pr, pe) = (
        log_slope(&fractions, &rebound),
        log_slope(&fractions, &energy),
    );
    println!("F {fractions:?}: rebound errors {rebound:?} (order {pr:.2}), energy errors in contact {energy:?} (order {pe:.2})");
    assert!(pe >= 1.8 && pr >= 1.8, "orders {pr} {pe}");
    assert!(
        rebound[1] < 1e-6 && energy[1] < 1e-5,
        "{rebound:?} {energy:?}"
    );
}
