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
