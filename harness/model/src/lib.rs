#![warn(missing_docs)]
//! Pure-Rust models of the iVisNav rate-estimation core.
//!
//! Nothing in this crate depends on Verilator. It is built in layers, each
//! a folder that imports only the layers above it in this list:
//! - [`arith`]: [`fp32`] (the bit-true binary32 units: round to nearest
//!   even, flush-to-zero, canonical NaN, sticky flags), [`fixed`] (the
//!   fixed-point formats and converters), [`tri`] (the 6x6 triangle layout)
//!   and [`softfloat_ref`] (Berkeley SoftFloat with the same flush-to-zero
//!   rules, the oracle the fp units and [`fp32`] are checked against);
//! - [`engine`]: [`fpe`], the binary32 engine's programs, static schedule
//!   and ROM;
//! - [`model`]: [`core_model`], the bit-true model of the whole core
//!   (register image in, register image out);
//! - [`problem`]: [`sensor`] (the iVisNav measurement model: beacons, H
//!   rows, y) and [`reference`](mod@reference) (the double-precision weighted
//!   least-squares reference);
//! - [`device`]: [`regs`] (the register map), [`bus`] (the
//!   [`bus::RegisterBus`] trait), [`quantize`] (the driver's power-of-two
//!   scaling and Q1.31 quantization), [`driver`] (the ARM-side driver,
//!   [`driver::Estimator`]), [`precision`] (its float64 precision tests and
//!   covariance refinement) and [`model_device`] (the bit-true core behind
//!   the register bus);
//! - [`data`]: [`csvio`] (the documented CSV formats) and [`benchtop`] (the
//!   bench-top geometry, manoeuvre and data-set generator);
//! - [`campaign`]: [`generators`] (random problem families), [`cases`]
//!   (random core cases and their checks against the model, the reference
//!   and the error bound) and [`fpvec`] (operand streams for the fp
//!   campaigns);
//! - [`report`]: [`stats`] (3-sigma fraction, NEES), [`evaluate`]
//!   (bench-top figures), [`bench`] (a data set through a core, checked
//!   and evaluated) and [`funcov`] (functional coverage: covergroups with
//!   bins, crosses and goals, merged, saved as JSON and reported);
//! - [`rtl_gen`]: the Verilog generated from this crate (ROM, ROM fields,
//!   engine layout, register map, the binary32 vocabulary): the one source
//!   of what RTL and Rust share.
//!
//! Every module is also at the crate root (`ivisnav_model::fp32`, ...).

pub mod arith;
pub mod campaign;
pub mod data;
pub mod device;
pub mod engine;
pub mod model;
pub mod problem;
pub mod report;
pub mod rtl_gen;

// the modules at their crate-root paths (`ivisnav_model::fp32`, ...)
pub use arith::{fixed, fp32, softfloat_ref, tri};
pub use campaign::{cases, fpvec, generators};
pub use data::{benchtop, csvio};
pub use device::{bus, driver, model_device, precision, quantize, regs};
pub use engine::fpe;
pub use model::core_model;
pub use problem::{reference, sensor};
pub use report::{bench, evaluate, funcov, stats};
