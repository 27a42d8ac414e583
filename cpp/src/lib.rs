//! Declarations of the C++ client functions in `abi_test.cpp` (compiled by build.rs). Linking
//! this crate also links the `mcdem` library that implements the ABI.

use std::ffi::c_char;

extern "C" {
    pub fn mcdem_cpp_defaults_ok() -> i32;
    pub fn mcdem_cpp_invalid_restitution(buffer: *mut c_char, len: usize) -> i32;
    pub fn mcdem_cpp_t3_path(
        overlaps: *const f64,
        n: i32,
        forces: *mut f64,
        branches: *mut i32,
        max_overlaps: *mut f64,
        buffer: *mut c_char,
        len: usize,
    ) -> i32;
    pub fn mcdem_cpp_t11(
        values: *mut f64,
        slip_step: *mut i32,
        buffer: *mut c_char,
        len: usize,
    ) -> i32;
    pub fn mcdem_cpp_epsd2(
        steps: i32,
        w: f64,
        stored: *mut f64,
        torque_i: *mut f64,
        torque_j: *mut f64,
        buffer: *mut c_char,
        len: usize,
    ) -> i32;
    pub fn mcdem_cpp_wall_force(overlap: f64) -> f64;
    pub fn mcdem_cpp_overlap_error(buffer: *mut c_char, len: usize) -> i32;
    pub fn mcdem_cpp_history_layout() -> i32;
    #[allow(clippy::too_many_arguments)]
    pub fn mcdem_cpp_normal_path(
        overlaps: *const f64,
        n: i32,
        change: i32,
        probe_forces: *mut f64,
        forces: *mut f64,
        histories: *mut f64,
        buffer: *mut c_char,
        len: usize,
    ) -> i32;
    pub fn mcdem_cpp_normal_history_layout() -> i32;
    #[allow(clippy::too_many_arguments)]
    pub fn mcdem_cpp_gain_check(
        gain_sum: f64,
        radius: f64,
        particle: i64,
        step: i64,
        gain: *mut f64,
        ties: *mut i32,
        buffer: *mut c_char,
        len: usize,
    ) -> i32;
    #[allow(clippy::too_many_arguments)]
    pub fn mcdem_cpp_stability(
        overlap: f64,
        delta_max: f64,
        trace_i: f64,
        trace_j: f64,
        gain: f64,
        dt: f64,
        stiffness: *mut f64,
        ratio: *mut f64,
        buffer: *mut c_char,
        len: usize,
    ) -> i32;
    pub fn mcdem_cpp_settings(buffer: *mut c_char, len: usize) -> i32;
    pub fn mcdem_cpp_option_error(
        name: *const c_char,
        value: *const c_char,
        buffer: *mut c_char,
        len: usize,
    ) -> i32;
    pub fn mcdem_cpp_parameters_by_name(count: *mut i32, buffer: *mut c_char, len: usize) -> i32;
}

/// Call a client function with a message buffer of 512 bytes (given to `f` as `buffer, len`):
/// what it returned and the message it wrote.
pub fn with_message<T>(f: impl FnOnce(*mut c_char, usize) -> T) -> (T, String) {
    let mut buffer = [0u8; 512];
    let value = f(buffer.as_mut_ptr().cast(), buffer.len());
    (value, message(&buffer))
}

/// A message buffer's text up to its NUL.
pub fn message(buffer: &[u8]) -> String {
    let end = buffer.iter().position(|&b| b == 0).unwrap_or(buffer.len());
    String::from_utf8_lossy(&buffer[..end]).into_owned()
}
