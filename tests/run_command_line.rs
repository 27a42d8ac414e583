//! `mcdem run` as LIGGGHTS users type it: `-in FILE`, `-var`, `-log`, `-screen`, `-echo` in any
//! order among mcdem's own options; the `echo` and `log` commands; `region block` bounds `INF`
//! and `EDGE` with LIGGGHTS' meaning (INF is −∞ as a lower bound; both need the box).

#[macro_use]
mod common;

use std::path::{Path, PathBuf};
use std::process::Command;

/// A one-type deck in the closed cube of half-edge `h` (m): the box, the `regions` (lines 6 on),
/// the Hertz materials of both decks, Δt = 1e-7 s, then `body`.
fn cube_deck(h: &str, regions: &str, body: &str) -> String {
    format!(
        "units si\natom_style granular\nboundary f f f
region box block -{h} {h} -{h} {h} -{h} {h} units box\ncreate_box 1 box\n{regions}{}timestep 1e-7
{body}",
        hertz_materials!("5e6", "0.3", "0.5", "0.5")
    )
}

/// Two spheres, one left of x = 0; the `echo` and `log` commands.
fn deck() -> String {
    let left = "region left block INF 0 EDGE EDGE INF INF units box\n";
    cube_deck("5e-4", left, TWO_SPHERES)
}

const TWO_SPHERES: &str = "\
create_atoms 1 single -2e-4 0 0 units box
create_atoms 1 single 2e-4 0 0 units box
set atom * diameter 1e-4 density 2500
group lefties region left
variable n equal count(lefties)
print \"left: ${n} of ${m}\"
echo none
print \"after echo none\"
";

fn dir(name: &str) -> PathBuf {
    let d = Path::new(env!("CARGO_TARGET_TMPDIR")).join(name);
    let _ = std::fs::remove_dir_all(&d);
    std::fs::create_dir_all(&d).unwrap();
    d
}

/// `mcdem` in `d` with the words of `line` (split at white space) as its arguments.
fn mcdem(d: &Path, line: &str) -> (bool, String, String) {
    let out = Command::new(env!("CARGO_BIN_EXE_mcdem"))
        .current_dir(d)
        .args(line.split_whitespace())
        .output()
        .unwrap();
    common::outcome(&out)
}

#[test]
fn liggghts_switches_in_any_order_with_a_log() {
    let d = dir("cmdline-switches");
    std::fs::write(d.join("deck.in"), deck()).unwrap();
    // The LIGGGHTS order (-in first, -var before an mcdem option) and a log file.
    let (ok, stdout, stderr) = mcdem(
        &d,
        "run -in deck.in -var m 2 --progress off -log run.log -echo both",
    );
    assert!(ok, "{stderr}");
    // One of the two spheres is left of x = 0: INF as a lower bound is -infinity.
    assert!(stdout.contains("left: 1 of 2"), "{stdout}");
    // echo both: the commands on the screen until `echo none`.
    assert!(stdout.contains("\ncreate_box 1 box\n"), "{stdout}");
    assert!(!stdout.contains("print \"after echo none\""), "{stdout}");
    let log = std::fs::read_to_string(d.join("run.log")).unwrap();
    assert!(log.contains("create_box 1 box\n"), "{log}");
    assert!(log.contains("left: 1 of 2\n"), "{log}");
    assert!(log.contains("after echo none\n"), "{log}");
    assert!(log.contains("mcdem run: 0 runs"), "{log}");

    // -screen none: nothing on the standard output; the log still gets everything.
    let (ok, stdout, stderr) = mcdem(&d, "run deck.in -screen none -v m 2 -log quiet.log");
    assert!(ok, "{stderr}");
    assert_eq!(stdout, "");
    let log = std::fs::read_to_string(d.join("quiet.log")).unwrap();
    assert!(log.contains("left: 1 of 2\n"), "{log}");
}

/// `-log` (or the `log` command) naming the deck or an include being read would overwrite it
/// with the screen: refused, and the deck is left as it was.
#[test]
fn a_log_file_that_is_the_deck_is_refused() {
    let d = dir("cmdline-log-deck");
    let text = deck();
    std::fs::write(d.join("deck.in"), &text).unwrap();
    // the run fails and its message holds every one of `says`
    let refused = |command: &str, says: &[&str]| {
        let (ok, _, stderr) = mcdem(&d, command);
        assert!(!ok, "{command}: ran");
        for s in says {
            assert!(stderr.contains(s), "{command}: '{s}' is not in {stderr}");
        }
    };
    refused(
        "run deck.in --progress off -var m 2 -log deck.in",
        &[
            "-log",
            "is the input script deck.in, which it would overwrite",
        ],
    );
    assert_eq!(std::fs::read_to_string(d.join("deck.in")).unwrap(), text);
    std::fs::write(d.join("more.in"), "log ./more.in append\n").unwrap();
    let included = text.replace("echo none\n", "echo none\ninclude more.in\n");
    std::fs::write(d.join("deck.in"), &included).unwrap();
    refused(
        "run deck.in --progress off -var m 2",
        &[
            "more.in:1:",
            "is the input script more.in, which it would append to",
        ],
    );
    assert_eq!(
        std::fs::read_to_string(d.join("more.in")).unwrap(),
        "log ./more.in append\n"
    );
}

#[test]
fn log_command_switches_the_file_and_errors_reach_it() {
    let d = dir("cmdline-log-command");
    let deck = deck().replace(
        "echo none\n",
        "log second.log\nprint \"in the second log\"\nlog none\nprint \"in no log\"\nlog second.log append\nfix bad all nve/nothing\n",
    );
    std::fs::write(d.join("deck.in"), deck).unwrap();
    let (ok, stdout, stderr) = mcdem(&d, "run deck.in --progress off -var m 2 -log first.log");
    assert!(!ok);
    assert!(stdout.contains("in no log"), "{stdout}");
    assert!(stderr.contains("deck.in:"), "{stderr}");
    let first = std::fs::read_to_string(d.join("first.log")).unwrap();
    assert!(first.contains("left: 1 of 2\n"), "{first}");
    assert!(!first.contains("in the second log"), "{first}");
    let second = std::fs::read_to_string(d.join("second.log")).unwrap();
    assert!(second.contains("in the second log\n"), "{second}");
    assert!(!second.contains("in no log"), "{second}");
    // The error line is appended to the log open at the time.
    assert!(second.contains("ERROR: deck.in:"), "{second}");
}

#[test]
fn region_bounds_refused_as_liggghts_refuses_them() {
    let d = dir("cmdline-region-bounds");
    let before_box = "atom_style granular\nregion r block INF 1 0 1 0 1\n";
    std::fs::write(d.join("a.in"), before_box).unwrap();
    let (ok, _, stderr) = mcdem(&d, "run a.in");
    assert!(!ok);
    assert!(
        stderr.contains("a.in:2") && stderr.contains("need the box"),
        "{stderr}"
    );
    std::fs::write(
        d.join("b.in"),
        deck().replace("region left block INF 0", "region left block -INF 0"),
    )
    .unwrap();
    let (ok, _, stderr) = mcdem(&d, "run b.in -var m 2");
    assert!(!ok);
    assert!(
        stderr.contains("b.in:6") && stderr.contains("'-INF' is not a bound"),
        "{stderr}"
    );
    // -in twice, a switch without its value.
    let (ok, _, stderr) = mcdem(&d, "run -in a.in -in b.in");
    assert!(!ok && stderr.contains("given twice"), "{stderr}");
    let (ok, _, stderr) = mcdem(&d, "run b.in -log");
    assert!(!ok && stderr.contains("-log needs a value"), "{stderr}");
}

/// Three free spheres; `temp` before and after `compute_modify thermo_temp extra/dof 0`.
fn temp_deck() -> String {
    cube_deck("5e-3", "", THREE_FREE_SPHERES)
}

const THREE_FREE_SPHERES: &str = "\
create_atoms 1 single -2e-3 0 0 units box
create_atoms 1 single 2e-3 0 0 units box
create_atoms 1 single 0 2e-3 0 units box
set atom 1 diameter 1e-4 density 2500 vx 0.1
set atom 2 diameter 1e-4 density 2500 vy -0.2
set atom 3 diameter 2e-4 density 2500 vz 0.05
fix integr all nve/sphere
compute_modify thermo_temp dynamic yes
thermo_style custom step atoms temp ke
thermo_modify norm no
thermo 10
run 10
compute_modify thermo_temp extra/dof 0
run 10
";

#[test]
fn temp_keyword_and_thermo_temp_as_liggghts() {
    let d = dir("cmdline-temp");
    std::fs::write(d.join("t.in"), temp_deck()).unwrap();
    let (ok, stdout, stderr) = mcdem(&d, "run t.in --progress off");
    assert!(ok, "{stderr}");
    // T = Σ m v² / (dof k_B), dof = 3N − extra (LAMMPS compute temp, units si).
    let mass = |d: f64| 2500.0 * std::f64::consts::PI / 6.0 * d * d * d;
    let mv2 = mass(1e-4) * 0.01 + mass(1e-4) * 0.04 + mass(2e-4) * 0.0025;
    let kb = 1.3806504e-23;
    let temps: Vec<f64> = stdout
        .lines()
        .filter_map(|l| {
            let w: Vec<&str> = l.split_whitespace().collect();
            (w.len() == 4 && w[1] == "3").then(|| w[2].parse().unwrap())
        })
        .collect();
    assert_eq!(temps.len(), 4, "{stdout}");
    for (t, dof) in temps.iter().zip([6.0, 6.0, 9.0, 9.0]) {
        let expected = mv2 / (dof * kb);
        assert!((t / expected - 1.0).abs() < 1e-6, "{t} against {expected}");
    }
    // LIGGGHTS 3.8 prints 1.1061186e+12 and 7.374124e+11 for this deck.
    assert!(
        stdout.contains("1.1061186e+12") && stdout.contains("7.374124e+11"),
        "{stdout}"
    );
    // Any other compute ID must exist.
    let bad = temp_deck().replace(
        "compute_modify thermo_temp dynamic",
        "compute_modify mytemp dynamic",
    );
    std::fs::write(d.join("bad.in"), bad).unwrap();
    let (ok, _, stderr) = mcdem(&d, "run bad.in");
    assert!(
        !ok && stderr.contains("no compute with ID 'mytemp'"),
        "{stderr}"
    );
}
