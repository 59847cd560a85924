//! Builds Verilated models into the cache ahead of their first use
//! (`ivisnav_sim::cache`), several at once.
//!
//! Usage: `cargo run --release -p ivisnav-sim --bin build-models -- [--jobs J] [--traced] [TOP[+trace]...]`
//! With no TOP, every top of `tops::TOPS`; `--traced` builds the traced
//! variants too; `TOP+trace` names one traced variant. Models are built in
//! the order given. A model already fresh in the cache costs a hash of its
//! files; a test that needs a model being built waits on that model's
//! lock instead of building it again. (Run in the background of `.ci/run`
//! it saved no time: docs/design-log.md.)
//! Exit 0 when every model built, 1 otherwise (each failure printed).

use std::process::ExitCode;
use std::sync::atomic::{AtomicUsize, Ordering};
use std::sync::Mutex;

use ivisnav_sim::cache;
use ivisnav_sim::tops::{Top, TOPS};

fn main() -> ExitCode {
    let mut jobs = 1usize;
    let mut traced = false;
    let mut names = Vec::new();
    let mut args = std::env::args().skip(1);
    while let Some(a) = args.next() {
        match a.as_str() {
            "--jobs" => match args.next().and_then(|j| j.parse().ok()).filter(|&j| j > 0) {
                Some(j) => jobs = j,
                None => {
                    eprintln!("build-models: --jobs needs a count of at least 1");
                    return ExitCode::FAILURE;
                }
            },
            "--traced" => traced = true,
            name => names.push(name.to_string()),
        }
    }
    let mut work: Vec<(&'static Top, bool)> = Vec::new();
    if names.is_empty() {
        for t in TOPS {
            work.push((t, false));
            if traced {
                work.push((t, true));
            }
        }
    }
    for n in &names {
        let (name, tr) = match n.strip_suffix("+trace") {
            Some(base) => (base, true),
            None => (n.as_str(), false),
        };
        let Some(t) = Top::find(name) else {
            let all: Vec<&str> = TOPS.iter().map(|t| t.name).collect();
            eprintln!(
                "build-models: unknown top '{name}' (tops: {})",
                all.join(", ")
            );
            return ExitCode::FAILURE;
        };
        work.push((t, tr));
        if traced && !tr {
            work.push((t, true));
        }
    }
    let next = AtomicUsize::new(0);
    let failed = Mutex::new(Vec::new());
    std::thread::scope(|s| {
        for _ in 0..jobs {
            s.spawn(|| loop {
                let i = next.fetch_add(1, Ordering::SeqCst);
                let Some(&(top, tr)) = work.get(i) else {
                    break;
                };
                match cache::ensure(top, tr) {
                    Ok(lib) => println!("build-models: {} ({})", top.name, lib.display()),
                    Err(e) => {
                        eprintln!("build-models: {e}");
                        failed
                            .lock()
                            .unwrap_or_else(|e| e.into_inner())
                            .push(top.name);
                    }
                }
            });
        }
    });
    let failed = failed.into_inner().unwrap_or_else(|e| e.into_inner());
    if failed.is_empty() {
        ExitCode::SUCCESS
    } else {
        ExitCode::FAILURE
    }
}
