//! The law's table through the C ABI (`cpp/mcdem.h`, "The law's table"): the options struct
//! read and written by the table's rows, the parameters and settings listed, set by name and
//! checked, so that a client (the LIGGGHTS plugin) names nothing itself.

use std::ffi::{c_char, CStr, CString};
use std::sync::OnceLock;

use super::bindings as b;
use super::{guarded, invalid, null_pointer, write_message, Status};
use crate::law::table::{
    setting, Need, Param, Target, Values, MATERIAL_PARAMS, OPTION_COUNT, PAIR_PARAMS, SETTINGS,
};
use crate::law::{Material, Options, PairCoefficients};

/// `mcdem_options` as its fields, one `int32_t` per option row of the table, in the table's
/// order (the header declares them in that order; the test below checks every offset).
fn option_codes(o: &b::mcdem_options) -> &[i32; OPTION_COUNT] {
    const _: () = assert!(std::mem::size_of::<b::mcdem_options>() == 4 * OPTION_COUNT);
    // SAFETY: a repr(C) struct of OPTION_COUNT int32_t fields: no padding, alignment 4.
    unsafe { &*(o as *const b::mcdem_options as *const [i32; OPTION_COUNT]) }
}

fn option_codes_mut(o: &mut b::mcdem_options) -> &mut [i32; OPTION_COUNT] {
    // SAFETY: as in option_codes.
    unsafe { &mut *(o as *mut b::mcdem_options as *mut [i32; OPTION_COUNT]) }
}

/// Convert C options to the law's options: each field a code of its row's values.
pub fn options_from_c(o: &b::mcdem_options) -> Result<Options, (Status, String)> {
    let mut options = Options::default();
    for (row, &code) in SETTINGS.iter().zip(option_codes(o)) {
        let (Target::Option { set, .. }, Some(choices)) = (row.target, row.choices()) else {
            unreachable!("the first rows are the options");
        };
        let known = choices.iter().any(|c| i32::from(c.code) == code);
        if !known {
            let mut allowed: Vec<String> = Vec::new();
            for c in choices {
                let text = format!("{} ({})", c.code, c.name);
                if !allowed
                    .iter()
                    .any(|a| a.starts_with(&format!("{} ", c.code)))
                {
                    allowed.push(text);
                }
            }
            return Err(invalid(format!(
                "option {} = {code} is out of range: allowed {}",
                row.field,
                allowed.join(", ")
            )));
        }
        set(&mut options, code as u8);
    }
    Ok(options)
}

/// The law's options as their C codes.
pub fn options_to_c(o: &Options) -> b::mcdem_options {
    // SAFETY: all-zero int32_t fields are a valid mcdem_options.
    let mut c: b::mcdem_options = unsafe { std::mem::zeroed() };
    for (row, code) in SETTINGS.iter().zip(option_codes_mut(&mut c)) {
        *code = i32::from(row.code(o).expect("the first rows are the options"));
    }
    c
}

/// The law's material from the C struct.
pub fn material_from_c(m: &b::mcdem_material) -> Material {
    Material {
        youngs_modulus: m.youngs_modulus,
        poissons_ratio: m.poissons_ratio,
    }
}

/// `$ty { field: $c.field, … }` over the pair coefficients' fields, which the law's struct and
/// the C struct share (the one list of them on this side of the ABI).
macro_rules! pair_coefficients_as {
    ($ty:path, $c:expr) => {{
        let c = $c;
        $ty {
            coefficient_restitution: c.coefficient_restitution,
            coefficient_friction: c.coefficient_friction,
            coefficient_rolling_friction: c.coefficient_rolling_friction,
            unloading_stiffness: c.unloading_stiffness,
            adhesion_stiffness: c.adhesion_stiffness,
            plasticity_depth: c.plasticity_depth,
            pull_off_force: c.pull_off_force,
            multicontact_prefactor: c.multicontact_prefactor,
            loading_stiffness: c.loading_stiffness,
        }
    }};
}

/// The law's pair coefficients from the C struct (the same fields).
pub fn coefficients_from_c(c: &b::mcdem_pair_coefficients) -> PairCoefficients {
    pair_coefficients_as!(PairCoefficients, c)
}

fn coefficients_to_c(c: &PairCoefficients) -> b::mcdem_pair_coefficients {
    pair_coefficients_as!(b::mcdem_pair_coefficients, c)
}

/// The table's strings, NUL-terminated, made once.
struct CTable {
    /// name, symbol, unit, allowed, description of each parameter (materials, then pairs).
    parameters: Vec<[CString; 5]>,
    /// name, field, values, default, description of each setting.
    settings: Vec<[CString; 5]>,
    /// The code and the name the law writes of each value of each setting.
    values: Vec<Vec<(u8, CString)>>,
}

/// A string of the table, NUL-terminated.
fn c(s: &str) -> CString {
    CString::new(s).expect("no NUL in the table")
}

/// name, symbol, unit, allowed, description of a parameter.
fn param_strings<T>(p: &Param<T>) -> [CString; 5] {
    [
        c(p.name),
        c(p.symbol),
        c(p.unit),
        c(p.allowed),
        c(p.description),
    ]
}

fn c_table() -> &'static CTable {
    static TABLE: OnceLock<CTable> = OnceLock::new();
    TABLE.get_or_init(|| {
        let parameters: Vec<[CString; 5]> = MATERIAL_PARAMS
            .iter()
            .map(param_strings)
            .chain(PAIR_PARAMS.iter().map(param_strings))
            .collect();
        let settings = SETTINGS
            .iter()
            .map(|s| {
                [
                    c(s.name),
                    c(s.field),
                    c(&s.allowed()),
                    c(s.default),
                    c(s.description),
                ]
            })
            .collect();
        let values = SETTINGS
            .iter()
            .map(|s| {
                let mut v: Vec<(u8, CString)> = Vec::new();
                for choice in s.choices().unwrap_or_default() {
                    if !v.iter().any(|(code, _)| *code == choice.code) {
                        v.push((choice.code, c(choice.name)));
                    }
                }
                v
            })
            .collect();
        CTable {
            parameters,
            settings,
            values,
        }
    })
}

fn need_code(need: Need) -> i32 {
    (match need {
        Need::Always => b::mcdem_need::MCDEM_NEED_ALWAYS,
        Need::Friction => b::mcdem_need::MCDEM_NEED_FRICTION,
        Need::Rolling => b::mcdem_need::MCDEM_NEED_ROLLING,
        Need::Mcdem => b::mcdem_need::MCDEM_NEED_MCDEM,
        Need::Optional => b::mcdem_need::MCDEM_NEED_OPTIONAL,
        Need::LinearExponent => b::mcdem_need::MCDEM_NEED_LINEAR_EXPONENT,
    }) as i32
}

/// A C string argument, or the error naming the function.
///
/// # Safety
/// `s` is NULL or a NUL-terminated string.
unsafe fn text<'a>(s: *const c_char, who: &str) -> Result<&'a str, (Status, String)> {
    if s.is_null() {
        return Err(null_pointer(format!("{who}: NULL argument")));
    }
    CStr::from_ptr(s)
        .to_str()
        .map_err(|_| invalid(format!("{who}: the name is not UTF-8")))
}

/// The describe calls' common part: `info` checked, the row of `index` built by `row` (None
/// past the table's end) and written to `info`.
///
/// # Safety
/// `info` is NULL or points to writable memory for one `T`.
unsafe fn describe<T>(info: *mut T, index: i32, row: impl FnOnce(usize) -> Option<T>) -> Status {
    let Some(info) = info.as_mut() else {
        return b::mcdem_status::MCDEM_ERR_NULL_POINTER;
    };
    match usize::try_from(index).ok().and_then(row) {
        Some(r) => {
            *info = r;
            b::mcdem_status::MCDEM_OK
        }
        None => b::mcdem_status::MCDEM_ERR_INVALID_PARAMETER,
    }
}

/// The number of parameters; see `cpp/mcdem.h`.
#[no_mangle]
pub extern "C" fn mcdem_parameter_count() -> i32 {
    (MATERIAL_PARAMS.len() + PAIR_PARAMS.len()) as i32
}

/// Describe one parameter; see `cpp/mcdem.h`.
///
/// # Safety
/// `info` is NULL or points to writable memory for one `mcdem_parameter_info`.
#[no_mangle]
pub unsafe extern "C" fn mcdem_parameter_describe(
    index: i32,
    info: *mut b::mcdem_parameter_info,
) -> Status {
    describe(info, index, |k| {
        let strings = c_table().parameters.get(k)?;
        let (default, need, per_type) = match MATERIAL_PARAMS.get(k) {
            Some(p) => (p.default, p.need, 1),
            None => {
                let p = &PAIR_PARAMS[k - MATERIAL_PARAMS.len()];
                (p.default, p.need, 0)
            }
        };
        Some(b::mcdem_parameter_info {
            name: strings[0].as_ptr(),
            symbol: strings[1].as_ptr(),
            unit: strings[2].as_ptr(),
            allowed: strings[3].as_ptr(),
            description: strings[4].as_ptr(),
            default_value: default.unwrap_or(0.0),
            has_default: i32::from(default.is_some()),
            need: need_code(need),
            per_type,
        })
    })
}

/// Set one parameter by name; see `cpp/mcdem.h`.
///
/// # Safety
/// Pointers are NULL or valid; `name` NUL-terminated; `message` has room for `message_len`.
#[no_mangle]
pub unsafe extern "C" fn mcdem_parameter_set(
    material: *mut b::mcdem_material,
    coefficients: *mut b::mcdem_pair_coefficients,
    name: *const c_char,
    value: f64,
    message: *mut c_char,
    message_len: usize,
) -> Status {
    guarded(message, message_len, || {
        let name = text(name, "mcdem_parameter_set")?;
        let null = || {
            null_pointer(format!(
                "mcdem_parameter_set: {name} needs its struct, got NULL"
            ))
        };
        if let Some(p) = MATERIAL_PARAMS.iter().find(|p| p.name == name) {
            let m = material.as_mut().ok_or_else(null)?;
            let mut law = material_from_c(m);
            (p.set)(&mut law, value);
            (m.youngs_modulus, m.poissons_ratio) = (law.youngs_modulus, law.poissons_ratio);
            return Ok(());
        }
        if let Some(p) = PAIR_PARAMS.iter().find(|p| p.name == name) {
            let c = coefficients.as_mut().ok_or_else(null)?;
            let mut law = coefficients_from_c(c);
            (p.set)(&mut law, value);
            *c = coefficients_to_c(&law);
            return Ok(());
        }
        let names: Vec<&str> = MATERIAL_PARAMS
            .iter()
            .map(|p| p.name)
            .chain(PAIR_PARAMS.iter().map(|p| p.name))
            .collect();
        Err(invalid(format!(
            "'{name}' is not a parameter of the mcdem law (parameters: {})",
            names.join(" ")
        )))
    })
}

/// The number of settings; see `cpp/mcdem.h`.
#[no_mangle]
pub extern "C" fn mcdem_setting_count() -> i32 {
    SETTINGS.len() as i32
}

/// Describe one setting; see `cpp/mcdem.h`.
///
/// # Safety
/// `info` is NULL or points to writable memory for one `mcdem_setting_info`.
#[no_mangle]
pub unsafe extern "C" fn mcdem_setting_describe(
    index: i32,
    info: *mut b::mcdem_setting_info,
) -> Status {
    describe(info, index, |k| {
        let (row, strings) = (SETTINGS.get(k)?, &c_table().settings[k]);
        let kind = match row.values {
            Values::Choice(_) => b::mcdem_setting_kind::MCDEM_SETTING_CHOICE,
            Values::OnOff => b::mcdem_setting_kind::MCDEM_SETTING_ON_OFF,
            Values::Number { .. } => b::mcdem_setting_kind::MCDEM_SETTING_NUMBER,
        };
        Some(b::mcdem_setting_info {
            name: strings[0].as_ptr(),
            field: strings[1].as_ptr(),
            values: strings[2].as_ptr(),
            default_value: strings[3].as_ptr(),
            description: strings[4].as_ptr(),
            kind: kind as i32,
            models: i32::from(row.models),
            by_model: i32::from(row.given == crate::law::table::Given::Model),
            plugin: i32::from(row.plugin),
            option: i32::from(matches!(row.target, Target::Option { .. })),
        })
    })
}

/// The name of a setting's value; see `cpp/mcdem.h`.
#[no_mangle]
pub extern "C" fn mcdem_setting_value_name(index: i32, code: i32) -> *const c_char {
    usize::try_from(index)
        .ok()
        .and_then(|k| c_table().values.get(k))
        .and_then(|v| v.iter().find(|(c, _)| i32::from(*c) == code))
        .map_or(std::ptr::null(), |(_, name)| name.as_ptr())
}

/// The setting `name`, or the error listing the settings.
fn find(name: &str) -> Result<&'static crate::law::table::Setting, (Status, String)> {
    setting(name).ok_or_else(|| {
        let names: Vec<&str> = SETTINGS.iter().map(|s| s.name).collect();
        invalid(format!(
            "'{name}' is not a setting of the mcdem law (settings: {})",
            names.join(" ")
        ))
    })
}

/// The setting `name` and the deck's `value` of it, as the call `who` was given them.
///
/// # Safety
/// `name`, `value` are NULL or NUL-terminated.
unsafe fn setting_value<'a>(
    name: *const c_char,
    value: *const c_char,
    who: &str,
) -> Result<(&'static crate::law::table::Setting, &'a str), (Status, String)> {
    Ok((find(text(name, who)?)?, text(value, who)?))
}

/// Check a deck's value of a setting; see `cpp/mcdem.h`.
///
/// # Safety
/// `name`, `value` are NULL or NUL-terminated; `message` has room for `message_len` bytes.
#[no_mangle]
pub unsafe extern "C" fn mcdem_setting_check(
    name: *const c_char,
    value: *const c_char,
    message: *mut c_char,
    message_len: usize,
) -> Status {
    guarded(message, message_len, || {
        let (row, value) = setting_value(name, value, "mcdem_setting_check")?;
        row.parse(value).map_err(|e| invalid(e.to_string()))?;
        Ok(())
    })
}

/// Set one option by name from the deck's value; see `cpp/mcdem.h`.
///
/// # Safety
/// `options` is NULL or valid; `name`, `value` NULL or NUL-terminated; `message` has room for
/// `message_len` bytes.
#[no_mangle]
pub unsafe extern "C" fn mcdem_option_set(
    options: *mut b::mcdem_options,
    name: *const c_char,
    value: *const c_char,
    message: *mut c_char,
    message_len: usize,
) -> Status {
    guarded(message, message_len, || {
        let (row, value) = setting_value(name, value, "mcdem_option_set")?;
        let c = options
            .as_mut()
            .ok_or_else(|| null_pointer("mcdem_option_set: NULL options".into()))?;
        let mut o = options_from_c(c)?;
        row.apply(&mut o, value)
            .map_err(|e| invalid(e.to_string()))?;
        *c = options_to_c(&o);
        Ok(())
    })
}

/// The law's option line; see `cpp/mcdem.h`.
///
/// # Safety
/// `options` is NULL or valid; `text` has room for `text_len` bytes.
#[no_mangle]
pub unsafe extern "C" fn mcdem_options_describe(
    options: *const b::mcdem_options,
    text: *mut c_char,
    text_len: usize,
) -> Status {
    guarded(text, text_len, || {
        let o = options
            .as_ref()
            .ok_or_else(|| null_pointer("mcdem_options_describe: NULL options".into()))?;
        let line = options_from_c(o)?.describe();
        write_message(text, text_len, &line);
        Ok(())
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The header declares the fields of `mcdem_options` in the order of the table's rows.
    #[test]
    fn the_options_struct_has_the_table_order() {
        macro_rules! at {
            ($($field:ident),+) => {$(
                let k = SETTINGS.iter().position(|s| s.field == stringify!($field)).unwrap();
                assert_eq!(std::mem::offset_of!(b::mcdem_options, $field), 4 * k, stringify!($field));
            )+};
        }
        at!(
            exponent,
            k2_mode,
            reset,
            pressure,
            mc_wall,
            cdt_force,
            tangential,
            rolling,
            tangential_damping,
            limit_force,
            torsion_torque,
            clamp_pressure,
            mc_area,
            mc_combine,
            mc_volume
        );
    }

    #[test]
    fn a_bad_code_names_the_field_and_the_codes() {
        let mut c = options_to_c(&Options::default());
        c.reset = 7;
        let (_, e) = options_from_c(&c).unwrap_err();
        assert_eq!(
            e,
            "option reset = 7 is out of range: allowed 0 (liggghts), 1 (self_consistent), 2 (liggghts_linear_bug)"
        );
        c.reset = 0;
        c.limit_force = 2;
        let (_, e) = options_from_c(&c).unwrap_err();
        assert!(e.ends_with("allowed 1 (on), 0 (off)"), "{e}");
    }
}
