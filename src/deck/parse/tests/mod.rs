//! Tests of the command parser: one or more per command, the accepted forms and the errors.

use super::*;

/// Parse one line, panicking with the parser's message on an error.
pub(super) fn p(line: &str) -> Command {
    let w = crate::deck::script::split_words(line).unwrap();
    parse_command(&w).unwrap_or_else(|e| panic!("{line}: {}: {}", e.command, e.message))
}
/// The parser's error for one line, panicking if it parses.
pub(super) fn e(line: &str) -> String {
    let w = crate::deck::script::split_words(line).unwrap();
    match parse_command(&w) {
        Ok(c) => panic!("{line}: parsed as {c:?}"),
        Err(e) => format!("{}: {}", e.command, e.message),
    }
}
/// Each line is refused with an error that contains its words.
pub(super) fn refused(cases: &[(&str, &str)]) {
    for (line, words) in cases {
        let m = e(line);
        assert!(m.contains(words), "{line}: {m}");
    }
}
/// The style of one `fix` line.
pub(super) fn fix(line: &str) -> FixStyle {
    match p(line) {
        Command::Fix(f) => f.style,
        c => panic!("{c:?}"),
    }
}

mod control;
mod fixes;
mod output;
mod setup;
