//! The material includes of the compaction decks (inputs/decks/<material>-material.in) are the
//! output of `mcdem deck-include`, so that the material file is the single source of the
//! properties: this test runs the command and compares its output with the committed file,
//! byte for byte, and checks that each material's deck includes it.
//!
//! Regenerate after changing a material file (or the generator) with
//!
//!     MCDEM_BLESS=1 cargo test --release --test deck_include
//!
//! (or run the command named in each file's header from the repository root).

#[macro_use]
mod common;

use std::process::Command;

use common::repo;

const MATERIALS: [&str; 2] = ["mcc-a", "mcc-p"];

#[test]
fn committed_material_includes_are_generated_from_the_material_files() {
    let bless = std::env::var("MCDEM_BLESS").as_deref() == Ok("1");
    let mut stale = Vec::new();
    for m in MATERIALS {
        let toml = format!("inputs/materials/{m}.toml");
        let out = Command::new(env!("CARGO_BIN_EXE_mcdem"))
            .current_dir(repo())
            .args(["deck-include", &toml, "--wall"])
            .args(["--beta-variable", "beta", "--density-variable", "density"])
            .args(["--scale-variable", "escale"])
            .output()
            .expect("run mcdem deck-include");
        common::assert_ran(&out, &format!("mcdem deck-include {toml}"));
        let generated = String::from_utf8(out.stdout).unwrap();
        assert!(generated.contains(&format!("#   mcdem deck-include {toml} --wall")));
        let path = repo().join(format!("inputs/decks/{m}-material.in"));
        if bless {
            std::fs::write(&path, &generated).unwrap();
            continue;
        }
        let committed = std::fs::read_to_string(&path).unwrap_or_default();
        if committed != generated {
            stale.push(format!(
                "{} differs from `mcdem deck-include {toml} ...`:\n--- committed\n{committed}--- generated\n{generated}",
                path.display()
            ));
        }
        // The material's deck takes its properties from the include, and only from it.
        let deck = std::fs::read_to_string(repo().join(format!("inputs/decks/{m}.in"))).unwrap();
        assert!(
            deck.contains(&format!("include ${{root}}/inputs/decks/{m}-material.in")),
            "inputs/decks/{m}.in does not include {m}-material.in"
        );
        assert!(
            !deck.lines().any(|l| l.contains("property/global")),
            "inputs/decks/{m}.in sets properties itself"
        );
    }
    assert!(
        stale.is_empty(),
        "{}\nregenerate: MCDEM_BLESS=1 cargo test --release --test deck_include",
        stale.join("\n")
    );
}

#[test]
fn deck_include_reports_a_bad_material_file() {
    let (dir, bad) = common::scratch_file(
        "deck-include",
        "bad",
        "bad.toml",
        "youngsModulus = -1\npoissonsRatio = 0.3\ndensity = 1500\ncoefficientRestitution = 0.5\ncoefficientFriction = 0.4\n[wall]\nyoungsModulus = 2e11\npoissonsRatio = 0.3\n",
    );
    let out = mcdem_output!("deck-include", &bad);
    common::assert_one_line_failure(&out, &["bad.toml", "youngsModulus"]);
    let _ = std::fs::remove_dir_all(&dir);
}

#[test]
fn deck_include_refuses_one_name_for_two_variables() {
    let material = common::repo().join("inputs/materials/mcc-a.toml");
    // A second `variable a index` is ignored by LIGGGHTS: β would scale the modulus.
    let out = mcdem_output!(
        "deck-include",
        &material,
        "--beta-variable",
        "a",
        "--scale-variable",
        "a"
    );
    common::assert_one_line_failure(&out, &["--beta-variable", "--scale-variable", "'a'"]);
    let out = mcdem_output!(
        "deck-include",
        &material,
        "--density-variable",
        "rho",
        "--beta-variable",
        "rho"
    );
    common::assert_one_line_failure(&out, &["--density-variable", "--beta-variable", "'rho'"]);
    // `variable youngs equal E*${youngs}` would refer to itself.
    let out = mcdem_output!("deck-include", &material, "--scale-variable", "youngs");
    common::assert_one_line_failure(&out, &["--scale-variable", "youngs"]);
    // Without --scale-variable no `youngs` is written: the name is free.
    let out = mcdem_output!("deck-include", &material, "--beta-variable", "youngs");
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
}
