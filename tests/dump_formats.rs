//! The particle dumps as LIGGGHTS 3.8 writes them: `dump custom` text (byte for byte the file
//! LIGGGHTS wrote for the same deck, tests/reference/dump_custom.txt), `custom/vtk` fields in
//! LIGGGHTS' order with complete triples as 3-vectors (`i`, `v`, `f`, `omega`, `tq`), the image
//! flags `ix iy iz`, and the `boundingBox` file next to each snapshot. With the stock `liggghts`
//! on the PATH the VTK field lists are also compared with a live LIGGGHTS run.

mod common;

use std::path::Path;
use std::process::Command;

const DECK: &str = "tests/liggghts/dump_columns.in";

/// The `FIELD` block of a legacy VTK file: (name, components, type) of each array.
fn fields(path: &Path) -> Vec<(String, usize, String)> {
    let text = std::fs::read_to_string(path).unwrap_or_else(|e| panic!("{}: {e}", path.display()));
    let mut out = Vec::new();
    let mut lines = text.lines().skip_while(|l| !l.starts_with("FIELD"));
    let n: usize = lines
        .next()
        .expect("FIELD line")
        .split_whitespace()
        .nth(2)
        .unwrap()
        .parse()
        .unwrap();
    for l in lines {
        let w: Vec<&str> = l.split_whitespace().collect();
        if w.len() == 4 && w[0].chars().next().unwrap().is_ascii_alphabetic() {
            out.push((w[0].to_string(), w[1].parse().unwrap(), w[3].to_string()));
        }
    }
    assert_eq!(out.len(), n, "{}", path.display());
    out
}

/// The values of one array of a VTK file (all numbers after its header up to the next header).
fn values(path: &Path, name: &str) -> Vec<f64> {
    let text = std::fs::read_to_string(path).unwrap();
    let mut out = Vec::new();
    let mut on = false;
    for l in text.lines() {
        let starts_alpha = l.chars().next().is_some_and(|c| c.is_ascii_alphabetic());
        if starts_alpha {
            on = l.split_whitespace().next() == Some(name) && on_field(l);
            continue;
        }
        if on {
            out.extend(l.split_whitespace().map(|w| w.parse::<f64>().unwrap()));
        }
    }
    out
}

fn on_field(l: &str) -> bool {
    l.split_whitespace().count() == 4
}

fn run(engine: &str, dir: &Path) -> bool {
    std::fs::create_dir_all(dir.join("post")).unwrap();
    std::fs::copy(common::repo().join(DECK), dir.join("in.deck")).unwrap();
    let status = match engine {
        "mcdem" => Command::new(env!("CARGO_BIN_EXE_mcdem"))
            .current_dir(dir)
            .args(["run", "-in", "in.deck", "--quiet", "--progress", "off"])
            .status(),
        _ => Command::new("liggghts")
            .current_dir(dir)
            .args(["-in", "in.deck", "-log", "none", "-screen", "none"])
            .status(),
    };
    match status {
        Ok(s) => {
            assert!(s.success(), "{engine} failed on {DECK}");
            true
        }
        Err(e) => {
            assert_eq!(engine, "liggghts", "{e}");
            eprintln!("dump_formats: stock liggghts not found ({e}); live comparison skipped");
            false
        }
    }
}

#[test]
fn dumps_as_liggghts_writes_them() {
    let dir = common::scratch("dumps", "mcdem");
    assert!(run("mcdem", &dir));
    let post = dir.join("post");
    // The text dump: every snapshot in one file, byte for byte LIGGGHTS' (values %g, trailing
    // spaces, BOX BOUNDS with the boundary letters).
    let text = std::fs::read_to_string(post.join("d.txt")).unwrap();
    let reference =
        std::fs::read_to_string(common::repo().join("tests/reference/dump_custom.txt")).unwrap();
    assert_eq!(text, reference);
    // custom/vtk: LIGGGHTS' field order whatever the deck's (type once), triples as vectors.
    let got = fields(&post.join("v_200.vtk"));
    let names: Vec<(&str, usize)> = got.iter().map(|(n, c, _)| (n.as_str(), *c)).collect();
    assert_eq!(
        names,
        [
            ("id", 1),
            ("type", 1),
            ("i", 3),
            ("v", 3),
            ("f", 3),
            ("radius", 1),
            ("omega", 3)
        ]
    );
    assert_eq!(got[2].2, "int", "image flags are integers");
    // Particle 3 left through the y = 0 face once (vy = -1.5 m/s, 2 ms, box 10 mm).
    assert_eq!(
        values(&post.join("v_200.vtk"), "i"),
        [0., 0., 0., 0., 0., 0., 0., -1., 0.]
    );
    // An incomplete triple stays scalars; a complete one (tq) is a vector.
    let names: Vec<String> = fields(&post.join("w_200.vtk"))
        .into_iter()
        .map(|f| f.0)
        .collect();
    assert_eq!(names, ["type", "mass", "vx", "vz", "tq"]);
    // LIGGGHTS 3.8 names the box files by putting boundingBox_ where the step goes.
    for step in [0, 50, 100, 150, 200] {
        let b = post.join(format!("v_boundingBox_{step}.vtk"));
        let t = std::fs::read_to_string(&b).unwrap_or_else(|e| panic!("{}: {e}", b.display()));
        assert!(
            t.contains("DATASET RECTILINEAR_GRID")
                && t.contains("X_COORDINATES 2 double\n0 0.01\n"),
            "{t}"
        );
    }

    // The same deck in LIGGGHTS: the same files and the same fields.
    let ldir = common::scratch("dumps", "liggghts");
    if !run("liggghts", &ldir) {
        return;
    }
    let lpost = ldir.join("post");
    let list = |d: &Path| {
        let mut v: Vec<String> = std::fs::read_dir(d)
            .unwrap()
            .map(|e| e.unwrap().file_name().to_string_lossy().into_owned())
            .collect();
        v.sort();
        v
    };
    assert_eq!(list(&post), list(&lpost));
    for f in ["v_0.vtk", "v_200.vtk", "w_100.vtk"] {
        assert_eq!(fields(&post.join(f)), fields(&lpost.join(f)), "{f}");
    }
    assert_eq!(text, std::fs::read_to_string(lpost.join("d.txt")).unwrap());
    for name in ["i", "v", "omega"] {
        let (a, b) = (
            values(&post.join("v_200.vtk"), name),
            values(&lpost.join("v_200.vtk"), name),
        );
        assert_eq!(a.len(), b.len());
        for (x, y) in a.iter().zip(&b) {
            assert!(
                (x - y).abs() <= 1e-6 * y.abs().max(1e-9),
                "{name}: {x} against {y}"
            );
        }
    }
}
