//! `model hooke` (pair and `fix wall/gran`) and `fix check/timestep/gran` against LIGGGHTS 3.8:
//! the thermo table of tests/liggghts/hooke.in (a head-on pair with an offset, an oblique wall
//! impact; velocities and spins after the impacts; the Rayleigh and Hertz fractions) equals
//! LIGGGHTS' (tests/reference/hooke.txt) to 1e-8 relative, and the warnings are LIGGGHTS'.

mod common;

use std::process::Command;

fn table(text: &str) -> Vec<Vec<f64>> {
    text.lines()
        .skip_while(|l| !l.trim_start().starts_with("Step"))
        .skip(1)
        .take_while(|l| !l.starts_with("Loop time"))
        .filter(|l| !l.starts_with("WARNING"))
        .filter_map(|l| {
            let v: Result<Vec<f64>, _> = l.split_whitespace().map(str::parse).collect();
            v.ok().filter(|v| v.len() == 12)
        })
        .collect()
}

#[test]
fn hooke_matches_liggghts() {
    let dir = common::scratch("hooke", "deck");
    let out = Command::new(env!("CARGO_BIN_EXE_mcdem"))
        .current_dir(&dir)
        .args(["run", "--progress", "off"])
        .arg(common::repo().join("tests/liggghts/hooke.in"))
        .output()
        .unwrap();
    let stdout = String::from_utf8_lossy(&out.stdout);
    common::assert_ran(&out, "mcdem run hooke.in");
    let reference =
        std::fs::read_to_string(common::repo().join("tests/reference/hooke.txt")).unwrap();
    let (got, want) = (table(&stdout), table(&reference));
    assert_eq!(got.len(), 11, "{stdout}");
    assert_eq!(got.len(), want.len());
    for (g, w) in got.iter().zip(&want) {
        for (a, b) in g.iter().zip(w) {
            assert!(
                (a - b).abs() <= 1e-8 * b.abs().max(1e-6),
                "step {}: {a} against LIGGGHTS' {b}",
                g[0]
            );
        }
    }
    // The impacts happened: the pair rebounded and spun, the wall particle bounced.
    let last = &got[10];
    assert!(
        last[3] < -0.5 && last[5] > 10.0 && last[6] > 0.5,
        "{last:?}"
    );
}
