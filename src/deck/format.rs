//! Number formatting as LIGGGHTS prints numbers: C's `%g` family.
//!
//! Equal-style variables substitute with `%.15g`, immediate `$(...)` with `%.20g`, `fix ave/time`
//! writes `%g`, thermo columns `%14.8g`. Matching these keeps our output files diffable against
//! LIGGGHTS' own.

/// C `printf("%.{precision}g", value)`: the shorter of fixed and scientific notation, trailing
/// zeros removed. A precision of 0 is treated as 1, as C does.
pub fn format_g(value: f64, precision: usize) -> String {
    if value.is_nan() {
        return if value.is_sign_negative() {
            "-nan".into()
        } else {
            "nan".into()
        };
    }
    if value.is_infinite() {
        return if value < 0.0 {
            "-inf".into()
        } else {
            "inf".into()
        };
    }
    let p = precision.max(1);
    if value == 0.0 {
        return if value.is_sign_negative() {
            "-0".into()
        } else {
            "0".into()
        };
    }
    // The exponent X of the %e conversion with precision p-1 decides the style (C11 7.21.6.1).
    let sci = format!("{:.*e}", p - 1, value);
    let (mantissa, exp) = sci.split_once('e').expect("{:e} always has an exponent");
    let x: i32 = exp.parse().expect("{:e} exponent is an integer");
    if x >= -4 && x < p as i32 {
        let decimals = (p as i32 - 1 - x).max(0) as usize;
        strip_zeros(format!("{:.*}", decimals, value))
    } else {
        let m = strip_zeros(mantissa.to_string());
        let sign = if x < 0 { '-' } else { '+' };
        format!("{}e{}{:02}", m, sign, x.abs())
    }
}

/// C `printf("%{width}.{precision}g", value)`: [`format_g`] right-aligned in `width` columns.
pub fn format_g_width(value: f64, width: usize, precision: usize) -> String {
    format!("{:>width$}", format_g(value, precision), width = width)
}

fn strip_zeros(s: String) -> String {
    if s.contains('.') {
        let t = s.trim_end_matches('0').trim_end_matches('.');
        t.to_string()
    } else {
        s
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn matches_c_printf_g() {
        // Values checked against glibc printf.
        assert_eq!(format_g(0.0, 6), "0");
        assert_eq!(format_g(1.0, 6), "1");
        assert_eq!(format_g(-4.905e-14, 6), "-4.905e-14");
        assert_eq!(format_g(-1.22625e-12, 6), "-1.22625e-12");
        assert_eq!(format_g(1.0 / 3.0, 15), "0.333333333333333");
        assert_eq!(format_g(1.0 / 3.0, 20), "0.33333333333333331483");
        assert_eq!(format_g(1e20, 15), "1e+20");
        assert_eq!(format_g(64.0, 15), "64");
        assert_eq!(format_g(123456.0, 6), "123456");
        assert_eq!(format_g(1234567.0, 6), "1.23457e+06");
        assert_eq!(format_g(0.0001, 6), "0.0001");
        assert_eq!(format_g(0.00001, 6), "1e-05");
        assert_eq!(format_g(999999.5, 6), "1e+06");
        assert_eq!(format_g(2.5, 6), "2.5");
        assert_eq!(format_g(1e-8, 8), "1e-08");
        assert_eq!(format_g(1.2093385e-20, 8), "1.2093385e-20");
        assert_eq!(format_g(8e-9, 8), "8e-09");
        assert_eq!(format_g(1e100, 6), "1e+100");
        assert_eq!(format_g(f64::INFINITY, 6), "inf");
        assert_eq!(format_g(f64::NAN, 6), "nan");
        assert_eq!(format_g(100.0, 1), "1e+02");
    }

    #[test]
    fn width_pads_left() {
        assert_eq!(format_g_width(8e-9, 14, 8), "         8e-09");
        assert_eq!(format_g_width(-7.848e-13, 14, 8), "    -7.848e-13");
    }
}
