//! `mcdem validate` on bad arguments: a launcher that is no file is named, before any run.

#[macro_use]
mod common;

use common::{assert_one_line_failure, scratch};

#[test]
fn a_launcher_that_is_a_folder_is_named() {
    let d = scratch("cli-validate", "launcher");
    let deck = common::repo().join("tests/liggghts/two_particle_normal.in");
    let case = d.join("c.toml");
    std::fs::write(
        &case,
        format!(
            "deck = \"{}\"\noutput = \"normal_force.txt\"\nx = \"step\"\ny = [\"f1x_N\"]\nengines = [\"liggghts\"]\ncompare = \"series\"\ntolerance = 1e-9\n",
            deck.display()
        ),
    )
    .unwrap();
    // Before: "liggghts 1 rank: cannot start: Permission denied (os error 13)".
    let out = mcdem_output!("validate", &case, "--out", d.join("out"), "--liggghts", &d);
    assert_one_line_failure(&out, &["--liggghts names no launcher file"]);
    let _ = std::fs::remove_dir_all(&d);
}

/// A case given by its bare file name (its folder is "") is read; a deck it names that does
/// not exist is named with the case file, before any run.
#[test]
fn a_missing_deck_is_named_with_its_case() {
    let d = scratch("cli-validate", "deck");
    std::fs::write(
        d.join("c.toml"),
        "deck = \"none.in\"\noutput = \"o.txt\"\nx = \"step\"\ny = [\"f\"]\nengines = [\"mcdem\"]\ncompare = \"series\"\ntolerance = 1e-9\n",
    )
    .unwrap();
    // Before: "c.toml: No such file or directory (os error 2)", the case file blamed (its
    // folder "" did not canonicalize).
    let out = std::process::Command::new(env!("CARGO_BIN_EXE_mcdem"))
        .args(["validate", "c.toml", "--out", "out"])
        .current_dir(&d)
        .output()
        .unwrap();
    assert_one_line_failure(&out, &["c.toml: deck = '", "none.in': No such file"]);
    assert!(!d.join("out").exists(), "a run folder was made");
    let _ = std::fs::remove_dir_all(&d);
}
