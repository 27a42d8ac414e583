//! `mcdem run` stopped from outside: SIGTERM and SIGINT flush and close the tables, print where
//! the run stopped and exit with 128 + the signal; `kill -9` (no chance to react) still leaves
//! every table readable, whole lines up to the last output step, under its final name.

#[macro_use]
mod common;

use std::path::{Path, PathBuf};
use std::process::{Child, Command, Stdio};
use std::time::{Duration, Instant};

/// One sphere bouncing on a plane for far longer than the test waits; a fix print row (the
/// step) every 200 steps and a fix ave/time row every 500.
const DECK: &str = concat!(
    "\
units si
atom_style granular
boundary f f f
newton off
region box block -1e-3 1e-3 -1e-3 1e-3 -1e-3 1e-3 units box
create_box 1 box
neighbor 2e-5 bin
",
    hertz_materials!("2.58e8", "0.3", "0.5", "0.5"),
    "\
timestep 1e-8
create_atoms 1 single 0 0 1.5e-4 units box
set atom * diameter 2e-4 density 1500
fix w all wall/gran model hertz tangential history primitive type 1 zplane 0
fix g all gravity 9.81 vector 0 0 -1
fix i all nve/sphere
variable s equal step
variable z equal z[1]
fix pr all print 200 \"${s} ${z}\" file pr.txt screen no title \"step z\"
fix av all ave/time 500 1 500 v_z file av.txt
thermo 100000
run 1000000000
"
);

fn scratch(name: &str) -> PathBuf {
    let dir = common::scratch("signal", name);
    std::fs::write(dir.join("deck.in"), DECK).unwrap();
    dir
}

fn start(dir: &Path) -> Child {
    Command::new(env!("CARGO_BIN_EXE_mcdem"))
        .args(["run", "deck.in", "--progress", "off"])
        .current_dir(dir)
        .stdout(Stdio::piped())
        .stderr(Stdio::piped())
        .spawn()
        .unwrap()
}

/// Waits until the fix print table has at least `rows` rows.
fn wait_for_rows(dir: &Path, rows: usize) {
    let t0 = Instant::now();
    loop {
        let n = std::fs::read_to_string(dir.join("pr.txt"))
            .map(|t| t.lines().count().saturating_sub(1))
            .unwrap_or(0);
        if n >= rows {
            return;
        }
        assert!(t0.elapsed() < Duration::from_secs(120), "no output rows");
        std::thread::sleep(Duration::from_millis(20));
    }
}

/// The steps of a table's rows (after its `title_lines`); every line must be whole and the
/// steps must be the output steps `first`, `first + every`, … without a gap.
fn steps(dir: &Path, file: &str, title_lines: usize, first: u64, every: u64) -> Vec<u64> {
    let text = std::fs::read_to_string(dir.join(file)).unwrap();
    assert!(text.ends_with('\n'), "{file}: a partial last line");
    let steps: Vec<u64> = text
        .lines()
        .skip(title_lines)
        .map(|l| {
            let w: Vec<&str> = l.split(' ').collect();
            assert_eq!(w.len(), 2, "{file}: not a whole row: '{l}'");
            w[1].parse::<f64>().unwrap();
            w[0].parse().unwrap()
        })
        .collect();
    let want: Vec<u64> = (0..steps.len() as u64).map(|k| first + k * every).collect();
    assert_eq!(steps, want, "{file}");
    assert!(!dir.join(format!("{file}.partial")).exists());
    steps
}

fn interrupt(signal: i32, name: &str) {
    let dir = scratch(name);
    let child = start(&dir);
    wait_for_rows(&dir, 3);
    // SAFETY: kill(2) on the pid of our own child.
    assert_eq!(unsafe { libc::kill(child.id() as i32, signal) }, 0);
    let out = child.wait_with_output().unwrap();
    let stderr = String::from_utf8_lossy(&out.stderr);
    let stdout = String::from_utf8_lossy(&out.stdout);
    assert_eq!(out.status.code(), Some(128 + signal), "{stderr}");
    let last = stderr.lines().last().unwrap_or("");
    assert!(
        last.starts_with("mcdem: error: deck.in:25: run: interrupted by ") && last.contains(name),
        "{stderr}"
    );
    let stop: u64 = stdout
        .lines()
        .find_map(|l| l.strip_prefix("mcdem run: stopped at step "))
        .unwrap_or_else(|| panic!("{stdout}"))
        .split(';')
        .next()
        .unwrap()
        .parse()
        .unwrap();
    // Both tables are complete up to the step where the run stopped.
    // (fix print does not print at the set-up of the run, fix ave/time does: step 0)
    let pr = steps(&dir, "pr.txt", 1, 200, 200);
    assert_eq!(pr.len() as u64, stop / 200, "stopped at {stop}");
    let av = steps(&dir, "av.txt", 2, 0, 500);
    assert_eq!(av.len() as u64, stop / 500 + 1, "stopped at {stop}");
    let _ = std::fs::remove_dir_all(&dir);
}

#[test]
fn sigterm_keeps_the_tables_and_says_where() {
    interrupt(libc::SIGTERM, "SIGTERM");
}

#[test]
fn sigint_keeps_the_tables_and_says_where() {
    interrupt(libc::SIGINT, "SIGINT");
}

#[test]
fn kill_9_leaves_whole_lines_up_to_the_last_output_step() {
    let dir = scratch("kill");
    let mut child = start(&dir);
    wait_for_rows(&dir, 5);
    child.kill().unwrap(); // SIGKILL
    let status = child.wait().unwrap();
    assert_eq!(status.code(), None, "killed by a signal");
    let pr = steps(&dir, "pr.txt", 1, 200, 200);
    assert!(pr.len() >= 5, "{pr:?}");
    // The ave/time table is less than one of its periods behind the print table.
    let av = steps(&dir, "av.txt", 2, 0, 500);
    assert!(
        av.last().unwrap() + 500 > *pr.last().unwrap(),
        "{av:?} {pr:?}"
    );
    let _ = std::fs::remove_dir_all(&dir);
}
