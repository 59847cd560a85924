//! Settings and counters of the AXI4-Lite master: per-channel
//! [`Backpressure`], the AW/W [`WriteOrder`], [`AxiConfig`], [`Stats`], and
//! the seeded pause stream (`Stream`) that turns a backpressure percentage
//! into a cycle-by-cycle go/wait decision.

/// Backpressure of the five channels, each a percentage 0..=100:
/// for AW, W and AR the chance, per cycle, that the master waits one more
/// cycle before raising VALID; for B and R the chance that READY is low in
/// a cycle. 100 on B or R stalls the bus (and ends in a timeout).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub struct Backpressure {
    /// Write address valid delay.
    pub aw: u8,
    /// Write data valid delay.
    pub w: u8,
    /// Write response ready low.
    pub b: u8,
    /// Read address valid delay.
    pub ar: u8,
    /// Read data ready low.
    pub r: u8,
}

impl Backpressure {
    /// No pauses: VALIDs as early as allowed, READYs always high.
    pub const NONE: Backpressure = Backpressure {
        aw: 0,
        w: 0,
        b: 0,
        ar: 0,
        r: 0,
    };

    /// The same percentage on all five channels.
    pub fn uniform(percent: u8) -> Backpressure {
        Backpressure {
            aw: percent,
            w: percent,
            b: percent,
            ar: percent,
            r: percent,
        }
    }
}

/// Order of the address and data of a write.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub enum WriteOrder {
    /// AWVALID first; WVALID only after the AW handshake.
    AwFirst,
    /// WVALID first; AWVALID only after the W handshake.
    WFirst,
    /// AWVALID and WVALID raised in the same cycle.
    #[default]
    Together,
    /// One of the three, chosen per write from a seeded stream.
    Random,
}

/// Settings of the master.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct AxiConfig {
    /// Seed of the six pause streams (AW, W, B, AR, R, order).
    pub seed: u64,
    /// Pauses per channel.
    pub backpressure: Backpressure,
    /// AW/W order of single writes.
    pub order: WriteOrder,
    /// Cycles a transaction may take (bursts: cycles without progress).
    pub timeout: u64,
}

impl Default for AxiConfig {
    fn default() -> Self {
        AxiConfig {
            seed: 1,
            backpressure: Backpressure::NONE,
            order: WriteOrder::Together,
            timeout: 10_000,
        }
    }
}

/// Counters of the master.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub struct Stats {
    /// Completed reads (any response).
    pub reads: u64,
    /// Completed writes (any response).
    pub writes: u64,
    /// Clock cycles run by the master (transactions, idle, reset).
    pub cycles: u64,
}

/// xorshift64* : small, fast, good enough for pause patterns.
#[derive(Debug, Clone)]
pub(super) struct Stream(u64);

impl Stream {
    pub(super) fn new(seed: u64, lane: u64) -> Stream {
        // splitmix64 of (seed, lane): distinct, nonzero starting states
        let mut z = seed
            .wrapping_add(lane.wrapping_mul(0x9E37_79B9_7F4A_7C15))
            .wrapping_add(0x9E37_79B9_7F4A_7C15);
        z = (z ^ (z >> 30)).wrapping_mul(0xBF58_476D_1CE4_E5B9);
        z = (z ^ (z >> 27)).wrapping_mul(0x94D0_49BB_1331_11EB);
        z ^= z >> 31;
        Stream(if z == 0 { 1 } else { z })
    }

    pub(super) fn next(&mut self) -> u64 {
        let mut x = self.0;
        x ^= x >> 12;
        x ^= x << 25;
        x ^= x >> 27;
        self.0 = x;
        x.wrapping_mul(0x2545_F491_4F6C_DD1D)
    }

    /// True with probability 1 - percent/100.
    pub(super) fn go(&mut self, percent: u8) -> bool {
        match percent {
            0 => true,
            p if p >= 100 => false,
            p => (self.next() >> 32) % 100 >= u64::from(p),
        }
    }
}
