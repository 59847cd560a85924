//! Operand streams for the binary32 unit campaigns.
//!
//! A stream interleaves three sources, deterministically from a seed:
//! - directed corner cases ([`directed_pairs`]): +-0, +-min normal, +-max,
//!   subnormals, +-inf, quiet and signalling NaNs, 1 and its neighbours,
//!   binade edges, ties at every rounding position for the adder and the
//!   multiplier, values that round up into the next binade, catastrophic
//!   cancellation, overflow and underflow boundaries, division by zero;
//! - operands uniform over all 2^32 bit patterns;
//! - operands whose exponents are within a few binades of each other (the
//!   region where alignment, cancellation and rounding interact).
//!
//! The fixed-point operand of each vector is a 64-bit pattern: uniform bits,
//! or a random magnitude of random length (so every leading-zero count is
//! hit), or a directed value (0, +-1, extremes).

use rand::{Rng, SeedableRng};
use rand_chacha::ChaCha8Rng;

/// One test vector: two binary32 operands and a fixed-point operand.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct FpVector {
    /// Operand a (bits).
    pub a: u32,
    /// Operand b (bits).
    pub b: u32,
    /// Fixed-point operand (the converters use its low bits).
    pub fix: u64,
}

const SPECIALS: &[u32] = &[
    0x0000_0000,
    0x8000_0000, // +-0
    0x0000_0001,
    0x807F_FFFF,
    0x0040_0000, // subnormals
    0x0080_0000,
    0x8080_0000,
    0x0080_0001,
    0x00FF_FFFF, // around min normal
    0x7F7F_FFFF,
    0xFF7F_FFFF,
    0x7F7F_FFFE,
    0x7F00_0000, // around max
    0x7F80_0000,
    0xFF80_0000, // +-inf
    0x7FC0_0000,
    0xFFC0_0001,
    0x7F80_0001,
    0xFFBF_FFFF, // qNaN, sNaN
    0x3F80_0000,
    0xBF80_0000,
    0x3F80_0001,
    0x3F7F_FFFF, // 1 and neighbours
    0x3FFF_FFFF,
    0x4000_0000,
    0x3FC0_0000,
    0x4040_0000, // 2-ulp, 2, 1.5, 3
    0x3EAA_AAAB,
    0x3F00_0000,
    0x4B80_0000,
    0x4B7F_FFFF, // 1/3, 0.5, 2^24
    0x3400_0000,
    0x3380_0000,
    0x0100_0000,
    0x1F80_0000, // 2^-23, 2^-24, 2^-125, 2^-64
    0x5F80_0000,
    0x7E80_0000,
    0x0180_0000,
    0x2000_0000, // 2^64, 2^126, 2^-124
];

/// The directed (a, b) pairs: every pair of [`SPECIALS`], then constructed
/// ties, binade carries, cancellations and range boundaries.
pub fn directed_pairs() -> Vec<(u32, u32)> {
    let mut v = Vec::new();
    for &a in SPECIALS {
        for &b in SPECIALS {
            v.push((a, b));
        }
    }
    let mut rng = ChaCha8Rng::seed_from_u64(0x7135);
    for _ in 0..64 {
        let e: u32 = rng.gen_range(30..=220);
        let m: u32 = rng.gen::<u32>() & 0x007F_FFFF;
        let a = (e << 23) | m;
        // adder ties and near-ties at every alignment distance d
        for d in 1..=26u32 {
            if e > d + 1 {
                let half = (e - d) << 23; // 2^(E-d): a tie when d = 24
                v.push((a, half));
                v.push((a, half | 0x8000_0000));
                v.push((a, half | 1)); // just above the tie
                v.push((a, (half | 0x007F_FFFF) | 0x8000_0000));
            }
        }
        // catastrophic cancellation: a - (a + k ulps)
        for k in 0..4u32 {
            v.push((a, (a + k) | 0x8000_0000));
            v.push((a | 0x8000_0000, a.wrapping_sub(k)));
        }
        // multiplier ties: 1.5 * (1 + odd * 2^-23) lands on a midpoint
        let odd = (rng.gen::<u32>() & 0x003F_FFFF) | 1;
        v.push(((e << 23) | 0x0040_0000, (127 << 23) | odd));
        v.push(((e << 23) | 0x0040_0000, (126 << 23) | (odd & 0x007F_FFFF)));
    }
    // rounding up into the next binade
    for e in [1u32, 2, 100, 126, 127, 200, 253, 254] {
        let all_ones = (e << 23) | 0x007F_FFFF;
        v.push((all_ones, 0x3F80_0001)); // mul by 1 + ulp
        v.push((all_ones, (e.saturating_sub(24)) << 23)); // add a half ulp
        v.push((all_ones, 0x3F7F_FFFF)); // div by 1 - ulp/2
    }
    // overflow, underflow and the min-normal boundary
    for k in 0..32u32 {
        v.push((0x7F7F_FFFF - k, 0x3F80_0000 + k)); // max * (1 + k ulp)
        v.push((0x7F7F_FFFF - k, 0x7F7F_FFFF - k)); // max + max
        v.push((0x0080_0000 + k, 0x3F7F_FFFF - k)); // min normal * (1 - ..)
        v.push((0x0080_0000 + k, 0x3F80_0000 + k)); // min normal / (1 + ..)
        v.push((0x0100_0000 + k, 0x8100_0000 + 2 * k)); // differences near 2^-125
        v.push((0x0080_0000 + k, 0x0000_0000)); // divide by zero
        v.push((0x1F80_0000 + k, 0x2000_0000 + k)); // products near 2^-127
    }
    v
}

/// Directed fixed-point operands.
pub fn directed_fix() -> Vec<u64> {
    let mut v = vec![0, 1, u64::MAX, 2, u64::MAX - 1];
    for k in 0..64 {
        v.push(1u64 << k);
        v.push((1u64 << k).wrapping_neg());
        v.push((1u64 << k).wrapping_sub(1));
        v.push(((1u64 << k) | 1).wrapping_neg());
    }
    // 24/25-bit boundaries and ties for narrow and wide formats
    for base in [1u64 << 24, 1 << 25, 1 << 40, 1 << 47, 1 << 62] {
        for off in [1u64, 2, 3, 5, 7] {
            v.push(base + off);
            v.push((base + off).wrapping_neg());
        }
    }
    v
}

/// A deterministic stream of `count` random vectors after the directed ones.
pub struct FpStream {
    rng: ChaCha8Rng,
    directed: Vec<(u32, u32)>,
    dfix: Vec<u64>,
    pos: usize,
    random: u64,
}

impl FpStream {
    /// Directed vectors first, then `random` random vectors from `seed`.
    pub fn new(seed: u64, random: u64) -> FpStream {
        FpStream {
            rng: ChaCha8Rng::seed_from_u64(seed),
            directed: directed_pairs(),
            dfix: directed_fix(),
            pos: 0,
            random,
        }
    }

    /// Only the `random` random vectors from `seed`, no directed ones (the
    /// later blocks of a campaign split into blocks).
    pub fn random_only(seed: u64, random: u64) -> FpStream {
        let mut s = FpStream::new(seed, random);
        // every directed pair and directed fixed operand is skipped
        s.pos = s.directed.len().max(s.dfix.len());
        s.random = random + s.pos as u64 - s.directed.len() as u64;
        s
    }

    /// Number of directed vectors in every stream.
    pub fn directed_len() -> usize {
        directed_pairs().len()
    }

    fn random_fix(&mut self) -> u64 {
        match self.rng.gen_range(0..4) {
            0 => self.rng.gen(),
            1 | 2 => {
                let len = self.rng.gen_range(0..=64u32);
                let m = if len == 64 {
                    u64::MAX
                } else {
                    (1u64 << len) - 1
                };
                let x = self.rng.gen::<u64>() & m;
                if self.rng.gen() {
                    x.wrapping_neg()
                } else {
                    x
                }
            }
            _ => {
                let i = self.rng.gen_range(0..self.dfix.len());
                self.dfix[i]
            }
        }
    }

    fn random_pair(&mut self) -> (u32, u32) {
        if self.rng.gen_bool(0.5) {
            (self.rng.gen(), self.rng.gen())
        } else {
            let a: u32 = self.rng.gen();
            let ea = ((a >> 23) & 0xFF) as i32;
            let eb = (ea + self.rng.gen_range(-3..=3)).clamp(0, 255) as u32;
            let b = (self.rng.gen::<u32>() & 0x807F_FFFF) | (eb << 23);
            (a, b)
        }
    }
}

impl Iterator for FpStream {
    type Item = FpVector;
    fn next(&mut self) -> Option<FpVector> {
        let total = self.directed.len() as u64 + self.random;
        if self.pos as u64 >= total {
            return None;
        }
        let (a, b) = if self.pos < self.directed.len() {
            self.directed[self.pos]
        } else {
            self.random_pair()
        };
        let fix = if self.pos < self.dfix.len() {
            self.dfix[self.pos]
        } else {
            self.random_fix()
        };
        self.pos += 1;
        Some(FpVector { a, b, fix })
    }
}

/// SplitMix64's output function: a fixed mixing of 64 bits.
fn mix(mut z: u64) -> u64 {
    z = z.wrapping_add(0x9E37_79B9_7F4A_7C15);
    z = (z ^ (z >> 30)).wrapping_mul(0xBF58_476D_1CE4_E5B9);
    z = (z ^ (z >> 27)).wrapping_mul(0x94D0_49BB_1331_11EB);
    z ^ (z >> 31)
}

/// The addend `c` of the fused multiply-add for a vector: a deterministic
/// function of the whole vector (so the streams themselves stay as they
/// are), drawn from seven families of eight:
/// - uniform bits (2 in 8);
/// - the negated, rounded product a*b nudged by -4..=4 ulps: massive
///   cancellation, exact zeros and every rounding position (2 in 8);
/// - an exponent within 30 binades of the product's, random significand
///   and sign: alignment with overlap;
/// - an exponent 24 to 60 binades above or below the product's: the
///   product or the addend reduced to a sticky bit;
/// - a directed special (zeros, subnormals, infinities, NaNs, extremes).
pub fn fma_addend(v: &FpVector) -> u32 {
    let h = mix(u64::from(v.a) ^ (u64::from(v.b) << 32) ^ mix(v.fix));
    let bits = (h >> 8) as u32;
    let ep = ((v.a >> 23) & 0xFF) as i32 + ((v.b >> 23) & 0xFF) as i32 - 127;
    let with_exp = |e: i32| (bits & 0x807F_FFFF) | ((e.clamp(0, 255) as u32) << 23);
    match h & 7 {
        0 | 1 => bits,
        2 | 3 => {
            let p = crate::fp32::mul(v.a, v.b).0 ^ 0x8000_0000;
            let nudge = (h >> 40) as i32 % 5; // -4..=4
            p.wrapping_add_signed(nudge)
        }
        4 => with_exp(ep + ((h >> 40) % 61) as i32 - 30),
        5 => {
            let far = 24 + ((h >> 40) % 37) as i32;
            with_exp(if h & (1 << 48) != 0 {
                ep + far
            } else {
                ep - far
            })
        }
        _ => SPECIALS[(bits as usize) % SPECIALS.len()],
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn random_only_has_exactly_the_random_vectors() {
        let d = FpStream::directed_len();
        assert_eq!(FpStream::new(9, 300).count(), d + 300);
        let tail: Vec<FpVector> = FpStream::random_only(9, 300).collect();
        assert_eq!(tail.len(), 300);
        // deterministic, seed-dependent, and none of it is the directed head
        assert!(tail == FpStream::random_only(9, 300).collect::<Vec<_>>());
        assert!(tail != FpStream::random_only(10, 300).collect::<Vec<_>>());
        let head: Vec<(u32, u32)> = FpStream::new(9, 0).map(|v| (v.a, v.b)).take(300).collect();
        assert!(
            tail.iter()
                .zip(&head)
                .filter(|(t, h)| (t.a, t.b) == **h)
                .count()
                < 5
        );
    }
}
