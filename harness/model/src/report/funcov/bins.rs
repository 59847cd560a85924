//! Binning helpers: bin names for common kinds of coverpoints, and the bin
//! of a value.
//!
//! Decades: for exponents `lo <= hi`, the bins are
//!
//! | name | holds `x` with |
//! |---|---|
//! | `<1e{lo}` | `0 <= x < 1e{lo}` (zero and tiny values) |
//! | `1e{k}`, for `k` in `lo..hi` | `1e{k} <= x < 1e{k+1}` |
//! | `>=1e{hi}` | `x >= 1e{hi}`, `+inf` included |
//!
//! where `1e{k}` is the `f64` nearest `10^k` (what the literal `1e{k}`
//! means in Rust), so an exact power of ten such as `1000.0` lands in its
//! own decade (`1e3`), however `log10` rounds. Negative values and NaN are
//! in no bin. If `hi < lo`, `hi` is taken as `lo` (no decade bins, only the
//! two ends). The number of names is `hi - lo + 2`: keep the range small.

/// The decade bin names for exponents `lo..hi`, in order: `<1e{lo}`,
/// `1e{lo}`, ..., `1e{hi-1}`, `>=1e{hi}` (see the module doc). E.g.
/// `decade_names(3, 5)` is `["<1e3", "1e3", "1e4", ">=1e5"]`.
pub fn decade_names(lo: i32, hi: i32) -> Vec<String> {
    let hi = hi.max(lo);
    let mut names = Vec::with_capacity(decade_count(lo, hi));
    names.push(format!("<1e{lo}"));
    names.extend((lo..hi).map(|k| format!("1e{k}")));
    names.push(format!(">=1e{hi}"));
    names
}

/// The index in [`decade_names`]`(lo, hi)` of the bin of `x`; `None` for a
/// negative `x` (`-0.0` is zero) or NaN.
pub fn decade_index(x: f64, lo: i32, hi: i32) -> Option<usize> {
    let hi = hi.max(lo);
    if x.is_nan() || x < 0.0 {
        return None;
    }
    if x < pow10(lo) {
        return Some(0);
    }
    if x >= pow10(hi) {
        return Some(decade_count(lo, hi) - 1);
    }
    // Here 1e{lo} <= x < 1e{hi}, so lo < hi and x is positive and finite.
    // log10 gives the decade to within one; the comparisons with the exact
    // boundaries settle it.
    let guess = x.log10().floor();
    let mut k = if guess.is_finite() {
        (guess as i64).clamp(i64::from(lo), i64::from(hi) - 1)
    } else {
        i64::from(lo)
    };
    while k > i64::from(lo) && x < pow10_wide(k) {
        k -= 1;
    }
    while k + 1 < i64::from(hi) && x >= pow10_wide(k + 1) {
        k += 1;
    }
    usize::try_from(k - i64::from(lo) + 1).ok()
}

/// The name of the decade bin of `x` (see the module doc); `None` for a
/// negative `x` or NaN. E.g. with `lo = 3, hi = 12`: `0.0` and `999.0` are
/// `<1e3`, `1000.0` and `9990.0` are `1e3`, `1e11` is `1e11`, `1e12` and
/// `1e13` are `>=1e12`.
pub fn decade_of(x: f64, lo: i32, hi: i32) -> Option<String> {
    let hi = hi.max(lo);
    let i = decade_index(x, lo, hi)?;
    Some(if i == 0 {
        format!("<1e{lo}")
    } else if i + 1 == decade_count(lo, hi) {
        format!(">=1e{hi}")
    } else {
        format!("1e{}", i64::from(lo) + i as i64 - 1)
    })
}

/// The number of decade bins for `lo <= hi`.
fn decade_count(lo: i32, hi: i32) -> usize {
    usize::try_from(i64::from(hi) - i64::from(lo) + 2).unwrap_or(2)
}

/// The `f64` nearest `10^k` (the literal `1e{k}`; 0 or infinity beyond the
/// `f64` range).
fn pow10(k: i32) -> f64 {
    pow10_wide(i64::from(k))
}

/// [`pow10`] for an `i64` exponent.
fn pow10_wide(k: i64) -> f64 {
    // Parsing the literal rounds correctly; 10f64.powi(k) need not.
    format!("1e{k}").parse().unwrap_or(f64::NAN)
}
