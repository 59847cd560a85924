//! The AXI and control corner cases of the coverage regression (step 3
//! of the list in [`crate::coverage`]): the address map (reads of every
//! word address, refused writes), partial strobes, writes and START during
//! COMPUTE, START without new data, the interrupt, backpressure and bursts,
//! SOFT_RESET mid-run and ARESETN in each datapath state. Each is a check
//! on the [`Bench`], run by [`Bench::check`].

use ivisnav_model::core_model::{CoreInput, CoreOutput};
use ivisnav_model::driver::RawRun;
use ivisnav_model::regs::{self, ctrl, status, Access, State};
use ivisnav_sim::axil::{Backpressure, Resp, WriteOrder};

use super::{axi, drv, Bench, Check};
use crate::fsm::SEQUENCER;

/// Every word address of the 12-bit map.
fn word_addrs() -> impl Iterator<Item = u32> {
    (0..1u32 << regs::ADDR_BITS).step_by(4)
}

/// The register image as it reads back now.
fn snapshot(b: &mut Bench) -> Result<Vec<(u32, u32)>, String> {
    let addrs: Vec<u32> = regs::all(b.params.n).iter().map(|r| r.addr()).collect();
    let vals = b.bus().read_burst(&addrs).map_err(axi)?;
    Ok(addrs
        .into_iter()
        .zip(vals.into_iter().map(|(v, _)| v))
        .collect())
}

pub(super) fn map_reads(b: &mut Bench) -> Check {
    let n = b.params.n;
    let addrs: Vec<u32> = word_addrs().collect();
    let got = b.bus().read_burst(&addrs).map_err(axi)?;
    for (a, (v, resp)) in addrs.iter().zip(&got) {
        let want = if regs::decode(*a, n).is_some() {
            Resp::Okay
        } else {
            Resp::DecErr
        };
        if *resp != want || (want == Resp::DecErr && *v != 0) {
            return Err(format!(
                "read of 0x{a:03X}: {v:#010x} {resp}, want {want}{}",
                if want == Resp::DecErr {
                    " reading 0"
                } else {
                    ""
                }
            ));
        }
    }
    // address bits [1:0] are ignored
    for a in [
        regs::ID,
        regs::STATUS,
        regs::h_addr(0, 0),
        0x020,
        regs::p_addr(20),
    ] {
        let base = b.bus().read32_resp(a).map_err(axi)?;
        for off in 1..4 {
            let r = b.bus().read32_resp(a + off).map_err(axi)?;
            if r != base {
                return Err(format!(
                    "read of 0x{:03X} gives {r:?}, 0x{a:03X} gives {base:?}",
                    a + off
                ));
            }
        }
    }
    Ok(())
}

pub(super) fn map_writes(b: &mut Bench) -> Check {
    let n = b.params.n;
    let before = snapshot(b)?;
    let items: Vec<(u32, u32, u8)> = word_addrs()
        .filter(|&a| match regs::decode(a, n) {
            None => true,
            Some(r) => r.addr() != regs::CTRL && r.access() != Access::ReadWrite,
        })
        .map(|a| (a, 0xFFFF_FFFF, 0xF))
        .collect();
    let resps = b.bus().write_burst(&items).map_err(axi)?;
    for ((a, _, _), resp) in items.iter().zip(&resps) {
        let want = if regs::decode(*a, n).is_some() {
            Resp::SlvErr
        } else {
            Resp::DecErr
        };
        if *resp != want {
            return Err(format!("write of 0x{a:03X}: {resp}, want {want}"));
        }
    }
    // single writes too (the AW/W holding registers take other paths)
    for a in [
        regs::ID,
        regs::STATUS,
        regs::w_addr(3, 1),
        regs::x_addr(2),
        0x024,
        0xFFC,
    ] {
        let want = if regs::decode(a, n).is_some() {
            Resp::SlvErr
        } else {
            Resp::DecErr
        };
        let r = b.bus().write32_resp(a, 0x5A5A_5A5A, 0xF).map_err(axi)?;
        if r != want {
            return Err(format!("write of 0x{a:03X}: {r}, want {want}"));
        }
    }
    let after = snapshot(b)?;
    for ((a, v0), (_, v1)) in before.iter().zip(&after) {
        if v0 != v1 {
            return Err(format!(
                "0x{a:03X} changed from {v0:#010x} to {v1:#010x} by refused writes"
            ));
        }
    }
    Ok(())
}

pub(super) fn strobes(b: &mut Bench) -> Check {
    let m = b.bus();
    let cases: [(u32, u32, u32, u8, u32); 3] = [
        (
            regs::h_addr(0, 0),
            0x1122_3344,
            0xAABB_CCDD,
            0b0010,
            0x1122_CC44,
        ),
        (
            regs::w_addr(0, 1),
            0x1122_3344,
            0xAABB_CCDD,
            0b1001,
            0xAA22_33DD,
        ),
        (
            regs::y_addr(5),
            0x1122_3344,
            0xAABB_CCDD,
            0b0000,
            0x1122_3344,
        ),
    ];
    for (a, first, second, strb, want) in cases {
        m.write32(a, first).map_err(axi)?;
        m.write32_strb(a, second, strb).map_err(axi)?;
        let v = m.read32(a).map_err(axi)?;
        if v != want {
            return Err(format!(
                "0x{a:03X}: {first:#010x} then {second:#010x} with WSTRB {strb:04b} reads {v:#010x}, want {want:#010x}"
            ));
        }
    }
    // the W mirror reads the upper triangle and refuses writes
    let up = m.read32(regs::w_addr(0, 1)).map_err(axi)?;
    let lo = m.read32(regs::w_addr(1, 0)).map_err(axi)?;
    if up != lo {
        return Err(format!("W[1][0] reads {lo:#010x}, W[0][1] {up:#010x}"));
    }
    // a CTRL write without lane 0 does nothing
    let st0 = m.read32(regs::STATUS).map_err(axi)?;
    m.write32_strb(regs::CTRL, ctrl::START | ctrl::IRQ_EN, 0b1110)
        .map_err(axi)?;
    let st1 = m.read32(regs::STATUS).map_err(axi)?;
    let c = m.read32(regs::CTRL).map_err(axi)?;
    if st1 != st0 || c != 0 {
        return Err(format!(
            "CTRL write without lane 0 changed STATUS {st0:#x} -> {st1:#x}, CTRL reads {c:#x}"
        ));
    }
    Ok(())
}

pub(super) fn busy(b: &mut Bench, inp: &CoreInput) -> Check {
    b.est.write_image(inp).map_err(drv)?;
    let m = b.bus();
    m.write32(regs::CTRL, ctrl::START).map_err(axi)?;
    let st = m.read32(regs::STATUS).map_err(axi)?;
    if State::from_status(st) != State::Compute {
        return Err(format!("STATUS {st:#x} after START, want COMPUTE"));
    }
    for (k, a) in [regs::h_addr(0, 0), regs::w_addr(2, 4), regs::y_addr(5)]
        .into_iter()
        .enumerate()
    {
        let r = m
            .write32_resp(a, 0xFFFF_FFFF, [0xF, 0x1, 0x0][k])
            .map_err(axi)?;
        if r != Resp::SlvErr {
            return Err(format!(
                "input write of 0x{a:03X} in COMPUTE: {r}, want SLVERR"
            ));
        }
    }
    let st = m.read32(regs::STATUS).map_err(axi)?;
    if st & status::ERR_WRITE_BUSY == 0 || st & status::ERR_START_BUSY != 0 {
        return Err(format!("STATUS {st:#x} after busy writes"));
    }
    m.write32(regs::CTRL, ctrl::START).map_err(axi)?;
    let st = m.read32(regs::STATUS).map_err(axi)?;
    if st & status::ERR_START_BUSY == 0 || State::from_status(st) != State::Compute {
        return Err(format!("STATUS {st:#x} after START while busy"));
    }
    m.write32(regs::CTRL, ctrl::CLEAR).map_err(axi)?;
    let st = m.read32(regs::STATUS).map_err(axi)?;
    if st & (status::ERR_WRITE_BUSY | status::ERR_START_BUSY) != 0
        || State::from_status(st) != State::Compute
    {
        return Err(format!("STATUS {st:#x} after CLEAR in COMPUTE"));
    }
    m.write32(regs::CTRL, ctrl::CLEAR | ctrl::START)
        .map_err(axi)?;
    let st = b.wait_done()?;
    if st & status::ERR_START_BUSY == 0 {
        return Err(format!("STATUS {st:#x}: START|CLEAR while busy not sticky"));
    }
    let raw = b.read_results(st)?;
    b.compare("run with refused busy writes", inp, &raw)?;
    b.bus().write32(regs::CTRL, ctrl::CLEAR).map_err(axi)?;
    // the run flags stay until the next START; state and errors are clear
    let st = b.status()?;
    if st & !status::FLAGS_MASK != 0 {
        return Err(format!(
            "STATUS {st:#x} after CLEAR in DONE (want IDLE, no errors)"
        ));
    }
    Ok(())
}

pub(super) fn start_without_data(b: &mut Bench, inp: &CoreInput) -> Check {
    // IDLE (after the CLEAR of `busy`) -> COMPUTE, then DONE -> COMPUTE
    for what in ["START from IDLE", "START from DONE"] {
        b.bus().write32(regs::CTRL, ctrl::START).map_err(axi)?;
        let st = b.wait_done()?;
        let raw = b.read_results(st)?;
        b.compare(what, inp, &raw)?;
    }
    Ok(())
}

pub(super) fn interrupt(b: &mut Bench) -> Check {
    b.bus()
        .write32(regs::CTRL, ctrl::IRQ_EN | ctrl::START)
        .map_err(axi)?;
    if b.irq_level() {
        return Err("o_irq high in COMPUTE".into());
    }
    b.wait_done()?;
    if !b.irq_level() {
        return Err("o_irq low in DONE with IRQ_EN".into());
    }
    let c = b.bus().read32(regs::CTRL).map_err(axi)?;
    if c != ctrl::IRQ_EN {
        return Err(format!("CTRL reads {c:#x}, want IRQ_EN"));
    }
    b.bus()
        .write32(regs::CTRL, ctrl::IRQ_EN | ctrl::CLEAR)
        .map_err(axi)?;
    if b.irq_level() {
        return Err("o_irq high after CLEAR".into());
    }
    b.bus().write32(regs::CTRL, 0).map_err(axi)?;
    Ok(())
}

pub(super) fn backpressure(b: &mut Bench, images: &[CoreInput]) -> Check {
    {
        let m = b.bus();
        m.set_backpressure(Backpressure::uniform(40));
        m.set_order(WriteOrder::Random);
    }
    for (k, inp) in images.iter().enumerate() {
        b.run_image(&format!("backpressure run {k}"), inp)?;
    }
    // the whole image as one burst, the results as another
    if let Some(inp) = images.first() {
        let n = b.params.n;
        let mut items = Vec::new();
        for (i, row) in inp.h.iter().enumerate().take(n) {
            for (j, v) in row.iter().enumerate() {
                items.push((regs::h_addr(i, j), *v as u32, 0xF));
            }
        }
        for i in 0..n {
            for j in i..n {
                items.push((regs::w_addr(i, j), inp.w[i][j] as u32, 0xF));
            }
        }
        for (i, v) in inp.y.iter().enumerate().take(n) {
            items.push((regs::y_addr(i), *v as u32, 0xF));
        }
        items.push((regs::CTRL, ctrl::START, 0xF));
        let resps = b.bus().write_burst(&items).map_err(axi)?;
        if let Some(r) = resps.iter().find(|r| **r != Resp::Okay) {
            return Err(format!("burst write: {r}"));
        }
        let st = b.wait_done()?;
        let addrs: Vec<u32> = (0..6)
            .map(regs::x_addr)
            .chain((0..21).map(regs::p_addr))
            .chain([regs::CYCLES, regs::PASSES])
            .collect();
        let got = b.bus().read_burst(&addrs).map_err(axi)?;
        let w: Vec<u32> = got.iter().map(|(v, _)| *v).collect();
        let raw = RawRun {
            out: CoreOutput {
                x: core::array::from_fn(|j| w[j]),
                p: core::array::from_fn(|k| w[6 + k]),
                flags: status::flags(st),
                passes: w[28] as usize,
            },
            cycles: w[27],
        };
        b.compare("burst run under backpressure", inp, &raw)?;
    }
    let m = b.bus();
    m.set_backpressure(Backpressure::NONE);
    m.set_order(WriteOrder::Together);
    Ok(())
}

pub(super) fn soft_resets(b: &mut Bench, inp: &CoreInput) -> Check {
    // in SEND_DATA
    b.bus().write32(regs::h_addr(0, 0), 7).map_err(axi)?;
    b.bus().write32(regs::CTRL, ctrl::SOFT_RESET).map_err(axi)?;
    b.expect_clean("SOFT_RESET in SEND_DATA", 0)?;
    // at points across a run (cycles after the START write)
    for gap in [
        0u32, 1, 2, 5, 30, 60, 95, 200, 345, 380, 420, 470, 540, 580, 596,
    ] {
        b.est.write_image(inp).map_err(drv)?;
        b.bus()
            .write32(regs::CTRL, ctrl::IRQ_EN | ctrl::START)
            .map_err(axi)?;
        b.bus().idle(gap).map_err(axi)?;
        b.bus()
            .write32(regs::CTRL, ctrl::IRQ_EN | ctrl::SOFT_RESET)
            .map_err(axi)?;
        b.expect_clean(
            &format!("SOFT_RESET {gap} cycles after START"),
            ctrl::IRQ_EN,
        )?;
        b.run_image(&format!("run after SOFT_RESET at {gap}"), inp)?;
    }
    // in DONE, with the interrupt up: it goes down
    b.bus()
        .write32(regs::CTRL, ctrl::IRQ_EN | ctrl::START)
        .map_err(axi)?;
    b.wait_done()?;
    b.bus()
        .write32(regs::CTRL, ctrl::IRQ_EN | ctrl::SOFT_RESET)
        .map_err(axi)?;
    if b.irq_level() {
        return Err("o_irq high after SOFT_RESET in DONE".into());
    }
    b.expect_clean("SOFT_RESET in DONE", ctrl::IRQ_EN)?;
    b.bus().write32(regs::CTRL, 0).map_err(axi)?;
    Ok(())
}

pub(super) fn aresetn_in_each_state(
    b: &mut Bench,
    inp: &CoreInput,
    certified: Option<&CoreInput>,
) -> Check {
    // every state but IDLE and OUT (a clean run's, and CERT and NCP, the
    // Newton step's, on an image whose run takes them)
    for target in 1..SEQUENCER.states.len() as u8 {
        let name = SEQUENCER.state_name(target);
        if name == "OUT" {
            continue;
        }
        let inp = if name == "CERT" || name == "NCP" {
            certified.ok_or("no image that takes CERT")?
        } else {
            inp
        };
        if !b.start_until(inp, target)? {
            return Err(format!("the run never reached {name}"));
        }
        b.bus().reset(1 + u32::from(target) % 3).map_err(axi)?;
        b.expect_clean(&format!("ARESETN in {name}"), 0)?;
        b.run_image(&format!("run after ARESETN in {name}"), inp)?;
    }
    Ok(())
}
