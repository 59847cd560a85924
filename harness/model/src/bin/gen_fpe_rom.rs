//! Writes `rtl/core/fpe_rom.v`, the binary32 engine's program ROM, from the
//! programs and scheduler in `ivisnav_model::fpe`.
//!
//! Usage: `cargo run -p ivisnav-model --bin gen-fpe-rom [-- --check] [--out FILE]`
//! `--check` compares instead of writing and exits 1 when the file differs.

use std::path::PathBuf;
use std::process::ExitCode;

fn main() -> ExitCode {
    let mut check = false;
    let mut out = PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("../../rtl/core/fpe_rom.v");
    let mut args = std::env::args().skip(1);
    while let Some(a) = args.next() {
        match a.as_str() {
            "--check" => check = true,
            "--out" => match args.next() {
                Some(p) => out = PathBuf::from(p),
                None => {
                    eprintln!("gen-fpe-rom: --out needs a path");
                    return ExitCode::from(2);
                }
            },
            other => {
                eprintln!("gen-fpe-rom: unknown argument `{other}` (use --check, --out FILE)");
                return ExitCode::from(2);
            }
        }
    }
    let progs = match ivisnav_model::fpe::programs() {
        Ok(p) => p,
        Err(e) => {
            eprintln!("gen-fpe-rom: {e}");
            return ExitCode::FAILURE;
        }
    };
    let text = ivisnav_model::fpe::emit_rom(&progs);
    if check {
        let old = std::fs::read_to_string(&out).unwrap_or_default();
        if old != text {
            eprintln!("gen-fpe-rom: {} is out of date", out.display());
            return ExitCode::FAILURE;
        }
        println!("gen-fpe-rom: {} is up to date", out.display());
        return ExitCode::SUCCESS;
    }
    let tmp = out.with_extension("v.tmp");
    if let Err(e) = std::fs::write(&tmp, &text).and_then(|_| std::fs::rename(&tmp, &out)) {
        eprintln!("gen-fpe-rom: cannot write {}: {e}", out.display());
        return ExitCode::FAILURE;
    }
    for p in &progs {
        println!("gen-fpe-rom: {} {} cycles", p.name, p.len());
    }
    ExitCode::SUCCESS
}
