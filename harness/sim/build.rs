//! Build script: compiles the cxx bridge and the model loader
//! (`cpp/sim.cpp`), and tells the crate where the repository and the model
//! cache are.
//!
//! No Verilog is built here: each RTL top is verilated and compiled on
//! demand, at run time, into a cached shared object (`src/cache.rs`), so an
//! RTL edit rebuilds only the tops that read the edited file, and only
//! when a test or command asks for them. This script never reruns on an
//! RTL change.

use std::env;
use std::path::{Path, PathBuf};

fn main() {
    let manifest = PathBuf::from(env::var("CARGO_MANIFEST_DIR").expect("CARGO_MANIFEST_DIR"));
    let root = manifest
        .parent()
        .and_then(Path::parent)
        .expect("harness/sim sits two levels below the repo root")
        .to_path_buf();
    let out = PathBuf::from(env::var("OUT_DIR").expect("OUT_DIR"));
    // OUT_DIR is <target>[/<triple>]/<profile>/build/<pkg>-<hash>/out: the
    // cache sits beside the profile folders, shared by debug and release
    let cache = out
        .ancestors()
        .find(|p| p.file_name().is_some_and(|n| n == "build"))
        .and_then(Path::parent)
        .and_then(Path::parent)
        .map_or_else(|| root.join("target"), Path::to_path_buf)
        .join("verilated");

    println!("cargo:rustc-env=IVISNAV_DEFAULT_ROOT={}", root.display());
    println!("cargo:rustc-env=IVISNAV_DEFAULT_CACHE={}", cache.display());
    println!("cargo:rerun-if-changed=cpp");
    println!("cargo:rerun-if-changed=src/lib.rs");

    cxx_build::bridge("src/lib.rs")
        .file("cpp/sim.cpp")
        .flag("-std=c++17")
        .opt_level(2)
        .compile("ivisnav_sim");
    println!("cargo:rustc-link-lib=dl");
}
