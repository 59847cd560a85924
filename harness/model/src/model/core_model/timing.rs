//! The core's cycle count: [`latency`] from the START pulse to DONE for a
//! given input and outcome, [`nominal_latency`] (the CONFIG2 value) and
//! what they depend on ([`w_is_diagonal`], [`START_TO_PULSE`]).

use super::{CoreFlags, CoreInput, CoreOutput, CoreParams};

/// Cycles between the accepted START write and the datapath's START pulse:
/// the CYCLES register counts `latency + START_TO_PULSE` (docs/registers.md).
pub const START_TO_PULSE: u32 = 1;

/// True when W is diagonal as the core sees it: every word above the
/// diagonal (the upper triangle the core reads) is zero. P1 then issues one
/// term per row instead of N (the sums are the same, exactly).
pub fn w_is_diagonal(inp: &CoreInput) -> bool {
    let n = inp.y.len();
    (0..n).all(|i| (i + 1..n).all(|j| inp.w[i][j] == 0))
}

/// Cycles from the START pulse to the DONE pulse of `ivisnav_core` for the
/// input `inp` and a run that ended as `out` did (docs/architecture.md,
/// "Latency"): `1 + P1 + (6N + 4) + (10 - 35) + (INV + 3)` with P1 = N^2
/// terms (N for a diagonal W, [`w_is_diagonal`]): P2 issues right after
/// P1's last term, while G's last rows are still in the array (the array
/// takes each term into its operand registers in the cycle the sequencer
/// reads it, and its sums come 4 cycles after the last). A's conversions
/// overlap P2: the last load comes 10 cycles after P2 (the last row's 6
/// conversions, 3 cycles of conversion latency and the engine write), and
/// the engine starts with the first load, 35 cycles before the last
/// ([`crate::fpe::load_edge`]`(5, 5)`); INV's program takes INV + 3 cycles
/// from there. Then, unless the run has no answer (SINGULAR, or UNCERT
/// without CERT: [`CoreFlags::no_answer`]):
/// - pass 0: `6 + 10 + 8 + 1`: PC converts P's 21 entries, three per
///   cycle from INV's last cycle on, and MV starts once its first three
///   steps are written (3 + 3; the rest is written while MV reads the
///   columns before them; pass 0's one-cycle RES and one-cycle BLK run
///   behind PC's first steps), then MV (6 terms + 3 + 1: `matvec_mac`
///   presents each term to the array's operand registers in the cycle it
///   is read), DXS (6 + 2, a three-stage shifter) and UPD (guard and
///   update);
/// - each later pass `3 + 1 + 10 + 8 + 1` (RES, BLK, MV, DXS, UPD), applied
///   or refused: its residual (6 terms + 3 + 1) starts in the previous
///   pass's DXS, 2 cycles in (term l reads x + dx_l in the cycle DXS's last
///   stage writes dx_l), so that RES waits 10 - (8 - 2) - 1 = 3;
///
/// and finally the output stage: 3 cycles after an applied last pass (the
/// converged one, or the pass limit's; from pass ITERS - 1 on, each pass's
/// 6 x conversions start in DXS, 2 cycles in, before UPD's verdict), 10
/// with no answer or after a refused step (6 conversions + 3 + 1); DONE comes
/// with the edge that writes the last x. INV is the
/// engine program length of [`crate::fpe::programs`].
///
/// A run with CERT ([`CoreFlags::cert`]) takes the Newton step
/// ([`super::NEWTON_CYCLES`], from INV's end to CERT's first cycle), then
/// [`CERT_CYCLES`] to the certificate's verdict; a failed one (SINGULAR or
/// UNCERT with CERT) then the rank proof's two passes ([`RANK_CYCLES`]);
/// then SINGULAR's output stage, or pass 0 with `2 + 10 + 8 + 1` (RES,
/// BLK, then MV at once: PC is done).
pub fn latency(p: &CoreParams, inp: &CoreInput, out: &CoreOutput, inv_len: usize) -> u64 {
    let n = p.n as u64;
    let inv = inv_len as u64;
    let p1 = if w_is_diagonal(inp) { n } else { n * n };
    let last_load = crate::fpe::load_edge(5, 5) as u64;
    let mut c = 1 + p1 + (6 * n + 4) + 10 + (inv + 3) - last_load;
    if out.flags.cert {
        c += super::NEWTON_CYCLES + CERT_CYCLES;
        if out.flags.singular || out.flags.uncertified {
            c += RANK_CYCLES;
        }
    }
    if !out.flags.no_answer() {
        let passes = out.passes as u64;
        // pass 0 is always applied; after CERT, P_fx is written
        c += if out.flags.cert { 2 } else { 6 } + 10 + 8 + 1;
        c += passes.saturating_sub(1) * (3 + 1 + 10 + 8 + 1);
        if refused(p, out) {
            c += 3 + 1 + 10 + 8 + 1;
        }
    }
    let applied_last = !out.flags.no_answer() && !refused(p, out);
    c + if applied_last { 3 } else { 10 }
}

/// Cycles from CERT's first cycle to the certificate's verdict: column 0's
/// product starts at once (P_fx is written: the Newton step came first),
/// each column takes 10 (`matvec_mac`: 6 terms, the sums 3 cycles after
/// the last; the next starts in the cycle after), and the verdict comes 9
/// cycles after the last column's sums (`core_cert_check`: 6 lanes, the
/// sum, the compare, the pulse).
pub const CERT_CYCLES: u64 = 5 * 10 + 9 + 9;

/// Cycles from INV's end until PC has written the first columns of P_fx
/// that MV reads (`core_p_collect`'s o_ready: 3 + 3, and the cycle MV's
/// first term is issued in).
pub const PC_WAIT: u64 = 7;

/// How much longer than the nominal run (CONFIG2, a full W) a build's
/// longest run is, without CERT or with it (`cert`): `(limit - ITERS) 23 +
/// 7` (every pass to the limit, the last one refused: its residual and
/// DXS, then OUT's ten cycles against three), and with CERT the Newton
/// step and the certificate, less the 4 cycles pass 0 saves after CERT (MV
/// at once): the larger of a certified run (limit `max(ITERS, ITERS_MAX -
/// NEWTON_PASSES)`) and an UNCERT one (the rank proof's 44 cycles more,
/// and a limit two passes lower: [`super::pass_limit`]). With ITERS <=
/// ITERS_MAX - NEWTON_PASSES - 2 (the default build) the certified run is
/// the longer, by 2 cycles; with a larger ITERS both limits are ITERS, and
/// the UNCERT run is 44 cycles longer.
pub fn worst_over_nominal(p: &CoreParams, cert: bool) -> u64 {
    let over = |uncertified: bool| {
        let flags = CoreFlags {
            cert,
            uncertified,
            ..CoreFlags::default()
        };
        let limit = super::pass_limit(p, &flags);
        let steps = if uncertified {
            super::NEWTON_CYCLES + CERT_CYCLES - 4 + RANK_CYCLES
        } else if cert {
            super::NEWTON_CYCLES + CERT_CYCLES - 4
        } else {
            0
        };
        23 * (limit - p.iters) as u64 + 7 + steps
    };
    if cert {
        over(false).max(over(true))
    } else {
        over(false)
    }
}

/// Cycles of the rank proof after a failed certificate (its verdict to the
/// proof's): the seed pass `2 + 10 + 8 + 1` (RES loads r = e_c, BLK, MV at
/// once, DXS, UPD) and the test pass `3 + 1 + 10 + 8 + 1` (its residual
/// started in the seed's DXS, as any later pass's).
pub const RANK_CYCLES: u64 = (2 + 10 + 8 + 1) + (3 + 1 + 10 + 8 + 1);

/// The run ended on a refused step: ILL_CONDITIONED with fewer than
/// `max_iters` passes applied (a run that reached the pass limit without
/// converging applied its last pass, and raises the same flag).
fn refused(p: &CoreParams, out: &CoreOutput) -> bool {
    out.flags.ill_conditioned && out.passes < super::pass_limit(p, &out.flags)
}

/// The latency of a clean run (no flag) with a full (non-diagonal) W: the
/// CONFIG2 value. A diagonal W takes N^2 - N cycles less.
pub fn nominal_latency(p: &CoreParams, inv_len: usize) -> u64 {
    let clean = CoreOutput {
        x: [0; 6],
        p: [0; 21],
        flags: CoreFlags::default(),
        passes: p.iters,
    };
    let full = CoreInput {
        h: vec![[0; 6]; p.n],
        w: vec![vec![1; p.n]; p.n],
        y: vec![0; p.n],
    };
    latency(p, &full, &clean, inv_len)
}
