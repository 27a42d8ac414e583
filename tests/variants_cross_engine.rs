//! The stress variants `mc_volume lens|local` and `pressure lateral` in both engines: the
//! compaction deck (inputs/decks/compaction.in) on the smallest MCC-A packing, β = 3, 30 %
//! strain in 6000 steps, loading only, run by `mcdem run` and by LIGGGHTS with the plugin (the
//! lens + lateral case on 2 MPI ranks, so that the ghosts' σ and the owners' volume sums are
//! exercised). Tolerances: loading R² (paper Eq. 15) ≥ 0.9999 between the engines, and at the
//! end of the stroke the engines closer than a third of what the variant changes in σ_top
//! (so a plugin that ignored the option would fail).
//!
//! The launcher is `$MCDEM_LIGGGHTS`, else liggghts-plugin/build/liggghts-mcdem; the test is
//! skipped when it is missing, unless MCDEM_REQUIRE_LIGGGHTS=1.

mod common;

use std::path::Path;
use std::process::Command;

use common::{launcher, repo};
use mcdem::analysis::compare::compare_curves;
use mcdem::analysis::curve::Table;

const VARS: [(&str, &str); 8] = [
    ("material", "mcc-a"),
    ("edge", "0.6"),
    ("strain", "0.3"),
    ("nload", "6000"),
    ("every", "250"),
    ("unload", "0"),
    ("beta", "3"),
    ("reflect", "1"),
];

fn args(cmd: &mut Command, volume: &str, pressure: &str, out: &Path) {
    cmd.arg("-var").arg("root").arg(repo());
    for (k, v) in VARS {
        cmd.args(["-var", k, v]);
    }
    cmd.args(["-var", "mc_volume", volume, "-var", "pressure", pressure]);
    cmd.arg("-var").arg("out").arg(out);
}

fn check(out: std::process::Output, what: &str) -> String {
    common::assert_ran_clean(&out, what)
}

fn mcdem(dir: &Path, volume: &str, pressure: &str) -> Table {
    let name = format!("mcdem-{volume}-{pressure}");
    let mut cmd = Command::new(env!("CARGO_BIN_EXE_mcdem"));
    cmd.current_dir(dir)
        .arg("run")
        .arg(repo().join("inputs/decks/compaction.in"))
        .args(["--progress", "off", "--threads", "1"]);
    args(&mut cmd, volume, pressure, &dir.join(&name));
    let stdout = check(cmd.output().expect("run mcdem"), &name);
    let line = format!("pressure={pressure} ");
    assert!(
        stdout.contains(&line) && stdout.contains(&format!("mc_volume={volume}")),
        "the law line names the variant:\n{stdout}"
    );
    Table::load(&dir.join(format!("{name}.print.txt"))).unwrap()
}

fn liggghts(dir: &Path, launcher: &Path, ranks: usize, volume: &str, pressure: &str) -> Table {
    let name = format!("liggghts-{volume}-{pressure}");
    let mut cmd = if ranks > 1 {
        let mut c = Command::new("mpirun");
        c.args([
            "--allow-run-as-root",
            "--mca",
            "mpi_yield_when_idle",
            "1",
            "-np",
            &ranks.to_string(),
        ])
        .arg(launcher);
        c
    } else {
        Command::new(launcher)
    };
    cmd.current_dir(dir)
        .arg("-in")
        .arg(repo().join("inputs/decks/compaction.in"))
        .args(["-log", &format!("{name}.log")]);
    args(&mut cmd, volume, pressure, &dir.join(&name));
    let stdout = check(cmd.output().expect("run liggghts-mcdem"), &name);
    assert!(
        stdout.contains(&format!("pressure={pressure} "))
            && stdout.contains(&format!("mc_volume={volume} ")),
        "the plugin's law line names the variant:\n{stdout}"
    );
    Table::load(&dir.join(format!("{name}.print.txt"))).unwrap()
}

fn last_sigma(t: &Table) -> f64 {
    let k = t.column("sigma_top_Pa", "print").unwrap();
    t.rows.last().unwrap()[k]
}

#[test]
fn stress_variants_agree_across_engines() {
    let Some(launcher) = launcher("skipped the LIGGGHTS part") else {
        return;
    };
    let dir = std::env::temp_dir().join(format!("mcdem-variants-{}", std::process::id()));
    let _ = std::fs::remove_dir_all(&dir);
    std::fs::create_dir_all(&dir).unwrap();
    let base = last_sigma(&mcdem(&dir, "sphere", "trace"));
    for (volume, pressure, ranks) in [
        ("lens", "trace", 1),
        ("local", "trace", 1),
        ("sphere", "lateral", 1),
        ("lens", "lateral", 2),
    ] {
        let ours = mcdem(&dir, volume, pressure);
        let theirs = liggghts(&dir, &launcher, ranks, volume, pressure);
        let (loading, _) = compare_curves(
            &ours.curve("strain", "sigma_top_Pa", "mcdem").unwrap(),
            &theirs.curve("strain", "sigma_top_Pa", "liggghts").unwrap(),
            100,
        )
        .unwrap();
        let (a, b) = (last_sigma(&ours), last_sigma(&theirs));
        let effect = (a - base).abs() / base;
        let engines = (a - b).abs() / a;
        println!(
            "{volume} {pressure} ({ranks} rank(s)): R² {:.7}, sigma_top at 30 %: mcdem {a:.6e} Pa, \
             LIGGGHTS {b:.6e} Pa (engines {engines:.2e}, variant vs sphere/trace {effect:.2e})",
            loading.r_squared
        );
        assert!(
            loading.r_squared >= 0.9999,
            "{volume} {pressure}: {loading:?}"
        );
        assert!(
            engines < effect / 3.0,
            "{volume} {pressure}: the engines differ by {engines:e}, the variant changes sigma by {effect:e}"
        );
    }
    let _ = std::fs::remove_dir_all(&dir);
}
