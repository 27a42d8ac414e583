//! The interpreter: walks a script line by line, substitutes variables at execution time,
//! executes the control commands (`variable`, `label`, `jump`, `next`, `include`, `if`) itself
//! and hands every other command to its caller as a [`Statement`].

use std::collections::VecDeque;
use std::path::Path;
use std::sync::Arc;

use super::command::{Command, If, Statement};
use super::expr::EvalContext;
use super::format::format_g;
use super::parse::parse_command;
use super::script::{split_words, substitute, Script, Substitution};
use super::vars::Variables;
use super::DeckError;

/// Deepest `include` nesting (guards against a file including itself).
const MAX_INCLUDE_DEPTH: usize = 32;

struct Frame {
    script: Arc<Script>,
    pos: usize,
}

/// A command line queued by `if` or `run every`, executed before the script continues.
struct Pending {
    file: Arc<str>,
    line: usize,
    text: String,
}

/// Executes a script's control flow; see the module docs.
pub struct Interpreter {
    vars: Variables,
    frames: Vec<Frame>,
    pending: VecDeque<Pending>,
    /// Set by a `next` that exhausted a variable: the following `jump` is skipped.
    skip_jump: bool,
    /// No line is read after this instant (the run's wall-time budget), if set.
    deadline: Option<std::time::Instant>,
    /// The last `label` passed or jumped to (the stage the run summary files runs under).
    last_label: Option<String>,
}

impl Interpreter {
    /// Open a script file; `vars` are `-var NAME VALUE` pairs from the command line.
    pub fn from_file(path: &Path, vars: &[(String, String)]) -> Result<Self, DeckError> {
        let script = Script::from_file(path)?;
        Self::new(script, vars)
    }

    /// The names of the script files being read: the deck and the includes open now.
    pub fn scripts(&self) -> impl Iterator<Item = &str> {
        self.frames.iter().map(|f| &*f.script.name)
    }

    /// Interpret script text (`name` is used in messages).
    pub fn from_text(name: &str, text: &str, vars: &[(String, String)]) -> Result<Self, DeckError> {
        Self::new(Script::from_text(name, text), vars)
    }

    fn new(script: Script, vars: &[(String, String)]) -> Result<Self, DeckError> {
        let mut v = Variables::new();
        for (name, value) in vars {
            v.set_command_line(name, vec![value.clone()])
                .map_err(|m| DeckError {
                    file: "command line".into(),
                    line: 0,
                    command: "-var".into(),
                    message: m,
                })?;
        }
        Ok(Interpreter {
            vars: v,
            frames: vec![Frame {
                script: Arc::new(script),
                pos: 0,
            }],
            pending: VecDeque::new(),
            skip_jump: false,
            deadline: None,
            last_label: None,
        })
    }

    /// The last `label` the script passed or jumped to, if any.
    pub fn last_label(&self) -> Option<&str> {
        self.last_label.as_deref()
    }

    /// The variables (for evaluating `v_name` outputs during a run).
    pub fn variables(&self) -> &Variables {
        &self.vars
    }

    /// Substitute `$` references in `text` now (used by `fix print` at each print).
    pub fn substitute(&self, text: &str, ctx: &dyn EvalContext) -> Result<String, String> {
        substitute_with(&self.vars, text, ctx)
    }

    /// Queue command lines to run before the script continues (`run every`), attributed to
    /// `file:line`.
    pub fn queue(&mut self, file: &Arc<str>, line: usize, commands: &[String]) {
        for text in commands.iter().rev() {
            self.pending.push_front(Pending {
                file: file.clone(),
                line,
                text: text.clone(),
            });
        }
    }

    /// Stop reading lines after `deadline` (a wall-time budget: `jump` loops of control
    /// commands never reach the executor).
    pub fn set_deadline(&mut self, deadline: Option<std::time::Instant>) {
        self.deadline = deadline;
    }

    /// The next command for the executor, or None at the end of the script.
    pub fn next_statement(
        &mut self,
        ctx: &dyn EvalContext,
    ) -> Result<Option<Statement>, DeckError> {
        loop {
            let (file, line, text) = if let Some(p) = self.pending.pop_front() {
                (p.file, p.line, p.text)
            } else {
                let Some(frame) = self.frames.last_mut() else {
                    return Ok(None);
                };
                let Some(l) = frame.script.lines.get(frame.pos) else {
                    self.frames.pop();
                    continue;
                };
                frame.pos += 1;
                (frame.script.name.clone(), l.line, l.text.clone())
            };
            if self.deadline.is_some_and(|d| std::time::Instant::now() > d) {
                return Err(DeckError {
                    file: file.to_string(),
                    line,
                    command: text.split_whitespace().next().unwrap_or("").to_string(),
                    message: "the deck's wall-time budget is spent".into(),
                });
            }
            if let Some(st) = self.execute_line(file, line, &text, ctx)? {
                return Ok(Some(st));
            }
        }
    }

    /// Only the queued commands (those of `run every`); None once the queue is empty.
    pub fn next_pending(&mut self, ctx: &dyn EvalContext) -> Result<Option<Statement>, DeckError> {
        while let Some(p) = self.pending.pop_front() {
            if let Some(st) = self.execute_line(p.file, p.line, &p.text, ctx)? {
                return Ok(Some(st));
            }
        }
        Ok(None)
    }

    /// Substitute, split, parse one line; execute it if it is a control command.
    fn execute_line(
        &mut self,
        file: Arc<str>,
        line: usize,
        text: &str,
        ctx: &dyn EvalContext,
    ) -> Result<Option<Statement>, DeckError> {
        let first = text.split_whitespace().next().unwrap_or("").to_string();
        let err = |command: &str, message: String| DeckError {
            file: file.to_string(),
            line,
            command: command.to_string(),
            message,
        };
        let substituted = substitute_with(&self.vars, text, ctx).map_err(|m| err(&first, m))?;
        let words = split_words(&substituted).map_err(|m| err(&first, m))?;
        if words.is_empty() {
            return Ok(None);
        }
        let command = parse_command(&words).map_err(|e| err(&e.command, e.message))?;
        let command = match command {
            Command::Variable { name, def } => {
                self.vars
                    .define(&name, def)
                    .map_err(|m| err("variable", m))?;
                return Ok(None);
            }
            Command::Label(name) => {
                self.last_label = Some(name);
                return Ok(None);
            }
            Command::Next(names) => {
                if self.vars.next(&names).map_err(|m| err("next", m))? {
                    self.skip_jump = true;
                }
                return Ok(None);
            }
            Command::Jump {
                file: target,
                label,
            } => {
                if self.skip_jump {
                    self.skip_jump = false;
                    return Ok(None);
                }
                self.jump(&file, &target, label.as_deref())
                    .map_err(|m| err("jump", m))?;
                return Ok(None);
            }
            Command::Include(path) => {
                if self.frames.len() >= MAX_INCLUDE_DEPTH {
                    return Err(err(
                        "include",
                        format!("more than {MAX_INCLUDE_DEPTH} nested includes (does a file include itself?)"),
                    ));
                }
                let script = Script::from_file(&path).map_err(|e| err("include", e.message))?;
                self.frames.push(Frame {
                    script: Arc::new(script),
                    pos: 0,
                });
                return Ok(None);
            }
            Command::If(branches) => {
                let cmds = self.choose(&branches, ctx).map_err(|m| err("if", m))?;
                self.queue(&file, line, &cmds);
                return Ok(None);
            }
            Command::Print(mut p) => {
                p.text = substitute_with(&self.vars, &p.text, ctx).map_err(|m| err("print", m))?;
                Command::Print(p)
            }
            c => c,
        };
        Ok(Some(Statement {
            file,
            line,
            text: substituted,
            command,
        }))
    }

    fn jump(
        &mut self,
        current: &Arc<str>,
        target: &str,
        label: Option<&str>,
    ) -> Result<(), String> {
        let same = target == "SELF" || target == &**current;
        if !same {
            let script = Script::from_file(Path::new(target)).map_err(|e| e.message)?;
            let frame = self.frames.last_mut().ok_or("no script is being read")?;
            *frame = Frame {
                script: Arc::new(script),
                pos: 0,
            };
        }
        let frame = self.frames.last_mut().ok_or("no script is being read")?;
        frame.pos = 0;
        if let Some(label) = label {
            let found = frame.script.lines.iter().position(|l| {
                let mut w = l.text.split_whitespace();
                w.next() == Some("label") && w.next() == Some(label)
            });
            match found {
                Some(k) => {
                    frame.pos = k + 1;
                    self.last_label = Some(label.to_string());
                }
                None => {
                    return Err(format!(
                        "label '{label}' not found in {}",
                        frame.script.name
                    ))
                }
            }
        }
        // Commands queued by the `if` that jumped are abandoned, as LIGGGHTS does.
        self.pending.clear();
        Ok(())
    }

    fn choose(&self, branches: &If, ctx: &dyn EvalContext) -> Result<Vec<String>, String> {
        for (cond, cmds) in &branches.branches {
            let c = substitute_with(&self.vars, cond, ctx)?;
            if evaluate_condition(&self.vars, &c, ctx)? {
                return Ok(cmds.clone());
            }
        }
        Ok(branches.otherwise.clone())
    }
}

/// A condition is a formula (non-zero = true), or `a == b` / `a != b` between words.
fn evaluate_condition(vars: &Variables, cond: &str, ctx: &dyn EvalContext) -> Result<bool, String> {
    match vars.evaluate_formula(cond, ctx) {
        Ok(v) => Ok(v != 0.0),
        Err(e) => {
            let w: Vec<&str> = cond.split_whitespace().collect();
            match w.as_slice() {
                [x, "==", y] => Ok(x == y),
                [x, "!=", y] => Ok(x != y),
                _ => Err(format!("condition '{cond}': {e}")),
            }
        }
    }
}

fn substitute_with(vars: &Variables, text: &str, ctx: &dyn EvalContext) -> Result<String, String> {
    substitute(text, &mut |s| match s {
        Substitution::Variable(name) => {
            if !vars.contains(name) {
                return Err(format!(
                    "unknown variable '{name}' (define it with 'variable {name} ...' or -var {name} VALUE)"
                ));
            }
            vars.string_value(name, ctx).map_err(|e| e.to_string())
        }
        Substitution::Immediate(formula) => vars
            .evaluate_formula(formula, ctx)
            .map(|v| format_g(v, 20))
            .map_err(|e| format!("$({formula}): {e}")),
    })
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::deck::command::*;
    use crate::deck::expr::NoSimulation;

    fn all(text: &str, vars: &[(&str, &str)]) -> Result<Vec<Statement>, DeckError> {
        let vars: Vec<(String, String)> = vars
            .iter()
            .map(|(a, b)| (a.to_string(), b.to_string()))
            .collect();
        let mut i = Interpreter::from_text("deck.in", text, &vars)?;
        let mut out = Vec::new();
        while let Some(s) = i.next_statement(&NoSimulation)? {
            out.push(s);
        }
        Ok(out)
    }

    fn prints(text: &str, vars: &[(&str, &str)]) -> Vec<String> {
        all(text, vars)
            .unwrap()
            .into_iter()
            .filter_map(|s| match s.command {
                Command::Print(p) => Some(p.text),
                _ => None,
            })
            .collect()
    }

    #[test]
    fn substitution_happens_when_the_line_runs() {
        let t = "variable v index 0.005\nvariable n equal round(5e-6/(2*${v}*1e-8))\nprint \"n=$n v=$v\"\nvariable v delete\nvariable v index 7\nprint \"$v $(v_n*2) $(1/3)\"\n";
        assert_eq!(
            prints(t, &[]),
            ["n=50000 v=0.005", "7 100000 0.33333333333333331483"]
        );
    }

    #[test]
    fn command_line_var_overrides_the_deck() {
        let t = "variable model index mcdem\nvariable settings index \"limitForce off\"\npair_style gran model ${model} tangential history ${settings}\n";
        let s = all(t, &[("model", "hertz")]).unwrap();
        assert_eq!(s.len(), 1);
        assert_eq!(s[0].line, 3);
        assert_eq!(
            s[0].text,
            "pair_style gran model hertz tangential history limitForce off"
        );
        match &s[0].command {
            Command::PairStyle(m) => {
                assert_eq!(m.normal, NormalModel::Hertz);
                assert_eq!(
                    m.settings,
                    vec![("limitForce".to_string(), "off".to_string())]
                );
            }
            c => panic!("{c:?}"),
        }
    }

    #[test]
    fn errors_carry_file_line_and_command() {
        let e = all("units si\n\nfix w all wall/gran model hertz primitive type 1 zplane 0 tangential history\n", &[]).unwrap_err();
        assert_eq!(e.line, 3);
        assert_eq!(e.command, "fix wall/gran");
        assert!(
            e.to_string()
                .starts_with("deck.in:3: fix wall/gran: 'tangential' after primitive"),
            "{e}"
        );
        let e = all("units si\nprint $x\n", &[]).unwrap_err();
        assert_eq!(e.to_string(), "deck.in:2: print: unknown variable 'x' (define it with 'variable x ...' or -var x VALUE)");
        assert_eq!(all("units si\nfoo 1 &\n 2\n", &[]).unwrap_err().line, 2);
        for (deck, start) in [
            ("units si\nfoo 1 &\n 2\n", "deck.in:2: foo: unknown command"),
            (
                "variable a equal 1+\n",
                "deck.in:1: variable: variable a: formula '1+' ends",
            ),
            (
                "variable a string x\nvariable a equal 1\n",
                "deck.in:2: variable: variable a is already defined as string style",
            ),
            (
                "print \"$(step)\"\n",
                "deck.in:1: print: $(step): thermo keyword 'step'",
            ),
        ] {
            let e = all(deck, &[]).unwrap_err().to_string();
            assert!(e.starts_with(start), "{deck}: {e}");
        }
    }

    #[test]
    fn quoted_text_is_substituted_by_print_but_not_by_fix_print() {
        let t = "variable a equal 2\nprint \"a=$a\"\nfix p all print 10 \"${a} $a\" screen no\n";
        let s = all(t, &[]).unwrap();
        match &s[0].command {
            Command::Print(p) => assert_eq!(p.text, "a=2"),
            c => panic!("{c:?}"),
        }
        match &s[1].command {
            Command::Fix(Fix {
                style: FixStyle::Print(p),
                ..
            }) => assert_eq!(p.text, "${a} $a"),
            c => panic!("{c:?}"),
        }
    }

    #[test]
    fn loops_with_label_next_jump() {
        let t = "label top\nvariable a loop 3\nprint \"a=$a\"\nnext a\njump SELF top\nprint done\n";
        assert_eq!(prints(t, &[]), ["a=1", "a=2", "a=3", "done"]);
        let e = all("jump SELF nowhere\n", &[]).unwrap_err();
        assert!(e.to_string().contains("label 'nowhere' not found"), "{e}");
    }

    #[test]
    fn if_elif_else() {
        let t = "variable x equal 3\nif \"$x > 5\" then \"print big\" elif \"$x > 2\" \"print mid\" \"print mid2\" else \"print small\"\nif \"$x < 0\" then \"print neg\"\nif \"${x} == 3\" then 'print \"three $x\"'\nvariable s string abc\nif \"$s == abc\" then \"print str\"\nprint end\n";
        assert_eq!(prints(t, &[]), ["mid", "mid2", "three 3", "str", "end"]);
    }

    #[test]
    fn include_reads_another_file() {
        let (dir, _) = crate::deck::scratch_file(
            "deck-inc",
            "mat.in",
            "variable e index 0.5\nprint \"inc $e\"\n",
        );
        let t = format!(
            "variable d index {}\ninclude ${{d}}/mat.in\nprint \"after $e\"\n",
            dir.display()
        );
        assert_eq!(prints(&t, &[]), ["inc 0.5", "after 0.5"]);
        let e = all("include /nonexistent/x.in\n", &[]).unwrap_err();
        assert!(
            e.to_string()
                .starts_with("deck.in:1: include: cannot read the script"),
            "{e}"
        );
        std::fs::remove_dir_all(&dir).unwrap();
    }

    #[test]
    fn queued_commands_run_first() {
        let mut i = Interpreter::from_text("d.in", "print a\n", &[]).unwrap();
        let f: Arc<str> = "d.in".into();
        i.queue(
            &f,
            9,
            &[
                "print q1".into(),
                "variable z equal 4".into(),
                "print $z".into(),
            ],
        );
        let s = i.next_pending(&NoSimulation).unwrap().unwrap();
        assert_eq!(s.line, 9);
        assert!(matches!(s.command, Command::Print(ref p) if p.text == "q1"));
        let s = i.next_pending(&NoSimulation).unwrap().unwrap();
        assert!(matches!(s.command, Command::Print(ref p) if p.text == "4"));
        assert!(i.next_pending(&NoSimulation).unwrap().is_none());
        let s = i.next_statement(&NoSimulation).unwrap().unwrap();
        assert!(matches!(s.command, Command::Print(ref p) if p.text == "a"));
    }

    #[test]
    fn bad_command_line_var() {
        let e = Interpreter::from_text("d.in", "", &[("a-b".into(), "1".into())])
            .err()
            .unwrap();
        assert!(
            e.to_string()
                .starts_with("command line: -var: variable name 'a-b'"),
            "{e}"
        );
    }
}
