//! The one check of everything the RTL shares with the Rust side: every
//! file `ivisnav_model::rtl_gen` generates (the engine's ROM, its field
//! positions, the engine layout, the register map) is committed exactly as
//! it is generated now. Regenerate with
//! `cargo run -p ivisnav-model --bin gen-rtl`.

#[test]
fn committed_rtl_is_what_the_generator_writes() {
    let root = std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("../..");
    let files = ivisnav_model::rtl_gen::all().expect("programs schedule");
    let stale: Vec<&str> = files
        .iter()
        .filter(|f| std::fs::read_to_string(root.join(f.path)).ok().as_deref() != Some(&f.text))
        .map(|f| f.path)
        .collect();
    assert!(
        stale.is_empty(),
        "stale generated RTL: {stale:?}; run `cargo run -p ivisnav-model --bin gen-rtl`"
    );
}
