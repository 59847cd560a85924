//! Backends: where the register traffic of the driver goes.
//!
//! [`AnyBus`] is either the Verilated RTL top (`ivisnav_top`, or
//! `ivisnav_top_n8` for N = 8) behind the AXI4-Lite master of `ivisnav-sim`,
//! or the bit-true software device of `ivisnav-model`. Both implement
//! [`RegisterBus`], so the same [`Estimator`] drives either.

use ivisnav_model::bus::RegisterBus;
use ivisnav_model::core_model::CoreParams;
use ivisnav_model::driver::{DriverError, Estimator};
use ivisnav_model::model_device::{DeviceError, ModelDevice};
use ivisnav_sim::axil::{AxiConfig, AxiError, AxiLiteMaster};
use ivisnav_sim::tops;

/// Which core to drive.
#[derive(Debug, Clone, Copy, PartialEq, Eq, clap::ValueEnum)]
pub enum Backend {
    /// The RTL, through Verilator and AXI4-Lite.
    Rtl,
    /// The bit-true model (no Verilator).
    Model,
}

/// A bus to either backend.
pub enum AnyBus {
    /// The software device.
    Model(Box<ModelDevice>),
    /// The Verilated top.
    Rtl(Box<AxiLiteMaster>),
}

/// Errors of [`AnyBus`].
#[derive(Debug, thiserror::Error)]
pub enum AnyBusError {
    /// From the software device.
    #[error(transparent)]
    Model(#[from] DeviceError),
    /// From the AXI master or the simulation.
    #[error(transparent)]
    Rtl(#[from] AxiError),
}

impl RegisterBus for AnyBus {
    type Error = AnyBusError;
    fn read32(&mut self, addr: u32) -> Result<u32, AnyBusError> {
        Ok(match self {
            AnyBus::Model(d) => d.read32(addr)?,
            AnyBus::Rtl(m) => m.read32(addr)?,
        })
    }
    fn write32(&mut self, addr: u32, value: u32) -> Result<(), AnyBusError> {
        match self {
            AnyBus::Model(d) => d.write32(addr, value)?,
            AnyBus::Rtl(m) => m.write32(addr, value)?,
        }
        Ok(())
    }
    fn write_many(&mut self, items: &[(u32, u32)]) -> Result<(), AnyBusError> {
        match self {
            AnyBus::Model(d) => d.write_many(items)?,
            AnyBus::Rtl(m) => m.write_many(items)?,
        }
        Ok(())
    }
    fn read_many(&mut self, addrs: &[u32]) -> Result<Vec<u32>, AnyBusError> {
        Ok(match self {
            AnyBus::Model(d) => d.read_many(addrs)?,
            AnyBus::Rtl(m) => m.read_many(addrs)?,
        })
    }
}

/// The build N that runs `n` beacons: the RTL builds' ([`tops::build_n`]:
/// 6, or 8 for 7 and 8), else `n` itself (the model takes any N).
pub fn build_n(n: usize) -> usize {
    tops::build_n(n).unwrap_or(n)
}

/// Opens a backend for `n` beacons and identifies the core. The model
/// backend takes the same build N as the RTL would ([`build_n`]), so the
/// two give the same bits.
pub fn open(backend: Backend, n: usize) -> Result<Estimator<AnyBus>, String> {
    let bus = match backend {
        Backend::Model => AnyBus::Model(Box::new(ModelDevice::new(CoreParams {
            n: build_n(n),
            ..CoreParams::default()
        }))),
        Backend::Rtl => {
            let top = tops::full_top(n).ok_or_else(|| {
                format!(
                    "no RTL build for N = {n} beacons (built: N = 6 `ivisnav_top`, N = 8 `ivisnav_top_n8`, which takes 6 to 8)"
                )
            })?;
            let mut m = AxiLiteMaster::open(top, AxiConfig::default())
                .map_err(|e| format!("cannot open RTL top {top}: {e}"))?;
            m.reset(4).map_err(|e| format!("reset of {top}: {e}"))?;
            AnyBus::Rtl(Box::new(m))
        }
    };
    Estimator::new(bus)
        .map_err(|e: DriverError<AnyBusError>| format!("cannot identify the core: {e}"))
}
