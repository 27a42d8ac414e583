//! The deck commands LIGGGHTS' example decks use beyond the compaction subset
//! (docs/deck-examples.md): `fix heat/gran`, `compute property/atom` with an atom-style
//! variable in `fix adapt`, `cohesion sjkr`, `region mesh/tet`, `fix insert/stream` and
//! `surface_vel`, each on a tiny deck against the formula or count it must give.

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
    assert!(run_deck_text(
        "noheat",
        &format!("{HEAD}{PAIR}set atom 2 property/atom Temp 400.\n"),
        &[],
        &opts(),
        &mut Vec::new()
    )
    .unwrap_err()
    .to_string()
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
    let e = run_deck_text(
        "adapt-global",
        &format!("{HEAD}compute rad all property/atom radius\nvariable v equal c_rad\nprint \"$(v_v)\"\n"),
        &[],
        &opts(),
        &mut Vec::new(),
    )
    .unwrap_err();
    assert!(e.to_string().contains("is per-atom"), "{e}");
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
    let dir = common::scratch("deck-examples", "tet");
    let f = dir.join("t.vtk");
    std::fs::write(
        &f,
        "# vtk DataFile Version 2.0\nt\nASCII\nDATASET UNSTRUCTURED_GRID\nPOINTS 4 double\n0 0 0\n1 0 0\n0 1 0\n0 0 1\nCELLS 1 5\n4 0 1 2 3\nCELL_TYPES 1\n10\n",
    )
    .unwrap();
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
fix face all mesh/surface file DIR/face.stl type 1
fix pts1 all particletemplate/sphere 15485863 atom_type 1 density constant 2500 radius constant 0.001
fix pdd1 all particledistribution/discrete 15485867 1 pts1 1.0
fix ins all insert/stream seed 32452843 distributiontemplate pdd1 nparticles 30 particlerate 100000 &
    overlapcheck yes vel constant 0. 0. -1. insertion_face face extrude_length 0.005
fix integr all nve/sphere
dump d all custom 2000 DIR/s.txt id z vz
run 2000
"
    );
    let dir = common::scratch("deck-examples", "stream");
    let stl = "solid f\nfacet normal 0 0 1\nouter loop\nvertex -0.01 -0.01 0.05\nvertex 0.01 -0.01 0.05\nvertex 0.01 0.01 0.05\nendloop\nendfacet\nfacet normal 0 0 1\nouter loop\nvertex -0.01 -0.01 0.05\nvertex 0.01 0.01 0.05\nvertex -0.01 0.01 0.05\nendloop\nendfacet\nendsolid f\n";
    std::fs::write(dir.join("face.stl"), stl).unwrap();
    let deck = deck.replace("DIR", dir.to_str().unwrap());
    let mut screen = Vec::new();
    run_deck_text("stream", &deck, &[], &opts(), &mut screen)
        .unwrap_or_else(|e| panic!("{e}\n{}", String::from_utf8_lossy(&screen)));
    let screen = String::from_utf8(screen).unwrap();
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
