//! `mcdem run DECK [-var NAME VALUE ...]` (or `mcdem run -in DECK ...`, switches in any order, as
//! LIGGGHTS takes them): run a LIGGGHTS input deck in mcdem's own engine.

use std::ffi::OsString;
use std::path::PathBuf;

use clap::Args;

use crate::deck::Echo;
use crate::engine::{LaneChoice, SeamRule};
use crate::run::{run_deck, Progress, RunOptions};

/// Arguments of `mcdem run`.
#[derive(Args, Debug)]
pub struct RunArgs {
    /// LIGGGHTS input deck
    pub deck: PathBuf,
    /// Threads for the contact loop and the integration (results agree with 1 thread to
    /// round-off), or auto: two (at most the cores) from 1000 particles at the first run, one
    /// below (where a second thread does not pay)
    #[arg(long, default_value = "1", value_parser = parse_threads)]
    pub threads: usize,
    /// Evaluate particle contacts eight at a time (vector instructions; the results are the
    /// same bit for bit): auto (AVX2 when the processor has it), avx2, portable, or off
    #[arg(long, default_value = "auto", value_parser = ["auto", "avx2", "portable", "off"])]
    pub lanes: String,
    /// Where flat regions of a mesh meet at an edge or vertex, which of a sphere's contacts
    /// count: once (a seam touched counts once; a contact in a concave crease counts too) or
    /// liggghts (LIGGGHTS' active edges and corners: each seam belongs to one of its
    /// triangles, the highest-numbered, whose contact there counts even next to a face contact
    /// of its neighbour; docs/meshes.md)
    #[arg(long, default_value = "once", value_parser = ["once", "liggghts"])]
    pub mesh_seams: String,
    /// No screen output (thermo, print, summary)
    #[arg(long)]
    pub quiet: bool,
    /// Also write the compaction table (plate distance, strains, plate and box stresses,
    /// densities, coordination, overlaps, gains, energies, inertial number, time-step margin)
    /// to this CSV file at every thermo output; the deck's fix wall/gran must hold the two
    /// plates (mcdem::run::compaction)
    #[arg(long, value_name = "FILE")]
    pub compaction_csv: Option<PathBuf>,
    /// Progress display: a bar on a terminal, plain lines otherwise (auto), or as chosen
    #[arg(long, default_value = "auto", value_parser = ["auto", "bar", "plain", "off"])]
    pub progress: String,
    /// LIGGGHTS' switches, anywhere on the line: -in FILE (instead of DECK), -var NAME VALUE
    /// (repeatable; also --var), -log FILE|none (a copy of the screen; none by default),
    /// -screen none, -echo none|screen|log|both
    #[arg(
        trailing_var_arg = true,
        allow_hyphen_values = true,
        value_name = "-var NAME VALUE"
    )]
    pub rest: Vec<String>,
}

/// Most threads `--threads` accepts (each is an operating-system thread and a force buffer).
pub const MAX_THREADS: usize = 256;

/// `--threads`: a count from 1 to [`MAX_THREADS`], or `auto` (0: [`RunOptions::threads`]).
fn parse_threads(text: &str) -> Result<usize, String> {
    if text == "auto" {
        return Ok(0);
    }
    match text.parse::<usize>() {
        Ok(n) if (1..=MAX_THREADS).contains(&n) => Ok(n),
        _ => Err(format!(
            "'{text}': a number of threads from 1 to {MAX_THREADS}, or auto"
        )),
    }
}

/// LIGGGHTS' command-line switches, as `mcdem run` reads them after the deck.
#[derive(Debug, Default, PartialEq)]
pub struct Switches {
    /// `-var NAME VALUE` pairs, in order.
    pub vars: Vec<(String, String)>,
    /// `-log FILE` (`Some(None)` for `-log none`).
    pub log: Option<Option<PathBuf>>,
    /// `-screen none`.
    pub screen_none: bool,
    /// `-echo none|screen|log|both`.
    pub echo: Option<Echo>,
}

/// The switches LIGGGHTS takes with one value (long and short forms, as `liggghts -h` lists).
const ONE_VALUE: &[&str] = &["-log", "-l", "-screen", "-sc", "-echo", "-e"];

/// Put LIGGGHTS' switches where clap expects them: `-in FILE` (`-i`) becomes the deck
/// argument and `-var`, `-log`, `-screen`, `-echo` move after every `mcdem run` option, so that
/// `mcdem run -in deck.in -var beta 1.3 --threads 2` reads as LIGGGHTS users type it. `args` are
/// the arguments after `run`.
pub fn liggghts_order(args: &[OsString]) -> Result<Vec<OsString>, String> {
    let mut options = Vec::new();
    let mut tail = Vec::new();
    let mut deck = None;
    let mut k = 0;
    while k < args.len() {
        let a = args[k].to_str().unwrap_or("");
        let take = match a {
            "-in" | "-i" => {
                let file = args
                    .get(k + 1)
                    .ok_or_else(|| format!("{a} needs the input file name"))?;
                if deck.replace(file.clone()).is_some() {
                    return Err(format!("{a}: the input deck is given twice"));
                }
                k += 2;
                continue;
            }
            "-var" | "--var" | "-v" => 3,
            _ if ONE_VALUE.contains(&a) => 2,
            _ => {
                options.push(args[k].clone());
                k += 1;
                continue;
            }
        };
        if k + take > args.len() {
            return Err(match take {
                3 => format!("{a} needs a NAME and a VALUE"),
                _ => format!("{a} needs a value"),
            });
        }
        tail.extend_from_slice(&args[k..k + take]);
        k += take;
    }
    options.extend(deck);
    options.extend(tail);
    Ok(options)
}

/// Parse the switches after the deck (`-var NAME VALUE` triples, `-log`, `-screen`, `-echo`).
pub fn parse_switches(rest: &[String]) -> Result<Switches, String> {
    let mut sw = Switches::default();
    let mut k = 0;
    while k < rest.len() {
        let a = rest[k].as_str();
        match a {
            "-var" | "--var" | "-v" => {
                if k + 2 >= rest.len() {
                    return Err(format!("{a} needs a NAME and a VALUE"));
                }
                sw.vars.push((rest[k + 1].clone(), rest[k + 2].clone()));
                k += 3;
                continue;
            }
            _ if ONE_VALUE.contains(&a) => {}
            other => {
                return Err(format!(
                    "unexpected argument '{other}' (after the deck mcdem run takes LIGGGHTS' switches: -var NAME VALUE, -log FILE|none, -screen none, -echo none|screen|log|both)"
                ))
            }
        }
        let value = rest
            .get(k + 1)
            .ok_or_else(|| format!("{a} needs a value"))?;
        match a {
            "-log" | "-l" => {
                sw.log = Some((value != "none").then(|| PathBuf::from(value)));
            }
            "-screen" | "-sc" => {
                if value != "none" {
                    return Err(format!(
                        "{a} {value}: only '-screen none' is supported (redirect the standard output to keep the screen in a file)"
                    ));
                }
                sw.screen_none = true;
            }
            _ => {
                sw.echo = Some(Echo::from_word(value).ok_or_else(|| {
                    format!("{a} {value}: the echo style is none, screen, log or both")
                })?);
            }
        }
        k += 2;
    }
    Ok(sw)
}

/// Run `mcdem run`.
pub fn run(args: &RunArgs) -> Result<(), String> {
    let sw = parse_switches(&args.rest)?;
    if args.threads > MAX_THREADS {
        return Err(format!(
            "--threads {}: at most {MAX_THREADS} threads",
            args.threads
        ));
    }
    let opts = RunOptions {
        progress: match args.progress.as_str() {
            "bar" => Progress::Bar,
            "plain" => Progress::Plain,
            "off" => Progress::Off,
            _ => Progress::Auto,
        },
        threads: args.threads,
        lanes: match args.lanes.as_str() {
            "avx2" => LaneChoice::Avx2,
            "portable" => LaneChoice::Portable,
            "off" => LaneChoice::Off,
            _ => LaneChoice::Auto,
        },
        mesh_seams: match args.mesh_seams.as_str() {
            "liggghts" => SeamRule::Liggghts,
            _ => SeamRule::Once,
        },
        quiet: args.quiet || sw.screen_none,
        compaction_csv: args.compaction_csv.clone(),
        log: sw.log.clone().flatten(),
        echo: sw.echo.unwrap_or_default(),
        budget: None,
    };
    crate::run::signal::install()?;
    if let Err(e) = run_deck(&args.deck, &sw.vars, &opts) {
        if let Some(signal) = crate::run::signal::pending() {
            // Interrupted: the conventional status of a process ended by that signal.
            eprintln!("mcdem: error: {e}");
            std::process::exit(128 + signal);
        }
        return Err(e.to_string());
    }
    Ok(())
}

#[cfg(test)]
mod tests {
    #[test]
    fn threads_take_a_count_or_auto() {
        assert_eq!(super::parse_threads("auto"), Ok(0));
        assert_eq!(super::parse_threads("2"), Ok(2));
        for bad in ["0", "x", "257", "-1"] {
            let e = super::parse_threads(bad).unwrap_err();
            assert!(e.contains("or auto"), "{e}");
        }
    }

    use super::*;

    fn strings(s: &[&str]) -> Vec<String> {
        s.iter().map(|x| x.to_string()).collect()
    }

    #[test]
    fn variables_from_the_command_line() {
        let v = |s: &[&str]| parse_switches(&strings(s)).map(|sw| sw.vars);
        assert_eq!(
            v(&["-var", "beta", "1.3", "--var", "n", "2"]).unwrap(),
            [("beta".into(), "1.3".into()), ("n".into(), "2".into())]
        );
        assert!(v(&["-var", "beta"]).is_err());
        assert!(v(&["beta"])
            .unwrap_err()
            .contains("unexpected argument 'beta'"));
    }

    #[test]
    fn log_screen_and_echo_switches() {
        let sw = parse_switches(&strings(&[
            "-log", "run.log", "-v", "a", "1", "-screen", "none", "-echo", "both",
        ]))
        .unwrap();
        assert_eq!(sw.log, Some(Some(PathBuf::from("run.log"))));
        assert!(sw.screen_none);
        assert_eq!(sw.echo, Some(Echo::Both));
        assert_eq!(sw.vars, [("a".into(), "1".into())]);
        assert_eq!(
            parse_switches(&strings(&["-log", "none"])).unwrap().log,
            Some(None)
        );
        assert!(parse_switches(&strings(&["-screen", "out.txt"]))
            .unwrap_err()
            .contains("only '-screen none'"));
        assert!(parse_switches(&strings(&["-echo", "loud"]))
            .unwrap_err()
            .contains("none, screen, log or both"));
        assert!(parse_switches(&strings(&["-log"]))
            .unwrap_err()
            .contains("needs a value"));
    }

    #[test]
    fn switches_anywhere_as_liggghts_takes_them() {
        let o = |s: &[&str]| {
            let args: Vec<OsString> = s.iter().map(OsString::from).collect();
            liggghts_order(&args).map(|v| {
                v.iter()
                    .map(|x| x.to_string_lossy().into_owned())
                    .collect::<Vec<_>>()
            })
        };
        assert_eq!(
            o(&[
                "-in",
                "d.in",
                "-var",
                "b",
                "1",
                "--threads",
                "2",
                "-log",
                "none"
            ])
            .unwrap(),
            ["--threads", "2", "d.in", "-var", "b", "1", "-log", "none"]
        );
        assert_eq!(
            o(&["d.in", "-v", "b", "1", "--quiet"]).unwrap(),
            ["d.in", "--quiet", "-v", "b", "1"]
        );
        assert!(o(&["-in", "a.in", "-i", "b.in"])
            .unwrap_err()
            .contains("given twice"));
        assert!(o(&["-in"])
            .unwrap_err()
            .contains("needs the input file name"));
        assert!(o(&["d.in", "-var", "b"])
            .unwrap_err()
            .contains("a NAME and a VALUE"));
    }
}
