//! The register map of the iVisNav core: the single Rust source of truth.
//!
//! Byte addresses, fields and address arithmetic of the AXI4-Lite slave
//! `rtl/core/ivisnav_regs.v`. The Verilog carries the same map as
//! `localparam` lines; `harness/sim/tests/axil_regs.rs` parses them and
//! checks they equal the constants here. The semantics (what each field
//! does, error responses, the FSM) are in `docs/registers.md`.
//!
//! Address arithmetic (`h_addr`, `w_addr`, ...) does no range checking: it
//! also computes addresses of rows that do not exist for a given `N`, which
//! the slave answers with DECERR. [`decode`] says what, if anything, lives at
//! an address for a given `N`.

/// Width of the byte address of the slave.
pub const ADDR_BITS: u32 = 12;

/// Identification word (RO), reads [`ID_VALUE`].
pub const ID: u32 = 0x000;
/// `{X_FRAC[31:24], IN_FRAC[23:16], ITERS[15:8], N[7:0]}` (RO), see [`Config0`].
pub const CONFIG0: u32 = 0x004;
/// `{ITERS_MAX[31:24], RES_FRAC[23:16], A_FRAC[15:8], G_FRAC[7:0]}` (RO), see [`Config1`].
pub const CONFIG1: u32 = 0x008;
/// Nominal START -> DONE cycles (RO, readback of a build parameter).
pub const CONFIG2: u32 = 0x00C;
/// Control (RW), bits in [`ctrl`].
pub const CTRL: u32 = 0x010;
/// Status (RO), fields in [`status`].
pub const STATUS: u32 = 0x014;
/// Clock cycles of the last run (RO), from the START edge to the done edge.
pub const CYCLES: u32 = 0x018;
/// Solve passes of the last run (RO), `[7:0]`.
pub const PASSES: u32 = 0x01C;
/// `H[i][j]` (RW, Q1.31) at `H_BASE + 4 * (6 i + j)`, `i < N`, `j < 6`.
pub const H_BASE: u32 = 0x100;
/// `W[i][j]` (Q1.31) at `W_BASE + 4 * (16 i + j)`, `i, j < N`: RW for
/// `j >= i`; the lower triangle reads the mirrored value, writes are SLVERR.
pub const W_BASE: u32 = 0x400;
/// `y[i]` (RW, Q1.31) at `Y_BASE + 4 i`, `i < N`.
pub const Y_BASE: u32 = 0x800;
/// `x[j]` (RO, binary32) at `X_BASE + 4 j`, `j < 6`.
pub const X_BASE: u32 = 0xC00;
/// `P[k]` (RO, binary32, upper triangle row-major) at `P_BASE + 4 k`, `k < 21`.
pub const P_BASE: u32 = 0xC40;

/// Value of the [`ID`] register ("IVN", version 1).
pub const ID_VALUE: u32 = 0x4956_4E01;

/// Smallest supported number of beacons.
pub const N_MIN: usize = 6;
/// Largest supported number of beacons; also the W row stride of the map.
pub const NMAX: usize = 16;
/// Columns of H (rate components).
pub const H_COLS: usize = 6;
/// Entries of x.
pub const NX: usize = 6;
/// Entries of P (upper triangle of a 6 x 6, row-major).
pub const NP: usize = 21;

/// Bits of the [`CTRL`](super::regs::CTRL) register. All four sit in byte
/// lane 0: a CTRL write whose `WSTRB[0]` is clear has no effect.
pub mod ctrl {
    /// Write 1: start a run (from IDLE, SEND_DATA or DONE). Reads 0.
    pub const START_BIT: u32 = 0;
    /// Write 1: soft reset (everything but IRQ_EN and the bus). Reads 0.
    pub const SOFT_RESET_BIT: u32 = 1;
    /// Read/write: interrupt enable.
    pub const IRQ_EN_BIT: u32 = 2;
    /// Write 1: DONE -> IDLE and clear the sticky error bits. Reads 0.
    pub const CLEAR_BIT: u32 = 3;
    /// Mask of START.
    pub const START: u32 = 1 << START_BIT;
    /// Mask of SOFT_RESET.
    pub const SOFT_RESET: u32 = 1 << SOFT_RESET_BIT;
    /// Mask of IRQ_EN.
    pub const IRQ_EN: u32 = 1 << IRQ_EN_BIT;
    /// Mask of CLEAR.
    pub const CLEAR: u32 = 1 << CLEAR_BIT;
}

/// Fields of the [`STATUS`](super::regs::STATUS) register.
pub mod status {
    /// Lowest bit of the 2-bit state field (see [`super::State`]).
    pub const STATE_LSB: u32 = 0;
    /// Mask of the state field.
    pub const STATE_MASK: u32 = 0x3 << STATE_LSB;
    /// INPUTS_FREE: in COMPUTE, the datapath has read H, W and y (it left
    /// P2), so input writes are accepted for the next run (0 in every
    /// other state, where they are accepted anyway).
    pub const INPUTS_FREE_BIT: u32 = 2;
    /// Run flag: UNCERT (of the last run; cleared at START): with CERT,
    /// the certificate failed and the rank proof did not show rank
    /// deficiency (x and P are the core's best, held to no bound); without
    /// CERT, binary32's factorization broke down (x and P zero).
    pub const UNCERT_BIT: u32 = 3;
    /// Run flag: SINGULAR (of the last run; cleared at START): proved
    /// numerically rank deficient by the rank proof (always with CERT).
    pub const SINGULAR_BIT: u32 = 4;
    /// Run flag: OVERFLOW (of the last run; cleared at START).
    pub const OVERFLOW_BIT: u32 = 5;
    /// Run flag: ILL_COND (of the last run; cleared at START).
    pub const ILL_COND_BIT: u32 = 6;
    /// Run information, not an error: CERT, the Newton step and the
    /// certificate step ran (the pivot or variance tests flagged A). With
    /// neither SINGULAR nor UNCERT the certificate proved the image of full
    /// rank; with SINGULAR the rank proof showed it rank deficient; with
    /// UNCERT neither was shown. Of the last run; cleared at START.
    pub const CERT_BIT: u32 = 7;
    /// Sticky: an input write was refused during COMPUTE.
    pub const ERR_WRITE_BUSY_BIT: u32 = 8;
    /// Sticky: a START was ignored during COMPUTE.
    pub const ERR_START_BUSY_BIT: u32 = 9;
    /// Mask of INPUTS_FREE.
    pub const INPUTS_FREE: u32 = 1 << INPUTS_FREE_BIT;
    /// Mask of UNCERT.
    pub const UNCERT: u32 = 1 << UNCERT_BIT;
    /// Mask of SINGULAR.
    pub const SINGULAR: u32 = 1 << SINGULAR_BIT;
    /// Mask of OVERFLOW.
    pub const OVERFLOW: u32 = 1 << OVERFLOW_BIT;
    /// Mask of ILL_COND.
    pub const ILL_COND: u32 = 1 << ILL_COND_BIT;
    /// Mask of CERT.
    pub const CERT: u32 = 1 << CERT_BIT;
    /// Mask of ERR_WRITE_BUSY.
    pub const ERR_WRITE_BUSY: u32 = 1 << ERR_WRITE_BUSY_BIT;
    /// Mask of ERR_START_BUSY.
    pub const ERR_START_BUSY: u32 = 1 << ERR_START_BUSY_BIT;
    /// The datapath's 5-bit flag word `{CERT, ILL_COND, OVERFLOW,
    /// SINGULAR, UNCERT}` sits at this shift.
    pub const FLAGS_SHIFT: u32 = UNCERT_BIT;
    /// Mask of the five run bits: the four run flags and CERT (run
    /// information, not a flag: a certified clean run has it set).
    pub const FLAGS_MASK: u32 = 0x1F << FLAGS_SHIFT;

    /// A run's flags from a STATUS word (its run bits; the others ignored).
    /// The datapath's 5-bit word `f` reads as `flags(f << FLAGS_SHIFT)`.
    pub fn flags(st: u32) -> crate::core_model::CoreFlags {
        crate::core_model::CoreFlags {
            singular: st & SINGULAR != 0,
            overflow: st & OVERFLOW != 0,
            ill_conditioned: st & ILL_COND != 0,
            cert: st & CERT != 0,
            uncertified: st & UNCERT != 0,
        }
    }

    /// The run bits of STATUS for a run's flags (the inverse of [`flags`]).
    pub fn run_bits(f: &crate::core_model::CoreFlags) -> u32 {
        let bit = |on: bool, mask: u32| if on { mask } else { 0 };
        bit(f.singular, SINGULAR)
            | bit(f.overflow, OVERFLOW)
            | bit(f.ill_conditioned, ILL_COND)
            | bit(f.cert, CERT)
            | bit(f.uncertified, UNCERT)
    }
}

/// The control FSM's state, as reported in STATUS[1:0].
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub enum State {
    /// After reset, SOFT_RESET, or CLEAR from DONE.
    Idle = 0,
    /// Inputs have been written since the last START/CLEAR.
    SendData = 1,
    /// The datapath is running; inputs are locked.
    Compute = 2,
    /// The run finished; results are latched.
    Done = 3,
}

impl State {
    /// The state field of a STATUS value.
    pub fn from_status(status: u32) -> State {
        match (status & status::STATE_MASK) >> status::STATE_LSB {
            0 => State::Idle,
            1 => State::SendData,
            2 => State::Compute,
            _ => State::Done,
        }
    }

    /// The 2-bit code.
    pub const fn code(self) -> u32 {
        self as u32
    }
}

/// The fields of [`CONFIG0`].
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct Config0 {
    /// Beacons (rows of H).
    pub n: u8,
    /// Solve passes.
    pub iters: u8,
    /// Fraction bits of the H, W, y inputs.
    pub in_frac: u8,
    /// Fraction bits of the internal x format.
    pub x_frac: u8,
}

impl Config0 {
    /// Splits a CONFIG0 value.
    pub const fn from_word(w: u32) -> Config0 {
        Config0 {
            n: w as u8,
            iters: (w >> 8) as u8,
            in_frac: (w >> 16) as u8,
            x_frac: (w >> 24) as u8,
        }
    }
    /// The CONFIG0 value.
    pub const fn to_word(self) -> u32 {
        (self.x_frac as u32) << 24
            | (self.in_frac as u32) << 16
            | (self.iters as u32) << 8
            | self.n as u32
    }
}

/// The fields of [`CONFIG1`].
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct Config1 {
    /// Fraction bits of G.
    pub g_frac: u8,
    /// Fraction bits of A.
    pub a_frac: u8,
    /// Fraction bits of the residual, `A_FRAC + A_EXT + X_FRAC`.
    pub res_frac: u8,
    /// The pass limit of a run (`CoreParams::max_iters`).
    pub iters_max: u8,
}

impl Config1 {
    /// Splits a CONFIG1 value.
    pub const fn from_word(w: u32) -> Config1 {
        Config1 {
            g_frac: w as u8,
            a_frac: (w >> 8) as u8,
            res_frac: (w >> 16) as u8,
            iters_max: (w >> 24) as u8,
        }
    }
    /// The CONFIG1 value.
    pub const fn to_word(self) -> u32 {
        (self.iters_max as u32) << 24
            | (self.res_frac as u32) << 16
            | (self.a_frac as u32) << 8
            | self.g_frac as u32
    }
}

/// Address of `H[i][j]`.
pub const fn h_addr(i: usize, j: usize) -> u32 {
    H_BASE + 4 * (H_COLS * i + j) as u32
}

/// Address of `W[i][j]` (upper triangle `j >= i` is writable).
pub const fn w_addr(i: usize, j: usize) -> u32 {
    W_BASE + 4 * (NMAX * i + j) as u32
}

/// Address of `y[i]`.
pub const fn y_addr(i: usize) -> u32 {
    Y_BASE + 4 * i as u32
}

/// Address of `x[j]`.
pub const fn x_addr(j: usize) -> u32 {
    X_BASE + 4 * j as u32
}

/// Address of `P[k]`.
pub const fn p_addr(k: usize) -> u32 {
    P_BASE + 4 * k as u32
}

/// Index `k` of `P[i][j]` in the row-major upper triangle of a 6 x 6
/// (either order of `i`, `j`): `P00 P01 .. P05 P11 .. P55`.
pub const fn p_index(i: usize, j: usize) -> usize {
    let (i, j) = if i <= j { (i, j) } else { (j, i) };
    i * NX - i * (i + 1) / 2 + j
}

/// One register of the map.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub enum Reg {
    /// [`ID`].
    Id,
    /// [`CONFIG0`].
    Config0,
    /// [`CONFIG1`].
    Config1,
    /// [`CONFIG2`].
    Config2,
    /// [`CTRL`].
    Ctrl,
    /// [`STATUS`].
    Status,
    /// [`CYCLES`].
    Cycles,
    /// [`PASSES`].
    Passes,
    /// `H[i][j]`.
    H {
        /// Row (beacon), `i < N`.
        i: usize,
        /// Column (rate component), `j < 6`.
        j: usize,
    },
    /// `W[i][j]` (upper or lower triangle).
    W {
        /// Row, `i < N`.
        i: usize,
        /// Column, `j < N`.
        j: usize,
    },
    /// `y[i]`.
    Y {
        /// Row (beacon), `i < N`.
        i: usize,
    },
    /// `x[j]`.
    X {
        /// Component, `j < 6`.
        j: usize,
    },
    /// `P[k]`.
    P {
        /// Index in the row-major upper triangle, `k < 21` (see [`p_index`]).
        k: usize,
    },
}

/// How a register answers the bus.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub enum Access {
    /// Reads OKAY; writes SLVERR, no effect.
    ReadOnly,
    /// Reads and writes OKAY (input writes SLVERR during COMPUTE).
    ReadWrite,
    /// Lower triangle of W: reads the mirrored value; writes SLVERR.
    Mirror,
}

impl Reg {
    /// Byte address.
    pub const fn addr(self) -> u32 {
        match self {
            Reg::Id => ID,
            Reg::Config0 => CONFIG0,
            Reg::Config1 => CONFIG1,
            Reg::Config2 => CONFIG2,
            Reg::Ctrl => CTRL,
            Reg::Status => STATUS,
            Reg::Cycles => CYCLES,
            Reg::Passes => PASSES,
            Reg::H { i, j } => h_addr(i, j),
            Reg::W { i, j } => w_addr(i, j),
            Reg::Y { i } => y_addr(i),
            Reg::X { j } => x_addr(j),
            Reg::P { k } => p_addr(k),
        }
    }

    /// Access class.
    pub const fn access(self) -> Access {
        match self {
            Reg::Ctrl | Reg::H { .. } | Reg::Y { .. } => Access::ReadWrite,
            Reg::W { i, j } => {
                if j >= i {
                    Access::ReadWrite
                } else {
                    Access::Mirror
                }
            }
            _ => Access::ReadOnly,
        }
    }

    /// True for the registers the datapath reads (H, W upper, y): these are
    /// locked during COMPUTE and a write to them moves the FSM to SEND_DATA.
    pub const fn is_input(self) -> bool {
        matches!(self, Reg::H { .. } | Reg::Y { .. }) || matches!(self, Reg::W { i, j } if j >= i)
    }
}

/// What lives at byte address `addr` in a core with `n` beacons; `None` for
/// holes (DECERR). Address bits `[1:0]` are ignored, as in the RTL;
/// addresses of `ADDR_BITS` bits or more are `None`.
pub fn decode(addr: u32, n: usize) -> Option<Reg> {
    if addr >> ADDR_BITS != 0 {
        return None;
    }
    let a = addr & !3;
    let word = |base: u32| ((a - base) / 4) as usize;
    match a {
        ID => Some(Reg::Id),
        CONFIG0 => Some(Reg::Config0),
        CONFIG1 => Some(Reg::Config1),
        CONFIG2 => Some(Reg::Config2),
        CTRL => Some(Reg::Ctrl),
        STATUS => Some(Reg::Status),
        CYCLES => Some(Reg::Cycles),
        PASSES => Some(Reg::Passes),
        _ if (H_BASE..W_BASE).contains(&a) => {
            let w = word(H_BASE);
            (w < H_COLS * n).then_some(Reg::H {
                i: w / H_COLS,
                j: w % H_COLS,
            })
        }
        _ if (W_BASE..Y_BASE).contains(&a) => {
            let w = word(W_BASE);
            let (i, j) = (w / NMAX, w % NMAX);
            (i < n && j < n).then_some(Reg::W { i, j })
        }
        _ if (Y_BASE..X_BASE).contains(&a) => {
            let i = word(Y_BASE);
            (i < n).then_some(Reg::Y { i })
        }
        _ if (X_BASE..P_BASE).contains(&a) => {
            let j = word(X_BASE);
            (j < NX).then_some(Reg::X { j })
        }
        _ if a >= P_BASE => {
            let k = word(P_BASE);
            (k < NP).then_some(Reg::P { k })
        }
        _ => None,
    }
}

/// Every register of a core with `n` beacons, in address order.
pub fn all(n: usize) -> Vec<Reg> {
    (0..1u32 << ADDR_BITS)
        .step_by(4)
        .filter_map(|a| decode(a, n))
        .collect()
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn run_bits_and_flags_round_trip() {
        for v in 0u32..32 {
            let f = status::flags(v << status::FLAGS_SHIFT);
            assert_eq!(status::run_bits(&f), v << status::FLAGS_SHIFT);
            assert_eq!(status::flags(status::run_bits(&f) | !status::FLAGS_MASK), f);
        }
    }

    #[test]
    fn address_functions_and_decode_agree() {
        for n in N_MIN..=NMAX {
            for r in all(n) {
                assert_eq!(decode(r.addr(), n), Some(r), "n = {n}");
                assert_eq!(decode(r.addr() | 3, n), Some(r), "low bits ignored");
            }
            let count = 8 + H_COLS * n + n * n + n + NX + NP;
            assert_eq!(all(n).len(), count, "n = {n}");
        }
        assert_eq!(decode(h_addr(6, 0), 6), None);
        assert_eq!(decode(w_addr(0, 6), 6), None);
        assert_eq!(decode(x_addr(6), 6), None);
        assert_eq!(decode(p_addr(21), 6), None);
        assert_eq!(decode(0x020, 6), None);
        assert_eq!(decode(0x1000, 6), None);
        assert_eq!(Reg::W { i: 2, j: 1 }.access(), Access::Mirror);
        assert!(Reg::W { i: 1, j: 2 }.is_input());
        assert!(!Reg::W { i: 2, j: 1 }.is_input());
    }

    #[test]
    fn p_index_is_row_major_upper_triangle() {
        let mut k = 0;
        for i in 0..NX {
            for j in i..NX {
                assert_eq!(p_index(i, j), k);
                assert_eq!(p_index(j, i), k);
                k += 1;
            }
        }
        assert_eq!(k, NP);
    }

    #[test]
    fn config_words_round_trip() {
        let c = Config0 {
            n: 6,
            iters: 3,
            in_frac: 31,
            x_frac: 35,
        };
        assert_eq!(c.to_word(), 0x231F_0306);
        assert_eq!(Config0::from_word(c.to_word()), c);
        let c1 = Config1 {
            g_frac: 44,
            a_frac: 41,
            res_frac: 76,
            iters_max: 23,
        };
        assert_eq!(c1.to_word(), 0x174C_292C);
        assert_eq!(Config1::from_word(c1.to_word()), c1);
        assert_eq!(State::from_status(0x203), State::Done);
    }
}
