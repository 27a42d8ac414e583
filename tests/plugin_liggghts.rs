//! The LIGGGHTS plugin (liggghts-plugin/) against the Rust law: each test runs one deck of
//! tests/liggghts with the launcher `liggghts-mcdem` and replays the same prescribed motion
//! through `PairLaw::evaluate`, step by step, with the inputs the plugin hands over (m* as
//! mass_i against an immovable partner, the lagged stress trace, the history advanced only
//! outside LIGGGHTS' setup passes). The force series must agree to 1e-9 of their magnitude
//! (floored at 1e-6 of the column's range): what differs is only how LIGGGHTS rounds positions.
//!
//! The launcher is `$MCDEM_LIGGGHTS`, else liggghts-plugin/build/liggghts-mcdem (build it with
//! `make -C liggghts-plugin`). Skipped when it is missing, unless MCDEM_REQUIRE_LIGGGHTS=1.
//! Deck constants below must match the decks.

mod common;

use std::path::Path;
use std::process::Command;
use std::sync::atomic::{AtomicUsize, Ordering};

use common::{launcher, law, repo, wall_law};
use mcdem::law::stress::particle_volume;
use mcdem::law::{ContactHistory, ContactInput, Options, PairCoefficients, Rolling, Tangential};
use nalgebra::Vector3;

const RADIUS: f64 = 1e-4;
const DENSITY: f64 = 1541.1;
const DT: f64 = 1e-8;

/// Runs tests/liggghts/`deck`.in with `-var` pairs in a fresh directory and reads the table
/// `output` (header line skipped).
fn run_deck(launcher: &Path, deck: &str, vars: &[(&str, &str)], output: &str) -> Vec<Vec<f64>> {
    static RUNS: AtomicUsize = AtomicUsize::new(0);
    let run = RUNS.fetch_add(1, Ordering::SeqCst);
    let dir =
        std::env::temp_dir().join(format!("mcdem-plugin-{deck}-{}-{run}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let decks = repo().join("tests/liggghts");
    let mut cmd = Command::new(launcher);
    cmd.current_dir(&dir)
        .arg("-in")
        .arg(decks.join(format!("{deck}.in")))
        .arg("-var")
        .arg("deckdir")
        .arg(&decks)
        .args(["-log", "log.liggghts"]);
    for (name, value) in vars {
        cmd.args(["-var", name, value]);
    }
    let out = cmd.output().expect("run liggghts-mcdem");
    common::assert_ran(&out, &format!("{deck}: liggghts-mcdem"));
    let text = std::fs::read_to_string(dir.join(output)).unwrap();
    let rows = common::table_rows(&text);
    let _ = std::fs::remove_dir_all(&dir);
    rows
}

/// The per-atom mass LIGGGHTS' `set density` gives a sphere.
fn sphere_mass(radius: f64) -> f64 {
    4.0 * std::f64::consts::PI / 3.0 * radius * radius * radius * DENSITY
}

/// materials_two_types.in with its default variables (k2k1 120, kck1 0.5, phif 0.99, beta 0,
/// f0 0, e 0.352, mu 0.561, mur 0.3), overridable like the deck's -var.
fn coefficients(restitution: f64, beta: f64) -> PairCoefficients {
    common::paper_coefficients(restitution, beta)
}

/// |a - b| <= 1e-9 max(|a|, |b|, 1e-6 * scale), with a message naming the row.
fn assert_close(what: &str, step: f64, liggghts: f64, rust: f64, scale: f64) {
    let tol = 1e-9 * liggghts.abs().max(rust.abs()).max(1e-6 * scale);
    assert!(
        (liggghts - rust).abs() <= tol,
        "{what} at step {step}: LIGGGHTS {liggghts:e}, Rust law {rust:e} (diff {:e})",
        (liggghts - rust).abs()
    );
}

fn column_scale(rows: &[Vec<f64>], col: usize) -> f64 {
    rows.iter().map(|r| r[col].abs()).fold(0.0, f64::max)
}

/// A prescribed-motion segment of `fix move linear`: `steps` steps at velocity `velocity`
/// (one value per moving body), positions X0 + V (n dt) from the segment's start.
struct Segment {
    steps: i64,
    velocity: Vec<f64>,
}

/// The load 5 µm / unload 0.8 µm / reload 1.8 µm / separate 6.5 µm chain of both decks:
/// `closing` the velocities (one per body) that load the contact, `steps(d)` the steps to move d.
fn load_unload_reload(closing: &[f64], steps: impl Fn(f64) -> i64) -> Vec<Segment> {
    let opening: Vec<f64> = closing.iter().map(|v| -v).collect();
    let opening = opening.as_slice();
    [
        (5e-6, closing),
        (0.8e-6, opening),
        (1.8e-6, closing),
        (6.5e-6, opening),
    ]
    .into_iter()
    .map(|(d, velocity)| Segment {
        steps: steps(d),
        velocity: velocity.to_vec(),
    })
    .collect()
}

/// The positions (one coordinate per body) at every step 1..=total of a chain of segments,
/// as fix move linear computes them, with the velocities in force at that step.
fn prescribed_path(start: &[f64], segments: &[Segment]) -> Vec<(Vec<f64>, Vec<f64>)> {
    let mut path = Vec::new();
    let mut origin = start.to_vec();
    for seg in segments {
        let mut x = origin.clone();
        for n in 1..=seg.steps {
            let delta = n as f64 * DT;
            x = origin
                .iter()
                .zip(&seg.velocity)
                .map(|(x0, v)| x0 + v * delta)
                .collect();
            path.push((x.clone(), seg.velocity.clone()));
        }
        origin = x;
    }
    path
}

/// two_particle_normal.in: head-on load 5 um / unload to 4.2 / reload to 6 / separate, both
/// spheres moving at v = 0.005 m/s; column 3 is the force on sphere 2 along +x (= Fn).
fn two_particle_case(restitution: f64) {
    let Some(launcher) = launcher("skipped (make -C liggghts-plugin)") else {
        return;
    };
    let e = format!("{restitution}");
    let rows = run_deck(
        &launcher,
        "two_particle_normal",
        &[("e", e.as_str())],
        "normal_force.txt",
    );
    let v = 0.005;
    let n = |d: f64| (d / (2.0 * v * DT)).round() as i64;
    let segments = load_unload_reload(&[v, -v], n);
    let path = prescribed_path(&[-RADIUS, RADIUS], &segments);
    let law = law(coefficients(restitution, 0.0), Options::default());
    let m = sphere_mass(RADIUS);
    let meff = m * m / (m + m);
    let mut history = ContactHistory::default();
    let mut forces = vec![0.0; path.len() + 1];
    for (k, (x, vel)) in path.iter().enumerate() {
        // i = sphere 1, j = sphere 2 (LIGGGHTS' half neighbour list)
        let delx = x[0] - x[1];
        let r = (delx * delx).sqrt();
        let input = ContactInput {
            normal: Vector3::new(delx * (1.0 / r), 0.0, 0.0),
            overlap: 2.0 * RADIUS - r,
            radius_i: RADIUS,
            radius_j: RADIUS,
            mass_i: meff,
            mass_j: 0.0,
            velocity_i: Vector3::new(vel[0], 0.0, 0.0),
            velocity_j: Vector3::new(vel[1], 0.0, 0.0),
            dt: DT,
            update_history: true,
            ..Default::default()
        };
        forces[k + 1] = law.evaluate(&input, &mut history).unwrap().normal_force;
    }
    let scale = column_scale(&rows, 3);
    assert_eq!(rows.last().unwrap()[0] as usize, path.len());
    for row in &rows {
        assert_close("Fn", row[0], row[3], forces[row[0] as usize], scale);
        assert_close("-Fn", row[0], -row[2], forces[row[0] as usize], scale);
    }
}

#[test]
fn two_particle_load_unload_reload_pull_off_undamped() {
    two_particle_case(1.0);
}

#[test]
fn two_particle_load_unload_reload_pull_off_damped() {
    two_particle_case(0.352);
}

/// wall_normal.in with the zplane primitive and the STL plate: the same path against a type-2
/// wall at 0.01 m/s; column 2 is fz on the sphere (= Fn), column 3 its stress trace T.
fn wall_case(wall_style: &str) {
    let Some(launcher) = launcher("skipped (make -C liggghts-plugin)") else {
        return;
    };
    let output = format!("wall_{wall_style}.txt");
    let rows = run_deck(&launcher, "wall_normal", &[("wall", wall_style)], &output);
    let v = 0.01;
    let n = |d: f64| (d / (v * DT)).round() as i64;
    let segments = load_unload_reload(&[-v], n);
    let path = prescribed_path(&[RADIUS], &segments);
    let law = wall_law(coefficients(0.352, 0.0), Options::default());
    let m = sphere_mass(RADIUS);
    let volume = particle_volume(RADIUS);
    let mut history = ContactHistory::default();
    let mut forces = vec![0.0; path.len() + 1];
    // T printed at step s is S(s - 1) / V (the sphere's only contact is the wall)
    let mut traces = vec![0.0; path.len() + 2];
    for (k, (z, vel)) in path.iter().enumerate() {
        let input = ContactInput {
            normal: Vector3::z(),
            overlap: RADIUS - z[0],
            radius_i: RADIUS,
            mass_i: m,
            velocity_i: Vector3::new(0.0, 0.0, vel[0]),
            dt: DT,
            update_history: true,
            ..Default::default()
        };
        let out = law.evaluate(&input, &mut history).unwrap();
        forces[k + 1] = out.normal_force;
        traces[k + 2] = out.stress_i / volume;
    }
    let (f_scale, t_scale) = (column_scale(&rows, 2), column_scale(&rows, 3));
    for row in &rows {
        let step = row[0] as usize;
        assert_close("wall Fn", row[0], row[2], forces[step], f_scale);
        assert_close("wall-only T", row[0], row[3], traces[step], t_scale);
    }
}

#[test]
fn sphere_pressed_into_zplane() {
    wall_case("plane");
}

#[test]
fn sphere_pressed_into_stl_plate() {
    wall_case("mesh");
}

/// oblique_sliding.in (docs/model.md T11 set-up, plastic law k2/k1 = 120): LIGGGHTS' own
/// tangential history and CDT rolling act on the plugin's normal force; the Rust law computes
/// all three. Columns: 3 = f_y on 1, 4 = torque z on 1, 5 = torque z on 2.
#[test]
fn oblique_sliding_tangential_and_rolling() {
    let Some(launcher) = launcher("skipped (make -C liggghts-plugin)") else {
        return;
    };
    let rows = run_deck(&launcher, "oblique_sliding", &[], "sliding.txt");
    let options = Options {
        tangential: Tangential::History,
        rolling: Rolling::Cdt,
        ..Options::default()
    };
    let law = law(coefficients(0.352, 0.0), options);
    let m = sphere_mass(RADIUS);
    let meff = m * m / (m + m);
    let mut history = ContactHistory::default();
    let mut results = vec![[0.0; 3]]; // results[step]; nothing at step 0
    for step in 1..=12003usize {
        // sphere 1 rests at the origin; sphere 2 slides along +y, then spins about z
        let (y2, vy2, wz2) = if step <= 12000 {
            (0.01 * (step as f64 * DT), 0.01, 0.0)
        } else {
            (0.01 * (12000.0 * DT), 0.0, 100.0)
        };
        let (delx, dely) = (0.0 - 1.98e-4, 0.0 - y2);
        let r = (delx * delx + dely * dely).sqrt();
        let rinv = 1.0 / r;
        let input = ContactInput {
            normal: Vector3::new(delx * rinv, dely * rinv, 0.0),
            overlap: 2.0 * RADIUS - r,
            radius_i: RADIUS,
            radius_j: RADIUS,
            mass_i: meff,
            mass_j: 0.0,
            velocity_j: Vector3::new(0.0, vy2, 0.0),
            omega_j: Vector3::new(0.0, 0.0, wz2),
            dt: DT,
            update_history: true,
            ..Default::default()
        };
        let out = law.evaluate(&input, &mut history).unwrap();
        results.push([out.force_i.y, out.torque_i.z, out.torque_j.z]);
    }
    let scales = [
        column_scale(&rows, 3),
        column_scale(&rows, 4),
        column_scale(&rows, 5),
    ];
    for row in &rows {
        let step = row[0] as usize;
        for (k, what) in ["f_y on 1", "torque_z on 1", "torque_z on 2"]
            .iter()
            .enumerate()
        {
            assert_close(what, row[0], row[3 + k], results[step][k], scales[k]);
        }
    }
}

/// fcc_affine.in (docs/model.md T8): static fcc at d = 190 um with beta = 1.3. T of atom 1 printed
/// at step s is the trace built from the forces of step s - 1, which used T(s - 2); all 12
/// contacts are equal.
#[test]
fn fcc_lattice_explicit_lagged_trace() {
    let Some(launcher) = launcher("skipped (make -C liggghts-plugin)") else {
        return;
    };
    let rows = run_deck(&launcher, "fcc_affine", &[], "fcc_affine.txt");
    let law = law(coefficients(0.352, 1.3), Options::default());
    let m = sphere_mass(RADIUS);
    let volume = particle_volume(RADIUS);
    let overlap = 2.0 * RADIUS - 1.9e-4;
    let mut traces = vec![0.0]; // traces[s] = T printed at step s; T(step 0) = 0
    let mut history = ContactHistory::default();
    for step in 0..rows.len() {
        let t = traces[step];
        let input = ContactInput {
            normal: Vector3::x(),
            overlap,
            radius_i: RADIUS,
            radius_j: RADIUS,
            mass_i: m * m / (m + m),
            trace_i: t,
            trace_j: t,
            dt: DT,
            update_history: step > 0, // step 0 is LIGGGHTS' setup pass
            ..Default::default()
        };
        let out = law.evaluate(&input, &mut history).unwrap();
        traces.push(12.0 * out.stress_i / volume);
    }
    let scale = column_scale(&rows, 1);
    for row in &rows {
        let step = row[0] as usize;
        assert_close("T of atom 1", row[0], row[1], traces[step], scale);
        assert_close("T of atom 50", row[0], row[2], traces[step], scale);
    }
    // docs/model.md T8: T -> 1.294076e7 Pa
    let last = rows.last().unwrap()[1];
    assert!((last / 1.294076e7 - 1.0).abs() < 1e-6, "T8 limit {last:e}");
}

/// radius_change.in: the radius of sphere 2 changes between runs while the contact persists;
/// every step's force must be the Rust law's for the radii of that run (the plugin's stored
/// per-contact constants are made again), with δ_max carried over.
#[test]
fn contact_constants_follow_a_radius_change() {
    let Some(launcher) = launcher("skipped (make -C liggghts-plugin)") else {
        return;
    };
    let nrun = 20usize;
    let rows = run_deck(
        &launcher,
        "radius_change",
        &[("nrun", &nrun.to_string())],
        "radius_change.txt",
    );
    let law = law(coefficients(0.352, 0.0), Options::default());
    // fix print writes steps 1..=nrun of each run (the history advances at every step, not
    // in the setup pass of a run)
    assert_eq!(rows.len(), 3 * nrun, "rows printed");
    let distance = 0.99e-4 - -0.99e-4;
    let mut history = ContactHistory::default();
    let mut last = Vec::new();
    let scale = column_scale(&rows, 1);
    for (run, diameter) in [2e-4, 2.02e-4, 2.016e-4].into_iter().enumerate() {
        let (r1, r2) = (RADIUS, 0.5 * diameter);
        let input = ContactInput {
            normal: -Vector3::x(),
            overlap: (r1 + r2) - distance,
            radius_i: r1,
            radius_j: r2,
            mass_i: sphere_mass(r1),
            mass_j: sphere_mass(r2),
            dt: DT,
            ..Default::default()
        };
        for row in &rows[run * nrun..(run + 1) * nrun] {
            let f = law.evaluate(&input, &mut history).unwrap().normal_force;
            assert_close("f2x", row[0], row[1], f, scale);
        }
        last.push(rows[(run + 1) * nrun - 1][1]);
    }
    // the three runs are different contacts: a stale R* would have shown
    assert!(last[1] > last[0] && last[2] < last[1] && last[2] > 0.0);
}
