//! Tests of the granular model chain: `pair_style gran|mcdem` and `fix wall/gran` (LIGGGHTS'
//! keyword order and errors, the sub-models, the settings).

use super::super::tests::{e, fix, p, refused};
use super::super::*;

#[test]
fn pair_style_chain() {
    let m = |line: &str| match p(line) {
        Command::PairStyle(m) => m,
        c => panic!("{c:?}"),
    };
    let a = m("pair_style gran model hertz tangential history rolling_friction cdt limitForce on");
    assert_eq!(a.normal, NormalModel::Hertz);
    assert_eq!(a.tangential, TangentialModel::History);
    assert_eq!(a.rolling, RollingModel::Cdt);
    assert_eq!(a.settings, vec![("limitForce".into(), "on".into())]);
    let b = m("pair_style gran model mcdem");
    assert_eq!(
        (b.tangential, b.rolling),
        (TangentialModel::Off, RollingModel::Off)
    );
    let c = m("pair_style gran model mcdem tangential no_history cohesion off surface default k2_mode constant mc_wall mirror");
    assert_eq!(c.tangential, TangentialModel::NoHistory);
    assert_eq!(c.settings.len(), 2);
    // The launcher's short form.
    let d = m("pair_style mcdem rolling_friction cdt reset self_consistent");
    assert_eq!(
        (d.normal, d.tangential, d.rolling),
        (
            NormalModel::Mcdem,
            TangentialModel::History,
            RollingModel::Cdt
        )
    );
    assert_eq!(d.settings, vec![("reset".into(), "self_consistent".into())]);
    let f = m("pair_style mcdem tangential no_history");
    assert_eq!(f.tangential, TangentialModel::NoHistory);
    let g = m("pair_style mcdem rolling_friction epsd2 torsionTorque on");
    assert_eq!(g.rolling, RollingModel::Epsd2);
    // LIGGGHTS' epsd2 keeps its torque in the tangential history.
    refused(&[
        (
            "pair_style gran model hertz tangential no_history rolling_friction epsd2",
            "rolling_friction epsd2 needs 'tangential history'",
        ),
        ("pair_style mcdem model mcdem", "'model mcdem' is implied"),
        // LIGGGHTS' errors for the wrong order.
        (
            "pair_style gran tangential history model hertz",
            "'tangential' before 'model'",
        ),
        (
            "pair_style gran model hertz rolling_friction cdt tangential history",
            "'tangential' is out of order",
        ),
        (
            "pair_style gran model hertz tangential history limitForce on rolling_friction cdt",
            "'rolling_friction' after the model settings",
        ),
    ]);
    assert_eq!(
        e("pair_style gran model hooke/hysteresis"),
        "pair_style: unknown normal model 'hooke/hysteresis' (supported: hertz hooke mcdem)"
    );
    refused(&[
        (
            "pair_style gran model hertz cohesion jkr",
            "unknown cohesion model 'jkr' (supported: off sjkr)",
        ),
        (
            "fix w all wall/gran model hertz cohesion sjkr primitive type 1 zplane 0",
            "cohesion sjkr on a wall is not supported",
        ),
        (
            "pair_style gran model hertz limitForce",
            "missing the value of model setting 'limitForce'",
        ),
        ("pair_style gran", "missing 'model hertz|hooke|mcdem'"),
        ("pair_style lj/cut 2.5", "unknown pair style 'lj/cut'"),
    ]);
}

#[test]
fn wall_gran() {
    match fix("fix w all wall/gran model hertz tangential history primitive type 1 zplane -1e-4 limitForce on") {
        FixStyle::WallGran(w) => {
            assert_eq!(w.geometry, WallGeometry::Plane { atom_type: 1, axis: 2, position: -1e-4 });
            assert_eq!(w.model.tangential, TangentialModel::History);
            assert_eq!(w.model.settings, vec![("limitForce".into(), "on".into())]);
        }
        s => panic!("{s:?}"),
    }
    match fix("fix plates all wall/gran model mcdem tangential history rolling_friction cdt mesh n_meshes 2 meshes top bottom mc_wall mirror") {
        FixStyle::WallGran(w) => {
            assert_eq!(w.geometry, WallGeometry::Meshes(vec!["top".into(), "bottom".into()]));
            assert_eq!(w.model.rolling, RollingModel::Cdt);
            assert_eq!(w.model.settings, vec![("mc_wall".into(), "mirror".into())]);
        }
        s => panic!("{s:?}"),
    }
    // The orders LIGGGHTS refuses.
    refused(&[
        ("fix w all wall/gran primitive type 1 zplane 0 model hertz", "'primitive' before the model"),
        ("fix w all wall/gran model hertz primitive type 1 zplane 0 tangential history", "'tangential' after primitive"),
        ("fix w all wall/gran model hertz tangential history limitForce on primitive type 1 zplane 0", "unknown keyword 'limitForce'"),
    ]);
    // LIGGGHTS' order of the centre: y z for xcylinder, z x for ycylinder, x y for zcylinder
    match fix(
        "fix c all wall/gran model hertz tangential history primitive type 1 ycylinder 0.05 1 2",
    ) {
        FixStyle::WallGran(w) => assert_eq!(
            w.geometry,
            WallGeometry::Cylinder {
                atom_type: 1,
                axis: 1,
                radius: 0.05,
                center: [1.0, 2.0]
            }
        ),
        f => panic!("{f:?}"),
    }
    refused(&[
        ("fix c all wall/gran model hertz primitive type 1 zcylinder -1 0 0", "radius"),
        ("fix w all wall/gran model hertz primitive type 1 zcone 1 0 0", "unknown primitive wall 'zcone' (supported: xplane yplane zplane xcylinder ycylinder zcylinder)"),
        ("fix w all wall/gran model hertz mesh n_meshes 2 meshes a", "missing mesh ID 2 of 2"),
        ("fix w all wall/gran model hertz primitive type 1 zplane 0 shear x 1", "'shear' is not supported"),
        ("fix w all wall/gran model hertz", "missing the wall"),
    ]);
    assert_eq!(
        e("fix w all wall/gran model hertz tangential history primitive type 1 zplane 0 foo"),
        "fix wall/gran: missing the value of model setting 'foo'"
    );
}
