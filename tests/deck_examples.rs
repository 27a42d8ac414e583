//! The deck commands LIGGGHTS' example decks use beyond the compaction subset
//! (docs/deck-examples.md): `fix heat/gran`, `compute property/atom` with an atom-style
//! variable in `fix adapt`, `cohesion sjkr`, `region mesh/tet`, `fix insert/stream`,
//! `surface_vel`, `write_restart`/`read_restart`, `reset_timestep`, `fix momentum` and
//! `move/mesh rotate`, each on a tiny deck against the formula or count it must give.

mod common;

use mcdem::run::{run_deck_text, RunOptions};

fn opts() -> RunOptions {
    common::run_options(false)
}

/// A box, the tutorials' materials and `model hertz` (no gravity, no integration unless added).
const HEAD: &str = "atom_style granular
atom_modify map array
boundary f f f
newton off
units si
region reg block -0.02 0.02 -0.02 0.02 0. 0.06 units box
create_box 1 reg
neighbor 0.002 bin
neigh_modify delay 0
fix m1 all property/global youngsModulus peratomtype 5.e6
fix m2 all property/global poissonsRatio peratomtype 0.45
fix m3 all property/global coefficientRestitution peratomtypepair 1 0.3
fix m4 all property/global coefficientFriction peratomtypepair 1 0.5
fix m5 all property/global cohesionEnergyDensity peratomtypepair 1 100000
timestep 0.00001
";

fn run(name: &str, deck: &str) -> (std::path::PathBuf, String) {
    run_at(common::scratch("deck-examples", name), name, deck)
}

/// The same in a scratch folder made (and filled) by the caller.
fn run_at(dir: std::path::PathBuf, name: &str, deck: &str) -> (std::path::PathBuf, String) {
    let deck = deck.replace("DIR", dir.to_str().unwrap());
    let mut screen = Vec::new();
    run_deck_text(name, &deck, &[], &opts(), &mut screen)
        .unwrap_or_else(|e| panic!("{name}: {e}\n{}", String::from_utf8_lossy(&screen)));
    (dir, String::from_utf8(screen).unwrap())
}

/// The error of a deck that must fail, as text.
fn run_error(name: &str, deck: &str) -> String {
    let e = run_deck_text(name, deck, &[], &opts(), &mut Vec::new()).unwrap_err();
    e.to_string()
}

/// The value after `key ` on the last line that has it.
fn printed(screen: &str, key: &str) -> f64 {
    let line = screen
        .lines()
        .rev()
        .find(|l| l.starts_with(key))
        .unwrap_or_else(|| panic!("no line '{key}' in\n{screen}"));
    line[key.len()..].trim().parse().unwrap()
}

/// Rows of the last snapshot of a `dump custom` text file.
fn last_rows(path: &std::path::Path) -> Vec<Vec<f64>> {
    let text = std::fs::read_to_string(path).unwrap();
    let start = text.rfind("ITEM: ATOMS").unwrap();
    text[start..]
        .lines()
        .skip(1)
        .map(|l| l.split_whitespace().map(|w| w.parse().unwrap()).collect())
        .collect()
}

/// Two spheres of radius 1 mm, 1.9 mm apart: the crossing circle's area.
fn lens_area() -> f64 {
    std::f64::consts::PI * (1e-6 - 0.0019f64.powi(2) / 4.0)
}

const PAIR: &str = "create_atoms 1 single 0 0 0.03
create_atoms 1 single 0.0019 0 0.03
set group all diameter 0.002 density 2500
";

#[test]
fn heat_flows_through_the_contact_as_liggghts_conducts_it() {
    let deck = format!(
        "{HEAD}pair_style gran model hertz tangential history
pair_coeff * *
fix ftco all property/global thermalConductivity peratomtype 10.
fix ftca all property/global thermalCapacity peratomtype 0.1
fix heat all heat/gran initial_temperature 300.
{PAIR}set atom 2 property/atom Temp 400.
variable e equal f_heat
dump d all custom 2 DIR/t.txt id f_Temp[0] f_heatFlux[0]
run 2
print \"E0 ${{e}}\"
"
    );
    let (dir, screen) = run("heat", &deck);
    let rows = last_rows(&dir.join("t.txt"));
    let hc = 4.0 * 10.0 * 10.0 / 20.0 * lens_area().sqrt();
    let mc = 2500.0 * 4.0 / 3.0 * std::f64::consts::PI * 1e-9 * 0.1;
    // step 1: the flows of the contact (T still 300 and 400); step 2: T moves by Q·Δt/(m c)
    // (about 10.6 K; the dump has 6 digits)
    let dt_k = 100.0 * hc * 1e-5 / mc;
    assert!(
        (rows[0][1] - (300.0 + dt_k)).abs() < 1e-3,
        "{rows:?} {dt_k}"
    );
    assert!(
        (rows[1][1] - (400.0 - dt_k)).abs() < 1e-3,
        "{rows:?} {dt_k}"
    );
    common::assert_rel(rows[0][2], (400.0 - 300.0 - 2.0 * dt_k) * hc, 1e-5);
    // the heat is conserved
    common::assert_rel(printed(&screen, "E0"), mc * 700.0, 1e-10);
    assert!(run_error(
        "noheat",
        &format!("{HEAD}{PAIR}set atom 2 property/atom Temp 400.\n")
    )
    .contains("no fix heat/gran"));
}

#[test]
fn fix_adapt_grows_the_diameter_at_setup_and_every_n_steps() {
    let deck = format!(
        "{HEAD}pair_style gran model hertz tangential history
pair_coeff * *
create_atoms 1 single 0 0 0.03
set atom 1 diameter 0.002 density 2500
compute rad all property/atom radius
variable d atom 1.01*2*c_rad
fix grow all adapt 2 atom diameter v_d
dump d all custom 10 DIR/r.txt id radius mass
run 10
"
    );
    let (dir, _) = run("adapt", &deck);
    let rows = last_rows(&dir.join("r.txt"));
    // the set-up and steps 2, 4, 6, 8, 10: six changes; the density stays
    let r = 1e-3 * 1.01f64.powi(6);
    common::assert_rel(rows[0][1], r, 1e-5);
    common::assert_rel(
        rows[0][2],
        2500.0 * 4.0 / 3.0 * std::f64::consts::PI * r.powi(3),
        1e-5,
    );
    let e = run_error("adapt-global", &format!("{HEAD}compute rad all property/atom radius\nvariable v equal c_rad\nprint \"$(v_v)\"\n"));
    assert!(e.contains("is per-atom"), "{e}");
}

#[test]
fn cohesion_sjkr_adds_k_times_the_crossing_area() {
    let force = |cohesion: &str| {
        let deck = format!(
            "{HEAD}pair_style gran model hertz tangential history{cohesion}
pair_coeff * *
{PAIR}variable f equal fx[1]
run 0
print \"F ${{f}}\"
"
        );
        printed(&run("coh", &deck).1, "F")
    };
    let with = force(" cohesion sjkr");
    let without = force("");
    // sphere 1 is pulled towards sphere 2 (+x) by k·A
    common::assert_rel(with - without, 1e5 * lens_area(), 1e-6);
}

#[test]
fn mesh_tet_region_holds_the_lattice_points_strictly_inside() {
    let (dir, f) = common::scratch_file(
        "deck-examples",
        "tet",
        "t.vtk",
        "# vtk DataFile Version 2.0\nt\nASCII\nDATASET UNSTRUCTURED_GRID\nPOINTS 4 double\n0 0 0\n1 0 0\n0 1 0\n0 0 1\nCELLS 1 5\n4 0 1 2 3\nCELL_TYPES 1\n10\n",
    );
    let deck = format!(
        "units si\natom_style granular\nboundary f f f\nregion reg block -1 3 -1 3 -1 3 units box\ncreate_box 1 reg
region t mesh/tet file {} scale 2. move 0. 0. 0. rotate 0. 0. 0. units box
lattice sc 0.25
create_atoms 1 region t
print \"N $(count(all))\"
",
        f.display()
    );
    let (_, screen) = run_at(dir, "tet", &deck);
    // i, j, k >= 1 with i + j + k < 8 (points on the faces are outside): C(7, 3)
    assert_eq!(printed(&screen, "N"), 35.0);
}

#[test]
fn insert_stream_releases_the_particles_at_the_face_with_their_velocity() {
    let deck = format!(
        "{HEAD}pair_style gran model hertz tangential history
pair_coeff * *
{}dump d all custom 2000 DIR/s.txt id z vz
run 2000
",
        stream_fixes("all", 30, 100000)
    );
    let dir = common::scratch("deck-examples", "stream");
    face_stl(&dir);
    let (dir, screen) = run_at(dir, "stream", &deck);
    // the interval is 0.005 / (1 m/s · 1e-5 s) = 500 steps and 500 per packet: 30 at once
    assert!(
        screen.contains("inserted 30 particle templates"),
        "{screen}"
    );
    let rows = last_rows(&dir.join("s.txt"));
    assert_eq!(rows.len(), 30);
    for r in &rows {
        // released at the face at most one step's travel early, then 2000 steps at 1 m/s less
        // the time spent reaching the face; never above the face
        assert!(r[1] < 0.05 && r[1] > 0.05 - 0.02 - 1e-9, "{r:?}");
        assert_eq!(r[2], -1.0, "no force acts: the insertion velocity is kept");
    }
}

#[test]
fn surface_velocity_drags_a_resting_sphere() {
    let dir = common::scratch("deck-examples", "belt");
    let stl = "solid f\nfacet normal 0 0 1\nouter loop\nvertex -0.02 -0.02 0.01\nvertex 0.02 -0.02 0.01\nvertex 0.02 0.02 0.01\nendloop\nendfacet\nfacet normal 0 0 1\nouter loop\nvertex -0.02 -0.02 0.01\nvertex 0.02 0.02 0.01\nvertex -0.02 0.02 0.01\nendloop\nendfacet\nendsolid f\n";
    std::fs::write(dir.join("belt.stl"), stl).unwrap();
    let deck = format!(
        "{HEAD}pair_style gran model hertz tangential history
pair_coeff * *
fix gravi all gravity 9.81 vector 0.0 0.0 -1.0
fix belt all mesh/surface file {}/belt.stl type 1 surface_vel 0.5 0. 0.
fix w all wall/gran model hertz tangential history mesh n_meshes 1 meshes belt
create_atoms 1 single 0 0 0.0109
set atom 1 diameter 0.002 density 2500
fix integr all nve/sphere
variable v equal vx[1]
run 3000
print \"V ${{v}}\"
",
        dir.display()
    );
    let (_, screen) = run_at(dir, "belt", &deck);
    let v = printed(&screen, "V");
    assert!(
        v > 0.01 && v <= 0.5,
        "the belt drags the sphere along +x: vx = {v}"
    );
}

/// The face of [`face_stl`] as a mesh, 1 mm spheres streamed from it into `group` at 1 m/s
/// downwards (`n` of them at `rate` per second), and the integration.
fn stream_fixes(group: &str, n: u32, rate: u32) -> String {
    format!(
        "fix face all mesh/surface file DIR/face.stl type 1
fix pts1 all particletemplate/sphere 15485863 atom_type 1 density constant 2500 radius constant 0.001
fix pdd1 all particledistribution/discrete 15485867 1 pts1 1.0
fix ins {group} insert/stream seed 32452843 distributiontemplate pdd1 nparticles {n} particlerate {rate} &
    overlapcheck yes vel constant 0. 0. -1. insertion_face face extrude_length 0.005
fix integr all nve/sphere
"
    )
}

/// A falling pair fed by an insert/stream, for the restart tests: `fix` lines after the box.
fn stream_restart_fixes() -> String {
    format!(
        "pair_style gran model hertz tangential history
pair_coeff * *
timestep 0.00001
fix gravi all gravity 9.81 vector 0.0 0.0 -1.0
{}",
        stream_fixes("nve_group", 40, 2000)
    )
}

fn face_stl(dir: &std::path::Path) {
    let stl = "solid f\nfacet normal 0 0 1\nouter loop\nvertex -0.01 -0.01 0.05\nvertex 0.01 -0.01 0.05\nvertex 0.01 0.01 0.05\nendloop\nendfacet\nfacet normal 0 0 1\nouter loop\nvertex -0.01 -0.01 0.05\nvertex 0.01 0.01 0.05\nvertex -0.01 0.01 0.05\nendloop\nendfacet\nendsolid f\n";
    std::fs::write(dir.join("face.stl"), stl).unwrap();
}

/// Rows `id x y z vx vy vz` of a data file's Atoms and Velocities, by ID.
fn data_rows(path: &std::path::Path) -> Vec<(u64, Vec<f64>)> {
    let data = mcdem::deck::data::read_data_file(path).unwrap();
    let mut rows: Vec<(u64, Vec<f64>)> = data
        .atoms
        .iter()
        .map(|a| {
            let mut v = a.position.to_vec();
            v.extend(a.velocity);
            (a.id, v)
        })
        .collect();
    rows.sort_by_key(|r| r.0);
    rows
}

#[test]
fn a_restart_carries_the_state_and_the_insertion_on() {
    let dir = common::scratch("deck-examples", "restart");
    face_stl(&dir);
    let fixes = stream_restart_fixes();
    let head = HEAD
        .split_once("neighbor")
        .map(|(a, b)| format!("{a}group nve_group region reg\nneighbor{b}"))
        .unwrap();
    let head = head.replace("boundary f f f", "boundary f f m");
    // one deck straight through, one in two parts through a restart file
    let whole = format!(
        "{head}{fixes}create_atoms 1 single 0.005 0.005 0.01\nset atom 1 diameter 0.002 density 2500 vx 0.3\nrun 700\nrun 700\nwrite_data DIR/whole.data\n"
    );
    let first = format!(
        "{head}{fixes}create_atoms 1 single 0.005 0.005 0.01\nset atom 1 diameter 0.002 density 2500 vx 0.3\nrun 700\nwrite_restart DIR/r_*.restart\n"
    );
    let second_head = head.replace("create_box 1 reg\n", "read_restart DIR/r_700.restart\n");
    let second = format!("{second_head}{fixes}run 700\nwrite_data DIR/split.data\n");
    let (_, s1) = run_at(dir.clone(), "whole", &whole);
    run_at(dir.clone(), "first", &first);
    let (_, s2) = run_at(dir.clone(), "second", &second);
    assert!(s2.contains("restart file"), "{s2}");
    assert!(s2.contains("state of the restart file restored"), "{s2}");
    // the same packets, the same random placements, the same trajectories (no contacts)
    let total = |s: &str| {
        s.lines()
            .rfind(|l| l.contains("a total of"))
            .map(String::from)
    };
    assert_eq!(total(&s1), total(&s2), "{s1}\n{s2}");
    // 10 per packet (2000/s · 500 steps · 1e-5 s) at steps 1, 501 and 1001: the last one after
    // the restart
    assert!(total(&s2).unwrap().contains("a total of 30 "), "{s2}");
    let (a, b) = (
        data_rows(&dir.join("whole.data")),
        data_rows(&dir.join("split.data")),
    );
    assert!(a.len() > 10, "{} atoms", a.len());
    assert_eq!(a.len(), b.len());
    for ((ia, ra), (ib, rb)) in a.iter().zip(&b) {
        assert_eq!(ia, ib);
        for (x, y) in ra.iter().zip(rb) {
            assert!(
                (x - y).abs() <= 1e-12 * (1.0 + x.abs()),
                "atom {ia}: {ra:?} vs {rb:?}"
            );
        }
    }
    let text = std::fs::read_to_string(dir.join("r_700.restart")).unwrap();
    assert!(text.starts_with(mcdem::deck::restart::MAGIC));
    assert!(text.contains("group nve_group 2"), "the groups are kept");
}

#[test]
fn read_restart_refuses_liggghts_files_and_a_second_box() {
    let dir = common::scratch("deck-examples", "restart-refused");
    std::fs::write(
        dir.join("liggghts.restart"),
        b"\x00\x00\x00\x00\x0b\x00\x00\x00binary",
    )
    .unwrap();
    let deck = format!(
        "atom_style granular\nread_restart {}/liggghts.restart\n",
        dir.display()
    );
    let m = run_error("lig", &deck);
    assert!(
        m.contains("lig:2") && m.contains("binary") && m.contains("write_data"),
        "{m}"
    );
    let deck = format!("{HEAD}read_restart {}/liggghts.restart\n", dir.display());
    let e = run_error("box", &deck);
    assert!(e.contains("box already exists"), "{e}");
}

#[test]
fn reset_timestep_moves_the_step_the_time_and_the_insertion_schedule() {
    let dir = common::scratch("deck-examples", "reset");
    face_stl(&dir);
    let head = HEAD.replace("neighbor", "group nve_group region reg\nneighbor");
    let fixes = stream_restart_fixes();
    let deck = format!(
        "{head}{fixes}reset_timestep 5000\nvariable t equal time\nvariable s equal step\nrun 300\nprint \"S ${{s}}\"\nprint \"T ${{t}}\"\n"
    );
    let (_, screen) = run_at(dir, "reset", &deck);
    assert_eq!(printed(&screen, "S"), 5300.0);
    // LIGGGHTS 3.8: the time moves with the step (atime + (N - step)·dt)
    assert!(
        (printed(&screen, "T") - 5300.0 * 1e-5).abs() < 1e-12,
        "{screen}"
    );
    // the first insertion comes the step after the fix was defined, now step 5001
    assert!(screen.contains("at step 5001"), "{screen}");
    let dir = common::scratch("deck-examples", "reset2");
    face_stl(&dir);
    let deck = format!(
        "{HEAD}fix f all mesh/surface file {0}/face.stl type 1\nfix w all wall/gran model hertz tangential history mesh n_meshes 1 meshes f\nfix mv all move/mesh mesh f linear 0 0 1\nreset_timestep 10\n",
        dir.display()
    );
    let e = run_error("mv", &deck);
    assert!(e.contains("time-dependent fix"), "{e}");
}

#[test]
fn fix_momentum_zeroes_the_flagged_momentum_every_n_steps() {
    let deck = format!(
        "{HEAD}pair_style gran model hertz tangential history
pair_coeff * *
create_atoms 1 single -0.01 0 0.03
create_atoms 1 single 0.01 0.005 0.02
set atom 1 diameter 0.002 density 2500 vx 0.2 vy 0.1 vz -0.3
set atom 2 diameter 0.004 density 2500 vx -0.1 vy 0.3 vz 0.2
fix integr all nve/sphere
fix mom all momentum 10 linear 1 1 0
variable px equal mass[1]*vx[1]+mass[2]*vx[2]
variable py equal mass[1]*vy[1]+mass[2]*vy[2]
variable vz1 equal vz[1]
run 9
print \"PX9 ${{px}}\"
run 1
print \"PX ${{px}}\"
print \"PY ${{py}}\"
print \"VZ ${{vz1}}\"
"
    );
    let (_, screen) = run("momentum", &deck);
    let m1 = 2500.0 * 4.0 / 3.0 * std::f64::consts::PI * 1e-9;
    let m2 = 8.0 * m1;
    // nothing at step 9; at step 10 the x and y momentum are gone, vz untouched
    assert!((printed(&screen, "PX9") - (m1 * 0.2 - m2 * 0.1)).abs() < 1e-15);
    assert!(printed(&screen, "PX").abs() < 1e-18, "{screen}");
    assert!(printed(&screen, "PY").abs() < 1e-18, "{screen}");
    assert_eq!(printed(&screen, "VZ"), -0.3);
    let e = run_error("m", "fix m all momentum 1 rescale\n");
    assert!(e.contains("needs 'linear"), "{e}");
}

/// A square of side 0.02 m at z = 0.01 (two triangles), rotated by move/mesh.
fn square_stl(dir: &std::path::Path) {
    let stl = "solid f\nfacet normal 0 0 1\nouter loop\nvertex -0.02 -0.02 0.01\nvertex 0.02 -0.02 0.01\nvertex 0.02 0.02 0.01\nendloop\nendfacet\nfacet normal 0 0 1\nouter loop\nvertex -0.02 -0.02 0.01\nvertex 0.02 0.02 0.01\nvertex -0.02 0.02 0.01\nendloop\nendfacet\nendsolid f\n";
    std::fs::write(dir.join("disk.stl"), stl).unwrap();
}

#[test]
fn move_mesh_rotate_turns_the_nodes_and_drags_with_omega_cross_r() {
    let dir = common::scratch("deck-examples", "rotate");
    square_stl(&dir);
    // a turntable: period 0.4 s about z through the origin; a sphere resting at x = 0.01
    let deck = format!(
        "{HEAD}pair_style gran model hertz tangential history
pair_coeff * *
fix gravi all gravity 9.81 vector 0.0 0.0 -1.0
fix disk all mesh/surface file DIR/disk.stl type 1
fix w all wall/gran model hertz tangential history mesh n_meshes 1 meshes disk
create_atoms 1 single 0.01 0 0.0109
set atom 1 diameter 0.002 density 2500
fix integr all nve/sphere
fix spin all move/mesh mesh disk rotate origin 0 0 0 axis 0 0 1 period 0.4
variable vx equal vx[1]
variable vy equal vy[1]
dump m all mesh/stl 1000 DIR/disk_*.stl
run 1000
print \"VX ${{vx}}\"
print \"VY ${{vy}}\"
"
    );
    let (dir, screen) = run_at(dir, "rotate", &deck);
    // the surface under the sphere moves at ω × r = (0, 2π/0.4 · 0.01, 0) = +y: friction drags
    // the sphere along +y
    let (vx, vy) = (printed(&screen, "VX"), printed(&screen, "VY"));
    assert!(vy > 0.01 && vy < 0.16, "vy = {vy}");
    assert!(vx.abs() < 0.5 * vy, "vx = {vx}, vy = {vy}");
    // after 1000 steps of 1e-5 s the square has turned by 2π · 0.01 / 0.4 (right-hand rule)
    let text = std::fs::read_to_string(dir.join("disk_1000.stl")).unwrap();
    let angle = 2.0 * std::f64::consts::PI * 0.01 / 0.4;
    let (c, s) = (angle.cos(), angle.sin());
    let expect = [-0.02 * c + 0.02 * s, -0.02 * s - 0.02 * c];
    let first: Vec<f64> = text
        .lines()
        .find(|l| l.trim_start().starts_with("vertex"))
        .unwrap()
        .split_whitespace()
        .skip(1)
        .map(|w| w.parse().unwrap())
        .collect();
    assert!(
        (first[0] - expect[0]).abs() < 1e-6 && (first[1] - expect[1]).abs() < 1e-6,
        "{first:?} vs {expect:?}"
    );
    let e = run_error(
        "r",
        "fix s all move/mesh mesh d rotate origin 0 0 0 axis 0 0 0 period 1\n",
    );
    assert!(e.contains("axis must not be 0 0 0"), "{e}");
}
