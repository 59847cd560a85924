//! Pure-Rust models of the iVisNav rate-estimation core.
//!
//! Nothing in this crate depends on Verilator. It owns:
//! - [`fp32`]: the bit-true model of the core's IEEE-754 binary32 units
//!   (round to nearest even, flush-to-zero, canonical NaN, sticky flags);
//! - [`fpvec`]: directed and random operand streams for the fp campaigns;
//! - [`fixed`]: the fixed-point formats and the fixed<->float converters;
//! - [`sensor`]: the iVisNav measurement model (beacons, H rows, y);
//! - [`reference`]: the double-precision weighted least-squares reference;
//! - [`csvio`]: readers and writers for the documented CSV formats;
//! - [`benchtop`]: the bench-top geometry, manoeuvre and data-set generator;
//! - [`generators`]: random problem families for proptest and fuzzing;
//! - [`softfloat_ref`]: Berkeley SoftFloat with the same flush-to-zero rules,
//!   the oracle the fp units and [`fp32`] are checked against;
//! - [`stats`]: consistency statistics (3-sigma fraction, NEES).

pub mod benchtop;
pub mod csvio;
pub mod fixed;
pub mod fp32;
pub mod fpvec;
pub mod generators;
pub mod reference;
pub mod sensor;
pub mod softfloat_ref;
pub mod stats;
