//! Tests of the command parser: one or more per command, the accepted forms and the errors.

use super::*;
use crate::engine::AdaptiveTimestep;

/// Parse one line, panicking with the parser's message on an error.
pub(super) fn p(line: &str) -> Command {
    let w = crate::deck::script::split_words(line).unwrap();
    parse_command(&w).unwrap_or_else(|e| panic!("{line}: {}: {}", e.command, e.message))
}
/// The parser's error for one line, panicking if it parses.
pub(super) fn e(line: &str) -> String {
    let w = crate::deck::script::split_words(line).unwrap();
    match parse_command(&w) {
        Ok(c) => panic!("{line}: parsed as {c:?}"),
        Err(e) => format!("{}: {}", e.command, e.message),
    }
}
/// Each line is refused with an error that contains its words.
pub(super) fn refused(cases: &[(&str, &str)]) {
    for (line, words) in cases {
        let m = e(line);
        assert!(m.contains(words), "{line}: {m}");
    }
}
/// The style of one `fix` line.
pub(super) fn fix(line: &str) -> FixStyle {
    match p(line) {
        Command::Fix(f) => f.style,
        c => panic!("{c:?}"),
    }
}

#[test]
fn simple_setup_commands() {
    assert_eq!(p("units si"), Command::Units);
    assert!(e("units lj").contains("SI only"));
    assert_eq!(
        p("atom_style granular"),
        Command::AtomStyle(AtomStyle::Granular)
    );
    assert_eq!(
        p("atom_style sphere"),
        Command::AtomStyle(AtomStyle::Sphere)
    );
    assert_eq!(
        e("atom_style full"),
        "atom_style: unknown atom style 'full' (supported: sphere granular)"
    );
    assert_eq!(
        p("atom_modify map array sort 0 0"),
        Command::AtomModify {
            sort: Some(AtomSort {
                every: 0,
                binsize: 0.0
            })
        }
    );
    assert_eq!(
        p("atom_modify map hash"),
        Command::AtomModify { sort: None }
    );
    refused(&[
        ("atom_modify sort 1000", "sort bin size"),
        ("atom_modify first g", "unknown atom_modify keyword 'first'"),
    ]);
    assert_eq!(p("newton off"), Command::Newton(false));
    assert_eq!(p("newton on off"), Command::Newton(true));
    assert_eq!(p("communicate single vel yes"), Command::Communicate);
    assert_eq!(p("processors * * 1"), Command::Processors);
    assert!(e("processors 2 2 1 grid twolevel").contains("one process"));
    assert_eq!(p("hard_particles yes"), Command::HardParticles(true));
    assert_eq!(p("soft_particles no"), Command::SoftParticles(false));
    assert!(e("hard_particles maybe").contains("expected yes or no, got 'maybe'"));
    assert_eq!(p("timestep 1e-8"), Command::Timestep(1e-8));
    assert_eq!(
        e("timestep -1"),
        "timestep: the time step (s) must be > 0, got -1"
    );
    assert_eq!(e("timestep"), "timestep: missing the time step (s)");
    assert_eq!(e("timestep 1 2"), "timestep: unexpected extra argument '2'");
    assert_eq!(p("neighbor 2e-5 bin"), Command::Neighbor { skin: 2e-5 });
    assert!(e("neighbor 2e-5 multi").contains("unknown neighbor style 'multi'"));
    assert_eq!(p("pair_coeff * *"), Command::PairCoeff);
    assert!(e("pair_coeff 1 1").contains("fix property/global"));
    assert_eq!(p("thermo 1000"), Command::Thermo(1000));
    assert_eq!(p("unfix m_1"), Command::Unfix("m_1".into()));
    assert_eq!(p("undump d1"), Command::Undump("d1".into()));
    assert!(e("velocity all create 1 2").starts_with("velocity: unknown command"));
}

#[test]
fn boundary() {
    use BoundaryKind::*;
    assert_eq!(
        p("boundary p fm s"),
        Command::Boundary([[Periodic, Periodic], [Fixed, ShrinkMin], [Shrink, Shrink]])
    );
    refused(&[
        ("boundary p p q", "z boundary 'q'"),
        ("boundary pf f f", "periodic opposite"),
        ("boundary p p", "missing the z boundary"),
    ]);
}

#[test]
fn region_cylinder() {
    // LIGGGHTS' cohesion example: dim c1 c2 radius lo hi
    let Command::Region(r) = p("region bc cylinder z 0.01 0.01 0.025 0.05 0.0603 units box") else {
        panic!()
    };
    let c = r.cylinder.unwrap();
    assert_eq!((c.axis, c.center, c.radius), (2, [0.01, 0.01], 0.025));
    let bbox = [-0.015, -0.015, 0.05, 0.035, 0.035, 0.0603];
    for (v, w) in r.lo.iter().chain(&r.hi).zip(bbox) {
        assert!((v - w).abs() < 1e-15, "{:?} {:?}", r.lo, r.hi);
    }
    assert!(r.contains(&[0.01, 0.034, 0.055]));
    assert!(!r.contains(&[0.03, 0.03, 0.055])); // in the bounding box, off the disk
    assert!(!r.contains(&[0.01, 0.01, 0.07]));
    assert!((r.distance_inside(&[0.01, 0.02, 0.055]) - 0.005).abs() < 1e-15); // 5 mm to the cap
    assert!(r.contains_sphere(&[0.01, 0.02, 0.055], 0.0049));
    assert!(!r.contains_sphere(&[0.01, 0.02, 0.055], 0.0051));
    assert!((r.shape_volume() - std::f64::consts::PI * 0.025f64.powi(2) * 0.0103).abs() < 1e-15);
    // c1 c2 are y z for an x axis; the bounds may be INF or EDGE
    let Command::Region(r) = p("region c cylinder x 1 2 0.5 INF EDGE side out") else {
        panic!()
    };
    assert_eq!((r.lo[1], r.hi[1], r.lo[2], r.hi[2]), (0.5, 1.5, 1.5, 2.5));
    assert_eq!((r.lo[0], r.edge[0]), (f64::NEG_INFINITY, [false, true]));
    assert!(r.outside && !r.contains(&[-5.0, 1.0, 2.0]) && r.contains(&[-5.0, 1.0, 3.0]));
    assert!(
        r.contains_sphere(&[-5.0, 1.0, 3.0], 0.49) && !r.contains_sphere(&[-5.0, 1.0, 3.0], 0.51)
    );
    refused(&[
        ("region c cylinder w 0 0 1 0 1", "cylinder axis"),
        ("region c cylinder z 0 0 -1 0 1", "radius"),
        (
            "region c cylinder z 0 0 1 1 0",
            "hi (0) must be greater than lo (1)",
        ),
    ]);
}

#[test]
fn region_and_box() {
    assert_eq!(
        p("region box block -5e-4 5e-4 -3e-4 3e-4 -3e-4 3e-4 units box"),
        Command::Region(Region {
            id: "box".into(),
            lo: [-5e-4, -3e-4, -3e-4],
            hi: [5e-4, 3e-4, 3e-4],
            edge: [[false; 2]; 3],
            outside: false,
            lattice_units: false,
            cylinder: None,
            tets: None,
        })
    );
    match p("region r block INF INF 0 1 0 1 side out") {
        Command::Region(r) => {
            assert_eq!(r.lo[0], f64::NEG_INFINITY);
            assert_eq!(r.hi[0], f64::INFINITY);
            assert!(r.outside);
        }
        c => panic!("{c:?}"),
    }
    // INF as a lower bound is -infinity (LIGGGHTS region_block); it used to be refused as
    // "xhi (0) must be greater than xlo (inf)".
    match p("region r block INF 0 0 1 EDGE EDGE") {
        Command::Region(r) => {
            assert_eq!(r.lo[0], f64::NEG_INFINITY);
            assert_eq!(r.hi[0], 0.0);
            assert_eq!(r.edge, [[false; 2], [false; 2], [true; 2]]);
        }
        c => panic!("{c:?}"),
    }
    refused(&[
        ("region r block -INF 0 0 1 0 1", "'-INF' is not a bound"),
        (
            "region r block 0 1 0 1 1 0",
            "zhi (0) must be greater than zlo (1)",
        ),
        (
            "region r sphere 0 0 0 1",
            "unknown region style 'sphere' (supported: block cylinder mesh/tet)",
        ),
    ]);
    match p("region r block 0 1 0 1 0 1 units lattice") {
        Command::Region(r) => assert!(r.lattice_units),
        c => panic!("{c:?}"),
    }
    // LIGGGHTS 3.8 reads region bounds in box units unless told otherwise
    match p("region r block 0 1 0 1 0 1") {
        Command::Region(r) => assert!(!r.lattice_units),
        c => panic!("{c:?}"),
    }
    assert!(e("region r block 0 1 0 1 0 1 units metres")
        .contains("unknown units 'metres' (supported: box lattice)"));
    assert_eq!(
        p("lattice fcc 2.743574e-4"),
        Command::Lattice {
            style: LatticeStyle::Fcc,
            scale: 2.743574e-4
        }
    );
    refused(&[
        (
            "lattice hcp 1e-3",
            "unknown lattice style 'hcp' (supported: none sc bcc fcc)",
        ),
        ("lattice fcc -1e-3", "must be > 0"),
        (
            "lattice fcc 1e-3 orient x 1 1 0",
            "lattice keyword 'orient' is not supported",
        ),
        (
            "region r block 0 1 0 a 0 1",
            "yhi: expected a number, got 'a'",
        ),
    ]);
    assert_eq!(
        p("create_box 2 box"),
        Command::CreateBox {
            atom_types: 2,
            region: "box".into()
        }
    );
    assert!(e("create_box 0 box").contains("at least 1"));
}

#[test]
fn create_atoms_and_set() {
    assert_eq!(
        p("create_atoms 1 single -1e-4 0 0 units box"),
        Command::CreateAtoms {
            atom_type: 1,
            position: [-1e-4, 0.0, 0.0],
            lattice_units: false,
        }
    );
    assert_eq!(
        p("create_atoms 1 box"),
        Command::CreateAtomsLattice {
            atom_type: 1,
            region: None
        }
    );
    assert_eq!(
        p("create_atoms 2 region r1"),
        Command::CreateAtomsLattice {
            atom_type: 2,
            region: Some("r1".into())
        }
    );
    refused(&[
        (
            "create_atoms 1 box basis 1 2",
            "keyword 'basis' is not supported",
        ),
        (
            "create_atoms 1 random 10 1 NULL",
            "unknown create_atoms style 'random' (supported: single box region)",
        ),
        ("create_atoms 1 single 0 0", "missing the position (z)"),
    ]);
    assert_eq!(
        p("set atom * diameter 2e-4 density 1541.1"),
        Command::Set(Set {
            target: SetTarget::Atoms(IdRange {
                first: 0,
                last: u64::MAX
            }),
            values: vec![SetValue::Diameter(2e-4), SetValue::Density(1541.1)]
        })
    );
    match p("set atom 3*7 vx 1 omegaz -2 type 2 z 0.5") {
        Command::Set(s) => {
            assert_eq!(s.target, SetTarget::Atoms(IdRange { first: 3, last: 7 }));
            assert_eq!(
                s.values,
                vec![
                    SetValue::Velocity(0, 1.0),
                    SetValue::Omega(2, -2.0),
                    SetValue::Type(2),
                    SetValue::Position(2, 0.5)
                ]
            );
        }
        c => panic!("{c:?}"),
    }
    assert!(matches!(
        p("set type 2* density 1"),
        Command::Set(Set {
            target: SetTarget::Types(IdRange {
                first: 2,
                last: u64::MAX
            }),
            ..
        })
    ));
    assert!(matches!(
        p("set group top vz 0"),
        Command::Set(Set {
            target: SetTarget::Group(_),
            ..
        })
    ));
    refused(&[
        ("set atom 1 charge 1", "unknown set keyword 'charge'"),
        ("set atom 1 diameter 0", "diameter (m) must be > 0"),
        ("set atom 5*2 diameter 1", "empty"),
        ("set atom a*b diameter 1", "expected N, *, N*, *N or M*N"),
        ("set atom 1", "nothing to set"),
    ]);
}

#[test]
fn groups() {
    match p("group sub id 10 25 500:1000 100:200:10") {
        Command::Group(g) => {
            let GroupStyle::Ids(sel) = g.style else {
                panic!()
            };
            assert!(
                sel.contains(25)
                    && sel.contains(700)
                    && sel.contains(150)
                    && !sel.contains(155)
                    && !sel.contains(11)
            );
        }
        c => panic!("{c:?}"),
    }
    assert!(matches!(
        p("group p1 id 1"),
        Command::Group(Group {
            style: GroupStyle::Ids(IdSelection::List(_)),
            ..
        })
    ));
    match p("group low id <= 150") {
        Command::Group(Group {
            style: GroupStyle::Ids(s),
            ..
        }) => assert!(s.contains(150) && !s.contains(151)),
        c => panic!("{c:?}"),
    }
    match p("group mid type <> 2 3") {
        Command::Group(Group {
            style: GroupStyle::Types(s),
            ..
        }) => assert!(s.contains(2) && s.contains(3) && !s.contains(4)),
        c => panic!("{c:?}"),
    }
    assert_eq!(
        p("group a region box"),
        Command::Group(Group {
            id: "a".into(),
            style: GroupStyle::Region("box".into())
        })
    );
    assert_eq!(
        p("group a delete"),
        Command::Group(Group {
            id: "a".into(),
            style: GroupStyle::Delete
        })
    );
    assert!(matches!(
        p("group c union a b"),
        Command::Group(Group {
            style: GroupStyle::Union(_),
            ..
        })
    ));
    refused(&[
        ("group c subtract a", "at least two"),
        ("group a id 1:x", "'1:x' is not N, A:B or A:B:C"),
        ("group a molecule 1", "unknown group style 'molecule'"),
        ("group all delete", "cannot be redefined"),
    ]);
}

#[test]
fn neigh_modify() {
    assert_eq!(
        p("neigh_modify delay 0 every 1 check yes contact_distance_factor 1.01 one 2000"),
        Command::NeighModify(NeighModify {
            delay: Some(0),
            every: Some(1),
            check: Some(true),
            contact_distance_factor: Some(1.01)
        })
    );
    refused(&[
        (
            "neigh_modify exclude type 1 2",
            "unknown neigh_modify keyword 'exclude'",
        ),
        ("neigh_modify contact_distance_factor 0.5", ">= 1"),
        ("neigh_modify delay -1", "non-negative integer"),
    ]);
}

#[test]
fn property_global() {
    assert_eq!(
        fix("fix m1 all property/global youngsModulus peratomtype 2.58e8 7.62e10"),
        FixStyle::PropertyGlobal(PropertyGlobal {
            name: "youngsModulus".into(),
            value: PropertyValue::PerAtomType(vec![2.58e8, 7.62e10])
        })
    );
    assert_eq!(
        fix("fix m3 all property/global coefficientRestitution peratomtypepair 2 0.3 0.3 0.3 0.3"),
        FixStyle::PropertyGlobal(PropertyGlobal {
            name: "coefficientRestitution".into(),
            value: PropertyValue::PerAtomTypePair {
                n: 2,
                values: vec![0.3; 4]
            }
        })
    );
    assert_eq!(
        fix("fix m5 all property/global characteristicVelocity scalar 2."),
        FixStyle::PropertyGlobal(PropertyGlobal {
            name: "characteristicVelocity".into(),
            value: PropertyValue::Scalar(2.0)
        })
    );
    assert!(matches!(
        fix("fix m all property/global m matrix 2 1 2 3 4"),
        FixStyle::PropertyGlobal(PropertyGlobal {
            value: PropertyValue::Matrix { columns: 2, .. },
            ..
        })
    ));
    assert!(matches!(
        fix("fix m all property/global m atomtype 1"),
        FixStyle::PropertyGlobal(PropertyGlobal {
            value: PropertyValue::PerAtomType(_),
            ..
        })
    ));
    assert_eq!(
        e("fix m3 all property/global coefficientRestitution peratomtypepair 2 0.3 0.3 0.3"),
        "fix property/global: coefficientRestitution peratomtypepair 2: expected 4 values (N x N), got 3"
    );
    refused(&[
        (
            "fix m all property/global x peratomtype a",
            "x value: expected a number, got 'a'",
        ),
        (
            "fix m all property/global x peratom 1",
            "unknown property/global style 'peratom'",
        ),
    ]);
}

#[test]
fn simple_fixes() {
    assert_eq!(
        fix("fix g all gravity 9.81 vector 0 0 -1"),
        FixStyle::Gravity {
            magnitude: 9.81,
            direction: [0.0, 0.0, -1.0]
        }
    );
    refused(&[
        (
            "fix g all gravity 9.81 spherical 0 0",
            "gravity style 'spherical'",
        ),
        ("fix g all gravity 9.81 vector 0 0 0", "must not be 0 0 0"),
    ]);
    assert_eq!(fix("fix i all nve/sphere"), FixStyle::NveSphere);
    assert!(e("fix i all nve/sphere update dipole").contains("not supported"));
    assert_eq!(
        fix("fix m_1 p1 move linear 0.005 NULL 0"),
        FixStyle::MoveLinear {
            velocity: [Some(0.005), None, Some(0.0)],
            lattice_units: false,
        }
    );
    assert!(e("fix m p1 move wiggle 1 0 0 1").contains("move style 'wiggle'"));
    assert_eq!(
        fix("fix s p2 move rotate 1.98e-4 0 0 0 1 0 0.31 units box"),
        FixStyle::MoveRotate {
            point: [1.98e-4, 0.0, 0.0],
            axis: [0.0, 1.0, 0.0],
            period: 0.31,
            lattice_units: false,
        }
    );
    refused(&[
        (
            "fix s p2 move rotate 0 0 0 0 0 0 1",
            "axis must not be 0 0 0",
        ),
        (
            "fix s p2 move rotate 0 0 0 0 0 1 -1",
            "period (s) must be > 0",
        ),
        (
            "fix m p1 move linear 1 0 0 units metres",
            "unknown units 'metres'",
        ),
        ("fix m p1 move linear 1 0", "missing vz"),
    ]);
    assert!(e("fix m all nvt 1")
        .starts_with("fix nvt: unknown fix style 'nvt' (supported: adapt ave/time"));
    assert!(e("fix m#x all nve/sphere").contains("letters, digits"));
    assert_eq!(
        fix("fix mcdemStressTrace all property/atom mcdemStressTrace vector yes yes yes 0. 0."),
        FixStyle::PropertyAtom {
            name: "mcdemStressTrace".into(),
            defaults: vec![0.0, 0.0]
        }
    );
    refused(&[
        (
            "fix s all property/atom s scalar yes no no 0 1",
            "one default value per column",
        ),
        (
            "fix s all property/atom s vector yes no 0",
            "expected yes or no, got '0'",
        ),
    ]);
}

#[test]
fn meshes() {
    match fix("fix cad all mesh/surface/stress file plate.stl type 2 scale 1e-3 move 0 0 1e-4 rotate axis 0 1 0 angle 90 curvature 1e-5 stress on reference_point 0 0 1") {
        FixStyle::MeshSurface(m) => {
            assert!(m.stress);
            assert_eq!(m.atom_type, 2);
            assert_eq!(m.file, PathBuf::from("plate.stl"));
            assert_eq!(
                m.transforms,
                vec![
                    MeshTransform::Scale(1e-3),
                    MeshTransform::Move([0.0, 0.0, 1e-4]),
                    MeshTransform::Rotate { axis: [0.0, 1.0, 0.0], angle_deg: 90.0 }
                ]
            );
            assert_eq!(m.curvature, Some(1e-5));
            assert_eq!(m.reference_point, [0.0, 0.0, 1.0]);
        }
        s => panic!("{s:?}"),
    }
    assert!(matches!(
        fix("fix cad all mesh/surface file a.stl type 1"),
        FixStyle::MeshSurface(MeshSurface { stress: false, .. })
    ));
    refused(&[
        ("fix cad all mesh/surface file a.stl", "missing 'type N'"),
        (
            "fix cad all mesh/surface file a.stl type 1 stress on",
            "unknown mesh/surface keyword 'stress'",
        ),
        (
            "fix cad all mesh/surface/stress file a.stl type 1 wear finnie",
            "unknown wear 'finnie' (supported: off)",
        ),
        (
            "fix cad all mesh/surface type 1 file a.stl",
            "expected 'file NAME' first",
        ),
        (
            "fix cad all mesh/surface file a.stl type 1 rotate 0 1 0 angle 9",
            "expected 'axis",
        ),
    ]);
    assert_eq!(
        fix("fix mv all move/mesh mesh top linear 0 0 -0.01"),
        FixStyle::MoveMesh {
            mesh: "top".into(),
            motion: MeshMotion::Linear([0.0, 0.0, -0.01])
        }
    );
    assert_eq!(
        fix("fix mv all move/mesh mesh top linear/variable v_zero v_zero v_vz"),
        FixStyle::MoveMesh {
            mesh: "top".into(),
            motion: MeshMotion::LinearVariable(["zero".into(), "zero".into(), "vz".into()])
        }
    );
    assert_eq!(
        fix("fix mv all move/mesh mesh top rotate origin 0 0 0.1 axis 0 1 0 period 2."),
        FixStyle::MoveMesh {
            mesh: "top".into(),
            motion: MeshMotion::Rotate {
                origin: [0.0, 0.0, 0.1],
                axis: [0.0, 1.0, 0.0],
                period: 2.0
            }
        }
    );
    refused(&[
        (
            "fix mv all move/mesh mesh top rotate origin 0 0 0 axis 0 0 1 period 0",
            "period (s) must be > 0",
        ),
        (
            "fix mv all move/mesh mesh top rotate axis 0 0 1 period 1",
            "origin",
        ),
        (
            "fix mv all move/mesh mesh top wiggle amplitude 0 0 1 period 1",
            "unknown move/mesh style 'wiggle'",
        ),
        (
            "fix mv all move/mesh top linear 0 0 1",
            "expected 'mesh MESH-ID'",
        ),
    ]);
}

#[test]
fn ave_time() {
    match fix("fix av all ave/time 10 1 10 v_z f_p[3] c_1 file av.txt mode scalar ave one") {
        FixStyle::AveTime(t) => {
            assert_eq!((t.nevery, t.nrepeat, t.nfreq), (10, 1, 10));
            assert_eq!(
                t.values,
                vec![
                    OutputRef::Variable("z".into()),
                    OutputRef::Fix("p".into(), Some(3)),
                    OutputRef::Compute("1".into(), None)
                ]
            );
            assert_eq!(t.values[1].text(), "f_p[3]");
            assert_eq!(t.file, Some(PathBuf::from("av.txt")));
            assert_eq!(t.averaging, Averaging::One);
        }
        s => panic!("{s:?}"),
    }
    assert!(matches!(
        fix("fix av all ave/time 2 6 100 v_a ave window 5 start 100 title1 \"x y\""),
        FixStyle::AveTime(AveTime {
            averaging: Averaging::Window(5),
            start: 100,
            ..
        })
    ));
    refused(&[
        ("fix av all ave/time 3 1 10 v_a", "multiple of Nevery"),
        ("fix av all ave/time 2 6 10 v_a", "(Nrepeat-1)*Nevery"),
        ("fix av all ave/time 10 1 10 z", "'z' is not a value"),
        (
            "fix av all ave/time 10 1 10 v_a mode vector",
            "mode 'vector' is not supported",
        ),
        (
            "fix av all ave/time 10 1 10 v_a file x.txt overwrite",
            "unknown keyword 'overwrite'",
        ),
        ("fix av all ave/time 10 1 10 file x", "no values"),
        ("fix av all ave/time 10 1 10 v_a[2]", "is not a value"),
    ]);
}

#[test]
fn prints() {
    assert_eq!(
        fix("fix out all print 100 \"${step} ${delta}\" file normal_force.txt screen no title \"step overlap_m\""),
        FixStyle::Print(FixPrint {
            every: 100,
            text: "${step} ${delta}".into(),
            to: PrintTarget {
                file: Some(PathBuf::from("normal_force.txt")),
                append: false,
                screen: false,
            },
            title: Some("step overlap_m".into())
        })
    );
    assert!(matches!(
        fix("fix out all print 1 x append a.txt"),
        FixStyle::Print(FixPrint {
            to: PrintTarget { append: true, .. },
            ..
        })
    ));
    assert!(e("fix out all print 0 x").contains("at least 1"));
    assert_eq!(
        p("print \"hello world\" append log.txt screen no newline no"),
        Command::Print(Print {
            text: "hello world".into(),
            to: PrintTarget {
                file: Some(PathBuf::from("log.txt")),
                append: true,
                screen: false,
            },
            newline: false
        })
    );
    assert!(e("print a universe yes").contains("unknown print keyword 'universe'"));
}

#[test]
fn computes_and_thermo() {
    assert_eq!(
        p("compute 1 all erotate/sphere"),
        Command::Compute(Compute {
            id: "1".into(),
            group: "all".into(),
            style: ComputeStyle::ErotateSphere
        })
    );
    assert_eq!(
        e("compute 1 all pe/atom"),
        "compute pe/atom: unknown compute style 'pe/atom' (supported: erotate/sphere property/atom)"
    );
    assert_eq!(
        p("compute_modify 1 dynamic yes"),
        Command::ComputeModify {
            id: "1".into(),
            extra_dof: None
        }
    );
    match p("thermo_style custom step atoms ke c_1 vol f_p[3] v_z") {
        Command::ThermoStyle(c) => {
            assert_eq!(c.len(), 7);
            assert_eq!(c[5], ThermoColumn::Ref(OutputRef::Fix("p".into(), Some(3))));
        }
        c => panic!("{c:?}"),
    }
    assert!(matches!(p("thermo_style one"), Command::ThermoStyle(c) if c.len() == 4));
    refused(&[
        (
            "thermo_style custom step press",
            "unknown thermo keyword 'press'",
        ),
        ("thermo_style multi", "unknown thermo style 'multi'"),
    ]);
    match p("thermo_modify lost ignore norm no format float %20.12g format 3 %g") {
        Command::ThermoModify(t) => {
            assert_eq!(t.lost.as_deref(), Some("ignore"));
            assert_eq!(t.norm, Some(false));
            assert_eq!(
                t.formats,
                vec![
                    (ThermoFormatTarget::Float, "%20.12g".into()),
                    (ThermoFormatTarget::Column(3), "%g".into())
                ]
            );
        }
        c => panic!("{c:?}"),
    }
    assert!(e("thermo_modify temp t").contains("unknown thermo_modify keyword 'temp'"));
}

#[test]
fn dumps() {
    match p("dump d1 all custom/vtk 200 post/p_*.vtk id type x y z vx fx omegax radius") {
        Command::Dump(d) => {
            assert_eq!(d.every, 200);
            assert_eq!(d.file, "post/p_*.vtk");
            let DumpStyle::CustomVtk(c) = d.style else {
                panic!()
            };
            assert_eq!(c[0], DumpColumn::Id);
            assert_eq!(c[5], DumpColumn::V(0));
            assert_eq!(c[7], DumpColumn::Omega(0));
        }
        c => panic!("{c:?}"),
    }
    refused(&[
        ("dump d all custom/vtk 1 p*.vtu id", "legacy VTK only"),
        (
            "dump d all custom/vtk 1 p*.vtk xs",
            "unknown custom/vtk column 'xs'",
        ),
        ("dump d all custom 1 p.txt", "no columns"),
    ]);
    match p("dump t all custom 10 post/d.txt id type type ix iy iz") {
        Command::Dump(d) => {
            let DumpStyle::Custom(c) = d.style else {
                panic!()
            };
            assert_eq!(c.len(), 6, "repeats kept in deck order");
            assert_eq!(c[3], DumpColumn::Image(0));
            assert_eq!(c[5].name(), "iz");
        }
        c => panic!("{c:?}"),
    }
    assert_eq!(
        p("dump m all mesh/vtk 20 m*.vtk stress area top"),
        Command::Dump(Dump {
            id: "m".into(),
            group: "all".into(),
            every: 20,
            file: "m*.vtk".into(),
            style: DumpStyle::MeshVtk {
                fields: vec![MeshField::Stress, MeshField::Area],
                meshes: vec!["top".into()]
            }
        })
    );
    assert!(matches!(
        p("dump m all mesh/vtk 20 m*.vtk output face stress"),
        Command::Dump(Dump {
            style: DumpStyle::MeshVtk { .. },
            ..
        })
    ));
    refused(&[
        (
            "dump m all mesh/vtk 20 m*.vtk wear",
            "'wear' is not supported",
        ),
        (
            "dump m all mesh/vtk 20 m*.vtk top stress",
            "fields come first",
        ),
    ]);
    assert!(matches!(
        p("dump s all mesh/stl 20 s*.stl"),
        Command::Dump(Dump {
            style: DumpStyle::MeshStl { .. },
            ..
        })
    ));
    assert!(e("dump d all atom 1 x.txt").starts_with("dump atom: unknown dump style 'atom'"));
}

#[test]
fn run() {
    assert_eq!(
        p("run 1000"),
        Command::Run(Run {
            steps: 1000,
            upto: false,
            start: None,
            stop: None,
            pre: true,
            post: true,
            every: None
        })
    );
    assert_eq!(
        p("run 1e6 upto pre no post no"),
        Command::Run(Run {
            steps: 1_000_000,
            upto: true,
            start: None,
            stop: None,
            pre: false,
            post: false,
            every: None
        })
    );
    match p("run 100 start 0 stop 1000 every 10 \"print 'a $x'\" NULL") {
        Command::Run(r) => {
            assert_eq!((r.start, r.stop), (Some(0), Some(1000)));
            assert_eq!(r.every, Some((10, vec!["print 'a $x'".to_string()])));
        }
        c => panic!("{c:?}"),
    }
    refused(&[
        ("run -5", "non-negative integer"),
        ("run 1.5", "non-negative integer"),
        ("run 10 forever", "unknown run keyword 'forever'"),
    ]);
}

#[test]
fn control_commands() {
    let def = |line: &str| match p(line) {
        Command::Variable { def, .. } => def,
        c => panic!("{c:?}"),
    };
    assert!(matches!(
        def("variable a equal 2*v_b"),
        VariableDef::Equal { .. }
    ));
    assert!(matches!(
        def("variable a atom 2*c_r"),
        VariableDef::Atom { .. }
    ));
    refused(&[
        ("variable a equal 1 + 2", "quoted"),
        ("variable a string x y", "quoted"),
        ("variable a universe x", "unknown variable style 'universe'"),
        ("variable a index", "at least one value"),
    ]);
    assert_eq!(
        p("variable a loop 2 5 pad"),
        Command::Variable {
            name: "a".into(),
            def: VariableDef::Loop {
                first: 2,
                last: 5,
                pad: true
            }
        }
    );
    assert_eq!(
        p("variable a loop 3"),
        Command::Variable {
            name: "a".into(),
            def: VariableDef::Loop {
                first: 1,
                last: 3,
                pad: false
            }
        }
    );
    assert_eq!(
        p("jump SELF top"),
        Command::Jump {
            file: "SELF".into(),
            label: Some("top".into())
        }
    );
    assert_eq!(p("next a b"), Command::Next(vec!["a".into(), "b".into()]));
    assert_eq!(p("label top"), Command::Label("top".into()));
    assert_eq!(p("include m.in"), Command::Include(PathBuf::from("m.in")));
    refused(&[
        ("if \"1\" \"print a\"", "expected 'then'"),
        ("if \"1\" then", "at least one"),
    ]);
}

#[test]
fn read_data_reads_the_file() {
    let (dir, f) = crate::deck::scratch_file(
        "deck-rd",
        "p.data",
        "t\n1 atoms\n1 atom types\n0 1 xlo xhi\n0 1 ylo yhi\n0 1 zlo zhi\n\nAtoms\n\n1 1 0.1 1000 0.5 0.5 0.5\n",
    );
    match p(&format!("read_data {}", f.display())) {
        Command::ReadData { data, .. } => assert_eq!(data.atoms.len(), 1),
        c => panic!("{c:?}"),
    }
    assert!(e(&format!("read_data {} add merge", f.display()))
        .contains("keyword 'add' is not supported"));
    std::fs::write(&f, "t\n1 atoms\n").unwrap();
    refused(&[
        (&format!("read_data {}", f.display()), "atom types"),
        ("read_data /nonexistent.data", "cannot read data file"),
    ]);
    std::fs::remove_dir_all(&dir).unwrap();
}

#[test]
fn dt_adapt_and_halt() {
    assert_eq!(
        fix("fix a all dt/adapt/mcdem fraction 0.15"),
        FixStyle::DtAdapt(DtAdapt {
            every: 10,
            rule: AdaptiveTimestep::new(0.15),
        })
    );
    assert_eq!(
        fix("fix a all dt/adapt/mcdem fraction 0.3 every 0 margin 0 growth 0.5 rayleigh 1 min 1e-10 max NULL"),
        FixStyle::DtAdapt(DtAdapt {
            every: 0,
            rule: AdaptiveTimestep {
                fraction: 0.3,
                margin: 0.0,
                growth: 0.5,
                rayleigh: 1.0,
                min: Some(1e-10),
                max: None,
            },
        })
    );
    refused(&[
        ("fix a all dt/adapt/mcdem every 5", "needs 'fraction F'"),
        ("fix a all dt/adapt/mcdem fraction 1", "allowed 0 < F < 1"),
        (
            "fix a all dt/adapt/mcdem fraction 0.1 rayleigh 2",
            "0 < R <= 1",
        ),
        (
            "fix a all dt/adapt/mcdem fraction 0.1 min 2e-9 max 1e-9",
            "above max",
        ),
        (
            "fix a all dt/adapt/mcdem fraction 0.1 speed 2",
            "unknown dt/adapt/mcdem keyword 'speed'",
        ),
    ]);
    assert_eq!(
        fix("fix h all halt 10 v_t >= 1.5e-4 error continue message no"),
        FixStyle::Halt(Halt {
            every: 10,
            variable: "t".into(),
            operator: HaltOperator::Compare(Comparison::Ge),
            value: 1.5e-4,
            hard: false,
            message: false,
        })
    );
    refused(&[
        (
            "fix h all halt 1 tlimit > 5",
            "not supported (supported: v_name",
        ),
        ("fix h all halt 1 v_t => 5", "unknown halt operator '=>'"),
        (
            "fix h all halt 1 v_t > 5 error soft",
            "'soft' is not supported",
        ),
    ]);
    assert!(HaltOperator::Xor.holds(1.0, 0.0) && !HaltOperator::Xor.holds(2.0, 3.0));
}
