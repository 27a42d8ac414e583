//! The die workflow across engines: `write_data` files that LIGGGHTS 3.8 and mcdem read back
//! unchanged (tests/die/*.in), and the die press from one filled state in both engines.
//!
//! The LIGGGHTS parts are skipped when stock `liggghts` is not installed (the plugin launcher
//! for `model mcdem`), unless MCDEM_REQUIRE_LIGGGHTS=1.

mod common;

use std::path::Path;
use std::process::Command;

fn mcdem(dir: &Path, deck: &Path, vars: &[(&str, &str)]) -> String {
    let mut c = Command::new(env!("CARGO_BIN_EXE_mcdem"));
    c.current_dir(dir)
        .args(["run", "--progress", "off", "--threads", "1"])
        .arg(deck);
    for (k, v) in vars {
        c.args(["-var", k, v]);
    }
    let out = c.output().unwrap();
    let text = String::from_utf8_lossy(&out.stdout).into_owned();
    assert!(
        out.status.success(),
        "mcdem run {}: {text}{}",
        deck.display(),
        String::from_utf8_lossy(&out.stderr)
    );
    text
}

fn liggghts(program: &Path, dir: &Path, deck: &Path, vars: &[(&str, &str)]) -> String {
    let mut c = Command::new(program);
    c.current_dir(dir)
        .arg("-in")
        .arg(deck)
        .args(["-log", "none"]);
    for (k, v) in vars {
        c.args(["-var", k, v]);
    }
    let out = c.output().unwrap();
    let text = String::from_utf8_lossy(&out.stdout).into_owned();
    assert!(
        out.status.success() && !text.contains("ERROR"),
        "{} -in {}: {text}",
        program.display(),
        deck.display()
    );
    text
}

/// A data file without its title line (which names the engine and the step).
fn body(path: &Path) -> String {
    let text = std::fs::read_to_string(path).unwrap();
    text.split_once('\n').unwrap().1.to_string()
}

/// The numbers of a data file's lines after the title, line by line.
fn numbers(path: &Path) -> Vec<Vec<f64>> {
    body(path)
        .lines()
        .map(|l| {
            l.split_whitespace()
                .filter_map(|w| w.parse().ok())
                .collect()
        })
        .collect()
}

#[test]
fn write_data_files_cross_between_engines_unchanged() {
    let dir = common::scratch("die", "write-data");
    let deck = common::repo().join("tests/die/two_atoms.in");
    let copy = common::repo().join("tests/die/copy_data.in");
    mcdem(&dir, &deck, &[("out", "mcdem.data")]);
    // mcdem reads its own file and writes it again unchanged.
    mcdem(&dir, &copy, &[("in", "mcdem.data"), ("out", "mcdem2.data")]);
    assert_eq!(
        body(&dir.join("mcdem.data")),
        body(&dir.join("mcdem2.data"))
    );
    let text = std::fs::read_to_string(dir.join("mcdem.data")).unwrap();
    assert!(text.contains(" 0 0 1\n"), "the image flag in z: {text}");
    if !common::liggghts_available() {
        eprintln!("skipped: liggghts not installed");
        return;
    }
    let stock = Path::new("liggghts");
    liggghts(stock, &dir, &deck, &[("out", "liggghts.data")]);
    // The same file layout; the numbers after the collision agree to rounding.
    let (a, b) = (
        numbers(&dir.join("mcdem.data")),
        numbers(&dir.join("liggghts.data")),
    );
    assert_eq!(a.len(), b.len());
    for (la, lb) in a.iter().zip(&b) {
        assert_eq!(la.len(), lb.len());
        for (x, y) in la.iter().zip(lb) {
            assert!(
                (x - y).abs() <= 1e-12 * x.abs().max(1e-3),
                "{x} against {y}"
            );
        }
    }
    // Each engine reads the other's file and writes it again byte for byte.
    type Engine<'a> = &'a dyn Fn(&[(&str, &str)]);
    let crossed: [(Engine, &str, &str); 2] = [
        (
            &|vars| {
                liggghts(stock, &dir, &copy, vars);
            },
            "mcdem.data",
            "mcdem-via-liggghts.data",
        ),
        (
            &|vars| {
                mcdem(&dir, &copy, vars);
            },
            "liggghts.data",
            "liggghts-via-mcdem.data",
        ),
    ];
    for (run, from, to) in crossed {
        run(&[("in", from), ("out", to)]);
        assert_eq!(body(&dir.join(from)), body(&dir.join(to)));
    }
}

/// `mcdem compare`'s R² lines for `y` against `x` of two curve files: (loading, unloading).
fn r_squared(dir: &Path, reference: &str, other: &str, y: &str) -> (f64, f64) {
    let out = Command::new(env!("CARGO_BIN_EXE_mcdem"))
        .current_dir(dir)
        .args(["compare", reference, other, "--x", "travel_m", "--y", y])
        .output()
        .unwrap();
    let text = String::from_utf8_lossy(&out.stdout).into_owned();
    assert!(out.status.success(), "mcdem compare: {text}");
    let r2 = |branch: &str| common::number_after(&text, branch, "R2 = ").1;
    println!("{y}: {text}");
    (r2("loading"), r2("unloading"))
}

/// The punch file's press, hold and unload lines (stage ≤ 3): the ejection moves the upper
/// punch away without load and would fold back the travel axis.
fn press_curve(dir: &Path, file: &str, into: &str) {
    let text = std::fs::read_to_string(dir.join(file)).unwrap();
    let kept: Vec<&str> = text
        .lines()
        .filter(|l| {
            l.starts_with('#')
                || l.starts_with("time_s")
                || l.split_whitespace().nth(1).is_some_and(|s| s != "4")
        })
        .collect();
    assert!(kept.len() > 50, "{file}: {} lines", kept.len());
    std::fs::write(dir.join(into), kept.join("\n") + "\n").unwrap();
}

/// The travel of the `stage press:` line a deck printed.
fn pressed_travel(screen: &str) -> String {
    common::word_after(screen, "stage press:", "travel ")
        .1
        .to_string()
}

/// The die workflow at 300 particles: mcdem fills and settles the die and writes the filled
/// state; LIGGGHTS 3.8 presses it to 50 kPa, holds, unloads and ejects; mcdem presses the same
/// file along the same punch path (LIGGGHTS' stroke). The upper punch force against its travel
/// agrees with R² ≥ 0.99 on loading and unloading (measured 0.997 and 0.996), the lower punch
/// force with R² ≥ 0.98 (0.994, 0.998). About 4 s of CPU in all.
#[test]
fn die_press_curves_agree_across_engines_from_one_filled_state() {
    let dir = common::scratch("die", "press");
    let decks = common::repo().join("inputs/decks/die");
    let punch = decks.join("punch.stl");
    let punch = punch.to_str().unwrap();
    let fill = mcdem(
        &dir,
        &decks.join("in.fill"),
        &[("vf", "0.15"), ("out", "die")],
    );
    for stage in [
        "stage fill: 1 run, 1 steps",
        "stage settle: 2 runs, 40000 steps",
    ] {
        assert!(fill.contains(&format!("mcdem run: {stage}")), "{fill}");
    }
    assert!(
        fill.contains("stage fill+settle: simulated 0 -> 0.040001"),
        "{fill}"
    );
    assert!(dir.join("die-filled.data").is_file());
    let vars = |out: &'static str| {
        vec![
            ("data", "die-filled.data"),
            ("punch", punch),
            ("out", out),
            ("eject", "0.0001"),
        ]
    };
    if !common::liggghts_available() {
        eprintln!("skipped: liggghts not installed");
        let screen = mcdem(&dir, &decks.join("in.press"), &vars("mcdem"));
        assert!(
            screen.contains("mcdem run: stage eject: 1 run, 2000 steps"),
            "{screen}"
        );
        return;
    }
    let reference = liggghts(
        Path::new("liggghts"),
        &dir,
        &decks.join("in.press"),
        &vars("liggghts"),
    );
    for stage in ["press", "hold", "unload", "eject"] {
        assert!(
            reference.contains(&format!("\nstage {stage}: simulated ")),
            "{reference}"
        );
    }
    let travel = pressed_travel(&reference);
    let mut with_stroke = vars("mcdem");
    with_stroke.push(("stroke", &travel));
    let screen = mcdem(&dir, &decks.join("in.press"), &with_stroke);
    for stage in [
        "stage press: 1 run, ",
        "stage hold: 1 run, 2000 steps",
        "stage unload: ",
        "stage eject: 1 run, 2000 steps",
    ] {
        assert!(screen.contains(&format!("mcdem run: {stage}")), "{screen}");
    }
    let (a, b): (f64, f64) = (
        pressed_travel(&screen).parse().unwrap(),
        travel.parse().unwrap(),
    );
    assert!((a - b).abs() < 1e-9, "the same stroke: {a} against {b}");
    press_curve(&dir, "liggghts-punch.txt", "liggghts-press.txt");
    press_curve(&dir, "mcdem-punch.txt", "mcdem-press.txt");
    let (load, unload) = r_squared(&dir, "liggghts-press.txt", "mcdem-press.txt", "force_N");
    assert!(
        load >= 0.99 && unload >= 0.99,
        "upper punch R² {load} / {unload}"
    );
    let (load, unload) = r_squared(
        &dir,
        "liggghts-press.txt",
        "mcdem-press.txt",
        "lower_force_N",
    );
    assert!(
        load >= 0.98 && unload >= 0.98,
        "lower punch R² {load} / {unload}"
    );
}
