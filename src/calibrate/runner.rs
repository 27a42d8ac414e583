//! Evaluations: each point is one `mcdem run DECK --compaction-csv EVALDIR/NNN.csv -var …`
//! subprocess, up to `jobs` at a time, scored against the targets. A point is never run twice:
//! within a session by its parameter values, across sessions with the same output folder by its
//! command line (`NNN.cmd`), reusing a run that finished (`NNN.done`).
//!
//! Files per evaluation in `DIR/evaluations/`: `NNN.cmd` (line 1 the cache key: the command
//! without its output paths; line 2 the full command), `NNN.csv` (the compaction table),
//! `NNN.log` (the run's screen output), `NNN.done` (`exit CODE wall_s SECONDS`, written when the
//! run ended), plus whatever the deck writes under its output prefix `NNN`.

use std::collections::HashMap;
use std::io::Write as _;
use std::path::{Path, PathBuf};
use std::process::{Command, Stdio};
use std::sync::mpsc;
use std::sync::Mutex;
use std::time::Instant;

use crate::analysis::curve::Table;
use crate::run::output::num;

use super::case::Case;
use super::objective::{score_members, Score};

/// One run of an evaluated point (the only one, or one member of its `[ensemble]`).
#[derive(Clone, Debug)]
pub struct Member {
    /// NNN of its files.
    pub index: usize,
    /// The cache key (command without output paths).
    pub key: String,
    /// The full command line.
    pub command: String,
    /// The compaction table.
    pub csv: PathBuf,
    /// Wall-clock time of the run, s (of the original run when cached).
    pub wall_s: f64,
    /// Reused from an earlier session.
    pub cached: bool,
    /// Exit status (0: finished) and the reason of a failure.
    pub exit: i32,
    /// Why the run failed (empty when it did not).
    pub message: String,
}

/// One evaluated point.
#[derive(Clone, Debug)]
pub struct Record {
    /// NNN of its (first member's) files.
    pub index: usize,
    /// Parameter values, in case order.
    pub values: Vec<f64>,
    /// The cache key (command without output paths; an ensemble's: its members' keys).
    pub key: String,
    /// The (first member's) full command line.
    pub command: String,
    /// The (first member's) compaction table.
    pub csv: PathBuf,
    /// The point's runs: one, or the members of the `[ensemble]` in its order.
    pub members: Vec<Member>,
    /// The run (the members' mean curve) scored against the case's targets.
    pub score: Score,
    /// Wall-clock time of the run, s (of the original run when cached; an ensemble's: the sum
    /// over its members).
    pub wall_s: f64,
    /// Reused from an earlier session (every member).
    pub cached: bool,
}

/// Round to 7 significant digits (readable deck lines; far below any search tolerance).
pub fn round7(x: f64) -> f64 {
    if x == 0.0 || !x.is_finite() {
        return x;
    }
    format!("{x:.6e}").parse().unwrap_or(x)
}

/// Quote one word for a shell command line (for reading and copying only).
pub fn shell_word(s: &str) -> String {
    if !s.is_empty()
        && s.chars()
            .all(|c| c.is_ascii_alphanumeric() || "-_./=:+,@".contains(c))
    {
        s.to_string()
    } else {
        format!("'{}'", s.replace('\'', "'\\''"))
    }
}

/// A path as shown in recorded commands: relative to the current directory when inside it
/// (so that outputs name no machine's folders), else as it is.
pub fn shown_path(path: &Path) -> String {
    std::env::current_dir()
        .ok()
        .and_then(|cwd| path.strip_prefix(cwd).ok().map(|p| p.display().to_string()))
        .unwrap_or_else(|| path.display().to_string())
}

fn line_of(words: &[String]) -> String {
    words
        .iter()
        .map(|w| shell_word(w))
        .collect::<Vec<_>>()
        .join(" ")
}

/// A run that an earlier session finished.
struct Previous {
    index: usize,
    exit: i32,
    wall_s: f64,
}

/// The evaluator: runs points, keeps the records, writes `evaluations.csv` as they finish.
pub struct Runner<'a> {
    case: &'a Case,
    exe: PathBuf,
    eval_dir: PathBuf,
    jobs: usize,
    /// This session's evaluations, in the order they were first asked for.
    pub records: Vec<Record>,
    by_key: HashMap<String, usize>,
    previous: HashMap<String, Previous>,
    next_index: usize,
    table: csv::Writer<std::fs::File>,
    /// Runs started in this session (not cached).
    pub runs: usize,
    /// When the session began (for the search's wall-clock time).
    pub started: Instant,
}

impl<'a> Runner<'a> {
    /// Open `dir` (created if needed), read the finished runs of earlier sessions, start
    /// `dir/evaluations.csv`.
    pub fn new(case: &'a Case, exe: PathBuf, dir: &Path, jobs: usize) -> Result<Self, String> {
        let eval_dir = dir.join("evaluations");
        std::fs::create_dir_all(&eval_dir)
            .map_err(|e| format!("cannot create {}: {e}", eval_dir.display()))?;
        let mut previous = HashMap::new();
        let mut next_index = 1;
        let entries = std::fs::read_dir(&eval_dir)
            .map_err(|e| format!("cannot read {}: {e}", eval_dir.display()))?;
        for entry in entries.flatten() {
            let path = entry.path();
            let Some(stem) = path
                .file_name()
                .and_then(|n| n.to_str())
                .and_then(|n| n.strip_suffix(".cmd"))
            else {
                continue;
            };
            let Ok(index) = stem.parse::<usize>() else {
                continue;
            };
            next_index = next_index.max(index + 1);
            let (Ok(cmd), Ok(done)) = (
                std::fs::read_to_string(&path),
                std::fs::read_to_string(path.with_extension("done")),
            ) else {
                continue;
            };
            let words: Vec<&str> = done.split_whitespace().collect();
            let (Some(exit), Some(wall_s)) = (
                words.get(1).and_then(|w| w.parse::<i32>().ok()),
                words.get(3).and_then(|w| w.parse::<f64>().ok()),
            ) else {
                continue;
            };
            if exit == 0 && !path.with_extension("csv").exists() {
                continue;
            }
            let key = cmd.lines().next().unwrap_or("").to_string();
            previous.insert(
                key,
                Previous {
                    index,
                    exit,
                    wall_s,
                },
            );
        }
        let path = dir.join("evaluations.csv");
        let mut table = csv::Writer::from_path(&path)
            .map_err(|e| format!("cannot create {}: {e}", path.display()))?;
        let mut header: Vec<String> = vec!["index".into()];
        header.extend(case.parameters.iter().map(|p| p.name.clone()));
        header.push("objective".into());
        for t in &case.targets {
            match t.kind {
                super::case::TargetKind::Curve { .. } => header.push(format!("r2_{}", t.name)),
                super::case::TargetKind::Point { .. } => {
                    header.push(format!("sim_{}", t.name));
                    header.push(format!("rel_{}", t.name));
                }
            }
        }
        for h in [
            "behind_plates_max",
            "gain_max",
            "wall_s",
            "cached",
            "error",
            "command",
        ] {
            header.push(h.into());
        }
        if let Some(e) = &case.ensemble {
            header.push(format!("members_{}", e.var));
        }
        table
            .write_record(&header)
            .and_then(|_| table.flush().map_err(csv::Error::from))
            .map_err(|e| format!("cannot write {}: {e}", path.display()))?;
        Ok(Runner {
            case,
            exe,
            eval_dir,
            jobs: jobs.max(1),
            records: Vec::new(),
            by_key: HashMap::new(),
            previous,
            next_index,
            table,
            runs: 0,
            started: Instant::now(),
        })
    }

    /// The command words of evaluation `index` at `values`, ensemble member `member` (without
    /// the executable), and the cache key.
    fn command(&self, index: usize, values: &[f64], member: usize) -> (Vec<String>, String) {
        let case = self.case;
        let base = self.eval_dir.join(format!("{index:03}"));
        let mut vars: Vec<(String, String)> = case.vars.clone();
        for (p, v) in case.parameters.iter().zip(values) {
            vars.push((p.name.clone(), num(*v)));
        }
        if let Some(e) = &case.ensemble {
            vars.push((e.var.clone(), e.values[member].clone()));
        }
        let head: Vec<String> = vec![
            "run".into(),
            case.deck.display().to_string(),
            "--progress".into(),
            "off".into(),
            "--quiet".into(),
            "--threads".into(),
            case.threads.to_string(),
        ];
        let mut var_words: Vec<String> = Vec::new();
        for (n, v) in &vars {
            var_words.extend(["-var".into(), n.clone(), v.clone()]);
        }
        let key = line_of(&[head.clone(), var_words.clone()].concat());
        let mut words = head;
        words.extend([
            "--compaction-csv".into(),
            base.with_extension("csv").display().to_string(),
        ]);
        words.extend(var_words);
        if !case.out_var.is_empty() {
            words.extend([
                "-var".into(),
                case.out_var.clone(),
                base.display().to_string(),
            ]);
        }
        (words, key)
    }

    /// Evaluations run at the same time.
    pub fn jobs(&self) -> usize {
        self.jobs
    }

    /// The full command line of a record, as a user would type it.
    fn command_line(&self, words: &[String]) -> String {
        format!("{} {}", shell_word(&shown_path(&self.exe)), line_of(words))
    }

    /// Score a point whose runs have all ended: the members' mean curve (one member: its run).
    fn score_members(&self, members: &[Member]) -> Score {
        let n = self.case.targets.len();
        if let Some(m) = members.iter().find(|m| m.exit != 0) {
            return Score::failed(n, m.message.clone());
        }
        let mut tables = Vec::with_capacity(members.len());
        for m in members {
            match Table::load(&m.csv) {
                Ok(t) => tables.push((t, m.csv.display().to_string())),
                Err(e) => return Score::failed(n, e),
            }
        }
        let refs: Vec<(&Table, &str)> = tables.iter().map(|(t, o)| (t, o.as_str())).collect();
        score_members(&self.case.targets, &refs)
    }

    /// Evaluate the points (parameter values, in case order): cached ones at once, the others
    /// `jobs` runs at a time (an ensemble's members are runs of their own). Returns the indices
    /// into [`Runner::records`].
    pub fn evaluate(&mut self, points: &[Vec<f64>]) -> Vec<usize> {
        let k = self.case.ensemble.as_ref().map_or(1, |e| e.values.len());
        let mut slots = Vec::with_capacity(points.len());
        let mut to_run: Vec<(usize, usize, Vec<String>)> = Vec::new();
        for values in points {
            let values: Vec<f64> = values.iter().map(|&v| round7(v)).collect();
            let keys: Vec<String> = (0..k).map(|m| self.command(0, &values, m).1).collect();
            let key = keys.join("\n");
            if let Some(&r) = self.by_key.get(&key) {
                slots.push(r);
                continue;
            }
            let r = self.records.len();
            let mut members = Vec::with_capacity(k);
            for (m, mkey) in keys.into_iter().enumerate() {
                let (index, prev) = match self.previous.get(&mkey) {
                    Some(prev) => (prev.index, Some((prev.exit, prev.wall_s))),
                    None => {
                        self.next_index += 1;
                        (self.next_index - 1, None)
                    }
                };
                let (words, _) = self.command(index, &values, m);
                let (exit, wall_s, message) = match prev {
                    Some((exit, wall)) => (
                        exit,
                        wall,
                        if exit == 0 {
                            String::new()
                        } else {
                            format!("the run exited with status {exit}")
                        },
                    ),
                    None => {
                        to_run.push((r, m, words.clone()));
                        (-1, f64::NAN, "not run".to_string())
                    }
                };
                members.push(Member {
                    index,
                    key: mkey,
                    command: self.command_line(&words),
                    csv: self.eval_dir.join(format!("{index:03}.csv")),
                    wall_s,
                    cached: prev.is_some(),
                    exit,
                    message,
                });
            }
            let cached = members.iter().all(|m| m.cached);
            let score = if cached {
                self.score_members(&members)
            } else {
                Score::failed(self.case.targets.len(), "not run".into())
            };
            self.records.push(Record {
                index: members[0].index,
                values,
                key: key.clone(),
                command: members[0].command.clone(),
                csv: members[0].csv.clone(),
                wall_s: members.iter().map(|m| m.wall_s).sum(),
                members,
                score,
                cached,
            });
            self.by_key.insert(key, r);
            slots.push(r);
            if cached {
                self.report(r);
            }
        }
        self.run_all(to_run);
        slots
    }

    /// Run the subprocesses (record, member, words), `jobs` at a time; report each point as its
    /// last run ends.
    fn run_all(&mut self, to_run: Vec<(usize, usize, Vec<String>)>) {
        if to_run.is_empty() {
            return;
        }
        let mut pending: HashMap<usize, usize> = HashMap::new();
        for (r, _, _) in &to_run {
            *pending.entry(*r).or_default() += 1;
        }
        let queue = Mutex::new(to_run.into_iter());
        let (tx, rx) = mpsc::channel::<(usize, usize, i32, f64, String)>();
        let workers = self.jobs.min(queue.lock().map(|q| q.len()).unwrap_or(1));
        let exe = self.exe.clone();
        let eval_dir = self.eval_dir.clone();
        let members: Vec<Vec<(String, usize)>> = self
            .records
            .iter()
            .map(|rec| {
                rec.members
                    .iter()
                    .map(|m| (m.key.clone(), m.index))
                    .collect()
            })
            .collect();
        std::thread::scope(|scope| {
            for _ in 0..workers {
                let tx = tx.clone();
                let (queue, exe, eval_dir, members) = (&queue, &exe, &eval_dir, &members);
                scope.spawn(move || loop {
                    let next = queue.lock().ok().and_then(|mut q| q.next());
                    let Some((r, m, words)) = next else { break };
                    let (key, index) = &members[r][m];
                    let (exit, wall, message) = run_one(exe, eval_dir, *index, key, &words);
                    if tx.send((r, m, exit, wall, message)).is_err() {
                        break;
                    }
                });
            }
            drop(tx);
            for (r, m, exit, wall, message) in rx {
                self.runs += 1;
                let member = &mut self.records[r].members[m];
                member.exit = exit;
                member.wall_s = wall;
                member.message = message;
                let left = pending.get_mut(&r).map(|n| {
                    *n -= 1;
                    *n
                });
                if left == Some(0) {
                    let score = self.score_members(&self.records[r].members);
                    let rec = &mut self.records[r];
                    rec.score = score;
                    rec.wall_s = rec.members.iter().map(|m| m.wall_s).sum();
                    self.report(r);
                }
            }
        });
    }

    /// One console line and one `evaluations.csv` row for record `r`.
    fn report(&mut self, r: usize) {
        let rec = &self.records[r];
        let case = self.case;
        let mut line = format!("eval {:03}", rec.index);
        for (p, v) in case.parameters.iter().zip(&rec.values) {
            line.push_str(&format!("  {}={}", p.name, num(*v)));
        }
        line.push_str(&format!("  J={:.4e}", rec.score.objective));
        for (t, res) in case.targets.iter().zip(&rec.score.targets) {
            if let Some(res) = res {
                if let Some(r2) = res.r_squared {
                    line.push_str(&format!("  R²({})={r2:.6}", t.name));
                }
                if let Some(e) = res.relative_error {
                    line.push_str(&format!("  err({})={e:+.3e}", t.name));
                }
            }
        }
        if rec.cached {
            line.push_str(&format!("  {:.1} s (cached)", rec.wall_s));
        } else {
            line.push_str(&format!("  {:.1} s", rec.wall_s));
        }
        if let Some(e) = &rec.score.error {
            line.push_str(&format!("  [{e}]"));
        }
        println!("{line}");
        let _ = std::io::stdout().flush();

        let mut row: Vec<String> = vec![rec.index.to_string()];
        row.extend(rec.values.iter().map(|v| num(*v)));
        row.push(num(rec.score.objective));
        for (t, res) in case.targets.iter().zip(&rec.score.targets) {
            let point = matches!(t.kind, super::case::TargetKind::Point { .. });
            match (res, point) {
                (Some(res), false) => row.push(num(res.r_squared.unwrap_or(f64::NAN))),
                (Some(res), true) => {
                    row.push(num(res.simulated[0]));
                    row.push(num(res.relative_error.unwrap_or(f64::NAN)));
                }
                (None, false) => row.push("nan".into()),
                (None, true) => row.extend(["nan".into(), "nan".into()]),
            }
        }
        row.push(num(rec.score.behind_plates_max));
        row.push(num(rec.score.gain_max));
        row.push(format!("{:.3}", rec.wall_s));
        row.push(if rec.cached { "yes" } else { "no" }.into());
        row.push(rec.score.error.clone().unwrap_or_default());
        row.push(rec.command.clone());
        if case.ensemble.is_some() {
            // The members' files NNN, in the ensemble's order.
            row.push(
                rec.members
                    .iter()
                    .map(|m| format!("{:03}", m.index))
                    .collect::<Vec<_>>()
                    .join(" "),
            );
        }
        let _ = self
            .table
            .write_record(&row)
            .and_then(|_| self.table.flush().map_err(csv::Error::from));
    }
}

/// `exe words` with no input and its screen (stdout and stderr) into a new file `log`, ready
/// to run. Err: the log could not be created.
pub(crate) fn logged_command(exe: &Path, words: &[String], log: &Path) -> Result<Command, String> {
    let out =
        std::fs::File::create(log).map_err(|e| format!("cannot create {}: {e}", log.display()))?;
    let err = out
        .try_clone()
        .map_err(|e| format!("cannot open the log: {e}"))?;
    let mut c = Command::new(exe);
    c.args(words).stdin(Stdio::null()).stdout(out).stderr(err);
    Ok(c)
}

/// The last line of the file at `path` that is not blank ("" if none or unreadable).
pub(crate) fn last_line(path: &Path) -> String {
    let text = std::fs::read_to_string(path).unwrap_or_default();
    text.lines()
        .rev()
        .find(|l| !l.trim().is_empty())
        .unwrap_or("")
        .to_string()
}

/// Run one evaluation's subprocess; returns (exit status, wall seconds, message on failure).
fn run_one(
    exe: &Path,
    eval_dir: &Path,
    index: usize,
    key: &str,
    words: &[String],
) -> (i32, f64, String) {
    let base = eval_dir.join(format!("{index:03}"));
    let full = format!("{} {}", shell_word(&shown_path(exe)), line_of(words));
    let _ = std::fs::remove_file(base.with_extension("done"));
    if let Err(e) = std::fs::write(base.with_extension("cmd"), format!("{key}\n{full}\n")) {
        return (-1, 0.0, format!("cannot write {}.cmd: {e}", base.display()));
    }
    let mut child = match logged_command(exe, words, &base.with_extension("log")) {
        Ok(c) => c,
        Err(e) => return (-1, 0.0, e),
    };
    let start = Instant::now();
    let status = child.status();
    let wall = start.elapsed().as_secs_f64();
    match status {
        Ok(s) => match s.code() {
            Some(code) => {
                let _ = std::fs::write(
                    base.with_extension("done"),
                    format!("exit {code} wall_s {wall:.3}\n"),
                );
                let message = if code == 0 {
                    String::new()
                } else {
                    let last = last_line(&base.with_extension("log"));
                    format!("the run failed (exit {code}): {last}")
                };
                (code, wall, message)
            }
            None => (-1, wall, "the run was killed by a signal".into()),
        },
        Err(e) => (-1, wall, format!("cannot start {}: {e}", exe.display())),
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn rounding_and_quoting() {
        assert_eq!(round7(1.0000000001), 1.0);
        assert_eq!(round7(0.123456789), 0.1234568);
        assert_eq!(round7(2.58e8 * 1.23456789), 3.185185e8);
        assert_eq!(shell_word("beta"), "beta");
        assert_eq!(shell_word("a b"), "'a b'");
        assert_eq!(shell_word("it's"), "'it'\\''s'");
    }
}
