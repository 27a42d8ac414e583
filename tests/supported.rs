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
    for c in COMMANDS {
        not_unknown(c, "command");
    }
    assert!(parse("minimize 1 1 1 1")
        .unwrap_err()
        .contains("unknown command"));
    for s in FIX_STYLES {
        not_unknown(&format!("fix f all {s}"), "fix style");
    }
    assert!(parse("fix f all nvt")
        .unwrap_err()
        .contains("unknown fix style"));
    for s in COMPUTE_STYLES {
        not_unknown(&format!("compute c all {s}"), "compute style");
    }
    assert!(parse("compute c all pe/atom")
        .unwrap_err()
        .contains("unknown compute style"));
    for s in REGION_STYLES {
        not_unknown(&format!("region r {s}"), "region style");
    }
    assert!(parse("region r sphere 0 0 0 1")
        .unwrap_err()
        .contains("unknown region style"));
    for s in DUMP_STYLES {
        not_unknown(&format!("dump d all {s} 1 d*.vtk"), "dump style");
    }
    assert!(parse("dump d all xyz 1 d.xyz")
        .unwrap_err()
        .contains("unknown dump style"));
    for s in VARIABLE_STYLES {
        not_unknown(&format!("variable v {s} 1"), "variable style");
    }
    assert!(parse("variable v universe 1")
        .unwrap_err()
        .contains("unknown variable style"));
    for m in NORMAL_MODELS {
        parse(&format!("pair_style gran model {m}")).unwrap();
    }
    for t in TANGENTIAL_MODELS {
        parse(&format!("pair_style gran model hertz tangential {t}")).unwrap();
    }
    for c in COHESION_MODELS {
        parse(&format!("pair_style gran model hertz cohesion {c}")).unwrap();
    }
    for r in ROLLING_MODELS {
        parse(&format!("pair_style gran model hertz rolling_friction {r}")).unwrap();
    }
    assert!(parse("pair_style gran model luding")
        .unwrap_err()
        .contains("unknown normal model"));
}
