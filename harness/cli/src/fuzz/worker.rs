//! One job of `ivisnav fuzz`: its loop (take the next cases, run them on
//! its cores, N = 6 and 8, back to back in batches or one at a time,
//! save a failure's evidence, report each record to the campaign), and
//! the clock of its runs through the RTL with the summary line it gives.

use super::*;

/// What the workers spent in the RTL: runs, and their wall-clock time
/// summed over the jobs (the image writes, the runs and the result reads).
#[derive(Default)]
pub(super) struct RtlClock {
    runs: AtomicU64,
    nanos: AtomicU64,
}

pub(super) enum Msg {
    Done(u64, CaseRecord),
    Saved(u64, PathBuf),
    Fatal(FuzzError),
}

#[allow(clippy::too_many_arguments)]
pub(super) fn worker(
    id: Ident,
    dir: &Path,
    progs: Programs,
    inject: Option<u64>,
    first_failure: bool,
    back_to_back: bool,
    pgo: bool,
    end: u64,
    next: &AtomicU64,
    stop: &AtomicBool,
    clock: &RtlClock,
    tx: mpsc::Sender<Msg>,
) {
    let mut cores: [Option<RtlCore>; 2] = [None, None];
    // back to back, the cases go in batches through Estimator::run_images
    let take = if back_to_back { BATCH } else { 1 };
    loop {
        if stop.load(Ordering::SeqCst) {
            return;
        }
        let pos0 = next.fetch_add(take, Ordering::SeqCst);
        if pos0 >= end {
            return;
        }
        let all: Vec<(u64, CaseSpec)> = (pos0..(pos0 + take).min(end))
            .map(|pos| (pos, CaseSpec::new(id.seed, id.shard.index(pos))))
            .collect();
        for (slot, core_slot) in cores.iter_mut().enumerate() {
            let group: Vec<&(u64, CaseSpec)> = all
                .iter()
                .filter(|(_, s)| usize::from(s.build_n == 8) == slot)
                .collect();
            let Some((_, first)) = group.first() else {
                continue;
            };
            if core_slot.is_none() {
                match open_rtl(id.top, first.build_n, None, pgo) {
                    Ok(mut c) => {
                        c.back_to_back = back_to_back;
                        *core_slot = Some(c)
                    }
                    Err(e) => {
                        let _ = tx.send(Msg::Fatal(FuzzError::Harness(e)));
                        return;
                    }
                }
            }
            let Some(core) = core_slot.as_mut() else {
                return;
            };
            let specs: Vec<CaseSpec> = group.iter().map(|(_, s)| s.clone()).collect();
            let results = if back_to_back {
                run_batch(core, &specs, progs, inject)
            } else {
                run_case(core, &specs[0], progs, inject).map(|r| vec![r])
            };
            let spent = core.take_rtl_time();
            clock.runs.fetch_add(spent.runs, Ordering::SeqCst);
            clock.nanos.fetch_add(spent.nanos, Ordering::SeqCst);
            let results = match results {
                Ok(r) => r,
                Err(e) => {
                    let _ = tx.send(Msg::Fatal(FuzzError::Harness(format!(
                        "case {}: {e}",
                        first.index
                    ))));
                    return;
                }
            };
            if results
                .iter()
                .any(|(rec, _)| matches!(rec.verdict, Err(CaseFailure::Rtl(_))))
            {
                // the bus or the model is in an unknown state: a fresh one next
                *core_slot = None;
            }
            for ((pos, spec), (rec, ev)) in group.into_iter().zip(results) {
                if first_failure && rec.verdict.is_err() {
                    stop.store(true, Ordering::SeqCst);
                    let _ = tx.send(Msg::Done(*pos, rec));
                    return;
                }
                if let Some(ev) = ev {
                    match save_failure(dir, id, &rec, &ev, inject) {
                        Ok(p) => {
                            let _ = tx.send(Msg::Saved(spec.index, p));
                        }
                        Err(e) => {
                            let _ = tx.send(Msg::Fatal(e));
                            return;
                        }
                    }
                }
                if tx.send(Msg::Done(*pos, rec)).is_err() {
                    return;
                }
            }
        }
    }
}

/// The line after `solves/s`: the rate of the runs through the RTL alone,
/// per job, and the share of the jobs' time they took (the rest is the
/// cases' generation, float64 reference, CSV round trip and checks).
pub(super) fn print_rtl_share(clock: &RtlClock, wall: f64, jobs: usize) {
    let runs = clock.runs.load(Ordering::SeqCst);
    let secs = clock.nanos.load(Ordering::SeqCst) as f64 * 1e-9;
    if runs == 0 || secs <= 0.0 {
        return;
    }
    let share = if wall > 0.0 {
        100.0 * secs / (wall * jobs as f64)
    } else {
        0.0
    };
    println!(
        "rtl: {:.1} solves/s per job in the runs through the RTL ({runs} runs, {secs:.2} s, {share:.0} % of the jobs' time)",
        runs as f64 / secs
    );
}
