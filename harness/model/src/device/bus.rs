//! The register bus: how a driver reaches the core's registers.
//!
//! [`RegisterBus`] is the one operation set the driver needs, 32-bit reads
//! and writes at byte addresses of the register map in [`crate::regs`].
//! Implementations: the AXI4-Lite master over the Verilated RTL
//! (`ivisnav_sim::axil::AxiLiteMaster`), and any software model of the
//! register file. Keeping the driver generic over this trait lets the same
//! driver code run against the RTL, a model, or (later) real hardware.

/// 32-bit register access at byte addresses.
///
/// Every call is one complete, blocking bus transaction. An error means the
/// transaction did not complete successfully: the slave answered with an
/// error response (SLVERR, DECERR), the bus timed out, or the
/// implementation detected a protocol fault. After an error the register
/// file is in whatever state the slave left it (a rejected write is not
/// stored).
pub trait RegisterBus {
    /// The implementation's error type.
    type Error: std::error::Error;

    /// Reads the 32-bit register at byte address `addr`.
    fn read32(&mut self, addr: u32) -> Result<u32, Self::Error>;

    /// Writes `value` to the 32-bit register at byte address `addr`, all four
    /// byte lanes.
    fn write32(&mut self, addr: u32, value: u32) -> Result<(), Self::Error>;

    /// Writes each `(addr, value)` in order, all four byte lanes. An
    /// implementation may overlap the transactions (AXI4-Lite allows
    /// several outstanding; the slave performs them in order), which is
    /// what makes it faster than as many [`Self::write32`]; the default is
    /// one [`Self::write32`] after another. On an error, the error of the
    /// first item that failed is returned; whether the items after it were
    /// performed depends on the implementation.
    fn write_many(&mut self, items: &[(u32, u32)]) -> Result<(), Self::Error> {
        for &(addr, value) in items {
            self.write32(addr, value)?;
        }
        Ok(())
    }

    /// Reads every address in order and returns the words in that order,
    /// overlapping the transactions where the implementation can (as
    /// [`Self::write_many`]); the default is one [`Self::read32`] after
    /// another. On an error, the error of the first read that failed.
    fn read_many(&mut self, addrs: &[u32]) -> Result<Vec<u32>, Self::Error> {
        addrs.iter().map(|&a| self.read32(a)).collect()
    }
}
