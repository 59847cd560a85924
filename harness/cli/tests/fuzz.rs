//! `ivisnav fuzz` and `ivisnav fuzz-fp` end to end (assert_cmd): a passing
//! campaign, determinism across jobs, shards that partition the campaign,
//! resume after a stop and after a kill, the saved and replayable failure
//! (through the hidden `--inject-failure` self-test), and the bad-input
//! paths with exit code 1.

use std::collections::BTreeMap;
use std::path::{Path, PathBuf};
use std::process::Output;
use std::time::{Duration, Instant};

use assert_cmd::Command;

fn root() -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("../..")
}

fn ivisnav() -> Command {
    let mut c = Command::cargo_bin("ivisnav").expect("binary");
    c.current_dir(root());
    c
}

fn run(args: &[&str], out: &Path) -> Output {
    ivisnav()
        .arg("fuzz")
        .args(args)
        .arg("--out")
        .arg(out)
        .output()
        .expect("run ivisnav fuzz")
}

fn text(b: &[u8]) -> String {
    String::from_utf8_lossy(b).into_owned()
}

/// The case lines of `cases.csv` (header checked and dropped).
fn case_lines(dir: &Path) -> Vec<String> {
    let t = std::fs::read_to_string(dir.join("cases.csv")).expect("cases.csv");
    let mut lines = t.lines();
    assert_eq!(
        lines.next(),
        Some(
            "index,case_seed,family,rows,top,verdict,outcome,cycles,digest,error,bound,kappa,\
             cond_eq,w,spread,xmag,passes"
        )
    );
    lines.map(str::to_string).collect()
}

fn index_of(line: &str) -> u64 {
    line.split(',')
        .next()
        .and_then(|f| f.parse().ok())
        .expect("index")
}

/// `key: value` lines of the summary.
fn summary(stdout: &str, key: &str) -> String {
    let p = format!("{key}: ");
    stdout
        .lines()
        .find_map(|l| l.strip_prefix(&p))
        .unwrap_or_else(|| panic!("no `{key}:` in\n{stdout}"))
        .to_string()
}

/// The per-family count table of the summary.
fn table(stdout: &str) -> Vec<String> {
    stdout
        .lines()
        .filter(|l| {
            l.starts_with("well_spread")
                || l.starts_with("ill_conditioned")
                || l.starts_with("rank_deficient")
                || l.starts_with("full_scale")
                || l.starts_with("weight_spread")
        })
        .map(str::to_string)
        .collect()
}

fn checkpoint_value(dir: &Path, key: &str) -> Option<String> {
    let t = std::fs::read_to_string(dir.join("checkpoint")).ok()?;
    t.lines().find_map(|l| {
        let (k, v) = l.split_once('=')?;
        (k.trim() == key).then(|| v.trim().to_string())
    })
}

#[test]
fn small_campaign_passes_and_records_every_case() {
    let d = tempfile::tempdir().expect("tmp");
    let out = run(&["--cases", "40", "--seed", "11"], d.path());
    let so = text(&out.stdout);
    assert!(out.status.success(), "{so}\n{}", text(&out.stderr));
    assert_eq!(summary(&so, "failures"), "0");
    assert_eq!(summary(&so, "cases"), "40 of 40");
    assert_eq!(summary(&so, "seed"), "11");
    assert_eq!(summary(&so, "shard"), "0/1");
    let rate: f64 = summary(&so, "solves/s")
        .split_whitespace()
        .next()
        .and_then(|v| v.parse().ok())
        .expect("a rate");
    assert!(rate > 1.0, "{rate}");
    // the runs through the RTL alone: a part of a job's time, so a higher
    // rate per job, and at most one run per case
    let rtl = summary(&so, "rtl");
    let rtl_rate: f64 = rtl
        .split_whitespace()
        .next()
        .and_then(|v| v.parse().ok())
        .expect("an RTL rate");
    // (per job against per job: "..., N job(s), R per job)")
    let per_job: f64 = summary(&so, "solves/s")
        .rsplit(", ")
        .next()
        .and_then(|t| t.split_whitespace().next())
        .and_then(|v| v.parse().ok())
        .expect("a rate per job");
    assert!(rtl_rate >= per_job, "{rtl_rate} < {per_job}: {so}");
    let runs: u64 = rtl
        .split_once('(')
        .and_then(|(_, t)| t.split_whitespace().next())
        .and_then(|v| v.parse().ok())
        .expect("a run count");
    assert!((1..=40).contains(&runs), "{rtl}");
    let lines = case_lines(d.path());
    assert_eq!(
        lines.iter().map(|l| index_of(l)).collect::<Vec<_>>(),
        (0..40).collect::<Vec<_>>()
    );
    let fields: Vec<Vec<&str>> = lines.iter().map(|l| l.split(',').collect()).collect();
    assert!(fields.iter().all(|f| f[5] == "ok"), "{lines:?}");
    // both builds, several families, and real solves checked against the bound
    assert!(fields.iter().any(|f| f[4] == "ivisnav_top" && f[3] == "6"));
    assert!(fields
        .iter()
        .any(|f| f[4] == "ivisnav_top_n8" && (f[3] == "7" || f[3] == "8")));
    let families: std::collections::BTreeSet<&str> = fields.iter().map(|f| f[2]).collect();
    assert!(families.len() >= 4, "{families:?}");
    // a clean run on the N = 6 build: CONFIG2's full-W latency less the
    // N^2 - N terms P1 skips for the generators' diagonal W
    let progs = ivisnav_model::fpe::programs().expect("schedule");
    let clean6 =
        ivisnav_model::core_model::nominal_latency(&Default::default(), progs[0].len()) - 30 + 1;
    let clean6 = clean6.to_string();
    assert!(fields.iter().any(|f| f[6] == "solved" && f[7] == clean6));
    for f in fields.iter().filter(|f| f[6] == "solved") {
        let (e, b): (f64, f64) = (f[9].parse().expect("error"), f[10].parse().expect("bound"));
        assert!(e <= b, "{f:?}");
    }
    assert_eq!(checkpoint_value(d.path(), "done").as_deref(), Some("40"));
    assert!(!d.path().join("failures").exists());
    // the functional coverage: every case sampled once, in the bins its
    // line records (W diagonal or full, about one case in four full), its
    // text report, and its summary line
    let cov = coverage_of(d.path());
    assert_eq!(cov.samples("problem"), Some(40));
    for w in ["diag", "full"] {
        let n = fields.iter().filter(|f| f[13] == w).count() as u64;
        assert!(n > 0, "no case with W {w}");
        assert_eq!(cov.count("problem", "w", w), Some(n), "w {w}");
    }
    for rows in ["6", "7", "8"] {
        let n = fields.iter().filter(|f| f[3] == rows).count() as u64;
        assert_eq!(cov.count("problem", "rows", rows), Some(n), "rows {rows}");
    }
    let solved = fields.iter().filter(|f| f[6] == "solved").count() as u64;
    assert_eq!(cov.count("problem", "outcome", "solved"), Some(solved));
    let txt = std::fs::read_to_string(d.path().join("coverage.txt")).expect("coverage.txt");
    assert!(txt.contains("cond_x_outcome"), "{txt}");
    assert_eq!(
        summary(&so, "coverage"),
        cov.group_summary("problem").expect("group").to_string()
    );
}

/// `--until-closed` runs to --cases when the coverage does not close, and
/// says how many holes are left; the holes are the report's.
#[test]
fn until_closed_reports_the_holes_it_did_not_close() {
    let d = tempfile::tempdir().expect("tmp");
    let out = run(&["--cases", "6", "--seed", "3", "--until-closed"], d.path());
    let so = text(&out.stdout);
    assert!(out.status.success(), "{so}\n{}", text(&out.stderr));
    assert_eq!(summary(&so, "cases"), "6 of 6");
    let holes = coverage_of(d.path()).group_holes("problem").len();
    assert!(holes > 0);
    assert!(
        so.contains(&format!("coverage not closed: {holes} holes")),
        "{so}"
    );
}

/// The coverage file of a campaign directory.
fn coverage_of(dir: &Path) -> ivisnav_model::funcov::Coverage {
    ivisnav_model::funcov::Coverage::read(&dir.join("coverage.json")).expect("coverage.json")
}

#[test]
fn same_seed_and_shard_give_the_same_cases_whatever_the_jobs() {
    let a = tempfile::tempdir().expect("tmp");
    let b = tempfile::tempdir().expect("tmp");
    let c = tempfile::tempdir().expect("tmp");
    let ra = run(&["--cases", "30", "--seed", "5", "--jobs", "1"], a.path());
    let rb = run(&["--cases", "30", "--seed", "5", "--jobs", "2"], b.path());
    let rc = run(&["--cases", "30", "--seed", "6"], c.path());
    for r in [&ra, &rb, &rc] {
        assert!(r.status.success(), "{}", text(&r.stderr));
    }
    assert_eq!(case_lines(a.path()), case_lines(b.path()));
    assert_eq!(table(&text(&ra.stdout)), table(&text(&rb.stdout)));
    // another seed: other cases (compare the case seeds)
    let seeds = |d: &Path| -> Vec<String> {
        case_lines(d)
            .iter()
            .map(|l| l.split(',').nth(1).unwrap_or("").to_string())
            .collect()
    };
    assert_ne!(seeds(a.path()), seeds(c.path()));
}

/// By default the cases run back to back, in batches through
/// `Estimator::run_images` (no reset between them, each image written
/// during the run before, each run's results read during the next), on
/// both tops (N = 6 and 8): every case line, digest and CYCLES included, is
/// the one `--reset-each` (a reset and a lone run per case) records, with
/// one job or two.
#[test]
fn back_to_back_batches_give_the_same_cases() {
    let a = tempfile::tempdir().expect("tmp");
    let b = tempfile::tempdir().expect("tmp");
    let c = tempfile::tempdir().expect("tmp");
    let args = ["--cases", "70", "--seed", "8", "--pgo", "off"];
    let ra = run(&[&args[..], &["--reset-each"]].concat(), a.path());
    let rb = run(&args, b.path());
    let rc = run(
        &[&args[..], &["--back-to-back", "--jobs", "2"]].concat(),
        c.path(),
    );
    for r in [&ra, &rb, &rc] {
        assert!(r.status.success(), "{}", text(&r.stderr));
    }
    let lines = case_lines(a.path());
    assert_eq!(lines.len(), 70);
    assert!(
        lines.iter().any(|l| l.contains("ivisnav_top_n8"))
            && lines.iter().any(|l| l.contains("ivisnav_top,")),
        "both tops"
    );
    assert_eq!(case_lines(b.path()), lines);
    assert_eq!(case_lines(c.path()), lines);
}

#[test]
fn shards_are_disjoint_and_cover_the_campaign() {
    let full = tempfile::tempdir().expect("tmp");
    let r = run(&["--cases", "25", "--seed", "9"], full.path());
    assert!(r.status.success(), "{}", text(&r.stderr));
    let mut union: BTreeMap<u64, String> = BTreeMap::new();
    let mut dirs = Vec::new();
    for k in 0..3u64 {
        let d = tempfile::tempdir().expect("tmp");
        let shard = format!("{k}/3");
        let r = run(
            &["--cases", "25", "--seed", "9", "--shard", &shard],
            d.path(),
        );
        assert!(r.status.success(), "{}", text(&r.stderr));
        assert_eq!(summary(&text(&r.stdout), "shard"), shard);
        let lines = case_lines(d.path());
        assert_eq!(lines.len() as u64, (25 - k).div_ceil(3));
        for l in lines {
            let i = index_of(&l);
            assert_eq!(i % 3, k, "{l}");
            assert!(union.insert(i, l).is_none(), "case {i} in two shards");
        }
        dirs.push(d);
    }
    let whole: Vec<String> = union.into_values().collect();
    assert_eq!(whole, case_lines(full.path()));
    // the shards' coverage merged is the whole campaign's
    let merged = tempfile::tempdir().expect("tmp");
    let mut args: Vec<String> = vec!["coverage".into(), "merge".into()];
    args.extend(dirs.iter().map(|d| d.path().display().to_string()));
    args.extend(["--out".into(), merged.path().display().to_string()]);
    let out = Command::new(env!("CARGO_BIN_EXE_ivisnav"))
        .args(&args)
        .output()
        .expect("run ivisnav coverage merge");
    assert!(out.status.success(), "{}", text(&out.stderr));
    assert!(
        text(&out.stdout).contains("merged 3 files"),
        "{}",
        text(&out.stdout)
    );
    let m = coverage_of(merged.path());
    assert_eq!(m.samples("problem"), Some(25));
    assert_eq!(m.to_json(), coverage_of(full.path()).to_json());
    // a file of another model is refused, naming it
    let bad = merged.path().join("other.json");
    std::fs::write(
        &bad,
        coverage_of(full.path())
            .to_json()
            .replace("\"cond_x_w\"", "\"cond_x_v\""),
    )
    .expect("write");
    let out = Command::new(env!("CARGO_BIN_EXE_ivisnav"))
        .args(["coverage", "merge"])
        .arg(full.path())
        .arg(&bad)
        .arg("--out")
        .arg(merged.path().join("again"))
        .output()
        .expect("run ivisnav coverage merge");
    assert_eq!(out.status.code(), Some(1));
    assert!(
        text(&out.stderr).contains("other.json"),
        "{}",
        text(&out.stderr)
    );
}

#[test]
fn resume_after_a_stop_gives_the_same_campaign_as_one_run() {
    let one = tempfile::tempdir().expect("tmp");
    let r1 = run(&["--cases", "60", "--seed", "13"], one.path());
    assert!(r1.status.success(), "{}", text(&r1.stderr));

    let two = tempfile::tempdir().expect("tmp");
    let r2 = run(
        &[
            "--cases",
            "60",
            "--seed",
            "13",
            "--stop-after",
            "17",
            "--checkpoint-every",
            "5",
        ],
        two.path(),
    );
    assert!(r2.status.success(), "{}", text(&r2.stderr));
    let so = text(&r2.stdout);
    assert!(so.contains("stopped early: 17 of 60"), "{so}");
    assert!(so.contains("--resume"), "{so}");
    assert_eq!(checkpoint_value(two.path(), "done").as_deref(), Some("17"));
    assert_eq!(case_lines(two.path()).len(), 17);
    // lines written after the last checkpoint (as by a kill) are dropped on resume
    let mut f = std::fs::OpenOptions::new()
        .append(true)
        .open(two.path().join("cases.csv"))
        .expect("open");
    std::io::Write::write_all(&mut f, b"17,garbage-from-a-killed-run\n").expect("append");
    drop(f);
    // resume takes seed and shard from the checkpoint
    let r3 = run(&["--cases", "60", "--resume"], two.path());
    let so3 = text(&r3.stdout);
    assert!(r3.status.success(), "{so3}\n{}", text(&r3.stderr));
    assert_eq!(case_lines(two.path()), case_lines(one.path()));
    let so1 = text(&r1.stdout);
    assert_eq!(table(&so3), table(&so1));
    assert_eq!(summary(&so3, "cases"), "60 of 60");
    assert_eq!(summary(&so3, "failures"), summary(&so1, "failures"));
    assert_eq!(summary(&so3, "seed"), "13");
    // the coverage rebuilt on resume counts no case twice (nor the garbage)
    assert_eq!(
        coverage_of(two.path()).to_json(),
        coverage_of(one.path()).to_json()
    );
    // resuming a finished campaign runs nothing and reports the same totals
    let r4 = run(&["--cases", "60", "--resume"], two.path());
    assert!(r4.status.success());
    assert_eq!(table(&text(&r4.stdout)), table(&so1));
    assert_eq!(case_lines(two.path()), case_lines(one.path()));
}

#[test]
fn a_killed_campaign_resumes_to_the_same_result() {
    let n = "400";
    let one = tempfile::tempdir().expect("tmp");
    let r1 = run(&["--cases", n, "--seed", "17"], one.path());
    assert!(r1.status.success(), "{}", text(&r1.stderr));

    let two = tempfile::tempdir().expect("tmp");
    let bin = assert_cmd::cargo::cargo_bin("ivisnav");
    let mut child = std::process::Command::new(bin)
        .current_dir(root())
        .args([
            "fuzz",
            "--cases",
            n,
            "--seed",
            "17",
            "--checkpoint-every",
            "8",
        ])
        .arg("--out")
        .arg(two.path())
        .stdout(std::process::Stdio::null())
        .stderr(std::process::Stdio::null())
        .spawn()
        .expect("spawn");
    // kill it (SIGKILL) once a few checkpoints are on disk
    let t0 = Instant::now();
    loop {
        let done: u64 = checkpoint_value(two.path(), "done")
            .and_then(|v| v.parse().ok())
            .unwrap_or(0);
        if done >= 40 || t0.elapsed() > Duration::from_secs(60) {
            break;
        }
        if child.try_wait().ok().flatten().is_some() {
            break;
        }
        std::thread::sleep(Duration::from_millis(5));
    }
    let _ = child.kill();
    let _ = child.wait();
    let done: u64 = checkpoint_value(two.path(), "done")
        .and_then(|v| v.parse().ok())
        .unwrap_or(0);
    assert!(done < 400, "the campaign ended before the kill");
    let r3 = run(&["--cases", n, "--resume"], two.path());
    assert!(r3.status.success(), "{}", text(&r3.stderr));
    assert_eq!(case_lines(two.path()), case_lines(one.path()));
    assert_eq!(table(&text(&r3.stdout)), table(&text(&r1.stdout)));
}

#[test]
fn an_injected_failure_is_saved_at_once_and_replays_with_solve() {
    // find a solved case of a small campaign
    let a = tempfile::tempdir().expect("tmp");
    let ra = run(&["--cases", "12", "--seed", "21"], a.path());
    assert!(ra.status.success(), "{}", text(&ra.stderr));
    let lines_a = case_lines(a.path());
    let pick = lines_a
        .iter()
        .find(|l| l.split(',').nth(6) == Some("solved"))
        .expect("a solved case among 12");
    let f: Vec<&str> = pick.split(',').collect();
    let i = f[0].to_string();

    let b = tempfile::tempdir().expect("tmp");
    let rb = run(
        &["--cases", "12", "--seed", "21", "--inject-failure", &i],
        b.path(),
    );
    let so = text(&rb.stdout);
    assert_eq!(rb.status.code(), Some(3), "{so}\n{}", text(&rb.stderr));
    assert_eq!(summary(&so, "failures"), "1");
    assert!(text(&rb.stderr).contains(&format!("case {i} FAILED")));
    // the campaign record: that case failed as a mismatch, the others as before
    let lines_b = case_lines(b.path());
    for (la, lb) in lines_a.iter().zip(&lines_b) {
        if index_of(la).to_string() == i {
            let g: Vec<&str> = lb.split(',').collect();
            assert_eq!((g[5], g[6]), ("fail", "mismatch"), "{lb}");
            assert_eq!(g[8], f[8], "the RTL image is the same");
        } else {
            assert_eq!(la, lb);
        }
    }
    // the saved files: CSV, FST and the description, nothing half-written
    let fdir = b.path().join("failures");
    let mut names: Vec<String> = std::fs::read_dir(&fdir)
        .expect("failures/")
        .flatten()
        .map(|e| e.file_name().to_string_lossy().into_owned())
        .collect();
    names.sort();
    assert_eq!(
        names,
        [
            format!("case-{i}.csv"),
            format!("case-{i}.fst"),
            format!("case-{i}.txt")
        ]
    );
    let fst = std::fs::metadata(fdir.join(format!("case-{i}.fst"))).expect("fst");
    assert!(fst.len() > 1000, "{} bytes", fst.len());
    let info = std::fs::read_to_string(fdir.join(format!("case-{i}.txt"))).expect("txt");
    let get = |k: &str| -> String {
        info.lines()
            .find_map(|l| {
                let (a, b) = l.split_once(" = ")?;
                (a == k).then(|| b.to_string())
            })
            .unwrap_or_else(|| panic!("no `{k}` in\n{info}"))
    };
    assert_eq!(get("campaign_seed"), "21");
    assert_eq!(get("case_index"), i);
    assert_eq!(get("case_seed"), f[1]);
    assert_eq!(get("family"), f[2]);
    assert_eq!(get("failure"), "mismatch");
    assert!(get("detail").contains("x[0]"), "{info}");
    assert!(get("injected").starts_with("yes"));
    assert!(
        get("replay_on_fresh_model").contains("the same image"),
        "{info}"
    );
    // the CSV replays: `ivisnav solve` gives exactly the RTL estimate recorded
    // (the core's own answer, so without the float64 fallback)
    let csv = fdir.join(format!("case-{i}.csv"));
    let out = ivisnav()
        .args(["solve", "--backend", "rtl", "--no-fallback", "--input"])
        .arg(&csv)
        .output()
        .expect("solve");
    assert!(out.status.success(), "{}", text(&out.stderr));
    let s = text(&out.stdout);
    let row: Vec<&str> = s.lines().nth(1).expect("one row").split(',').collect();
    assert_eq!(row[0], i);
    assert_eq!(row[1..7].join(","), get("rtl_x"));
    assert_eq!(row[7], get("rtl_status"));
    assert_eq!(row[8], "core");
    assert_eq!(row[9], get("rtl_cycles"));
    // and `--only` reruns just that case: clean without the injection
    let c = tempfile::tempdir().expect("tmp");
    let ro = run(&["--cases", "12", "--seed", "21", "--only", &i], c.path());
    assert!(ro.status.success(), "{}", text(&ro.stdout));
    assert!(text(&ro.stdout).contains(pick.as_str()));
}

#[test]
fn bad_arguments_exit_1_with_a_clear_message() {
    let d = tempfile::tempdir().expect("tmp");
    for (shard, why) in [
        ("3/3", "K must be below M"),
        ("0/0", "M must be at least 1"),
        ("a/2", "K is not"),
        ("2", "expected K/M"),
    ] {
        let r = run(&["--cases", "10", "--shard", shard], d.path());
        assert_eq!(r.status.code(), Some(1), "{shard}");
        let e = text(&r.stderr);
        assert!(
            e.contains(&format!("--shard {shard}")) && e.contains(why),
            "{e}"
        );
    }
    let r = run(&["--cases", "0"], d.path());
    assert_eq!(r.status.code(), Some(1));
    assert!(text(&r.stderr).contains("--cases must be at least 1"));
    let r = run(&["--cases", "5", "--jobs", "0"], d.path());
    assert_eq!(r.status.code(), Some(1));

    // resume without a checkpoint
    let empty = tempfile::tempdir().expect("tmp");
    let r = run(&["--cases", "10", "--resume"], empty.path());
    assert_eq!(r.status.code(), Some(1));
    assert!(
        text(&r.stderr).contains("no checkpoint"),
        "{}",
        text(&r.stderr)
    );

    // a stopped campaign, then resumes that do not match it
    let c = tempfile::tempdir().expect("tmp");
    let r = run(
        &[
            "--cases",
            "10",
            "--seed",
            "1",
            "--shard",
            "1/2",
            "--stop-after",
            "2",
        ],
        c.path(),
    );
    assert!(r.status.success(), "{}", text(&r.stderr));
    for (args, want) in [
        (
            vec!["--cases", "10", "--seed", "2", "--resume"],
            "--seed 2 differs from the checkpoint's seed 1",
        ),
        (
            vec!["--cases", "11", "--resume"],
            "--cases 11 differs from the checkpoint's cases 10",
        ),
        (
            vec!["--cases", "10", "--shard", "0/2", "--resume"],
            "--shard 0/2 differs from the checkpoint's shard 1/2",
        ),
    ] {
        let r = run(&args, c.path());
        assert_eq!(r.status.code(), Some(1), "{args:?}");
        let e = text(&r.stderr);
        assert!(e.contains("cannot resume") && e.contains(want), "{e}");
    }
    // starting afresh over a campaign is refused, naming it
    let r = run(&["--cases", "10", "--seed", "1"], c.path());
    assert_eq!(r.status.code(), Some(1));
    let e = text(&r.stderr);
    assert!(
        e.contains("already holds a campaign (seed 1, shard 1/2, 2 of 5 cases done)"),
        "{e}"
    );
    // the refusals changed nothing: the campaign still resumes
    let r = run(&["--cases", "10", "--resume"], c.path());
    assert!(r.status.success(), "{}", text(&r.stderr));
    assert_eq!(case_lines(c.path()).len(), 5);
}

#[test]
fn help_documents_the_options_and_hides_the_self_test() {
    let out = ivisnav().args(["fuzz", "--help"]).output().expect("help");
    assert!(out.status.success());
    let h = text(&out.stdout);
    for opt in [
        "--cases",
        "--seed",
        "--shard",
        "--jobs",
        "--out",
        "--resume",
        "--time-limit",
        "--stop-after",
        "--reset-each",
        "--pgo",
    ] {
        assert!(h.contains(opt), "{opt} missing from\n{h}");
    }
    assert!(!h.contains("inject"), "{h}");
}

#[test]
fn fuzz_fp_runs_sharded_blocks() {
    let fp = |args: &[&str]| -> Output {
        ivisnav()
            .arg("fuzz-fp")
            .args(args)
            .output()
            .expect("fuzz-fp")
    };
    let base = ["--vectors", "4000", "--block-size", "1000", "--seed", "3"];
    let all = fp(&[&base[..], &["--jobs", "2"]].concat());
    let so = text(&all.stdout);
    assert!(all.status.success(), "{so}\n{}", text(&all.stderr));
    assert_eq!(summary(&so, "failures"), "0");
    assert_eq!(
        summary(&so, "vectors"),
        "13065 (9065 directed, 4000 random)"
    );
    // the shards' coverage files merge into the whole campaign's: each
    // vector sampled on the 12 unit kinds (adder, multiplier, divider, FMA,
    // four formats of each converter), the directed vectors reaching every
    // operand class on the binary operations
    let (cd, c0, c1) = (
        tempfile::tempdir().expect("tmp"),
        tempfile::tempdir().expect("tmp"),
        tempfile::tempdir().expect("tmp"),
    );
    fn with_out<'a>(base: &[&'a str], d: &'a Path) -> Vec<&'a str> {
        let mut v = base.to_vec();
        v.extend(["--jobs", "2", "--out", d.to_str().expect("utf-8")]);
        v
    }
    assert!(fp(&with_out(&base, cd.path())).status.success());
    let whole = coverage_of(cd.path());
    assert_eq!(whole.samples("fp"), Some(13065 * 12));
    for op in ["add", "mul", "div", "fma"] {
        for class in ivisnav_model::funcov::groups::FP_CLASSES {
            assert!(
                whole.cross_count("fp", "op_x_a", op, class) > Some(0),
                "{op} x {class}"
            );
        }
    }
    assert!(whole.count("fp", "rounding", "tie") > Some(0));
    // the units flush subnormal results to zero: never one out
    assert_eq!(whole.count("fp", "result", "subnormal"), Some(0));
    assert_eq!(whole.group_holes("fp"), vec![]);
    let s0 = fp(&[&with_out(&base, c0.path())[..], &["--shard", "0/2"]].concat());
    let s1 = fp(&[&with_out(&base, c1.path())[..], &["--shard", "1/2"]].concat());
    assert!(s0.status.success() && s1.status.success());
    let mut merged = coverage_of(c0.path());
    merged.merge(&coverage_of(c1.path())).expect("same model");
    assert_eq!(merged.to_json(), whole.to_json());
    assert_eq!(
        summary(&text(&s0.stdout), "vectors"),
        "11065 (9065 directed, 2000 random)"
    );
    assert_eq!(
        summary(&text(&s1.stdout), "vectors"),
        "2000 (0 directed, 2000 random)"
    );
    // a mismatch (the self-test corrupts one expected sum) is reported and saved
    let d = tempfile::tempdir().expect("tmp");
    let inj = ivisnav()
        .args([
            "fuzz-fp",
            "--vectors",
            "1000",
            "--seed",
            "3",
            "--inject-failure",
            "9100",
            "--out",
        ])
        .arg(d.path())
        .output()
        .expect("fuzz-fp");
    let so = text(&inj.stdout);
    assert_eq!(inj.status.code(), Some(3), "{so}");
    assert_eq!(summary(&so, "failures"), "1");
    assert!(so.contains("add vector #9100"), "{so}");
    let saved = std::fs::read_to_string(d.path().join("failures/fp-block-0.txt")).expect("saved");
    assert!(
        saved.contains("add vector #9100") && saved.contains("seed = 3"),
        "{saved}"
    );
    let bad = fp(&["--vectors", "10", "--shard", "2/2"]);
    assert_eq!(bad.status.code(), Some(1));
    assert!(text(&bad.stderr).contains("K must be below M"));
}

#[test]
fn datapath_and_full_tops_agree_case_by_case() {
    let full = tempfile::tempdir().expect("tmp");
    let dp = tempfile::tempdir().expect("tmp");
    let rf = run(&["--cases", "30", "--seed", "23"], full.path());
    let rd = run(
        &["--cases", "30", "--seed", "23", "--top", "datapath"],
        dp.path(),
    );
    assert!(rf.status.success(), "{}", text(&rf.stderr));
    assert!(rd.status.success(), "{}", text(&rd.stderr));
    assert_eq!(summary(&text(&rd.stdout), "top"), "datapath");
    assert_eq!(table(&text(&rf.stdout)), table(&text(&rd.stdout)));
    for (a, b) in case_lines(full.path()).iter().zip(&case_lines(dp.path())) {
        let fa: Vec<&str> = a.split(',').collect();
        let fb: Vec<&str> = b.split(',').collect();
        // same case, verdict, outcome, error, bound and kappa
        for k in [0, 1, 2, 3, 5, 6, 9, 10, 11] {
            assert_eq!(fa[k], fb[k], "{a}\n{b}");
        }
        assert_eq!(fb[4], fa[4].replace("ivisnav_top", "ivisnav_core"));
        // the full top's CYCLES counts the START write's cycle too
        let (ca, cb): (u64, u64) = (fa[7].parse().expect("c"), fb[7].parse().expect("c"));
        assert_eq!(ca, cb + 1, "{a}\n{b}");
    }
    // a campaign does not resume on the other kind of top
    let r = run(&["--cases", "30", "--top", "full", "--resume"], dp.path());
    assert_eq!(r.status.code(), Some(1));
    assert!(text(&r.stderr).contains("--top full differs from the checkpoint's top datapath"));
}
