//! The C ABI of the contact law (`cpp/mcdem.h`).
//!
//! The types come from the header through bindgen ([`bindings`], committed and checked by
//! `tests/bindings.rs`); the functions are implemented here. No panic crosses the boundary: every
//! entry point catches it and returns `MCDEM_ERR_INTERNAL` with a message.

/// The header's types and constants as bindgen generates them; their documentation is the
/// header's (`cpp/mcdem.h`), carried over where the header has a comment.
// Generated code: bindgen's names, and no doc comment where the header has none (the version
// constants, the status `MCDEM_OK`, opaque handles); the file is regenerated, not edited.
#[allow(
    non_camel_case_types,
    non_upper_case_globals,
    non_snake_case,
    dead_code,
    missing_docs
)]
#[allow(clippy::all)]
pub mod bindings;

use std::ffi::c_char;
use std::panic::{catch_unwind, AssertUnwindSafe};

use nalgebra::Vector3;

pub mod table;

use crate::law::multicontact::Stress;
use crate::law::{
    ContactHistory, ContactInput, NormalInput, Options, PairKind, PairLaw, RadiusConstants,
    VolumeMode,
};
use bindings as b;
pub use table::{coefficients_from_c, material_from_c, options_from_c, options_to_c};

type Status = b::mcdem_status::Type;

/// Copy `text` into the caller's buffer (NUL-terminated, truncated to fit).
fn write_message(buffer: *mut c_char, len: usize, text: &str) {
    if buffer.is_null() || len == 0 {
        return;
    }
    let bytes = text.as_bytes();
    let n = bytes.len().min(len - 1);
    // SAFETY: the caller promises `buffer` has room for `len` bytes.
    unsafe {
        std::ptr::copy_nonoverlapping(bytes.as_ptr(), buffer as *mut u8, n);
        *buffer.add(n) = 0;
    }
}

/// Run `f`, turning a panic into `MCDEM_ERR_INTERNAL` and an error into its status and message.
fn guarded(
    message: *mut c_char,
    message_len: usize,
    f: impl FnOnce() -> Result<(), (Status, String)>,
) -> Status {
    match catch_unwind(AssertUnwindSafe(f)) {
        Ok(Ok(())) => b::mcdem_status::MCDEM_OK,
        Ok(Err((status, text))) => {
            write_message(message, message_len, &text);
            status
        }
        Err(_) => {
            write_message(
                message,
                message_len,
                "mcdem: internal error (panic in the contact law)",
            );
            b::mcdem_status::MCDEM_ERR_INTERNAL
        }
    }
}

fn invalid(text: String) -> (Status, String) {
    (b::mcdem_status::MCDEM_ERR_INVALID_PARAMETER, text)
}

fn null_pointer(text: String) -> (Status, String) {
    (b::mcdem_status::MCDEM_ERR_NULL_POINTER, text)
}

/// The volume mode of its C code (the row `mc_volume` of the law's table).
fn volume_mode(value: i32) -> Result<VolumeMode, (Status, String)> {
    let mut c = options_to_c(&Options::default());
    c.mc_volume = value;
    Ok(options_from_c(&c)?.mc_volume)
}

/// Run `f` with the volume mode of the C code `mode`: `MCDEM_OK`, or the status of a bad code.
fn with_volume_mode(mode: i32, f: impl FnOnce(VolumeMode)) -> Status {
    match volume_mode(mode) {
        Ok(m) => {
            f(m);
            b::mcdem_status::MCDEM_OK
        }
        Err((status, _)) => status,
    }
}

/// Fill `options` with the defaults of the decisions table.
///
/// # Safety
/// `options` must be NULL or point to writable memory for one `mcdem_options`.
#[no_mangle]
pub unsafe extern "C" fn mcdem_options_default(options: *mut b::mcdem_options) {
    if let Some(o) = options.as_mut() {
        *o = options_to_c(&Options::default());
    }
}

/// Create a validated pair law; see `cpp/mcdem.h`.
///
/// # Safety
/// Pointers must be NULL or valid; `message` must have room for `message_len` bytes.
#[no_mangle]
pub unsafe extern "C" fn mcdem_law_new(
    material_i: *const b::mcdem_material,
    material_j: *const b::mcdem_material,
    coefficients: *const b::mcdem_pair_coefficients,
    options: *const b::mcdem_options,
    is_wall: i32,
    out: *mut *mut b::mcdem_law,
    message: *mut c_char,
    message_len: usize,
) -> Status {
    guarded(message, message_len, || {
        let null = || null_pointer("mcdem_law_new: NULL argument".into());
        let (mi, mj, c, o) = (
            material_i.as_ref().ok_or_else(null)?,
            material_j.as_ref().ok_or_else(null)?,
            coefficients.as_ref().ok_or_else(null)?,
            options.as_ref().ok_or_else(null)?,
        );
        if out.is_null() {
            return Err(null());
        }
        let options = options_from_c(o)?;
        let coefficients = coefficients_from_c(c);
        let kind = match is_wall {
            0 => PairKind::Particle,
            1 => PairKind::Wall,
            v => return Err(invalid(format!("is_wall = {v}: allowed 0 or 1"))),
        };
        let law = PairLaw::new(
            &material_from_c(mi),
            &material_from_c(mj),
            &coefficients,
            &options,
            kind,
        )
        .map_err(|e| invalid(e.to_string()))?;
        *out = Box::into_raw(Box::new(law)) as *mut b::mcdem_law;
        Ok(())
    })
}

/// Free a law created by `mcdem_law_new`.
///
/// # Safety
/// `law` must be NULL or a pointer returned by `mcdem_law_new`, not freed before.
#[no_mangle]
pub unsafe extern "C" fn mcdem_law_free(law: *mut b::mcdem_law) {
    if !law.is_null() {
        drop(Box::from_raw(law as *mut PairLaw));
    }
}

fn v3(a: &[f64; 3]) -> Vector3<f64> {
    Vector3::new(a[0], a[1], a[2])
}

/// Evaluate one contact; see `cpp/mcdem.h`.
///
/// # Safety
/// Pointers must be NULL or valid; `stress_i`/`stress_j` in the input must be NULL or point to
/// six doubles; `message` must have room for `message_len` bytes.
#[no_mangle]
pub unsafe extern "C" fn mcdem_contact_evaluate(
    law: *const b::mcdem_law,
    input: *const b::mcdem_contact_input,
    history: *mut b::mcdem_history,
    output: *mut b::mcdem_contact_output,
    message: *mut c_char,
    message_len: usize,
) -> Status {
    guarded(message, message_len, || {
        let null = || null_pointer("mcdem_contact_evaluate: NULL argument".into());
        let law = (law as *const PairLaw).as_ref().ok_or_else(null)?;
        let inp = input.as_ref().ok_or_else(null)?;
        let hist = (history as *mut ContactHistory).as_mut().ok_or_else(null)?;
        let out = output.as_mut().ok_or_else(null)?;
        let stress = if inp.stress_i.is_null() {
            None
        } else {
            let si = &*(inp.stress_i as *const [f64; 6]);
            let sj = if inp.stress_j.is_null() {
                si
            } else {
                &*(inp.stress_j as *const [f64; 6])
            };
            Some((si, sj))
        };
        let input = ContactInput {
            normal: v3(&inp.normal),
            overlap: inp.overlap,
            radius_i: inp.radius_i,
            radius_j: inp.radius_j,
            mass_i: inp.mass_i,
            mass_j: inp.mass_j,
            velocity_i: v3(&inp.velocity_i),
            velocity_j: v3(&inp.velocity_j),
            omega_i: v3(&inp.omega_i),
            omega_j: v3(&inp.omega_j),
            trace_i: inp.trace_i,
            trace_j: inp.trace_j,
            stress,
            dt: inp.dt,
            update_history: inp.update_history != 0,
        };
        let r = law
            .evaluate(&input, hist)
            .map_err(|e| (b::mcdem_status::MCDEM_ERR_NUMERICAL, e.message))?;
        *out = b::mcdem_contact_output {
            fn_: r.normal_force,
            fn_elastic: r.elastic_normal_force,
            f_hysteretic: r.hysteretic_force,
            f_multicontact: r.multicontact_force,
            f_damping: r.damping_force,
            kn: r.kn,
            kt: r.kt,
            gamman: r.gamman,
            gammat: r.gammat,
            sn: r.sn,
            unloading_coefficient: r.unloading_coefficient,
            delta_max: r.max_overlap,
            force_i: r.force_i.into(),
            tangential_force: r.tangential_force.into(),
            torque_i: r.torque_i.into(),
            torque_j: r.torque_j.into(),
            stress_i: r.stress_i,
            stress_j: r.stress_j,
            gain_i: r.gain_i,
            gain_j: r.gain_j,
            branch: r.branch as i32,
            sliding: r.sliding as i32,
        };
        Ok(())
    })
}

/// Evaluate the normal part of one contact; see `cpp/mcdem.h`.
///
/// # Safety
/// Pointers must be NULL or valid; `message` must have room for `message_len` bytes.
#[no_mangle]
#[allow(clippy::too_many_arguments)]
pub unsafe extern "C" fn mcdem_normal_evaluate(
    law: *const b::mcdem_law,
    overlap: f64,
    radius_i: f64,
    radius_j: f64,
    mass_i: f64,
    mass_j: f64,
    normal_velocity: f64,
    trace_i: f64,
    trace_j: f64,
    update_history: i32,
    history: *mut b::mcdem_normal_history,
    output: *mut b::mcdem_normal_output,
    message: *mut c_char,
    message_len: usize,
) -> Status {
    // Called once per contact and step by the plugin: the inputs come in registers (an input
    // struct cost the plugin 6 % of its loop time, the stores and loads being on the force's
    // critical path), no `Result` of strings on the path that succeeds (errors and panics are
    // reported from cold functions), and the NULL tests as the smallest address (`is_null` in a
    // condition became vector code of twice the instructions).
    let least = [history as usize, output as usize]
        .into_iter()
        .fold(law as usize, usize::min);
    if least == 0 {
        return fail(
            message,
            message_len,
            b::mcdem_status::MCDEM_ERR_NULL_POINTER,
            "mcdem_normal_evaluate: NULL argument",
        );
    }
    let normal = NormalInput {
        overlap,
        radius_i,
        radius_j,
        normal_velocity,
        trace_i,
        trace_j,
        stress: None,
        normal: Vector3::zeros(),
    };
    normal_evaluate_checked::<false>(
        &*(law as *const PairLaw),
        &normal,
        mass_i,
        mass_j,
        update_history,
        &mut *history,
        output,
        message,
        message_len,
    )
}

/// Evaluate the normal part of one contact with the stress tensors (lateral pressure); see
/// `cpp/mcdem.h`.
///
/// # Safety
/// Pointers must be NULL or valid (`normal` 3, `stress_i`, `stress_j` 6 doubles; `stress_j` may
/// be NULL for walls); `message` must have room for `message_len` bytes.
#[no_mangle]
#[allow(clippy::too_many_arguments)]
pub unsafe extern "C" fn mcdem_normal_evaluate_tensor(
    law: *const b::mcdem_law,
    overlap: f64,
    radius_i: f64,
    radius_j: f64,
    mass_i: f64,
    mass_j: f64,
    normal_velocity: f64,
    trace_i: f64,
    trace_j: f64,
    normal: *const f64,
    stress_i: *const f64,
    stress_j: *const f64,
    update_history: i32,
    history: *mut b::mcdem_normal_history,
    output: *mut b::mcdem_normal_output,
    message: *mut c_char,
    message_len: usize,
) -> Status {
    if law.is_null()
        || history.is_null()
        || output.is_null()
        || normal.is_null()
        || stress_i.is_null()
    {
        return fail(
            message,
            message_len,
            b::mcdem_status::MCDEM_ERR_NULL_POINTER,
            "mcdem_normal_evaluate_tensor: NULL argument",
        );
    }
    let law = &*(law as *const PairLaw);
    let n = std::slice::from_raw_parts(normal, 3);
    let si: Stress = std::slice::from_raw_parts(stress_i, 6)
        .try_into()
        .expect("six components");
    let sj: Stress = if law.kind == PairKind::Wall || stress_j.is_null() {
        si
    } else {
        std::slice::from_raw_parts(stress_j, 6)
            .try_into()
            .expect("six components")
    };
    let input = NormalInput {
        overlap,
        radius_i,
        radius_j,
        normal_velocity,
        trace_i,
        trace_j,
        stress: Some((&si, &sj)),
        normal: Vector3::new(n[0], n[1], n[2]),
    };
    normal_evaluate_checked::<true>(
        law,
        &input,
        mass_i,
        mass_j,
        update_history,
        &mut *history,
        output,
        message,
        message_len,
    )
}

/// The rest of [`mcdem_normal_evaluate`] and [`mcdem_normal_evaluate_tensor`] once their
/// pointers are checked: the law's normal part with the contact's stored radius constants, the
/// history advanced when `update_history`, the output written, and a status. `TENSOR` tells
/// the callers apart: each gets its own instance (and its own closure), so that the law is
/// inlined into each entry point and the input stays in registers (one shared instance was
/// called out of line, through memory).
///
/// # Safety
/// `output` must point to writable memory for one output; `message` as for the callers.
#[inline(always)]
#[allow(clippy::too_many_arguments)]
unsafe fn normal_evaluate_checked<const TENSOR: bool>(
    law: &PairLaw,
    input: &NormalInput,
    mass_i: f64,
    mass_j: f64,
    update_history: i32,
    h: &mut b::mcdem_normal_history,
    output: *mut b::mcdem_normal_output,
    message: *mut c_char,
    message_len: usize,
) -> Status {
    let cached = RadiusConstants {
        radius_sum: h.radius_sum,
        radius_product: h.radius_product,
        effective_radius: h.effective_radius,
        sqrt_effective_radius: h.sqrt_effective_radius,
        unloading_slope: h.unloading_slope,
    };
    // Everything happens inside the closure, which hands back only a status: its result is
    // passed through memory by `catch_unwind`, and the law's output would be too.
    let evaluated = catch_unwind(AssertUnwindSafe(|| {
        match law.evaluate_normal_cached(input, mass_i, mass_j, h.delta_max, &cached) {
            Ok((r, fresh)) => {
                if update_history != 0 {
                    h.delta_max = r.max_overlap;
                    if let Some(f) = fresh {
                        store_radius_constants(h, &f);
                    }
                }
                *output = b::mcdem_normal_output {
                    fn_: r.normal_force,
                    fn_elastic: r.elastic_normal_force,
                    kn: r.kn,
                    kt: r.kt,
                    gamman: r.gamman,
                    gammat: r.gammat,
                    stress_i: r.stress_i,
                    stress_j: r.stress_j,
                    gain_i: r.gain_i,
                    gain_j: r.gain_j,
                    branch: r.branch as i32,
                };
                b::mcdem_status::MCDEM_OK
            }
            Err(e) => fail(
                message,
                message_len,
                b::mcdem_status::MCDEM_ERR_NUMERICAL,
                &e.message,
            ),
        }
    }));
    evaluated.unwrap_or_else(|_| {
        fail(
            message,
            message_len,
            b::mcdem_status::MCDEM_ERR_INTERNAL,
            "mcdem: internal error (panic in the contact law)",
        )
    })
}

/// A contact's first evaluation (or one after a radius changed): keep its radius constants.
#[cold]
#[inline(never)]
fn store_radius_constants(h: &mut b::mcdem_normal_history, r: &RadiusConstants) {
    h.radius_sum = r.radius_sum;
    h.radius_product = r.radius_product;
    h.effective_radius = r.effective_radius;
    h.sqrt_effective_radius = r.sqrt_effective_radius;
    h.unloading_slope = r.unloading_slope;
}

/// Report an error of a hot entry point: message into the caller's buffer, status returned.
#[cold]
#[inline(never)]
fn fail(message: *mut c_char, message_len: usize, status: Status, text: &str) -> Status {
    write_message(message, message_len, text);
    status
}

/// Run a check that returns its verdict's code (OK 0, WARN 1, STOP 2, as `mcdem_gain_verdict`
/// and `mcdem_stability_verdict`) and, unless OK, the message for `message`; a panic is a STOP
/// with an internal-error message naming the `check`.
fn verdict_check(
    message: *mut c_char,
    message_len: usize,
    check: &str,
    f: impl FnOnce() -> (u32, Option<String>),
) -> i32 {
    const STOP: u32 = b::mcdem_gain_verdict::MCDEM_GAIN_STOP;
    const _: () = assert!(STOP == b::mcdem_stability_verdict::MCDEM_STABILITY_STOP);
    let (code, text) = catch_unwind(AssertUnwindSafe(f)).unwrap_or_else(|_| {
        let text = format!("mcdem: internal error (panic in the {check} check)");
        (STOP, Some(text))
    });
    if let Some(text) = text {
        write_message(message, message_len, &text);
    }
    code as i32
}

/// 4/3 π R³.
#[no_mangle]
pub extern "C" fn mcdem_particle_volume(radius: f64) -> f64 {
    crate::law::stress::particle_volume(radius)
}

/// T_i = S_i / V_i (`law::stress::particle_stress`).
#[no_mangle]
pub extern "C" fn mcdem_particle_stress(sum: f64, volume: f64) -> f64 {
    crate::law::stress::particle_stress(sum, volume)
}

/// g_i from the sum of a particle's gain numerators (`law::gain::particle_gain`).
#[no_mangle]
pub extern "C" fn mcdem_particle_gain(gain_sum: f64, radius: f64) -> f64 {
    crate::law::gain::particle_gain(gain_sum, radius)
}

/// g_i with the particle's stress volume (`law::gain::particle_gain_with_volume`).
#[no_mangle]
pub extern "C" fn mcdem_particle_gain_volume(gain_sum: f64, volume: f64) -> f64 {
    crate::law::gain::particle_gain_with_volume(gain_sum, volume)
}

/// 1 if `gain` ties with the largest gain `max` (`law::gain::gain_ties`).
#[no_mangle]
pub extern "C" fn mcdem_gain_ties(gain: f64, max: f64) -> i32 {
    i32::from(crate::law::gain::gain_ties(gain, max))
}

/// The verdict on the largest gain and its message (`law::gain::gain_verdict`, `gain_message`).
///
/// # Safety
/// `message` is NULL or points to `message_len` writable bytes.
#[no_mangle]
pub unsafe extern "C" fn mcdem_gain_check(
    gain: f64,
    particle: i64,
    step: i64,
    message: *mut c_char,
    message_len: usize,
) -> i32 {
    use crate::law::gain::{gain_message, gain_verdict, GainVerdict};
    verdict_check(message, message_len, "gain", || {
        let verdict = gain_verdict(gain);
        let text = (verdict != GainVerdict::Ok).then(|| {
            gain_message(
                verdict,
                gain,
                u64::try_from(particle).unwrap_or(0),
                u64::try_from(step).unwrap_or(0),
            )
        });
        let code = match verdict {
            GainVerdict::Ok => b::mcdem_gain_verdict::MCDEM_GAIN_OK,
            GainVerdict::Warn => b::mcdem_gain_verdict::MCDEM_GAIN_WARN,
            GainVerdict::Stop => b::mcdem_gain_verdict::MCDEM_GAIN_STOP,
        };
        (code, text)
    })
}

/// The report line of the gain (`law::gain::gain_report`).
///
/// # Safety
/// `message` is NULL or points to `message_len` writable bytes.
#[no_mangle]
pub unsafe extern "C" fn mcdem_gain_report(
    max: f64,
    particle: i64,
    mean: f64,
    message: *mut c_char,
    message_len: usize,
) {
    let _ = catch_unwind(AssertUnwindSafe(|| {
        let particle = u64::try_from(particle).unwrap_or(0);
        let text = crate::law::gain::gain_report(max, particle, mean);
        write_message(message, message_len, &text);
    }));
}

/// A contact's stiffness for the time step (`PairLaw::contact_stiffness`).
///
/// # Safety
/// `law` is NULL or a law from `mcdem_law_new`.
#[no_mangle]
pub unsafe extern "C" fn mcdem_contact_stiffness(
    law: *const b::mcdem_law,
    overlap: f64,
    radius_i: f64,
    radius_j: f64,
    delta_max: f64,
    trace_i: f64,
    trace_j: f64,
) -> f64 {
    if law.is_null() {
        return f64::NAN;
    }
    // SAFETY: a non-null law comes from mcdem_law_new.
    let law = unsafe { &*(law as *const PairLaw) };
    catch_unwind(AssertUnwindSafe(|| {
        law.contact_stiffness(radius_i, radius_j, overlap, delta_max, trace_i, trace_j)
    }))
    .unwrap_or(f64::NAN)
}

/// K_i from the summed contact stiffnesses and the gain (`law::timestep::particle_stiffness`).
#[no_mangle]
pub extern "C" fn mcdem_particle_stiffness(stiffness_sum: f64, gain: f64) -> f64 {
    crate::law::timestep::particle_stiffness(stiffness_sum, gain)
}

/// The Rayleigh time step of one particle (`law::timestep::rayleigh_timestep`), s; NaN when a
/// material value is out of its range.
#[no_mangle]
pub extern "C" fn mcdem_rayleigh_timestep(
    radius: f64,
    density: f64,
    youngs_modulus: f64,
    poissons_ratio: f64,
) -> f64 {
    let material = crate::law::Material {
        youngs_modulus,
        poissons_ratio,
    };
    if material.validate().is_err() || !(radius > 0.0 && density > 0.0) {
        return f64::NAN;
    }
    crate::law::timestep::rayleigh_timestep(radius, density, &material)
}

/// 1 when the time step `dt` is refused against the smallest Rayleigh time step `rayleigh`
/// (`law::timestep::rayleigh_refusal`), with the message written into `message`; else 0.
///
/// # Safety
/// `message` is NULL or points to `message_len` writable bytes.
#[no_mangle]
pub unsafe extern "C" fn mcdem_rayleigh_check(
    dt: f64,
    rayleigh: f64,
    message: *mut c_char,
    message_len: usize,
) -> i32 {
    catch_unwind(AssertUnwindSafe(
        || match crate::law::timestep::rayleigh_refusal(dt, rayleigh) {
            Some(text) => {
                write_message(message, message_len, &text);
                1
            }
            None => 0,
        },
    ))
    .unwrap_or(0)
}

/// C from Δt and ω²_max (`law::timestep::stability_ratio`).
#[no_mangle]
pub extern "C" fn mcdem_stability_ratio(dt: f64, omega_sq_max: f64) -> f64 {
    crate::law::timestep::stability_ratio(dt, omega_sq_max)
}

/// The verdict on C and its message (`law::timestep::stability_verdict`, `stability_message`).
///
/// # Safety
/// `message` is NULL or points to `message_len` writable bytes.
#[no_mangle]
#[allow(clippy::too_many_arguments)]
pub unsafe extern "C" fn mcdem_stability_check(
    ratio: f64,
    start: f64,
    dt: f64,
    step: i64,
    particle: i64,
    partner: i64,
    message: *mut c_char,
    message_len: usize,
) -> i32 {
    use crate::law::timestep::{stability_message, stability_verdict, StabilityVerdict};
    verdict_check(message, message_len, "stability", || {
        let verdict = stability_verdict(ratio, start);
        let text = (verdict != StabilityVerdict::Ok).then(|| {
            stability_message(
                verdict,
                ratio,
                start,
                dt,
                u64::try_from(step).unwrap_or(0),
                u64::try_from(particle).unwrap_or(0),
                u64::try_from(partner).ok(),
            )
        });
        let code = match verdict {
            StabilityVerdict::Ok => b::mcdem_stability_verdict::MCDEM_STABILITY_OK,
            StabilityVerdict::Warn => b::mcdem_stability_verdict::MCDEM_STABILITY_WARN,
            StabilityVerdict::Stop => b::mcdem_stability_verdict::MCDEM_STABILITY_STOP,
        };
        (code, text)
    })
}

/// One contact's volume-sum terms; see `cpp/mcdem.h`.
///
/// # Safety
/// `terms` must be NULL or point to two writable doubles.
#[no_mangle]
pub unsafe extern "C" fn mcdem_volume_terms(
    mode: i32,
    radius_i: f64,
    radius_j: f64,
    overlap: f64,
    is_wall: i32,
    terms: *mut f64,
) -> Status {
    let Some(out) = (terms as *mut [f64; 2]).as_mut() else {
        return b::mcdem_status::MCDEM_ERR_NULL_POINTER;
    };
    with_volume_mode(mode, |m| {
        *out = crate::law::stress::volume_terms(m, radius_i, radius_j, overlap, is_wall != 0);
    })
}

/// The stress volume of a particle from its volume sums; see `cpp/mcdem.h`.
///
/// # Safety
/// `sums` must be NULL or point to two doubles, `volume` to one writable double.
#[no_mangle]
pub unsafe extern "C" fn mcdem_stress_volume(
    mode: i32,
    radius: f64,
    sums: *const f64,
    volume: *mut f64,
) -> Status {
    let (Some(s), Some(v)) = ((sums as *const [f64; 2]).as_ref(), volume.as_mut()) else {
        return b::mcdem_status::MCDEM_ERR_NULL_POINTER;
    };
    with_volume_mode(mode, |m| {
        *v = crate::law::stress::stress_volume(m, radius, *s)
    })
}

/// One contact's term in V_i·σ_i; see `cpp/mcdem.h`.
///
/// # Safety
/// `normal` must point to three doubles and `out` to six writable ones (NULL: nothing happens).
#[no_mangle]
pub unsafe extern "C" fn mcdem_stress_tensor_contribution(
    stress: f64,
    normal: *const f64,
    out: *mut f64,
) {
    if let (Some(n), Some(o)) = (
        (normal as *const [f64; 3]).as_ref(),
        (out as *mut [f64; 6]).as_mut(),
    ) {
        *o = crate::law::stress::tensor_contribution(stress, &Vector3::new(n[0], n[1], n[2]));
    }
}
