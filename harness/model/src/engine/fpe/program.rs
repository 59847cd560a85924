//! The engine's units and operations, the program representation, the
//! register layout, the LDL^T inverse program and its reference execution
//! on the fp32 model ([`execute`]).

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
            // fp32_div.v: 2 + ceil(26 / BITS_PER_STAGE)
            Unit::Rcp => 2 + 26_usize.div_ceil(RCP_BITS_PER_STAGE),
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
    /// singular |= !(a > b), nonpositive |= !(a > +0); no result
    CmpGt,
}

impl Kind {
    /// The unit class (a multiply or a fused multiply-add may also issue on
    /// [`Unit::Fma2`]).
    pub(super) fn unit(self) -> Unit {
        match self {
            Kind::Mul => Unit::Mul,
            Kind::Fma { .. } => Unit::Fma,
            Kind::Rcp => Unit::Rcp,
            Kind::Neg | Kind::CmpGt => Unit::Misc,
        }
    }
    /// True if this kind can issue on `u`.
    pub(super) fn runs_on(self, u: Unit) -> bool {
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
    /// Read-only constant 2^-19 (pivot threshold factor, [`PIVOT_REL`]).
    pub const TINY: usize = 2;
    /// P (21 entries, upper triangle row-major), written by INV.
    pub const P: usize = 3;
    /// M = L^-1 (15 entries, strictly lower, row-major: m_10, m_20, m_21,
    /// m_30, ..., m_54 at [`m_index`](super::m_index)), written by INV and
    /// kept to its end, each in the sign [`m_negated`](super::m_negated)
    /// gives: the program's own (rows 1 to 4 and m_54 negated).
    pub const M: usize = 24;
    /// A lower triangle (21, index tri_index(j, i) for i >= j), loaded before INV.
    pub const A: usize = 39;
    /// First register never pinned.
    pub const FREE: usize = 60;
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

/// binary32 2^-19, the relative pivot threshold (the engine's constant
/// register [`layout::TINY`], generated into `fpe_layout.vh` as
/// `FPE_PIVOT_REL`): a pivot d_k <= 2^-19 a_kk (32 times binary32's
/// 2^-24, the rounding noise of an equilibrated matrix), or a variance
/// `P_jj a_jj >= 2^19`, takes the Newton step and the certificate (a
/// pivot or q_j not above +0 is a breakdown); no matrix with cond(A) <
/// 2^19 can trip either (docs/numerics.md, "The core"). It was 2^-21
/// until the runs whose compares passed there but whose binary32 inverse
/// contracted too slowly were measured (`cargo run --release -p
/// ivisnav-model --example adaptive_range -- 30000`: every one of the 1e6
/// decade's 10,719 solved, 3 flagged with `TINY=21`). 2^-22 lets
/// rank-deficient images through unflagged (8 of 300,000; 0 at 2^-21:
/// `cargo run --release -p ivisnav-model --example rank_escape --
/// 300000`), so the threshold stays at or above 2^-21.
pub const PIVOT_REL: u32 = 0x3600_0000;

/// Cycles between the loads of consecutive rows of A: `ivisnav_core` issues
/// the conversion of A[i][j] (j <= i) at a fixed cadence, so that it is
/// written into the engine on edge [`load_edge`]`(i, j)` of INV.
pub const LOAD_ROW_PERIOD: usize = 6;

/// Quotient bits per stage of the reciprocal unit (`fp32_div` in radix 4,
/// `BITS_PER_STAGE` in rtl/core/fpe.v, generated into fpe_layout.vh as
/// `FPE_RCP_BPS`); its latency, [`Unit::latency`], follows from it.
pub const RCP_BITS_PER_STAGE: usize = 4;

/// The edge (in INV's slot coordinates: the engine starts on the edge of
/// the first load) on which A[i][j], j <= i, is written into the engine.
/// P2 captures row i of A every N cycles and each row's i + 1 conversions
/// follow it; for N > 6 the core delays the whole cadence by 5 (N - 6)
/// cycles, so that row 5 is still captured before it is converted
/// (docs/architecture.md, "INV overlapped with P2").
pub fn load_edge(i: usize, j: usize) -> usize {
    LOAD_ROW_PERIOD * i + j
}

/// The place of `m_ij` (i > j) among M's 15 registers from [`layout::M`]:
/// row-major over the strict lower triangle.
pub fn m_index(i: usize, j: usize) -> usize {
    assert!(j < i && i < 6, "m_{i}{j} is not below the diagonal");
    i * (i - 1) / 2 + j
}

/// The register of `m_ij` (i > j) after INV: [`layout::M`] + [`m_index`].
pub fn m_reg(i: usize, j: usize) -> usize {
    layout::M + m_index(i, j)
}

/// Whether INV keeps `m_ij` negated (the program carries M's rows 1 to 4
/// and m_54 with their sign flipped; m_5j, j < 4, in their own sign).
pub fn m_negated(i: usize, j: usize) -> bool {
    i < 5 || j == 4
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
    // M kept to INV's end (for a second factorization on M A M^T)
    for i in 1..5 {
        for j in 0..i {
            p.pin(mn[i][j], m_reg(i, j));
        }
    }
    for (j, &v) in m5.iter().enumerate() {
        p.pin(v, m_reg(5, j));
    }
    p.pin(l[5][4], m_reg(5, 4));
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
    // variance-inflation test: it fails if P_jj >= 1 / (a0_jj 2^-19), i.e.
    // the binary32 inverse amplifies coordinate j by 2^19 or more (t_j is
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

/// The verdict of a program's compares: the engine's two sticky flags
/// (`o_singular`, `o_nonpos` of `rtl/core/fpe.v`).
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub struct Verdict {
    /// A compare `a > b` failed: a pivot at or below its threshold
    /// (`d_k <= a0_kk 2^-19`), or a variance inflation (`q_j <= P_jj`).
    pub singular: bool,
    /// A compare's first operand was not above +0 (zero, negative or
    /// NaN): a pivot `d_k`, or a `q_j` (negative when `a0_jj` is).
    pub nonpositive: bool,
}

impl Verdict {
    /// The verdict of one compare `a > b`, added to this one.
    pub fn compare(&mut self, a: u32, b: u32) {
        if !fp32::gt(a, b) {
            self.singular = true;
        }
        if !fp32::gt(a, 0) {
            self.nonpositive = true;
        }
    }
}

/// Executes a program on the fp32 model: `regs` holds the register file
/// (inputs and constants); pinned results are written back into it.
/// Returns the compares' verdict.
pub fn execute(p: &Program, regs: &mut [u32; layout::NREG]) -> Verdict {
    regs[layout::ZERO] = 0;
    regs[layout::ONE] = ONE;
    regs[layout::TINY] = PIVOT_REL;
    let mut vals = vec![0u32; p.ops.len()];
    let mut verdict = Verdict::default();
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
                verdict.compare(a, b);
                0
            }
        };
        if let Some(r) = op.pin {
            regs[r] = vals[i];
        }
    }
    verdict
}

/// The fused multiply-add unit's operation: the signs applied to `a` and
/// `c`, then `fp32::fma`.
pub(super) fn fma_signed(a: u32, b: u32, c: u32, neg_p: bool, neg_c: bool) -> u32 {
    let sign = |neg: bool| if neg { 0x8000_0000 } else { 0 };
    fp32::fma(a ^ sign(neg_p), b, c ^ sign(neg_c)).0
}
