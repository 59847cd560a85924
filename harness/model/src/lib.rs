#![warn(missing_docs)]
//! Pure-Rust models of the iVisNav rate-estimation core.
//!
//! Nothing in this crate depends on Verilator. It owns:
//! - [`bench`]: a data set through a core, checked and evaluated;
//! - [`cases`]: random core cases (families, per-case seeds) and their checks
//!   against the model, the reference and the error bound;
//! - [`core_model`]: the bit-true model of the whole core (register image in,
//!   register image out);
//! - [`driver`]: the ARM-side driver ([`driver::Estimator`]) over any register bus;
//! - [`evaluate`]: bench-top figures (percent error, error/sigma, consistency);
//! - [`fp32`]: the bit-true model of the core's IEEE-754 binary32 units
//!   (round to nearest even, flush-to-zero, canonical NaN, sticky flags);
//! - [`fpe`]: the binary32 engine's programs, static schedule and ROM;
//! - [`fpvec`]: directed and random operand streams for the fp campaigns;
//! - [`fixed`]: the fixed-point formats and the fixed<->float converters;
//! - [`model_device`]: the bit-true core behind the register bus (no Verilator);
//! - [`quantize`]: the driver's power-of-two scaling and Q1.31 quantization;
//! - [`sensor`]: the iVisNav measurement model (beacons, H rows, y);
//! - [`reference`]: the double-precision weighted least-squares reference;
//! - [`regs`]: the register map of the core (addresses, fields);
//! - [`rtl_gen`]: the Verilog generated from this crate (ROM, ROM fields,
//!   engine layout, register map): the one source of what RTL and Rust share;
//! - [`csvio`]: readers and writers for the documented CSV formats;
//! - [`benchtop`]: the bench-top geometry, manoeuvre and data-set generator;
//! - [`bus`]: the [`bus::RegisterBus`] trait the driver talks through;
//! - [`generators`]: random problem families for proptest and fuzzing;
//! - [`softfloat_ref`]: Berkeley SoftFloat with the same flush-to-zero rules,
//!   the oracle the fp units and [`fp32`] are checked against;
//! - [`stats`]: consistency statistics (3-sigma fraction, NEES);
//! - [`tri`]: the upper-triangle layout of the 6x6 symmetric matrices.

pub mod bench;
pub mod benchtop;
pub mod bus;
pub mod cases;
pub mod core_model;
pub mod csvio;
pub mod driver;
pub mod evaluate;
pub mod fixed;
pub mod fp32;
pub mod fpe;
pub mod fpvec;
pub mod generators;
pub mod model_device;
pub mod quantize;
pub mod reference;
pub mod regs;
pub mod rtl_gen;
pub mod sensor;
pub mod softfloat_ref;
pub mod stats;
pub mod tri;
