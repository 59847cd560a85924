//! Berkeley SoftFloat 3 as the oracle for the binary32 units.
//!
//! SoftFloat implements IEEE 754 with gradual underflow. The project's
//! flush-to-zero rules are applied around it, the same way the RTL applies
//! them (see [`crate::fp32`]):
//! - inputs: zero-exponent encodings become signed zeros before the call;
//! - outputs: SoftFloat runs with tininess detected *after* rounding, so its
//!   underflow flag means "the result rounded to 24 bits with an unbounded
//!   exponent is below 2^-126, and inexact". Such a result, or any subnormal
//!   result (tiny and exact), becomes a signed zero with UF;
//! - NaN results compare by class: the RTL must produce [`fp32::QNAN`].
//!
//! SoftFloat's state (rounding mode, flags) is thread-local, so this module
//! is safe to use from parallel tests.

use crate::fp32::{self, Flags};
use softfloat_sys as sf;

/// Runs one SoftFloat call under the project's rounding mode and tininess
/// rule with the flags cleared, and applies the output rules to its result.
fn call(op: impl FnOnce() -> sf::float32_t) -> (u32, Flags) {
    // SAFETY: the SoftFloat entry points are pure functions of their
    // arguments and of thread-local state, which is set right here.
    let (r, raw) = unsafe {
        sf::softfloat_roundingMode_write_helper(sf::softfloat_round_near_even);
        sf::softfloat_detectTininess_write_helper(sf::softfloat_tininess_afterRounding);
        sf::softfloat_exceptionFlags_write_helper(0);
        let r = op();
        (r.v, sf::softfloat_exceptionFlags_read_helper())
    };
    project(r, raw)
}

/// An input after the flush-to-zero rule, as SoftFloat takes it.
fn arg(x: u32) -> sf::float32_t {
    sf::float32_t { v: fp32::ftz(x) }
}

fn run(
    op: unsafe extern "C" fn(sf::float32_t, sf::float32_t) -> sf::float32_t,
    a: u32,
    b: u32,
) -> (u32, Flags) {
    // SAFETY: see `call`.
    call(|| unsafe { op(arg(a), arg(b)) })
}

/// SoftFloat `a * b + c` (`f32_mulAdd`, one rounding) under the project's
/// FTZ rules.
pub fn fma(a: u32, b: u32, c: u32) -> (u32, Flags) {
    // SAFETY: see `call`.
    call(|| unsafe { sf::f32_mulAdd(arg(a), arg(b), arg(c)) })
}

/// A SoftFloat result and its raw flags under the project's output rules.
fn project(r: u32, raw: u8) -> (u32, Flags) {
    let mut flags = Flags::NONE;
    if raw & (sf::softfloat_flag_invalid) != 0 {
        flags |= Flags::NV;
    }
    if raw & (sf::softfloat_flag_infinite) != 0 {
        flags |= Flags::DZ;
    }
    if raw & (sf::softfloat_flag_overflow) != 0 {
        flags |= Flags::OF;
    }
    if fp32::is_nan(r) {
        return (fp32::QNAN, flags);
    }
    if raw & (sf::softfloat_flag_underflow) != 0 || fp32::is_subnormal(r) {
        return (r & 0x8000_0000, flags | Flags::UF);
    }
    (r, flags)
}

/// SoftFloat `a + b` under the project's FTZ rules.
pub fn add(a: u32, b: u32) -> (u32, Flags) {
    run(sf::f32_add, a, b)
}

/// SoftFloat `a - b` under the project's FTZ rules.
pub fn sub(a: u32, b: u32) -> (u32, Flags) {
    run(sf::f32_sub, a, b)
}

/// SoftFloat `a * b` under the project's FTZ rules.
pub fn mul(a: u32, b: u32) -> (u32, Flags) {
    run(sf::f32_mul, a, b)
}

/// SoftFloat `a / b` under the project's FTZ rules.
pub fn div(a: u32, b: u32) -> (u32, Flags) {
    run(sf::f32_div, a, b)
}
