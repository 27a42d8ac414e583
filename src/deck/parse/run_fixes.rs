//! Fixes that steer a run: `dt/adapt/mcdem` (the adaptive time step, an mcdem fix) and `halt`
//! (LAMMPS).

use super::*;
use crate::engine::AdaptiveTimestep;

/// `value` of the dt/adapt/mcdem keyword `key` if `ok`; else the error naming what is `allowed`.
fn in_range(key: &str, value: f64, ok: bool, allowed: &str) -> Result<f64, String> {
    if ok {
        Ok(value)
    } else {
        Err(format!("dt/adapt/mcdem {key} {value}: allowed {allowed}"))
    }
}

/// `fix ID group dt/adapt/mcdem fraction F [every N] [margin M] [growth X] [rayleigh R]
/// [min T|NULL] [max T|NULL]`.
pub(super) fn dt_adapt(a: &mut Args) -> Result<FixStyle, String> {
    let mut every = 10;
    let mut d = AdaptiveTimestep::new(f64::NAN);
    let bound = |a: &mut Args, what: &str| -> Result<Option<f64>, String> {
        if a.peek() == Some("NULL") {
            a.i += 1;
            return Ok(None);
        }
        a.positive(what).map(Some)
    };
    const KEYS: &[&str] = &[
        "fraction", "every", "margin", "growth", "rayleigh", "min", "max",
    ];
    while !a.done() {
        match a.keyword("dt/adapt/mcdem keyword", KEYS)? {
            "fraction" => {
                let f = a.f64("dt/adapt/mcdem fraction (the largest C = dt/(2/omega_max))")?;
                d.fraction = in_range(
                    "fraction",
                    f,
                    f > 0.0 && f < 1.0,
                    "0 < F < 1 (C >= 1 is unstable; docs/model.md §12 advises 0.1-0.2)",
                )?;
            }
            "every" => {
                every = a.u64(
                    "dt/adapt/mcdem every (steps between estimates; 0: at each run's start only)",
                )?
            }
            "margin" => {
                let m = a.f64("dt/adapt/mcdem margin")?;
                d.margin = in_range(
                    "margin",
                    m,
                    (0.0..1.0).contains(&m),
                    "0 <= margin < 1 (the step aims at C = F*(1 - margin))",
                )?;
            }
            "growth" => {
                let g = a.positive("dt/adapt/mcdem growth (largest relative increase per step)")?;
                d.growth = in_range(
                    "growth",
                    g,
                    g <= 1.0,
                    "0 < growth <= 1 (at most doubling per step)",
                )?;
            }
            "rayleigh" => {
                let r = a.positive(
                    "dt/adapt/mcdem rayleigh (the cap as a fraction of the Rayleigh step)",
                )?;
                d.rayleigh = in_range(
                    "rayleigh",
                    r,
                    r <= 1.0,
                    "0 < R <= 1 (a step above the Rayleigh step is refused)",
                )?;
            }
            "min" => d.min = bound(a, "dt/adapt/mcdem min (s, or NULL)")?,
            _ => d.max = bound(a, "dt/adapt/mcdem max (s, or NULL)")?,
        }
    }
    if d.fraction.is_nan() {
        return Err(
            "dt/adapt/mcdem needs 'fraction F' (the largest C = dt/(2/omega_max), e.g. 0.15)"
                .into(),
        );
    }
    if let (Some(lo), Some(hi)) = (d.min, d.max) {
        if lo > hi {
            return Err(format!("dt/adapt/mcdem min {lo} s is above max {hi} s"));
        }
    }
    Ok(FixStyle::DtAdapt(DtAdapt { every, rule: d }))
}

/// `fix ID group halt N v_name OP value [error hard|continue] [message yes|no]`.
pub(super) fn halt(a: &mut Args) -> Result<FixStyle, String> {
    let every = a.count("halt N (check every N steps)")? as u64;
    let attribute = a.word("the halt attribute (v_name)")?;
    let variable = match attribute.strip_prefix("v_") {
        Some(v) if !v.is_empty() => v.to_string(),
        _ => {
            return Err(format!(
                "halt attribute '{attribute}' is not supported (supported: v_name, an equal-style variable; not bondmax, tlimit or diskfree)"
            ))
        }
    };
    let w = a.word("the halt operator")?;
    let operator = match Comparison::from_symbol(w) {
        Some(c) => HaltOperator::Compare(c),
        None if w == "|^" => HaltOperator::Xor,
        None => {
            return Err(format!(
                "unknown halt operator '{w}' (supported: < <= > >= == != |^)"
            ))
        }
    };
    let value = a.f64("the halt value")?;
    let mut h = Halt {
        every,
        variable,
        operator,
        value,
        hard: true,
        message: true,
    };
    while !a.done() {
        match a.keyword("halt keyword", &["error", "message"])? {
            "error" => {
                h.hard = match a.word("halt error (hard or continue)")? {
                    "hard" => true,
                    "continue" => false,
                    w => {
                        return Err(format!(
                            "halt error '{w}' is not supported (supported: hard, continue)"
                        ))
                    }
                }
            }
            _ => h.message = a.yes_no("halt message")?,
        }
    }
    Ok(FixStyle::Halt(h))
}

/// `fix ID group momentum N [linear xflag yflag zflag] [angular] [rescale]` (LAMMPS): at least
/// one of `linear` and `angular`; each flag 0 or 1.
pub(super) fn momentum(a: &mut Args) -> Result<FixStyle, String> {
    let every = a.count("N (act every N steps)")? as u64;
    let mut m = Momentum {
        every,
        linear: None,
        angular: false,
        rescale: false,
    };
    while !a.done() {
        match a.keyword("momentum keyword", &["linear", "angular", "rescale"])? {
            "linear" => {
                let mut flags = [false; 3];
                for (k, f) in flags.iter_mut().enumerate() {
                    let what = format!("momentum linear {}flag (0 or 1)", ["x", "y", "z"][k]);
                    *f = match a.word(&what)? {
                        "0" => false,
                        "1" => true,
                        w => return Err(format!("{what}: got '{w}'")),
                    };
                }
                m.linear = Some(flags);
            }
            "angular" => m.angular = true,
            _ => m.rescale = true,
        }
    }
    if m.linear.is_none() && !m.angular {
        return Err("momentum needs 'linear xflag yflag zflag' or 'angular' (LAMMPS: Illegal fix momentum command)".into());
    }
    Ok(FixStyle::Momentum(m))
}
