//! `ivisnav_regs` through the `regs_tb` / `regs_tb_n8` tops, driven by the
//! AXI4-Lite master of `ivisnav_sim::axil` with the protocol monitor on
//! every cycle, under traffic and backpressure:
//!
//! - back-to-back bursts at one transaction per cycle (and in order under
//!   random backpressure); every AW/W order with and without pauses;
//! - a randomized run of 100,000 transactions against a shadow model of
//!   the register file, with random pauses on all five channels and random
//!   AW/W order (and a shorter one at N = 8), recording the bus
//!   covergroup (`ivisnav_model::funcov::bus`) of every transaction: the
//!   100k run must close it, and both runs leave their coverage under
//!   `target/funcov/` (`common::funcov_out`).
//!
//! The directed register and FSM tests are in `axil_regs.rs`; the bench
//! (`Tb`, `Shadow`) is in `common/axil_tb.rs`.

use std::time::Instant;

use ivisnav_model::funcov::{bus::BUS, Coverage};
use ivisnav_model::regs::{self, ctrl, Reg, State};
use ivisnav_sim::axil::{AxiConfig, Backpressure, Resp, WriteOrder};
use rand::{Rng, SeedableRng};
use rand_chacha::ChaCha8Rng;

mod common;
use common::axil_tb::{Shadow, Tb};
use common::funcov_out;

// ----------------------------------------------------------------------
// bursts and write orders under backpressure
// ----------------------------------------------------------------------

#[test]
fn bursts_sustain_one_transaction_per_cycle() {
    let mut tb = Tb::n6();
    let items: Vec<(u32, u32, u8)> = (0..1000u32)
        .map(|k| {
            let a = match k % 3 {
                0 => regs::h_addr((k as usize / 3) % 6, k as usize % 6),
                1 => regs::w_addr(k as usize % 6, 5),
                _ => regs::y_addr(k as usize % 6),
            };
            (a, k.wrapping_mul(0x9E37_79B9), 0xF)
        })
        .collect();
    let c0 = tb.m.stats().cycles;
    let resps = tb.m.write_burst(&items).expect("write burst");
    let wcycles = tb.m.stats().cycles - c0;
    assert!(resps.iter().all(|&r| r == Resp::Okay));
    assert!(wcycles <= 1002, "1000 writes took {wcycles} cycles");
    let mut sh = Shadow::new(6);
    for &(a, d, s) in &items {
        sh.write(a, d, s);
    }
    let addrs: Vec<u32> = regs::all(6)
        .iter()
        .map(|r| r.addr())
        .cycle()
        .take(1000)
        .collect();
    let c0 = tb.m.stats().cycles;
    let got = tb.m.read_burst(&addrs).expect("read burst");
    let rcycles = tb.m.stats().cycles - c0;
    assert!(rcycles <= 1002, "1000 reads took {rcycles} cycles");
    for (a, g) in addrs.iter().zip(&got) {
        assert_eq!(*g, sh.read(*a), "0x{a:03X}");
    }
    // under random backpressure, with errors mixed in, responses stay in order
    tb.m.set_backpressure(Backpressure::uniform(40));
    let mut rng = ChaCha8Rng::seed_from_u64(11);
    for _ in 0..50 {
        let items: Vec<(u32, u32, u8)> = (0..rng.gen_range(1..40))
            .map(|_| {
                (
                    rng.gen_range(0..0x1000) & !3,
                    rng.gen(),
                    rng.gen_range(0..16),
                )
            })
            .filter(|&(a, _, _)| a != regs::CTRL)
            .collect();
        let want: Vec<Resp> = items.iter().map(|&(a, d, s)| sh.write(a, d, s)).collect();
        assert_eq!(tb.m.write_burst(&items).expect("burst"), want);
        let addrs: Vec<u32> = (0..rng.gen_range(1..40))
            .map(|_| rng.gen_range(0..0x1000))
            .collect();
        let want: Vec<(u32, Resp)> = addrs.iter().map(|&a| sh.read(a)).collect();
        assert_eq!(tb.m.read_burst(&addrs).expect("burst"), want);
    }
    eprintln!("bursts: 1000 writes in {wcycles} cycles, 1000 reads in {rcycles} cycles");
}

#[test]
fn each_write_order_works_under_backpressure() {
    for order in [
        WriteOrder::AwFirst,
        WriteOrder::WFirst,
        WriteOrder::Together,
        WriteOrder::Random,
    ] {
        for bp in [Backpressure::NONE, Backpressure::uniform(50)] {
            let cfg = AxiConfig {
                seed: 5,
                backpressure: bp,
                order,
                timeout: 1000,
            };
            let mut tb = Tb::open("regs_tb", 6, cfg);
            for k in 0..200u32 {
                let a = regs::h_addr((k as usize) % 6, (k as usize / 6) % 6);
                tb.wr(a, k ^ 0x55AA_0000);
                assert_eq!(tb.rd(a), k ^ 0x55AA_0000, "{order:?} {bp:?}");
            }
        }
    }
}

// ----------------------------------------------------------------------
// randomized run against the shadow model
// ----------------------------------------------------------------------

fn random_addr(rng: &mut ChaCha8Rng, n: usize) -> u32 {
    let a = match rng.gen_range(0..100) {
        0..=27 => regs::h_addr(rng.gen_range(0..n), rng.gen_range(0..regs::H_COLS)),
        28..=52 => regs::w_addr(rng.gen_range(0..n), rng.gen_range(0..n)),
        53..=62 => regs::y_addr(rng.gen_range(0..n)),
        63..=72 => 4 * rng.gen_range(0..8),
        73..=80 => {
            if rng.gen_bool(0.3) {
                regs::x_addr(rng.gen_range(0..regs::NX))
            } else {
                regs::p_addr(rng.gen_range(0..regs::NP))
            }
        }
        _ => rng.gen_range(0..0x1000) & !3,
    };
    if rng.gen_bool(0.1) {
        a | rng.gen_range(0..4)
    } else {
        a
    }
}

fn random_strb(rng: &mut ChaCha8Rng) -> u8 {
    if rng.gen_bool(0.6) {
        0xF
    } else {
        rng.gen_range(0..16)
    }
}

fn random_backpressure(rng: &mut ChaCha8Rng) -> Backpressure {
    if rng.gen_bool(0.15) {
        return Backpressure::NONE;
    }
    let mut pick = || {
        if rng.gen_bool(0.2) {
            0
        } else {
            rng.gen_range(0..70)
        }
    };
    Backpressure {
        aw: pick(),
        w: pick(),
        b: pick(),
        ar: pick(),
        r: pick(),
    }
}

/// Runs `count` random transactions and returns (cycles, seconds, the bus
/// coverage).
fn randomized(top: &str, n: usize, seed: u64, count: u64) -> (u64, f64, Coverage) {
    let cfg = AxiConfig {
        seed,
        backpressure: Backpressure::NONE,
        order: WriteOrder::Random,
        timeout: 2000,
    };
    let mut tb = Tb::open(top, n, cfg);
    let mut rng = ChaCha8Rng::seed_from_u64(seed);
    let mut sh = Shadow::new(n);
    tb.m.record_bus(n, Some("regs_state"))
        .expect("regs_state port");
    tb.set_hold(true);
    let t0 = Instant::now();
    let c0 = tb.m.stats().cycles;
    let mut done = 0u64;
    let mut runs = 0u64;
    let mut next_bp = 0u64;
    while done < count {
        if done >= next_bp {
            tb.m.set_backpressure(random_backpressure(&mut rng));
            next_bp = done + rng.gen_range(200..3000);
        }
        let at = done;
        let ctx = move |what: &str| format!("{top} seed {seed:#x}: transaction {at}: {what}");
        match rng.gen_range(0..1000) {
            0..=419 => {
                let a = random_addr(&mut rng, n);
                let got =
                    tb.m.read32_resp(a)
                        .unwrap_or_else(|e| panic!("{}", ctx(&e.to_string())));
                assert_eq!(got, sh.read(a), "{}", ctx(&format!("read 0x{a:03X}")));
                done += 1;
            }
            420..=809 => {
                // (in IDLE, half the writes go to the control and
                // information words, so the run dwells there: an input
                // write leaves IDLE at once, and the bus group's IDLE bins
                // need the time)
                let a = if sh.state == State::Idle && rng.gen_bool(0.5) {
                    4 * rng.gen_range(0..8)
                } else {
                    random_addr(&mut rng, n)
                };
                if regs::decode(a, n) == Some(Reg::Ctrl) {
                    continue;
                }
                let (d, s) = (rng.gen(), random_strb(&mut rng));
                let got =
                    tb.m.write32_resp(a, d, s)
                        .unwrap_or_else(|e| panic!("{}", ctx(&e.to_string())));
                assert_eq!(
                    got,
                    sh.write(a, d, s),
                    "{}",
                    ctx(&format!("write 0x{a:03X}"))
                );
                done += 1;
            }
            810..=885 => {
                let mut d: u32 = rng.gen::<u32>() & !0xF; // reserved bits: ignored
                if rng.gen_bool(0.6) {
                    d |= ctrl::START;
                }
                if rng.gen_bool(0.3) {
                    d |= ctrl::CLEAR;
                }
                if rng.gen_bool(0.5) {
                    d |= ctrl::IRQ_EN;
                }
                // (more often from IDLE, where the run spends the least
                // time: the bus group crosses SOFT_RESET with each state)
                if rng.gen_bool(if sh.state == State::Idle { 0.2 } else { 0.05 }) {
                    d |= ctrl::SOFT_RESET;
                }
                let s = if rng.gen_bool(0.85) {
                    0xF
                } else {
                    random_strb(&mut rng)
                };
                tb.set_delay(rng.gen_range(0..16));
                // the fake datapath's read address for a START that will
                // be accepted (a row or term of N or more reads 0); during
                // a run it stays, so that the bench's checker of the
                // locked inputs watches the snap's words
                let at = (rng.gen_range(0..n + 2), rng.gen_range(0..n + 2));
                if sh.state != State::Compute {
                    tb.set_read(at.0, at.1);
                    sh.read_at = at;
                }
                let got =
                    tb.m.write32_resp(regs::CTRL, d, s)
                        .unwrap_or_else(|e| panic!("{}", ctx(&e.to_string())));
                assert_eq!(got, sh.write(regs::CTRL, d, s), "{}", ctx("CTRL"));
                done += 1;
            }
            886..=889 => {
                // the datapath's read port at every address against the
                // shadow (combinational: no cycle passes)
                for row in 0..n + 2 {
                    for term in 0..n + 2 {
                        tb.set_read(row, term);
                        assert_eq!(
                            tb.port_read(),
                            sh.port(row, term),
                            "{}",
                            ctx(&format!("read port at ({row}, {term})"))
                        );
                    }
                }
                let at = sh.read_at;
                tb.set_read(at.0, at.1);
            }
            890..=897 => {
                // the datapath has read its inputs: the next image may
                // be written during the run
                if sh.state == State::Compute && !sh.freed {
                    tb.free_inputs();
                    sh.freed = true;
                }
            }
            898..=969 => {
                if sh.state == State::Compute {
                    tb.set_hold(false);
                    tb.wait_done(64);
                    tb.set_hold(true);
                    let lat = tb.get(tb.run_latency) as u32;
                    sh.finish(lat + 1);
                    runs += 1;
                }
            }
            970..=997 => {
                let k = rng.gen_range(1..24);
                if rng.gen_bool(0.5) {
                    let addrs: Vec<u32> = (0..k).map(|_| random_addr(&mut rng, n)).collect();
                    let want: Vec<(u32, Resp)> = addrs.iter().map(|&a| sh.read(a)).collect();
                    let got =
                        tb.m.read_burst(&addrs)
                            .unwrap_or_else(|e| panic!("{}", ctx(&e.to_string())));
                    assert_eq!(got, want, "{}", ctx("read burst"));
                } else {
                    let items: Vec<(u32, u32, u8)> = (0..k)
                        .map(|_| (random_addr(&mut rng, n), rng.gen(), random_strb(&mut rng)))
                        .filter(|&(a, _, _)| regs::decode(a, n) != Some(Reg::Ctrl))
                        .collect();
                    let want: Vec<Resp> =
                        items.iter().map(|&(a, d, s)| sh.write(a, d, s)).collect();
                    let got =
                        tb.m.write_burst(&items)
                            .unwrap_or_else(|e| panic!("{}", ctx(&e.to_string())));
                    assert_eq!(got, want, "{}", ctx("write burst"));
                }
                done += k as u64;
            }
            _ => {
                if rng.gen_bool(0.2) {
                    tb.m.reset(rng.gen_range(1..4)).expect("reset");
                    sh.reset();
                } else {
                    tb.m.idle(rng.gen_range(0..8)).expect("idle");
                }
            }
        }
        assert_eq!(tb.irq(), sh.irq(), "{}", ctx("irq"));
        assert_eq!(
            tb.get(tb.start_count) as u16,
            sh.starts,
            "{}",
            ctx("start pulses")
        );
    }
    let secs = t0.elapsed().as_secs_f64();
    let cycles = tb.m.stats().cycles - c0;
    assert_eq!(tb.errors(), 0, "tb checkers");
    tb.m.monitor()
        .check_balanced(tb.m.model().cycles())
        .expect("balanced");
    eprintln!(
        "{top}: {done} transactions ({runs} runs) in {cycles} cycles, {secs:.2} s: \
         {:.0} transactions/s, {:.2} M cycles/s",
        done as f64 / secs,
        cycles as f64 / secs / 1e6
    );
    let cov = match tb.m.bus_recorder().map(|r| r.coverage()) {
        Some(Ok(c)) => c.clone(),
        Some(Err(e)) => panic!("{top}: bus coverage: {e}"),
        None => unreachable!("recording was started above"),
    };
    let path = funcov_out::save(&format!("axil_random_{top}"), &cov);
    eprintln!(
        "{top}: bus coverage {} ({})",
        cov.group_summary(BUS)
            .map(|s| s.to_string())
            .unwrap_or_default(),
        path.display()
    );
    (cycles, secs, cov)
}

#[test]
fn randomized_100k_transactions_against_shadow_n6() {
    let (_, _, cov) = randomized("regs_tb", 6, 0x1F15_4A11, 100_000);
    // every bus bin and cross bin met its goal (the goals are set for this
    // run: bus.rs); the counts the issue named, spelled out
    let holes = cov.group_holes(BUS);
    assert!(
        holes.is_empty(),
        "bus coverage open:\n{}",
        holes
            .iter()
            .map(|h| h.to_string())
            .collect::<Vec<_>>()
            .join("\n")
    );
    for (cross, a, b) in [
        ("access_x_state", "write_input", "compute"),
        ("ctrl_x_state", "start", "compute"),
        ("ctrl_x_state", "clear_start", "done"),
        ("ctrl_x_state", "soft_reset", "compute"),
        ("order_x_strobe", "w_first", "partial"),
    ] {
        assert!(
            cov.cross_count(BUS, cross, a, b).unwrap_or(0) > 0,
            "{cross} {a} x {b} never hit"
        );
    }
}

#[test]
fn randomized_transactions_against_shadow_n8() {
    randomized("regs_tb_n8", 8, 0x5EED_0008, 25_000);
}
