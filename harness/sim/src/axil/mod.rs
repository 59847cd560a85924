//! AXI4-Lite master and protocol monitor over a Verilated [`Model`].
//!
//! [`AxiLiteMaster`] owns a model whose slave ports follow the AXI names
//! (`S_AXI_ACLK`, `S_AXI_ARESETN`, `S_AXI_AWADDR`, ... `S_AXI_RREADY`) and
//! runs blocking single transactions ([`AxiLiteMaster::read32`],
//! [`AxiLiteMaster::write32`], [`AxiLiteMaster::write32_strb`]) or
//! back-to-back bursts ([`AxiLiteMaster::read_burst`],
//! [`AxiLiteMaster::write_burst`]) on it, one clock cycle at a time.
//!
//! Every cycle it drives the inputs, settles the model, samples every
//! channel, hands the sample to the [`Monitor`], then clocks the model. The
//! sample is what the slave sees at the rising edge, so a handshake is
//! "VALID and READY both high in a sample".
//!
//! Backpressure ([`Backpressure`]): each of the five channels has its own
//! seeded pseudo-random stream. For AW, W and AR it delays raising VALID
//! (once raised, VALID stays up until READY, as the protocol requires); for
//! B and R it lowers READY in random cycles. The order of AW and W within a
//! write is selectable ([`WriteOrder`]): address first, data first, both in
//! the same cycle, or a random choice per write from a sixth stream.
//!
//! Errors ([`AxiError`]): a response other than OKAY, a transaction that
//! does not finish within the timeout, and any protocol violation the
//! monitor sees (naming the cycle and the [`Rule`]) come back as typed
//! errors. The master also implements [`RegisterBus`], so a driver written
//! against that trait runs on the RTL unchanged.
//!
//! Parts:
//! - `error`: [`Resp`], [`Op`], [`Rule`] and [`AxiError`];
//! - `config`: [`Backpressure`], [`WriteOrder`], [`AxiConfig`], [`Stats`]
//!   and the seeded pause streams;
//! - `monitor`: [`Sample`] and the protocol [`Monitor`];
//! - `master`: [`AxiLiteMaster`], its [`CycleHook`] and the
//!   [`RegisterBus`] implementation;
//! - `recorder`: [`BusRecorder`], the bus covergroup's samples (one per
//!   transaction: access, FSM state, AW/W order, strobe, CTRL command,
//!   response, waits), recorded when [`AxiLiteMaster::record_bus`] is on;
//! - `tests`: unit tests of the streams, the monitor and the response codes.
//!
//! [`Model`]: crate::Model
//! [`RegisterBus`]: ivisnav_model::bus::RegisterBus

mod config;
mod error;
mod master;
mod monitor;
mod recorder;

pub use config::{AxiConfig, Backpressure, Stats, WriteOrder};
pub use error::{AxiError, Op, Resp, Rule};
pub use master::{AxiLiteMaster, CycleHook};
pub use monitor::{Monitor, Sample};
pub use recorder::BusRecorder;

#[cfg(test)]
mod tests;
