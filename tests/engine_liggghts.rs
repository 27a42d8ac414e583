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
use mcdem::engine::{TriMesh, GROUP_ALL};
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

/// An oblique collision of two spinning spheres under `nve/sphere`.
#[test]
fn oblique_pair_collision_matches_liggghts() {
    if !liggghts_available() {
        eprintln!("skipped: liggghts not installed");
        return;
    }
    let deck = format!(
        "{HEADER}boundary f f f
region box block -5e-4 5e-4 -3e-4 3e-4 -3e-4 3e-4 units box
create_box 2 box
neighbor 2e-5 bin
neigh_modify delay 0
{MATERIALS}pair_style gran model hertz tangential history
pair_coeff * *
timestep 1e-8
create_atoms 1 single -1.05e-4 0 0 units box
create_atoms 1 single  1.05e-4 3e-5 0 units box
set atom * diameter 2e-4 density 1541.1
set atom 1 vx 0.5
set atom 2 vx -0.2 omegaz 50
fix integr all nve/sphere
variable step equal step
variable f1x equal fx[1]
variable f1y equal fy[1]
variable t1z equal tqz[1]
variable t2z equal tqz[2]
variable v2x equal vx[2]
variable w1z equal omegaz[1]
fix out all print 1 \"${{step}} ${{f1x}} ${{f1y}} ${{t1z}} ${{t2z}} ${{v2x}} ${{w1z}}\" file out.txt screen no
run 3000
"
    );
    let dir = scratch("engine", "pair");
    let reference = run_liggghts(&dir, &deck, "out.txt");

    let mut sim = simulation(
        domain([-5e-4, -3e-4, -3e-4], [5e-4, 3e-4, 3e-4], [false; 3]),
        hertz_laws(0.5, 0.5, 0.4, 0.3),
        1e-8,
        2e-5,
    );
    sim.add_particle(&sphere(1, R, [-1.05e-4, 0.0, 0.0], [0.5, 0.0, 0.0]))
        .unwrap();
    let mut s2 = sphere(2, R, [1.05e-4, 3e-5, 0.0], [-0.2, 0.0, 0.0]);
    s2.omega = Vector3::new(0.0, 0.0, 50.0);
    sim.add_particle(&s2).unwrap();
    sim.add_nve_sphere(GROUP_ALL);
    let ours = record(&mut sim, 3000, |sim| {
        let p = &sim.particles;
        vec![
            sim.current_step() as f64,
            p.force[0].x,
            p.force[0].y,
            p.torque[0].z,
            p.torque[1].z,
            p.velocity[1].x,
            p.omega[0].z,
        ]
    });
    compare("pair", &reference, &ours, 1e-9);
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
    let deck = format!(
        "{HEADER}boundary p p f
region box block 0 6e-4 0 6e-4 -1e-4 8e-4 units box
create_box 2 box
neighbor 2e-5 bin
neigh_modify delay 0
{MATERIALS}pair_style gran model hertz tangential history
pair_coeff * *
timestep 1e-8
fix floor all wall/gran model hertz tangential history primitive type 2 zplane 0.0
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
variable step equal step
variable f1x equal fx[1]
variable f1z equal fz[1]
variable f2x equal fx[2]
variable f2z equal fz[2]
variable pz equal f_plate[3]
variable z2 equal z[2]
variable w1y equal omegay[1]
fix out all print 1 \"${{step}} ${{f1x}} ${{f1z}} ${{f2x}} ${{f2z}} ${{pz}} ${{z2}} ${{w1y}}\" file out.txt screen no
run 6000
"
    );
    let reference = run_liggghts(&dir, &deck, "out.txt");

    let mut sim = simulation(
        domain([0.0, 0.0, -1e-4], [6e-4, 6e-4, 8e-4], [true, true, false]),
        hertz_laws(0.5, 0.5, 0.4, 0.3),
        1e-8,
        2e-5,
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
    let ours = record(&mut sim, 6000, |sim| {
        let p = &sim.particles;
        vec![
            sim.current_step() as f64,
            p.force[0].x,
            p.force[0].z,
            p.force[1].x,
            p.force[1].z,
            sim.mesh_force(plate).z,
            p.position[1].z,
            p.omega[0].y,
        ]
    });
    compare("walls", &reference, &ours, 1e-9);
    std::fs::remove_dir_all(dir).ok();
}
