//! The reciprocal's and the fused multiply-adds' configurations in `fpe.v`
//! give the latencies the scheduler was told. (The ROM and every constant
//! the RTL shares with the scheduler are generated: tests/generated_rtl.rs.)

fn rtl(name: &str) -> String {
    let path = format!("{}/../../rtl/core/{name}", env!("CARGO_MANIFEST_DIR"));
    std::fs::read_to_string(&path).unwrap_or_else(|e| panic!("{path}: {e}"))
}

/// The integer after `name = ` (an optional `9'd`-style size prefix
/// skipped) on the line declaring it.
fn constant(text: &str, name: &str) -> usize {
    let line = text
        .lines()
        .find(|l| {
            l.contains("localparam")
                && l.split('=')
                    .next()
                    .and_then(|h| h.split_whitespace().last())
                    == Some(name)
        })
        .unwrap_or_else(|| panic!("no localparam {name}"));
    let value = line
        .split("//")
        .next()
        .unwrap_or("")
        .split('=')
        .nth(1)
        .unwrap_or("")
        .trim()
        .trim_end_matches(';');
    let digits = value.rsplit(['d', '\'']).next().unwrap_or(value).trim();
    digits
        .parse()
        .unwrap_or_else(|_| panic!("{name}: cannot read `{value}`"))
}

/// `fpe.v` instantiates `fp32_div` at `RCP_BPS` quotient bits per stage, so
/// its latency is 2 + ceil(26 / RCP_BPS) (fp32_div.v's header); the
/// schedule in the ROM assumes `Unit::Rcp.latency()`.
#[test]
fn reciprocal_latency_matches_the_scheduler() {
    let fpe = rtl("fpe.v");
    let bps = constant(&fpe, "RCP_BPS");
    assert!(
        fpe.contains(".BITS_PER_STAGE(RCP_BPS), .OPT_RADIX4(1)"),
        "fpe.v: the reciprocal is fp32_div at RCP_BPS, radix 4"
    );
    assert_eq!(
        2 + 26_usize.div_ceil(bps),
        ivisnav_model::fpe::Unit::Rcp.latency(),
        "fpe.v's reciprocal latency differs from the scheduler's"
    );
}

/// `fpe.v` instantiates both fused multiply-adds at their default pipeline
/// (no `OPT_NORM_REG`), latency 5 (fp32_fma.v's header), and its `LFMA`
/// says so; the schedule in the ROM assumes `Unit::Fma.latency()` and
/// `Unit::Fma2.latency()`.
#[test]
fn fused_multiply_add_latency_matches_the_scheduler() {
    use ivisnav_model::fpe::Unit;
    let fpe = rtl("fpe.v");
    assert_eq!(
        fpe.matches("fp32_fma u_").count(),
        2,
        "fpe.v: two fp32_fma at the default pipeline"
    );
    assert!(
        !fpe.contains("OPT_NORM_REG("),
        "fpe.v: fp32_fma without OPT_NORM_REG"
    );
    let fma = std::fs::read_to_string(format!(
        "{}/../../rtl/fp/fp32_fma.v",
        env!("CARGO_MANIFEST_DIR")
    ))
    .expect("rtl/fp/fp32_fma.v");
    assert!(fma.contains("localparam integer LATENCY = 5 + OPT_NORM_REG;"));
    assert_eq!(constant(&fpe, "LFMA"), 5);
    assert_eq!(Unit::Fma.latency(), 5);
    assert_eq!(Unit::Fma2.latency(), 5);
}
