//! Tests of the control commands: run, the loop and variable commands, read_data, the adaptive time step and halt.

use super::super::*;
use super::{e, fix, p, refused};
use crate::engine::AdaptiveTimestep;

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
        // An integer, too large: the range, not "expected a non-negative integer".
        (
            "run 100000000000000000000",
            "100000000000000000000 is out of range: at most 18446744073709551615",
        ),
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
    // a count past i64 (the variable's values) is refused, not wrapped to a negative bound
    let m = e("variable a loop 10000000000000000000");
    assert!(
        m.contains("N: 10000000000000000000 is out of range: at most 9223372036854775807"),
        "{m}"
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
