//! Executor tests on small decks: output formats, file handling, errors at the right line.

use std::path::{Path, PathBuf};

use super::{run_deck_text, Progress, RunOptions};

/// A test's scratch folder: removed when it goes out of scope, unless the test is failing (then
/// it stays for a look).
struct TempDir(PathBuf);

impl std::ops::Deref for TempDir {
    type Target = Path;
    fn deref(&self) -> &Path {
        &self.0
    }
}

impl AsRef<Path> for TempDir {
    fn as_ref(&self) -> &Path {
        &self.0
    }
}

impl Drop for TempDir {
    fn drop(&mut self) {
        if !std::thread::panicking() {
            std::fs::remove_dir_all(&self.0).unwrap();
        }
    }
}

/// A fresh, empty `mcdem-run-NAME-PID` in the temp folder.
fn temp_dir(name: &str) -> TempDir {
    let d = std::env::temp_dir().join(format!("mcdem-run-{name}-{}", std::process::id()));
    let _ = std::fs::remove_dir_all(&d);
    std::fs::create_dir_all(&d).unwrap();
    TempDir(d)
}

fn opts() -> RunOptions {
    RunOptions {
        progress: Progress::Off,
        threads: 1,
        quiet: false,
        compaction_csv: None,
        ..RunOptions::default()
    }
}

/// The 2 mm box of the small decks, one atom type.
pub(crate) const BOX: &str = "units si
atom_style granular
boundary f f f
newton off
region box block -1e-3 1e-3 -1e-3 1e-3 -1e-3 1e-3 units box
create_box 1 box
";

/// The small decks' material and pair lines: hertz, E = 2.58e8 Pa, ν = 0.3, e = μ = 0.5.
pub(crate) const HERTZ: &str = "fix m1 all property/global youngsModulus peratomtype 2.58e8
fix m2 all property/global poissonsRatio peratomtype 0.3
fix m3 all property/global coefficientRestitution peratomtypepair 1 0.5
fix m4 all property/global coefficientFriction peratomtypepair 1 0.5
pair_style gran model hertz tangential history
pair_coeff * *
";

/// Run `deck` (named `name` in messages) with [`opts`], its screen dropped; panics on an error.
fn run_ok(name: &str, deck: &str) {
    run_deck_text(name, deck, &[], &opts(), &mut Vec::new()).unwrap();
}

/// One sphere (R = 100 um) above a plane at z = 0, falling under gravity; hertz law; `extra`
/// follows, `{dir}` in it replaced by `dir`.
fn falling(dir: &Path, extra: &str) -> String {
    let extra = extra.replace("{dir}", &dir.display().to_string());
    format!(
        "{BOX}neighbor 2e-5 bin
neigh_modify delay 0
{HERTZ}timestep 1e-8
create_atoms 1 single 0 0 1.0001e-4 units box
set atom * diameter 2e-4 density 1500
fix w all wall/gran model hertz tangential history primitive type 1 zplane 0
fix g all gravity 9.81 vector 0 0 -1
fix i all nve/sphere
compute 1 all erotate/sphere
variable z equal z[1]
variable vz equal vz[1]
fix av all ave/time 10 1 10 v_z v_vz c_1 file {dir}/av.txt
fix pr all print 25 \"$z ${{vz}}\" file {dir}/pr.txt screen no
thermo_style custom step atoms ke c_1 vol v_z
thermo 20
{extra}",
        dir = dir.display()
    )
}

/// The [`falling`] deck with `extra`, run as `NAME.in` in a fresh temp dir `name`, which it
/// returns.
fn run_falling(name: &str, extra: &str) -> TempDir {
    let dir = temp_dir(name);
    run_ok(&format!("{name}.in"), &falling(&dir, extra));
    dir
}

/// With the paper's law and β > 0 the multi-contact gain follows every thermo line, and the
/// pair loop takes eight contacts at a time.
#[test]
fn multicontact_runs_print_the_gain() {
    let dir = temp_dir("gain");
    let deck = falling(&dir, "run 40\n")
        .replace("model hertz", "model mcdem")
        .replace(
            "pair_style",
            "fix m5 all property/global UnloadingStiffness peratomtypepair 1 120
fix m6 all property/global coefficientAdhesionStiffness peratomtypepair 1 0.5
fix m7 all property/global coefficientPlasticityDepth peratomtypepair 1 0.99
fix m8 all property/global multicontactPrefactor peratomtypepair 1 1.3
pair_style",
        );
    let mut screen = Vec::new();
    run_deck_text("gain.in", &deck, &[], &opts(), &mut screen).unwrap();
    let screen = String::from_utf8(screen).unwrap();
    assert!(
        screen.contains("k2/k1 120, kc/k1 0.5, phi_f 0.99, F0 0 N, beta 1.3; exponent=3/2"),
        "{screen}"
    );
    assert!(screen.contains("mcdem kernel: multicontact on, contact history on, torques on, gravity on, pairs 8 contacts at a time"), "{screen}");
    // thermo every 20 steps: steps 0, 20, 40
    assert_eq!(
        screen.matches("  multi-contact gain: max ").count(),
        3,
        "{screen}"
    );
}

#[test]
fn ave_time_print_and_thermo_formats() {
    let dir = temp_dir("formats");
    let deck = falling(&dir, "run 50\nrun 30\n");
    let mut screen = Vec::new();
    let s = run_deck_text("fall.in", &deck, &[], &opts(), &mut screen).unwrap();
    assert_eq!((s.runs, s.steps, s.particles), (2, 80, 1));
    let av = std::fs::read_to_string(dir.join("av.txt")).unwrap();
    let lines: Vec<&str> = av.lines().collect();
    assert_eq!(lines[0], "# Time-averaged data for fix av");
    assert_eq!(lines[1], "# TimeStep v_z v_vz c_1");
    // A row at the set-up of step 0, then every 10 steps, none repeated at the second set-up.
    assert_eq!(lines[2], "0 0.00010001 0 0");
    assert_eq!(lines.len(), 2 + 9);
    assert!(
        lines[3].starts_with("10 0.00010001 -9.81e-07 0"),
        "{}",
        lines[3]
    );
    assert!(lines.last().unwrap().starts_with("80 "));
    let pr = std::fs::read_to_string(dir.join("pr.txt")).unwrap();
    let pl: Vec<&str> = pr.lines().collect();
    assert_eq!(pl[0], "# Fix print output for fix pr");
    // Steps 25, 50, 75: fix print does not print at the set-up.
    assert_eq!(pl.len(), 4);
    assert_eq!(pl[1], "0.000100009999693437 -2.4525e-06");
    let screen = String::from_utf8(screen).unwrap();
    assert!(screen.contains("    Step    Atoms         KinEng              1         Volume              z \n       0        1              0              0          8e-09     0.00010001 \n"), "{screen}");
    assert!(screen.contains("\n      80        1 "), "{screen}");
    assert!(
        screen.contains("mcdem run: 2 runs, 80 steps, 1 particles"),
        "{screen}"
    );
    // The law, the kernel and the time-step estimates are named before the first run; no gain
    // line without a multi-contact term.
    assert!(
        screen.contains(
            "mcdem law, particle types 1-1: E* 1.4176e8 Pa, e 0.5, mu 0.5, mu_r 0, k2/k1 1,"
        ),
        "{screen}"
    );
    // (the elastic law k2/k1 = 1, `model hertz`, with tangential history: on the lanes)
    assert!(screen.contains("mcdem kernel: multicontact off, contact history on, torques on, gravity on, pairs 8 contacts at a time"), "{screen}");
    assert!(
        screen.contains("mcdem time step 1.000e-8 s; Rayleigh "),
        "{screen}"
    );
    assert!(!screen.contains("multi-contact gain"), "{screen}");
    // No partial files remain.
    for e in std::fs::read_dir(&dir).unwrap() {
        let name = e.unwrap().file_name().into_string().unwrap();
        assert!(!name.ends_with(".partial"), "{name}");
    }
}

/// `cpu` is the time since the run's steps started, as in LIGGGHTS: 0 at the set-up's thermo
/// line of every run (the neighbour build and first forces are not counted), then growing.
#[test]
fn thermo_cpu_starts_with_the_steps() {
    let dir = temp_dir("cpu");
    let deck = falling(&dir, "thermo_style custom step cpu\nrun 40\nrun 40\n");
    let mut screen = Vec::new();
    run_deck_text("cpu.in", &deck, &[], &opts(), &mut screen).unwrap();
    let screen = String::from_utf8(screen).unwrap();
    let rows: Vec<(u64, f64)> = screen
        .lines()
        .filter_map(|l| {
            let w: Vec<&str> = l.split_whitespace().collect();
            match w[..] {
                [step, cpu] => Some((step.parse().ok()?, cpu.parse().ok()?)),
                _ => None,
            }
        })
        .collect();
    let steps: Vec<u64> = rows.iter().map(|r| r.0).collect();
    assert_eq!(steps, [0, 20, 40, 40, 60, 80], "{screen}");
    for (k, &(step, cpu)) in rows.iter().enumerate() {
        if k == 0 || k == 3 {
            assert_eq!(cpu, 0.0, "the set-up line of step {step}: {screen}");
        } else {
            assert!(cpu > 0.0 && cpu >= rows[k - 1].1, "step {step}: {screen}");
        }
    }
}

#[test]
fn errors_name_the_run_line_and_keep_the_output() {
    let dir = temp_dir("error");
    // A stale table of an earlier run is replaced when the fix opens the file.
    std::fs::write(dir.join("av.txt"), "stale\n").unwrap();
    // Strong gravity pulls the sphere out of the box: no wall this time.
    let deck = falling(&dir, "")
        .replace(
            "fix w all wall/gran model hertz tangential history primitive type 1 zplane 0\n",
            "",
        )
        .replace("fix g all gravity 9.81", "fix g all gravity 1e9");
    let mut screen = Vec::new();
    let e = run_deck_text(
        "fall.in",
        &format!("{deck}run 100000\n"),
        &[],
        &opts(),
        &mut screen,
    )
    .unwrap_err();
    let lines = deck.lines().count();
    assert_eq!(e.line, lines + 1, "{e}");
    assert_eq!(e.command, "run");
    assert!(e.message.contains("left the box"), "{e}");
    // The screen says where the run stopped; the tables hold whole rows up to there.
    let screen = String::from_utf8(screen).unwrap();
    let stop = screen
        .lines()
        .find_map(|l| l.strip_prefix("mcdem run: stopped at step "))
        .unwrap_or_else(|| panic!("{screen}"));
    let stop: u64 = stop.split(';').next().unwrap().parse().unwrap();
    assert!(stop > 100, "{screen}");
    for (file, every) in [("av.txt", 10), ("pr.txt", 25)] {
        let text = std::fs::read_to_string(dir.join(file)).unwrap();
        assert!(
            !text.contains("stale") && text.ends_with('\n'),
            "{file}: {text}"
        );
        let steps: Vec<u64> = text
            .lines()
            .filter(|l| !l.starts_with('#'))
            .map(|l| {
                if file == "av.txt" {
                    l.split(' ').next().unwrap().parse().unwrap()
                } else {
                    0
                }
            })
            .collect();
        // Every output step up to the stop is there (fix print rows carry no step; fix
        // ave/time also writes at the set-up, step 0).
        let first = u64::from(file == "av.txt");
        assert_eq!(steps.len() as u64, stop / every + first, "{file}: {text}");
        if file == "av.txt" {
            assert_eq!(*steps.last().unwrap(), stop / every * every, "{text}");
        }
        assert!(!dir.join(format!("{file}.partial")).exists());
    }
}

#[test]
fn custom_vtk_dumps_one_file_per_snapshot() {
    let dir = run_falling(
        "vtk",
        "dump d all custom/vtk 20 {dir}/p_*.vtk id type radius vx fz\nrun 40\n",
    );
    for step in [0, 20, 40] {
        let t = std::fs::read_to_string(dir.join(format!("p_{step}.vtk"))).unwrap();
        assert!(t.starts_with("# vtk DataFile Version 3.0\n"));
        assert!(t.contains("DATASET POLYDATA\nPOINTS 1 double\n"), "{t}");
        // LIGGGHTS' field order (id type v f radius), not the deck's.
        assert!(t.contains("VERTICES 1 2\n1 0\nPOINT_DATA 1\nFIELD FieldData 5\nid 1 1 int\n1\ntype 1 1 int\n1\nvx 1 1 double\n0\nfz 1 1 double\n"), "{t}");
        assert!(t.contains("\nradius 1 1 double\n0.0001\n"), "{t}");
        let b = dir.join(format!("p_boundingBox_{step}.vtk"));
        assert!(b.is_file(), "{}", b.display());
    }
}

const PLATE: &str = "solid plate
facet normal 0 0 1
outer loop
vertex -1e-3 -1e-3 0
vertex 1e-3 -1e-3 0
vertex 1e-3 1e-3 0
endloop
endfacet
facet normal 0 0 1
outer loop
vertex -1e-3 -1e-3 0
vertex 1e-3 1e-3 0
vertex -1e-3 1e-3 0
endloop
endfacet
endsolid plate
";

#[test]
fn mesh_walls_report_their_force_and_move() {
    let dir = temp_dir("mesh");
    std::fs::write(dir.join("plate.stl"), PLATE).unwrap();
    let base = falling(&dir, "").replace(
        "fix w all wall/gran model hertz tangential history primitive type 1 zplane 0\n",
        &format!(
            "fix p all mesh/surface/stress file {d}/plate.stl type 1\nfix w all wall/gran model hertz tangential history mesh n_meshes 1 meshes p\nfix mv all move/mesh mesh p linear 0 0 0.01\nvariable fz equal f_p[3]\nvariable rz equal f_p[9]\nfix avm all ave/time 100 1 100 f_p[3] v_rz file {d}/plate_force.txt\ndump m all mesh/vtk 100 {d}/m*.vtk id area vel\ndump s all mesh/stl 100 {d}/s*.stl\n",
            d = dir.display()
        ),
    );
    let deck = format!("{base}run 200\n");
    run_ok("mesh.in", &deck);
    let t = std::fs::read_to_string(dir.join("plate_force.txt")).unwrap();
    let rows: Vec<Vec<f64>> = t
        .lines()
        .skip(2)
        .map(|l| l.split(' ').map(|x| x.parse().unwrap()).collect())
        .collect();
    assert_eq!(rows.len(), 3);
    // The plate moves up by 0.01 m/s * 200 * 1e-8 s = 2e-8 m, 1e-8 m into the sphere.
    assert!(
        rows[2][1] < -1e-9,
        "the particle presses the plate down: {t}"
    );
    assert!(
        (rows[2][2] - 2e-8).abs() < 1e-12,
        "reference point moved with the mesh: {t}"
    );
    let m = std::fs::read_to_string(dir.join("m200.vtk")).unwrap();
    assert!(m.contains("POLYGONS 2 8\n3 0 1 2\n3 3 4 5\nCELL_DATA 2\nFIELD FieldData 3\nmeshid 1 2 int\n0\n0\narea 1 2 double\n2e-6\n2e-6\nv 3 2 double\n0 0 0.01\n"), "{m}");
    assert!(std::fs::read_to_string(dir.join("s100.stl"))
        .unwrap()
        .starts_with("solid mcdem_step_100\n"));
}

#[test]
fn unsupported_uses_are_refused_with_the_line() {
    let dir = temp_dir("refuse");
    let base = falling(&dir, "");
    let n = base.lines().count();
    let cases = [
        ("run 10\npair_style gran model hertz\npair_coeff * *\n", n + 2, "cannot change the pair style"),
        ("run 10\nfix m5 all property/global coefficientFriction peratomtypepair 1 0.3\nrun 10\n", n + 3, "contact laws changed"),
        ("dump d all custom/vtk 10 d*.vtk id f_Temp[0]\n", n + 1, "no fix heat/gran"),
        ("run 10\nunfix w\n", n + 2, "cannot remove a wall"),
        ("fix g2 all gravity 1 vector 0 0 1\n", n + 1, "one gravity field"),
        ("fix av all nve/sphere\n", n + 1, "already used by a fix ave/time"),
        ("variable q equal x[9]\nprint \"$q\"\n", n + 2, "there is no atom with ID 9"),
        ("run 10 upto\nrun 5 upto\n", n + 2, "already past it"),
    ];
    for (extra, line, text) in cases {
        let deck = format!("{base}{extra}");
        let e = run_deck_text("r.in", &deck, &[], &opts(), &mut Vec::new()).unwrap_err();
        assert_eq!(e.line, line, "{extra}: {e}");
        assert!(e.to_string().contains(text), "{extra}: {e}");
    }
}

/// Settings LIGGGHTS refuses at the run of a granular pair style (`newton on` with contact
/// history, ghosts without velocities; its defaults) run in mcdem, with a note each.
#[test]
fn liggghts_only_refusals_are_noted() {
    let dir = temp_dir("newton");
    let base = falling(&dir, "run 10\n");
    let screen = |name: &str, deck: &str| {
        let mut screen = Vec::new();
        run_deck_text(name, deck, &[], &opts(), &mut screen).unwrap();
        String::from_utf8(screen).unwrap()
    };
    let newton = "note: newton pair on (the default without 'newton off'): LIGGGHTS stops";
    let ghosts = "note: no 'communicate single vel yes': LIGGGHTS stops";
    // both set as LIGGGHTS needs them: no note
    let both = base.replace("newton off\n", "newton off\ncommunicate single vel yes\n");
    assert_ne!(both, base);
    let text = screen("both.in", &both);
    assert!(!text.contains(newton) && !text.contains(ghosts), "{text}");
    // the base deck says newton off only: LIGGGHTS' default ghosts have no velocities
    let text = screen("base.in", &base);
    assert!(!text.contains(newton) && text.contains(ghosts), "{text}");
    assert!(text.contains("ghost atoms store velocity"), "{text}");
    // newton on with tangential history, and vel no
    let loud = base.replace(
        "newton off\n",
        "newton on\ncommunicate single vel no cutoff 1e-3\n",
    );
    let text = screen("loud.in", &loud);
    assert!(text.contains(newton) && text.contains(ghosts), "{text}");
    assert!(text.contains("requires newton pair off"), "{text}");
    // no contact history (hertz, tangential no_history): newton on is fine in LIGGGHTS too
    let plain = both
        .replace("newton off\n", "")
        .replace("tangential history", "tangential no_history");
    let text = screen("plain.in", &plain);
    assert!(!text.contains(newton) && !text.contains(ghosts), "{text}");
}

#[test]
fn run_every_executes_commands_between_segments() {
    let dir = run_falling(
        "every",
        "run 30 every 10 \"print 'at $(step)' append {dir}/every.txt\"\n",
    );
    assert_eq!(
        std::fs::read_to_string(dir.join("every.txt")).unwrap(),
        "at 10\nat 20\n"
    );
}

/// 27 spheres of two densities in a 3 × 3 × 3 cluster (periodic in x and y, overlaps of 2 µm)
/// on a plane, the paper's law with β = 1.3 and CDT rolling friction, gravity, one column of
/// spheres pushed down by `fix move linear`, one sphere's diameter changed between the runs (its
/// mass follows from its density); created in an order far from spatial order. Writes `end.vtk` (the final state).
fn cluster_deck(dir: &Path, atom_modify: &str) -> String {
    let mut atoms = String::new();
    // z fastest and descending, then y, then x: ids 1..27
    for x in 0..3 {
        for y in 0..3 {
            for z in (0..3).rev() {
                atoms += &format!(
                    "create_atoms 1 single {:e} {:e} {:e} units box\n",
                    -1.98e-4 + 1.98e-4 * x as f64,
                    -1.98e-4 + 1.98e-4 * y as f64,
                    0.99e-4 + 1.98e-4 * z as f64
                );
            }
        }
    }
    format!(
        "units si
atom_style granular
{atom_modify}
boundary p p f
newton off
region box block -2.97e-4 2.97e-4 -2.97e-4 2.97e-4 0 1e-3 units box
create_box 1 box
neighbor 2e-5 bin
neigh_modify delay 0
fix m1 all property/global youngsModulus peratomtype 2.58e8
fix m2 all property/global poissonsRatio peratomtype 0.3
fix m3 all property/global coefficientRestitution peratomtypepair 1 0.35
fix m4 all property/global coefficientFriction peratomtypepair 1 0.56
fix m5 all property/global coefficientRollingFriction peratomtypepair 1 0.3
fix m6 all property/global UnloadingStiffness peratomtypepair 1 120
fix m7 all property/global coefficientAdhesionStiffness peratomtypepair 1 0.5
fix m8 all property/global coefficientPlasticityDepth peratomtypepair 1 0.99
fix m9 all property/global multicontactPrefactor peratomtypepair 1 1.3
pair_style gran model mcdem tangential history rolling_friction cdt
pair_coeff * *
timestep 2e-9
{atoms}set atom * diameter 2e-4 density 1500
set atom 14*27 density 3000
group top id 1 4 7 10 13 16 19 22 25
group rest subtract all top
fix w all wall/gran model mcdem tangential history rolling_friction cdt primitive type 1 zplane 0
fix g all gravity 9.81 vector 0 0 -1
fix push top move linear NULL NULL -0.05
fix i rest nve/sphere
thermo 100
run 300
set atom 14 diameter 2.05e-4
run 300
dump d all custom/vtk 1 {dir}/end.vtk id x y z fx fy fz tqx tqy tqz
run 0
",
        dir = dir.display()
    )
}

/// The values of the VTK field (or of `POINTS`) `name`, `per` numbers per particle.
fn vtk_field(text: &str, name: &str, n: usize, per: usize) -> Vec<f64> {
    let start = text
        .lines()
        .position(|l| l.split_whitespace().next() == Some(name))
        .unwrap_or_else(|| panic!("no {name} in the dump"));
    text.lines()
        .skip(start + 1)
        .flat_map(|l| l.split_whitespace())
        .take(n * per)
        .map(|w| w.parse().unwrap())
        .collect()
}

/// Putting the particles in spatial order (the default, as LIGGGHTS' `atom_modify sort`)
/// changes their order in memory and nothing else: every particle's final state, matched by
/// id, equals the run in creation order (`atom_modify sort 0 0`) to round-off. Per-particle
/// data the engine and the deck keep by index (groups, densities, wall histories) must move
/// with the particles for this to hold.
#[test]
fn spatial_order_changes_the_order_not_the_results() {
    let n = 27;
    let state = |name: &str, atom_modify: &str| {
        let dir = temp_dir(name);
        let deck = cluster_deck(&dir, atom_modify);
        run_ok("cluster.in", &deck);
        let t = std::fs::read_to_string(dir.join("end.vtk")).unwrap();
        let ids: Vec<usize> = vtk_field(&t, "id", n, 1)
            .iter()
            .map(|&v| v as usize)
            .collect();
        let mut by_id = vec![Vec::new(); n + 1];
        let x = vtk_field(&t, "POINTS", n, 3);
        // fx fy fz and tqx tqy tqz are written as LIGGGHTS writes them: vectors f and tq.
        let (f, tq) = (vtk_field(&t, "f", n, 3), vtk_field(&t, "tq", n, 3));
        for (k, &id) in ids.iter().enumerate() {
            let mut v = x[3 * k..3 * k + 3].to_vec();
            v.extend_from_slice(&f[3 * k..3 * k + 3]);
            v.extend_from_slice(&tq[3 * k..3 * k + 3]);
            by_id[id] = v;
        }
        (ids, by_id)
    };
    let (sorted_ids, sorted) = state("order-sorted", "");
    let (created_ids, created) = state("order-created", "atom_modify map array sort 0 0");
    assert_eq!(created_ids, (1..=n).collect::<Vec<_>>(), "creation order");
    assert_ne!(
        sorted_ids, created_ids,
        "the default run must be in another order"
    );
    // largest force and torque, for the tolerances
    let scale = |k: std::ops::Range<usize>| {
        created
            .iter()
            .skip(1)
            .flat_map(|v| v[k.clone()].iter().map(|x| x.abs()))
            .fold(0.0, f64::max)
    };
    let (fmax, tmax) = (scale(3..6), scale(6..9));
    assert!(
        fmax > 1e-3 && tmax > 0.0,
        "the cluster is loaded: {fmax} N, {tmax} N m"
    );
    let worst = |k: std::ops::Range<usize>| {
        (1..=n)
            .flat_map(|id| k.clone().map(move |c| (id, c)))
            .map(|(id, c)| (sorted[id][c] - created[id][c]).abs())
            .fold(0.0, f64::max)
    };
    eprintln!(
        "largest differences: x {:.3e} m, f {:.3e} N (of {fmax:.3e}), torque {:.3e} N m (of {tmax:.3e})",
        worst(0..3),
        worst(3..6),
        worst(6..9)
    );
    // Round-off only: measured 1e-17 m, 3e-13 N and 4e-14 N m here (the torques vary most:
    // CDT's direction ω_rel/|ω_rel| amplifies round-off where the relative spin is small); one
    // array left in creation order (the densities) gave 1e-8 m, 1.4e-3 N and 2e-7 N m.
    let limits = [
        ("x", 0..3, 1e-13),
        ("f", 3..6, 1e-8 * fmax),
        ("t", 6..9, 1e-5 * tmax),
    ];
    for id in 1..=n {
        let (a, b) = (&sorted[id], &created[id]);
        for (name, range, limit) in &limits {
            for k in range.clone() {
                let (x, y) = (a[k], b[k]);
                assert!((x - y).abs() <= *limit, "id {id} {name}[{k}]: {x} vs {y}");
            }
        }
    }
}
