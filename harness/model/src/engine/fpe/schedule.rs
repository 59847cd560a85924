//! The list scheduler and register allocator that turn a [`Program`] into
//! a per-cycle ROM [`Schedule`] ([`schedule()`]), and the cycle-accurate
//! check of a schedule against the RTL's timing contract ([`run_schedule`]).

use std::collections::BTreeMap;

use crate::fp32;
use crate::fp32::ONE;

use super::program::{fma_signed, layout, Kind, Op, Program, Src, Unit, Verdict, PIVOT_REL};

/// Why a program could not be scheduled.
#[derive(Debug, Clone, PartialEq, Eq, thiserror::Error)]
pub enum SchedError {
    /// Not enough registers for the live values.
    #[error("program {0}: out of registers at slot {1}")]
    OutOfRegisters(&'static str, usize),
    /// A pinned register was still in use when its value arrived.
    #[error("program {0}: pinned register {1} busy at edge {2}")]
    PinBusy(&'static str, usize, usize),
}

/// One unit's operation in a ROM slot.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct SlotOp {
    /// Register of operand a (0 when the unit has no a).
    pub a: usize,
    /// Register of operand b (0 when the unit has no b).
    pub b: usize,
    /// Register of the addend c (fused multiply-add only; else 0).
    pub c: usize,
    /// Destination register (0 for compares).
    pub dst: usize,
    /// Compare (misc unit).
    pub flag: bool,
    /// Negate the product (fused multiply-add).
    pub neg_p: bool,
    /// Negate the addend (fused multiply-add).
    pub neg_c: bool,
    /// Operand a comes from this unit's output (bypass), not the file.
    pub fwd_a: Option<Unit>,
    /// Operand b likewise.
    pub fwd_b: Option<Unit>,
    /// Operand c likewise.
    pub fwd_c: Option<Unit>,
}

/// One ROM slot: what each unit issues.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub struct Issue {
    /// Per unit, in [`Unit::ALL`] order.
    pub ops: [Option<SlotOp>; 5],
}

/// A scheduled program.
#[derive(Clone, Debug)]
pub struct Schedule {
    /// Program name.
    pub name: &'static str,
    /// One entry per slot; the program ends at `slots.len()`.
    pub slots: Vec<Issue>,
    /// Issue slot of each op.
    pub issue: Vec<usize>,
    /// Register of each op's result (None for compares).
    pub reg: Vec<Option<usize>>,
    /// The program's loads (register, write edge), as in [`Program::loads`].
    pub loads: Vec<(usize, usize)>,
}

impl Schedule {
    /// Length in cycles from start to done.
    pub fn len(&self) -> usize {
        self.slots.len()
    }
    /// True if empty.
    pub fn is_empty(&self) -> bool {
        self.slots.is_empty()
    }
}

/// True for an operation of kind `k` on unit `u` whose result goes through
/// the shared write port (the first fused multiply-add, the reciprocal, a
/// sign flip); the multiplier and the second fused multiply-add have banks
/// of their own, and compares write nothing.
pub fn writes_shared_bank(k: Kind, u: Unit) -> bool {
    matches!(u, Unit::Fma | Unit::Rcp) || k == Kind::Neg
}

/// The operands an operation reads, `[a, b, c]` with whether each is used:
/// Rcp has no a, Neg no b, and only Fma a c.
fn operands(op: &Op) -> [(Src, bool); 3] {
    [
        (op.a, op.kind != Kind::Rcp),
        (op.b, op.kind != Kind::Neg),
        (op.c, matches!(op.kind, Kind::Fma { .. })),
    ]
}

/// The operands of `op` that are values (results of other ops).
fn value_srcs(op: &Op) -> Vec<usize> {
    operands(op)
        .into_iter()
        .filter_map(|(s, used)| match s {
            Src::Val(i) if used => Some(i),
            _ => None,
        })
        .collect()
}

/// Per op, the longest latency-weighted path (in slots, each op counting
/// its [`Unit::ready_after`]) from its issue to the end of any chain it
/// starts: the list scheduler's priority.
pub fn priorities(p: &Program) -> Vec<usize> {
    let n = p.ops.len();
    let mut users: Vec<Vec<usize>> = vec![Vec::new(); n];
    for (i, op) in p.ops.iter().enumerate() {
        for s in value_srcs(op) {
            users[s].push(i);
        }
    }
    let mut prio = vec![0usize; n];
    for i in (0..n).rev() {
        let own = p.ops[i].kind.unit().ready_after();
        prio[i] = own + users[i].iter().map(|&u| prio[u]).max().unwrap_or(0);
    }
    prio
}

/// The program's critical path in slots: no schedule on these units can
/// issue its last operation's result earlier (a lower bound on its length,
/// less the final write's 2 slots).
pub fn critical_path(p: &Program) -> usize {
    priorities(p).into_iter().max().unwrap_or(0)
}

/// List-schedules a program (critical path first) and allocates registers.
pub fn schedule(p: &Program) -> Result<Schedule, SchedError> {
    let n = p.ops.len();
    let prio = priorities(p);
    let mut issue = vec![usize::MAX; n];
    let mut unit_of: Vec<Unit> = p.ops.iter().map(|o| o.kind.unit()).collect();
    let mut ready_at = vec![usize::MAX; n];
    let mut done = 0;
    let mut slot = 0;
    let mut slots: Vec<Issue> = Vec::new();
    // The register file is three single-write-port banks: the multiplier's,
    // the second fused multiply-add's (also the loads'), and the shared one
    // of the first fused multiply-add, the reciprocal and the misc unit. At
    // most one of the latter three may write on any edge, and the second
    // fused multiply-add not on a load's.
    let mut shared_write: std::collections::HashSet<usize> = std::collections::HashSet::new();
    // the loads use the second fused multiply-add's write port
    let load_edges: std::collections::HashSet<usize> = p.loads.iter().map(|&(_, e)| e).collect();
    // the first slot that may read each loaded register from the file
    let mut load_ready = [0usize; layout::NREG];
    for &(r, e) in &p.loads {
        load_ready[r] = e.saturating_sub(1);
    }
    let regs_ready = |op: &Op, slot: usize| {
        operands(op)
            .iter()
            .all(|&(s, used)| !used || !matches!(s, Src::Reg(r) if load_ready[r] > slot))
    };
    while done < n {
        // read ports (fpe.v): the misc unit's operand b shares the
        // reciprocal's port and its operand a the multiplier's a, so the
        // misc unit issues only in a slot where neither does
        let mut rcp_or_mul = false;
        for unit in Unit::ALL {
            if rcp_or_mul && unit == Unit::Misc {
                continue;
            }
            let mut best: Option<usize> = None;
            for i in 0..n {
                if issue[i] != usize::MAX || !p.ops[i].kind.runs_on(unit) {
                    continue;
                }
                if writes_shared_bank(p.ops[i].kind, unit)
                    && shared_write.contains(&(slot + unit.latency() + 3))
                {
                    continue;
                }
                if unit == Unit::Fma2 && load_edges.contains(&(slot + unit.latency() + 3)) {
                    continue;
                }
                if value_srcs(&p.ops[i]).iter().all(|&s| ready_at[s] <= slot)
                    && regs_ready(&p.ops[i], slot)
                    && best.is_none_or(|b| prio[i] > prio[b])
                {
                    best = Some(i);
                }
            }
            if let Some(i) = best {
                rcp_or_mul |= matches!(unit, Unit::Rcp | Unit::Mul);
                issue[i] = slot;
                unit_of[i] = unit;
                ready_at[i] = slot + unit.ready_after();
                if writes_shared_bank(p.ops[i].kind, unit) {
                    shared_write.insert(slot + unit.latency() + 3);
                }
                done += 1;
            }
        }
        slot += 1;
    }
    // register allocation over [write edge, last read edge]
    let write_edge = |i: usize| issue[i] + unit_of[i].latency() + 3;
    let mut last_read = vec![0usize; n];
    for (i, op) in p.ops.iter().enumerate() {
        for s in value_srcs(op) {
            last_read[s] = last_read[s].max(issue[i] + 2);
        }
    }
    let end = (0..n)
        .map(|i| write_edge(i) + 1)
        .chain(p.loads.iter().map(|&(_, e)| e + 1))
        .max()
        .unwrap_or(0);
    let mut free_at = vec![0usize; layout::NREG];
    // pinned inputs are live until their last read
    for (i, op) in p.ops.iter().enumerate() {
        for (s, used) in operands(op) {
            if let (Src::Reg(r), true) = (s, used) {
                if !(layout::P..layout::FREE).contains(&r) {
                    continue;
                }
                free_at[r] = free_at[r].max(issue[i] + 2);
            }
        }
    }
    let mut blocked = [false; layout::NREG];
    for b in blocked.iter_mut().take(layout::P) {
        *b = true; // constants
    }
    for &r in &p.reserved {
        blocked[r] = true;
    }
    for op in &p.ops {
        if let Some(r) = op.pin {
            blocked[r] = true; // outputs: never temporaries
        }
    }
    let mut order: Vec<usize> = (0..n).filter(|&i| p.ops[i].kind != Kind::CmpGt).collect();
    order.sort_by_key(|&i| write_edge(i));
    let mut reg = vec![None; n];
    for i in order {
        let w = write_edge(i);
        let r = if let Some(pr) = p.ops[i].pin {
            if free_at[pr] > w {
                return Err(SchedError::PinBusy(p.name, pr, w));
            }
            pr
        } else {
            (0..layout::NREG)
                .find(|&r| !blocked[r] && free_at[r] <= w)
                .ok_or(SchedError::OutOfRegisters(p.name, issue[i]))?
        };
        // a value nobody reads (only possible for pinned outputs) holds its
        // register to the end
        // (at least w + 1: a value read only through the bypass still
        // occupies its register on its write edge)
        free_at[r] = if p.ops[i].pin.is_some() {
            usize::MAX
        } else {
            last_read[i].max(w + 1)
        };
        reg[i] = Some(r);
    }
    slots.resize(end, Issue::default());
    for (i, op) in p.ops.iter().enumerate() {
        let rd = |s: Src| match s {
            Src::Reg(r) => r,
            Src::Val(v) => reg[v].unwrap_or(0),
        };
        // the bypass is taken exactly when the operand is read on the edge
        // its producer writes it
        let fwd = |s: Src| match s {
            Src::Val(v) if issue[i] == issue[v] + unit_of[v].ready_after() => Some(unit_of[v]),
            _ => None,
        };
        let u = unit_of[i] as usize;
        let flag = matches!(op.kind, Kind::CmpGt);
        let (neg_p, neg_c) = match op.kind {
            Kind::Fma { neg_p, neg_c } => (neg_p, neg_c),
            // a multiply on the second fused multiply-add: a * b + (-0)
            Kind::Mul if unit_of[i] == Unit::Fma2 => (false, true),
            _ => (false, false),
        };
        let (c, fwd_c) = if matches!(op.kind, Kind::Fma { .. }) {
            (rd(op.c), fwd(op.c))
        } else {
            (0, None)
        };
        let (a, fwd_a) = if op.kind == Kind::Rcp {
            (0, None)
        } else {
            (rd(op.a), fwd(op.a))
        };
        let (b, fwd_b) = if op.kind == Kind::Neg {
            (0, None)
        } else {
            (rd(op.b), fwd(op.b))
        };
        slots[issue[i]].ops[u] = Some(SlotOp {
            a,
            b,
            c,
            dst: reg[i].unwrap_or(0),
            flag,
            neg_p,
            neg_c,
            fwd_a,
            fwd_b,
            fwd_c,
        });
    }
    Ok(Schedule {
        name: p.name,
        slots,
        issue,
        reg,
        loads: p.loads.clone(),
    })
}

/// Runs a schedule cycle by cycle with the RTL's timing contract (reads at
/// edge t+2, writes at edge t+L+3, a bypassed operand is the value its unit
/// writes on the read edge) on a register file. Returns the compares'
/// verdict.
/// This checks the allocation independently of [`execute`](super::execute).
///
/// # Panics
/// If a bypassed operand names a unit that writes nothing to that register
/// on the read edge (a scheduler bug).
pub fn run_schedule(s: &Schedule, regs: &mut [u32; layout::NREG]) -> Verdict {
    regs[layout::ZERO] = 0;
    regs[layout::ONE] = ONE;
    regs[layout::TINY] = PIVOT_REL;
    // loaded inputs hold a poison value (a NaN) until their load edge
    let mut load_at: BTreeMap<usize, (usize, u32)> = BTreeMap::new();
    for &(r, e) in &s.loads {
        load_at.insert(e, (r, regs[r]));
        regs[r] = 0x7FC0_DEAD;
    }
    // pending writes: edge -> list of (unit, reg, value)
    let mut pending: BTreeMap<usize, Vec<(Unit, usize, u32)>> = BTreeMap::new();
    let mut verdict = Verdict::default();
    let horizon = s.slots.len() + 32;
    for edge in 0..horizon {
        // reads of slot edge-2 see the file before this edge's writes, or
        // (bypass) the value a unit writes on this edge
        if edge >= 2 && edge - 2 < s.slots.len() {
            let slot = &s.slots[edge - 2];
            let operand = |r: usize, f: Option<Unit>| match f {
                None => regs[r],
                Some(src) => pending
                    .get(&edge)
                    .and_then(|ws| ws.iter().find(|w| w.0 == src && w.1 == r))
                    .map(|w| w.2)
                    .unwrap_or_else(|| {
                        panic!("{}: no {src:?} result for r{r} at edge {edge}", s.name)
                    }),
            };
            let mut issued = Vec::new();
            for (u, unit) in Unit::ALL.iter().enumerate() {
                if let Some(op) = slot.ops[u] {
                    let (a, b, dst, flag) = (op.a, op.b, op.dst, op.flag);
                    let va = if *unit == Unit::Rcp {
                        0
                    } else {
                        operand(a, op.fwd_a)
                    };
                    let vb = if *unit == Unit::Misc && !flag {
                        0
                    } else {
                        operand(b, op.fwd_b)
                    };
                    let res = match (unit, flag) {
                        (Unit::Mul, _) => fp32::mul(va, vb).0,
                        (Unit::Fma | Unit::Fma2, _) => {
                            fma_signed(va, vb, operand(op.c, op.fwd_c), op.neg_p, op.neg_c)
                        }
                        (Unit::Rcp, _) => fp32::div(ONE, vb).0,
                        (Unit::Misc, false) => va ^ 0x8000_0000,
                        (Unit::Misc, true) => {
                            verdict.compare(va, vb);
                            continue;
                        }
                    };
                    issued.push((edge - 2 + unit.latency() + 3, *unit, dst, res));
                }
            }
            for (at, unit, dst, res) in issued {
                pending.entry(at).or_default().push((unit, dst, res));
            }
        }
        let loading = load_at.contains_key(&edge);
        if let Some(ws) = pending.remove(&edge) {
            for (unit, r, v) in ws {
                assert!(
                    !(loading && unit == Unit::Fma2),
                    "{}: a {unit:?} result and a load share the write port at edge {edge}",
                    s.name
                );
                if r >= layout::P {
                    regs[r] = v;
                }
            }
        }
        if let Some((r, v)) = load_at.remove(&edge) {
            regs[r] = v;
        }
    }
    verdict
}
