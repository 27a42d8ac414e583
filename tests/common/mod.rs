//! Helpers shared by the integration tests.
#![allow(dead_code)]

use mcdem::law::{
    ContactHistory, ContactInput, Material, Options, PairCoefficients, PairKind, PairLaw, Rolling,
};

/// docs/model.md §17 common set-up: E = 2.58e8 Pa, ν = 0.3, ρ = 1541.1 kg/m³, R = 100 µm.
pub const E: f64 = 2.58e8;
pub const NU: f64 = 0.3;
pub const RHO: f64 = 1541.1;
pub const R: f64 = 1e-4;

pub fn particle() -> Material {
    Material {
        youngs_modulus: E,
        poissons_ratio: NU,
    }
}

pub fn wall() -> Material {
    Material {
        youngs_modulus: 7.62e10,
        poissons_ratio: 0.31,
    }
}

pub fn mass(radius: f64) -> f64 {
    RHO * 4.0 / 3.0 * std::f64::consts::PI * radius.powi(3)
}

/// The paper's Table 3 law for MCC-A with a chosen restitution and β.
pub fn paper_coefficients(restitution: f64, beta: f64) -> PairCoefficients {
    PairCoefficients {
        coefficient_restitution: restitution,
        coefficient_friction: 0.561,
        coefficient_rolling_friction: 0.3,
        unloading_stiffness: 120.0,
        adhesion_stiffness: 0.5,
        plasticity_depth: 0.99,
        pull_off_force: 0.0,
        multicontact_prefactor: beta,
        loading_stiffness: 0.0,
    }
}

pub fn law(c: PairCoefficients, o: Options) -> PairLaw {
    PairLaw::new(&particle(), &particle(), &c, &o, PairKind::Particle).expect("valid law")
}

/// Assert that `actual` equals the value printed as `printed` in docs/model.md §17 to within half a
/// unit of its last printed digit (the precision the reference states), plus `extra` relative.
#[track_caller]
pub fn assert_printed(actual: f64, printed: &str) {
    let expected: f64 = printed.parse().expect("number");
    let (mantissa, exponent) = match printed.to_ascii_lowercase().split_once('e') {
        Some((m, e)) => (m.to_string(), e.parse::<i32>().expect("exponent")),
        None => (printed.to_string(), 0),
    };
    let decimals = mantissa.split_once('.').map_or(0, |(_, d)| d.len()) as i32;
    let half_unit = 0.5 * 10f64.powi(exponent - decimals);
    let tolerance = half_unit * (1.0 + 1e-6) + 1e-15 * expected.abs();
    assert!(
        (actual - expected).abs() <= tolerance,
        "expected {printed}, got {actual:.12e} (difference {:.3e}, tolerance {tolerance:.3e})",
        actual - expected
    );
}

/// Relative closeness for values computed two ways.
#[track_caller]
pub fn assert_rel(actual: f64, expected: f64, rel: f64) {
    let scale = expected.abs().max(actual.abs()).max(1e-300);
    assert!(
        (actual - expected).abs() <= rel * scale,
        "expected {expected:.15e}, got {actual:.15e} (relative difference {:.3e} > {rel:e})",
        (actual - expected).abs() / scale
    );
}

/// The repository root (the tests' decks, packings and the plugin's build folder are below it).
pub fn repo() -> std::path::PathBuf {
    std::path::PathBuf::from(env!("CARGO_MANIFEST_DIR"))
}

/// An empty scratch folder `mcdem-{prefix}-{name}-{process id}` in the temporary folder (a
/// leftover of that name is removed first).
pub fn scratch(prefix: &str, name: &str) -> std::path::PathBuf {
    let dir = std::env::temp_dir().join(format!("mcdem-{prefix}-{name}-{}", std::process::id()));
    let _ = std::fs::remove_dir_all(&dir);
    std::fs::create_dir_all(&dir).unwrap();
    dir
}

/// [`scratch`]`(prefix, name)` holding the file `file` with `text`: the folder and the file.
pub fn scratch_file(
    prefix: &str,
    name: &str,
    file: &str,
    text: &str,
) -> (std::path::PathBuf, std::path::PathBuf) {
    let dir = scratch(prefix, name);
    let path = dir.join(file);
    std::fs::write(&path, text).unwrap();
    (dir, path)
}

/// The LIGGGHTS launcher with the mcdem plugin: `$MCDEM_LIGGGHTS`, else
/// liggghts-plugin/build/liggghts-mcdem (`make -C liggghts-plugin` builds it). When it is
/// missing: a panic if MCDEM_REQUIRE_LIGGGHTS=1 (CI), else `None` after the line
/// `{skipped}: PATH not built` on stderr.
pub fn launcher(skipped: &str) -> Option<std::path::PathBuf> {
    let path = std::env::var_os("MCDEM_LIGGGHTS")
        .map(std::path::PathBuf::from)
        .unwrap_or_else(|| repo().join("liggghts-plugin/build/liggghts-mcdem"));
    if path.is_file() {
        return Some(path);
    }
    if std::env::var("MCDEM_REQUIRE_LIGGGHTS").as_deref() == Ok("1") {
        panic!(
            "{} is missing and MCDEM_REQUIRE_LIGGGHTS=1: run make -C liggghts-plugin",
            path.display()
        );
    }
    eprintln!("{skipped}: {} not built", path.display());
    None
}

/// Whether stock Debian `liggghts` runs here (for decks without the plugin); when it does not,
/// a panic if MCDEM_REQUIRE_LIGGGHTS=1 (CI), else false.
pub fn liggghts_available() -> bool {
    let found = std::process::Command::new("liggghts")
        .args(["-log", "none", "-h"])
        .current_dir(std::env::temp_dir())
        .output()
        .map(|o| o.status.success() || !o.stdout.is_empty())
        .unwrap_or(false);
    if !found && std::env::var("MCDEM_REQUIRE_LIGGGHTS").as_deref() == Ok("1") {
        panic!("liggghts is not installed and MCDEM_REQUIRE_LIGGGHTS=1");
    }
    found
}

/// `mcdem ARG...`, finished: its `Output` (a macro, as Cargo names the binary only to
/// integration tests, and examples include this file too).
#[allow(unused_macros)]
macro_rules! mcdem_output {
    ($($arg:expr),+ $(,)?) => {
        std::process::Command::new(env!("CARGO_BIN_EXE_mcdem"))
            $(.arg($arg))+
            .output()
            .unwrap()
    };
}

/// The material and pair lines of a one-type LIGGGHTS deck with the Hertz model (`fix m1`…`m4`,
/// `pair_style`, `pair_coeff`), from Young's modulus, Poisson's ratio, the restitution and the
/// friction as they are written in the deck: a string literal, for `concat!` in a deck constant.
#[allow(unused_macros)]
macro_rules! hertz_materials {
    ($youngs:literal, $poisson:literal, $restitution:literal, $friction:literal) => {
        concat!(
            "fix m1 all property/global youngsModulus peratomtype ",
            $youngs,
            "\nfix m2 all property/global poissonsRatio peratomtype ",
            $poisson,
            "\nfix m3 all property/global coefficientRestitution peratomtypepair 1 ",
            $restitution,
            "\nfix m4 all property/global coefficientFriction peratomtypepair 1 ",
            $friction,
            "\npair_style gran model hertz tangential history\npair_coeff * *\n",
        )
    };
}

/// A seeded uniform [0, 1) generator (64-bit LCG, top 53 bits) for reproducible test scenes.
pub fn uniform(seed: u64) -> impl FnMut() -> f64 {
    let mut state = seed;
    move || {
        state = state
            .wrapping_mul(6364136223846793005)
            .wrapping_add(1442695040888963407);
        (state >> 11) as f64 / (1u64 << 53) as f64
    }
}

/// The four sites of a face-centred cubic cell, in units of the lattice constant.
pub const FCC_BASIS: [[f64; 3]; 4] = [
    [0.0, 0.0, 0.0],
    [0.5, 0.5, 0.0],
    [0.5, 0.0, 0.5],
    [0.0, 0.5, 0.5],
];

/// A contact along x of two spheres of radii `ri`, `rj` (m) and density [`RHO`] overlapping by
/// `overlap` (m), at rest, with dt = 1e-8 s; the other fields are `ContactInput`'s defaults.
pub fn contact_input(overlap: f64, ri: f64, rj: f64) -> ContactInput<'static> {
    ContactInput {
        normal: nalgebra::Vector3::x(),
        overlap,
        radius_i: ri,
        radius_j: rj,
        mass_i: mass(ri),
        mass_j: mass(rj),
        dt: 1e-8,
        ..Default::default()
    }
}

/// The particle law of the contact bench and the contact_loop example: [`paper_coefficients`]
/// with e = 0.352 and β = 1.3, CDT rolling.
pub fn cdt_law() -> PairLaw {
    let o = Options {
        rolling: Rolling::Cdt,
        ..Options::default()
    };
    law(paper_coefficients(0.352, 1.3), o)
}

/// The one contact of the contact bench and the contact_loop example, on its un/reloading
/// branch: spheres of radii `r` and 0.8 `r` and masses `mass_i`, `mass_j`, sliding and rolling.
pub fn one_contact(r: f64, mass_i: f64, mass_j: f64) -> (ContactInput<'static>, ContactHistory) {
    let input = ContactInput {
        normal: nalgebra::Vector3::new(0.6, 0.0, 0.8),
        overlap: 4.6e-6,
        radius_i: r,
        radius_j: 0.8 * r,
        mass_i,
        mass_j,
        velocity_i: nalgebra::Vector3::new(0.0, 0.01, -0.02),
        velocity_j: nalgebra::Vector3::new(0.001, 0.0, 0.0),
        omega_i: nalgebra::Vector3::new(0.0, 0.0, 3.0),
        omega_j: nalgebra::Vector3::new(1.0, 0.0, 0.0),
        trace_i: 2e7,
        trace_j: 3e7,
        dt: 1e-8,
        update_history: true,
        ..Default::default()
    };
    let history = ContactHistory {
        max_overlap: 5e-6,
        tangential_displacement: [0.0; 3],
        ..Default::default()
    };
    (input, history)
}

/// The law between a particle and a wall of the common set-up ([`particle`], [`wall`]).
pub fn wall_law(c: PairCoefficients, o: Options) -> PairLaw {
    PairLaw::new(&particle(), &wall(), &c, &o, PairKind::Wall).expect("valid law")
}

/// Least-squares slope of ln y against ln x.
pub fn log_slope(x: &[f64], y: &[f64]) -> f64 {
    let lx: Vec<f64> = x.iter().map(|v| v.ln()).collect();
    let ly: Vec<f64> = y.iter().map(|v| v.ln()).collect();
    let n = lx.len() as f64;
    let (mx, my) = (lx.iter().sum::<f64>() / n, ly.iter().sum::<f64>() / n);
    let sxy: f64 = lx.iter().zip(&ly).map(|(a, b)| (a - mx) * (b - my)).sum();
    let sxx: f64 = lx.iter().map(|a| (a - mx) * (a - mx)).sum();
    sxy / sxx
}

/// The column `name` of a loaded table.
pub fn column(t: &mcdem::analysis::curve::Table, name: &str) -> Vec<f64> {
    let k = t.column(name, "table").unwrap();
    t.rows.iter().map(|r| r[k]).collect()
}

/// A finished command's success, stdout and stderr.
pub fn outcome(out: &std::process::Output) -> (bool, String, String) {
    (
        out.status.success(),
        String::from_utf8_lossy(&out.stdout).into_owned(),
        String::from_utf8_lossy(&out.stderr).into_owned(),
    )
}

/// The numbers of a whitespace-separated table after its header line (blank lines skipped).
pub fn table_rows(text: &str) -> Vec<Vec<f64>> {
    text.lines()
        .skip(1)
        .filter(|l| !l.trim().is_empty())
        .map(|l| l.split_whitespace().map(|v| v.parse().unwrap()).collect())
        .collect()
}

/// Assert that the finished command `out` succeeded; the message names `what` and shows its
/// stdout and stderr.
#[track_caller]
pub fn assert_ran(out: &std::process::Output, what: &str) {
    assert!(
        out.status.success(),
        "{what} failed:\n{}{}",
        String::from_utf8_lossy(&out.stdout),
        String::from_utf8_lossy(&out.stderr)
    );
}

/// Assert that the finished LIGGGHTS run `out` succeeded and printed no `ERROR` (LIGGGHTS can
/// exit 0 after one); its stdout.
#[track_caller]
pub fn assert_ran_clean(out: &std::process::Output, what: &str) -> String {
    let stdout = String::from_utf8_lossy(&out.stdout).into_owned();
    assert!(
        out.status.success() && !stdout.contains("ERROR"),
        "{what} failed:\n{stdout}{}",
        String::from_utf8_lossy(&out.stderr)
    );
    stdout
}

/// Assert that the finished command `out` failed; its stderr.
#[track_caller]
pub fn failure(out: &std::process::Output) -> String {
    assert!(
        !out.status.success(),
        "expected a failure, got success:\n{}",
        String::from_utf8_lossy(&out.stdout)
    );
    String::from_utf8_lossy(&out.stderr).into_owned()
}

/// The generated document `doc` cut at the markers `begin` and `end`: what comes before
/// `begin`, the section between them, and what follows `end`.
fn doc_parts(doc: &std::path::Path, begin: &str, end: &str) -> (String, String, String) {
    let text = std::fs::read_to_string(doc).unwrap();
    let name = doc.display();
    let (head, rest) = text
        .split_once(begin)
        .unwrap_or_else(|| panic!("{name}: begin marker"));
    let (section, tail) = rest
        .split_once(end)
        .unwrap_or_else(|| panic!("{name}: end marker"));
    (head.into(), section.into(), tail.into())
}

/// The lines of a generated section of `doc`, between its `begin` and `end` markers.
pub fn doc_section_lines(doc: &std::path::Path, begin: &str, end: &str) -> Vec<String> {
    let (_, section, _) = doc_parts(doc, begin, end);
    section
        .lines()
        .filter(|l| !l.is_empty())
        .map(String::from)
        .collect()
}

/// Whether the section of the generated document `doc` between the markers `begin` and `end`
/// differs from `table` (one row a line); with `MCDEM_BLESS=1` it is rewritten instead (false).
pub fn doc_section_is_stale(
    doc: &std::path::Path,
    begin: &str,
    end: &str,
    table: &[String],
) -> bool {
    let (head, section, tail) = doc_parts(doc, begin, end);
    let text = format!("{head}{begin}{section}{end}{tail}");
    let fresh = format!("{head}{begin}\n{}\n{end}{tail}", table.join("\n"));
    if std::env::var_os("MCDEM_BLESS").is_some() {
        std::fs::write(doc, &fresh).unwrap();
        return false;
    }
    fresh != text
}

/// A LIGGGHTS message line without the source location LIGGGHTS appends, ` (src/file.h:123)`.
pub fn without_source(line: &str) -> String {
    match line
        .trim_end()
        .strip_suffix(')')
        .and_then(|l| l.rsplit_once(" ("))
    {
        Some((text, place)) if place.contains(".h:") || place.contains(".cpp:") => text.into(),
        _ => line.into(),
    }
}

/// Assert that the finished command `out` failed with a one-line error that names all of
/// `words`.
#[track_caller]
pub fn assert_one_line_failure(out: &std::process::Output, words: &[&str]) {
    let err = failure(out);
    assert!(words.iter().all(|w| err.contains(w)), "{err}");
    assert_eq!(err.lines().count(), 1, "{err}");
}

/// The first line of `text` that starts with `prefix`; panics naming it when there is none.
#[track_caller]
pub fn line_starting<'a>(text: &'a str, prefix: &str) -> &'a str {
    text.lines()
        .find(|l| l.starts_with(prefix))
        .unwrap_or_else(|| panic!("no line starting with '{prefix}' in:\n{text}"))
}

/// The word after `marker` in `line`, up to a comma or white space.
fn word_in<'a>(line: &'a str, marker: &str) -> Option<&'a str> {
    line.split(marker)
        .nth(1)
        .and_then(|s| s.split(|c: char| c == ',' || c.is_whitespace()).next())
}

/// The first line of `text` that starts with `prefix`, and the word after `marker` in it (up to
/// a comma or white space); panics naming what is missing.
#[track_caller]
pub fn word_after<'a>(text: &'a str, prefix: &str, marker: &str) -> (&'a str, &'a str) {
    let line = line_starting(text, prefix);
    let word = word_in(line, marker).unwrap_or_else(|| panic!("no '{marker}' in: {line}"));
    (line, word)
}

/// The first line of `text` that starts with `prefix`, and the number after `marker` in it (up
/// to a comma or white space); panics naming what is missing.
#[track_caller]
pub fn number_after<'a>(text: &'a str, prefix: &str, marker: &str) -> (&'a str, f64) {
    let line = line_starting(text, prefix);
    let value = word_in(line, marker)
        .and_then(|s| s.parse().ok())
        .unwrap_or_else(|| panic!("no number after '{marker}' in: {line}"));
    (line, value)
}

/// `mcdem run` options of the deck tests: no progress bar, one thread, `quiet` as given.
pub fn run_options(quiet: bool) -> mcdem::run::RunOptions {
    mcdem::run::RunOptions {
        progress: mcdem::run::Progress::Off,
        threads: 1,
        quiet,
        ..mcdem::run::RunOptions::default()
    }
}
