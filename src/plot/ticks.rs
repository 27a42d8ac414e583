//! Axis ticks that read like a paper's: "nice" steps (1, 2 or 5 × 10^k), labels as plain numbers
//! with the decimals the step needs and no more ("0", "0.25", "87.5", never `2.000e-2`), and,
//! for values that plain numbers would make long (|v| ≥ 10⁴ or < 10⁻²), one common factor ×10ⁿ
//! written once in the axis label instead of on every tick.

/// How one linear axis is drawn: the factor 10^exponent taken out of the values, the tick
/// positions (in scaled units) and their decimals.
#[derive(Clone, Debug, PartialEq)]
pub struct LinearAxis {
    /// Values are divided by 10^exponent before drawing (0: none).
    pub exponent: i32,
    /// Tick positions in scaled units.
    pub ticks: Vec<f64>,
    /// Decimals of every tick label.
    pub decimals: usize,
}

/// The step of about `target` ticks over a span: 1, 2 or 5 × 10^k.
pub fn nice_step(span: f64, target: usize) -> f64 {
    let raw = span / target.max(1) as f64;
    if !(raw.is_finite() && raw > 0.0) {
        return 1.0;
    }
    let mag = 10f64.powf(raw.log10().floor());
    for m in [1.0, 2.0, 5.0, 10.0] {
        if m * mag >= raw * (1.0 - 1e-12) {
            return m * mag;
        }
    }
    10.0 * mag
}

/// The power of ten taken out of an axis whose values reach `largest` in magnitude.
pub fn axis_exponent(largest: f64) -> i32 {
    if !(largest.is_finite() && largest > 0.0) || (1e-2..1e4).contains(&largest) {
        0
    } else {
        largest.log10().floor() as i32
    }
}

impl LinearAxis {
    /// The axis for the value range `lo..hi` (unscaled), with about `target` ticks.
    pub fn new(lo: f64, hi: f64, target: usize) -> LinearAxis {
        // Clamped so that 10^-exponent stays finite for values near the ends of f64.
        let exponent = axis_exponent(lo.abs().max(hi.abs())).clamp(-300, 300);
        let f = 10f64.powi(-exponent);
        let (a, b) = (lo * f, hi * f);
        let step = nice_step(b - a, target);
        let (first, last) = ((a / step).ceil(), (b / step + 1e-9).floor());
        // No ticks where the range is not finite or would need more than a few hundred (the
        // span of values near f64::MAX overflows): the curve is drawn, the axis unlabelled.
        let ticks = if first.is_finite() && last.is_finite() && last - first <= 1000.0 {
            (first as i64..=last as i64)
                .map(|k| k as f64 * step)
                .collect()
        } else {
            Vec::new()
        };
        let decimals = (-(step.log10() + 1e-9).floor()).max(0.0) as usize;
        LinearAxis {
            exponent,
            ticks,
            decimals,
        }
    }

    /// The label of a tick at scaled value `v`.
    pub fn label(&self, v: f64) -> String {
        fixed(v, self.decimals)
    }

    /// The axis description with the common factor appended ("stress (Pa) ×10⁷").
    pub fn describe(&self, description: &str) -> String {
        if self.exponent == 0 {
            description.to_string()
        } else {
            format!("{description} ×10{}", superscript(self.exponent))
        }
    }
}

/// `v` with `decimals` decimals, "−0" written as "0".
pub fn fixed(v: f64, decimals: usize) -> String {
    let s = format!("{v:.decimals$}");
    if s.starts_with('-') && s[1..].chars().all(|c| c == '0' || c == '.') {
        s[1..].to_string()
    } else {
        s
    }
}

/// A value for a console summary: four significant digits, plain between 10⁻³ and 10⁶
/// ("87.43", "0.5300"), else scientific ("2.512e-5").
pub fn number(v: f64) -> String {
    let a = v.abs();
    if v == 0.0 {
        "0".into()
    } else if !v.is_finite() || !(1e-3..1e6).contains(&a) {
        format!("{v:.3e}")
    } else {
        let decimals = (3 - a.log10().floor() as i32).max(0) as usize;
        fixed(v, decimals)
    }
}

/// An integer in superscript digits (for 10ⁿ).
pub fn superscript(n: i32) -> String {
    const DIGITS: [char; 10] = ['⁰', '¹', '²', '³', '⁴', '⁵', '⁶', '⁷', '⁸', '⁹'];
    let mut s = String::new();
    if n < 0 {
        s.push('⁻');
    }
    for c in n.unsigned_abs().to_string().chars() {
        s.push(DIGITS[c.to_digit(10).unwrap_or(0) as usize]);
    }
    s
}

/// Ticks of a logarithmic axis over log10 values `lo..hi`: the decades inside, and 2 and 5 times
/// them when the axis spans less than three decades. Returned as log10 positions.
pub fn log_ticks(lo: f64, hi: f64) -> Vec<f64> {
    let (d0, d1) = (lo.floor() as i32, hi.ceil() as i32);
    let few = hi - lo < 3.0;
    let mut t = Vec::new();
    for d in d0..=d1 {
        for m in if few {
            &[1.0, 2.0, 5.0][..]
        } else {
            &[1.0][..]
        } {
            let v = (m * 10f64.powi(d)).log10();
            if v >= lo - 1e-12 && v <= hi + 1e-12 {
                t.push(v);
            }
        }
    }
    t
}

/// The label of a logarithmic tick at log10 position `t`: a plain number between 10⁻³ and 10⁴
/// ("0.05", "200"), otherwise "10ⁿ" or "m×10ⁿ".
pub fn log_label(t: f64) -> String {
    let d = (t + 1e-9).floor() as i32;
    let m = (10f64.powf(t - d as f64) * 10.0).round() / 10.0;
    let v = m * 10f64.powi(d);
    if (-3..4).contains(&d) {
        let decimals = (-d).max(0) as usize + usize::from(m.fract() != 0.0);
        fixed(v, decimals)
    } else if m == 1.0 {
        format!("10{}", superscript(d))
    } else {
        format!("{}×10{}", fixed(m, 0), superscript(d))
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn steps_and_labels_are_plain() {
        assert_eq!(nice_step(1.0, 5), 0.2);
        assert_eq!(nice_step(87.0, 8), 20.0);
        assert_eq!(nice_step(0.53, 8), 0.1);
        let a = LinearAxis::new(-0.02, 0.56, 8);
        assert_eq!(a.exponent, 0);
        let labels: Vec<String> = a.ticks.iter().map(|&v| a.label(v)).collect();
        assert_eq!(labels, ["0.0", "0.1", "0.2", "0.3", "0.4", "0.5"]);
        // Pascal values: one factor on the axis, plain ticks.
        let a = LinearAxis::new(-4.0e6, 9.2e7, 8);
        assert_eq!(a.exponent, 7);
        let labels: Vec<String> = a.ticks.iter().map(|&v| a.label(v)).collect();
        assert_eq!(labels, ["0", "2", "4", "6", "8"]);
        assert_eq!(a.describe("σ (Pa)"), "σ (Pa) ×10⁷");
        // Small values.
        let a = LinearAxis::new(0.0, 2.4e-5, 6);
        assert_eq!(a.exponent, -5);
        assert_eq!(a.label(a.ticks[1]), "0.5");
        assert!(a.ticks.iter().all(|t| !a.label(*t).contains('e')));
    }

    #[test]
    fn log_ticks_and_labels() {
        assert_eq!(log_label(0.0), "1");
        assert_eq!(log_label(2f64.log10() - 2.0), "0.02");
        assert_eq!(log_label(3.0), "1000");
        assert_eq!(log_label(6.0), "10⁶");
        assert_eq!(log_label(5f64.log10() + 7.0), "5×10⁷");
        assert_eq!(log_label(-5.0), "10⁻⁵");
        assert_eq!(log_ticks(5.9, 8.1).len(), 7); // 10⁶, 2·10⁶, 5·10⁶, 10⁷, 2·10⁷, 5·10⁷, 10⁸
        assert_eq!(log_ticks(0.0, 6.0).len(), 7);
        assert_eq!(superscript(-12), "⁻¹²");
        assert_eq!(number(87.4312), "87.43");
        assert_eq!(number(0.53), "0.5300");
        assert_eq!(number(-2.5e-5), "-2.500e-5");
        assert_eq!(number(123456.0), "123456");
    }

    #[test]
    fn extreme_ranges_give_few_ticks_not_a_panic() {
        // Values at the ends of f64 (a span that overflows, subnormals whose 10^-n overflows).
        for (lo, hi) in [
            (-f64::MAX, f64::MAX),
            (-1e308, 1e308),
            (1e-320, 2e-320),
            (0.0, 5e-324),
            (-f64::MAX, -1e300),
        ] {
            let a = LinearAxis::new(lo, hi, 8);
            assert!(a.ticks.len() <= 1001, "{lo} {hi}: {} ticks", a.ticks.len());
            assert!(a.ticks.iter().all(|t| t.is_finite()), "{lo} {hi}");
        }
    }
}
