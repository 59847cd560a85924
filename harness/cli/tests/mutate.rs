//! `ivisnav mutate` at a small size: the site list, and two mutants run
//! through the fast selection (rebuilt incrementally in the model cache),
//! one of which the campaign must kill, with the CSV record and the report
//! checked for content; a resumed run skips what is recorded.

use std::path::{Path, PathBuf};

use assert_cmd::Command;

fn root() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("../..")
}

fn ivisnav() -> Command {
    let mut c = Command::cargo_bin("ivisnav").expect("ivisnav binary");
    c.current_dir(root());
    c
}

fn text(b: &[u8]) -> String {
    String::from_utf8_lossy(b).into_owned()
}

/// The site list: (id, description) per line.
fn list() -> Vec<(usize, String)> {
    let out = ivisnav().args(["mutate", "--list"]).output().expect("list");
    assert!(out.status.success(), "{}", text(&out.stderr));
    text(&out.stdout)
        .lines()
        .map(|l| {
            let (id, d) = l.split_once(' ').expect("id and description");
            (id.parse().expect("id"), d.to_string())
        })
        .collect()
}

#[test]
fn sites_are_listed_with_ids_in_order() {
    let l = list();
    assert!(l.len() > 500, "{} sites", l.len());
    assert!(l.iter().enumerate().all(|(i, (id, _))| i == *id));
    // every kind, and files of the core and the units
    for kind in [" op: ", " const: ", " cond: ", " stuck0: ", " stuck1: "] {
        assert!(l.iter().any(|(_, d)| d.contains(kind)), "{kind}");
    }
    assert!(l.iter().any(|(_, d)| d.starts_with("rtl/fp/fp32_fma.v:")));
    assert!(l
        .iter()
        .any(|(_, d)| d.starts_with("rtl/core/regs_write_channel.v:")));
    // nothing from the formal sections or the simulation checks
    assert!(l.iter().all(|(_, d)| !d.contains("assert")));
}

#[test]
fn a_broken_accumulate_is_killed_and_reported() {
    if std::process::Command::new("verilator")
        .arg("--version")
        .output()
        .is_err()
    {
        eprintln!("verilator not installed: skipping");
        return;
    }
    let l = list();
    // the accumulate's carry-save sum without the term: every product lost
    let (kill, _) = l
        .iter()
        .find(|(_, d)| d.starts_with("rtl/core/mac_pe.v:") && d.ends_with("op: `^` -> `|`"))
        .expect("a site in mac_pe's carry-save sum");
    let d = tempfile::tempdir().expect("tmp");
    let run = |extra: &[&str]| {
        let mut c = ivisnav();
        c.args(["mutate", "--fast-cases", "30", "--out"])
            .arg(d.path())
            .args(["--only", &kill.to_string()])
            .args(extra);
        c.output().expect("mutate")
    };
    let out = run(&[]);
    let so = text(&out.stdout);
    assert!(out.status.success(), "{so}\n{}", text(&out.stderr));
    assert!(so.contains("killed: 1 (fuzz 1"), "{so}");
    assert!(so.contains("score: 100.0 % of 1 valid mutants"), "{so}");
    let csv = std::fs::read_to_string(d.path().join("mutants.csv")).expect("mutants.csv");
    let mut lines = csv.lines();
    assert_eq!(
        lines.next(),
        Some("id,file,line,kind,original,mutated,status,killed_by,seconds")
    );
    let rec: Vec<&str> = lines.next().expect("a record").split(',').collect();
    assert_eq!(rec[0], kill.to_string());
    assert_eq!(rec[1], "rtl/core/mac_pe.v");
    assert_eq!((rec[3], rec[4], rec[5]), ("op", "^", "|"));
    assert_eq!((rec[6], rec[7]), ("killed", "fuzz"));
    let report = std::fs::read_to_string(d.path().join("report.txt")).expect("report");
    assert_eq!(report, so);
    // the work copy is back to the original
    let orig = std::fs::read_to_string(root().join("rtl/core/mac_pe.v")).expect("rtl");
    let work = std::fs::read_to_string(d.path().join("work/rtl/core/mac_pe.v")).expect("work");
    assert_eq!(orig, work);
    // a second run refuses to overwrite; --resume runs nothing new
    let again = run(&[]);
    assert_eq!(again.status.code(), Some(1));
    assert!(text(&again.stderr).contains("--resume"));
    let resumed = run(&["--resume"]);
    assert!(resumed.status.success());
    assert_eq!(
        std::fs::read_to_string(d.path().join("mutants.csv")).expect("csv"),
        csv
    );
}
