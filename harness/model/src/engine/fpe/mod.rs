//! The binary32 engine's programs, their static schedule and ROM.
//!
//! The LDL^T inverse runs on `rtl/core/fpe.v`, a
//! small statically scheduled engine: a 64-entry register file, a
//! multiplier, two fused multiply-add units (`+-a*b +- c`, rounded once,
//! through `fp32_fma`; the second also runs multiplies), one reciprocal
//! unit (`1 / b` through `fp32_div`) and a misc unit (sign flip, pivot
//! compare). This module owns, one submodule each:
//! - `program`: the units, the register [`layout`] and the programs, as
//!   operation lists in the order documented in `docs/numerics.md` (built
//!   from their own loops, independently of `core_model`, and checked
//!   against it by [`execute`]);
//! - `schedule`: the list scheduler and register allocator that turn a
//!   program into a per-cycle ROM ([`schedule()`]), with a cycle-accurate
//!   check of the result ([`run_schedule`]);
//! - `rom`: the Verilog ROM module, `rtl/core/fpe_rom.v` ([`emit_rom`]),
//!   and its word's fields ([`rom_fields`]);
//! - `tests`: their unit tests.
//!
//! Every public item is re-exported here (`crate::fpe::X`).
//!
//! Timing contract with the RTL: an operation issued from ROM slot t reads
//! its operands at edge t+2 and its result is written at edge t+L+3, where
//! L is the unit latency. A consumer may issue at slot t+L+1: its operand
//! is then taken from the producing unit's output on the edge the result is
//! written (a bypass, selected per operand by the ROM word), and from the
//! register file at any later slot. A register may be rewritten at the edge
//! of its last read. The
//! register file is three LUT-RAM banks with one write port each: the
//! multiplier's; the second fused multiply-add's, which also takes the
//! external loads; and one shared by the first fused multiply-add, the
//! reciprocal and the misc unit. A register's current bank is tracked per
//! address, so allocation is unconstrained, but at most one shared-bank
//! result, and one second-fused-multiply-add result or load, may land on
//! any edge.

// Index loops below mirror the documented formulas (a_ij, l_ik, ...).
#![allow(clippy::needless_range_loop)]

mod program;
mod rom;
mod schedule;
#[cfg(test)]
mod tests;

pub use program::{
    execute, inv_program, layout, load_edge, m_index, m_negated, m_reg, Kind, Op, Program, Src,
    Unit, Verdict, LOAD_ROW_PERIOD, PIVOT_REL, RCP_BITS_PER_STAGE,
};
pub use rom::{
    emit_rom, encode, rom_fields, unit_fields, RomField, UnitFields, ROM_FWD_BITS, ROM_REG_BITS,
    ROM_WIDTH,
};
pub use schedule::{
    critical_path, priorities, run_schedule, schedule, writes_shared_bank, Issue, SchedError,
    Schedule, SlotOp,
};

/// The engine's programs scheduled, in ROM order (the LDL^T inverse, INV;
/// the correction `dx = P r` runs on the MAC array).
pub fn programs() -> Result<Vec<Schedule>, SchedError> {
    Ok(vec![schedule(&inv_program())?])
}
