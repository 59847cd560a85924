//! Shared test bench of the `regs_tb` / `regs_tb_n8` tops (the register
//! block `ivisnav_regs` with a fake datapath, `rtl/tb/regs_tb.v`), used by
//! `axil_regs.rs` and `axil_random.rs`:
//!
//! - [`Tb`]: an `ivisnav_sim::axil::AxiLiteMaster` on the top plus handles
//!   on the bench's own ports (fake datapath delay and hold, irq, checker
//!   counters), with panicking read/write helpers;
//! - [`fill_inputs`] and the values it writes ([`h_val`], [`w_val`],
//!   [`y_val`]);
//! - [`Shadow`]: a model of the register file, the FSM and the fake
//!   datapath's answer, plus the byte-lane [`merge`] of a strobed write.

#![allow(dead_code)]

use ivisnav_model::regs::{self, ctrl, status, Config0, Config1, Reg, State};
use ivisnav_sim::axil::{AxiConfig, AxiLiteMaster, Resp};
use ivisnav_sim::Port;

// ----------------------------------------------------------------------
// test bench handle
// ----------------------------------------------------------------------

pub struct Tb {
    pub m: AxiLiteMaster,
    pub n: usize,
    pub fake_delay: Port,
    pub fake_hold: Port,
    pub fake_free: Port,
    pub irq: Port,
    pub core_busy: Port,
    pub start_count: Port,
    pub done_count: Port,
    pub run_latency: Port,
    pub tb_errors: Port,
    /// The fake datapath's read of the inputs (row, term) and its words.
    pub tb_row: Port,
    pub tb_term: Port,
    pub tb_h: Port,
    pub tb_w: Port,
    pub tb_y: Port,
    pub tb_w_diag: Port,
}

/// What the register file's read port gives for one (row, term): H's row
/// `term`, `W[row][term]`, `y[term]` and the diagonal-W bit.
pub type PortRead = ([u32; 6], u32, u32, bool);

impl Tb {
    pub fn open(top: &str, n: usize, cfg: AxiConfig) -> Tb {
        let m = AxiLiteMaster::open(top, cfg).expect("open regs_tb");
        let md = m.model();
        let fake_delay = md.input("fake_delay").expect("fake_delay");
        let fake_hold = md.input("fake_hold").expect("fake_hold");
        let fake_free = md.input("fake_free").expect("fake_free");
        let irq = md.port("irq").expect("irq");
        let core_busy = md.port("core_busy").expect("core_busy");
        let start_count = md.port("start_count").expect("start_count");
        let done_count = md.port("done_count").expect("done_count");
        let run_latency = md.port("run_latency").expect("run_latency");
        let tb_errors = md.port("tb_errors").expect("tb_errors");
        let tb_row = md.input("tb_row").expect("tb_row");
        let tb_term = md.input("tb_term").expect("tb_term");
        let tb_h = md.port("tb_h").expect("tb_h");
        let tb_w = md.port("tb_w").expect("tb_w");
        let tb_y = md.port("tb_y").expect("tb_y");
        let tb_w_diag = md.port("tb_w_diag").expect("tb_w_diag");
        let mut tb = Tb {
            m,
            n,
            fake_delay,
            fake_hold,
            fake_free,
            irq,
            core_busy,
            start_count,
            done_count,
            run_latency,
            tb_errors,
            tb_row,
            tb_term,
            tb_h,
            tb_w,
            tb_y,
            tb_w_diag,
        };
        tb.m.reset(2).expect("reset");
        tb
    }

    pub fn n6() -> Tb {
        Tb::open("regs_tb", 6, AxiConfig::default())
    }

    pub fn get(&self, p: Port) -> u64 {
        self.m.model().get(p)
    }

    pub fn set_delay(&mut self, d: u16) {
        let p = self.fake_delay;
        self.m.model_mut().set(p, u64::from(d));
    }

    /// The running fake datapath says it has read its inputs: fake_free
    /// high for one edge (it holds that until done). The shadow's
    /// [`Shadow::freed`] follows.
    pub fn free_inputs(&mut self) {
        let p = self.fake_free;
        self.m.model_mut().set(p, 1);
        self.m.idle(1).expect("idle");
        self.m.model_mut().set(p, 0);
    }

    pub fn set_hold(&mut self, hold: bool) {
        let p = self.fake_hold;
        self.m.model_mut().set(p, u64::from(hold));
    }

    pub fn rd(&mut self, addr: u32) -> u32 {
        self.m
            .read32(addr)
            .unwrap_or_else(|e| panic!("read 0x{addr:03X}: {e}"))
    }

    pub fn wr(&mut self, addr: u32, v: u32) {
        self.m
            .write32(addr, v)
            .unwrap_or_else(|e| panic!("write 0x{addr:03X}: {e}"));
    }

    pub fn status(&mut self) -> u32 {
        self.rd(regs::STATUS)
    }

    pub fn state(&mut self) -> State {
        State::from_status(self.status())
    }

    pub fn irq(&self) -> bool {
        self.get(self.irq) != 0
    }

    /// Idles until the fake datapath's done pulse has been counted.
    pub fn wait_done(&mut self, max: u32) -> u32 {
        let before = self.get(self.done_count);
        for k in 0..max {
            if self.get(self.done_count) != before {
                return k;
            }
            self.m.idle(1).expect("idle");
        }
        panic!("no done within {max} cycles");
    }

    pub fn errors(&self) -> u64 {
        self.get(self.tb_errors)
    }

    /// Sets the fake datapath's read address (row, term), and evaluates.
    pub fn set_read(&mut self, row: usize, term: usize) {
        let (r, t) = (self.tb_row, self.tb_term);
        self.m.model_mut().set(r, row as u64);
        self.m.model_mut().set(t, term as u64);
        self.m.model_mut().eval().expect("eval");
    }

    /// The read port's words at the address last set.
    pub fn port_read(&self) -> PortRead {
        let md = self.m.model();
        let hw = md.get_wide(self.tb_h);
        let mut h = [0u32; 6];
        h.copy_from_slice(&hw[..6]);
        (
            h,
            md.get(self.tb_w) as u32,
            md.get(self.tb_y) as u32,
            md.get(self.tb_w_diag) != 0,
        )
    }
}

/// The values written to the inputs by `fill_inputs`.
pub fn h_val(i: usize, j: usize) -> u32 {
    0x1000_0000 | ((i as u32) << 8) | j as u32
}
pub fn w_val(i: usize, j: usize) -> u32 {
    0x2000_0000 | ((i as u32) << 8) | j as u32
}
pub fn y_val(i: usize) -> u32 {
    0x3000_0000 | (0x0101_0000 * (i as u32 + 1)) | (i as u32)
}

pub fn fill_inputs(tb: &mut Tb) {
    let n = tb.n;
    for i in 0..n {
        for j in 0..regs::H_COLS {
            tb.wr(regs::h_addr(i, j), h_val(i, j));
        }
        for j in i..n {
            tb.wr(regs::w_addr(i, j), w_val(i, j));
        }
        tb.wr(regs::y_addr(i), y_val(i));
    }
}

// ----------------------------------------------------------------------
// shadow model of the register file and FSM
// ----------------------------------------------------------------------

#[derive(Clone, Debug)]
pub struct Shadow {
    pub n: usize,
    pub h: [[u32; regs::H_COLS]; regs::NMAX],
    pub w: [[u32; regs::NMAX]; regs::NMAX],
    pub y: [u32; regs::NMAX],
    pub x: [u32; regs::NX],
    pub p: [u32; regs::NP],
    pub state: State,
    pub irq_en: bool,
    pub flags: u32,
    pub passes: u32,
    pub cycles: u32,
    pub err_w: bool,
    pub err_s: bool,
    /// o_core_start pulses since ARESETN.
    pub starts: u16,
    /// In COMPUTE, the fake datapath has said it read its inputs
    /// (`Tb::free_inputs`): input writes are accepted for the next run.
    pub freed: bool,
    /// The fake datapath's read address (row, term), as `Tb::set_read`.
    pub read_at: (usize, usize),
    /// What the fake datapath's results read, as of the START edge.
    pub snap: PortRead,
}

pub fn merge(old: u32, data: u32, strb: u8) -> u32 {
    let mut v = old;
    for lane in 0..4 {
        if strb >> lane & 1 != 0 {
            let m = 0xFFu32 << (8 * lane);
            v = (v & !m) | (data & m);
        }
    }
    v
}

impl Shadow {
    pub fn new(n: usize) -> Shadow {
        Shadow {
            n,
            h: [[0; regs::H_COLS]; regs::NMAX],
            w: [[0; regs::NMAX]; regs::NMAX],
            y: [0; regs::NMAX],
            x: [0; regs::NX],
            p: [0; regs::NP],
            state: State::Idle,
            irq_en: false,
            flags: 0,
            passes: 0,
            cycles: 0,
            err_w: false,
            err_s: false,
            starts: 0,
            freed: false,
            read_at: (0, 0),
            snap: ([0; 6], 0, 0, true),
        }
    }

    /// ARESETN (the bench's read address is an input of the bench: it stays).
    pub fn reset(&mut self) {
        let read_at = self.read_at;
        *self = Shadow::new(self.n);
        self.read_at = read_at;
    }

    pub fn soft_reset(&mut self) {
        let (irq_en, starts, read_at) = (self.irq_en, self.starts, self.read_at);
        self.reset();
        self.irq_en = irq_en;
        self.starts = starts;
        self.read_at = read_at;
    }

    /// The register file's read port at (row, term): 0 for a row or term
    /// of N or more; W read from its upper triangle.
    pub fn port(&self, row: usize, term: usize) -> PortRead {
        let n = self.n;
        let h = if term < n { self.h[term] } else { [0; 6] };
        let w = if row < n && term < n {
            self.w_full(row, term)
        } else {
            0
        };
        let y = if term < n { self.y[term] } else { 0 };
        let diag = (0..n).all(|i| (i + 1..n).all(|j| self.w[i][j] == 0));
        (h, w, y, diag)
    }

    pub fn w_full(&self, i: usize, j: usize) -> u32 {
        if j >= i {
            self.w[i][j]
        } else {
            self.w[j][i]
        }
    }

    pub fn status(&self) -> u32 {
        self.state.code() << status::STATE_LSB
            | u32::from(self.state == State::Compute && self.freed) << status::INPUTS_FREE_BIT
            | self.flags << status::FLAGS_SHIFT
            | u32::from(self.err_w) << status::ERR_WRITE_BUSY_BIT
            | u32::from(self.err_s) << status::ERR_START_BUSY_BIT
    }

    pub fn irq(&self) -> bool {
        self.state == State::Done && self.irq_en
    }

    pub fn read(&self, addr: u32) -> (u32, Resp) {
        let Some(r) = regs::decode(addr, self.n) else {
            return (0, Resp::DecErr);
        };
        let v = match r {
            Reg::Id => regs::ID_VALUE,
            Reg::Config0 => Config0 {
                n: self.n as u8,
                iters: 3,
                in_frac: 31,
                x_frac: 35,
            }
            .to_word(),
            Reg::Config1 => Config1 {
                g_frac: 44,
                a_frac: 41,
                res_frac: (41 + ivisnav_model::core_model::A_EXT + 35) as u8,
                iters_max: ivisnav_model::core_model::MAX_ITERS as u8,
            }
            .to_word(),
            Reg::Config2 => 0,
            Reg::Ctrl => u32::from(self.irq_en) << ctrl::IRQ_EN_BIT,
            Reg::Status => self.status(),
            Reg::Cycles => self.cycles,
            Reg::Passes => self.passes,
            Reg::H { i, j } => self.h[i][j],
            Reg::W { i, j } => self.w_full(i, j),
            Reg::Y { i } => self.y[i],
            Reg::X { j } => self.x[j],
            Reg::P { k } => self.p[k],
        };
        (v, Resp::Okay)
    }

    pub fn write(&mut self, addr: u32, data: u32, strb: u8) -> Resp {
        let Some(r) = regs::decode(addr, self.n) else {
            return Resp::DecErr;
        };
        if r == Reg::Ctrl {
            if strb & 1 != 0 {
                self.ctrl(data);
            }
            return Resp::Okay;
        }
        if !r.is_input() {
            return Resp::SlvErr;
        }
        if self.state == State::Compute && !self.freed {
            self.err_w = true;
            return Resp::SlvErr;
        }
        let slot = match r {
            Reg::H { i, j } => &mut self.h[i][j],
            Reg::W { i, j } => &mut self.w[i][j],
            Reg::Y { i } => &mut self.y[i],
            _ => unreachable!("inputs are H, W upper, y"),
        };
        *slot = merge(*slot, data, strb);
        if self.state != State::Compute {
            self.state = State::SendData;
        }
        Resp::Okay
    }

    pub fn ctrl(&mut self, data: u32) {
        self.irq_en = data & ctrl::IRQ_EN != 0;
        if data & ctrl::SOFT_RESET != 0 {
            self.soft_reset();
            return;
        }
        if data & ctrl::CLEAR != 0 {
            self.err_w = false;
            self.err_s = false;
            if self.state == State::Done {
                self.state = State::Idle;
            }
        }
        if data & ctrl::START != 0 {
            if self.state == State::Compute {
                self.err_s = true;
            } else {
                self.state = State::Compute;
                self.flags = 0;
                self.starts = self.starts.wrapping_add(1);
                self.freed = false;
                self.snap = self.port(self.read_at.0, self.read_at.1);
            }
        }
    }

    /// The fake datapath finished a run that took `cycles` (CYCLES).
    pub fn finish(&mut self, cycles: u32) {
        assert_eq!(self.state, State::Compute);
        let (h, w, y, _) = self.snap;
        for (xj, hj) in self.x.iter_mut().zip(h) {
            *xj = hj ^ y;
        }
        for (k, pk) in self.p.iter_mut().enumerate() {
            *pk = w.wrapping_add(k as u32);
        }
        self.flags = y & 0x1F;
        self.passes = ((y >> 8) & 0xFF) ^ 3;
        self.cycles = cycles;
        self.state = State::Done;
    }
}
