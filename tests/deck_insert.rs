//! Filling decks: `fix particletemplate/sphere`, `fix particledistribution/discrete`,
//! `fix insert/pack`, `region cylinder` and the `zcylinder` primitive wall, checked
//! statistically against what LIGGGHTS 3.8 does (same statistics, not the same random numbers):
//! the inserted count against the target, the split over the templates against the mass
//! fractions, every sphere inside the region and the box, and no overlaps with `overlapcheck yes`.

#[macro_use]
mod common;

use std::path::Path;

use mcdem::run::{run_deck_text, RunOptions};

fn opts() -> RunOptions {
    common::run_options(true)
}

/// Material and model lines of LIGGGHTS' tutorials (packing, cohesion).
const HEAD: &str = concat!(
    "atom_style granular
atom_modify map array
boundary f f f
newton off
communicate single vel yes
units si
region reg block -0.02 0.02 -0.02 0.02 0. 0.06 units box
create_box 1 reg
neighbor 0.002 bin
neigh_modify delay 0
",
    hertz_materials!("5.e6", "0.45", "0.3", "0.5"),
    "\
timestep 0.00001
"
);

/// Positions, radii and masses of a VTK dump (mcdem's `dump custom/vtk`).
fn read_dump(path: &Path) -> (Vec<[f64; 3]>, Vec<f64>, Vec<f64>) {
    let text = std::fs::read_to_string(path).unwrap();
    let lines: Vec<&str> = text.lines().collect();
    let k = lines.iter().position(|l| l.starts_with("POINTS ")).unwrap();
    let n: usize = lines[k].split_whitespace().nth(1).unwrap().parse().unwrap();
    let x = lines[k + 1..k + 1 + n]
        .iter()
        .map(|l| {
            let v: Vec<f64> = l.split_whitespace().map(|w| w.parse().unwrap()).collect();
            [v[0], v[1], v[2]]
        })
        .collect();
    let field = |name: &str| -> Vec<f64> {
        let j = lines
            .iter()
            .position(|l| {
                l.split_whitespace().next() == Some(name)
                    || l.starts_with(&format!("SCALARS {name} "))
            })
            .unwrap_or_else(|| panic!("no {name} in {}", path.display()));
        let skip = usize::from(lines[j + 1].starts_with("LOOKUP_TABLE"));
        lines[j + 1 + skip..j + 1 + skip + n]
            .iter()
            .map(|l| l.trim().parse().unwrap())
            .collect()
    };
    (x, field("radius"), field("mass"))
}

fn run(name: &str, deck: &str) -> (std::path::PathBuf, String) {
    let dir = common::scratch("deck-insert", name);
    let deck = deck.replace("DIR", dir.to_str().unwrap());
    let mut screen = Vec::new();
    let mut o = opts();
    o.quiet = false;
    run_deck_text(name, &deck, &[], &o, &mut screen)
        .unwrap_or_else(|e| panic!("{name}: {e}\n{}", String::from_utf8_lossy(&screen)));
    (dir, String::from_utf8(screen).unwrap())
}

fn assert_no_overlaps(x: &[[f64; 3]], r: &[f64]) {
    for i in 0..x.len() {
        for j in i + 1..x.len() {
            let d: f64 = (0..3)
                .map(|k| (x[i][k] - x[j][k]).powi(2))
                .sum::<f64>()
                .sqrt();
            assert!(
                d >= r[i] + r[j],
                "spheres {i} and {j} overlap: {d:e} < {:e}",
                r[i] + r[j]
            );
        }
    }
}

/// Two templates by mass (LIGGGHTS' packing example's 0.3/0.7, smaller radii) filling a
/// cylinder to a volume fraction, whole spheres inside (`all_in yes`). LIGGGHTS draws
/// n = ⌊vf·V/v̄ + U⌋ particles (v̄ the number-mean volume) and splits them over the templates by
/// their number fractions; the same deck in LIGGGHTS 3.8 inserted 1796 particles in the
/// 0.0015 m³ box of the packing example at vf 0.3, which is this formula's value and mcdem's.
#[test]
fn insert_pack_fills_a_cylinder_to_the_volume_fraction() {
    let deck = format!(
        "{HEAD}region bc cylinder z 0.001 -0.002 0.015 0.005 0.055 units box
fix pts1 all particletemplate/sphere 15485863 atom_type 1 density constant 2500 radius constant 0.001
fix pts2 all particletemplate/sphere 15485867 atom_type 1 density constant 2500 radius constant 0.0015
fix pdd1 all particledistribution/discrete 32452843 2 pts1 0.3 pts2 0.7
group nve_group region reg
fix ins nve_group insert/pack seed 32452867 distributiontemplate pdd1 maxattempt 200 &
    insert_every once overlapcheck yes all_in yes vel constant 0. 0. -0.2 &
    region bc volumefraction_region 0.25
fix integr nve_group nve/sphere
dump d all custom/vtk 1 DIR/fill_*.vtk id type x y z vz radius mass
run 1
"
    );
    let (dir, screen) = run("cylinder", &deck);
    let (x, r, m) = read_dump(&dir.join("fill_1.vtk"));
    let pi = std::f64::consts::PI;
    let (v1, v2) = (4.0 / 3.0 * pi * 1e-9, 4.0 / 3.0 * pi * 0.0015f64.powi(3));
    // number fractions from the mass fractions (equal densities: mass ∝ volume)
    let (w1, w2) = (0.3 / v1, 0.7 / v2);
    let (n1, n2) = (w1 / (w1 + w2), w2 / (w1 + w2));
    let mean_v = n1 * v1 + n2 * v2;
    let volume = pi * 0.015f64.powi(2) * 0.05;
    let expected = 0.25 * volume / mean_v;
    let n = x.len() as f64;
    assert!(
        (n - expected).abs() <= 1.0,
        "{n} particles, expected {expected:.1}"
    );
    assert!(
        !screen.contains("Less insertions than requested"),
        "{screen}"
    );
    // the split over the templates: exact up to one particle
    let large = r.iter().filter(|&&v| v > 0.0012).count() as f64;
    assert!(
        (large - n * n2).abs() <= 1.0,
        "{large} large of {n}, expected {:.1}",
        n * n2
    );
    let mass_large: f64 = r
        .iter()
        .zip(&m)
        .filter(|(r, _)| **r > 0.0012)
        .map(|(_, m)| m)
        .sum();
    let mass: f64 = m.iter().sum();
    assert!(
        (mass_large / mass - 0.7).abs() < 0.005,
        "mass fraction {}",
        mass_large / mass
    );
    assert!((m[0] - 2500.0 * 4.0 / 3.0 * pi * r[0].powi(3)).abs() < 1e-12 * m[0]);
    // whole spheres inside the cylinder, no overlaps
    for (p, &ri) in x.iter().zip(&r) {
        let rho = ((p[0] - 0.001).powi(2) + (p[1] + 0.002).powi(2)).sqrt();
        assert!(
            rho + ri <= 0.015 + 1e-12 && p[2] - ri >= 0.005 - 1e-12 && p[2] + ri <= 0.055 + 1e-12
        );
    }
    assert_no_overlaps(&x, &r);
    // the fill is uniform: half the cylinder's height holds half the particles (5 σ)
    let low = x.iter().filter(|p| p[2] < 0.03).count() as f64;
    assert!(
        (low - 0.5 * n).abs() < 5.0 * (0.25 * n).sqrt(),
        "{low} of {n} below mid-height"
    );
    assert!(
        screen.contains(&format!(
            "INFO: Particle insertion ins: inserted {n} particle templates"
        )),
        "{screen}"
    );
}

/// `particles_in_region` tops the region up at every `insert_every` step (particles falling
/// out under gravity are replaced), `mass_in_region` stops within one particle's mass, and a
/// region too full for `maxattempt` warns as LIGGGHTS does and still inserts no overlaps.
#[test]
fn insert_pack_targets_and_refills() {
    let deck = format!(
        "{HEAD}fix gravi all gravity 9.81 vector 0.0 0.0 -1.0
region top block -0.01 0.01 -0.01 0.01 0.04 0.05 units box
fix pts1 all particletemplate/sphere 15485863 atom_type 1 density constant 2500 radius constant 0.001
fix pdd1 all particledistribution/discrete/numberbased 15485867 1 pts1 1.0
fix ins all insert/pack seed 32452843 distributiontemplate pdd1 insert_every 200 &
    overlapcheck yes vel constant 0. 0. -1.0 region top particles_in_region 40
fix integr all nve/sphere
thermo_style custom step atoms
thermo 100
run 401
"
    );
    let (_, screen) = run("refill", &deck);
    // step 1: 40; at steps 201 and 401 the region is refilled to 40 (at -1 m/s the first 40
    // have left the 1 cm region after 200 steps of 1e-5 s)
    let inserted: Vec<u64> = screen
        .lines()
        .filter_map(|l| l.strip_prefix("INFO: Particle insertion ins: inserted "))
        .map(|l| l.split_whitespace().next().unwrap().parse().unwrap())
        .collect();
    assert_eq!(inserted.len(), 3, "{screen}");
    assert_eq!(inserted[0], 40);
    assert!(
        inserted[1] > 0 && inserted[1] <= 40 && inserted[2] > 0,
        "{inserted:?}"
    );

    let deck = format!(
        "{HEAD}region box2 block -0.01 0.01 -0.01 0.01 0.0 0.02 units box
fix pts1 all particletemplate/sphere 15485863 atom_type 1 density constant 2500 radius constant 0.001
fix pdd1 all particledistribution/discrete 15485867 1 pts1 1.0
fix ins all insert/pack seed 32452843 distributiontemplate pdd1 insert_every once &
    region box2 mass_in_region 0.002
fix integr all nve/sphere
dump d all custom/vtk 1 DIR/mass_*.vtk id radius mass
run 1
"
    );
    let (dir, _) = run("mass", &deck);
    let (_, _, m) = read_dump(&dir.join("mass_1.vtk"));
    let total: f64 = m.iter().sum();
    assert!(
        (total - 0.002).abs() <= m[0],
        "{total} kg for 0.002 kg (one particle {:e})",
        m[0]
    );

    // a volume fraction random insertion cannot reach: fewer, a warning, no overlaps
    let deck = format!(
        "{HEAD}region small block -0.005 0.005 -0.005 0.005 0.0 0.01 units box
fix pts1 all particletemplate/sphere 15485863 atom_type 1 density constant 2500 radius constant 0.001
fix pdd1 all particledistribution/discrete 15485867 1 pts1 1.0
fix ins all insert/pack seed 32452843 distributiontemplate pdd1 insert_every once &
    maxattempt 20 all_in yes region small volumefraction_region 0.6
fix integr all nve/sphere
dump d all custom/vtk 1 DIR/full_*.vtk id radius mass
run 1
"
    );
    let (dir, screen) = run("full", &deck);
    assert!(
        screen.contains("Less insertions than requested"),
        "{screen}"
    );
    let (x, r, _) = read_dump(&dir.join("full_1.vtk"));
    assert!(x.len() > 20 && x.len() < 143, "{}", x.len());
    assert_no_overlaps(&x, &r);
}

/// Particles poured into a `zcylinder` wall settle inside it: none crosses the mantle.
#[test]
fn particles_stay_inside_a_zcylinder_wall() {
    let deck = format!(
        "{HEAD}fix gravi all gravity 9.81 vector 0.0 0.0 -1.0
fix zwall all wall/gran model hertz tangential history primitive type 1 zplane 0.0
fix cyl all wall/gran model hertz tangential history primitive type 1 zcylinder 0.008 0. 0.
region bc cylinder z 0. 0. 0.007 0.002 0.03 units box
fix pts1 all particletemplate/sphere 15485863 atom_type 1 density constant 2500 radius constant 0.001
fix pdd1 all particledistribution/discrete 15485867 1 pts1 1.0
fix ins all insert/pack seed 32452843 distributiontemplate pdd1 insert_every once &
    overlapcheck yes all_in yes vel constant 0.3 0. -0.5 region bc particles_in_region 60
fix integr all nve/sphere
dump d all custom/vtk 2000 DIR/cyl_*.vtk id radius mass
run 2000
"
    );
    let (dir, _) = run("zcylinder", &deck);
    let (x, r, _) = read_dump(&dir.join("cyl_2000.vtk"));
    assert_eq!(x.len(), 60);
    for (p, ri) in x.iter().zip(&r) {
        let rho = (p[0] * p[0] + p[1] * p[1]).sqrt();
        // soft particles (E = 5 MPa) may overlap the wall by a few per cent of the radius
        assert!(
            rho + ri < 0.008 + 0.1 * ri,
            "a sphere crossed the mantle: rho {rho:e}"
        );
        assert!(p[2] > 0.0);
    }
}

/// An insertion far beyond what memory holds is an error naming the limit (before:
/// `particles_in_region 99999999999999` aborted allocating the draws, `mass_in_region 1e300`
/// panicked with a capacity overflow).
#[test]
fn a_huge_insertion_is_refused() {
    for target in ["particles_in_region 99999999999999", "mass_in_region 1e300"] {
        let deck = format!(
            "{HEAD}region bc cylinder z 0.001 -0.002 0.015 0.005 0.055 units box
fix pts1 all particletemplate/sphere 15485863 atom_type 1 density constant 2500 radius constant 0.001
fix pdd1 all particledistribution/discrete 32452843 1 pts1 1.0
fix ins all insert/pack seed 32452867 distributiontemplate pdd1 maxattempt 200 &
    insert_every once overlapcheck yes all_in yes vel constant 0. 0. -0.2 &
    region bc {target}
fix integr all nve/sphere
run 1
"
        );
        let e = run_deck_text("huge", &deck, &[], &opts(), &mut Vec::new())
            .unwrap_err()
            .to_string();
        assert!(
            e.contains("fix insert/pack ins") && e.contains("allowed at most 10000000"),
            "{target}: {e}"
        );
    }
}
