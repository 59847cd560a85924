//! The failure files of `ivisnav fuzz`: a failing case's problem CSV, its
//! waveform and its description, each written atomically as it fails.
//!
//! What goes in them is here; the folder and the atomic writes are the
//! campaign layer's [`FailureStore`].

use super::*;

/// What `ivisnav solve` prints for a run: status and x.
pub(super) fn solve_view(s: &Scaled, out: &CoreOutput) -> (String, [String; 6]) {
    let status = out.flags.status();
    if out.flags.no_answer() || out.flags.overflow {
        return (
            status.into(),
            std::array::from_fn(|_| csvio::fmt_f64(f64::NAN)),
        );
    }
    let (x, _) = quantize::unscale(s, out);
    (status.into(), std::array::from_fn(|j| csvio::fmt_f64(x[j])))
}

/// Campaign identity, for the failure files and messages.
#[derive(Debug, Clone, Copy)]
pub(super) struct Ident {
    pub(super) seed: u64,
    pub(super) shard: Shard,
    pub(super) cases: u64,
    pub(super) top: TopKind,
}

/// Saves a failing case under `dir/failures/`: CSV, FST, then the `.txt`.
/// Returns the `.txt` path.
pub(super) fn save_failure(
    dir: &Path,
    id: Ident,
    rec: &CaseRecord,
    ev: &Evidence,
    inject: Option<u64>,
) -> Result<PathBuf, FuzzError> {
    let store = FailureStore::open(dir)?;
    let stem = format!("case-{}", rec.spec.index);
    let csv = store.write(&format!("{stem}.csv"), &ev.csv)?;
    // the waveform: the same case on a fresh model with tracing
    let fst_name = format!("{stem}.fst");
    let fst = store.path(&fst_name);
    let mut replay = String::from("not replayed (the driver refused the problem)");
    if let Some(s) = &ev.scaled {
        match open_rtl(
            rec.kind,
            rec.spec.build_n,
            Some(store.staging(&fst_name)),
            false,
        ) {
            Ok(mut core) => {
                let r = run_rtl(&mut core, s);
                core.close_waves();
                drop(core);
                replay = match r {
                    Ok(r) => {
                        let same = Some(digest(&r.out, r.cycles)) == rec.digest;
                        format!(
                            "digest {:016x}: {}",
                            digest(&r.out, r.cycles),
                            if same {
                                "the same image as in the campaign"
                            } else {
                                "DIFFERENT from the campaign's (history-dependent?)"
                            }
                        )
                    }
                    Err(e) => format!("RTL error again: {e}"),
                };
                store.commit(&fst_name)?;
            }
            Err(e) => replay = format!("no waveform: {e}"),
        }
    }
    let mut t = String::new();
    let mut kv = |k: &str, v: &dyn fmt::Display| t.push_str(&format!("{k} = {v}\n"));
    kv("campaign_seed", &id.seed);
    kv("cases", &id.cases);
    kv("shard", &id.shard);
    kv("case_index", &rec.spec.index);
    kv("case_seed", &rec.spec.seed);
    kv("family", &rec.spec.family);
    kv("top", &rec.kind.top(rec.spec.build_n));
    kv("rows", &rec.rows);
    kv(
        "failure",
        &rec.verdict.as_ref().err().map_or("none", |f| f.kind()),
    );
    kv(
        "detail",
        &rec.verdict
            .as_ref()
            .err()
            .map(|f| f.to_string())
            .unwrap_or_default(),
    );
    if inject == Some(rec.spec.index) {
        kv(
            "injected",
            &"yes: --inject-failure flipped bit 0 of the model's x[0] (self-test)",
        );
    }
    if let (Some(s), Some(r)) = (&ev.scaled, &ev.rtl) {
        let (status, x) = solve_view(s, &r.out);
        kv("rtl_status", &status);
        kv("rtl_x", &x.join(","));
        kv("rtl_cycles", &r.cycles);
        kv("rtl_digest", &format!("{:016x}", digest(&r.out, r.cycles)));
    }
    if let (Some(s), Some(w)) = (&ev.scaled, &ev.want) {
        let (status, x) = solve_view(s, w);
        kv("model_status", &status);
        kv("model_x", &x.join(","));
    }
    kv("replay_on_fresh_model", &replay);
    kv("csv", &csv.display());
    kv("fst", &fst.display());
    kv(
        "replay",
        &format!("ivisnav solve --no-fallback --input {}", csv.display()),
    );
    kv(
        "rerun",
        &format!(
            "ivisnav fuzz --cases {} --seed {} --top {} --only {} --out <DIR>",
            id.cases,
            id.seed,
            rec.kind.name(),
            rec.spec.index
        ),
    );
    let head = "# ivisnav fuzz: a failing case (csv: the problem, replayable; fst: its waveform)\n";
    store.write(&format!("{stem}.txt"), &format!("{head}{t}"))
}
