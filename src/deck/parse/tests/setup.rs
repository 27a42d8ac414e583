//! Tests of the set-up commands: units, boundaries, regions, atoms, groups, neighbours, properties.

use super::super::*;
use super::{e, fix, p, refused};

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
    assert_eq!(
        p("communicate single vel yes"),
        Command::Communicate(Some(true))
    );
    assert_eq!(
        p("communicate multi vel no cutoff 1e-3"),
        Command::Communicate(Some(false))
    );
    assert_eq!(p("communicate single"), Command::Communicate(None));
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
    // more digits than a u64 holds: the atom-type limit, not the u64's
    for n in ["100000", "100000000000000000000"] {
        let m = e(&format!("create_box {n} box"));
        assert!(
            m.contains(&format!("is {n}; at most 1000 atom types")),
            "{m}"
        );
    }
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
