//! Equal-style variable formulas: parsing into an [`Expr`] tree and evaluation against an
//! [`EvalContext`] that the engine implements.
//!
//! Semantics follow LIGGGHTS 3.8 (checked against the installed binary): unary `-` and `!` bind
//! tighter than `^`, so `-2^2` is 4; all binary operators, `^` included, group left to right, so
//! `2^3^2` is 64; `round(-2.5)` is -2 (half rounds up). `min(a,b,...)` and `max(a,b,...)` of
//! scalars are an mcdem extension (LIGGGHTS only has the per-atom-vector forms).

use std::fmt;

use super::vars::Variables;

/// What a formula can ask of the running simulation. Every method has a default that refuses,
/// so an engine implements only what it has. An `Err` is a sentence for the user (it is shown
/// after the variable name and the word being evaluated).
pub trait EvalContext {
    /// A thermo keyword (`step`, `dt`, `time`, `atoms`, `ke`, `vol`, `lx`, `xlo`, …).
    fn thermo(&self, keyword: &str) -> Result<f64, String> {
        let _ = keyword;
        Err("not available before the simulation box exists".into())
    }
    /// A per-atom value such as `x[12]`: `what` is `x`, `id` the atom ID.
    fn atom(&self, what: &str, id: u64) -> Result<f64, String> {
        let _ = (what, id);
        Err("no atoms exist yet".into())
    }
    /// `f_ID` (`index` None) or `f_ID[k]` (`index` Some(k), 1-based): a fix's global output.
    fn fix(&self, id: &str, index: Option<usize>) -> Result<f64, String> {
        let _ = index;
        Err(format!("no fix with ID '{id}' produces a global value"))
    }
    /// `f_ID[i][j]`: column `j` (1-based) of atom ID `i` in a per-atom fix (`fix property/atom`).
    fn fix_atom(&self, id: &str, atom: u64, column: usize) -> Result<f64, String> {
        let _ = (atom, column);
        Err(format!("no per-atom fix with ID '{id}'"))
    }
    /// `c_ID` or `c_ID[k]`: a compute's global output.
    fn compute(&self, id: &str, index: Option<usize>) -> Result<f64, String> {
        let _ = index;
        Err(format!("no compute with ID '{id}'"))
    }
    /// A group function such as `count(all)`, `xcm(top,z)`, `bound(all,zmax)`; `args` are the
    /// words inside the parentheses (the first is the group ID).
    fn group(&self, function: &str, args: &[String]) -> Result<f64, String> {
        let _ = args;
        Err(format!("group function {function}() is not available yet"))
    }
    /// First and last step of the current run (`run N start/stop` not supported: the run's own
    /// bounds), for `ramp()`, `vdisplace()`, `swiggle()`, `cwiggle()`.
    fn run_bounds(&self) -> Option<(u64, u64)> {
        None
    }
}

/// A context with no simulation: every reference is refused. Used before the box exists.
pub struct NoSimulation;
impl EvalContext for NoSimulation {}

/// Thermo keywords a formula may name (LIGGGHTS `thermo_style custom`, granular subset).
pub const THERMO_KEYWORDS: &[&str] = &[
    "step",
    "elapsed",
    "elaplong",
    "dt",
    "time",
    "cpu",
    "tpcpu",
    "spcpu",
    "cpuremain",
    "part",
    "atoms",
    "ke",
    "temp",
    "erotate",
    "vol",
    "lx",
    "ly",
    "lz",
    "xlo",
    "xhi",
    "ylo",
    "yhi",
    "zlo",
    "zhi",
    "fmax",
    "fnorm",
];

/// Per-atom values a formula may name as `what[ID]`.
pub const ATOM_VALUES: &[&str] = &[
    "id", "type", "mass", "x", "y", "z", "vx", "vy", "vz", "fx", "fy", "fz", "omegax", "omegay",
    "omegaz", "tqx", "tqy", "tqz", "radius", "r", "density",
];

/// Group functions (passed to [`EvalContext::group`]).
pub const GROUP_FUNCTIONS: &[&str] = &[
    "count", "mass", "xcm", "vcm", "fcm", "bound", "gyration", "ke", "angmom", "torque", "inertia",
    "omega",
];

/// Math functions of one or more scalars.
pub const MATH_FUNCTIONS: &[&str] = &[
    "sqrt",
    "exp",
    "ln",
    "log",
    "abs",
    "sin",
    "cos",
    "tan",
    "asin",
    "acos",
    "atan",
    "atan2",
    "floor",
    "ceil",
    "round",
    "min",
    "max",
    "ramp",
    "vdisplace",
    "swiggle",
    "cwiggle",
];

/// A comparison: of two values in a formula (`a < b` is 1 or 0) and of an ID in
/// `group ... id < 10`.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Comparison {
    /// `<`
    Lt,
    /// `<=`
    Le,
    /// `>`
    Gt,
    /// `>=`
    Ge,
    /// `==`
    Eq,
    /// `!=`
    Ne,
}

impl Comparison {
    /// The symbols, as decks write them.
    pub const SYMBOLS: [(&'static str, Comparison); 6] = [
        ("<", Comparison::Lt),
        ("<=", Comparison::Le),
        (">", Comparison::Gt),
        (">=", Comparison::Ge),
        ("==", Comparison::Eq),
        ("!=", Comparison::Ne),
    ];

    /// The comparison a deck writes as `symbol`, if any.
    pub fn from_symbol(symbol: &str) -> Option<Comparison> {
        Self::SYMBOLS
            .iter()
            .find(|(s, _)| *s == symbol)
            .map(|(_, c)| *c)
    }

    /// The symbol a deck writes.
    pub fn symbol(self) -> &'static str {
        Self::SYMBOLS
            .iter()
            .find(|(_, c)| *c == self)
            .map_or("", |(s, _)| s)
    }

    /// Whether `a` compares to `b` so.
    pub fn holds<T: PartialOrd>(self, a: T, b: T) -> bool {
        match self {
            Comparison::Lt => a < b,
            Comparison::Le => a <= b,
            Comparison::Gt => a > b,
            Comparison::Ge => a >= b,
            Comparison::Eq => a == b,
            Comparison::Ne => a != b,
        }
    }
}

/// A binary operator.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum BinOp {
    /// `a + b`.
    Add,
    /// `a - b`.
    Sub,
    /// `a * b`.
    Mul,
    /// `a / b` (division by zero is an error).
    Div,
    /// `a ^ b` (`x^0` is 1; 0 to a negative power is an error).
    Pow,
    /// `a < b`, `a <= b`, …: 1 or 0.
    Compare(Comparison),
    /// `a && b`: 1 when both are non-zero, else 0.
    And,
    /// `a || b`: 1 when either is non-zero, else 0.
    Or,
}

/// A parsed formula.
#[derive(Clone, Debug, PartialEq)]
pub enum Expr {
    /// A numeric literal.
    Number(f64),
    /// Unary `-e`.
    Neg(Box<Expr>),
    /// `!e`: 1 when e is 0, else 0.
    Not(Box<Expr>),
    /// `a OP b`.
    Binary(BinOp, Box<Expr>, Box<Expr>),
    /// A math function from [`MATH_FUNCTIONS`].
    Function(String, Vec<Expr>),
    /// A group function from [`GROUP_FUNCTIONS`] with its raw word arguments.
    Group(String, Vec<String>),
    /// A thermo keyword (`step`, `time`, `dt`, …), asked of [`EvalContext::thermo`].
    Thermo(String),
    /// A per-atom value by atom ID, e.g. `x[12]` (`x`, 12), asked of [`EvalContext::atom`].
    Atom(String, u64),
    /// `f_ID` or `f_ID[k]` (k 1-based): a fix's global scalar or vector element.
    Fix(String, Option<usize>),
    /// `f_ID[i][j]`: atom ID i, column j (1-based) of a per-atom fix.
    FixArray(String, u64, usize),
    /// `c_ID` or `c_ID[k]` (k 1-based): a compute's global scalar or vector element.
    Compute(String, Option<usize>),
    /// `v_name`: another variable's value.
    Variable(String),
}

/// A formula that could not be parsed or evaluated. `variable` is the innermost variable being
/// evaluated, when known.
#[derive(Clone, Debug, PartialEq)]
pub struct EvalError {
    /// The innermost variable being evaluated, when known.
    pub variable: Option<String>,
    /// What went wrong, as a sentence for the user.
    pub message: String,
}

impl EvalError {
    fn new(message: impl Into<String>) -> Self {
        EvalError {
            variable: None,
            message: message.into(),
        }
    }
    /// Attach the variable name if none is attached yet.
    pub fn in_variable(mut self, name: &str) -> Self {
        if self.variable.is_none() {
            self.variable = Some(name.to_string());
        }
        self
    }
}

impl fmt::Display for EvalError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match &self.variable {
            Some(v) => write!(f, "variable {v}: {}", self.message),
            None => f.write_str(&self.message),
        }
    }
}

impl std::error::Error for EvalError {}

// ------------------------------------------------------------------------------------------
// Tokens

#[derive(Clone, Debug, PartialEq)]
enum Tok {
    Num(f64),
    /// An identifier; `bracket` is Some(k) if `[k]` follows immediately.
    Word(String, Option<u64>),
    /// An identifier followed by `[i][j]`.
    Word2(String, u64, u64),
    Op(&'static str),
    LParen,
    RParen,
    Comma,
}

fn tokenize(s: &str) -> Result<Vec<Tok>, EvalError> {
    let b = s.as_bytes();
    let mut out = Vec::new();
    let mut i = 0;
    while i < b.len() {
        let c = b[i];
        if c.is_ascii_whitespace() {
            i += 1;
        } else if c.is_ascii_digit() || c == b'.' {
            let start = i;
            while i < b.len() && (b[i].is_ascii_digit() || b[i] == b'.') {
                i += 1;
            }
            if i < b.len() && (b[i] == b'e' || b[i] == b'E') {
                i += 1;
                if i < b.len() && (b[i] == b'+' || b[i] == b'-') {
                    i += 1;
                }
                while i < b.len() && b[i].is_ascii_digit() {
                    i += 1;
                }
            }
            let text = &s[start..i];
            let v: f64 = text
                .parse()
                .map_err(|_| EvalError::new(format!("invalid number '{text}'")))?;
            out.push(Tok::Num(v));
        } else if c.is_ascii_alphabetic() || c == b'_' {
            let start = i;
            while i < b.len() && (b[i].is_ascii_alphanumeric() || b[i] == b'_') {
                i += 1;
            }
            let word = s[start..i].to_string();
            let mut bracket = None;
            if i < b.len() && b[i] == b'[' {
                let close = s[i..]
                    .find(']')
                    .map(|k| i + k)
                    .ok_or_else(|| EvalError::new(format!("'{word}[' without a closing ']'")))?;
                let inner = s[i + 1..close].trim();
                let k: u64 = inner.parse().map_err(|_| {
                    EvalError::new(format!(
                        "'{word}[{inner}]': the index must be a positive integer"
                    ))
                })?;
                bracket = Some(k);
                i = close + 1;
                if i < b.len() && b[i] == b'[' {
                    let close = s[i..].find(']').map(|k| i + k).ok_or_else(|| {
                        EvalError::new(format!("'{word}[{k}][' without a closing ']'"))
                    })?;
                    let inner = s[i + 1..close].trim();
                    let j: u64 = inner.parse().map_err(|_| {
                        EvalError::new(format!(
                            "'{word}[{k}][{inner}]': the index must be a positive integer"
                        ))
                    })?;
                    i = close + 1;
                    out.push(Tok::Word2(word, k, j));
                    continue;
                }
            }
            out.push(Tok::Word(word, bracket));
        } else {
            // (`get`: the next byte may start a multi-byte character such as '−' or '≤')
            let two = s.get(i..i + 2).unwrap_or("");
            let op2 = ["<=", ">=", "==", "!=", "&&", "||"]
                .iter()
                .find(|o| **o == two);
            if let Some(op) = op2 {
                out.push(Tok::Op(op));
                i += 2;
                continue;
            }
            let tok = match c {
                b'+' => Tok::Op("+"),
                b'-' => Tok::Op("-"),
                b'*' => Tok::Op("*"),
                b'/' => Tok::Op("/"),
                b'^' => Tok::Op("^"),
                b'<' => Tok::Op("<"),
                b'>' => Tok::Op(">"),
                b'!' => Tok::Op("!"),
                b'(' => Tok::LParen,
                b')' => Tok::RParen,
                b',' => Tok::Comma,
                _ => {
                    let ch = s.get(i..).and_then(|r| r.chars().next()).unwrap_or('?');
                    let hint = match ch {
                        '\u{2212}' | '\u{2013}' | '\u{2014}' => " (a typographic dash: write '-')",
                        '\u{2264}' => " (write '<=')",
                        '\u{2265}' => " (write '>=')",
                        '\u{2260}' => " (write '!=')",
                        '\u{00d7}' | '\u{22c5}' | '\u{00b7}' => " (write '*')",
                        '\u{2018}' | '\u{2019}' | '\u{201c}' | '\u{201d}' => {
                            " (a typographic quote: write '\"' or leave it out)"
                        }
                        c if !c.is_ascii() => " (formulas are plain ASCII)",
                        _ => "",
                    };
                    return Err(EvalError::new(format!(
                        "unexpected character '{ch}' (U+{:04X}){hint}",
                        ch as u32
                    )));
                }
            };
            out.push(tok);
            i += 1;
        }
    }
    Ok(out)
}

// ------------------------------------------------------------------------------------------
// Parser (precedence climbing, LIGGGHTS order)

struct Parser<'a> {
    toks: Vec<Tok>,
    pos: usize,
    text: &'a str,
    /// Current recursion depth of the parser (parentheses, unary operators, arguments).
    nest: usize,
}

/// Deepest formula tree (and parser recursion) accepted: a chain of N binary operators is N
/// levels deep. Bounds the stack the parser, the evaluation and dropping a formula use.
pub const MAX_FORMULA_DEPTH: usize = 500;

/// Deepest evaluation: operations of one formula plus those of the variables it refers to.
pub const MAX_EVAL_LEVELS: usize = 1000;

/// Binary operator levels from loosest to tightest.
const LEVELS: &[&[(&str, BinOp)]] = &[
    &[("||", BinOp::Or)],
    &[("&&", BinOp::And)],
    &[
        ("==", BinOp::Compare(Comparison::Eq)),
        ("!=", BinOp::Compare(Comparison::Ne)),
    ],
    &[
        ("<", BinOp::Compare(Comparison::Lt)),
        ("<=", BinOp::Compare(Comparison::Le)),
        (">", BinOp::Compare(Comparison::Gt)),
        (">=", BinOp::Compare(Comparison::Ge)),
    ],
    &[("+", BinOp::Add), ("-", BinOp::Sub)],
    &[("*", BinOp::Mul), ("/", BinOp::Div)],
    &[("^", BinOp::Pow)],
];

impl<'a> Parser<'a> {
    fn peek(&self) -> Option<&Tok> {
        self.toks.get(self.pos)
    }

    /// A subtree one level deeper than `depth`, refused past [`MAX_FORMULA_DEPTH`].
    fn deeper(&self, depth: usize) -> Result<usize, EvalError> {
        if depth >= MAX_FORMULA_DEPTH {
            return Err(EvalError::new(format!(
                "formula nested deeper than {MAX_FORMULA_DEPTH} levels (operators, parentheses \
                 and function calls); split it into several variables"
            )));
        }
        Ok(depth + 1)
    }

    /// Parse one operator level; returns the tree and its depth.
    fn binary(&mut self, level: usize) -> Result<(Expr, usize), EvalError> {
        if level == LEVELS.len() {
            return self.unary();
        }
        let (mut lhs, mut depth) = self.binary(level + 1)?;
        loop {
            let op = match self.peek() {
                Some(Tok::Op(o)) => LEVELS[level]
                    .iter()
                    .find(|(s, _)| s == o)
                    .map(|(_, op)| *op),
                _ => None,
            };
            let Some(op) = op else { break };
            self.pos += 1;
            let (rhs, d) = self.binary(level + 1)?;
            depth = self.deeper(depth.max(d))?;
            lhs = Expr::Binary(op, Box::new(lhs), Box::new(rhs));
        }
        Ok((lhs, depth))
    }

    fn unary(&mut self) -> Result<(Expr, usize), EvalError> {
        self.nest = self.deeper(self.nest)?;
        let r = match self.peek() {
            Some(Tok::Op("-")) => {
                self.pos += 1;
                self.unary()
                    .and_then(|(e, d)| Ok((Expr::Neg(Box::new(e)), self.deeper(d)?)))
            }
            Some(Tok::Op("!")) => {
                self.pos += 1;
                self.unary()
                    .and_then(|(e, d)| Ok((Expr::Not(Box::new(e)), self.deeper(d)?)))
            }
            _ => self.primary(),
        };
        self.nest -= 1;
        r
    }

    fn expect_rparen(&mut self, what: &str) -> Result<(), EvalError> {
        match self.peek() {
            Some(Tok::RParen) => {
                self.pos += 1;
                Ok(())
            }
            _ => Err(EvalError::new(format!(
                "missing ')' after {what} in '{}'",
                self.text
            ))),
        }
    }

    fn primary(&mut self) -> Result<(Expr, usize), EvalError> {
        let tok = self.peek().cloned().ok_or_else(|| {
            EvalError::new(format!(
                "formula '{}' ends where a value is expected",
                self.text
            ))
        })?;
        self.pos += 1;
        match tok {
            Tok::Num(v) => Ok((Expr::Number(v), 1)),
            Tok::LParen => {
                let e = self.binary(0)?;
                self.expect_rparen("a parenthesised expression")?;
                Ok(e)
            }
            Tok::Word(w, bracket) => self.word(w, bracket),
            Tok::Word2(w, i, j) => match w.strip_prefix("f_") {
                Some(id) if i > 0 && j > 0 => {
                    Ok((Expr::FixArray(id.to_string(), i, j as usize), 1))
                }
                _ => Err(EvalError::new(format!(
                    "'{w}[{i}][{j}]': two indices are supported only as f_ID[atom ID][column] of a per-atom fix"
                ))),
            },
            Tok::RParen | Tok::Comma | Tok::Op(_) => Err(EvalError::new(format!(
                "unexpected '{}' where a value is expected in '{}'",
                tok_text(&tok),
                self.text
            ))),
        }
    }

    fn word(&mut self, w: String, bracket: Option<u64>) -> Result<(Expr, usize), EvalError> {
        let index = bracket.map(|k| k as usize);
        if let Some(id) = w.strip_prefix("v_") {
            if bracket.is_some() {
                return Err(EvalError::new(format!(
                    "'{w}[...]': vector variables are not supported"
                )));
            }
            return Ok((Expr::Variable(id.to_string()), 1));
        }
        if let Some(id) = w.strip_prefix("f_") {
            return Ok((Expr::Fix(id.to_string(), index), 1));
        }
        if let Some(id) = w.strip_prefix("c_") {
            return Ok((Expr::Compute(id.to_string(), index), 1));
        }
        if matches!(self.peek(), Some(Tok::LParen)) {
            self.pos += 1;
            if MATH_FUNCTIONS.contains(&w.as_str()) {
                let mut args = Vec::new();
                let mut depth = 0;
                if !matches!(self.peek(), Some(Tok::RParen)) {
                    loop {
                        let (e, d) = self.binary(0)?;
                        depth = depth.max(d);
                        args.push(e);
                        if matches!(self.peek(), Some(Tok::Comma)) {
                            self.pos += 1;
                        } else {
                            break;
                        }
                    }
                }
                self.expect_rparen(&format!("the arguments of {w}()"))?;
                check_arity(&w, args.len())?;
                return Ok((Expr::Function(w, args), self.deeper(depth)?));
            }
            if GROUP_FUNCTIONS.contains(&w.as_str()) {
                let mut args = Vec::new();
                let mut current = String::new();
                loop {
                    match self.peek().cloned() {
                        Some(Tok::RParen) => {
                            self.pos += 1;
                            break;
                        }
                        Some(Tok::Comma) => {
                            self.pos += 1;
                            args.push(std::mem::take(&mut current));
                        }
                        Some(t) => {
                            self.pos += 1;
                            current.push_str(&tok_text(&t));
                        }
                        None => {
                            return Err(EvalError::new(format!(
                                "missing ')' after the arguments of {w}()"
                            )))
                        }
                    }
                }
                args.push(current);
                if args.iter().any(|a| a.is_empty()) {
                    return Err(EvalError::new(format!(
                        "{w}(): empty argument (write {w}(group) or {w}(group,dim))"
                    )));
                }
                return Ok((Expr::Group(w, args), 1));
            }
            return Err(EvalError::new(format!(
                "unknown function '{w}()' (supported: {} and group functions {})",
                MATH_FUNCTIONS.join(" "),
                GROUP_FUNCTIONS.join(" ")
            )));
        }
        if let Some(id) = bracket {
            if ATOM_VALUES.contains(&w.as_str()) {
                return Ok((Expr::Atom(w, id), 1));
            }
            return Err(EvalError::new(format!(
                "unknown atom value '{w}[{id}]' (supported: {})",
                ATOM_VALUES.join(" ")
            )));
        }
        if w == "PI" {
            return Ok((Expr::Number(std::f64::consts::PI), 1));
        }
        if THERMO_KEYWORDS.contains(&w.as_str()) {
            return Ok((Expr::Thermo(w), 1));
        }
        if ATOM_VALUES.contains(&w.as_str()) {
            return Err(EvalError::new(format!(
                "'{w}' is a per-atom vector; an equal-style formula needs one atom: {w}[ID]"
            )));
        }
        Err(EvalError::new(format!(
            "unknown word '{w}' (not a number, thermo keyword, function, PI, or c_/f_/v_ reference)"
        )))
    }
}

fn tok_text(t: &Tok) -> String {
    match t {
        Tok::Num(v) => format!("{v}"),
        Tok::Word(w, Some(k)) => format!("{w}[{k}]"),
        Tok::Word(w, None) => w.clone(),
        Tok::Word2(w, i, j) => format!("{w}[{i}][{j}]"),
        Tok::Op(o) => o.to_string(),
        Tok::LParen => "(".into(),
        Tok::RParen => ")".into(),
        Tok::Comma => ",".into(),
    }
}

fn check_arity(name: &str, n: usize) -> Result<(), EvalError> {
    let ok = match name {
        "atan2" | "ramp" | "vdisplace" => n == 2,
        "swiggle" | "cwiggle" => n == 3,
        "min" | "max" => n >= 1,
        _ => n == 1,
    };
    if ok {
        Ok(())
    } else {
        let want = match name {
            "atan2" | "ramp" | "vdisplace" => "2 arguments",
            "swiggle" | "cwiggle" => "3 arguments",
            "min" | "max" => "at least 1 argument",
            _ => "1 argument",
        };
        Err(EvalError::new(format!("{name}() takes {want}, got {n}")))
    }
}

impl Expr {
    /// Parse a formula. The error names the offending word.
    pub fn parse(text: &str) -> Result<Expr, EvalError> {
        let toks = tokenize(text)?;
        if toks.is_empty() {
            return Err(EvalError::new("empty formula"));
        }
        let mut p = Parser {
            toks,
            pos: 0,
            text,
            nest: 0,
        };
        let (e, _) = p.binary(0)?;
        if let Some(t) = p.peek() {
            return Err(EvalError::new(format!(
                "unexpected '{}' after a complete expression in '{text}'",
                tok_text(t)
            )));
        }
        Ok(e)
    }

    /// Evaluate with variables `vars` (for `v_name`) and the simulation `ctx`.
    pub fn eval(&self, vars: &Variables, ctx: &dyn EvalContext) -> Result<f64, EvalError> {
        self.eval_depth(vars, ctx, 0, 0)
    }

    /// Evaluate inside `depth` nested variables and `levels` nested operations (all formulas
    /// on the way included); past [`MAX_EVAL_LEVELS`] the evaluation stops with an error
    /// rather than run out of stack.
    pub(crate) fn eval_depth(
        &self,
        vars: &Variables,
        ctx: &dyn EvalContext,
        depth: usize,
        levels: usize,
    ) -> Result<f64, EvalError> {
        if levels > MAX_EVAL_LEVELS {
            return Err(EvalError::new(format!(
                "the formula and the variables it refers to nest deeper than {MAX_EVAL_LEVELS} \
                 operations; split it into fewer levels"
            )));
        }
        let ev = |e: &Expr| e.eval_depth(vars, ctx, depth, levels + 1);
        Ok(match self {
            Expr::Number(v) => *v,
            Expr::Neg(e) => -ev(e)?,
            Expr::Not(e) => bool_f(ev(e)? == 0.0),
            Expr::Binary(op, a, b) => {
                let x = ev(a)?;
                let y = ev(b)?;
                match op {
                    BinOp::Add => x + y,
                    BinOp::Sub => x - y,
                    BinOp::Mul => x * y,
                    BinOp::Div => {
                        if y == 0.0 {
                            return Err(EvalError::new("division by zero"));
                        }
                        x / y
                    }
                    BinOp::Pow => {
                        if y == 0.0 {
                            1.0
                        } else if x == 0.0 && y < 0.0 {
                            return Err(EvalError::new("0 raised to a negative power"));
                        } else {
                            x.powf(y)
                        }
                    }
                    BinOp::Compare(c) => bool_f(c.holds(x, y)),
                    BinOp::And => bool_f(x != 0.0 && y != 0.0),
                    BinOp::Or => bool_f(x != 0.0 || y != 0.0),
                }
            }
            Expr::Function(name, args) => {
                let v: Vec<f64> = args.iter().map(ev).collect::<Result<_, _>>()?;
                math(name, &v, ctx)?
            }
            Expr::Group(name, args) => ctx
                .group(name, args)
                .map_err(|m| EvalError::new(format!("{name}({}): {m}", args.join(","))))?,
            Expr::Thermo(k) => ctx
                .thermo(k)
                .map_err(|m| EvalError::new(format!("thermo keyword '{k}': {m}")))?,
            Expr::Atom(w, id) => ctx
                .atom(w, *id)
                .map_err(|m| EvalError::new(format!("'{w}[{id}]': {m}")))?,
            Expr::Fix(id, k) => ctx
                .fix(id, *k)
                .map_err(|m| EvalError::new(format!("'{}': {m}", ref_text("f_", id, *k))))?,
            Expr::FixArray(id, i, j) => ctx
                .fix_atom(id, *i, *j)
                .map_err(|m| EvalError::new(format!("'f_{id}[{i}][{j}]': {m}")))?,
            Expr::Compute(id, k) => ctx
                .compute(id, *k)
                .map_err(|m| EvalError::new(format!("'{}': {m}", ref_text("c_", id, *k))))?,
            Expr::Variable(name) => vars.numeric_value(name, ctx, depth + 1, levels + 1)?,
        })
    }
}

fn ref_text(prefix: &str, id: &str, k: Option<usize>) -> String {
    match k {
        Some(k) => format!("{prefix}{id}[{k}]"),
        None => format!("{prefix}{id}"),
    }
}

fn bool_f(b: bool) -> f64 {
    if b {
        1.0
    } else {
        0.0
    }
}

fn math(name: &str, v: &[f64], ctx: &dyn EvalContext) -> Result<f64, EvalError> {
    let x = v[0];
    let domain = |ok: bool, what: &str| {
        if ok {
            Ok(())
        } else {
            Err(EvalError::new(format!("{name}({x}): {what}")))
        }
    };
    Ok(match name {
        "sqrt" => {
            domain(x >= 0.0, "negative argument")?;
            x.sqrt()
        }
        "exp" => x.exp(),
        "ln" => {
            domain(x > 0.0, "argument must be > 0")?;
            x.ln()
        }
        "log" => {
            domain(x > 0.0, "argument must be > 0")?;
            x.log10()
        }
        "abs" => x.abs(),
        "sin" => x.sin(),
        "cos" => x.cos(),
        "tan" => x.tan(),
        "asin" => {
            domain((-1.0..=1.0).contains(&x), "argument outside [-1, 1]")?;
            x.asin()
        }
        "acos" => {
            domain((-1.0..=1.0).contains(&x), "argument outside [-1, 1]")?;
            x.acos()
        }
        "atan" => x.atan(),
        "atan2" => x.atan2(v[1]),
        "floor" => x.floor(),
        "ceil" => x.ceil(),
        // LIGGGHTS' MYROUND: halves round up (-2.5 -> -2).
        "round" => {
            if x - x.floor() >= 0.5 {
                x.ceil()
            } else {
                x.floor()
            }
        }
        "min" => v.iter().copied().fold(f64::INFINITY, f64::min),
        "max" => v.iter().copied().fold(f64::NEG_INFINITY, f64::max),
        "ramp" | "vdisplace" | "swiggle" | "cwiggle" => {
            let (start, stop) = ctx
                .run_bounds()
                .ok_or_else(|| EvalError::new(format!("{name}() is only defined during a run")))?;
            let step = ctx
                .thermo("step")
                .map_err(|m| EvalError::new(format!("{name}(): {m}")))?;
            let elapsed = step - start as f64;
            match name {
                "ramp" => {
                    let span = (stop - start) as f64;
                    let f = if span > 0.0 { elapsed / span } else { 0.0 };
                    x + (v[1] - x) * f
                }
                _ => {
                    let dt = ctx
                        .thermo("dt")
                        .map_err(|m| EvalError::new(format!("{name}(): {m}")))?;
                    let t = elapsed * dt;
                    match name {
                        "vdisplace" => x + v[1] * t,
                        "swiggle" => x + v[1] * (2.0 * std::f64::consts::PI / v[2] * t).sin(),
                        _ => x + v[1] * (1.0 - (2.0 * std::f64::consts::PI / v[2] * t).cos()),
                    }
                }
            }
        }
        _ => unreachable!("function list checked at parse time"),
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    struct Ctx;
    impl EvalContext for Ctx {
        fn thermo(&self, k: &str) -> Result<f64, String> {
            match k {
                "step" => Ok(150.0),
                "dt" => Ok(1e-8),
                "vol" => Ok(8.0),
                _ => Err("not computed".into()),
            }
        }
        fn atom(&self, what: &str, id: u64) -> Result<f64, String> {
            match (what, id) {
                ("x", 1) => Ok(-1e-4),
                ("x", 2) => Ok(1e-4),
                ("fx", 2) => Ok(3.5),
                (_, id) => Err(format!("atom {id} does not exist")),
            }
        }
        fn fix(&self, id: &str, index: Option<usize>) -> Result<f64, String> {
            match (id, index) {
                ("plate", Some(3)) => Ok(-12.0),
                ("plate", None) => Err("f_plate is a vector: write f_plate[1..9]".into()),
                _ => Err(format!("no fix '{id}'")),
            }
        }
        fn fix_atom(&self, id: &str, atom: u64, column: usize) -> Result<f64, String> {
            match (id, atom, column) {
                ("st", 1, 1) => Ok(5.0),
                _ => Err(format!("no per-atom fix with ID '{id}'")),
            }
        }
        fn compute(&self, id: &str, index: Option<usize>) -> Result<f64, String> {
            match (id, index) {
                ("1", None) => Ok(0.25),
                _ => Err(format!("no compute '{id}'")),
            }
        }
        fn group(&self, f: &str, args: &[String]) -> Result<f64, String> {
            match (f, args) {
                ("count", [g]) if g == "all" => Ok(2.0),
                ("bound", [g, d]) if g == "all" && d == "zmax" => Ok(3e-4),
                _ => Err("unknown group".into()),
            }
        }
        fn run_bounds(&self) -> Option<(u64, u64)> {
            Some((100, 200))
        }
    }

    fn ev(s: &str) -> f64 {
        Expr::parse(s)
            .unwrap()
            .eval(&Variables::new(), &Ctx)
            .unwrap()
    }
    fn err(s: &str) -> String {
        match Expr::parse(s) {
            Err(e) => e.to_string(),
            Ok(e) => e.eval(&Variables::new(), &Ctx).unwrap_err().to_string(),
        }
    }

    #[test]
    fn precedence_matches_liggghts() {
        // Values printed by LIGGGHTS 3.8 for the same formulas.
        for (formula, value) in [
            ("2^3^2", 64.0),
            ("-2^2", 4.0),
            ("-(2^2)", -4.0),
            ("2-3-4", -5.0),
            ("1<2==1", 1.0),
            ("1+2*3", 7.0),
            ("(1+2)*3", 9.0),
            ("8/4/2", 1.0),
            ("2*3^2", 18.0),
            ("2^-1", 0.5),
            ("2*-3", -6.0),
            ("--3", 3.0),
            ("5/2", 2.5),
            ("2*3e-1+.5", 1.1),
            ("1.5E+2", 150.0),
            ("0^0", 1.0),
        ] {
            assert_eq!(ev(formula), value, "{formula}");
        }
    }

    #[test]
    fn logic_and_comparison() {
        assert_eq!(ev("!0+(1&&0)+(0||2)"), 2.0);
        assert_eq!(ev("3>=3"), 1.0);
        assert_eq!(ev("3>3"), 0.0);
        assert_eq!(ev("3<=2"), 0.0);
        assert_eq!(ev("3!=2"), 1.0);
        assert_eq!(ev("1||0&&0"), 1.0); // && binds tighter than ||
        assert_eq!(ev("1+1==2"), 1.0);
        assert_eq!(ev("!1"), 0.0);
    }

    #[test]
    fn functions() {
        // LIGGGHTS prints 13 for this sum: round(-2.5) is -2.
        let s = "sqrt(4)+ln(exp(1))+log(100)+abs(-1)+atan2(1,1)*4/PI+floor(2.5)+ceil(2.5)+round(2.5)+round(-2.5)";
        assert!((ev(s) - 13.0).abs() < 1e-12);
        assert!((ev("sin(PI/2)+cos(0)+tan(0)") - 2.0).abs() < 1e-15);
        assert!(
            (ev("asin(1)+acos(1)+atan(1)")
                - (std::f64::consts::PI / 2.0 + std::f64::consts::PI / 4.0))
                .abs()
                < 1e-15
        );
        assert_eq!(ev("min(3,1,2)"), 1.0);
        assert_eq!(ev("max(3,1,2)"), 3.0);
        assert_eq!(ev("round(2.4)"), 2.0);
        assert_eq!(ev("round(-2.6)"), -3.0);
    }

    #[test]
    fn run_functions_use_the_run_bounds() {
        assert_eq!(ev("ramp(0,10)"), 5.0); // step 150 of 100..200
        assert!((ev("vdisplace(1,2)") - (1.0 + 2.0 * 50.0 * 1e-8)).abs() < 1e-18);
        assert!(
            (ev("swiggle(0,1,2e-6)") - (2.0 * std::f64::consts::PI * 0.25).sin()).abs() < 1e-12
        );
        assert!((ev("cwiggle(0,1,2e-6)") - 1.0).abs() < 1e-12);
    }

    #[test]
    fn references() {
        assert_eq!(ev("2e-4-(x[2]-x[1])"), 0.0);
        assert_eq!(ev("fx[2]*2"), 7.0);
        assert_eq!(ev("f_plate[3]"), -12.0);
        assert_eq!(ev("f_st[1][1]*2"), 10.0);
        assert_eq!(ev("c_1*4"), 1.0);
        assert_eq!(ev("step*dt"), 150.0 * 1e-8);
        assert_eq!(ev("vol^(1/3)"), 2.0);
        assert_eq!(ev("count(all)"), 2.0);
        assert_eq!(ev("bound(all,zmax)"), 3e-4);
    }

    #[test]
    fn errors_name_the_word() {
        assert!(
            err("1+foo").contains("unknown word 'foo'"),
            "{}",
            err("1+foo")
        );
        assert!(err("x").contains("per-atom vector"));
        assert!(err("fq[1]").contains("unknown atom value 'fq[1]'"));
        assert!(err("x[7]").contains("'x[7]': atom 7 does not exist"));
        assert!(err("f_plate").contains("'f_plate': f_plate is a vector"));
        assert!(err("c_2[1]").contains("'c_2[1]': no compute '2'"));
        assert!(err("ke").contains("thermo keyword 'ke': not computed"));
        assert!(err("blah(1)").contains("unknown function 'blah()'"));
        assert!(err("sqrt(1,2)").contains("sqrt() takes 1 argument, got 2"));
        assert!(err("1+").contains("ends where a value is expected"));
        assert!(err("(1+2").contains("missing ')'"));
        assert!(err("1 2").contains("unexpected '2'"));
        assert!(err("1/0").contains("division by zero"));
        assert!(err("sqrt(-1)").contains("negative"));
        assert!(err("ln(0)").contains("> 0"));
        assert!(err("x[a]").contains("positive integer"));
        assert!(err("c_a[1][2]").contains("two indices are supported only as f_ID"));
        assert!(err("f_a[1][2]").contains("'f_a[1][2]': no per-atom fix with ID 'a'"));
        assert!(err("f_a[1][x]").contains("positive integer"));
        assert!(err("1 $ 2").contains("unexpected character '$'"));
        assert!(err("").contains("empty"));
        assert!(err("v_nope").contains("nope"));
    }
}
