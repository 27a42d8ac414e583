//! The supported LIGGGHTS subset as a Markdown table, generated from the lists the parser
//! itself matches against (docs/supported.md is this text; `tests/supported.rs` checks the file
//! and that the parser accepts every name in it and refuses others).

use super::setup::SET_KEYWORDS;
use super::*;

/// The table: one row per command, with its styles or keywords where it has them.
pub fn supported_markdown() -> String {
    let list = |v: &[&str]| {
        v.iter()
            .map(|w| format!("`{w}`"))
            .collect::<Vec<_>>()
            .join(" ")
    };
    let mut rows: Vec<(String, String)> = Vec::new();
    for &c in COMMANDS {
        let detail = match c {
            "fix" => format!("styles: {}", list(FIX_STYLES)),
            "compute" => format!("styles: {}", list(COMPUTE_STYLES)),
            "region" => format!("styles: {}", list(REGION_STYLES)),
            "dump" => format!(
                "styles: {}; `custom` and `custom/vtk` columns: {}",
                list(DUMP_STYLES),
                list(DumpColumn::NAMES)
            ),
            "variable" => format!("styles: {}", list(VARIABLE_STYLES)),
            "pair_style" => format!(
                "`gran` (and `mcdem`, the launcher's short form): `model` {}; `tangential` {}; `cohesion` {}; `rolling_friction` {}",
                list(NORMAL_MODELS),
                list(TANGENTIAL_MODELS),
                list(COHESION_MODELS),
                list(ROLLING_MODELS)
            ),
            "set" => format!("keywords: {}", list(SET_KEYWORDS)),
            "thermo_style" => format!("`custom` (and `one`); keywords: {}", list(THERMO_KEYWORDS)),
            _ => String::new(),
        };
        rows.push((c.to_string(), detail));
    }
    let mut s = String::from(
        "# The LIGGGHTS subset `mcdem run` supports\n\n\
         Generated from the parser's lists (`src/deck/parse/supported.rs`; `tests/supported.rs`\n\
         checks this file and that the parser takes every name here and refuses others). What\n\
         each command does in mcdem: README.md, docs/deck-insert.md, docs/deck-examples.md.\n\
         A command, style or keyword not listed stops the run with the deck's file and line.\n\n\
         | command | styles, keywords |\n|---|---|\n",
    );
    for (c, d) in rows {
        s += &format!("| `{c}` | {d} |\n");
    }
    s
}
