//! The physics lives in the law (src/law/) once: the engine (src/engine/), the deck runner
//! (src/run/) and the LIGGGHTS plugin (liggghts-plugin/src/) call it and write no formula of
//! their own (issue 17). This test greps their code (comments and `#[cfg(test)]` modules left
//! out) for the law's internals and for the figures of its formulas:
//!
//! * Rust: the law's folded constants (`multicontact_gain_prefactor`, `poisson_eq`, …), the
//!   fields of a contact's constants (`.plastic`, `.unloading_slope`, …), the law's own
//!   functions of the branches (`unloading_coefficient(`, `timestep_stiffness(`, …), the gain
//!   limit `0.95` and the gain's and stiffness's arithmetic (`2.0 * gain`, `1.0 - gain`, …);
//! * C++: `M_PI`, `sqrt(`, `pow(`, `cbrt(`, `0.95`, `4.0 / 3.0`, `/ 3.0`, `3.0 *` and the
//!   particle stress T = S/V (`/ volume`, `/ mcdem_particle_volume(`).
//!
//! The last test checks that the scanner finds these patterns where they belong (src/law/), so
//! that a pattern that stopped matching anything fails here instead of passing silently.

mod common;

use std::path::{Path, PathBuf};

/// What the engine and the runner must not contain.
const RUST_PATTERNS: &[&str] = &[
    // the law's folded constants
    "multicontact_gain_prefactor",
    "multicontact_trace_prefactor",
    "effective_youngs_modulus",
    "effective_shear_modulus",
    "poisson_eq",
    "damping_normal_prefactor",
    "damping_tangential_prefactor",
    "damping_factor",
    // a contact's constants, read by the law only
    ".plastic ",
    ".unloading_stiffness_max",
    ".unloading_slope",
    ".saturation_overlap",
    // the law's branch functions
    "unloading_coefficient(",
    "plastic_overlap(",
    "hysteretic_force",
    "timestep_stiffness(",
    "coefficients.unloading_stiffness",
    // the gain and the stiffness of a particle
    "0.95",
    "2.0 * gain",
    "1.0 - gain",
    "/ (3.0 *",
    "(1.0 - g",
];

/// What the plugin must not contain.
const CPP_PATTERNS: &[&str] = &[
    "M_PI",
    "sqrt(",
    "pow(",
    "cbrt(",
    "0.95",
    "4.0 / 3.0",
    "/ 3.0",
    "3.0 *",
    // T = S/V (mcdem_particle_stress)
    "/ volume",
    "/ mcdem_particle_volume(",
];

fn root() -> &'static Path {
    Path::new(env!("CARGO_MANIFEST_DIR"))
}

fn files(dir: &Path, ext: &[&str], out: &mut Vec<PathBuf>) {
    for e in std::fs::read_dir(dir).unwrap() {
        let p = e.unwrap().path();
        if p.is_dir() {
            files(&p, ext, out);
        } else if p
            .extension()
            .and_then(|e| e.to_str())
            .is_some_and(|e| ext.contains(&e))
        {
            out.push(p);
        }
    }
}

/// The code lines of a file: without comments (`//` to the end of the line, `/* … */` and
/// `*`-continued comment lines) and, in Rust, without the `#[cfg(test)]` module at its end.
fn code_lines(path: &Path) -> Vec<(usize, String)> {
    code_lines_keeping(path, false)
}

/// [`code_lines`], the string literals kept when `strings`.
fn code_lines_keeping(path: &Path, strings: bool) -> Vec<(usize, String)> {
    let text = std::fs::read_to_string(path).unwrap();
    let rust = path.extension().is_some_and(|e| e == "rs");
    let mut out = Vec::new();
    let mut in_block = false;
    for (k, line) in text.lines().enumerate() {
        if rust && line.trim_start().starts_with("#[cfg(test)]") {
            break;
        }
        let mut l = line.to_string();
        if in_block {
            match l.find("*/") {
                Some(e) => {
                    l = l[e + 2..].to_string();
                    in_block = false;
                }
                None => continue,
            }
        }
        while let Some(b) = l.find("/*") {
            match l[b..].find("*/") {
                Some(e) => l = format!("{}{}", &l[..b], &l[b + e + 2..]),
                None => {
                    l.truncate(b);
                    in_block = true;
                }
            }
        }
        if let Some(c) = l.find("//") {
            l.truncate(c);
        }
        // string literals are messages, not formulas
        let code: String = if strings {
            l
        } else {
            l.split('"').step_by(2).collect::<Vec<_>>().join("\"\"")
        };
        if !code.trim().is_empty() {
            out.push((k + 1, code));
        }
    }
    out
}

/// The files under `dirs` whose names end in one of `ext`, sorted.
fn sorted_files(dirs: &[&str], ext: &[&str]) -> Vec<PathBuf> {
    let mut paths = Vec::new();
    for d in dirs {
        files(&root().join(d), ext, &mut paths);
    }
    paths.sort();
    paths
}

/// `file:line: pattern` for every pattern found in the files under `dirs`.
fn findings(dirs: &[&str], ext: &[&str], patterns: &[&str]) -> Vec<String> {
    let paths = sorted_files(dirs, ext);
    let mut found = Vec::new();
    for p in &paths {
        for (n, line) in code_lines(p) {
            for pat in patterns {
                if line.contains(pat) {
                    let name = p.strip_prefix(root()).unwrap().display();
                    found.push(format!("{name}:{n}: `{pat}` in {}", line.trim()));
                }
            }
        }
    }
    found
}

#[test]
fn engine_and_runner_call_the_law_and_write_none_of_its_formulas() {
    let found = findings(&["src/engine", "src/run"], &["rs"], RUST_PATTERNS);
    assert!(
        found.is_empty(),
        "formulas of the law outside src/law/ (move them into the law and call it):\n{}",
        found.join("\n")
    );
}

#[test]
fn the_plugin_calls_the_law_and_writes_none_of_its_formulas() {
    let found = findings(&["liggghts-plugin/src"], &["h", "cpp"], CPP_PATTERNS);
    assert!(
        found.is_empty(),
        "formulas in the LIGGGHTS plugin (call the law through cpp/mcdem.h):\n{}",
        found.join("\n")
    );
}

/// The names of the law's table that only the table may spell: the settings' keywords and
/// their distinctive values (those with an underscore: `self_consistent`, …), the parameters'
/// names, and any two values of one setting side by side (a table of choices). Left out: the
/// model chain's own keywords (`tangential history`, `rolling_friction cdt`: LIGGGHTS' words,
/// parsed by src/deck and by LIGGGHTS) and the wall-geometry setting `one_sided`, which the
/// deck runner and the plugin implement themselves; in the plugin also youngsModulus and
/// poissonsRatio, which LIGGGHTS' property registry takes with its own creator functions.
fn table_names(plugin: bool) -> (Vec<String>, Vec<Vec<String>>) {
    use mcdem::law::table::{Given, Target, MATERIAL_PARAMS, PAIR_PARAMS, SETTINGS};
    let mut names = Vec::new();
    let mut groups = Vec::new();
    for s in SETTINGS.iter() {
        if s.given == Given::Model || matches!(s.target, Target::Geometry) {
            continue;
        }
        names.push(s.name.to_string());
        let values: Vec<String> = s
            .choices()
            .unwrap_or_default()
            .iter()
            .map(|c| c.name.to_string())
            .collect();
        names.extend(values.iter().filter(|v| v.contains('_')).cloned());
        if !matches!(s.values, mcdem::law::table::Values::OnOff) {
            groups.push(values);
        }
    }
    names.extend(PAIR_PARAMS.iter().map(|p| p.name.to_string()));
    if !plugin {
        names.extend(MATERIAL_PARAMS.iter().map(|p| p.name.to_string()));
    }
    (names, groups)
}

/// `file:line: name` for every name of the table spelt as a string literal under `dirs`.
fn name_findings(dirs: &[&str], ext: &[&str], plugin: bool) -> Vec<String> {
    let (names, groups) = table_names(plugin);
    let paths = sorted_files(dirs, ext);
    let mut found = Vec::new();
    for p in &paths {
        let name = p.strip_prefix(root()).unwrap().display().to_string();
        for (n, line) in code_lines_keeping(p, true) {
            let quoted = |w: &String| line.contains(&format!("\"{w}\""));
            for w in names.iter().filter(|w| quoted(w)) {
                found.push(format!("{name}:{n}: \"{w}\" in {}", line.trim()));
            }
            for g in &groups {
                if g.iter().filter(|w| quoted(w)).count() >= 2 {
                    found.push(format!(
                        "{name}:{n}: values of one setting in {}",
                        line.trim()
                    ));
                }
            }
        }
    }
    found
}

#[test]
fn the_parameter_and_option_names_live_in_the_law_s_table_only() {
    let mut found = name_findings(&["src/run", "src/cli"], &["rs"], false);
    found.extend(name_findings(&["liggghts-plugin/src"], &["h", "cpp"], true));
    assert!(
        found.is_empty(),
        "names of the law's table outside src/law/table.rs (look them up in the table, or in \
         the plugin through mcdem_setting_describe / mcdem_parameter_describe):\n{}",
        found.join("\n")
    );
    // the scanner finds them where they are
    let law = name_findings(&["src/law"], &["rs"], false);
    assert!(
        law.iter().any(|f| f.contains("\"self_consistent\"")),
        "{law:?}"
    );
    assert!(
        law.iter().any(|f| f.contains("\"UnloadingStiffness\"")),
        "{law:?}"
    );
}

/// docs/parameters.md is what the table writes.
#[test]
fn the_parameter_reference_is_the_table_s() {
    let path = root().join("docs/parameters.md");
    let fresh = mcdem::law::table::reference();
    if std::env::var_os("MCDEM_BLESS").is_some() {
        std::fs::write(&path, &fresh).unwrap();
        return;
    }
    let committed = std::fs::read_to_string(&path).unwrap_or_default();
    assert!(
        committed == fresh,
        "docs/parameters.md is out of date with src/law/table.rs; regenerate with \
         `MCDEM_BLESS=1 cargo test --test house`"
    );
}

#[test]
fn the_patterns_find_the_formulas_where_they_are() {
    // Every Rust pattern but the last two (arithmetic of other spellings) matches the law's
    // code: the scanner sees what it is meant to forbid elsewhere.
    let law = findings(&["src/law"], &["rs"], RUST_PATTERNS);
    for pat in &RUST_PATTERNS[..RUST_PATTERNS.len() - 2] {
        let needle = format!("`{pat}`");
        assert!(
            law.iter().any(|f| f.contains(&needle)),
            "pattern {pat} matches nothing in src/law/: the scanner or the pattern is wrong"
        );
    }
    // and a C++ pattern in C++ code, comments and strings ignored
    let dir = common::scratch("house", "cpp");
    let file = dir.join("x.h");
    std::fs::write(
        &file,
        "/* sqrt( in a comment */\nconst char *s = \"pow(\";\ndouble v = 4.0 / 3.0 * M_PI; // x\n",
    )
    .unwrap();
    let lines = code_lines(&file);
    assert_eq!(lines.len(), 2, "{lines:?}");
    assert!(lines[1].1.contains("4.0 / 3.0 * M_PI") && !lines[0].1.contains("pow("));
    let _ = std::fs::remove_dir_all(&dir);
}
