//! Tests of the output commands: ave/time, print, computes, thermo, dumps.

use super::super::*;
use super::{e, fix, p, refused};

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
