//! The bus recorder: turns the master's per-cycle [`Sample`]s into one
//! [`BusSample`] per completed transaction and bins it into the `bus`
//! covergroup (`ivisnav_model::funcov::bus`).
//!
//! It pairs each write's AW and W handshakes in order (AXI4-Lite keeps
//! the order of both channels), takes the register FSM's state from a port
//! of the top at the cycle the second half was accepted (a read: its AR
//! handshake), counts the cycles each channel's VALID waited for READY, and
//! closes the transaction at its B or R handshake. A reset drops whatever
//! is in flight.

use std::collections::VecDeque;

use ivisnav_model::funcov::bus::{BusSample, Order, WriteInfo};
use ivisnav_model::funcov::{groups, CoverError, Coverage};
use ivisnav_model::regs::State;

use super::monitor::Sample;

/// One accepted half of a write: (cycle, payload, wait).
#[derive(Debug, Clone, Copy)]
struct Half<T> {
    cycle: u64,
    payload: T,
    wait: u64,
}

/// Records the bus coverage of a run, one sample per cycle.
#[derive(Debug)]
pub struct BusRecorder {
    n: usize,
    cov: Coverage,
    error: Option<CoverError>,
    cycle: u64,
    aw_wait: u64,
    w_wait: u64,
    b_wait: u64,
    ar_wait: u64,
    r_wait: u64,
    aws: VecDeque<Half<u32>>,
    ws: VecDeque<Half<(u32, u8)>>,
    writes: VecDeque<BusSample>,
    reads: VecDeque<BusSample>,
}

/// One channel in one cycle: counts a cycle of VALID without READY into
/// `wait`, and at the handshake returns the wait it ended (and restarts it).
fn handshake(valid: bool, ready: bool, wait: &mut u64) -> Option<u64> {
    match (valid, ready) {
        (true, true) => Some(std::mem::take(wait)),
        (true, false) => {
            *wait += 1;
            None
        }
        _ => None,
    }
}

fn state_of(v: u8) -> State {
    match v & 3 {
        0 => State::Idle,
        1 => State::SendData,
        2 => State::Compute,
        _ => State::Done,
    }
}

impl BusRecorder {
    /// A recorder for a core with `n` beacons (the register map's size),
    /// with an empty coverage of the project's model.
    pub fn new(n: usize) -> BusRecorder {
        BusRecorder {
            n,
            cov: groups::coverage(),
            error: None,
            cycle: 0,
            aw_wait: 0,
            w_wait: 0,
            b_wait: 0,
            ar_wait: 0,
            r_wait: 0,
            aws: VecDeque::new(),
            ws: VecDeque::new(),
            writes: VecDeque::new(),
            reads: VecDeque::new(),
        }
    }

    /// The coverage so far, or the first error binning a sample (a bin
    /// the model lacks: a defect of this recorder).
    pub fn coverage(&self) -> Result<&Coverage, &CoverError> {
        match &self.error {
            Some(e) => Err(e),
            None => Ok(&self.cov),
        }
    }

    fn record(&mut self, s: BusSample) {
        if self.error.is_none() {
            if let Err(e) = s.sample_into(&mut self.cov, self.n) {
                self.error = Some(e);
            }
        }
    }

    /// One cycle: `s` as the slave saw it at the edge, `state` the FSM
    /// state port's value in that cycle (`None`: the top has no such
    /// port).
    pub fn observe(&mut self, s: &Sample, state: Option<u8>) {
        self.cycle += 1;
        if !s.aresetn {
            self.aw_wait = 0;
            self.w_wait = 0;
            self.b_wait = 0;
            self.ar_wait = 0;
            self.r_wait = 0;
            self.aws.clear();
            self.ws.clear();
            self.writes.clear();
            self.reads.clear();
            return;
        }
        let state = state.map(state_of);
        let cycle = self.cycle;
        // ---- write address and data
        if let Some(wait) = handshake(s.awvalid, s.awready, &mut self.aw_wait) {
            self.aws.push_back(Half {
                cycle,
                payload: s.awaddr,
                wait,
            });
        }
        if let Some(wait) = handshake(s.wvalid, s.wready, &mut self.w_wait) {
            self.ws.push_back(Half {
                cycle,
                payload: (s.wdata, s.wstrb),
                wait,
            });
        }
        // a write is taken when its second half is: this cycle, since the
        // halves pair as soon as both are in
        while let (Some(aw), Some(w)) = (self.aws.front().copied(), self.ws.front().copied()) {
            self.aws.pop_front();
            self.ws.pop_front();
            let order = match aw.cycle.cmp(&w.cycle) {
                std::cmp::Ordering::Less => Order::AddressFirst,
                std::cmp::Ordering::Greater => Order::DataFirst,
                std::cmp::Ordering::Equal => Order::Together,
            };
            self.writes.push_back(BusSample {
                addr: aw.payload,
                write: Some(WriteInfo {
                    data: w.payload.0,
                    strobe: w.payload.1,
                    order,
                    data_wait: w.wait,
                }),
                state,
                resp: 0,
                addr_wait: aw.wait,
                resp_wait: 0,
            });
        }
        // ---- write response
        if let Some(wait) = handshake(s.bvalid, s.bready, &mut self.b_wait) {
            if let Some(t) = self.writes.pop_front() {
                self.record(BusSample {
                    resp: s.bresp,
                    resp_wait: wait,
                    ..t
                });
            }
        }
        // ---- read address and data
        if let Some(wait) = handshake(s.arvalid, s.arready, &mut self.ar_wait) {
            self.reads.push_back(BusSample {
                addr: s.araddr,
                write: None,
                state,
                resp: 0,
                addr_wait: wait,
                resp_wait: 0,
            });
        }
        if let Some(wait) = handshake(s.rvalid, s.rready, &mut self.r_wait) {
            if let Some(t) = self.reads.pop_front() {
                self.record(BusSample {
                    resp: s.rresp,
                    resp_wait: wait,
                    ..t
                });
            }
        }
    }
}

#[cfg(test)]
mod recorder_tests {
    use super::*;
    use ivisnav_model::funcov::bus::BUS;
    use ivisnav_model::regs;

    fn idle() -> Sample {
        Sample {
            aresetn: true,
            ..Sample::default()
        }
    }

    #[test]
    fn a_data_first_write_with_waits_and_a_read() {
        let mut r = BusRecorder::new(6);
        // W first (one wait), then AW (two waits), then B held one cycle
        let mut s = idle();
        s.wvalid = true;
        s.wdata = 1;
        s.wstrb = 0x3;
        r.observe(&s, Some(1));
        s.wready = true;
        s.awvalid = true;
        s.awaddr = regs::h_addr(0, 0);
        r.observe(&s, Some(1));
        let mut s = idle();
        s.awvalid = true;
        s.awaddr = regs::h_addr(0, 0);
        r.observe(&s, Some(1));
        s.awready = true;
        r.observe(&s, Some(2));
        let mut s = idle();
        s.bvalid = true;
        r.observe(&s, Some(2));
        s.bready = true;
        s.bresp = 2;
        r.observe(&s, Some(2));
        // a read of STATUS, no waits
        let mut s = idle();
        s.arvalid = true;
        s.arready = true;
        s.araddr = regs::STATUS;
        r.observe(&s, Some(3));
        let mut s = idle();
        s.rvalid = true;
        s.rready = true;
        r.observe(&s, Some(3));
        let cov = r.coverage().expect("coverage");
        assert_eq!(cov.samples(BUS), Some(2));
        assert_eq!(cov.count(BUS, "order", "w_first"), Some(1));
        assert_eq!(cov.count(BUS, "data_wait", "1"), Some(1));
        assert_eq!(cov.count(BUS, "addr_wait", "2+"), Some(1));
        assert_eq!(cov.count(BUS, "addr_wait", "0"), Some(1));
        assert_eq!(cov.count(BUS, "resp_wait", "1"), Some(1));
        assert_eq!(cov.count(BUS, "strobe", "partial"), Some(1));
        assert_eq!(cov.count(BUS, "resp", "slverr"), Some(1));
        assert_eq!(
            cov.cross_count(BUS, "access_x_state", "write_input", "compute"),
            Some(1)
        );
        assert_eq!(
            cov.cross_count(BUS, "access_x_state", "read_status", "done"),
            Some(1)
        );
    }

    #[test]
    fn a_reset_drops_what_is_in_flight() {
        let mut r = BusRecorder::new(6);
        let mut s = idle();
        s.awvalid = true;
        s.awready = true;
        s.wvalid = true;
        s.wready = true;
        r.observe(&s, None);
        r.observe(&Sample::default(), None);
        let mut s = idle();
        s.bvalid = true;
        s.bready = true;
        r.observe(&s, None);
        assert_eq!(r.coverage().expect("coverage").samples(BUS), Some(0));
    }
}
