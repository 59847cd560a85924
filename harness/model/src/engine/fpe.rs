//! The binary32 engine's programs, their static schedule and ROM.
//!
//! The LDL^T inverse runs on `rtl/core/fpe.v`, a
//! small statically scheduled engine: a 64-entry register file, a
//! multiplier, two fused multiply-add units (`+-a*b +- c`, rounded once,
//! through `fp32_fma`; the second also runs multiplies), one reciprocal
//! unit (`1 / b` through `fp32_div`) and a misc unit (sign flip, pivot
//! compare). This module owns:
//! - the programs, as operation lists in the order documented in
//!   `docs/numerics.md` (built from their own loops, independently of
//!   `core_model`, and checked against it by [`execute`]);
//! - the list scheduler and register allocator that turn a program into a
//!   per-cycle ROM ([`schedule`]), with a cycle-accurate check of the
//!   result ([`run_schedule`]);
//! - the Verilog ROM module, `rtl/core/fpe_rom.v` ([`emit_rom`]).
//!
//! Timing contract with the RTL: an operation issued from ROM slot t reads
//! its operands at edge t+2 and its result is written at edge t+L+3, where
//! L is the unit latency. A consumer may issue at slot t+L+1: its operand
//! is then taken from the producing unit's output on the edge the result is
//! written (a bypass, selected per operand by the ROM word), and from the
//! register file at any later slot. A register may be rewritten at the edge
//! of its last read. The
//! register file is three LUT-RAM banks with one write port each: the
//! multiplier's; the second fused multiply-add's, which also takes the
//! external loads; and one shared by the first fused multiply-add, the
//! reciprocal and the misc unit. A register's current bank is tracked per
//! address, so allocation is unconstrained, but at most one shared-bank
//! result, and one second-fused-multiply-add result or load, may land on
//! any edge.

// Index loops below mirror the documented formulas (a_ij, l_ik, ...).
#![allow(clippy::needless_range_loop)]

use std::collections::BTreeMap;
use std::fmt::Write as _;

use crate::fp32;
use crate::fp32::ONE;
use crate::tri::tri_index;

/// Functional units of the engine.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, PartialOrd, Ord)]
pub enum Unit {
    /// fp32_mul, latency 3 (its own register bank).
    Mul,
    /// a second fused multiply-add, fp32_fma, latency 5, with its own
    /// register bank (which also takes the external loads). It also runs
    /// multiplies, as `a * b + (-0)`, which is `a * b` bit for bit (the
    /// exact sum is the product, and a zero product keeps its sign:
    /// +0 + -0 = +0, -0 + -0 = -0).
    Fma2,
    /// fp32_fma, latency 5 (`+-a*b +- c`, one rounding).
    Fma,
    /// fp32_div with dividend 1.0 (radix 4, BITS_PER_STAGE = 4), latency 9.
    Rcp,
    /// sign flip or compare, latency 1.
    Misc,
}

impl Unit {
    /// Pipeline latency of the unit itself.
    pub fn latency(self) -> usize {
        match self {
            Unit::Mul => 3,
            Unit::Fma | Unit::Fma2 => 5,
            Unit::Rcp => 9,
            Unit::Misc => 1,
        }
    }
    /// Slots from issue to the first slot that may read the result (through
    /// the bypass; from the register file one slot later).
    pub fn ready_after(self) -> usize {
        self.latency() + 1
    }
    /// The 3-bit bypass code of an operand taken from this unit's output
    /// (0 is the register file).
    pub fn bypass_code(self) -> u8 {
        match self {
            Unit::Mul => 1,
            Unit::Fma => 2,
            Unit::Rcp => 3,
            Unit::Misc => 4,
            Unit::Fma2 => 5,
        }
    }
    /// The units in ROM-field order.
    pub const ALL: [Unit; 5] = [Unit::Mul, Unit::Fma2, Unit::Fma, Unit::Rcp, Unit::Misc];
}

/// Operation kinds.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Kind {
    /// a * b
    Mul,
    /// `(neg_p ? -a*b : a*b) + (neg_c ? -c : c)`, rounded once
    Fma {
        /// negate the product
        neg_p: bool,
        /// negate the addend
        neg_c: bool,
    },
    /// 1 / b
    Rcp,
    /// -a (exact sign flip)
    Neg,
    /// singular |= !(a > b); no result
    CmpGt,
}

impl Kind {
    /// The unit class (a multiply or a fused multiply-add may also issue on
    /// [`Unit::Fma2`]).
    fn unit(self) -> Unit {
        match self {
            Kind::Mul => Unit::Mul,
            Kind::Fma { .. } => Unit::Fma,
            Kind::Rcp => Unit::Rcp,
            Kind::Neg | Kind::CmpGt => Unit::Misc,
        }
    }
    /// True if this kind can issue on `u`.
    fn runs_on(self, u: Unit) -> bool {
        self.unit() == u || (matches!(self, Kind::Mul | Kind::Fma { .. }) && u == Unit::Fma2)
    }
}

/// Register numbers of the engine's fixed layout.
pub mod layout {
    /// Registers in the file.
    pub const NREG: usize = 64;
    /// Read-only constant +0.0.
    pub const ZERO: usize = 0;
    /// Read-only constant 1.0.
    pub const ONE: usize = 1;
    /// Read-only constant 2^-18 (pivot threshold factor).
    pub const TINY: usize = 2;
    /// P (21 entries, upper triangle row-major), written by INV.
    pub const P: usize = 3;
    /// A lower triangle (21, index tri_index(j, i) for i >= j), loaded before INV.
    pub const A: usize = 36;
    /// First register never pinned.
    pub const FREE: usize = 57;
}

/// An operand: a constant register, a pinned input register, or a value.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Src {
    /// A fixed register (constant or pinned input).
    Reg(usize),
    /// The result of op `id`.
    Val(usize),
}

/// One operation.
#[derive(Clone, Debug)]
pub struct Op {
    /// What it computes.
    pub kind: Kind,
    /// First operand (unused by Rcp).
    pub a: Src,
    /// Second operand (unused by Neg).
    pub b: Src,
    /// The addend (Fma only).
    pub c: Src,
    /// The result must land in this register (a program output).
    pub pin: Option<usize>,
}

/// A program: operations in a valid (topological) order.
#[derive(Clone, Debug, Default)]
pub struct Program {
    /// Name used in the ROM.
    pub name: &'static str,
    /// Operations; `Src::Val(i)` refers to `ops[i]`.
    pub ops: Vec<Op>,
    /// Registers the program reads as inputs (pinned inputs).
    pub inputs: Vec<usize>,
    /// Registers that are live and read-only during the program and must
    /// not be used for temporaries.
    pub reserved: Vec<usize>,
    /// Inputs written by the external load port while the program runs:
    /// (register, write edge in slot coordinates). An operation reads such
    /// a register from slot `edge - 1` on (read edge `edge + 1`), and no
    /// second-multiplier result may land on that edge (the loads use its
    /// bank's write port).
    pub loads: Vec<(usize, usize)>,
}

impl Program {
    fn push(&mut self, kind: Kind, a: Src, b: Src) -> Src {
        self.ops.push(Op {
            kind,
            a,
            b,
            c: ZERO_SRC,
            pin: None,
        });
        Src::Val(self.ops.len() - 1)
    }
    /// `(neg_p ? -a*b : a*b) + (neg_c ? -c : c)`, one rounding.
    fn fma(&mut self, a: Src, b: Src, c: Src, neg_p: bool, neg_c: bool) -> Src {
        self.ops.push(Op {
            kind: Kind::Fma { neg_p, neg_c },
            a,
            b,
            c,
            pin: None,
        });
        Src::Val(self.ops.len() - 1)
    }
    fn pin(&mut self, v: Src, reg: usize) {
        match v {
            Src::Val(i) if self.ops[i].pin.is_none() => self.ops[i].pin = Some(reg),
            // every output is a distinct operation by construction
            _ => panic!("program output {reg} is not a fresh value"),
        }
    }
}

const ZERO_SRC: Src = Src::Reg(layout::ZERO);

/// Cycles between the loads of consecutive rows of A: `ivisnav_core` issues
/// the conversion of A[i][j] (j <= i) at a fixed cadence, so that it is
/// written into the engine on edge [`load_edge`]`(i, j)` of INV.
pub const LOAD_ROW_PERIOD: usize = 6;

/// The edge (in INV's slot coordinates: the engine starts on the edge of
/// the first load) on which A[i][j], j <= i, is written into the engine.
/// P2 captures row i of A every N cycles and each row's i + 1 conversions
/// follow it; for N > 6 the core delays the whole cadence by 5 (N - 6)
/// cycles, so that row 5 is still captured before it is converted
/// (docs/architecture.md, "INV overlapped with P2").
pub fn load_edge(i: usize, j: usize) -> usize {
    LOAD_ROW_PERIOD * i + j
}

/// The LDL^T inverse program (order of `docs/numerics.md`).
pub fn inv_program() -> Program {
    use layout::*;
    let mut p = Program {
        name: "inv",
        ..Program::default()
    };
    let a_in = |i: usize, j: usize| Src::Reg(A + tri_index(j.min(i), j.max(i)));
    let mut a: Vec<Vec<Src>> = (0..6)
        .map(|i| (0..6).map(|j| a_in(i, j)).collect())
        .collect();
    let mut l = [[ZERO_SRC; 6]; 6];
    let mut inv = [ZERO_SRC; 6];
    let mut t = [ZERO_SRC; 6];
    for k in 0..6 {
        t[k] = p.push(Kind::Mul, a_in(k, k), Src::Reg(TINY));
        p.push(Kind::CmpGt, a[k][k], t[k]);
        inv[k] = p.push(Kind::Rcp, ZERO_SRC, a[k][k]);
        for i in k + 1..6 {
            l[i][k] = p.push(Kind::Mul, a[i][k], inv[k]);
        }
        for j in k + 1..6 {
            for i in j..6 {
                // the next pivot: (a_ik a_ik) inv_k, the square off the chain
                a[i][j] = if i == k + 1 && j == k + 1 {
                    let sq = p.push(Kind::Mul, a[i][k], a[i][k]);
                    p.fma(sq, inv[k], a[i][j], true, false)
                } else {
                    p.fma(l[i][k], a[j][k], a[i][j], true, false)
                };
            }
        }
    }
    // Signs. M = L^-1 (rows 1..4; row 5 is in its own sign, below) and
    // w = m inv (k < 5) are held negated, mn = -m and wn = -w, and every
    // sign flip of the documented order is folded into the fused
    // multiply-add's sign inputs, so that the program needs no Neg and its
    // results are bit for bit those of `core_model::ldl_inverse`, signed
    // zeros included. Only identities that
    // hold for every binary32 value are used: negating an operand of the
    // fused multiply-add is exact (its exact sum is negated term by term),
    // (-a) b = -(a b) and -(-a) = a. (Not -(x - y) = (-x) - (-y): it fails
    // for x = y, where both sides are +0.)
    // mn_ij = s, with fma(l_ik, m_kj, s) = fma(-l_ik, mn_kj, s)
    let mut mn = [[ZERO_SRC; 6]; 6];
    for j in 0..6 {
        for i in j + 1..5 {
            let mut s = l[i][j];
            for k in j + 1..i {
                s = p.fma(l[i][k], mn[k][j], s, true, false);
            }
            mn[i][j] = s;
        }
    }
    // M's last row in its own sign, m_5j for j < 4 (m_54 = -l_54 is only
    // read through sign inputs): s = -l_5j - l_5,j+1 m_j+1,j = fma(l, mn,
    // -l_5j), then s - l_5k m_kj = fma(l_5k, mn_kj, s)
    let mut m5 = [ZERO_SRC; 4];
    for j in 0..4 {
        let mut s = p.fma(l[5][j + 1], mn[j + 1][j], l[5][j], false, true);
        for k in j + 2..5 {
            s = p.fma(l[5][k], mn[k][j], s, false, false);
        }
        m5[j] = s;
    }
    let mut wn = [[ZERO_SRC; 6]; 6];
    for j in 0..6 {
        for k in j + 1..5 {
            wn[k][j] = p.push(Kind::Mul, mn[k][j], inv[k]);
        }
    }
    // P's last column, P_i5 = w_5i = m_5i inv_5 on the multiplier, and
    // P_45 = -(l_54 inv_5) + (-0): the sign flip of m_54 = -l_54 is the
    // fused multiply-add's product negation
    let w5: Vec<Src> = (0..5)
        .map(|i| {
            if i < 4 {
                p.push(Kind::Mul, m5[i], inv[5])
            } else {
                p.fma(l[5][4], inv[5], ZERO_SRC, true, true)
            }
        })
        .collect();
    // the operands of the k = 5 term's product m_5i m_5j, and whether the
    // product's sign is flipped (m_54 = -l_54 enters as l_54)
    let m5_of = |i: usize| {
        if i < 4 {
            (m5[i], false)
        } else {
            (l[5][4], true)
        }
    };
    let mut p_diag = [ZERO_SRC; 6];
    for i in 0..6 {
        for j in i..6 {
            // every term m_ki w_kj = mn_ki wn_kj
            let s = if j == 5 && i < 5 {
                w5[i]
            } else {
                let mut s = if i == j { inv[j] } else { ZERO_SRC };
                for k in j + 1..6 {
                    // the k = 5 term as (m_5i m_5j) inv_5: the product is
                    // formed before inv_5 is ready; with m_54 = -l_54 it is
                    // -(m_5i l_54), its sign the product negation
                    let (x, y, neg) = if k == 5 {
                        let ((xi, ni), (xj, nj)) = (m5_of(i), m5_of(j));
                        (p.push(Kind::Mul, xi, xj), inv[5], ni != nj)
                    } else {
                        (mn[k][i], wn[k][j], false)
                    };
                    s = if i < j && k == j + 1 {
                        // fma(m, w, w_ji) = fma(mn, wn, -wn_ji)
                        p.fma(x, y, wn[j][i], neg, true)
                    } else {
                        p.fma(x, y, s, neg, false)
                    };
                }
                s
            };
            p.pin(s, P + tri_index(i, j));
            if i == j {
                p_diag[j] = s;
            }
        }
    }
    // variance-inflation test: SINGULAR if P_jj >= 1 / (a0_jj 2^-18), i.e.
    // the binary32 inverse amplifies coordinate j by 2^18 or more (t_j is
    // the pivot test's threshold; its reciprocal is formed off the chain, so
    // that only a compare follows P_jj)
    for j in 0..6 {
        let q = p.push(Kind::Rcp, ZERO_SRC, t[j]);
        p.push(Kind::CmpGt, q, p_diag[j]);
    }
    p.inputs = (0..21).map(|k| A + k).collect();
    p.loads = (0..6)
        .flat_map(|i| (0..=i).map(move |j| (A + tri_index(j, i), load_edge(i, j))))
        .collect();
    p
}

/// Executes a program on the fp32 model: `regs` holds the register file
/// (inputs and constants); pinned results are written back into it.
/// Returns the singular flag.
pub fn execute(p: &Program, regs: &mut [u32; layout::NREG]) -> bool {
    regs[layout::ZERO] = 0;
    regs[layout::ONE] = ONE;
    regs[layout::TINY] = PIVOT_REL;
    let mut vals = vec![0u32; p.ops.len()];
    let mut singular = false;
    for (i, op) in p.ops.iter().enumerate() {
        let get = |s: Src| match s {
            Src::Reg(r) => regs[r],
            Src::Val(v) => vals[v],
        };
        let (a, b) = (get(op.a), get(op.b));
        vals[i] = match op.kind {
            Kind::Mul => fp32::mul(a, b).0,
            Kind::Fma { neg_p, neg_c } => fma_signed(a, b, get(op.c), neg_p, neg_c),
            Kind::Rcp => fp32::div(ONE, b).0,
            Kind::Neg => a ^ 0x8000_0000,
            Kind::CmpGt => {
                if !fp32::gt(a, b) {
                    singular = true;
                }
                0
            }
        };
        if let Some(r) = op.pin {
            regs[r] = vals[i];
        }
    }
    singular
}

/// The fused multiply-add unit's operation: the signs applied to `a` and
/// `c`, then `fp32::fma`.
fn fma_signed(a: u32, b: u32, c: u32, neg_p: bool, neg_c: bool) -> u32 {
    let sign = |neg: bool| if neg { 0x8000_0000 } else { 0 };
    fp32::fma(a ^ sign(neg_p), b, c ^ sign(neg_c)).0
}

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
/// writes on the read edge) on a register file. Returns the singular flag.
/// This checks the allocation independently of [`execute`].
///
/// # Panics
/// If a bypassed operand names a unit that writes nothing to that register
/// on the read edge (a scheduler bug).
pub fn run_schedule(s: &Schedule, regs: &mut [u32; layout::NREG]) -> bool {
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
    let mut singular = false;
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
                            if !fp32::gt(va, vb) {
                                singular = true;
                            }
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
    singular
}

/// The ROM module `rtl/core/fpe_rom.v` for `rtl/core/fpe.v`: every program,
/// back to back, as a combinational `case` on the slot address. Its header
/// lists each program's start address and length; `ivisnav_core` starts
/// INV at its address and `ivisnav_top` holds its length as `FPE_INV_LEN`
/// (both from `rtl/core/fpe_layout.vh`, generated with the ROM by
/// `rtl_gen`).
pub fn emit_rom(scheds: &[Schedule]) -> String {
    let mut out = String::new();
    let _ = writeln!(
        out,
        "// fpe_rom.v: generated by `cargo run -p ivisnav-model --bin gen-rtl`; do not edit.\n\
         //\n\
         // Purpose: the program ROM of fpe.v, one {ROM_WIDTH}-bit word per slot.\n\
         // Word layout (MSB first): end | mul{{en,a,fa,b,fb,dst}} |\n\
         // fma2{{en,negp,negc,a,fa,b,fb,c,fc,dst}} | fma{{en,negp,negc,a,fa,b,fb,c,fc,dst}} |\n\
         // rcp{{en,b,fb,dst}} | misc{{en,cmp,a,fa,b,fb,dst}};\n\
         // register fields 6 bits, bypass fields (fa, fb, fc) 3 bits: 0 register file,\n\
         // 1 mul, 2 fma, 3 rcp, 4 misc, 5 fma2 output.\n\
         // Programs (start address, length in slots):"
    );
    let mut base = 0;
    for s in scheds {
        let _ = writeln!(out, "//   {}: {base}, {}", s.name.to_uppercase(), s.len());
        if let (Some(first), Some(last)) = (
            s.loads.iter().map(|l| l.1).min(),
            s.loads.iter().map(|l| l.1).max(),
        ) {
            let _ = writeln!(
                out,
                "//     ({} registers loaded while it runs, on edges {first}..{last}: fpe.rs load_edge)",
                s.loads.len()
            );
        }
        base += s.len();
    }
    let _ = write!(
        out,
        "`default_nettype none\n\n\
         module fpe_rom (\n    \
         input  wire [8:0]  i_addr,  // slot address\n    \
         output reg  [{}:0] o_word  // its word (zero beyond the programs)\n\
         );\n\n    \
         // the contents are data, not logic worth covering\n    \
         /* verilator coverage_off */\n    \
         always @(*) begin\n        \
         // a block RAM, with word_q of fpe.v as its output register\n        \
         (* rom_style = \"block\" *) case (i_addr)\n",
        ROM_WIDTH - 1
    );
    let mut addr = 0;
    for s in scheds {
        for (k, slot) in s.slots.iter().enumerate() {
            let end = k + 1 == s.len();
            let w = encode(slot, end);
            if w.iter().any(|&b| b) {
                let _ = writeln!(
                    out,
                    "            9'd{addr}: o_word = {ROM_WIDTH}'h{};",
                    hex(&w)
                );
            }
            addr += 1;
        }
    }
    let _ = writeln!(out, "            default: o_word = {ROM_WIDTH}'h0;");
    out.push_str(
        "        \
         endcase\n    \
         end\n    \
         /* verilator coverage_on */\n\n\
         endmodule\n\n\
         `default_nettype wire\n",
    );
    out
}

/// Width of a ROM word in bits.
pub const ROM_WIDTH: usize = 140;

/// A word's bits as hex digits, MSB first (the leading digit holds the
/// `ROM_WIDTH % 4` top bits).
fn hex(bits: &[bool]) -> String {
    let pad = (4 - bits.len() % 4) % 4;
    let mut padded = vec![false; pad];
    padded.extend_from_slice(bits);
    padded
        .chunks(4)
        .map(|c| {
            let v = c.iter().fold(0u32, |acc, &b| (acc << 1) | u32::from(b));
            char::from_digit(v, 16).unwrap_or('0')
        })
        .collect()
}

/// Packs one slot into the [`ROM_WIDTH`]-bit ROM word, MSB first (layout in
/// [`emit_rom`]'s header; `rtl/core/fpe.v` decodes it).
pub fn encode(slot: &Issue, end: bool) -> Vec<bool> {
    let mut w: Vec<bool> = vec![end];
    let mut put = |v: usize, bits: usize| {
        for k in (0..bits).rev() {
            w.push((v >> k) & 1 == 1);
        }
    };
    let fw = |u: Option<Unit>| u.map_or(0, Unit::bypass_code) as usize;
    // per unit, MSB first: en, [flags], [a, fa], b, fb, [c, fc], dst; the
    // fields a unit lacks are absent (not zero-filled)
    for unit in Unit::ALL {
        let l = unit_fields(unit);
        let (has_a, has_c) = (l.has_a, l.has_c);
        let width = l.bits();
        let Some(o) = slot.ops[unit as usize] else {
            put(0, width);
            continue;
        };
        put(1, 1);
        match unit {
            Unit::Fma | Unit::Fma2 => {
                put(usize::from(o.neg_p), 1);
                put(usize::from(o.neg_c), 1);
            }
            Unit::Misc => put(usize::from(o.flag), 1),
            _ => {}
        }
        if has_a {
            put(o.a & 0x3F, ROM_REG_BITS);
            put(fw(o.fwd_a), ROM_FWD_BITS);
        }
        put(o.b & 0x3F, ROM_REG_BITS);
        put(fw(o.fwd_b), ROM_FWD_BITS);
        if has_c {
            put(o.c & 0x3F, ROM_REG_BITS);
            put(fw(o.fwd_c), ROM_FWD_BITS);
        }
        put(o.dst & 0x3F, ROM_REG_BITS);
    }
    debug_assert_eq!(w.len(), ROM_WIDTH);
    w
}

/// binary32 2^-18, the relative pivot threshold (the engine's constant
/// register [`layout::TINY`]): a pivot d_k <= 2^-18 a_kk (about 64 n 2^-24:
/// beyond binary32 rounding noise of an equilibrated matrix) is SINGULAR;
/// no matrix with cond(A) < 2^18 can trip it.
pub const PIVOT_REL: u32 = 0x3680_0000;

/// Bits of a register field of the ROM word.
pub const ROM_REG_BITS: usize = 6;
/// Bits of a bypass field (0 register file, else [`Unit::bypass_code`]).
pub const ROM_FWD_BITS: usize = 3;

/// The fields one unit has in the ROM word, MSB first: `EN`, the flags,
/// `A`/`FA` (if it has operand a), `B`/`FB`, `C`/`FC` (if it has operand c),
/// `D`.
#[derive(Debug, Clone, Copy)]
pub struct UnitFields {
    /// Prefix of its field names in `rtl/core/fpe_fields.vh`.
    pub prefix: &'static str,
    /// Its flag bits, in order.
    pub flags: &'static [&'static str],
    /// It reads operand a.
    pub has_a: bool,
    /// It reads operand c.
    pub has_c: bool,
}

impl UnitFields {
    /// Its bits in the word.
    pub fn bits(&self) -> usize {
        let operand = ROM_REG_BITS + ROM_FWD_BITS;
        1 + self.flags.len()
            + usize::from(self.has_a) * operand
            + operand
            + usize::from(self.has_c) * operand
            + ROM_REG_BITS
    }
}

/// A unit's fields (see [`UnitFields`]).
pub const fn unit_fields(unit: Unit) -> UnitFields {
    let (prefix, flags, has_a, has_c): (&str, &[&str], bool, bool) = match unit {
        Unit::Mul => ("MUL", &[], true, false),
        Unit::Fma2 => ("FM2", &["NP", "NC"], true, true),
        Unit::Fma => ("FMA", &["NP", "NC"], true, true),
        Unit::Rcp => ("RCP", &[], false, false),
        Unit::Misc => ("MSC", &["CMP"], true, false),
    };
    UnitFields {
        prefix,
        flags,
        has_a,
        has_c,
    }
}

/// One field of the ROM word: `FPE_<name>` in `rtl/core/fpe_fields.vh`.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct RomField {
    /// Its name (`END`, `MUL_EN`, `FMA_NP`, `RCP_B`, ...).
    pub name: String,
    /// Its least significant bit.
    pub lsb: usize,
    /// Its width.
    pub bits: usize,
}

/// Every field of the ROM word, MSB first, where [`encode`] puts them.
pub fn rom_fields() -> Vec<RomField> {
    let mut fields = Vec::new();
    let mut next = ROM_WIDTH;
    let mut push = |name: String, bits: usize| {
        next -= bits;
        fields.push(RomField {
            name,
            lsb: next,
            bits,
        });
    };
    push("END".to_string(), 1);
    for unit in Unit::ALL {
        let f = unit_fields(unit);
        let p = f.prefix;
        push(format!("{p}_EN"), 1);
        for flag in f.flags {
            push(format!("{p}_{flag}"), 1);
        }
        if f.has_a {
            push(format!("{p}_A"), ROM_REG_BITS);
            push(format!("{p}_FA"), ROM_FWD_BITS);
        }
        push(format!("{p}_B"), ROM_REG_BITS);
        push(format!("{p}_FB"), ROM_FWD_BITS);
        if f.has_c {
            push(format!("{p}_C"), ROM_REG_BITS);
            push(format!("{p}_FC"), ROM_FWD_BITS);
        }
        push(format!("{p}_D"), ROM_REG_BITS);
    }
    fields
}

/// The engine's programs scheduled, in ROM order (the LDL^T inverse, INV;
/// the correction `dx = P r` runs on the MAC array).
pub fn programs() -> Result<Vec<Schedule>, SchedError> {
    Ok(vec![schedule(&inv_program())?])
}

#[cfg(test)]
mod tests {
    use super::*;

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
        }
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
            assert!(!run_schedule(&progs[0], &mut regs));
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
                let other = slot.ops[Unit::Rcp as usize].is_some()
                    || slot.ops[Unit::Mul as usize].is_some();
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
        assert!(run_schedule(&progs[0], &mut regs));
    }
}
