//! Reading LIGGGHTS input decks: script lines, variables and formulas, and one typed
//! [`Command`] per supported command.
//!
//! The flow is [`Script`] (logical lines) → [`Interpreter`] (substitution at execution time,
//! control commands) → [`Statement`]s for the executor. Nothing here knows the engine: run-time
//! values reach formulas through the [`EvalContext`] trait.
//!
//! * [`script`]: continuation, comments, quotes, `$` substitution, words;
//! * [`expr`]: equal-style formulas and [`EvalContext`];
//! * [`vars`]: variables with LIGGGHTS' redefinition rules and `-var`;
//! * [`command`]: the typed commands; [`parse`]: words → [`Command`];
//! * [`data`]: `read_data` files; [`format`](mod@format): C `%g` number formatting;
//! * [`interp`]: the [`Interpreter`].

pub mod command;
pub mod data;
pub mod expr;
pub mod format;
pub mod interp;
pub mod parse;
pub mod restart;
pub mod script;
pub mod tetmesh;
pub mod vars;

use std::fmt;

pub use command::{Command, Echo, Statement};
pub use expr::{EvalContext, EvalError, Expr, NoSimulation};
pub use interp::Interpreter;
pub use script::Script;
pub use vars::Variables;

/// An error in a deck, located at a script line: its Display is one line,
/// `deck.in:12: fix wall/gran: unknown keyword 'foo' (supported: ...)`.
#[derive(Clone, Debug, PartialEq)]
pub struct DeckError {
    /// The script file name as given (or "command line").
    pub file: String,
    /// 1-based line; 0 when the error is about the whole file.
    pub line: usize,
    /// The command as written (`fix wall/gran`, `run`); empty if not known.
    pub command: String,
    /// What is wrong, with the allowed values or range where there is one.
    pub message: String,
}

impl DeckError {
    /// An error at the line of `statement`.
    pub fn at(statement: &Statement, message: impl Into<String>) -> Self {
        let command = statement_label(statement);
        DeckError {
            file: statement.file.to_string(),
            line: statement.line,
            command,
            message: message.into(),
        }
    }
}

/// The command name as written, with the style for fix/compute/dump (`fix wall/gran`).
pub fn statement_label(statement: &Statement) -> String {
    let mut w = statement.text.split_whitespace();
    let name = w.next().unwrap_or("").to_string();
    match name.as_str() {
        "fix" | "compute" | "dump" => match w.nth(2) {
            Some(style) => format!("{name} {style}"),
            None => name,
        },
        _ => name,
    }
}

impl fmt::Display for DeckError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(&self.file)?;
        if self.line > 0 {
            write!(f, ":{}", self.line)?;
        }
        // (a message that already starts with the command, as the variables' and some
        // executors' messages do, is not prefixed twice: `next: next: ...`)
        let named = self
            .message
            .strip_prefix(self.command.as_str())
            .is_some_and(|rest| rest.starts_with(": "));
        if !self.command.is_empty() && !named {
            write!(f, ": {}", self.command)?;
        }
        write!(f, ": {}", self.message)
    }
}

impl std::error::Error for DeckError {}

/// For unit tests: `text` written to the file `name` in the scratch folder `mcdem-TAG-PID` of
/// the system's temporary folder; the folder and the file.
#[cfg(test)]
pub(crate) fn scratch_file(
    tag: &str,
    name: &str,
    text: &str,
) -> (std::path::PathBuf, std::path::PathBuf) {
    let dir = std::env::temp_dir().join(format!("mcdem-{tag}-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let file = dir.join(name);
    std::fs::write(&file, text).unwrap();
    (dir, file)
}
