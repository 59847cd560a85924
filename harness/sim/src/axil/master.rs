//! The AXI4-Lite master [`AxiLiteMaster`]: the slave's port handles, the
//! values it drives, the cycle step (drive, settle, sample, check, clock),
//! reset and idle, single transactions, bursts, and the [`RegisterBus`]
//! implementation.

use ivisnav_model::bus::RegisterBus;

use super::config::{AxiConfig, Backpressure, Stats, Stream, WriteOrder};
use super::error::{AxiError, Op, Resp};
use super::monitor::{Monitor, Sample};
use super::recorder::BusRecorder;
use crate::{Model, ModelOptions, Port};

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

/// Called after every rising clock edge the master runs (transactions, idle and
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
    /// The bus covergroup's recorder and the FSM state port it reads.
    recorder: Option<(BusRecorder, Option<Port>)>,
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
            recorder: None,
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

    /// Starts recording the bus covergroup (`ivisnav_model::funcov::bus`)
    /// of every transaction from now on, for a register map of `n`
    /// beacons; `state_port` names the top's output that shows the
    /// register FSM's state (`o_regs_state` on `ivisnav_top`, `regs_state`
    /// on `regs_tb`), if it has one.
    pub fn record_bus(&mut self, n: usize, state_port: Option<&str>) -> Result<(), AxiError> {
        let port = match state_port {
            Some(name) => Some(self.model.port(name)?),
            None => None,
        };
        self.recorder = Some((BusRecorder::new(n), port));
        Ok(())
    }

    /// The bus recorder, once [`AxiLiteMaster::record_bus`] started it.
    pub fn bus_recorder(&self) -> Option<&BusRecorder> {
        self.recorder.as_ref().map(|(r, _)| r)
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
        // settle now, so that the outputs read before the first cycle are
        // those of these inputs; an error here comes back from the first
        // cycle's evaluations
        let _ = self.model.eval();
    }

    /// Applies what changed since the last cycle.
    fn apply(&mut self) {
        // (by reference: the port table is 20 handles, a copy per cycle)
        let (p, d, a, m) = (&self.p, &self.staged, &self.applied, &mut self.model);
        if d == a {
            return;
        }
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
        self.applied = *d;
    }

    /// Drives the staged inputs, settles, samples, checks, clocks. Returns
    /// the sample (what the slave saw at the edge just taken).
    fn step(&mut self) -> Result<Sample, AxiError> {
        // The falling half of the cycle settles the inputs applied here
        // (outputs that depend on them combinationally included), and the
        // sample is taken before the rising half: two evaluations a cycle.
        self.apply();
        self.model.edge(false)?;
        let (p, d, m) = (&self.p, &self.applied, &self.model);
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
        if let Some((rec, port)) = self.recorder.as_mut() {
            let state = port.map(|p| self.model.get(p) as u8);
            rec.observe(&s, state);
        }
        self.model.edge(true)?;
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

    /// One [`AxiLiteMaster::write_burst`]: AW and W back to back (one write
    /// a cycle when the slave keeps up). Every item is issued; the first
    /// non-OKAY response is the error.
    fn write_many(&mut self, items: &[(u32, u32)]) -> Result<(), AxiError> {
        let burst: Vec<(u32, u32, u8)> = items.iter().map(|&(a, d)| (a, d, 0xF)).collect();
        let resps = self.write_burst(&burst)?;
        match items.iter().zip(resps).find(|(_, r)| *r != Resp::Okay) {
            Some((&(addr, _), resp)) => Err(AxiError::WriteResponse { addr, resp }),
            None => Ok(()),
        }
    }

    /// One [`AxiLiteMaster::read_burst`]; the first non-OKAY response is
    /// the error.
    fn read_many(&mut self, addrs: &[u32]) -> Result<Vec<u32>, AxiError> {
        let got = self.read_burst(addrs)?;
        match addrs.iter().zip(&got).find(|(_, (_, r))| *r != Resp::Okay) {
            Some((&addr, &(_, resp))) => Err(AxiError::ReadResponse { addr, resp }),
            None => Ok(got.into_iter().map(|(v, _)| v).collect()),
        }
    }
}
