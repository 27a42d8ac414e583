//! Script variables with LIGGGHTS semantics (`variable` command, `-var` on the command line).
//!
//! * `index` and `loop` variables are never redefined: a second definition is ignored, which is
//!   how `-var NAME VALUE` overrides the deck's default.
//! * `string` and `equal` variables are redefined each time their command is executed; a
//!   definition with a different style than the existing one is an error.
//! * `delete` removes a variable; `next` advances index/loop variables and removes them when
//!   exhausted.
//! * `$x` / `${x}` of an equal-style variable prints its value with `%.15g`; `v_x` of any
//!   variable reads that printed string back (so chains of variables round to 15 digits exactly
//!   as in LIGGGHTS).

use std::collections::HashMap;

use super::expr::{EvalContext, EvalError, Expr};
use super::format::format_g;

/// Deepest chain of `v_` references evaluated (a circular definition reaches it at once).
const MAX_VARIABLE_DEPTH: usize = 64;

/// The variable names a formula reads through `v_NAME`.
fn referenced(e: &Expr, out: &mut Vec<String>) {
    match e {
        Expr::Variable(n) => out.push(n.clone()),
        Expr::Neg(a) | Expr::Not(a) => referenced(a, out),
        Expr::Binary(_, a, b) => {
            referenced(a, out);
            referenced(b, out);
        }
        Expr::Function(_, args) => args.iter().for_each(|a| referenced(a, out)),
        _ => {}
    }
}

/// The style of a variable.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum VariableStyle {
    /// `index`: a list of strings, not redefined (so `-var` overrides the deck).
    Index,
    /// `loop`: the integers N1..N2, not redefined.
    Loop,
    /// `string`: one string, redefined each time its command runs.
    String,
    /// `equal`: a formula, evaluated when read.
    Equal,
    /// `atom`: a formula evaluated for each atom by the command that uses it (`fix adapt`), its
    /// per-atom references (`c_ID` of a `compute property/atom`) taking that atom's value.
    Atom,
}

impl VariableStyle {
    /// The keyword used in scripts.
    pub fn keyword(self) -> &'static str {
        match self {
            VariableStyle::Index => "index",
            VariableStyle::Loop => "loop",
            VariableStyle::String => "string",
            VariableStyle::Equal => "equal",
            VariableStyle::Atom => "atom",
        }
    }
}

/// A `variable NAME ...` command, parsed.
#[derive(Clone, Debug, PartialEq)]
pub enum VariableDef {
    /// `delete`
    Delete,
    /// `index s1 s2 ...`
    Index(Vec<String>),
    /// `loop N`, `loop N1 N2`, optionally `pad` (zero-padded to the width of the last value).
    Loop {
        /// First value N1 (1 when only N is given).
        first: i64,
        /// Last value N2 (or N).
        last: i64,
        /// `pad`: values printed with leading zeros to the width of `last`.
        pad: bool,
    },
    /// `string s`
    String(String),
    /// `equal formula` (parsed when defined so that syntax errors point at the definition).
    Equal {
        /// The formula as written.
        formula: String,
        /// The formula parsed.
        expr: Expr,
    },
    /// `atom formula` (parsed when defined).
    Atom {
        /// The formula as written.
        formula: String,
        /// The formula parsed.
        expr: Expr,
    },
}

#[derive(Clone, Debug)]
struct Variable {
    style: VariableStyle,
    /// Index/loop: the list; string: one value; equal: the formula text.
    values: Vec<String>,
    current: usize,
    expr: Option<Expr>,
}

/// All defined variables.
#[derive(Clone, Debug, Default)]
pub struct Variables {
    map: HashMap<String, Variable>,
}

impl Variables {
    /// No variables.
    pub fn new() -> Self {
        Self::default()
    }

    /// Define an index variable from the command line (`-var NAME VALUE...`); the deck's own
    /// `variable NAME index ...` is then ignored.
    pub fn set_command_line(&mut self, name: &str, values: Vec<String>) -> Result<(), String> {
        check_name(name)?;
        if values.is_empty() {
            return Err(format!("-var {name}: give at least one value"));
        }
        self.map.insert(
            name.to_string(),
            Variable {
                style: VariableStyle::Index,
                values,
                current: 0,
                expr: None,
            },
        );
        Ok(())
    }

    /// Execute a `variable NAME ...` command with LIGGGHTS' redefinition rules.
    pub fn define(&mut self, name: &str, def: VariableDef) -> Result<(), String> {
        check_name(name)?;
        let (style, values, expr) = match def {
            VariableDef::Delete => {
                self.map.remove(name);
                return Ok(());
            }
            VariableDef::Index(values) => (VariableStyle::Index, values, None),
            VariableDef::Loop { first, last, pad } => {
                let width = last.to_string().len();
                let values = (first..=last)
                    .map(|k| {
                        if pad {
                            format!("{k:0width$}")
                        } else {
                            k.to_string()
                        }
                    })
                    .collect();
                (VariableStyle::Loop, values, None)
            }
            VariableDef::String(s) => (VariableStyle::String, vec![s], None),
            VariableDef::Equal { formula, expr } => {
                (VariableStyle::Equal, vec![formula], Some(expr))
            }
            VariableDef::Atom { formula, expr } => (VariableStyle::Atom, vec![formula], Some(expr)),
        };
        if let Some(old) = self.map.get(name) {
            match style {
                VariableStyle::Index | VariableStyle::Loop => return Ok(()),
                _ if old.style != style => {
                    return Err(format!(
                        "variable {name} is already defined as {} style (from the deck or -var); \
                         it cannot be redefined as {}: use another name or 'variable {name} delete' first",
                        old.style.keyword(),
                        style.keyword()
                    ))
                }
                _ => {}
            }
        }
        self.map.insert(
            name.to_string(),
            Variable {
                style,
                values,
                current: 0,
                expr,
            },
        );
        Ok(())
    }

    /// `next NAME...`: advance each index/loop variable. Returns true if any was exhausted (the
    /// exhausted ones are removed, so that the next `jump` is skipped and they can be redefined).
    pub fn next(&mut self, names: &[String]) -> Result<bool, String> {
        for name in names {
            match self.map.get(name) {
                None => return Err(format!("next: no variable named '{name}'")),
                Some(v) if !matches!(v.style, VariableStyle::Index | VariableStyle::Loop) => {
                    return Err(format!(
                        "next: variable {name} is {} style; only index and loop variables can be advanced",
                        v.style.keyword()
                    ))
                }
                _ => {}
            }
        }
        let mut exhausted = false;
        for name in names {
            let v = self.map.get_mut(name).expect("checked above");
            v.current += 1;
            if v.current >= v.values.len() {
                exhausted = true;
            }
        }
        if exhausted {
            for name in names {
                self.map.remove(name);
            }
        }
        Ok(exhausted)
    }

    /// The style of a defined variable.
    pub fn style(&self, name: &str) -> Option<VariableStyle> {
        self.map.get(name).map(|v| v.style)
    }

    /// Whether `name` is defined.
    pub fn contains(&self, name: &str) -> bool {
        self.map.contains_key(name)
    }

    /// The text `$name` / `${name}` is replaced by.
    pub fn string_value(&self, name: &str, ctx: &dyn EvalContext) -> Result<String, EvalError> {
        self.string_value_depth(name, ctx, 0, 0)
    }

    fn string_value_depth(
        &self,
        name: &str,
        ctx: &dyn EvalContext,
        depth: usize,
        levels: usize,
    ) -> Result<String, EvalError> {
        let v = self.map.get(name).ok_or_else(|| EvalError {
            variable: None,
            message: format!("unknown variable '{name}'"),
        })?;
        match &v.expr {
            Some(expr) => {
                if depth > MAX_VARIABLE_DEPTH {
                    let message = if self.reaches_itself(name) {
                        "circular reference: the variable refers to itself through v_ references"
                            .into()
                    } else {
                        format!("v_ references nested deeper than {MAX_VARIABLE_DEPTH} levels (a chain of variables, each reading the next): shorten the chain")
                    };
                    return Err(EvalError {
                        variable: Some(name.to_string()),
                        message,
                    });
                }
                let x = expr
                    .eval_depth(self, ctx, depth, levels)
                    .map_err(|e| e.in_variable(name))?;
                Ok(format_g(x, 15))
            }
            None => Ok(v.values[v.current].clone()),
        }
    }

    /// Whether the formula of `name` leads back to `name` through `v_` references.
    fn reaches_itself(&self, name: &str) -> bool {
        let mut seen = std::collections::HashSet::new();
        let mut stack = vec![name.to_string()];
        while let Some(n) = stack.pop() {
            let Some(expr) = self.map.get(&n).and_then(|v| v.expr.as_ref()) else {
                continue;
            };
            let mut next = Vec::new();
            referenced(expr, &mut next);
            for m in next {
                if m == name {
                    return true;
                }
                if seen.insert(m.clone()) {
                    stack.push(m);
                }
            }
        }
        false
    }

    /// The number `v_name` stands for in a formula.
    pub fn numeric_value(
        &self,
        name: &str,
        ctx: &dyn EvalContext,
        depth: usize,
        levels: usize,
    ) -> Result<f64, EvalError> {
        let s = self.string_value_depth(name, ctx, depth, levels)?;
        parse_number(&s).ok_or_else(|| EvalError {
            variable: None,
            message: format!(
                "v_{name}: the value '{s}' is not a number (an equal-style variable evaluates a formula; \
                 index and string variables must hold a plain number)"
            ),
        })
    }

    /// The numeric value of an equal-style variable (for outputs such as `fix ave/time v_x`).
    pub fn evaluate(&self, name: &str, ctx: &dyn EvalContext) -> Result<f64, EvalError> {
        match self.map.get(name) {
            Some(v) if matches!(v.style, VariableStyle::Equal | VariableStyle::Atom) => {
                let expr = v
                    .expr
                    .as_ref()
                    .expect("equal-style variables hold an expression");
                expr.eval(self, ctx).map_err(|e| e.in_variable(name))
            }
            Some(_) => self.numeric_value(name, ctx, 0, 0),
            None => Err(EvalError {
                variable: None,
                message: format!("unknown variable '{name}'"),
            }),
        }
    }

    /// Evaluate a formula that is not stored in a variable (`$(...)`, `if` conditions).
    pub fn evaluate_formula(&self, formula: &str, ctx: &dyn EvalContext) -> Result<f64, EvalError> {
        Expr::parse(formula)?.eval(self, ctx)
    }
}

/// A whole string as a number (C `strtod` syntax, surrounding spaces allowed).
pub fn parse_number(s: &str) -> Option<f64> {
    let t = s.trim();
    if t.is_empty() {
        return None;
    }
    let lower = t.to_ascii_lowercase();
    let body = lower.trim_start_matches(['+', '-']);
    if body.starts_with("inf") || body.starts_with("nan") {
        // f64::from_str accepts these; scripts use INF only in region bounds, handled there.
        return None;
    }
    t.parse().ok()
}

fn check_name(name: &str) -> Result<(), String> {
    if !name.is_empty() && name.chars().all(|c| c.is_ascii_alphanumeric() || c == '_') {
        Ok(())
    } else {
        Err(format!(
            "variable name '{name}' may contain only letters, digits and underscores"
        ))
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::deck::expr::NoSimulation;

    fn equal(f: &str) -> VariableDef {
        VariableDef::Equal {
            formula: f.into(),
            expr: Expr::parse(f).unwrap(),
        }
    }

    #[test]
    fn command_line_index_wins_over_the_deck() {
        let mut v = Variables::new();
        v.set_command_line("model", vec!["hertz".into()]).unwrap();
        v.define("model", VariableDef::Index(vec!["mcdem".into()]))
            .unwrap();
        assert_eq!(v.string_value("model", &NoSimulation).unwrap(), "hertz");
        // A second index definition in the deck is ignored too.
        v.define("k", VariableDef::Index(vec!["1".into()])).unwrap();
        v.define("k", VariableDef::Index(vec!["2".into()])).unwrap();
        assert_eq!(v.string_value("k", &NoSimulation).unwrap(), "1");
    }

    #[test]
    fn string_and_equal_are_redefined_but_not_restyled() {
        let mut v = Variables::new();
        v.define("s", VariableDef::String("a".into())).unwrap();
        v.define("s", VariableDef::String("b".into())).unwrap();
        assert_eq!(v.string_value("s", &NoSimulation).unwrap(), "b");
        v.define("e", equal("1+1")).unwrap();
        v.define("e", equal("2+2")).unwrap();
        assert_eq!(v.string_value("e", &NoSimulation).unwrap(), "4");
        let msg = v.define("s", equal("1")).unwrap_err();
        assert!(msg.contains("already defined as string style"), "{msg}");
        v.set_command_line("c", vec!["3".into()]).unwrap();
        assert!(v
            .define("c", equal("1"))
            .unwrap_err()
            .contains("as index style"));
        v.define("s", VariableDef::Delete).unwrap();
        v.define("s", equal("7")).unwrap();
        assert_eq!(v.evaluate("s", &NoSimulation).unwrap(), 7.0);
    }

    #[test]
    fn a_long_chain_is_not_called_circular() {
        let mut v = Variables::new();
        for i in 0..100 {
            v.define(&format!("v{i}"), equal(&format!("v_v{}+1", i + 1)))
                .unwrap();
        }
        v.define("v100", equal("1")).unwrap();
        let e = v.evaluate("v0", &NoSimulation).unwrap_err().message;
        assert!(
            e.contains("nested deeper than 64 levels") && !e.contains("circular"),
            "{e}"
        );
        // A real cycle, behind a chain too: still a circular reference.
        v.define("v100", equal("v_v50")).unwrap();
        let e = v.evaluate("v0", &NoSimulation).unwrap_err().message;
        assert!(e.contains("circular reference"), "{e}");
        v.define("a", equal("v_a+1")).unwrap();
        let e = v.evaluate("a", &NoSimulation).unwrap_err().message;
        assert!(e.contains("circular reference"), "{e}");
    }

    #[test]
    fn equal_values_round_to_15_digits_like_liggghts() {
        let mut v = Variables::new();
        v.define("a", equal("1/3")).unwrap();
        v.define("b", equal("v_a*3-1")).unwrap();
        assert_eq!(
            v.string_value("a", &NoSimulation).unwrap(),
            "0.333333333333333"
        );
        // LIGGGHTS prints -1.1102230246251600903e-15 for $(v_b).
        // `$(v_b)` reads b through its 15-digit string too.
        let b = v.evaluate_formula("v_b", &NoSimulation).unwrap();
        assert_eq!(
            crate::deck::format::format_g(b, 20),
            "-1.1102230246251600903e-15"
        );
        v.define("s", VariableDef::Index(vec!["0.5".into()]))
            .unwrap();
        v.define("c", equal("v_s*2")).unwrap();
        assert_eq!(v.evaluate("c", &NoSimulation).unwrap(), 1.0);
    }

    #[test]
    fn non_numeric_string_in_formula_is_an_error() {
        let mut v = Variables::new();
        v.define("t", VariableDef::String("2+3".into())).unwrap();
        v.define("d", equal("v_t*2")).unwrap();
        let e = v.evaluate("d", &NoSimulation).unwrap_err().to_string();
        assert!(
            e.starts_with("variable d: v_t: the value '2+3' is not a number"),
            "{e}"
        );
    }

    #[test]
    fn errors_name_the_innermost_variable() {
        let mut v = Variables::new();
        v.define("inner", equal("2*step")).unwrap();
        v.define("outer", equal("v_inner+1")).unwrap();
        let e = v.evaluate("outer", &NoSimulation).unwrap_err().to_string();
        assert!(
            e.starts_with("variable inner: thermo keyword 'step'"),
            "{e}"
        );
        v.define("loop1", equal("v_loop2")).unwrap();
        v.define("loop2", equal("v_loop1")).unwrap();
        let e = v.evaluate("loop1", &NoSimulation).unwrap_err().to_string();
        assert!(e.contains("circular"), "{e}");
        assert!(v
            .evaluate("nope", &NoSimulation)
            .unwrap_err()
            .to_string()
            .contains("unknown variable 'nope'"));
    }

    #[test]
    fn next_and_loops() {
        let mut v = Variables::new();
        v.define(
            "a",
            VariableDef::Loop {
                first: 1,
                last: 3,
                pad: false,
            },
        )
        .unwrap();
        v.define(
            "p",
            VariableDef::Loop {
                first: 8,
                last: 10,
                pad: true,
            },
        )
        .unwrap();
        assert_eq!(v.string_value("p", &NoSimulation).unwrap(), "08");
        assert!(!v.next(&["a".into()]).unwrap());
        assert!(!v.next(&["a".into()]).unwrap());
        assert_eq!(v.string_value("a", &NoSimulation).unwrap(), "3");
        assert!(v.next(&["a".into()]).unwrap());
        assert!(!v.contains("a"));
        v.define("e", equal("1")).unwrap();
        assert!(v.next(&["e".into()]).unwrap_err().contains("equal style"));
        assert!(v.next(&["zz".into()]).unwrap_err().contains("no variable"));
    }

    #[test]
    fn names_are_checked() {
        let mut v = Variables::new();
        assert!(v.define("a-b", VariableDef::String("x".into())).is_err());
        assert!(v.set_command_line("", vec!["x".into()]).is_err());
        assert!(v.set_command_line("x", vec![]).is_err());
    }
}
