//! Control commands: `variable`, `jump`, `next`, `if`.

use super::*;

pub(super) fn variable(a: &mut Args) -> Result<Command, String> {
    let name = a.id("the variable name")?;
    let style = a.keyword("variable style", VARIABLE_STYLES)?;
    let quote_hint = "(a value with spaces must be quoted)";
    let def = match style {
        "delete" => VariableDef::Delete,
        "index" => {
            let mut v = Vec::new();
            while let Some(w) = a.peek() {
                a.i += 1;
                v.push(w.to_string());
            }
            if v.is_empty() {
                return Err(format!("index variable {name} needs at least one value"));
            }
            VariableDef::Index(v)
        }
        "loop" => {
            // (the loop counts are i64 values of the variable)
            fn bound(a: &mut Args, what: &str) -> Result<i64, String> {
                let n = a.u64(what)?;
                i64::try_from(n)
                    .map_err(|_| format!("{what}: {n} is out of range: at most {}", i64::MAX))
            }
            let n1 = bound(a, "N")?;
            let (first, last) = match a.peek() {
                Some(w) if w != "pad" => {
                    let n2 = bound(a, "N2")?;
                    (n1, n2)
                }
                _ => (1, n1),
            };
            let pad = match a.peek() {
                Some("pad") => {
                    a.i += 1;
                    true
                }
                _ => false,
            };
            if first > last {
                return Err(format!("loop {first} {last}: N1 must not exceed N2"));
            }
            VariableDef::Loop { first, last, pad }
        }
        "string" => {
            let s = a.word("the string")?.to_string();
            if let Some(w) = a.peek() {
                return Err(format!("unexpected extra argument '{w}' {quote_hint}"));
            }
            VariableDef::String(s)
        }
        _ => {
            let formula = a.word("the formula")?.to_string();
            if let Some(w) = a.peek() {
                return Err(format!("unexpected extra argument '{w}' {quote_hint}"));
            }
            let expr =
                Expr::parse(&formula).map_err(|e| format!("variable {name}: {}", e.message))?;
            if style == "atom" {
                VariableDef::Atom { formula, expr }
            } else {
                VariableDef::Equal { formula, expr }
            }
        }
    };
    Ok(Command::Variable { name, def })
}

pub(super) fn jump(a: &mut Args) -> Result<Command, String> {
    let file = a.word("the file (or SELF)")?.to_string();
    let label = match a.peek() {
        Some(_) => Some(a.id("the label")?),
        None => None,
    };
    Ok(Command::Jump { file, label })
}

pub(super) fn next(a: &mut Args) -> Result<Command, String> {
    let mut v = Vec::new();
    while !a.done() {
        v.push(a.id("a variable name")?);
    }
    if v.is_empty() {
        return Err("missing the variable name(s)".into());
    }
    Ok(Command::Next(v))
}

pub(super) fn if_command(a: &mut Args) -> Result<Command, String> {
    let mut branches = Vec::new();
    let mut otherwise = Vec::new();
    let cond = a.word("the condition")?.to_string();
    a.expect("'then'", "then", |w| {
        format!("expected 'then' after the condition, got '{w}'")
    })?;
    let mut current = (cond, Vec::new());
    let mut in_else = false;
    while let Some(w) = a.peek() {
        a.i += 1;
        match w {
            "elif" if !in_else => {
                let c = a.word("the elif condition")?.to_string();
                branches.push(std::mem::replace(&mut current, (c, Vec::new())));
            }
            "else" if !in_else => in_else = true,
            _ if in_else => otherwise.push(w.to_string()),
            _ => current.1.push(w.to_string()),
        }
    }
    branches.push(current);
    if branches.iter().any(|b| b.1.is_empty()) {
        return Err("each branch needs at least one quoted command".into());
    }
    Ok(Command::If(If {
        branches,
        otherwise,
    }))
}
