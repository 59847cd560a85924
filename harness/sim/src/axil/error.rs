//! Protocol vocabulary and errors of the AXI4-Lite master: the response
//! code [`Resp`], the transaction kind [`Op`], the protocol [`Rule`]s the
//! [`Monitor`](super::Monitor) checks, and the master's error type
//! [`AxiError`].

use std::fmt;

use crate::SimError;

/// An AXI response code.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub enum Resp {
    /// 0b00: success.
    Okay,
    /// 0b01: exclusive access success (never legal from an AXI4-Lite slave).
    ExOkay,
    /// 0b10: slave error.
    SlvErr,
    /// 0b11: decode error (no slave at the address).
    DecErr,
}

impl Resp {
    /// The response for a 2-bit code (higher bits ignored).
    pub fn from_bits(bits: u64) -> Resp {
        match bits & 3 {
            0 => Resp::Okay,
            1 => Resp::ExOkay,
            2 => Resp::SlvErr,
            _ => Resp::DecErr,
        }
    }

    /// The 2-bit code.
    pub fn bits(self) -> u8 {
        self as u8
    }
}

impl fmt::Display for Resp {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        let s = match self {
            Resp::Okay => "OKAY",
            Resp::ExOkay => "EXOKAY",
            Resp::SlvErr => "SLVERR",
            Resp::DecErr => "DECERR",
        };
        write!(f, "{s} (0b{:02b})", self.bits())
    }
}

/// Kind of transaction, for error messages.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Op {
    /// AR + R.
    Read,
    /// AW + W + B.
    Write,
}

impl fmt::Display for Op {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(match self {
            Op::Read => "read",
            Op::Write => "write",
        })
    }
}

/// A protocol rule the [`Monitor`](super::Monitor) checks every cycle.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub enum Rule {
    /// AWVALID, WVALID and ARVALID are low while ARESETN is low.
    MasterValidInReset,
    /// Every VALID is low in the cycle after a cycle with ARESETN low.
    ValidAfterReset,
    /// AW: VALID stays high, with AWADDR/AWPROT unchanged, until AWREADY.
    AwHeld,
    /// W: VALID stays high, with WDATA/WSTRB unchanged, until WREADY.
    WHeld,
    /// B: BVALID stays high, with BRESP unchanged, until BREADY.
    BHeld,
    /// AR: VALID stays high, with ARADDR/ARPROT unchanged, until ARREADY.
    ArHeld,
    /// R: RVALID stays high, with RDATA/RRESP unchanged, until RREADY.
    RHeld,
    /// BVALID only when an AW and a W have been accepted and not answered.
    BWithoutRequest,
    /// RVALID only when an AR has been accepted and not answered.
    RWithoutRequest,
    /// BRESP/RRESP are never EXOKAY (AXI4-Lite has no exclusive access).
    ExOkay,
    /// Once a transaction has completed, responses equal requests on every
    /// channel (nothing lost, nothing extra).
    CountMismatch,
}

impl fmt::Display for Rule {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(match self {
            Rule::MasterValidInReset => "master VALIDs low during reset",
            Rule::ValidAfterReset => "all VALIDs low in the cycle after reset",
            Rule::AwHeld => "AWVALID held with stable AWADDR/AWPROT until AWREADY",
            Rule::WHeld => "WVALID held with stable WDATA/WSTRB until WREADY",
            Rule::BHeld => "BVALID held with stable BRESP until BREADY",
            Rule::ArHeld => "ARVALID held with stable ARADDR/ARPROT until ARREADY",
            Rule::RHeld => "RVALID held with stable RDATA/RRESP until RREADY",
            Rule::BWithoutRequest => "no B response without an outstanding write",
            Rule::RWithoutRequest => "no R response without an outstanding read",
            Rule::ExOkay => "no EXOKAY response on AXI4-Lite",
            Rule::CountMismatch => "response count equals request count",
        })
    }
}

/// Errors of the master.
#[derive(Debug, thiserror::Error)]
pub enum AxiError {
    /// The slave answered a read with RRESP other than OKAY.
    #[error("read of 0x{addr:03X}: RRESP = {resp}")]
    ReadResponse {
        /// Byte address of the read.
        addr: u32,
        /// The response.
        resp: Resp,
    },
    /// The slave answered a write with BRESP other than OKAY.
    #[error("write of 0x{addr:03X}: BRESP = {resp}")]
    WriteResponse {
        /// Byte address of the write.
        addr: u32,
        /// The response.
        resp: Resp,
    },
    /// A transaction (or a burst, without progress) exceeded the timeout.
    #[error("{op} of 0x{addr:03X} timed out after {cycles} cycles")]
    Timeout {
        /// Read or write.
        op: Op,
        /// Byte address.
        addr: u32,
        /// Cycles waited.
        cycles: u64,
    },
    /// The monitor saw a protocol violation.
    #[error("AXI4-Lite protocol violation at cycle {cycle}: {rule}: {detail}")]
    Protocol {
        /// Model cycle of the offending sample.
        cycle: u64,
        /// The rule broken.
        rule: Rule,
        /// What was seen.
        detail: String,
    },
    /// The address does not fit the slave's address port.
    #[error("address 0x{addr:X} does not fit the {bits}-bit AXI address port")]
    AddressRange {
        /// The address asked for.
        addr: u32,
        /// Width of S_AXI_AWADDR / S_AXI_ARADDR.
        bits: u32,
    },
    /// The write strobe has bits beyond the four byte lanes.
    #[error("write strobe 0x{strb:X} has bits beyond the 4 byte lanes")]
    BadStrobe {
        /// The strobe asked for.
        strb: u8,
    },
    /// The model failed (missing port, `$stop`, ...).
    #[error(transparent)]
    Sim(#[from] SimError),
}
