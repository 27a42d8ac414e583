//! `mcdem run` on broken decks: an unsupported command, a bad value, a missing file and a too
//! large time step each stop the run with one line on stderr that names the deck line to
//! correct and a non-zero exit status; what the run wrote before is kept (whole lines, final
//! name, no partial file).

mod common;

use std::path::Path;
use std::process::Command;

use common::scratch;

/// Two spheres in contact, a `fix print` file and a first `run`; `{extra}` is replaced by the
/// commands under test (after the first run, so that an output file is open when they fail).
const DECK: &str = "\
units si
atom_style granular
atom_modify map array
boundary f f f
newton off
communicate single vel yes
region box block -5e-4 5e-4 -5e-4 5e-4 -5e-4 5e-4 units box
create_box 1 box
neighbor 2e-5 bin
fix m1 all property/global youngsModulus peratomtype 5e6
fix m2 all property/global poissonsRatio peratomtype {nu}
fix m3 all property/global coefficientRestitution peratomtypepair 1 0.5
fix m4 all property/global coefficientFriction peratomtypepair 1 0.5
pair_style gran model hertz tangential history
pair_coeff * *
timestep {dt}
create_atoms 1 single -1e-4 0 0 units box
create_atoms 1 single 1e-4 0 0 units box
set atom * diameter 2.1e-4 density 2500
fix integr all nve/sphere
variable f1x equal fx[1]
fix out all print 10 \"${f1x}\" file out.txt screen no
thermo_style custom step atoms ke
thermo 50
run 100
{extra}
run 100
";

fn deck(nu: &str, dt: &str, extra: &str) -> String {
    DECK.replace("{nu}", nu)
        .replace("{dt}", dt)
        .replace("{extra}", extra)
}

/// `deck.in:N`, N the 1-based number of the first line of `text` that starts with `start`.
fn line_of(text: &str, start: &str) -> String {
    let n = 1 + text
        .lines()
        .position(|l| l.starts_with(start))
        .unwrap_or_else(|| panic!("no line starting with '{start}'"));
    format!("deck.in:{n}")
}

/// [`fails`] without inputs, at the first line of `text` that starts with `at`.
fn fails_at(name: &str, text: &str, at: &str, needle: &str) -> String {
    fails(name, text, &[], &line_of(text, at), needle)
}

/// [`fails_at`] for the deck with `extra` (ν = 0.3, dt = 1e-8 s).
fn fails_at_line(name: &str, extra: &str, at: &str, needle: &str) -> String {
    fails_at(name, &deck("0.3", "1e-8", extra), at, needle)
}

fn files(dir: &Path) -> Vec<String> {
    let mut v: Vec<String> = std::fs::read_dir(dir)
        .unwrap()
        .map(|e| e.unwrap().file_name().to_string_lossy().into_owned())
        .collect();
    v.sort();
    v
}

/// Runs `text` as deck.in in a scratch folder (with the `inputs` written next to it) and checks
/// the failure: non-zero exit, one stderr line naming `at` (FILE:LINE) and containing `needle`,
/// and no new file but the deck's own table. Returns the message.
fn fails(name: &str, text: &str, inputs: &[(&str, &str)], at: &str, needle: &str) -> String {
    let dir = scratch("run-errors", name);
    std::fs::write(dir.join("deck.in"), text).unwrap();
    for (file, content) in inputs {
        std::fs::write(dir.join(file), content).unwrap();
    }
    let before = files(&dir);
    let out = Command::new(env!("CARGO_BIN_EXE_mcdem"))
        .args(["run", "deck.in", "--progress", "off"])
        .current_dir(&dir)
        .output()
        .unwrap();
    let stderr = String::from_utf8_lossy(&out.stderr).into_owned();
    assert!(!out.status.success(), "{name}: the run succeeded\n{stderr}");
    let lines: Vec<&str> = stderr.lines().collect();
    assert_eq!(lines.len(), 1, "{name}: not one line on stderr:\n{stderr}");
    let message = lines[0];
    assert!(
        message.contains(&format!("{at}:")),
        "{name}: the message does not name {at}: {message}"
    );
    assert!(
        message.contains(needle),
        "{name}: '{needle}' is not in: {message}"
    );
    // What the run wrote before it failed is kept, whole lines under the final name: here the
    // fix print table (its title, and a row per 10 steps of the first run if it ran).
    let mut after = files(&dir);
    after.retain(|f| !before.contains(f));
    assert!(
        after.is_empty() || after == ["out.txt"],
        "{name}: unexpected files {after:?} after: {message}"
    );
    if !after.is_empty() {
        let rows = std::fs::read_to_string(dir.join("out.txt")).unwrap();
        assert!(rows.ends_with('\n'), "{name}: a partial line: {rows:?}");
        let n = rows.lines().count();
        assert!(
            n == 1 || n == 1 + 10,
            "{name}: {n} lines in out.txt: {rows}"
        );
    }
    let _ = std::fs::remove_dir_all(&dir);
    message.to_string()
}

#[test]
fn the_good_deck_runs_and_writes_its_output() {
    let dir = scratch("run-errors", "good");
    std::fs::write(dir.join("deck.in"), deck("0.3", "1e-8", "")).unwrap();
    let out = Command::new(env!("CARGO_BIN_EXE_mcdem"))
        .args(["run", "deck.in", "--progress", "off"])
        .current_dir(&dir)
        .output()
        .unwrap();
    common::assert_ran(&out, "mcdem run (the good deck)");
    assert_eq!(files(&dir), ["deck.in", "out.txt"]);
    let rows = std::fs::read_to_string(dir.join("out.txt")).unwrap();
    assert_eq!(rows.lines().count(), 1 + 20, "{rows}");
    let _ = std::fs::remove_dir_all(&dir);
}

#[test]
fn unsupported_command() {
    let text = deck(
        "0.3",
        "1e-8",
        "displace_atoms all random 1e-6 1e-6 1e-6 123457 units box",
    );
    let m = fails_at(
        "unsupported",
        &text,
        "displace_atoms",
        "displace_atoms: unknown command",
    );
    assert!(m.contains("mcdem runs this LIGGGHTS subset"), "{m}");
    // A lattice command needs a lattice: `create_atoms box` before `lattice` names its line.
    fails_at_line(
        "no-lattice",
        "create_atoms 1 box",
        "create_atoms 1 box",
        "create_atoms box|region needs a lattice",
    );
    // A known command with an unsupported style names its line too.
    fails_at_line(
        "unsupported-style",
        "fix spin all move wiggle 1e-5 0 0 1e-3",
        "fix spin",
        "move style 'wiggle' is not supported",
    );
}

#[test]
fn bad_value() {
    // Out of range: checked when the laws are built at the first run, reported at the line
    // that gave the value.
    let text = deck("0.7", "1e-8", "");
    fails_at(
        "bad-range",
        &text,
        "fix m2",
        "poissonsRatio = 0.7 is out of range",
    );
    // Not a valid value at all: reported when the line is read.
    fails_at_line(
        "bad-number",
        "set atom 2 diameter -2e-4",
        "set atom 2",
        "diameter (m) must be > 0",
    );
}

#[test]
fn missing_file() {
    let text = deck(
        "0.3",
        "1e-8",
        "fix plate all mesh/surface file plate.stl type 1",
    );
    fails_at("missing-mesh", &text, "fix plate", "plate.stl");
    fails_at_line("missing-include", "include more.in", "include", "more.in");
    // A line of an included file is named by that file.
    let text = deck("0.3", "1e-8", "include more.in");
    fails(
        "missing-nested",
        &text,
        &[("more.in", "thermo 10\nread_data packing.data\n")],
        "more.in:2",
        "packing.data",
    );
}

/// An output file whose folder is a file: the message says which (before: "File exists").
#[test]
fn output_folder_that_is_a_file() {
    let text = deck(
        "0.3",
        "1e-8",
        "fix p2 all print 10 \"x\" file notes.txt/p2.txt screen no",
    );
    let m = fails(
        "folder-is-a-file",
        &text,
        &[("notes.txt", "a file\n")],
        &line_of(&text, "fix p2"),
        "notes.txt is a file, not a folder",
    );
    assert!(!m.contains("File exists"), "{m}");
}

/// A mesh facet of zero area names the mesh, its file and the facet (before: "mesh: triangle 0
/// is degenerate (zero area)", neither mesh nor file).
#[test]
fn degenerate_mesh_facet() {
    let text = deck(
        "0.3",
        "1e-8",
        "fix plate all mesh/surface file flat.stl type 1\nfix w all wall/gran model hertz tangential history mesh n_meshes 1 meshes plate",
    );
    let stl = "solid x\nfacet normal 0 0 1\nouter loop\nvertex 0 0 -4e-4\nvertex 1e-4 0 -4e-4\nvertex 2e-4 0 -4e-4\nendloop\nendfacet\nendsolid x\n";
    fails(
        "degenerate-facet",
        &text,
        &[("flat.stl", stl)],
        &line_of(&text, "fix w "),
        "mesh 'plate' (flat.stl): mesh: facet 1 of 1 is degenerate (zero area)",
    );
}

/// `thermo_modify format N` past the last column, refused as LIGGGHTS refuses it (before: the
/// format was ignored).
#[test]
fn thermo_format_of_a_missing_column() {
    fails_at_line(
        "thermo-format-column",
        "thermo_modify format 4 %g",
        "thermo_modify",
        "format 4: the thermo output has 3 columns (allowed 1..=3)",
    );
}

#[test]
fn too_large_time_step() {
    // 1e-4 s is several times the Rayleigh time step of these spheres (1.3e-5 s).
    let text = deck("0.3", "1e-4", "");
    fails_at(
        "large-dt",
        &text,
        "timestep",
        "larger than the Rayleigh time step",
    );
    // A time step changed between runs is checked at the next run.
    fails_at_line(
        "large-dt-later",
        "timestep 5e-5",
        "timestep 5e-5",
        "larger than the Rayleigh time step",
    );
}

/// `fix wall/reflect`: what LIGGGHTS refuses stops at the fix's line (no face, a face twice, a
/// position that is not EDGE / a number / v_name, a periodic axis, an `average` outside
/// 1..=10⁶ steps); a face variable that does
/// not exist or is not equal-style stops at the next `run`, naming the fix and its line.
#[test]
fn wall_reflect_errors() {
    for (name, fix, needle) in [
        (
            "reflect-no-face",
            "fix keep all wall/reflect",
            "needs at least one face",
        ),
        (
            "reflect-twice",
            "fix keep all wall/reflect zlo 0.0 zlo 1e-4",
            "face zlo given twice",
        ),
        (
            "reflect-position",
            "fix keep all wall/reflect zhi top",
            "'top' is not EDGE, a number or v_name",
        ),
        (
            "reflect-keyword",
            "fix keep all wall/reflect zhi 1e-4 side in",
            "'side' is not a face",
        ),
        (
            "reflect-average-zero",
            "fix keep all wall/reflect zhi 1e-4 average 0",
            "wall/reflect average (steps over which f_ID[k] averages a face's load) must be at least 1",
        ),
        (
            "reflect-average-large",
            "fix keep all wall/reflect zhi 1e-4 average 2000000",
            "at most 1000000 steps (allowed 1..=1000000)",
        ),
        (
            "reflect-inelastic",
            "fix keep all wall/reflect zhi 1e-4 inelastic maybe",
            "wall/reflect inelastic: expected yes or no, got 'maybe'",
        ),
    ] {
        let text = deck("0.3", "1e-8", fix);
        fails_at(name, &text, "fix keep", needle);
    }
    let text = deck("0.3", "1e-8", "fix keep all wall/reflect xlo EDGE")
        .replace("boundary f f f", "boundary p f f");
    fails_at(
        "reflect-periodic",
        &text,
        "fix keep",
        "the x boundary is periodic",
    );
    let last_run = |t: &str| format!("deck.in:{}", t.lines().count());
    let text = deck("0.3", "1e-8", "fix keep all wall/reflect zhi v_top");
    let m = fails(
        "reflect-no-variable",
        &text,
        &[],
        &last_run(&text),
        "no variable 'top'",
    );
    assert!(m.contains(&line_of(&text, "fix keep")), "{m}");
    let text = deck(
        "0.3",
        "1e-8",
        "variable top index 1e-4\nfix keep all wall/reflect zhi v_top",
    );
    fails(
        "reflect-index-variable",
        &text,
        &[],
        &last_run(&text),
        "v_top is a variable of style index; a face needs an equal-style variable",
    );
}

/// Two `fix wall/gran ... mesh` fixes: LIGGGHTS stops with "More than one wall of type 'mesh'
/// is not supported"; mcdem refuses the second at its line.
#[test]
fn two_mesh_walls_are_refused_as_liggghts_refuses_them() {
    let plate = "solid p\nfacet normal 0 0 1\nouter loop\nvertex -1e-3 -1e-3 -4e-4\nvertex 1e-3 -1e-3 -4e-4\nvertex 0 1e-3 -4e-4\nendloop\nendfacet\nendsolid p\n";
    let walls = "fix a all mesh/surface file p.stl type 1\nfix b all mesh/surface file p.stl type 1 move 0 0 7e-4\nfix wa all wall/gran model hertz tangential history mesh n_meshes 1 meshes a\nfix wb all wall/gran model hertz tangential history mesh n_meshes 1 meshes b";
    let text = deck("0.3", "1e-8", walls);
    let m = fails(
        "two-mesh-walls",
        &text,
        &[("p.stl", plate)],
        &line_of(&text, "fix wb"),
        "fix 'wa' (deck.in:",
    );
    assert!(m.contains("More than one wall of type mesh"), "{m}");
}

/// `one_sided on` is a setting of model mcdem's mesh walls: refused on a primitive wall, on a
/// hertz wall and on the pair style, at the line that gives it.
#[test]
fn one_sided_only_on_mcdem_mesh_walls() {
    for (name, extra, at, needle) in [
        (
            "one-sided-primitive",
            "fix w all wall/gran model mcdem tangential history primitive type 1 zplane -4e-4 one_sided on",
            "fix w",
            "only a mesh wall can be one-sided",
        ),
        (
            "one-sided-hertz",
            "fix w all wall/gran model hertz tangential history primitive type 1 zplane -4e-4 one_sided on",
            "fix w",
            "'one_sided' is not a setting of model hertz",
        ),
        (
            "one-sided-pair",
            "pair_style gran model mcdem tangential history one_sided on",
            "pair_style gran model mcdem",
            "one_sided is a setting of mesh walls",
        ),
    ] {
        let text = deck("0.3", "1e-8", extra);
        fails(name, &text, &[], &line_of(&text, at), needle);
    }
}

/// A message that begins with its command's name (the variables' `next: ...`, the executor's
/// `fix adapt: ...`) names the command once, not twice.
#[test]
fn the_command_is_named_once() {
    let cases = [
        (
            "next",
            "variable x equal 1\nnext x\n",
            "next x",
            "next",
            "variable x is equal style",
        ),
        (
            "adapt",
            "variable r equal 1\nfix ad all adapt 1 atom diameter v_r\n",
            "fix ad",
            "fix adapt",
            "v_r is not an atom-style variable",
        ),
    ];
    for (name, extra, at, command, what) in cases {
        let message = fails_at_line(name, extra, at, &format!(": {command}: {what}"));
        assert!(
            !message.contains(&format!("{command}: {command}:")),
            "{name}: named twice: {message}"
        );
    }
}
