//! The committed bench-top vectors (`vectors/benchtop.csv`,
//! `vectors/benchtop_truth.csv`) are exactly what `gen-vectors` produces
//! from the default seed, and they read back bit-identically.

use ivisnav_model::benchtop::{self, DEFAULT_SEED, N_SAMPLES};
use ivisnav_model::csvio::{self, InputSet};
use ivisnav_model::sensor::DEFAULT_F0_HZ;
use std::path::PathBuf;

fn vectors_dir() -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("../../vectors")
}

fn read(name: &str) -> String {
    let p = vectors_dir().join(name);
    std::fs::read_to_string(&p).unwrap_or_else(|e| panic!("{}: {e}", p.display()))
}

/// Index of the first differing line, for a readable failure.
fn first_difference(a: &str, b: &str) -> Option<(usize, String, String)> {
    a.lines()
        .zip(b.lines())
        .enumerate()
        .find(|(_, (x, y))| x != y)
        .map(|(i, (x, y))| (i + 1, x.to_string(), y.to_string()))
        .or_else(|| {
            (a.lines().count() != b.lines().count()).then(|| {
                (
                    a.lines().count().min(b.lines().count()) + 1,
                    "<line count>".into(),
                    format!("{} vs {}", a.lines().count(), b.lines().count()),
                )
            })
        })
}

#[test]
fn committed_files_match_fresh_regeneration() {
    let set = benchtop::generate(DEFAULT_SEED);
    for (name, fresh) in [
        ("benchtop.csv", set.sensor_csv()),
        ("benchtop_truth.csv", set.truth_csv()),
    ] {
        let committed = read(name);
        if committed != fresh {
            panic!(
                "vectors/{name} differs from a fresh generation (first difference at line {:?}); \
                 regenerate with `cargo run -p ivisnav-model --release --bin gen-vectors`",
                first_difference(&committed, &fresh)
            );
        }
    }
}

#[test]
fn generation_is_deterministic_and_seed_dependent() {
    let a = benchtop::generate(7);
    let b = benchtop::generate(7);
    assert_eq!(a.sensor_csv(), b.sensor_csv());
    let c = benchtop::generate(8);
    assert_ne!(a.sensor_csv(), c.sensor_csv());
    // The truth does not depend on the seed.
    assert_eq!(a.truth_csv(), c.truth_csv());
}

#[test]
fn committed_files_read_back_bit_exact() {
    let set = benchtop::generate(DEFAULT_SEED);
    let input = csvio::read_input(&vectors_dir().join("benchtop.csv")).expect("valid sensor CSV");
    let InputSet::Sensor(samples) = input else {
        panic!("benchtop.csv must be sensor-level")
    };
    assert_eq!(samples.len(), N_SAMPLES);
    assert_eq!(samples, set.sensor_samples());
    let truth = csvio::read_truth(&vectors_dir().join("benchtop_truth.csv")).expect("valid truth");
    assert_eq!(truth, set.truth_rows());
    // Every sample converts to a problem at the default f0.
    for (_, m) in &samples {
        m.to_problem(DEFAULT_F0_HZ).expect("valid problem");
    }
}
