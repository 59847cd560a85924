//! The committed `rtl/core/fpe_rom.vh` is exactly what the scheduler
//! produces now (regenerate with `cargo run -p ivisnav-model --bin gen-fpe-rom`).

#[test]
fn committed_rom_matches_the_scheduler() {
    let path = concat!(env!("CARGO_MANIFEST_DIR"), "/../../rtl/core/fpe_rom.vh");
    let committed = std::fs::read_to_string(path).expect("rtl/core/fpe_rom.vh exists");
    let progs = ivisnav_model::fpe::programs().expect("programs schedule");
    let fresh = ivisnav_model::fpe::emit_rom(&progs);
    assert!(
        committed == fresh,
        "rtl/core/fpe_rom.vh is stale: run `cargo run -p ivisnav-model --bin gen-fpe-rom`"
    );
}
