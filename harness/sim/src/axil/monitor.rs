//! The AXI4-Lite protocol monitor: one [`Sample`] of every channel per
//! cycle goes into the [`Monitor`], which checks each [`Rule`] and counts
//! the handshakes.

use super::error::{AxiError, Rule};

/// Everything on the five channels (and reset) in one cycle.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub struct Sample {
    /// ARESETN.
    pub aresetn: bool,
    /// AWVALID.
    pub awvalid: bool,
    /// AWREADY.
    pub awready: bool,
    /// AWADDR.
    pub awaddr: u32,
    /// AWPROT.
    pub awprot: u8,
    /// WVALID.
    pub wvalid: bool,
    /// WREADY.
    pub wready: bool,
    /// WDATA.
    pub wdata: u32,
    /// WSTRB.
    pub wstrb: u8,
    /// BVALID.
    pub bvalid: bool,
    /// BREADY.
    pub bready: bool,
    /// BRESP (read only while BVALID).
    pub bresp: u8,
    /// ARVALID.
    pub arvalid: bool,
    /// ARREADY.
    pub arready: bool,
    /// ARADDR.
    pub araddr: u32,
    /// ARPROT.
    pub arprot: u8,
    /// RVALID.
    pub rvalid: bool,
    /// RREADY.
    pub rready: bool,
    /// RDATA (read only while RVALID).
    pub rdata: u32,
    /// RRESP (read only while RVALID).
    pub rresp: u8,
}

/// The AXI4-Lite protocol monitor: fed one [`Sample`] per cycle.
#[derive(Debug, Clone, Default)]
pub struct Monitor {
    prev: Option<Sample>,
    prev_reset: bool,
    aw: u64,
    w: u64,
    b: u64,
    ar: u64,
    r: u64,
}

fn violation(cycle: u64, rule: Rule, detail: String) -> AxiError {
    AxiError::Protocol {
        cycle,
        rule,
        detail,
    }
}

impl Monitor {
    /// A monitor that has seen nothing yet.
    pub fn new() -> Monitor {
        Monitor::default()
    }

    /// Handshakes counted since the last reset: (AW, W, B, AR, R).
    pub fn counts(&self) -> (u64, u64, u64, u64, u64) {
        (self.aw, self.w, self.b, self.ar, self.r)
    }

    /// Checks one cycle's sample (taken just before the rising edge).
    pub fn sample(&mut self, s: &Sample, cycle: u64) -> Result<(), AxiError> {
        if self.prev_reset && (s.awvalid || s.wvalid || s.arvalid || s.bvalid || s.rvalid) {
            return Err(violation(
                cycle,
                Rule::ValidAfterReset,
                format!(
                    "AWVALID={} WVALID={} ARVALID={} BVALID={} RVALID={}",
                    s.awvalid as u8,
                    s.wvalid as u8,
                    s.arvalid as u8,
                    s.bvalid as u8,
                    s.rvalid as u8
                ),
            ));
        }
        if !s.aresetn {
            if s.awvalid || s.wvalid || s.arvalid {
                return Err(violation(
                    cycle,
                    Rule::MasterValidInReset,
                    format!(
                        "AWVALID={} WVALID={} ARVALID={}",
                        s.awvalid as u8, s.wvalid as u8, s.arvalid as u8
                    ),
                ));
            }
            *self = Monitor {
                prev_reset: true,
                ..Monitor::default()
            };
            return Ok(());
        }
        if let Some(p) = self.prev {
            if p.awvalid
                && !p.awready
                && (!s.awvalid || s.awaddr != p.awaddr || s.awprot != p.awprot)
            {
                return Err(violation(
                    cycle,
                    Rule::AwHeld,
                    format!(
                        "was AWADDR=0x{:03X} AWPROT={}, now AWVALID={} AWADDR=0x{:03X} AWPROT={}",
                        p.awaddr, p.awprot, s.awvalid as u8, s.awaddr, s.awprot
                    ),
                ));
            }
            if p.wvalid && !p.wready && (!s.wvalid || s.wdata != p.wdata || s.wstrb != p.wstrb) {
                return Err(violation(
                    cycle,
                    Rule::WHeld,
                    format!(
                        "was WDATA=0x{:08X} WSTRB=0x{:X}, now WVALID={} WDATA=0x{:08X} WSTRB=0x{:X}",
                        p.wdata, p.wstrb, s.wvalid as u8, s.wdata, s.wstrb
                    ),
                ));
            }
            if p.bvalid && !p.bready && (!s.bvalid || s.bresp != p.bresp) {
                return Err(violation(
                    cycle,
                    Rule::BHeld,
                    format!(
                        "was BRESP={}, now BVALID={} BRESP={}",
                        p.bresp, s.bvalid as u8, s.bresp
                    ),
                ));
            }
            if p.arvalid
                && !p.arready
                && (!s.arvalid || s.araddr != p.araddr || s.arprot != p.arprot)
            {
                return Err(violation(
                    cycle,
                    Rule::ArHeld,
                    format!(
                        "was ARADDR=0x{:03X} ARPROT={}, now ARVALID={} ARADDR=0x{:03X} ARPROT={}",
                        p.araddr, p.arprot, s.arvalid as u8, s.araddr, s.arprot
                    ),
                ));
            }
            if p.rvalid && !p.rready && (!s.rvalid || s.rdata != p.rdata || s.rresp != p.rresp) {
                return Err(violation(
                    cycle,
                    Rule::RHeld,
                    format!(
                        "was RDATA=0x{:08X} RRESP={}, now RVALID={} RDATA=0x{:08X} RRESP={}",
                        p.rdata, p.rresp, s.rvalid as u8, s.rdata, s.rresp
                    ),
                ));
            }
        }
        if (s.bvalid && s.bresp == 1) || (s.rvalid && s.rresp == 1) {
            return Err(violation(
                cycle,
                Rule::ExOkay,
                format!(
                    "BVALID={} BRESP={} RVALID={} RRESP={}",
                    s.bvalid as u8, s.bresp, s.rvalid as u8, s.rresp
                ),
            ));
        }
        if s.bvalid && self.b >= self.aw.min(self.w) {
            return Err(violation(
                cycle,
                Rule::BWithoutRequest,
                format!(
                    "BVALID with {} AW, {} W accepted and {} B given",
                    self.aw, self.w, self.b
                ),
            ));
        }
        if s.rvalid && self.r >= self.ar {
            return Err(violation(
                cycle,
                Rule::RWithoutRequest,
                format!("RVALID with {} AR accepted and {} R given", self.ar, self.r),
            ));
        }
        self.aw += u64::from(s.awvalid && s.awready);
        self.w += u64::from(s.wvalid && s.wready);
        self.b += u64::from(s.bvalid && s.bready);
        self.ar += u64::from(s.arvalid && s.arready);
        self.r += u64::from(s.rvalid && s.rready);
        self.prev = Some(*s);
        self.prev_reset = false;
        Ok(())
    }

    /// Checks that every request has had its response (call when the
    /// master has nothing outstanding).
    pub fn check_balanced(&self, cycle: u64) -> Result<(), AxiError> {
        if self.aw != self.b || self.w != self.b || self.ar != self.r {
            return Err(violation(
                cycle,
                Rule::CountMismatch,
                format!(
                    "AW {} W {} B {}, AR {} R {}",
                    self.aw, self.w, self.b, self.ar, self.r
                ),
            ));
        }
        Ok(())
    }
}
