//! Where the RTL regressions leave their functional coverage: each test
//! that samples the project's covergroups writes `<name>.json` (mergeable
//! with `ivisnav coverage merge`) and `<name>.txt` (its report) under
//! `$IVISNAV_COVERAGE_DIR`, by default `target/funcov/`.

#![allow(dead_code)]

use std::path::PathBuf;

use ivisnav_model::funcov::Coverage;

/// The directory the regressions' coverage goes to.
pub fn dir() -> PathBuf {
    match std::env::var_os("IVISNAV_COVERAGE_DIR") {
        Some(d) => PathBuf::from(d),
        None => std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("../../target/funcov"),
    }
}

/// Writes `cov` as `<name>.json` and `<name>.txt` (each whole or not at
/// all) and returns the JSON's path.
pub fn save(name: &str, cov: &Coverage) -> PathBuf {
    let d = dir();
    std::fs::create_dir_all(&d).unwrap_or_else(|e| panic!("{}: {e}", d.display()));
    let json = d.join(format!("{name}.json"));
    cov.write(&json)
        .unwrap_or_else(|e| panic!("{}: {e}", json.display()));
    let txt = d.join(format!("{name}.txt"));
    let tmp = d.join(format!(".{name}.txt.tmp"));
    std::fs::write(&tmp, cov.report_text())
        .and_then(|()| std::fs::rename(&tmp, &txt))
        .unwrap_or_else(|e| panic!("{}: {e}", txt.display()));
    json
}
