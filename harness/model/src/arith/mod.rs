//! Arithmetic the whole crate builds on: the bit-true binary32 units, the
//! fixed-point formats and converters, the 6x6 triangle layout, and the
//! SoftFloat oracle.

pub mod fixed;
pub mod fp32;
pub mod softfloat_ref;
pub mod tri;
