//! RTL house rules, checked on every file under `rtl/`:
//! - one module per file, named after the file;
//! - `default_nettype none` at the top;
//! - `verilator --lint-only -Wall` is clean (waivers must be local), by the
//!   project's lint command `bash ci/lint.sh`;
//! - Icarus Verilog (`iverilog -g2012`) accepts it, when installed.

use std::path::{Path, PathBuf};
use std::process::Command;

fn root() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR"))
        .join("../..")
        .canonicalize()
        .expect("repo root")
}

fn rtl_files() -> Vec<PathBuf> {
    fn walk(d: &Path, out: &mut Vec<PathBuf>) {
        let mut entries: Vec<_> = std::fs::read_dir(d)
            .expect("read rtl dir")
            .flatten()
            .collect();
        entries.sort_by_key(|e| e.path());
        for e in entries {
            let p = e.path();
            if p.is_dir() {
                walk(&p, out);
            } else if p.extension().is_some_and(|x| x == "v" || x == "sv") {
                out.push(p);
            }
        }
    }
    let mut v = Vec::new();
    walk(&root().join("rtl"), &mut v);
    assert!(!v.is_empty(), "no RTL found");
    v
}

fn lib_dirs() -> Vec<String> {
    let mut dirs: Vec<String> = rtl_files()
        .iter()
        .filter_map(|f| f.parent().map(|p| p.display().to_string()))
        .collect();
    dirs.sort();
    dirs.dedup();
    dirs
}

/// Every folder that holds RTL is in `tops::RTL_DIRS`, the one list the
/// model cache, the formal flow and the Icarus benches search.
#[test]
fn every_rtl_folder_is_listed_once() {
    let mut listed: Vec<String> = ivisnav_sim::tops::RTL_DIRS
        .iter()
        .map(|d| root().join(d).display().to_string())
        .collect();
    listed.sort();
    assert_eq!(lib_dirs(), listed);
}

#[test]
fn one_module_per_file_with_default_nettype_none() {
    for f in rtl_files() {
        let text = std::fs::read_to_string(&f).expect("read");
        let stem = f.file_stem().and_then(|s| s.to_str()).expect("stem");
        let modules: Vec<&str> = text
            .lines()
            .filter_map(|l| l.trim_start().strip_prefix("module "))
            .map(|r| {
                r.split(|c: char| !(c.is_alphanumeric() || c == '_'))
                    .next()
                    .unwrap_or("")
            })
            .collect();
        assert_eq!(
            modules,
            vec![stem],
            "{}: modules {:?}",
            f.display(),
            modules
        );
        assert!(
            text.contains("`default_nettype none"),
            "{}: missing `default_nettype none",
            f.display()
        );
    }
}

#[test]
fn verilator_lint_wall_is_clean() {
    // the project's lint command, so this test and `bash ci/lint.sh` agree
    let out = Command::new("bash")
        .arg(root().join("ci/lint.sh"))
        .output()
        .expect("run ci/lint.sh");
    assert!(
        out.status.success(),
        "bash ci/lint.sh:\n{}",
        String::from_utf8_lossy(&out.stderr)
    );
}

#[test]
fn icarus_accepts_every_file() {
    if Command::new("iverilog").arg("-V").output().is_err() {
        eprintln!("iverilog not installed: skipping (CI installs it)");
        return;
    }
    let dirs = lib_dirs();
    let tmp = std::env::temp_dir().join(format!("ivisnav-iverilog-{}", std::process::id()));
    for f in rtl_files() {
        let mut cmd = Command::new("iverilog");
        cmd.args(["-g2012", "-Wall", "-o"]).arg(&tmp);
        for d in &dirs {
            cmd.arg("-y").arg(d).arg(format!("-I{d}"));
        }
        let out = cmd.arg(&f).output().expect("run iverilog");
        assert!(
            out.status.success(),
            "iverilog -g2012 {}:\n{}",
            f.display(),
            String::from_utf8_lossy(&out.stderr)
        );
    }
    let _ = std::fs::remove_file(&tmp);
}
