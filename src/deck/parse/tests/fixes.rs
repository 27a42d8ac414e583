//! Tests of the fixes: the simple ones and the meshes.

use super::super::*;
use super::{e, fix, refused};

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
