//! The project's covergroups: what a campaign has to reach, and how a case
//! or an operation is binned.
//!
//! [`model`] is the one coverage model every campaign samples, so the
//! coverage of any two runs (shards of `ivisnav fuzz`, `fuzz-fp`, the
//! proptest and edge-case regressions) merges. Its groups:
//! - [`PROBLEM`], one sample per solved problem ([`ProblemSample`]): the
//!   family, the row count N, a diagonal or full W, the decade of the
//!   equilibrated condition number (up to 1e12), the outcome flag, the
//!   solve passes, the weight spread and the magnitude of x, with the
//!   crosses that matter for the numerical range (cond x outcome, cond x W,
//!   N x W, cond x passes);
//! - [`FP`], one sample per binary32 operation ([`FpBins`]): the
//!   operation, each operand's class (zero, subnormal, smallest and largest
//!   normal, other normal, infinity, NaN) and sign, the result's class, and
//!   whether the result was exact, a rounding tie or inexact, crossed with
//!   the operation;
//! - [`BUS`], one sample per AXI4-Lite transaction ([`BusSample`], in
//!   [`super::bus`]).
//!
//! The goals are what a campaign of about 100k problem cases and 1M
//! operations reaches; the design log gives a closure report.

use super::bins::{decade_names, decade_of};
pub use super::bus::{bus_group, BusSample, Order, WriteInfo, BUS};
use super::{Bin, CoverError, Coverage, Covergroup, Coverpoint, Cross, Model};
use crate::reference;
use crate::sensor::Problem;

/// The coverage model's name (checked on merge).
pub const MODEL: &str = "ivisnav";
/// The problem-space group.
pub const PROBLEM: &str = "problem";
/// The binary32 operand-space group.
pub const FP: &str = "fp";

/// Problem families, as `cases::CaseFamily::name` spells them.
pub const FAMILIES: [&str; 6] = [
    "well_spread",
    "ill_conditioned",
    "rank_deficient",
    "full_scale",
    "weight_spread",
    "paper_like",
];

/// The family of the directed edge cases (`edge_cases.rs` of the
/// simulation crate: register images and problems built by hand), an
/// informational bin of `family`.
pub const EDGE_FAMILY: &str = "edge_case";

/// Outcomes, as `cases::Outcome::name` spells them, and `failed` for a case
/// that failed a check (informational: a campaign does not aim at it).
pub const OUTCOMES: [&str; 10] = [
    "solved",
    "unbounded",
    "singular",
    "breakdown",
    "overflow",
    "ill_conditioned",
    "uncertified",
    "quantized_full_rank",
    "not_run",
    "failed",
];

/// Decades of the equilibrated condition number: `1e0` .. `1e11`, `>=1e12`.
const COND: (i32, i32) = (0, 12);
/// Decades of the sigma spread `sqrt(max W_ii / min W_ii)`.
const SPREAD: (i32, i32) = (0, 4);
/// Decades of `max_j |x_j|` of the f64 reference (m/s, rad/s).
const XMAG: (i32, i32) = (-3, 3);

/// Operations of the binary32 group.
pub const FP_OPS: [&str; 6] = ["add", "mul", "fma", "div", "fix2fp", "fp2fix"];
/// Operand and result classes of the binary32 group.
pub const FP_CLASSES: [&str; 7] = [
    "zero",
    "subnormal",
    "min_normal",
    "normal",
    "max_normal",
    "inf",
    "nan",
];
/// Rounding of a result.
pub const FP_ROUNDING: [&str; 3] = ["exact", "tie", "inexact"];

fn point(name: &str, bins: impl IntoIterator<Item = (String, u64)>) -> Coverpoint {
    Coverpoint {
        name: name.to_string(),
        bins: bins
            .into_iter()
            .map(|(name, goal)| Bin { name, goal })
            .collect(),
    }
}

fn named<'a>(names: impl IntoIterator<Item = &'a str>, goal: u64) -> Vec<(String, u64)> {
    names.into_iter().map(|n| (n.to_string(), goal)).collect()
}

/// Decade bins, with goal 0 for the bins below `lo` (a condition number or
/// a spread is at least 1, so `<1e0` is never reached).
fn decades(lo: i32, hi: i32, goal: u64, under_goal: u64) -> Vec<(String, u64)> {
    decade_names(lo, hi)
        .into_iter()
        .enumerate()
        .map(|(i, n)| (n, if i == 0 { under_goal } else { goal }))
        .collect()
}

fn cross(name: &str, a: &str, b: &str, goal: u64) -> Cross {
    Cross::new(name, a, b, goal)
}

/// The `passes` bins and their goals: 0 (SINGULAR or a breakdown), 1 and 2 (a refused
/// step), 3 (ITERS: every well-conditioned problem), then the adaptive
/// passes of ill-conditioned ones, and 20 (ITERS_MAX, the limit:
/// `core_model::MAX_ITERS`, which a unit test holds them to).
pub const PASS_BINS: [(&str, u64); 8] = [
    ("0", 20),
    ("1", 0),
    ("2", 0),
    ("3", 20),
    ("4-6", 20),
    ("7-12", 20),
    ("13-19", 5),
    ("20", 0),
];

/// The `passes` bin of a pass count (None beyond the default ITERS_MAX).
pub fn pass_bin(p: usize) -> Option<&'static str> {
    Some(match p {
        0 => "0",
        1 => "1",
        2 => "2",
        3 => "3",
        4..=6 => "4-6",
        7..=12 => "7-12",
        13..=19 => "13-19",
        20 => "20",
        _ => return None,
    })
}

/// Outcomes and passes that no campaign aims at, informational (goal 0),
/// each for a reason of the design (docs/verification.md, "Functional
/// coverage"):
/// - `overflow`: through the driver, x' beyond 2^X_INT needs cond(A') above
///   about 2^24 (the scaled y' is below 1, H' at full scale), where a flag
///   (a breakdown, or ILL_COND after the certificate) nearly always comes
///   first; only the directed register images of `edge_cases` reach
///   it, and that test asserts the hit;
/// - `unbounded`: a clean run with kappa 2^-24 > 4, beyond the error
///   bound's reach, which only a certified inverse gives (CERT; 1,334 in
///   the 100,000-case campaign of docs/verification.md; `edge_cases`
///   asserts a flag or CERT on its own);
/// - `passes` 1 and 2 (which only a refused step gives) and 20 (the pass
///   limit): a refused step or a run that does not converge needs cond(A')
///   near 1e7, and is rare there (`ill_conditioned`, their sum, is a goal);
///   the guard and the convergence test are checked on their own by
///   `core_x_update_tb`;
/// - `quantized_full_rank`: a rank-deficient problem that quantization
///   made full rank, an accepted outcome rather than a target;
/// - `not_run`, `failed`: a campaign does not aim at them.
pub const UNAIMED_OUTCOMES: [&str; 5] = [
    "overflow",
    "unbounded",
    "quantized_full_rank",
    "not_run",
    "failed",
];

/// The problem-space group.
pub fn problem_group() -> Covergroup {
    let outcomes: Vec<(String, u64)> = OUTCOMES
        .iter()
        .map(|o| {
            (
                o.to_string(),
                if UNAIMED_OUTCOMES.contains(o) { 0 } else { 20 },
            )
        })
        .collect();
    Covergroup {
        name: PROBLEM.to_string(),
        points: vec![
            point(
                "family",
                named(FAMILIES, 50)
                    .into_iter()
                    .chain([(EDGE_FAMILY.to_string(), 0)]),
            ),
            point("rows", named(["6", "7", "8"], 50)),
            point("w", named(["diag", "full"], 50)),
            point("cond", decades(COND.0, COND.1, 20, 0)),
            point("outcome", outcomes),
            // (1 and 2 only after a refused step, 23 at the pass limit:
            // see UNAIMED_OUTCOMES; 4 and up as the condition grows)
            point("passes", PASS_BINS.map(|(n, g)| (n.to_string(), g))),
            point("spread", decades(SPREAD.0, SPREAD.1, 20, 0)),
            point("xmag", decades(XMAG.0, XMAG.1, 10, 10)),
        ],
        crosses: vec![
            // (the numerical range: which outcome at which condition; a
            // map, not a goal, since the range is a design figure)
            cross("cond_x_outcome", "cond", "outcome", 0),
            cross("cond_x_w", "cond", "w", 5),
            cross("rows_x_w", "rows", "w", 10),
            cross("cond_x_passes", "cond", "passes", 0),
            cross("family_x_outcome", "family", "outcome", 0),
        ],
    }
}

/// The binary32 group.
pub fn fp_group() -> Covergroup {
    Covergroup {
        name: FP.to_string(),
        points: vec![
            point("op", named(FP_OPS, 100)),
            point("a", named(FP_CLASSES, 100)),
            point("b", named(FP_CLASSES, 100)),
            point("sign", named(["++", "+-", "-+", "--"], 100)),
            // (a subnormal result is informational: the units flush
            // subnormal results to zero, so a hit there is a defect, which
            // `ivisnav fuzz-fp`'s test asserts never happens)
            point(
                "result",
                FP_CLASSES
                    .iter()
                    .map(|c| (c.to_string(), if *c == "subnormal" { 0 } else { 20 }))
                    .collect::<Vec<_>>(),
            ),
            point("rounding", named(FP_ROUNDING, 100)),
        ],
        crosses: vec![
            FP_CLASSES
                .iter()
                .fold(cross("op_x_a", "op", "a", 10), |x, c| {
                    x.ignore("fix2fp", *c, "fix2fp's operand is fixed point")
                }),
            cross("op_x_b", "op", "b", 0),
            cross("op_x_result", "op", "result", 0),
            cross("op_x_rounding", "op", "rounding", 0),
            cross("a_x_b", "a", "b", 5),
        ],
    }
}

/// The whole model: every group.
pub fn model() -> Model {
    Model {
        name: MODEL.to_string(),
        groups: vec![problem_group(), fp_group(), bus_group()],
    }
}

/// An empty coverage of [`model`].
pub fn coverage() -> Coverage {
    // the model is fixed and valid (tests::the_model_is_valid)
    match Coverage::new(model()) {
        Ok(c) => c,
        Err(e) => unreachable!("the project's coverage model is invalid: {e}"),
    }
}

/// What a problem case contributes to [`PROBLEM`].
#[derive(Debug, Clone, PartialEq)]
pub struct ProblemSample {
    /// The family's name ([`FAMILIES`]).
    pub family: String,
    /// Rows of H.
    pub rows: usize,
    /// W has a nonzero off-diagonal entry.
    pub w_full: bool,
    /// Equilibrated condition number of `H^T W H` (`inf` if rank deficient).
    pub cond_eq: f64,
    /// `sqrt(max W_ii / min W_ii)`.
    pub spread: f64,
    /// `max_j |x_j|` of the f64 reference, NaN if it has none.
    pub xmag: f64,
    /// The outcome ([`OUTCOMES`]), once the case ran.
    pub outcome: Option<String>,
    /// PASSES read back, once the case ran.
    pub passes: Option<usize>,
}

impl ProblemSample {
    /// The features of `problem` (no outcome yet).
    pub fn of(family: &str, problem: &Problem) -> ProblemSample {
        let n = problem.n();
        let w = &problem.w;
        let mut w_full = false;
        for i in 0..n {
            for j in 0..n {
                if i != j && w[(i, j)] != 0.0 {
                    w_full = true;
                }
            }
        }
        let diag: Vec<f64> = (0..n).map(|i| w[(i, i)]).collect();
        let max = diag.iter().cloned().fold(f64::NAN, f64::max);
        let min = diag.iter().cloned().fold(f64::NAN, f64::min);
        let spread = if min > 0.0 {
            (max / min).sqrt()
        } else {
            f64::INFINITY
        };
        let (cond_eq, xmag) = match reference::solve(problem) {
            Ok(s) => (
                s.cond_equilibrated,
                s.x.iter().fold(0.0f64, |m, v| m.max(v.abs())),
            ),
            Err(_) => (
                reference::condition(problem)
                    .map(|c| c.equilibrated)
                    .unwrap_or(f64::INFINITY),
                f64::NAN,
            ),
        };
        ProblemSample {
            family: family.to_string(),
            rows: n,
            w_full,
            cond_eq,
            spread,
            xmag,
            outcome: None,
            passes: None,
        }
    }

    /// The sample's (point, bin) values. A condition number that is not
    /// finite (rank deficient) bins as `>=1e12`; an x without a reference
    /// is left out of `xmag`; rows beyond 8 and passes beyond 23 are left
    /// out of theirs (no bin: the tops under test have N <= 8, ITERS_MAX = 23); a
    /// NaN spread is left out of `spread`.
    pub fn values(&self) -> Vec<(&'static str, String)> {
        let mut v = vec![
            ("family", self.family.clone()),
            ("w", if self.w_full { "full" } else { "diag" }.to_string()),
            ("cond", cond_bin(self.cond_eq)),
        ];
        if let Some(b) = decade_of(self.spread.max(1.0), SPREAD.0, SPREAD.1) {
            v.push(("spread", b));
        }
        if (6..=8).contains(&self.rows) {
            v.push(("rows", self.rows.to_string()));
        }
        if let Some(b) = decade_of(self.xmag, XMAG.0, XMAG.1).filter(|_| self.xmag.is_finite()) {
            v.push(("xmag", b));
        }
        if let Some(o) = &self.outcome {
            v.push(("outcome", o.clone()));
        }
        if let Some(b) = self.passes.and_then(pass_bin) {
            v.push(("passes", b.to_string()));
        }
        v
    }

    /// Adds this sample to `cov`'s [`PROBLEM`] group.
    pub fn sample_into(&self, cov: &mut Coverage) -> Result<(), CoverError> {
        let v = self.values();
        let pairs: Vec<(&str, &str)> = v.iter().map(|(p, b)| (*p, b.as_str())).collect();
        cov.sample(PROBLEM, &pairs)
    }
}

/// The `cond` bin of an equilibrated condition number.
pub fn cond_bin(cond_eq: f64) -> String {
    // NaN (no condition number) and inf (rank deficient) bin as the top
    let top = || format!(">=1e{}", COND.1);
    if cond_eq.is_finite() {
        decade_of(cond_eq.max(1.0), COND.0, COND.1).unwrap_or_else(top)
    } else {
        top()
    }
}

/// The class of a binary32 value ([`FP_CLASSES`]).
pub fn fp_class(bits: u32) -> &'static str {
    let exp = (bits >> 23) & 0xff;
    let frac = bits & 0x7f_ffff;
    match (exp, frac) {
        (0, 0) => "zero",
        (0, _) => "subnormal",
        (0xff, 0) => "inf",
        (0xff, _) => "nan",
        (1, 0) => "min_normal",
        (0xfe, 0x7f_ffff) => "max_normal",
        _ => "normal",
    }
}

/// The signs of an operation's operands, as the `sign` bins spell them
/// (a unary operation's second sign is `+`).
fn signs(a: u32, b: Option<u32>) -> &'static str {
    match (a >> 31, b.map_or(0, |b| b >> 31)) {
        (0, 0) => "++",
        (0, _) => "+-",
        (_, 0) => "-+",
        _ => "--",
    }
}

/// The rounding of an exact value `r` (finite f64) to binary32: `exact`,
/// `tie` (exactly halfway between two binary32 neighbours, in the normal
/// range) or `inexact`. For `r` itself rounded (a quotient, an FMA's f64
/// result), a value within 2^-53 of a binary32 number counts as that
/// number.
fn rounding_of(r: f64) -> &'static str {
    if r == 0.0 || !r.is_finite() {
        return "exact";
    }
    if f64::from(r as f32) == r {
        return "exact";
    }
    let bits = r.to_bits();
    let exp = ((bits >> 52) & 0x7ff) as i32 - 1023;
    if !(-126..=127).contains(&exp) {
        return "inexact";
    }
    // the 53-bit significand: binary32 keeps bits 52..29; bit 28 is half
    // an ulp, and a tie has nothing below it
    let sig = (bits & ((1u64 << 52) - 1)) | (1u64 << 52);
    if sig.trailing_zeros() == 28 {
        "tie"
    } else {
        "inexact"
    }
}

/// The rounding of an integer `m` (the significand of a fixed-point
/// value) to 24 significant bits.
fn rounding_of_int(m: u128) -> &'static str {
    if m == 0 {
        return "exact";
    }
    let width = 128 - m.leading_zeros() - m.trailing_zeros();
    match width {
        0..=24 => "exact",
        25 => "tie",
        _ => "inexact",
    }
}

/// The bins one binary32 operation hits in [`FP`] (all static names, so
/// a campaign can tally equal ones and record each tally with
/// [`Coverage::sample_n`]).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub struct FpBins {
    /// The operation ([`FP_OPS`]).
    pub op: &'static str,
    /// Operand a's class (for `fix2fp`, left out).
    pub a: Option<&'static str>,
    /// Operand b's class, if the operation has one.
    pub b: Option<&'static str>,
    /// The operands' signs.
    pub sign: &'static str,
    /// The result's class, if it is binary32.
    pub result: Option<&'static str>,
    /// The rounding ([`FP_ROUNDING`]).
    pub rounding: &'static str,
}

impl FpBins {
    /// `a + b` (or `a - b` with `sub`), with the model's result `r`.
    pub fn add(a: u32, b: u32, sub: bool, r: u32) -> FpBins {
        let b_eff = if sub { b ^ 0x8000_0000 } else { b };
        let x = f64::from(f32::from_bits(a)) + f64::from(f32::from_bits(b_eff));
        FpBins::binary("add", a, b, r, x)
    }

    /// `a * b` with the model's result `r`.
    pub fn mul(a: u32, b: u32, r: u32) -> FpBins {
        let x = f64::from(f32::from_bits(a)) * f64::from(f32::from_bits(b));
        FpBins::binary("mul", a, b, r, x)
    }

    /// `a / b` with the model's result `r`.
    pub fn div(a: u32, b: u32, r: u32) -> FpBins {
        let x = f64::from(f32::from_bits(a)) / f64::from(f32::from_bits(b));
        FpBins::binary("div", a, b, r, x)
    }

    /// `a * b + c` (signs applied) with the model's result `r`: classed by
    /// a and b, rounded as f64's fused multiply-add says.
    pub fn fma(a: u32, b: u32, c: u32, r: u32) -> FpBins {
        let f = |v: u32| f64::from(f32::from_bits(v));
        FpBins::binary("fma", a, b, r, f(a).mul_add(f(b), f(c)))
    }

    fn binary(op: &'static str, a: u32, b: u32, r: u32, exact: f64) -> FpBins {
        FpBins {
            op,
            a: Some(fp_class(a)),
            b: Some(fp_class(b)),
            sign: signs(a, Some(b)),
            result: Some(fp_class(r)),
            rounding: rounding_of(exact),
        }
    }

    /// A signed fixed-point value `raw` to binary32, with the model's
    /// result `r`.
    pub fn fix2fp(raw: i128, r: u32) -> FpBins {
        FpBins {
            op: "fix2fp",
            a: None,
            b: None,
            sign: if raw < 0 { "-+" } else { "++" },
            result: Some(fp_class(r)),
            rounding: rounding_of_int(raw.unsigned_abs()),
        }
    }

    /// Binary32 `a` to fixed point with `frac` fraction bits.
    pub fn fp2fix(a: u32, frac: i32) -> FpBins {
        let x = f64::from(f32::from_bits(a)) * 2f64.powi(frac);
        let rounding = if !x.is_finite() || x.fract() == 0.0 {
            "exact"
        } else if x.fract().abs() == 0.5 {
            "tie"
        } else {
            "inexact"
        };
        FpBins {
            op: "fp2fix",
            a: Some(fp_class(a)),
            b: None,
            sign: signs(a, None),
            result: None,
            rounding,
        }
    }

    /// Adds `n` such operations to `cov`'s [`FP`] group.
    pub fn sample_into(&self, cov: &mut Coverage, n: u64) -> Result<(), CoverError> {
        let mut pairs: Vec<(&str, &str)> = vec![
            ("op", self.op),
            ("sign", self.sign),
            ("rounding", self.rounding),
        ];
        for (p, v) in [("a", self.a), ("b", self.b), ("result", self.result)] {
            if let Some(v) = v {
                pairs.push((p, v));
            }
        }
        cov.sample_n(FP, &pairs, n)
    }
}

#[cfg(test)]
mod group_tests {
    use super::*;

    #[test]
    fn the_model_is_valid() {
        Coverage::new(model()).expect("valid model");
    }

    /// The last bin is the default pass limit, the one before ends below it.
    #[test]
    fn the_pass_bins_follow_the_pass_limit() {
        let limit = crate::core_model::MAX_ITERS;
        assert_eq!(pass_bin(limit), Some(PASS_BINS[7].0));
        assert_eq!(pass_bin(limit - 1), Some(PASS_BINS[6].0));
        assert_eq!(pass_bin(limit + 1), None);
        for p in 0..=limit {
            let b = pass_bin(p).expect("a bin");
            assert!(PASS_BINS.iter().any(|(n, _)| *n == b), "{b}");
        }
    }

    #[test]
    fn classes_of_the_boundaries() {
        assert_eq!(fp_class(0), "zero");
        assert_eq!(fp_class(0x8000_0000), "zero");
        assert_eq!(fp_class(1), "subnormal");
        assert_eq!(fp_class(0x0080_0000), "min_normal");
        assert_eq!(fp_class(0x0080_0001), "normal");
        assert_eq!(fp_class(0x7f7f_ffff), "max_normal");
        assert_eq!(fp_class(0x7f80_0000), "inf");
        assert_eq!(fp_class(0xffc0_0000), "nan");
        assert_eq!(fp_class(0x3f80_0000), "normal");
    }

    #[test]
    fn rounding_classes() {
        assert_eq!(rounding_of(1.5), "exact");
        // 1 + 2^-24 is halfway between 1 and 1 + 2^-23
        assert_eq!(rounding_of(1.0 + 2f64.powi(-24)), "tie");
        assert_eq!(rounding_of(1.0 + 2f64.powi(-25)), "inexact");
        assert_eq!(rounding_of(1.0 + 3.0 * 2f64.powi(-25)), "inexact");
        assert_eq!(rounding_of_int((1 << 24) + 1), "tie");
        assert_eq!(rounding_of_int(1 << 40), "exact");
        assert_eq!(rounding_of_int((1 << 25) + 1), "inexact");
        let one = 0x3f80_0000;
        let ulp_half = 0x3380_0000; // 2^-24
        assert_eq!(FpBins::add(one, ulp_half, false, one).rounding, "tie");
        assert_eq!(FpBins::add(one, one, true, 0).sign, "++");
        assert_eq!(FpBins::mul(one, 0xbf80_0000, 0xbf80_0000).sign, "+-");
        assert_eq!(FpBins::fp2fix(0x3f00_0000, 0).rounding, "tie"); // 0.5
        let mut cov = coverage();
        FpBins::div(one, 0x4040_0000, 0x3eaa_aaab)
            .sample_into(&mut cov, 3)
            .expect("sample");
        assert_eq!(cov.count(FP, "rounding", "inexact"), Some(3));
        assert_eq!(cov.cross_count(FP, "op_x_a", "div", "normal"), Some(3));
    }

    #[test]
    fn cond_bins() {
        assert_eq!(cond_bin(1.0), "1e0");
        assert_eq!(cond_bin(999.0), "1e2");
        assert_eq!(cond_bin(1e3), "1e3");
        assert_eq!(cond_bin(3e12), ">=1e12");
        assert_eq!(cond_bin(f64::INFINITY), ">=1e12");
        assert_eq!(cond_bin(f64::NAN), ">=1e12");
    }

    #[test]
    fn a_problem_sample_hits_its_bins_and_crosses() {
        let g = crate::generators::well_spread(&mut crate::generators::rng(7));
        let mut s = ProblemSample::of("well_spread", &g.problem);
        assert!(!s.w_full);
        assert!(s.cond_eq >= 1.0 && s.cond_eq <= 1e4, "{}", s.cond_eq);
        s.outcome = Some("solved".into());
        s.passes = Some(2);
        let mut cov = coverage();
        s.sample_into(&mut cov).expect("sample");
        let cb = cond_bin(s.cond_eq);
        assert_eq!(cov.count(PROBLEM, "cond", &cb), Some(1));
        assert_eq!(cov.count(PROBLEM, "w", "diag"), Some(1));
        assert_eq!(cov.count(PROBLEM, "w", "full"), Some(0));
        assert_eq!(
            cov.cross_count(PROBLEM, "cond_x_outcome", &cb, "solved"),
            Some(1)
        );
        assert_eq!(cov.cross_count(PROBLEM, "cond_x_passes", &cb, "2"), Some(1));
        let full = crate::generators::with_correlated_weights(&g, 0.4);
        let f = ProblemSample::of("well_spread", &full.problem);
        assert!(f.w_full);
    }
}
