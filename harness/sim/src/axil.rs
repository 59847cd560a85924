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

use std::fmt;

use ivisnav_model::bus::RegisterBus;

use crate::{Model, ModelOptions, Port, SimError};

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

/// A protocol rule the [`Monitor`] checks every cycle.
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

/// Backpressure of the five channels, each a percentage 0..=100:
/// for AW, W and AR the chance, per cycle, that the master waits one more
/// cycle before raising VALID; for B and R the chance that READY is low in
/// a cycle. 100 on B or R stalls the bus (and ends in a timeout).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub struct Backpressure {
    /// Write address valid delay.
    pub aw: u8,
    /// Write data valid delay.
    pub w: u8,
    /// Write response ready low.
    pub b: u8,
    /// Read address valid delay.
    pub ar: u8,
    /// Read data ready low.
    pub r: u8,
}

impl Backpressure {
    /// No pauses: VALIDs as early as allowed, READYs always high.
    pub const NONE: Backpressure = Backpressure {
        aw: 0,
        w: 0,
        b: 0,
        ar: 0,
        r: 0,
    };

    /// The same percentage on all five channels.
    pub fn uniform(percent: u8) -> Backpressure {
        Backpressure {
            aw: percent,
            w: percent,
            b: percent,
            ar: percent,
            r: percent,
        }
    }
}

/// Order of the address and data of a write.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub enum WriteOrder {
    /// AWVALID first; WVALID only after the AW handshake.
    AwFirst,
    /// WVALID first; AWVALID only after the W handshake.
    WFirst,
    /// AWVALID and WVALID raised in the same cycle.
    #[default]
    Together,
    /// One of the three, chosen per write from a seeded stream.
    Random,
}

/// Settings of the master.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct AxiConfig {
    /// Seed of the six pause streams (AW, W, B, AR, R, order).
    pub seed: u64,
    /// Pauses per channel.
    pub backpressure: Backpressure,
    /// AW/W order of single writes.
    pub order: WriteOrder,
    /// Cycles a transaction may take (bursts: cycles without progress).
    pub timeout: u64,
}

impl Default for AxiConfig {
    fn default() -> Self {
        AxiConfig {
            seed: 1,
            backpressure: Backpressure::NONE,
            order: WriteOrder::Together,
            timeout: 10_000,
        }
    }
}

/// Counters of the master.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub struct Stats {
    /// Completed reads (any response).
    pub reads: u64,
    /// Completed writes (any response).
    pub writes: u64,
    /// Clock cycles run by the master (transactions, idle, reset).
    pub cycles: u64,
}

/// xorshift64* : small, fast, good enough for pause patterns.
#[derive(Debug, Clone)]
struct Stream(u64);

impl Stream {
    fn new(seed: u64, lane: u64) -> Stream {
        // splitmix64 of (seed, lane): distinct, nonzero starting states
        let mut z = seed
            .wrapping_add(lane.wrapping_mul(0x9E37_79B9_7F4A_7C15))
            .wrapping_add(0x9E37_79B9_7F4A_7C15);
        z = (z ^ (z >> 30)).wrapping_mul(0xBF58_476D_1CE4_E5B9);
        z = (z ^ (z >> 27)).wrapping_mul(0x94D0_49BB_1331_11EB);
        z ^= z >> 31;
        Stream(if z == 0 { 1 } else { z })
    }

    fn next(&mut self) -> u64 {
        let mut x = self.0;
        x ^= x >> 12;
        x ^= x << 25;
        x ^= x >> 27;
        self.0 = x;
        x.wrapping_mul(0x2545_F491_4F6C_DD1D)
    }

    /// True with probability 1 - percent/100.
    fn go(&mut self, percent: u8) -> bool {
        match percent {
            0 => true,
            p if p >= 100 => false,
            p => (self.next() >> 32) % 100 >= u64::from(p),
        }
    }
}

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

/// Port handles of the slave.
#[derive(Debug, Clone, Copy)]
struct Ports {
    aresetn: Port,
    awaddr: Port,
    awprot: Port,
    awvalid: Port,
    awready: Port,
    wdata: Port,
    wstrb: Port,
    wvalid: Port,
    wready: Port,
    bresp: Port,
    bvalid: Port,
    bready: Port,
    araddr: Port,
    arprot: Port,
    arvalid: Port,
    arready: Port,
    rdata: Port,
    rresp: Port,
    rvalid: Port,
    rready: Port,
}

/// Values the master drives: staged, then applied at the next cycle.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
struct Drive {
    aresetn: bool,
    awvalid: bool,
    awaddr: u32,
    awprot: u8,
    wvalid: bool,
    wdata: u32,
    wstrb: u8,
    bready: bool,
    arvalid: bool,
    araddr: u32,
    arprot: u8,
    rready: bool,
}

const AW: usize = 0;
const W: usize = 1;
const B: usize = 2;
const AR: usize = 3;
const R: usize = 4;
const ORDER: usize = 5;

/// Junk put on a payload bus when its VALID is low, so that a slave that
/// samples without VALID is caught by the tests.
const JUNK_ADDR: u32 = 0xFFFF_FFFC;
const JUNK_DATA: u32 = 0xDEAD_BEEF;

/// Called after every clock edge the master runs (transactions, idle and
/// reset cycles alike) with the model, to observe ports other than the
/// `S_AXI_*` ones cycle by cycle (`ivisnav wave` and `ivisnav coverage`
/// record the FSM states this way). `model.cycles() - 1` is the index of
/// the edge just taken.
pub type CycleHook = Box<dyn FnMut(&Model) + Send>;

/// An AXI4-Lite master with a protocol monitor, owning the model.
pub struct AxiLiteMaster {
    model: Model,
    hook: Option<CycleHook>,
    p: Ports,
    staged: Drive,
    applied: Drive,
    mon: Monitor,
    streams: [Stream; 6],
    cfg: AxiConfig,
    stats: Stats,
    addr_bits: u32,
}

impl AxiLiteMaster {
    /// Opens `top` clocked on `S_AXI_ACLK` (with an FST trace when
    /// `IVISNAV_WAVES` is set, as [`Model::new`] does) and wraps it.
    pub fn open(top: &str, cfg: AxiConfig) -> Result<AxiLiteMaster, AxiError> {
        let opts = ModelOptions {
            waves: crate::env_wave_path(),
            clock: "S_AXI_ACLK".to_string(),
            ..ModelOptions::default()
        };
        AxiLiteMaster::new(Model::with_options(top, &opts)?, cfg)
    }

    /// Wraps a model that must be clocked on `S_AXI_ACLK`. All inputs are
    /// driven low (ARESETN too) from the next cycle on; call
    /// [`AxiLiteMaster::reset`] before the first transaction.
    pub fn new(model: Model, cfg: AxiConfig) -> Result<AxiLiteMaster, AxiError> {
        let p = Ports {
            aresetn: model.input("S_AXI_ARESETN")?,
            awaddr: model.input("S_AXI_AWADDR")?,
            awprot: model.input("S_AXI_AWPROT")?,
            awvalid: model.input("S_AXI_AWVALID")?,
            awready: model.port("S_AXI_AWREADY")?,
            wdata: model.input("S_AXI_WDATA")?,
            wstrb: model.input("S_AXI_WSTRB")?,
            wvalid: model.input("S_AXI_WVALID")?,
            wready: model.port("S_AXI_WREADY")?,
            bresp: model.port("S_AXI_BRESP")?,
            bvalid: model.port("S_AXI_BVALID")?,
            bready: model.input("S_AXI_BREADY")?,
            araddr: model.input("S_AXI_ARADDR")?,
            arprot: model.input("S_AXI_ARPROT")?,
            arvalid: model.input("S_AXI_ARVALID")?,
            arready: model.port("S_AXI_ARREADY")?,
            rdata: model.port("S_AXI_RDATA")?,
            rresp: model.port("S_AXI_RRESP")?,
            rvalid: model.port("S_AXI_RVALID")?,
            rready: model.input("S_AXI_RREADY")?,
        };
        let addr_bits = p.awaddr.bits().min(p.araddr.bits()).min(32);
        let mut m = AxiLiteMaster {
            model,
            hook: None,
            p,
            staged: Drive::default(),
            applied: Drive::default(),
            mon: Monitor::new(),
            streams: std::array::from_fn(|i| Stream::new(cfg.seed, i as u64)),
            cfg,
            stats: Stats::default(),
            addr_bits,
        };
        m.apply_all();
        Ok(m)
    }

    /// The model (to read other ports).
    pub fn model(&self) -> &Model {
        &self.model
    }

    /// The model, to drive ports other than the `S_AXI_*` ones. Do not
    /// clock it directly: use [`AxiLiteMaster::idle`], so the monitor sees
    /// every cycle.
    pub fn model_mut(&mut self) -> &mut Model {
        &mut self.model
    }

    /// Current settings.
    pub fn config(&self) -> AxiConfig {
        self.cfg
    }

    /// Changes the pauses (the streams continue).
    pub fn set_backpressure(&mut self, bp: Backpressure) {
        self.cfg.backpressure = bp;
    }

    /// Changes the AW/W order of single writes.
    pub fn set_order(&mut self, order: WriteOrder) {
        self.cfg.order = order;
    }

    /// Changes the timeout.
    pub fn set_timeout(&mut self, cycles: u64) {
        self.cfg.timeout = cycles;
    }

    /// Installs (or, with `None`, removes) the per-cycle observer.
    pub fn set_cycle_hook(&mut self, hook: Option<CycleHook>) {
        self.hook = hook;
    }

    /// Counters so far.
    pub fn stats(&self) -> Stats {
        self.stats
    }

    /// The monitor (handshake counts).
    pub fn monitor(&self) -> &Monitor {
        &self.mon
    }

    /// Width of the address ports.
    pub fn addr_bits(&self) -> u32 {
        self.addr_bits
    }

    // ------------------------------------------------------------------
    // one cycle
    // ------------------------------------------------------------------

    fn apply_all(&mut self) {
        let (p, d) = (self.p, self.staged);
        let m = &mut self.model;
        m.set(p.aresetn, u64::from(d.aresetn));
        m.set(p.awvalid, u64::from(d.awvalid));
        m.set(p.awaddr, u64::from(d.awaddr));
        m.set(p.awprot, u64::from(d.awprot));
        m.set(p.wvalid, u64::from(d.wvalid));
        m.set(p.wdata, u64::from(d.wdata));
        m.set(p.wstrb, u64::from(d.wstrb));
        m.set(p.bready, u64::from(d.bready));
        m.set(p.arvalid, u64::from(d.arvalid));
        m.set(p.araddr, u64::from(d.araddr));
        m.set(p.arprot, u64::from(d.arprot));
        m.set(p.rready, u64::from(d.rready));
        self.applied = d;
        // settle now: the next step may see no change and skip its eval;
        // an error here comes back from that step's clock edge
        let _ = self.model.eval();
    }

    /// Applies what changed since the last cycle; true if anything did.
    fn apply(&mut self) -> bool {
        let (p, d, a) = (self.p, self.staged, self.applied);
        if d == a {
            return false;
        }
        let m = &mut self.model;
        if d.aresetn != a.aresetn {
            m.set(p.aresetn, u64::from(d.aresetn));
        }
        if d.awvalid != a.awvalid {
            m.set(p.awvalid, u64::from(d.awvalid));
        }
        if d.awaddr != a.awaddr {
            m.set(p.awaddr, u64::from(d.awaddr));
        }
        if d.awprot != a.awprot {
            m.set(p.awprot, u64::from(d.awprot));
        }
        if d.wvalid != a.wvalid {
            m.set(p.wvalid, u64::from(d.wvalid));
        }
        if d.wdata != a.wdata {
            m.set(p.wdata, u64::from(d.wdata));
        }
        if d.wstrb != a.wstrb {
            m.set(p.wstrb, u64::from(d.wstrb));
        }
        if d.bready != a.bready {
            m.set(p.bready, u64::from(d.bready));
        }
        if d.arvalid != a.arvalid {
            m.set(p.arvalid, u64::from(d.arvalid));
        }
        if d.araddr != a.araddr {
            m.set(p.araddr, u64::from(d.araddr));
        }
        if d.arprot != a.arprot {
            m.set(p.arprot, u64::from(d.arprot));
        }
        if d.rready != a.rready {
            m.set(p.rready, u64::from(d.rready));
        }
        self.applied = d;
        true
    }

    /// Drives the staged inputs, settles, samples, checks, clocks. Returns
    /// the sample (what the slave saw at the edge just taken).
    fn step(&mut self) -> Result<Sample, AxiError> {
        // With unchanged inputs the outputs are already settled by the last
        // edge's evaluation; only new inputs need a combinational settle.
        if self.apply() {
            self.model.eval()?;
        }
        let (p, d) = (self.p, self.applied);
        let m = &self.model;
        let bvalid = m.get(p.bvalid) != 0;
        let rvalid = m.get(p.rvalid) != 0;
        let s = Sample {
            aresetn: d.aresetn,
            awvalid: d.awvalid,
            awready: m.get(p.awready) != 0,
            awaddr: d.awaddr,
            awprot: d.awprot,
            wvalid: d.wvalid,
            wready: m.get(p.wready) != 0,
            wdata: d.wdata,
            wstrb: d.wstrb,
            bvalid,
            bready: d.bready,
            bresp: if bvalid { m.get(p.bresp) as u8 } else { 0 },
            arvalid: d.arvalid,
            arready: m.get(p.arready) != 0,
            araddr: d.araddr,
            arprot: d.arprot,
            rvalid,
            rready: d.rready,
            rdata: if rvalid { m.get(p.rdata) as u32 } else { 0 },
            rresp: if rvalid { m.get(p.rresp) as u8 } else { 0 },
        };
        let cycle = self.model.cycles();
        self.mon.sample(&s, cycle)?;
        self.model.tick()?;
        self.stats.cycles += 1;
        if let Some(hook) = self.hook.as_mut() {
            hook(&self.model);
        }
        Ok(s)
    }

    fn go(&mut self, lane: usize) -> bool {
        let bp = self.cfg.backpressure;
        let pct = match lane {
            AW => bp.aw,
            W => bp.w,
            B => bp.b,
            AR => bp.ar,
            _ => bp.r,
        };
        self.streams[lane].go(pct)
    }

    fn check_addr(&self, addr: u32) -> Result<(), AxiError> {
        if self.addr_bits < 32 && addr >> self.addr_bits != 0 {
            return Err(AxiError::AddressRange {
                addr,
                bits: self.addr_bits,
            });
        }
        Ok(())
    }

    fn timed_out(&self, op: Op, addr: u32, since: u64) -> Result<(), AxiError> {
        let waited = self.model.cycles() - since;
        if waited >= self.cfg.timeout {
            return Err(AxiError::Timeout {
                op,
                addr,
                cycles: waited,
            });
        }
        Ok(())
    }

    // ------------------------------------------------------------------
    // reset and idle
    // ------------------------------------------------------------------

    /// Holds ARESETN low for `cycles` cycles (at least one) with every
    /// VALID low, then releases it and runs one more cycle with the VALIDs
    /// low, as the protocol requires.
    pub fn reset(&mut self, cycles: u32) -> Result<(), AxiError> {
        self.staged = Drive {
            awaddr: JUNK_ADDR,
            wdata: JUNK_DATA,
            araddr: JUNK_ADDR,
            ..Drive::default()
        };
        for _ in 0..cycles.max(1) {
            self.step()?;
        }
        self.staged.aresetn = true;
        self.step()?;
        Ok(())
    }

    /// Runs `cycles` cycles with no request (B/R READY still follow their
    /// pause streams).
    pub fn idle(&mut self, cycles: u32) -> Result<(), AxiError> {
        self.staged.awvalid = false;
        self.staged.wvalid = false;
        self.staged.arvalid = false;
        for _ in 0..cycles {
            self.staged.bready = self.go(B);
            self.staged.rready = self.go(R);
            self.step()?;
        }
        Ok(())
    }

    // ------------------------------------------------------------------
    // single transactions
    // ------------------------------------------------------------------

    /// Reads the word at `addr`; any response other than OKAY is an error.
    pub fn read32(&mut self, addr: u32) -> Result<u32, AxiError> {
        match self.read32_resp(addr)? {
            (v, Resp::Okay) => Ok(v),
            (_, resp) => Err(AxiError::ReadResponse { addr, resp }),
        }
    }

    /// Writes all four lanes at `addr`; any response other than OKAY is an
    /// error.
    pub fn write32(&mut self, addr: u32, data: u32) -> Result<(), AxiError> {
        self.write32_strb(addr, data, 0xF)
    }

    /// Writes the byte lanes in `strb` at `addr`; any response other than
    /// OKAY is an error.
    pub fn write32_strb(&mut self, addr: u32, data: u32, strb: u8) -> Result<(), AxiError> {
        match self.write32_resp(addr, data, strb)? {
            Resp::Okay => Ok(()),
            resp => Err(AxiError::WriteResponse { addr, resp }),
        }
    }

    /// Reads the word at `addr` and returns it with the response, whatever
    /// it is (RDATA as driven; the protocol is still checked).
    pub fn read32_resp(&mut self, addr: u32) -> Result<(u32, Resp), AxiError> {
        self.check_addr(addr)?;
        let t0 = self.model.cycles();
        let mut ar_on = false;
        let mut ar_done = false;
        loop {
            if !ar_on && !ar_done && self.go(AR) {
                ar_on = true;
                self.staged.arvalid = true;
                self.staged.araddr = addr;
            }
            self.staged.rready = self.go(R);
            let s = self.step()?;
            if ar_on && s.arready {
                ar_on = false;
                ar_done = true;
                self.staged.arvalid = false;
                self.staged.araddr = JUNK_ADDR;
            }
            if s.rvalid && s.rready {
                self.staged.rready = false;
                self.stats.reads += 1;
                self.mon.check_balanced(self.model.cycles())?;
                return Ok((s.rdata, Resp::from_bits(u64::from(s.rresp))));
            }
            self.timed_out(Op::Read, addr, t0)?;
        }
    }

    /// Writes the byte lanes in `strb` at `addr` and returns the response,
    /// whatever it is.
    pub fn write32_resp(&mut self, addr: u32, data: u32, strb: u8) -> Result<Resp, AxiError> {
        self.check_addr(addr)?;
        if strb > 0xF {
            return Err(AxiError::BadStrobe { strb });
        }
        let order = match self.cfg.order {
            WriteOrder::Random => match self.streams[ORDER].next() % 3 {
                0 => WriteOrder::AwFirst,
                1 => WriteOrder::WFirst,
                _ => WriteOrder::Together,
            },
            o => o,
        };
        let t0 = self.model.cycles();
        let (mut aw_on, mut aw_done, mut w_on, mut w_done) = (false, false, false, false);
        loop {
            let idle = !aw_on && !aw_done && !w_on && !w_done;
            let (raise_aw, raise_w) = match order {
                WriteOrder::Together => {
                    let both = idle && self.go(AW);
                    (both, both)
                }
                WriteOrder::AwFirst => {
                    let a = !aw_on && !aw_done && self.go(AW);
                    let w = aw_done && !w_on && !w_done && self.go(W);
                    (a, w)
                }
                _ => {
                    let w = !w_on && !w_done && self.go(W);
                    let a = w_done && !aw_on && !aw_done && self.go(AW);
                    (a, w)
                }
            };
            if raise_aw {
                aw_on = true;
                self.staged.awvalid = true;
                self.staged.awaddr = addr;
            }
            if raise_w {
                w_on = true;
                self.staged.wvalid = true;
                self.staged.wdata = data;
                self.staged.wstrb = strb;
            }
            self.staged.bready = self.go(B);
            let s = self.step()?;
            if aw_on && s.awready {
                aw_on = false;
                aw_done = true;
                self.staged.awvalid = false;
                self.staged.awaddr = JUNK_ADDR;
            }
            if w_on && s.wready {
                w_on = false;
                w_done = true;
                self.staged.wvalid = false;
                self.staged.wdata = JUNK_DATA;
                self.staged.wstrb = 0;
            }
            if s.bvalid && s.bready {
                self.staged.bready = false;
                self.stats.writes += 1;
                self.mon.check_balanced(self.model.cycles())?;
                return Ok(Resp::from_bits(u64::from(s.bresp)));
            }
            self.timed_out(Op::Write, addr, t0)?;
        }
    }

    // ------------------------------------------------------------------
    // bursts: requests issued back to back, responses in order
    // ------------------------------------------------------------------

    /// Reads every address, issuing AR as fast as the slave takes it, and
    /// returns (RDATA, RRESP) in order. Non-OKAY responses are returned,
    /// not raised.
    pub fn read_burst(&mut self, addrs: &[u32]) -> Result<Vec<(u32, Resp)>, AxiError> {
        for &a in addrs {
            self.check_addr(a)?;
        }
        let mut out = Vec::with_capacity(addrs.len());
        let mut next = 0;
        let mut ar_on = false;
        let mut progress = self.model.cycles();
        while out.len() < addrs.len() {
            if !ar_on && next < addrs.len() && self.go(AR) {
                ar_on = true;
                self.staged.arvalid = true;
                self.staged.araddr = addrs[next];
            }
            self.staged.rready = self.go(R);
            let s = self.step()?;
            if ar_on && s.arready {
                ar_on = false;
                next += 1;
                self.staged.arvalid = false;
                self.staged.araddr = JUNK_ADDR;
                progress = self.model.cycles();
            }
            if s.rvalid && s.rready {
                out.push((s.rdata, Resp::from_bits(u64::from(s.rresp))));
                self.stats.reads += 1;
                progress = self.model.cycles();
            }
            if out.len() < addrs.len() {
                self.timed_out(Op::Read, addrs[out.len()], progress)?;
            }
        }
        self.staged.rready = false;
        self.mon.check_balanced(self.model.cycles())?;
        Ok(out)
    }

    /// Writes every (address, data, strobe), AW and W each issued as fast
    /// as the slave takes them and independently of each other, and returns
    /// the responses in order.
    pub fn write_burst(&mut self, items: &[(u32, u32, u8)]) -> Result<Vec<Resp>, AxiError> {
        for &(a, _, strb) in items {
            self.check_addr(a)?;
            if strb > 0xF {
                return Err(AxiError::BadStrobe { strb });
            }
        }
        let mut out = Vec::with_capacity(items.len());
        let (mut next_aw, mut next_w) = (0, 0);
        let (mut aw_on, mut w_on) = (false, false);
        let mut progress = self.model.cycles();
        while out.len() < items.len() {
            if !aw_on && next_aw < items.len() && self.go(AW) {
                aw_on = true;
                self.staged.awvalid = true;
                self.staged.awaddr = items[next_aw].0;
            }
            if !w_on && next_w < items.len() && self.go(W) {
                w_on = true;
                self.staged.wvalid = true;
                self.staged.wdata = items[next_w].1;
                self.staged.wstrb = items[next_w].2;
            }
            self.staged.bready = self.go(B);
            let s = self.step()?;
            if aw_on && s.awready {
                aw_on = false;
                next_aw += 1;
                self.staged.awvalid = false;
                self.staged.awaddr = JUNK_ADDR;
                progress = self.model.cycles();
            }
            if w_on && s.wready {
                w_on = false;
                next_w += 1;
                self.staged.wvalid = false;
                self.staged.wdata = JUNK_DATA;
                self.staged.wstrb = 0;
                progress = self.model.cycles();
            }
            if s.bvalid && s.bready {
                out.push(Resp::from_bits(u64::from(s.bresp)));
                self.stats.writes += 1;
                progress = self.model.cycles();
            }
            if out.len() < items.len() {
                self.timed_out(Op::Write, items[out.len()].0, progress)?;
            }
        }
        self.staged.bready = false;
        self.mon.check_balanced(self.model.cycles())?;
        Ok(out)
    }
}

impl RegisterBus for AxiLiteMaster {
    type Error = AxiError;

    fn read32(&mut self, addr: u32) -> Result<u32, AxiError> {
        AxiLiteMaster::read32(self, addr)
    }

    fn write32(&mut self, addr: u32, value: u32) -> Result<(), AxiError> {
        AxiLiteMaster::write32(self, addr, value)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn ok_sample() -> Sample {
        Sample {
            aresetn: true,
            ..Sample::default()
        }
    }

    #[test]
    fn streams_are_independent_and_reproducible() {
        let mut a = Stream::new(7, 0);
        let mut b = Stream::new(7, 1);
        let mut a2 = Stream::new(7, 0);
        let xs: Vec<u64> = (0..8).map(|_| a.next()).collect();
        let ys: Vec<u64> = (0..8).map(|_| b.next()).collect();
        let zs: Vec<u64> = (0..8).map(|_| a2.next()).collect();
        assert_ne!(xs, ys);
        assert_eq!(xs, zs);
        let mut s = Stream::new(1, 2);
        let n = (0..10_000).filter(|_| s.go(30)).count();
        assert!((6_500..7_500).contains(&n), "{n}");
    }

    #[test]
    fn monitor_flags_each_rule() {
        // B without a request
        let mut m = Monitor::new();
        let s = Sample {
            bvalid: true,
            ..ok_sample()
        };
        assert!(matches!(
            m.sample(&s, 3),
            Err(AxiError::Protocol {
                cycle: 3,
                rule: Rule::BWithoutRequest,
                ..
            })
        ));
        // R without a request
        let mut m = Monitor::new();
        let s = Sample {
            rvalid: true,
            ..ok_sample()
        };
        assert!(matches!(
            m.sample(&s, 0),
            Err(AxiError::Protocol {
                rule: Rule::RWithoutRequest,
                ..
            })
        ));
        // AW dropped before READY
        let mut m = Monitor::new();
        let s = Sample {
            awvalid: true,
            awaddr: 0x10,
            ..ok_sample()
        };
        m.sample(&s, 0).expect("first");
        assert!(matches!(
            m.sample(&ok_sample(), 1),
            Err(AxiError::Protocol {
                rule: Rule::AwHeld,
                ..
            })
        ));
        // R data changed under backpressure, then EXOKAY
        let mut m = Monitor::new();
        let s = Sample {
            arvalid: true,
            arready: true,
            ..ok_sample()
        };
        m.sample(&s, 0).expect("ar");
        let r1 = Sample {
            rvalid: true,
            rdata: 1,
            ..ok_sample()
        };
        m.sample(&r1, 1).expect("r1");
        let r2 = Sample { rdata: 2, ..r1 };
        assert!(matches!(
            m.sample(&r2, 2),
            Err(AxiError::Protocol {
                rule: Rule::RHeld,
                ..
            })
        ));
        let mut m = Monitor::new();
        m.sample(&s, 0).expect("ar");
        let ex = Sample { rresp: 1, ..r1 };
        assert!(matches!(
            m.sample(&ex, 1),
            Err(AxiError::Protocol {
                rule: Rule::ExOkay,
                ..
            })
        ));
        // valids right after reset
        let mut m = Monitor::new();
        m.sample(&Sample::default(), 0).expect("reset cycle");
        let s = Sample {
            bvalid: true,
            ..ok_sample()
        };
        assert!(matches!(
            m.sample(&s, 1),
            Err(AxiError::Protocol {
                rule: Rule::ValidAfterReset,
                ..
            })
        ));
        // master valid during reset
        let mut m = Monitor::new();
        let s = Sample {
            arvalid: true,
            ..Sample::default()
        };
        assert!(matches!(
            m.sample(&s, 0),
            Err(AxiError::Protocol {
                rule: Rule::MasterValidInReset,
                ..
            })
        ));
        // unbalanced counts
        let mut m = Monitor::new();
        let s = Sample {
            awvalid: true,
            awready: true,
            ..ok_sample()
        };
        m.sample(&s, 0).expect("aw");
        assert!(matches!(
            m.check_balanced(1),
            Err(AxiError::Protocol {
                rule: Rule::CountMismatch,
                ..
            })
        ));
    }

    #[test]
    fn resp_codes_round_trip() {
        for b in 0..4u64 {
            assert_eq!(u64::from(Resp::from_bits(b).bits()), b);
        }
        assert_eq!(Resp::SlvErr.to_string(), "SLVERR (0b10)");
    }
}
