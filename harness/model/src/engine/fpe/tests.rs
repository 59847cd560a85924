//! Unit tests of the engine: ROM field layout, the program against
//! `core_model`, the schedule cycle by cycle, and the schedule's port and
//! register constraints.

use super::*;
use crate::tri::tri_index;

/// Every field of [`rom_fields`] reads back, from [`encode`]'s word,
/// the value the slot put there, and the fields tile the word.
#[test]
fn rom_fields_are_where_encode_puts_them() {
    let fields = rom_fields();
    let mut covered = [false; ROM_WIDTH];
    for f in &fields {
        for b in f.lsb..f.lsb + f.bits {
            assert!(!covered[b], "bit {b} in two fields");
            covered[b] = true;
        }
    }
    assert!(covered.iter().all(|&c| c), "fields leave a bit out");
    let mut slot = Issue { ops: [None; 5] };
    for (k, unit) in Unit::ALL.into_iter().enumerate() {
        slot.ops[k] = Some(SlotOp {
            a: 10 + k,
            b: 20 + k,
            c: 30 + k,
            dst: 40 + k,
            flag: true,
            neg_p: k % 2 == 0,
            neg_c: true,
            fwd_a: Some(Unit::ALL[(k + 1) % 5]),
            fwd_b: Some(Unit::ALL[(k + 2) % 5]),
            fwd_c: Some(Unit::ALL[(k + 3) % 5]),
        });
        assert_eq!(Unit::ALL[k], unit);
    }
    let w = encode(&slot, true);
    let read = |name: &str| {
        let f = fields.iter().find(|f| f.name == name).expect(name);
        // w is MSB first: bit b of the word is w[ROM_WIDTH - 1 - b]
        (0..f.bits).rev().fold(0usize, |acc, i| {
            (acc << 1) | usize::from(w[ROM_WIDTH - 1 - (f.lsb + i)])
        })
    };
    assert_eq!(read("END"), 1);
    for (k, unit) in Unit::ALL.into_iter().enumerate() {
        let f = unit_fields(unit);
        let p = f.prefix;
        let code = |u: usize| usize::from(Unit::ALL[u % 5].bypass_code());
        assert_eq!(read(&format!("{p}_EN")), 1);
        assert_eq!(read(&format!("{p}_B")), 20 + k);
        assert_eq!(read(&format!("{p}_FB")), code(k + 2));
        assert_eq!(read(&format!("{p}_D")), 40 + k);
        if f.has_a {
            assert_eq!(read(&format!("{p}_A")), 10 + k);
            assert_eq!(read(&format!("{p}_FA")), code(k + 1));
        }
        if f.has_c {
            assert_eq!(read(&format!("{p}_C")), 30 + k);
            assert_eq!(read(&format!("{p}_FC")), code(k + 3));
            assert_eq!(read(&format!("{p}_NP")), usize::from(k % 2 == 0));
            assert_eq!(read(&format!("{p}_NC")), 1);
        }
        if unit == Unit::Misc {
            assert_eq!(read("MSC_CMP"), 1);
        }
    }
}
use crate::core_model;

fn spd_input(seed: u32) -> [[u32; 6]; 6] {
    // a well-conditioned SPD matrix: diagonally dominant
    let mut a = [[0u32; 6]; 6];
    for i in 0..6 {
        for j in 0..=i {
            let v = if i == j {
                3.0 + i as f32 * 0.25
            } else {
                0.1 * ((i * 7 + j * 3 + seed as usize) % 11) as f32 - 0.5
            };
            a[i][j] = v.to_bits();
            a[j][i] = v.to_bits();
        }
    }
    a
}

fn load(a: &[[u32; 6]; 6]) -> [u32; layout::NREG] {
    let mut regs = [0u32; layout::NREG];
    for i in 0..6 {
        for j in 0..=i {
            regs[layout::A + tri_index(j, i)] = a[i][j];
        }
    }
    regs
}

#[test]
fn inv_program_follows_the_documented_order() {
    for seed in 0..20 {
        let a = spd_input(seed);
        let (p_model, sing) = core_model::ldl_inverse(&a);
        let mut regs = load(&a);
        let s = execute(&inv_program(), &mut regs);
        assert_eq!(s, sing);
        for k in 0..21 {
            assert_eq!(regs[layout::P + k], p_model[k], "P[{k}] seed {seed}");
        }
        assert_m_kept(&regs, &a, &format!("program, seed {seed}"));
    }
}

/// M = L^-1 is in its 15 registers after INV, each word the model's
/// `ldl_factors` m_ij with the sign `m_negated` gives (a negation is a
/// sign-bit flip, zeros included).
fn assert_m_kept(regs: &[u32; layout::NREG], a: &[[u32; 6]; 6], what: &str) {
    let f = core_model::ldl_factors(a, PIVOT_REL);
    for i in 1..6 {
        for j in 0..i {
            let want = f.m[i][j] ^ if m_negated(i, j) { 0x8000_0000 } else { 0 };
            let got = regs[m_reg(i, j)];
            assert_eq!(got, want, "{what}: m_{i}{j} {got:08x}, model {want:08x}");
        }
    }
}

#[test]
fn m_registers_are_distinct_and_outside_p_and_a() {
    let regs: std::collections::BTreeSet<usize> = (1..6)
        .flat_map(|i| (0..i).map(move |j| m_reg(i, j)))
        .collect();
    assert_eq!(regs.len(), 15);
    for &r in &regs {
        assert!((layout::P + 21..layout::A).contains(&r), "m register {r}");
    }
    const { assert!(layout::A + 21 <= layout::FREE && layout::FREE <= layout::NREG) };
}

/// Sparse matrices of small integers, whose eliminations cancel
/// exactly and produce zeros of both signs: the program's sign folding
/// must reproduce the model's signed zeros (and flags) bit for bit,
/// both as a program and as a schedule.
#[test]
fn signed_zeros_match_the_model() {
    let mut seed = 0x9E37_79B9_u32;
    let mut next = || {
        seed ^= seed << 13;
        seed ^= seed >> 17;
        seed ^= seed << 5;
        seed
    };
    let progs = programs().expect("schedulable");
    let mut neg_zeros = 0;
    for case in 0..3000 {
        let mut a = [[0u32; 6]; 6];
        for i in 0..6 {
            for j in 0..=i {
                let v = if i == j {
                    4.0 + (next() % 3) as f32
                } else if next() % 3 == 0 {
                    (next() % 5) as f32 - 2.0
                } else {
                    0.0
                };
                a[i][j] = v.to_bits();
                a[j][i] = v.to_bits();
            }
        }
        let (p_model, sing) = core_model::ldl_inverse(&a);
        neg_zeros += p_model.iter().filter(|&&v| v == 0x8000_0000).count();
        let mut regs = load(&a);
        assert_eq!(execute(&inv_program(), &mut regs), sing, "case {case}");
        let mut sched = load(&a);
        assert_eq!(run_schedule(&progs[0], &mut sched), sing, "case {case}");
        for k in 0..21 {
            assert_eq!(
                regs[layout::P + k],
                p_model[k],
                "program P[{k}] case {case}"
            );
            assert_eq!(
                sched[layout::P + k],
                p_model[k],
                "schedule P[{k}] case {case}"
            );
        }
        assert_m_kept(&regs, &a, &format!("program, case {case}"));
        assert_m_kept(&sched, &a, &format!("schedule, case {case}"));
    }
    assert!(neg_zeros > 100, "the set must exercise -0 ({neg_zeros})");
}

#[test]
fn schedules_are_correct_cycle_by_cycle() {
    let progs = programs().expect("schedulable");
    for seed in 0..20 {
        let a = spd_input(seed);
        let (p_model, _) = core_model::ldl_inverse(&a);
        let mut regs = load(&a);
        assert_eq!(run_schedule(&progs[0], &mut regs), Verdict::default());
        for k in 0..21 {
            assert_eq!(regs[layout::P + k], p_model[k], "P[{k}] seed {seed}");
        }
    }
}

#[test]
fn schedule_lengths_and_registers() {
    let progs = programs().expect("schedulable");
    for (s, prog) in progs.iter().zip([inv_program()]) {
        let used = s.reg.iter().flatten().max().copied().unwrap_or(0);
        let muls = prog.ops.iter().filter(|o| o.kind == Kind::Mul).count();
        eprintln!(
            "fpe program {}: {} cycles, critical path {} slots, {muls} multiplies, highest register {used}",
            s.name,
            s.len(),
            critical_path(&prog)
        );
        assert!(critical_path(&prog) <= s.len());
        assert!(used < layout::NREG);
    }
}

/// The core collects P from the engine's three write ports during INV
/// (rtl/core/ivisnav_core.v, "P: collected during INV"): that is only
/// right if each P register is written exactly once in the program, by
/// the operation pinned to it.
#[test]
fn p_registers_are_written_once() {
    let progs = programs().expect("schedulable");
    let inv = &progs[0];
    let mut writes = [0usize; 21];
    for slot in &inv.slots {
        for (u, unit) in Unit::ALL.iter().enumerate() {
            let Some(op) = slot.ops[u] else { continue };
            if *unit == Unit::Misc && op.flag {
                continue; // compares write nothing
            }
            if (layout::P..layout::P + 21).contains(&op.dst) {
                writes[op.dst - layout::P] += 1;
            }
        }
    }
    assert_eq!(writes, [1; 21], "writes per P register");
}

/// One write per bank and edge: the shared bank takes at most one
/// fused multiply-add, reciprocal or sign-flip result, and the second
/// fused multiply-add's bank either its result or a load.
#[test]
fn write_ports_are_never_double_booked() {
    for s in programs().expect("schedulable") {
        let mut shared = std::collections::HashSet::new();
        let mut fma2 = std::collections::HashSet::new();
        for &(_, e) in &s.loads {
            assert!(fma2.insert(e), "{}: two loads at edge {e}", s.name);
        }
        for (t, slot) in s.slots.iter().enumerate() {
            for (u, unit) in Unit::ALL.iter().enumerate() {
                let Some(op) = slot.ops[u] else { continue };
                let edge = t + unit.latency() + 3;
                let port = match unit {
                    Unit::Mul => continue,
                    Unit::Fma2 => &mut fma2,
                    Unit::Misc if op.flag => continue, // compares write nothing
                    _ => &mut shared,
                };
                assert!(port.insert(edge), "{}: {unit:?} at slot {t}", s.name);
            }
        }
    }
}

/// The misc unit reads its operand b through the reciprocal's port of
/// the register file and its operand a through the multiplier's
/// (`fpe.v`), so no slot issues the misc unit with either.
#[test]
fn misc_never_shares_a_slot_with_the_reciprocal_or_the_multiplier() {
    for s in programs().expect("schedulable") {
        for (t, slot) in s.slots.iter().enumerate() {
            let misc = slot.ops[Unit::Misc as usize].is_some();
            let other =
                slot.ops[Unit::Rcp as usize].is_some() || slot.ops[Unit::Mul as usize].is_some();
            assert!(!(misc && other), "{}: slot {t}", s.name);
        }
    }
}

#[test]
fn singular_pivot_is_flagged() {
    let mut a = spd_input(1);
    a[3][3] = 0;
    let progs = programs().expect("schedulable");
    let mut regs = load(&a);
    let v = run_schedule(&progs[0], &mut regs);
    assert!(v.singular && v.nonpositive, "{v:?}");
}
