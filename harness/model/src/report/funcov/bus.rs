//! The bus covergroup: what the AXI4-Lite traffic of a campaign reached.
//!
//! One [`BusSample`] per completed transaction (a write at its B handshake,
//! a read at its R handshake), built by the AXI4-Lite master of the
//! simulation crate from the cycles it ran (`ivisnav_sim::axil`, its bus
//! recorder). Its points:
//! - `access`: the operation and the kind of register (inputs H, W's upper
//!   triangle and y; CTRL; STATUS; the results x and P; the information
//!   registers ID, CONFIG0..2, CYCLES, PASSES; W's mirrored lower triangle;
//!   an address with no register);
//! - `state`: the register block's FSM state when the slave took the
//!   transaction (a write: the cycle its second half, AW or W, was
//!   accepted; a read: its AR handshake);
//! - `order`: which half of a write the slave took first, or both in one
//!   cycle;
//! - `strobe`: a write's byte lanes: all four, some, none;
//! - `ctrl`: the command of a CTRL write with lane 0 (nothing, START,
//!   CLEAR, both, SOFT_RESET, SOFT_RESET with START or CLEAR);
//! - `resp`: OKAY or SLVERR (DECERR is its own bin);
//! - `addr_wait`, `data_wait`, `resp_wait`: cycles the channel waited
//!   (AW or AR for VALID's READY; W for a write's data; B or R with VALID
//!   high and READY low: backpressure from the master);
//!
//! and the crosses `access_x_state` (for example an input written during
//! COMPUTE, the result read in DONE), `ctrl_x_state` (START during COMPUTE,
//! CLEAR and START together from DONE, SOFT_RESET mid-run) and
//! `order_x_strobe`.
//!
//! The goals are what `axil_random`'s 100k-transaction run reaches; its
//! test asserts that the group closes.

use super::{Bin, CoverError, Coverage, Covergroup, Coverpoint, Cross};
use crate::regs::{self, ctrl, Access, Reg, State};

/// The bus group.
pub const BUS: &str = "bus";

/// The `access` bins.
pub const ACCESS: [&str; 12] = [
    "read_input",
    "read_mirror",
    "read_ctrl",
    "read_status",
    "read_result",
    "read_info",
    "read_unmapped",
    "write_input",
    "write_mirror",
    "write_ctrl",
    "write_readonly",
    "write_unmapped",
];

/// The `state` bins (the register FSM, as STATUS[1:0] reads it).
pub const STATES: [&str; 4] = ["idle", "send_data", "compute", "done"];

/// The `ctrl` bins.
pub const CTRL_CMDS: [&str; 6] = [
    "none",
    "start",
    "clear",
    "clear_start",
    "soft_reset",
    "soft_reset_other",
];

/// The bins of the wait points.
pub const WAITS: [&str; 3] = ["0", "1", "2+"];

/// A write's order: the half the slave accepted first.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub enum Order {
    /// AW was accepted in an earlier cycle than W.
    AddressFirst,
    /// W was accepted in an earlier cycle than AW.
    DataFirst,
    /// Both in the same cycle.
    Together,
}

impl Order {
    /// The `order` bin.
    pub fn name(self) -> &'static str {
        match self {
            Order::AddressFirst => "aw_first",
            Order::DataFirst => "w_first",
            Order::Together => "together",
        }
    }
}

/// A write's specifics.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub struct WriteInfo {
    /// WDATA.
    pub data: u32,
    /// WSTRB.
    pub strobe: u8,
    /// Which half was taken first.
    pub order: Order,
    /// Cycles W was valid and not ready.
    pub data_wait: u64,
}

/// What one completed transaction contributes to [`BUS`].
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub struct BusSample {
    /// The byte address (AWADDR or ARADDR).
    pub addr: u32,
    /// The write's data, strobe and order; `None` for a read.
    pub write: Option<WriteInfo>,
    /// The FSM state when the slave took it; `None` when the top does not
    /// show it (the point is then left out).
    pub state: Option<State>,
    /// The response code (BRESP or RRESP).
    pub resp: u8,
    /// Cycles AW (a write) or AR (a read) was valid and not ready.
    pub addr_wait: u64,
    /// Cycles B (a write) or R (a read) was valid and not ready.
    pub resp_wait: u64,
}

fn wait_bin(w: u64) -> &'static str {
    match w {
        0 => "0",
        1 => "1",
        _ => "2+",
    }
}

fn state_bin(s: State) -> &'static str {
    match s {
        State::Idle => "idle",
        State::SendData => "send_data",
        State::Compute => "compute",
        State::Done => "done",
    }
}

impl BusSample {
    /// The `access` bin of this transaction on a core with `n` beacons.
    pub fn access(&self, n: usize) -> &'static str {
        let reg = regs::decode(self.addr, n);
        let kind = match reg {
            None => "unmapped",
            Some(Reg::Ctrl) => "ctrl",
            Some(Reg::Status) => "status",
            Some(Reg::X { .. } | Reg::P { .. }) => "result",
            Some(r) if r.is_input() => "input",
            Some(r) if r.access() == Access::Mirror => "mirror",
            Some(_) => "info",
        };
        match (self.write.is_some(), kind) {
            (false, "unmapped") => "read_unmapped",
            (false, "ctrl") => "read_ctrl",
            (false, "status") => "read_status",
            (false, "result") => "read_result",
            (false, "input") => "read_input",
            (false, "mirror") => "read_mirror",
            (false, _) => "read_info",
            (true, "unmapped") => "write_unmapped",
            (true, "ctrl") => "write_ctrl",
            (true, "input") => "write_input",
            (true, "mirror") => "write_mirror",
            (true, _) => "write_readonly",
        }
    }

    /// The `ctrl` bin of a CTRL write that has byte lane 0 (the only lane
    /// CTRL's bits live in); `None` otherwise.
    pub fn ctrl_command(&self, n: usize) -> Option<&'static str> {
        let w = self.write?;
        if regs::decode(self.addr, n) != Some(Reg::Ctrl) || w.strobe & 1 == 0 {
            return None;
        }
        let start = w.data & ctrl::START != 0;
        let clear = w.data & ctrl::CLEAR != 0;
        Some(if w.data & ctrl::SOFT_RESET != 0 {
            if start || clear {
                "soft_reset_other"
            } else {
                "soft_reset"
            }
        } else {
            match (start, clear) {
                (false, false) => "none",
                (true, false) => "start",
                (false, true) => "clear",
                (true, true) => "clear_start",
            }
        })
    }

    /// The sample's (point, bin) values on a core with `n` beacons.
    pub fn values(&self, n: usize) -> Vec<(&'static str, &'static str)> {
        let mut v = vec![
            ("access", self.access(n)),
            (
                "resp",
                match self.resp {
                    0 => "okay",
                    2 => "slverr",
                    3 => "decerr",
                    _ => "exokay",
                },
            ),
            ("addr_wait", wait_bin(self.addr_wait)),
            ("resp_wait", wait_bin(self.resp_wait)),
        ];
        if let Some(s) = self.state {
            v.push(("state", state_bin(s)));
        }
        if let Some(w) = self.write {
            v.push(("order", w.order.name()));
            v.push((
                "strobe",
                match w.strobe & 0xF {
                    0xF => "full",
                    0 => "none",
                    _ => "partial",
                },
            ));
            v.push(("data_wait", wait_bin(w.data_wait)));
        }
        if let Some(c) = self.ctrl_command(n) {
            v.push(("ctrl", c));
        }
        v
    }

    /// Adds this transaction to `cov`'s [`BUS`] group.
    pub fn sample_into(&self, cov: &mut Coverage, n: usize) -> Result<(), CoverError> {
        cov.sample(BUS, &self.values(n))
    }
}

fn point(name: &str, names: &[&str], goal: impl Fn(&str) -> u64) -> Coverpoint {
    Coverpoint {
        name: name.to_string(),
        bins: names
            .iter()
            .map(|n| Bin {
                name: n.to_string(),
                goal: goal(n),
            })
            .collect(),
    }
}

/// The bus group.
pub fn bus_group() -> Covergroup {
    // (a read of W's lower triangle reads the mirrored value: a bin of its
    // own, since the slave decodes it apart)
    let access_x_state = ACCESS.iter().fold(
        Cross::new("access_x_state", "access", "state", 10),
        |x, a| match *a {
            // (information and unmapped registers answer the same in every
            // state, and mirrored, read-only and unmapped writes are
            // refused in every state: a map, not goals)
            "read_info" | "read_unmapped" | "read_mirror" | "write_readonly" | "write_unmapped"
            | "write_mirror" => STATES.iter().fold(x, |x, s| {
                x.ignore(*a, *s, "answered the same in every state")
            }),
            _ => x,
        },
    );
    Covergroup {
        name: BUS.to_string(),
        points: vec![
            point("access", &ACCESS, |_| 100),
            point("state", &STATES, |_| 100),
            point("order", &["aw_first", "w_first", "together"], |_| 100),
            point("strobe", &["full", "partial", "none"], |_| 100),
            // (SOFT_RESET is rare by design in a random run: it resets the
            // whole file)
            point("ctrl", &CTRL_CMDS, |c| {
                if c.starts_with("soft_reset") {
                    10
                } else {
                    100
                }
            }),
            // (EXOKAY is a protocol violation for AXI4-Lite, caught by the
            // monitor; DECERR the slave never gives: informational)
            point("resp", &["okay", "slverr", "decerr", "exokay"], |r| {
                if matches!(r, "okay" | "slverr") {
                    100
                } else {
                    0
                }
            }),
            point("addr_wait", &WAITS, |_| 100),
            point("data_wait", &WAITS, |_| 100),
            point("resp_wait", &WAITS, |_| 100),
        ],
        crosses: vec![
            access_x_state,
            Cross::new("ctrl_x_state", "ctrl", "state", 3),
            Cross::new("order_x_strobe", "order", "strobe", 10),
            Cross::new("access_x_resp", "access", "resp", 0),
        ],
    }
}

#[cfg(test)]
mod bus_tests {
    use super::*;
    use crate::funcov::groups;

    fn write(addr: u32, data: u32, strobe: u8) -> BusSample {
        BusSample {
            addr,
            write: Some(WriteInfo {
                data,
                strobe,
                order: Order::Together,
                data_wait: 0,
            }),
            state: Some(State::Compute),
            resp: 0,
            addr_wait: 0,
            resp_wait: 3,
        }
    }

    #[test]
    fn accesses_and_commands_are_binned() {
        let h = regs::h_addr(0, 0);
        assert_eq!(write(h, 1, 0xF).access(6), "write_input");
        assert_eq!(write(regs::w_addr(2, 1), 1, 0xF).access(6), "write_mirror");
        assert_eq!(write(regs::w_addr(1, 2), 1, 0xF).access(6), "write_input");
        assert_eq!(write(regs::x_addr(0), 1, 0xF).access(6), "write_readonly");
        assert_eq!(write(regs::ID, 1, 0xF).access(6), "write_readonly");
        // (H's row 6 exists on N = 8 only)
        assert_eq!(
            write(regs::h_addr(6, 0), 1, 0xF).access(6),
            "write_unmapped"
        );
        assert_eq!(write(regs::h_addr(6, 0), 1, 0xF).access(8), "write_input");
        let mut r = write(regs::p_addr(3), 0, 0);
        r.write = None;
        assert_eq!(r.access(6), "read_result");
        assert_eq!(r.ctrl_command(6), None);
        let c = |d, s| write(regs::CTRL, d, s).ctrl_command(6);
        assert_eq!(c(ctrl::START | ctrl::CLEAR, 0xF), Some("clear_start"));
        assert_eq!(
            c(ctrl::START | ctrl::SOFT_RESET, 0x1),
            Some("soft_reset_other")
        );
        assert_eq!(c(ctrl::SOFT_RESET, 0x1), Some("soft_reset"));
        assert_eq!(c(ctrl::IRQ_EN, 0x1), Some("none"));
        assert_eq!(c(ctrl::START, 0xE), None, "lane 0 off: no command");
    }

    #[test]
    fn a_sample_hits_its_bins_and_crosses() {
        let mut cov = groups::coverage();
        write(regs::CTRL, ctrl::START, 0xF)
            .sample_into(&mut cov, 6)
            .expect("sample");
        assert_eq!(cov.count(BUS, "ctrl", "start"), Some(1));
        assert_eq!(cov.count(BUS, "resp_wait", "2+"), Some(1));
        assert_eq!(cov.count(BUS, "order", "together"), Some(1));
        assert_eq!(
            cov.cross_count(BUS, "ctrl_x_state", "start", "compute"),
            Some(1)
        );
        assert_eq!(
            cov.cross_count(BUS, "access_x_state", "write_ctrl", "compute"),
            Some(1)
        );
        // a read has no write bins
        let mut r = write(regs::STATUS, 0, 0);
        r.write = None;
        r.state = None;
        r.sample_into(&mut cov, 6).expect("sample");
        assert_eq!(cov.count(BUS, "access", "read_status"), Some(1));
        assert_eq!(cov.samples(BUS), Some(2));
        assert_eq!(cov.count(BUS, "strobe", "full"), Some(1));
    }
}
