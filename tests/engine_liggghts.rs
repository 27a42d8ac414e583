//! The engine against LIGGGHTS' built-in `hertz tangential history` on the same scenes
//! (integration order, wall and mesh contacts, moving mesh, gravity, rotation): the force
//! series must agree to 1e-9 of their range. The elastic Hertz pair law of `mcdem::law`
//! (k2 = k1, β = 0) is LIGGGHTS `hertz` (docs/model.md T1, T11), so no plugin is needed.
//!
//! Skipped when `liggghts` is not installed, unless MCDEM_REQUIRE_LIGGGHTS=1.

mod engine_support;

use std::path::Path;
use std::process::Command;

use engine_support::*;
use mcdem::engine::{MeshHandle, Simulation, TriMesh, GROUP_ALL};
use nalgebra::Vector3;

const MATERIALS: &str = "\
fix m1 all property/global youngsModulus peratomtype 2.58e8 7.62e10
fix m2 all property/global poissonsRatio peratomtype 0.3 0.31
fix m3 all property/global coefficientRestitution peratomtypepair 2 0.5 0.4 0.4 0.4
fix m4 all property/global coefficientFriction peratomtypepair 2 0.5 0.3 0.3 0.3
";

const HEADER: &str = "\
units si
atom_style granular
atom_modify map array
newton off
communicate single vel yes
hard_particles yes
";

fn run_liggghts(dir: &Path, deck: &str, output: &str) -> Vec<Vec<f64>> {
    std::fs::write(dir.join("deck.in"), deck).unwrap();
    let out = Command::new("liggghts")
        .args(["-in", "deck.in", "-log", "log.liggghts"])
        .current_dir(dir)
        .output()
        .expect("run liggghts");
    assert_ran(&out, "liggghts");
    std::fs::read_to_string(dir.join(output))
        .unwrap()
        .lines()
        .filter(|l| !l.starts_with('#') && !l.trim().is_empty())
        .map(|l| l.split_whitespace().map(|v| v.parse().unwrap()).collect())
        .collect()
}

/// Compare column `c` (≥ 1; column 0 is the step) of both series to `tol` of its range.
fn compare(name: &str, reference: &[Vec<f64>], ours: &[Vec<f64>], tol: f64) {
    assert_eq!(reference.len(), ours.len(), "{name}: number of steps");
    for c in 1..reference[0].len() {
        let scale = reference.iter().map(|r| r[c].abs()).fold(0.0, f64::max);
        let worst = reference
            .iter()
            .zip(ours)
            .map(|(a, b)| (a[c] - b[c]).abs())
            .fold(0.0, f64::max);
        println!("{name} column {c}: max |LIGGGHTS| = {scale:e}, max |diff| = {worst:e}");
        assert!(
            worst <= tol * scale.max(1e-300),
            "{name} column {c}: difference {worst:e} exceeds {tol:e} of {scale:e}"
        );
    }
}

/// Time step (s) and neighbour skin (m) of both engines.
const DT: f64 = 1e-8;
const SKIN: f64 = 2e-5;

/// A box from `lo` to `hi`, periodic where `periodic`, with [`MATERIALS`] and the elastic Hertz
/// laws: the LIGGGHTS deck's set-up (up to the atoms) and the engine's simulation of the same.
fn scene(lo: [f64; 3], hi: [f64; 3], periodic: [bool; 3]) -> (String, Simulation) {
    let boundary = periodic.map(|p| if p { "p" } else { "f" }).join(" ");
    let block: Vec<String> = (0..3)
        .flat_map(|a| [lo[a], hi[a]])
        .map(|v| format!("{v:e}"))
        .collect();
    let deck = format!(
        "{HEADER}boundary {boundary}
region box block {} units box
create_box 2 box
neighbor {SKIN:e} bin
neigh_modify delay 0
{MATERIALS}pair_style gran model hertz tangential history
pair_coeff * *
timestep {DT:e}
",
        block.join(" ")
    );
    let sim = simulation(
        domain(lo, hi, periodic),
        hertz_laws(0.5, 0.5, 0.4, 0.3),
        DT,
        SKIN,
    );
    (deck, sim)
}

/// The engine's value of a printed LIGGGHTS value: `NAME[ID]` of atom ID (`fx`, `tqz`, `vx`,
/// `omegay`, `z`, …; the atoms are in creation order in both engines), or `f_plate[K]`, component
/// K of the force on `plate`.
fn engine_value(sim: &Simulation, value: &str, plate: Option<MeshHandle>) -> f64 {
    let (name, k) = value
        .strip_suffix(']')
        .and_then(|v| v.split_once('['))
        .unwrap_or_else(|| panic!("not NAME[K]: {value}"));
    let k: usize = k.parse().unwrap();
    if name == "f_plate" {
        return sim.mesh_force(plate.expect("a plate"))[k - 1];
    }
    let p = &sim.particles;
    let (field, axis) = name.split_at(name.len() - 1);
    let vectors = match field {
        "f" => &p.force,
        "tq" => &p.torque,
        "v" => &p.velocity,
        "omega" => &p.omega,
        "" => &p.position,
        _ => panic!("no engine value for {value}"),
    };
    let axis = "xyz"
        .find(axis)
        .unwrap_or_else(|| panic!("axis of {value}"));
    vectors[k - 1][axis]
}

/// Run `deck` (set-up, atoms, integration) in LIGGGHTS for `steps` steps, printing the step and
/// the `values` every step, and `sim` as long, keeping the same values ([`engine_value`]);
/// compare the series to 1e-9 of each column's range.
fn matches_liggghts(
    name: &str,
    dir: &Path,
    deck: &str,
    sim: &mut Simulation,
    steps: usize,
    values: &[&str],
    plate: Option<MeshHandle>,
) {
    let mut deck = format!("{deck}variable step equal step\n");
    let mut print = String::from("${step}");
    for (k, v) in values.iter().enumerate() {
        deck += &format!("variable c{k} equal {v}\n");
        print += &format!(" ${{c{k}}}");
    }
    deck += &format!("fix out all print 1 \"{print}\" file out.txt screen no\nrun {steps}\n");
    let reference = run_liggghts(dir, &deck, "out.txt");
    let ours = record(sim, steps, |sim| {
        std::iter::once(sim.current_step() as f64)
            .chain(values.iter().map(|v| engine_value(sim, v, plate)))
            .collect()
    });
    compare(name, &reference, &ours, 1e-9);
}

/// An oblique collision of two spinning spheres under `nve/sphere`.
#[test]
fn oblique_pair_collision_matches_liggghts() {
    if !liggghts_available() {
        eprintln!("skipped: liggghts not installed");
        return;
    }
    let (set_up, mut sim) = scene([-5e-4, -3e-4, -3e-4], [5e-4, 3e-4, 3e-4], [false; 3]);
    let deck = format!(
        "{set_up}create_atoms 1 single -1.05e-4 0 0 units box
create_atoms 1 single  1.05e-4 3e-5 0 units box
set atom * diameter 2e-4 density 1541.1
set atom 1 vx 0.5
set atom 2 vx -0.2 omegaz 50
fix integr all nve/sphere
"
    );
    let dir = scratch("engine", "pair");
    sim.add_particle(&sphere(1, R, [-1.05e-4, 0.0, 0.0], [0.5, 0.0, 0.0]))
        .unwrap();
    let mut s2 = sphere(2, R, [1.05e-4, 3e-5, 0.0], [-0.2, 0.0, 0.0]);
    s2.omega = Vector3::new(0.0, 0.0, 50.0);
    sim.add_particle(&s2).unwrap();
    sim.add_nve_sphere(GROUP_ALL);
    let values = ["fx[1]", "fy[1]", "tqz[1]", "tqz[2]", "vx[2]", "omegaz[1]"];
    matches_liggghts("pair", &dir, &deck, &mut sim, 3000, &values, None);
    std::fs::remove_dir_all(dir).ok();
}

/// A sphere bouncing on a primitive floor under gravity, and a sphere pressed by a moving
/// two-triangle mesh plate that spans the periodic box; the plate force is `f_plate[3]`.
#[test]
fn walls_moving_mesh_and_gravity_match_liggghts() {
    if !liggghts_available() {
        eprintln!("skipped: liggghts not installed");
        return;
    }
    let dir = scratch("engine", "wall");
    let plate = TriMesh::rectangle(2, 4.3e-4, [0.0, 0.0], [6e-4, 6e-4]);
    std::fs::write(dir.join("plate.stl"), plate.to_ascii_stl("plate")).unwrap();
    let (set_up, mut sim) = scene([0.0, 0.0, -1e-4], [6e-4, 6e-4, 8e-4], [true, true, false]);
    let deck = format!(
        "{set_up}fix floor all wall/gran model hertz tangential history primitive type 2 zplane 0.0
fix plate all mesh/surface/stress file plate.stl type 2
fix top all wall/gran model hertz tangential history mesh n_meshes 1 meshes plate
fix mv all move/mesh mesh plate linear 0 0 -0.2
create_atoms 1 single 3e-4 3e-4 1.05e-4 units box
create_atoms 1 single 2.0e-4 3.1e-4 3.25e-4 units box
set atom * diameter 2e-4 density 1541.1
set atom 1 vz -0.3 vx 0.1
set atom 2 vx 0.3 vz 0.1
fix integr all nve/sphere
fix grav all gravity 9.81 vector 0 0 -1
"
    );
    add_floor(&mut sim);
    let mesh = TriMesh::read_stl(dir.join("plate.stl")).unwrap();
    let plate = sim.add_mesh(&mesh, 2, GROUP_ALL).unwrap();
    sim.add_move_mesh_linear(plate, Vector3::new(0.0, 0.0, -0.2))
        .unwrap();
    sim.add_particle(&sphere(1, R, [3e-4, 3e-4, 1.05e-4], [0.1, 0.0, -0.3]))
        .unwrap();
    sim.add_particle(&sphere(2, R, [2e-4, 3.1e-4, 3.25e-4], [0.3, 0.0, 0.1]))
        .unwrap();
    sim.add_nve_sphere(GROUP_ALL);
    gravity_down(&mut sim, 9.81);
    let values = [
        "fx[1]",
        "fz[1]",
        "fx[2]",
        "fz[2]",
        "f_plate[3]",
        "z[2]",
        "omegay[1]",
    ];
    matches_liggghts("walls", &dir, &deck, &mut sim, 6000, &values, Some(plate));
    std::fs::remove_dir_all(dir).ok();
}
