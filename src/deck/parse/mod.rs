//! From the words of one (substituted) line to a typed [`Command`], one function per command.
//! Errors are sentences naming the bad word and, for keywords, what is supported.
//!
//! This file holds the dispatcher ([`parse_command`]) and the lists of supported commands; one
//! file per command family holds the parsers: `args` (the argument cursor), `setup`, `model`
//! (the granular model chain, `pair_style`), `fixes`, `output` (computes, thermo, dump, run,
//! print) and `control` (variable, jump, next, if). Adding a command: its [`Command`] variant in
//! `deck/command.rs`, its parser in its family's file, its arm in [`parse_command`].

use std::path::PathBuf;

use super::command::*;
use super::data::read_data_file;
use super::expr::{Expr, THERMO_KEYWORDS};
use super::vars::{parse_number, VariableDef};

mod args;
mod control;
mod data_files;
mod fixes;
mod insert;
mod model;
mod output;
mod run_fixes;
mod setup;
mod supported;
#[cfg(test)]
mod tests;

use args::*;
use control::*;
use data_files::*;
use fixes::*;
use insert::*;
use model::*;
use output::*;
use setup::*;

pub use fixes::output_ref;
pub use supported::supported_markdown;

/// A command that could not be parsed: `command` is what the user wrote (`fix wall/gran`).
#[derive(Clone, Debug, PartialEq)]
pub struct CommandError {
    /// The command name, with the style for `fix`, `compute` and `dump` (`fix wall/gran`).
    pub command: String,
    /// What is wrong: the bad word and, for a keyword, the supported ones.
    pub message: String,
}

/// Most atom types a deck or data file may declare. Per-type-pair tables (materials, laws) hold
/// N² entries, so the number sets an allocation; real decks use a handful.
pub const MAX_ATOM_TYPES: usize = 1000;

/// `n` if it is an allowed number of atom types (`what` names it in the error).
pub(crate) fn check_atom_types(n: usize, what: &str) -> Result<usize, String> {
    if n > MAX_ATOM_TYPES {
        return Err(too_many_atom_types(what, n));
    }
    Ok(n)
}

/// The error for `what` = `shown` atom types, more than [`MAX_ATOM_TYPES`].
fn too_many_atom_types(what: &str, shown: impl std::fmt::Display) -> String {
    format!("{what} is {shown}; at most {MAX_ATOM_TYPES} atom types are supported")
}

/// Commands of the supported subset (for "unknown command" messages).
pub const COMMANDS: &[&str] = &[
    "atom_modify",
    "atom_style",
    "boundary",
    "communicate",
    "compute",
    "compute_modify",
    "create_atoms",
    "create_box",
    "dump",
    "echo",
    "fix",
    "group",
    "hard_particles",
    "if",
    "include",
    "jump",
    "label",
    "lattice",
    "log",
    "neigh_modify",
    "neighbor",
    "newton",
    "next",
    "pair_coeff",
    "pair_style",
    "print",
    "processors",
    "read_data",
    "read_restart",
    "region",
    "reset_timestep",
    "run",
    "set",
    "soft_particles",
    "thermo",
    "thermo_modify",
    "thermo_style",
    "timestep",
    "undump",
    "unfix",
    "units",
    "variable",
    "write_data",
    "write_restart",
];

/// Compute styles of the supported subset.
pub const COMPUTE_STYLES: &[&str] = &["erotate/sphere", "property/atom"];
/// Region styles of the supported subset.
pub const REGION_STYLES: &[&str] = &["block", "cylinder", "mesh/tet"];
/// Dump styles of the supported subset.
pub const DUMP_STYLES: &[&str] = &["custom", "custom/vtk", "mesh/vtk", "mesh/stl"];
/// Variable styles of the supported subset.
pub const VARIABLE_STYLES: &[&str] = &["index", "loop", "string", "equal", "atom", "delete"];
/// Normal models of `pair_style gran model ...` and `fix wall/gran model ...`.
pub const NORMAL_MODELS: &[&str] = &["hertz", "hooke", "mcdem"];
/// Tangential models (`tangential ...`).
pub const TANGENTIAL_MODELS: &[&str] = &["history", "no_history", "off"];
/// Cohesion models (`cohesion ...`; `sjkr` for pair styles only).
pub const COHESION_MODELS: &[&str] = &["off", "sjkr"];
/// Rolling-friction models (`rolling_friction ...`).
pub const ROLLING_MODELS: &[&str] = &["cdt", "epsd2", "off"];

/// Fix styles of the supported subset.
pub const FIX_STYLES: &[&str] = &[
    "adapt",
    "ave/time",
    "check/timestep/gran",
    "dt/adapt/mcdem",
    "gravity",
    "halt",
    "heat/gran",
    "insert/pack",
    "insert/stream",
    "mesh/surface",
    "mesh/surface/stress",
    "momentum",
    "move",
    "move/mesh",
    "nve/sphere",
    "particledistribution/discrete",
    "particledistribution/discrete/massbased",
    "particledistribution/discrete/numberbased",
    "particletemplate/sphere",
    "print",
    "property/atom",
    "property/global",
    "wall/gran",
    "wall/reflect",
];

/// Parse one command from its words (`words[0]` is the command name).
pub fn parse_command(words: &[String]) -> Result<Command, CommandError> {
    let name = words.first().map(String::as_str).unwrap_or("");
    // An error names the style too where the command has one (`fix ID group STYLE`).
    let label = match (name, words.get(3)) {
        ("fix" | "compute" | "dump", Some(style)) => format!("{name} {style}"),
        _ => name.to_string(),
    };
    let mut a = Args { w: words, i: 1 };
    let result = match name {
        "units" => units(&mut a),
        "atom_style" => atom_style(&mut a),
        "atom_modify" => atom_modify(&mut a),
        "boundary" => boundary(&mut a),
        "newton" => newton(&mut a),
        "communicate" => communicate(&mut a),
        "processors" => processors(&mut a),
        "soft_particles" => a.yes_no("yes or no").map(Command::SoftParticles),
        "hard_particles" => a.yes_no("yes or no").map(Command::HardParticles),
        "region" => region(&mut a),
        "create_box" => create_box(&mut a),
        "read_data" => read_data(&mut a),
        "write_data" => write_data(&mut a),
        "write_restart" => {
            restart_file(&mut a, "write_restart").map(|file| Command::WriteRestart { file })
        }
        "read_restart" => {
            restart_file(&mut a, "read_restart").map(|file| Command::ReadRestart { file })
        }
        "reset_timestep" => a.u64("the new step N (>= 0)").map(Command::ResetTimestep),
        "create_atoms" => create_atoms(&mut a),
        "lattice" => lattice(&mut a),
        "set" => set(&mut a),
        "group" => group(&mut a),
        "neighbor" => neighbor(&mut a),
        "neigh_modify" => neigh_modify(&mut a),
        "pair_style" => pair_style(&mut a),
        "pair_coeff" => pair_coeff(&mut a),
        "timestep" => a.positive("the time step (s)").map(Command::Timestep),
        "fix" => fix(&mut a),
        "unfix" => a.id("the fix ID").map(Command::Unfix),
        "compute" => compute(&mut a),
        "compute_modify" => compute_modify(&mut a),
        "thermo_style" => thermo_style(&mut a),
        "thermo" => a.u64("the output interval N").map(Command::Thermo),
        "thermo_modify" => thermo_modify(&mut a),
        "dump" => dump(&mut a),
        "undump" => a.id("the dump ID").map(Command::Undump),
        "run" => run(&mut a),
        "print" => print(&mut a),
        "echo" => echo_command(&mut a),
        "log" => log_command(&mut a),
        "variable" => variable(&mut a),
        "label" => a.id("the label").map(Command::Label),
        "jump" => jump(&mut a),
        "next" => next(&mut a),
        "include" => a
            .word("the file name")
            .map(|f| Command::Include(PathBuf::from(f))),
        "if" => if_command(&mut a),
        _ => Err(format!(
            "unknown command (mcdem runs this LIGGGHTS subset: {})",
            COMMANDS.join(" ")
        )),
    };
    let result = result.and_then(|c| {
        a.finish()?;
        Ok(c)
    });
    result.map_err(|message| CommandError {
        command: label,
        message,
    })
}
