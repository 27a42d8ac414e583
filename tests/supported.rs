//! docs/supported.md is the table `supported_markdown()` generates from the parser's lists, and
//! the parser takes every command and style the table names (and refuses unknown ones).
//! Regenerate the file with `MCDEM_WRITE_SUPPORTED=1 cargo test --release --test supported`.

mod common;

use mcdem::deck::parse::*;

fn parse(line: &str) -> Result<(), String> {
    let words: Vec<String> = line.split_whitespace().map(String::from).collect();
    parse_command(&words).map(|_| ()).map_err(|e| e.message)
}

#[test]
fn the_table_is_up_to_date() {
    let path = common::repo().join("docs/supported.md");
    let table = supported_markdown();
    if std::env::var_os("MCDEM_WRITE_SUPPORTED").is_some() {
        std::fs::write(&path, &table).unwrap();
    }
    let file = std::fs::read_to_string(&path).unwrap_or_default();
    assert!(
        file == table,
        "docs/supported.md is not the generated table: MCDEM_WRITE_SUPPORTED=1 cargo test --release --test supported"
    );
}

#[test]
fn the_parser_takes_every_listed_name_and_refuses_others() {
    let not_unknown = |line: &str, what: &str| {
        if let Err(m) = parse(line) {
            assert!(!m.contains(&format!("unknown {what}")), "{line}: {m}");
        }
    };
    // (the names, a line that takes one in place of `{}`, a line with an unknown one, the kind)
    let lists: [(&[&str], &str, &str, &str); 6] = [
        (COMMANDS, "{}", "minimize 1 1 1 1", "command"),
        (FIX_STYLES, "fix f all {}", "fix f all nvt", "fix style"),
        (
            COMPUTE_STYLES,
            "compute c all {}",
            "compute c all pe/atom",
            "compute style",
        ),
        (
            REGION_STYLES,
            "region r {}",
            "region r sphere 0 0 0 1",
            "region style",
        ),
        (
            DUMP_STYLES,
            "dump d all {} 1 d*.vtk",
            "dump d all xyz 1 d.xyz",
            "dump style",
        ),
        (
            VARIABLE_STYLES,
            "variable v {} 1",
            "variable v universe 1",
            "variable style",
        ),
    ];
    for (names, line, unknown, what) in lists {
        for n in names {
            not_unknown(&line.replace("{}", n), what);
        }
        let m = parse(unknown).unwrap_err();
        assert!(m.contains(&format!("unknown {what}")), "{unknown}: {m}");
    }
    let models: [(&[&str], &str); 4] = [
        (NORMAL_MODELS, "pair_style gran model {}"),
        (
            TANGENTIAL_MODELS,
            "pair_style gran model hertz tangential {}",
        ),
        (COHESION_MODELS, "pair_style gran model hertz cohesion {}"),
        (
            ROLLING_MODELS,
            "pair_style gran model hertz tangential history rolling_friction {}",
        ),
    ];
    for (names, line) in models {
        for n in names {
            let line = line.replace("{}", n);
            parse(&line).unwrap_or_else(|m| panic!("{line}: {m}"));
        }
    }
    assert!(parse("pair_style gran model luding")
        .unwrap_err()
        .contains("unknown normal model"));
}
