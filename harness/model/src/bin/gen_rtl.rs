//! Writes the RTL generated from this crate (`ivisnav_model::rtl_gen`):
//! the engine's program ROM, its field positions, the engine layout and
//! the register map, under `rtl/core/`.
//!
//! Usage: `cargo run -p ivisnav-model --bin gen-rtl [-- --check] [--root DIR]`
//! `--check` compares instead of writing and exits 1 when a file differs.
//! Each file is written whole (a temporary file, then a rename).

use std::path::PathBuf;
use std::process::ExitCode;

fn main() -> ExitCode {
    let mut check = false;
    let mut root = PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("../..");
    let mut args = std::env::args().skip(1);
    while let Some(a) = args.next() {
        match a.as_str() {
            "--check" => check = true,
            "--root" => match args.next() {
                Some(p) => root = PathBuf::from(p),
                None => {
                    eprintln!("gen-rtl: --root needs a path");
                    return ExitCode::from(2);
                }
            },
            other => {
                eprintln!("gen-rtl: unknown argument `{other}` (use --check, --root DIR)");
                return ExitCode::from(2);
            }
        }
    }
    let files = match ivisnav_model::rtl_gen::all() {
        Ok(f) => f,
        Err(e) => {
            eprintln!("gen-rtl: {e}");
            return ExitCode::FAILURE;
        }
    };
    let mut stale = 0;
    for f in &files {
        let path = root.join(f.path);
        let old = std::fs::read_to_string(&path).unwrap_or_default();
        if old == f.text {
            println!("gen-rtl: {} is up to date", f.path);
            continue;
        }
        if check {
            eprintln!("gen-rtl: {} is out of date", f.path);
            stale += 1;
            continue;
        }
        let tmp = path.with_extension("tmp");
        if let Err(e) = std::fs::write(&tmp, &f.text).and_then(|_| std::fs::rename(&tmp, &path)) {
            eprintln!("gen-rtl: cannot write {}: {e}", path.display());
            return ExitCode::FAILURE;
        }
        println!("gen-rtl: wrote {}", f.path);
    }
    if stale > 0 {
        ExitCode::FAILURE
    } else {
        ExitCode::SUCCESS
    }
}
