//! `ivisnav_regs` (the AXI4-Lite register file, control FSM and interrupt)
//! through the `regs_tb` top, with its fake datapath, driven by the
//! AXI4-Lite master of `ivisnav_sim::axil` with the protocol monitor on
//! every cycle: the directed tests.
//!
//! - every register reads back what it should: inputs (with partial
//!   strobes), the W mirror, ID/CONFIG, read-only errors, DECERR holes;
//! - the FSM and the fake datapath round trip (results, flags, CYCLES);
//! - the interrupt; busy writes and START while busy; ARESETN and
//!   SOFT_RESET in the middle of a run;
//! - the Verilog map (`localparam` lines) equals `ivisnav_model::regs`.
//!
//! Bursts, write orders under backpressure and the randomized runs are in
//! `axil_random.rs`; the bench (`Tb`, `Shadow`) is in `common/axil_tb.rs`.
//!
//! The fake datapath (see `rtl/tb/regs_tb.v`) reports, when it finishes,
//! `x[j] = H[0][j] ^ y[j]`, `P[k] = W[0][k % N] + k`, `flags = y[0] & 7`
//! and `passes = (y[1] & 0xFF) ^ 3`; without `fake_hold`, CYCLES is
//! `fake_delay + 3`.

use std::path::Path;

use ivisnav_model::bus::RegisterBus;
use ivisnav_model::regs::{self, ctrl, status, Config0, Config1, Reg, State};
use ivisnav_sim::axil::{AxiConfig, AxiError, Backpressure, Op, Resp, Rule};

mod common;
use common::axil_tb::{fill_inputs, h_val, merge, w_val, y_val, Shadow, Tb};

// ----------------------------------------------------------------------
// directed tests
// ----------------------------------------------------------------------

#[test]
fn id_and_config_read_back() {
    for (top, n) in [("regs_tb", 6usize), ("regs_tb_n8", 8)] {
        let mut tb = Tb::open(top, n, AxiConfig::default());
        assert_eq!(tb.rd(regs::ID), regs::ID_VALUE);
        let c0 = Config0::from_word(tb.rd(regs::CONFIG0));
        assert_eq!(
            c0,
            Config0 {
                n: n as u8,
                iters: 3,
                in_frac: 31,
                x_frac: 35
            }
        );
        let c1 = Config1::from_word(tb.rd(regs::CONFIG1));
        assert_eq!(
            c1,
            Config1 {
                g_frac: 44,
                a_frac: 41,
                res_frac: (41 + ivisnav_model::core_model::A_EXT + 35) as u8,
                iters_max: ivisnav_model::core_model::MAX_ITERS as u8
            }
        );
        assert_eq!(tb.rd(regs::CONFIG2), 0, "LAT_NOMINAL default");
        // reset values
        assert_eq!(tb.rd(regs::CTRL), 0);
        assert_eq!(tb.rd(regs::STATUS), 0);
        assert_eq!(tb.rd(regs::CYCLES), 0);
        assert_eq!(tb.rd(regs::PASSES), 0);
        for r in regs::all(n) {
            if !matches!(r, Reg::Id | Reg::Config0 | Reg::Config1) {
                assert_eq!(tb.rd(r.addr()), 0, "{r:?} after reset");
            }
        }
    }
}

#[test]
fn inputs_read_back_with_mirror_and_partial_strobes() {
    for (top, n) in [("regs_tb", 6usize), ("regs_tb_n8", 8)] {
        let mut tb = Tb::open(top, n, AxiConfig::default());
        fill_inputs(&mut tb);
        assert_eq!(tb.state(), State::SendData);
        for i in 0..n {
            for j in 0..regs::H_COLS {
                assert_eq!(tb.rd(regs::h_addr(i, j)), h_val(i, j));
            }
            for j in 0..n {
                let want = if j >= i { w_val(i, j) } else { w_val(j, i) };
                assert_eq!(tb.rd(regs::w_addr(i, j)), want, "W[{i}][{j}]");
            }
            assert_eq!(tb.rd(regs::y_addr(i)), y_val(i));
        }
        // address bits [1:0] are ignored
        assert_eq!(tb.rd(regs::h_addr(1, 2) | 3), h_val(1, 2));
        // partial writes, every strobe pattern, on each block
        for (k, addr) in [
            regs::h_addr(n - 1, 5),
            regs::w_addr(1, n - 1),
            regs::y_addr(2),
        ]
        .into_iter()
        .enumerate()
        {
            let mut v = tb.rd(addr);
            for strb in 0u8..16 {
                let data = 0xA5C3_0F96u32.rotate_left(strb as u32 + 7 * k as u32);
                tb.m.write32_strb(addr, data, strb).expect("partial write");
                v = merge(v, data, strb);
                assert_eq!(tb.rd(addr), v, "0x{addr:03X} strb {strb:#x}");
            }
        }
        // the mirror follows a partial write to the upper triangle
        tb.m.write32_strb(regs::w_addr(0, 3), 0x0000_7700, 0b0010)
            .expect("partial");
        assert_eq!(tb.rd(regs::w_addr(3, 0)), tb.rd(regs::w_addr(0, 3)));
        assert_eq!(tb.errors(), 0, "tb checkers");
    }
}

#[test]
fn read_only_registers_mirror_and_holes() {
    for (top, n) in [("regs_tb", 6usize), ("regs_tb_n8", 8)] {
        let mut tb = Tb::open(top, n, AxiConfig::default());
        fill_inputs(&mut tb);
        tb.wr(regs::CTRL, ctrl::CLEAR); // leaves SEND_DATA alone
        let before: Vec<(u32, u32)> = regs::all(n)
            .into_iter()
            .map(|r| (r.addr(), tb.rd(r.addr())))
            .collect();
        // writes to read-only registers and to the W lower triangle: SLVERR
        let mut ro = vec![
            regs::ID,
            regs::CONFIG0,
            regs::CONFIG1,
            regs::CONFIG2,
            regs::STATUS,
            regs::CYCLES,
            regs::PASSES,
            regs::w_addr(1, 0),
            regs::w_addr(n - 1, n - 2),
        ];
        ro.extend((0..regs::NX).map(regs::x_addr));
        ro.extend((0..regs::NP).map(regs::p_addr));
        for &a in &ro {
            match tb.m.write32(a, 0xFFFF_FFFF) {
                Err(AxiError::WriteResponse {
                    addr,
                    resp: Resp::SlvErr,
                }) => assert_eq!(addr, a),
                other => panic!("write 0x{a:03X}: expected SLVERR, got {other:?}"),
            }
        }
        // holes: DECERR on read and write, rows >= N included
        let mut holes = vec![
            0x020,
            0x0FC,
            regs::h_addr(n, 0),
            regs::h_addr(31, 5),
            regs::w_addr(0, n),
            regs::w_addr(n, 0),
            regs::w_addr(15, 15),
            regs::y_addr(n),
            regs::y_addr(255),
            regs::x_addr(regs::NX),
            0xC3C,
            regs::p_addr(regs::NP),
            0xFFC,
        ];
        if n == 16 {
            holes.retain(|&a| regs::decode(a, n).is_none());
        }
        for &a in &holes {
            assert_eq!(regs::decode(a, n), None, "0x{a:03X} is a hole");
            match tb.m.read32(a) {
                Err(AxiError::ReadResponse {
                    addr,
                    resp: Resp::DecErr,
                }) => assert_eq!(addr, a),
                other => panic!("read 0x{a:03X}: expected DECERR, got {other:?}"),
            }
            let (v, resp) = tb.m.read32_resp(a).expect("read");
            assert_eq!((v, resp), (0, Resp::DecErr));
            assert_eq!(
                tb.m.write32_resp(a, 0x1234_5678, 0xF).expect("write"),
                Resp::DecErr
            );
        }
        // nothing changed, no state change
        for (a, v) in before {
            assert_eq!(tb.rd(a), v, "0x{a:03X} changed");
        }
        assert_eq!(tb.state(), State::SendData);
        // errors of the master itself
        assert!(matches!(
            tb.m.read32(0x1000),
            Err(AxiError::AddressRange {
                addr: 0x1000,
                bits: 12
            })
        ));
        assert!(matches!(
            tb.m.write32_strb(regs::y_addr(0), 0, 0x10),
            Err(AxiError::BadStrobe { strb: 0x10 })
        ));
    }
}

#[test]
fn fsm_and_fake_datapath_round_trip() {
    for (top, n) in [("regs_tb", 6usize), ("regs_tb_n8", 8)] {
        let mut tb = Tb::open(top, n, AxiConfig::default());
        let mut sh = Shadow::new(n);
        assert_eq!(tb.state(), State::Idle);
        fill_inputs(&mut tb);
        for i in 0..n {
            for j in 0..regs::H_COLS {
                sh.write(regs::h_addr(i, j), h_val(i, j), 0xF);
            }
            for j in i..n {
                sh.write(regs::w_addr(i, j), w_val(i, j), 0xF);
            }
            sh.write(regs::y_addr(i), y_val(i), 0xF);
        }
        assert_eq!(tb.state(), State::SendData);
        for (run, delay) in [0u16, 1, 7, 50, 3].into_iter().enumerate() {
            // make the flags differ run to run
            let y0 = y_val(0) & !7 | (run as u32 % 8);
            tb.wr(regs::y_addr(0), y0);
            sh.write(regs::y_addr(0), y0, 0xF);
            tb.set_delay(delay);
            tb.set_hold(true);
            tb.wr(regs::CTRL, ctrl::START);
            sh.ctrl(ctrl::START);
            // COMPUTE: flags cleared, previous results still readable
            let st = tb.status();
            assert_eq!(State::from_status(st), State::Compute, "run {run}");
            assert_eq!(st & status::FLAGS_MASK, 0);
            assert_eq!(tb.rd(regs::x_addr(0)), sh.x[0]);
            assert_eq!(tb.rd(regs::CYCLES), sh.cycles);
            tb.m.idle(u32::from(delay) + 10).expect("idle");
            assert_eq!(tb.state(), State::Compute, "held");
            // held for at least the idle time plus the four reads
            let held = u32::from(delay) + 10 + 4 * 2;
            tb.set_hold(false);
            tb.wait_done(100);
            let lat = tb.get(tb.run_latency) as u32;
            sh.finish(lat + 1);
            assert!(lat + 1 >= held, "CYCLES {} < {held}", lat + 1);
            for r in regs::all(n) {
                assert_eq!(tb.m.read32_resp(r.addr()).expect("read"), sh.read(r.addr()));
            }
            // without hold, CYCLES = delay + 3 exactly
            tb.wr(regs::CTRL, ctrl::START);
            sh.ctrl(ctrl::START);
            tb.wait_done(u32::from(delay) + 20);
            assert_eq!(tb.rd(regs::CYCLES), u32::from(delay) + 3, "delay {delay}");
            assert_eq!(
                tb.get(tb.run_latency) as u32 + 1,
                u32::from(delay) + 3,
                "TB latency"
            );
            sh.finish(u32::from(delay) + 3);
            assert_eq!(tb.state(), State::Done);
            let st = tb.status();
            assert_eq!(
                (st & status::FLAGS_MASK) >> status::FLAGS_SHIFT,
                run as u32 % 8
            );
            // the fake read row 0, term 0: H's row 0, W[0][0] and y_0
            assert_eq!(tb.rd(regs::PASSES), ((y0 >> 8) & 0xFF) ^ 3);
            for j in 0..regs::NX {
                assert_eq!(tb.rd(regs::x_addr(j)), h_val(0, j) ^ y0);
            }
            for k in 0..regs::NP {
                assert_eq!(tb.rd(regs::p_addr(k)), w_val(0, 0).wrapping_add(k as u32));
            }
            // DONE -> CLEAR -> IDLE, results stay
            match run % 3 {
                0 => {
                    tb.wr(regs::CTRL, ctrl::CLEAR);
                    sh.ctrl(ctrl::CLEAR);
                    assert_eq!(tb.state(), State::Idle);
                }
                1 => {
                    // DONE -> input write -> SEND_DATA
                    tb.wr(regs::h_addr(2, 2), h_val(2, 2));
                    sh.write(regs::h_addr(2, 2), h_val(2, 2), 0xF);
                    assert_eq!(tb.state(), State::SendData);
                }
                _ => {} // DONE -> START directly on the next run
            }
            for r in regs::all(n) {
                assert_eq!(tb.m.read32_resp(r.addr()).expect("read"), sh.read(r.addr()));
            }
        }
        assert_eq!(tb.get(tb.start_count), 10);
        assert_eq!(tb.get(tb.done_count), 10);
        assert_eq!(tb.errors(), 0, "tb checkers");
    }
}

#[test]
fn start_with_no_data_is_accepted() {
    let mut tb = Tb::n6();
    tb.set_delay(4);
    assert_eq!(tb.state(), State::Idle);
    tb.wr(regs::CTRL, ctrl::START);
    assert_eq!(tb.state(), State::Compute);
    tb.wait_done(50);
    assert_eq!(tb.state(), State::Done);
    assert_eq!(tb.rd(regs::CYCLES), 7);
    for j in 0..regs::NX {
        assert_eq!(tb.rd(regs::x_addr(j)), 0);
    }
    assert_eq!(tb.rd(regs::PASSES), 3);
    assert_eq!(tb.get(tb.start_count), 1);
}

/// The input bank stores a write at the edge after the one that performs
/// it: a START performed at the very next edge (a write burst, one
/// transaction a cycle) still runs on that word. The fake datapath reads
/// W[0][1], H's row 1 and y_1 at START; the run's P and x show them.
#[test]
fn a_start_right_after_an_input_write_sees_it() {
    let mut tb = Tb::n6();
    tb.set_delay(2);
    tb.set_read(0, 1);
    for (k, (w01, h13, y1)) in [
        (0x1234_5601u32, 0xA5A5_0001u32, 0x0000_0300u32),
        (0x0BAD_F00D, 0x5A5A_0002, 0x0000_0700),
    ]
    .into_iter()
    .enumerate()
    {
        let items = [
            (regs::h_addr(1, 3), h13, 0xFu8),
            (regs::y_addr(1), y1, 0xF),
            (regs::w_addr(0, 1), w01, 0xF),
            (regs::CTRL, ctrl::START, 0xF),
        ];
        let resps = tb.m.write_burst(&items).expect("burst");
        assert!(resps.iter().all(|r| *r == Resp::Okay), "run {k}: {resps:?}");
        tb.wait_done(50);
        assert_eq!(tb.state(), State::Done, "run {k}");
        for m in 0..regs::NP {
            assert_eq!(
                tb.rd(regs::p_addr(m)),
                w01.wrapping_add(m as u32),
                "run {k}: P[{m}]"
            );
        }
        assert_eq!(tb.rd(regs::x_addr(3)), h13 ^ y1, "run {k}: x[3]");
        assert_eq!(tb.rd(regs::PASSES), ((y1 >> 8) & 0xFF) ^ 3, "run {k}");
        // W is not diagonal now, as the read port says
        assert!(!tb.port_read().3, "run {k}: diagonal-W bit");
    }
    assert_eq!(tb.errors(), 0, "tb checkers");
}

#[test]
fn interrupt_is_a_level_of_done_and_irq_en() {
    let mut tb = Tb::n6();
    tb.set_delay(5);
    // disabled: DONE without irq
    tb.wr(regs::CTRL, ctrl::START);
    tb.wait_done(50);
    assert_eq!(tb.state(), State::Done);
    assert!(!tb.irq());
    // enabling in DONE raises it (level)
    tb.wr(regs::CTRL, ctrl::IRQ_EN);
    assert_eq!(tb.rd(regs::CTRL), ctrl::IRQ_EN);
    assert!(tb.irq());
    tb.m.idle(20).expect("idle");
    assert!(tb.irq(), "level, not a pulse");
    // a CTRL write without lane 0 does nothing (START and IRQ_EN ignored)
    tb.m.write32_strb(regs::CTRL, ctrl::START, 0b1110)
        .expect("ctrl");
    assert!(tb.irq());
    assert_eq!(tb.state(), State::Done);
    assert_eq!(tb.rd(regs::CTRL), ctrl::IRQ_EN);
    // CLEAR lowers it
    tb.wr(regs::CTRL, ctrl::IRQ_EN | ctrl::CLEAR);
    assert!(!tb.irq());
    assert_eq!(tb.state(), State::Idle);
    // irq rises in the very cycle DONE is entered
    tb.set_hold(true);
    tb.wr(regs::CTRL, ctrl::IRQ_EN | ctrl::START);
    assert!(!tb.irq());
    tb.m.idle(10).expect("idle");
    tb.set_hold(false);
    let before = tb.get(tb.done_count);
    let mut seen = false;
    for _ in 0..40 {
        tb.m.idle(1).expect("idle");
        let done = tb.get(tb.done_count) != before;
        assert_eq!(tb.irq(), done, "irq follows DONE");
        if done {
            seen = true;
            break;
        }
    }
    assert!(seen);
    // an input write in DONE lowers it (SEND_DATA)
    tb.wr(regs::y_addr(0), 5);
    assert!(!tb.irq());
    // so does START from DONE, and disabling
    tb.wr(regs::CTRL, ctrl::IRQ_EN | ctrl::START);
    tb.wait_done(50);
    assert!(tb.irq());
    tb.wr(regs::CTRL, ctrl::IRQ_EN | ctrl::START);
    assert!(!tb.irq());
    tb.wait_done(50);
    assert!(tb.irq());
    tb.wr(regs::CTRL, 0);
    assert!(!tb.irq());
    assert_eq!(tb.state(), State::Done);
    assert_eq!(tb.errors(), 0);
}

/// INPUTS_FREE (docs/registers.md, "Control FSM"): once the datapath has
/// read its inputs, the next run's image is written during COMPUTE; the
/// running run's results are those of the image at its START, and the
/// next START, from DONE, runs the new image.
#[test]
fn inputs_free_takes_the_next_image_during_compute() {
    let mut tb = Tb::n6();
    fill_inputs(&mut tb);
    tb.set_delay(3);
    tb.set_hold(true);
    tb.wr(regs::CTRL, ctrl::START);
    let st = tb.status();
    assert_eq!(State::from_status(st), State::Compute);
    assert_eq!(st & status::INPUTS_FREE, 0, "locked at START");
    // locked: refused as before (y_0: a word the fake datapath reads)
    match tb.m.write32(regs::y_addr(0), 0x1234_5678) {
        Err(AxiError::WriteResponse {
            resp: Resp::SlvErr, ..
        }) => {}
        other => panic!("locked write: {other:?}"),
    }
    tb.wr(regs::CTRL, ctrl::CLEAR);
    // the datapath has read them: accepted, stored, still COMPUTE
    tb.free_inputs();
    let st = tb.status();
    assert_eq!(State::from_status(st), State::Compute);
    assert_ne!(
        st & status::INPUTS_FREE,
        0,
        "free after the datapath's word"
    );
    let next: Vec<(u32, u32)> = (0..6)
        .map(|j| (regs::h_addr(0, j), 0x0F0F_0000 + j as u32))
        .chain((0..6).map(|i| (regs::y_addr(i), 0x00F0_0000 + i as u32)))
        .collect();
    for &(a, v) in &next {
        tb.wr(a, v);
    }
    let st = tb.status();
    assert_eq!(
        State::from_status(st),
        State::Compute,
        "a free write keeps COMPUTE"
    );
    assert_eq!(st & status::ERR_WRITE_BUSY, 0);
    for &(a, v) in &next {
        assert_eq!(tb.rd(a), v, "0x{a:03X} read back");
    }
    tb.set_hold(false);
    tb.wait_done(50);
    let st = tb.status();
    assert_eq!(State::from_status(st), State::Done);
    assert_eq!(st & status::INPUTS_FREE, 0, "only in COMPUTE");
    // this run's results: the image of its START (the fake reads H's row
    // 0 and y_0)
    for j in 0..6 {
        assert_eq!(tb.rd(regs::x_addr(j)), h_val(0, j) ^ y_val(0), "x[{j}]");
    }
    // the next run, from DONE: the new image
    tb.wr(regs::CTRL, ctrl::START);
    tb.wait_done(50);
    for j in 0..6 {
        assert_eq!(
            tb.rd(regs::x_addr(j)),
            (0x0F0F_0000 + j as u32) ^ 0x00F0_0000,
            "x[{j}] of the second run"
        );
    }
    assert_eq!(tb.errors(), 0, "no input change before the datapath's word");
}

#[test]
fn busy_writes_and_start_while_busy_are_rejected() {
    let mut tb = Tb::n6();
    fill_inputs(&mut tb);
    let image: Vec<(u32, u32)> = regs::all(6)
        .into_iter()
        .map(|r| (r.addr(), tb.rd(r.addr())))
        .collect();
    tb.set_delay(3);
    tb.set_hold(true);
    tb.wr(regs::CTRL, ctrl::START);
    assert_eq!(tb.state(), State::Compute);
    for (k, a) in [regs::h_addr(0, 0), regs::w_addr(2, 4), regs::y_addr(5)]
        .into_iter()
        .enumerate()
    {
        match tb.m.write32_strb(a, 0xFFFF_FFFF, [0xF, 0x1, 0x0][k]) {
            Err(AxiError::WriteResponse {
                resp: Resp::SlvErr, ..
            }) => {}
            other => panic!("busy write 0x{a:03X}: {other:?}"),
        }
    }
    let st = tb.status();
    assert_ne!(st & status::ERR_WRITE_BUSY, 0);
    assert_eq!(st & status::ERR_START_BUSY, 0);
    // START while busy: OKAY response, ignored, sticky error
    tb.wr(regs::CTRL, ctrl::START);
    let st = tb.status();
    assert_eq!(State::from_status(st), State::Compute);
    assert_ne!(st & status::ERR_START_BUSY, 0);
    assert_eq!(tb.get(tb.start_count), 1, "no second start pulse");
    // reads during COMPUTE are fine and show the unchanged inputs
    for &(a, v) in &image {
        if regs::decode(a, 6).is_some_and(|r| r.is_input()) {
            assert_eq!(tb.rd(a), v, "0x{a:03X} corrupted");
        }
    }
    // CLEAR in COMPUTE clears the sticky bits only; START|CLEAR sets again
    tb.wr(regs::CTRL, ctrl::CLEAR);
    let st = tb.status();
    assert_eq!(st & (status::ERR_WRITE_BUSY | status::ERR_START_BUSY), 0);
    assert_eq!(State::from_status(st), State::Compute);
    tb.wr(regs::CTRL, ctrl::CLEAR | ctrl::START);
    assert_ne!(tb.status() & status::ERR_START_BUSY, 0);
    let _ = tb.m.write32(regs::y_addr(0), 1);
    tb.set_hold(false);
    tb.wait_done(50);
    // errors survive DONE, and the run used the unchanged inputs
    let st = tb.status();
    assert_eq!(State::from_status(st), State::Done);
    assert_ne!(st & status::ERR_WRITE_BUSY, 0);
    assert_ne!(st & status::ERR_START_BUSY, 0);
    assert_eq!(tb.rd(regs::x_addr(1)), h_val(0, 1) ^ y_val(0));
    tb.wr(regs::CTRL, ctrl::CLEAR);
    assert_eq!(
        tb.status(),
        0,
        "IDLE, errors cleared (flags of y_val(0) are 0)"
    );
    assert_eq!(tb.errors(), 0, "inputs stable during COMPUTE");
}

#[test]
fn aresetn_mid_run_returns_to_clean_idle() {
    for gap in [0u32, 1, 2, 5, 9, 10, 11, 12, 20] {
        let mut tb = Tb::n6();
        fill_inputs(&mut tb);
        tb.set_delay(8);
        tb.wr(regs::CTRL, ctrl::IRQ_EN | ctrl::START);
        tb.m.idle(gap).expect("idle");
        tb.m.reset(1 + gap % 3).expect("reset");
        let sh = Shadow::new(6);
        for r in regs::all(6) {
            assert_eq!(
                tb.m.read32_resp(r.addr()).expect("read"),
                sh.read(r.addr()),
                "{r:?} after ARESETN (gap {gap})"
            );
        }
        assert!(!tb.irq());
        tb.m.idle(60).expect("idle");
        assert_eq!(tb.status(), 0, "no stale DONE (gap {gap})");
        assert!(!tb.irq());
        assert_eq!(tb.get(tb.done_count), 0);
        assert_eq!(tb.get(tb.core_busy), 0);
        // and it works again
        tb.wr(regs::CTRL, ctrl::START);
        tb.wait_done(50);
        assert_eq!(tb.state(), State::Done);
        assert_eq!(tb.errors(), 0);
    }
}

#[test]
fn soft_reset_mid_run_returns_to_clean_idle() {
    let delay = 12u16;
    for gap in 0..(u32::from(delay) + 8) {
        let mut tb = Tb::n6();
        fill_inputs(&mut tb);
        tb.set_delay(delay);
        tb.wr(regs::CTRL, ctrl::IRQ_EN | ctrl::START);
        tb.m.idle(gap).expect("idle");
        tb.wr(regs::CTRL, ctrl::IRQ_EN | ctrl::SOFT_RESET);
        let dones = tb.get(tb.done_count);
        let mut sh = Shadow::new(6);
        sh.irq_en = true; // IRQ_EN survives SOFT_RESET
        for r in regs::all(6) {
            assert_eq!(
                tb.m.read32_resp(r.addr()).expect("read"),
                sh.read(r.addr()),
                "{r:?} after SOFT_RESET (gap {gap})"
            );
        }
        assert!(!tb.irq());
        tb.m.idle(2 * u32::from(delay)).expect("idle");
        assert_eq!(tb.status(), 0, "no stale DONE (gap {gap})");
        assert!(!tb.irq(), "no stale irq (gap {gap})");
        assert_eq!(tb.get(tb.done_count), dones, "datapath was reset");
        assert_eq!(tb.get(tb.core_busy), 0);
        tb.wr(regs::CTRL, ctrl::IRQ_EN | ctrl::START);
        tb.wait_done(50);
        assert!(tb.irq());
        // SOFT_RESET in DONE lowers the irq too
        tb.wr(regs::CTRL, ctrl::IRQ_EN | ctrl::SOFT_RESET);
        assert!(!tb.irq());
        assert_eq!(tb.rd(regs::CTRL), ctrl::IRQ_EN);
        assert_eq!(tb.errors(), 0);
    }
}

#[test]
fn timeout_is_an_error_and_reset_recovers() {
    let mut tb = Tb::n6();
    tb.m.set_backpressure(Backpressure {
        b: 100,
        ..Backpressure::NONE
    });
    tb.m.set_timeout(50);
    match tb.m.write32(regs::y_addr(0), 1) {
        Err(AxiError::Timeout { addr, cycles, .. }) => {
            assert_eq!(addr, regs::y_addr(0));
            assert_eq!(cycles, 50);
        }
        other => panic!("expected a timeout, got {other:?}"),
    }
    // reset with BVALID pending: the monitor checks it drops
    tb.m.set_backpressure(Backpressure::NONE);
    tb.m.reset(2).expect("reset");
    tb.wr(regs::y_addr(0), 2);
    assert_eq!(tb.rd(regs::y_addr(0)), 2);
    // the same with both write holding registers full behind a stalled B
    tb.m.set_backpressure(Backpressure {
        b: 100,
        ..Backpressure::NONE
    });
    let items = [
        (regs::y_addr(1), 11, 0xF),
        (regs::y_addr(2), 12, 0xF),
        (regs::y_addr(3), 13, 0xF),
    ];
    assert!(matches!(
        tb.m.write_burst(&items),
        Err(AxiError::Timeout { op: Op::Write, .. })
    ));
    tb.m.set_backpressure(Backpressure::NONE);
    tb.m.reset(1).expect("reset");
    assert_eq!(tb.rd(regs::y_addr(0)), 0, "ARESETN cleared the inputs");
    tb.wr(regs::y_addr(3), 3);
    assert_eq!(tb.rd(regs::y_addr(3)), 3);
    // and a read with RVALID pending
    tb.m.set_backpressure(Backpressure {
        r: 100,
        ..Backpressure::NONE
    });
    assert!(matches!(
        tb.m.read_burst(&[regs::ID, regs::ID, regs::ID]),
        Err(AxiError::Timeout { op: Op::Read, .. })
    ));
    tb.m.set_backpressure(Backpressure::NONE);
    tb.m.reset(1).expect("reset");
    assert_eq!(tb.rd(regs::ID), regs::ID_VALUE);
    let (aw, w, b, ar, r) = tb.m.monitor().counts();
    assert_eq!((aw, w, b, ar, r), (0, 0, 0, 1, 1));
}

/// A driver written against the trait, run on the RTL.
fn load_y<B: RegisterBus>(bus: &mut B, ys: &[u32]) -> Result<u32, B::Error> {
    let mut sum = 0u32;
    for (i, &v) in ys.iter().enumerate() {
        bus.write32(regs::y_addr(i), v)?;
        sum = sum.wrapping_add(bus.read32(regs::y_addr(i))?);
    }
    Ok(sum)
}

#[test]
fn register_bus_trait_runs_on_the_rtl() {
    let mut tb = Tb::n6();
    let sum = load_y(&mut tb.m, &[1, 2, 3, 4, 5, 6]).expect("bus");
    assert_eq!(sum, 21);
    let err = load_y(&mut tb.m, &[0; 7]).expect_err("y[6] is a hole at N = 6");
    assert!(err.to_string().contains("DECERR"), "{err}");
    assert!(matches!(
        err,
        AxiError::WriteResponse {
            addr: 0x818,
            resp: Resp::DecErr
        }
    ));
}

#[test]
fn monitor_errors_name_cycle_and_rule() {
    // the monitor's own unit tests cover each rule; here: the error text
    let e = AxiError::Protocol {
        cycle: 42,
        rule: Rule::BHeld,
        detail: "x".into(),
    };
    let s = e.to_string();
    assert!(s.contains("cycle 42") && s.contains("BRESP"), "{s}");
}

// ----------------------------------------------------------------------
// the register map's documentation (the RTL's copy is generated from
// ivisnav_model::regs: harness/model/tests/generated_rtl.rs)
// ----------------------------------------------------------------------

#[test]
fn documentation_lists_every_register() {
    let root = Path::new(env!("CARGO_MANIFEST_DIR")).join("../..");
    // the two-bit state field and the flag order of the STATUS word
    assert_eq!(status::STATE_MASK, 0x3);
    assert_eq!(status::FLAGS_MASK, 0xF8);
    // the documentation lists every register at its address
    let doc = std::fs::read_to_string(root.join("docs/registers.md")).expect("read docs");
    for (name, addr) in [
        ("ID", regs::ID),
        ("CONFIG0", regs::CONFIG0),
        ("CONFIG1", regs::CONFIG1),
        ("CONFIG2", regs::CONFIG2),
        ("CTRL", regs::CTRL),
        ("STATUS", regs::STATUS),
        ("CYCLES", regs::CYCLES),
        ("PASSES", regs::PASSES),
        ("H", regs::H_BASE),
        ("W", regs::W_BASE),
        ("y", regs::Y_BASE),
        ("x", regs::X_BASE),
        ("P", regs::P_BASE),
    ] {
        let cell = format!("| 0x{addr:03X}");
        assert!(
            doc.lines()
                .any(|l| l.starts_with(&cell) && l.contains(name)),
            "docs/registers.md: no table row '{cell} ... {name}'"
        );
    }
}

/// The register block refuses, at elaboration, a beacon count outside
/// 6..16 (its generate check instantiates a module that does not exist,
/// named after the rule), and elaborates N = 6 and 16 cleanly: Verilator
/// lints `ivisnav_regs` alone at each N (the RTL from `IVISNAV_ROOT` when
/// set, as the tops).
#[test]
fn a_beacon_count_outside_6_to_16_is_refused_at_elaboration() {
    let root = ivisnav_sim::cache::repo_root();
    let lint = |n: u32| {
        let mut c = std::process::Command::new(ivisnav_sim::cache::verilator());
        c.args(["--lint-only", "-Wall", "--top-module", "ivisnav_regs"])
            .arg(format!("-GN={n}"));
        for d in ivisnav_sim::tops::RTL_DIRS {
            c.arg("-y")
                .arg(root.join(d))
                .arg(format!("-I{}", root.join(d).display()));
        }
        c.arg(root.join("rtl/core/ivisnav_regs.v"));
        c.output().expect("run verilator")
    };
    for n in [6, 16] {
        let out = lint(n);
        assert!(
            out.status.success(),
            "N = {n} must elaborate:\n{}",
            String::from_utf8_lossy(&out.stderr)
        );
    }
    for n in [5, 17] {
        let out = lint(n);
        let err = String::from_utf8_lossy(&out.stderr);
        assert!(
            !out.status.success() && err.contains("ivisnav_regs_parameter_N_must_be_6_to_16"),
            "N = {n} must be refused by the parameter check:\n{err}"
        );
    }
}

/// The register bus's overlapped transfers (`RegisterBus::write_many` and
/// `read_many`, which the driver uses for the image and the results): one
/// transaction a cycle, the same effect as one write after another, and the
/// first failing item's address in the error.
#[test]
fn register_bus_many_overlaps_and_names_the_first_error() {
    let mut tb = Tb::n6();
    let items: Vec<(u32, u32)> = (0..6)
        .flat_map(|i| (0..6).map(move |j| (regs::h_addr(i, j), h_val(i, j))))
        .chain((0..6).map(|i| (regs::y_addr(i), y_val(i))))
        .collect();
    let c0 = tb.m.stats().cycles;
    RegisterBus::write_many(&mut tb.m, &items).expect("write_many");
    let wcycles = tb.m.stats().cycles - c0;
    // (a write a cycle once AW and W flow, plus the last response's latency)
    assert!(
        wcycles <= items.len() as u64 + 3,
        "{} writes took {wcycles} cycles",
        items.len()
    );
    let addrs: Vec<u32> = items.iter().map(|&(a, _)| a).collect();
    let c0 = tb.m.stats().cycles;
    let got = RegisterBus::read_many(&mut tb.m, &addrs).expect("read_many");
    let rcycles = tb.m.stats().cycles - c0;
    assert!(
        rcycles <= addrs.len() as u64 + 3,
        "{} reads took {rcycles} cycles",
        addrs.len()
    );
    let want: Vec<u32> = items.iter().map(|&(_, v)| v).collect();
    assert_eq!(got, want);
    // a read-only register in the middle: its address is the error, and the
    // writes around it are performed (every item is issued)
    let bad = [
        (regs::y_addr(0), 0x1111),
        (regs::ID, 0x2222),
        (regs::y_addr(1), 0x3333),
    ];
    match RegisterBus::write_many(&mut tb.m, &bad) {
        Err(AxiError::WriteResponse { addr, resp }) => {
            assert_eq!((addr, resp), (regs::ID, Resp::SlvErr))
        }
        other => panic!("{other:?}"),
    }
    assert_eq!(tb.rd(regs::y_addr(0)), 0x1111);
    assert_eq!(tb.rd(regs::y_addr(1)), 0x3333);
    match RegisterBus::read_many(&mut tb.m, &[regs::ID, 0xFFC, regs::ID]) {
        Err(AxiError::ReadResponse { addr, .. }) => assert_eq!(addr, 0xFFC),
        other => panic!("{other:?}"),
    }
}
