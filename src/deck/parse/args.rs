//! The argument cursor over one command's words, and the small parsers every family uses.

use super::*;

pub(super) struct Args<'a> {
    pub(super) w: &'a [String],
    pub(super) i: usize,
}

impl<'a> Args<'a> {
    pub(super) fn peek(&self) -> Option<&'a str> {
        self.w.get(self.i).map(String::as_str)
    }
    pub(super) fn done(&self) -> bool {
        self.i >= self.w.len()
    }
    pub(super) fn word(&mut self, what: &str) -> Result<&'a str, String> {
        let w = self.peek().ok_or_else(|| format!("missing {what}"))?;
        self.i += 1;
        Ok(w)
    }
    /// The next word must be `expected` (`what` names it when missing); another is the
    /// error `wrong(word)`.
    pub(super) fn expect(
        &mut self,
        what: &str,
        expected: &str,
        wrong: impl FnOnce(&str) -> String,
    ) -> Result<(), String> {
        let w = self.word(what)?;
        if w == expected {
            Ok(())
        } else {
            Err(wrong(w))
        }
    }
    pub(super) fn id(&mut self, what: &str) -> Result<String, String> {
        let w = self.word(what)?;
        if w.is_empty() || !w.chars().all(|c| c.is_ascii_alphanumeric() || c == '_') {
            return Err(format!(
                "{what} '{w}' may contain only letters, digits and underscores"
            ));
        }
        Ok(w.to_string())
    }
    pub(super) fn f64(&mut self, what: &str) -> Result<f64, String> {
        let w = self.word(what)?;
        parse_number(w)
            .filter(|v| v.is_finite())
            .ok_or_else(|| format!("{what}: expected a number, got '{w}'"))
    }
    pub(super) fn positive(&mut self, what: &str) -> Result<f64, String> {
        let v = self.f64(what)?;
        if v > 0.0 {
            Ok(v)
        } else {
            Err(format!("{what} must be > 0, got {v}"))
        }
    }
    pub(super) fn non_negative(&mut self, what: &str) -> Result<f64, String> {
        let v = self.f64(what)?;
        if v >= 0.0 {
            Ok(v)
        } else {
            Err(format!("{what} must be >= 0, got {v}"))
        }
    }
    pub(super) fn vec3(&mut self, what: &str) -> Result<[f64; 3], String> {
        Ok([
            self.f64(&format!("{what} (x)"))?,
            self.f64(&format!("{what} (y)"))?,
            self.f64(&format!("{what} (z)"))?,
        ])
    }
    /// Three numbers not all 0 (an axis or a direction); all 0 is the error `zero`.
    pub(super) fn direction(&mut self, what: &str, zero: &str) -> Result<[f64; 3], String> {
        let v = self.vec3(what)?;
        if v == [0.0; 3] {
            return Err(zero.into());
        }
        Ok(v)
    }
    pub(super) fn u64(&mut self, what: &str) -> Result<u64, String> {
        let w = self.word(what)?;
        parse_count(w).ok_or_else(|| {
            if digits_past_u64(w) {
                format!("{what}: {w} is out of range: at most {}", u64::MAX)
            } else {
                format!("{what}: expected a non-negative integer, got '{w}'")
            }
        })
    }
    /// A number of atom types, 1..=[`MAX_ATOM_TYPES`] (a count of more digits than a u64
    /// holds is told that limit, not the u64's).
    pub(super) fn atom_types(&mut self, what: &str) -> Result<usize, String> {
        if let Some(w) = self.peek().filter(|w| digits_past_u64(w)) {
            return Err(too_many_atom_types(what, w));
        }
        let n = self.count(what)?;
        check_atom_types(n, what)
    }
    pub(super) fn count(&mut self, what: &str) -> Result<usize, String> {
        let v = self.u64(what)?;
        if v == 0 {
            return Err(format!("{what} must be at least 1"));
        }
        Ok(v as usize)
    }
    pub(super) fn yes_no(&mut self, what: &str) -> Result<bool, String> {
        match self.word(what)? {
            "yes" | "on" => Ok(true),
            "no" | "off" => Ok(false),
            w => Err(format!("{what}: expected yes or no, got '{w}'")),
        }
    }
    pub(super) fn keyword(&mut self, what: &str, allowed: &[&str]) -> Result<&'a str, String> {
        let w = self.word(what)?;
        if allowed.contains(&w) {
            Ok(w)
        } else {
            Err(format!(
                "unknown {what} '{w}' (supported: {})",
                allowed.join(" ")
            ))
        }
    }
    pub(super) fn finish(&self) -> Result<(), String> {
        match self.peek() {
            None => Ok(()),
            Some(w) => Err(format!("unexpected extra argument '{w}'")),
        }
    }
}

/// An integer count; LIGGGHTS also accepts `1e6` style for run lengths.
/// `w` is all digits, but more than a u64 holds.
fn digits_past_u64(w: &str) -> bool {
    !w.is_empty() && w.bytes().all(|b| b.is_ascii_digit()) && parse_count(w).is_none()
}

pub(super) fn parse_count(w: &str) -> Option<u64> {
    if let Ok(v) = w.parse::<u64>() {
        return Some(v);
    }
    let v = parse_number(w)?;
    if v >= 0.0 && v.fract() == 0.0 && v < 1.8e19 {
        Some(v as u64)
    } else {
        None
    }
}

pub(super) fn unknown(what: &str, w: &str, allowed: &[&str]) -> String {
    format!("unknown {what} '{w}' (supported: {})", allowed.join(" "))
}
