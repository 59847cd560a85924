//! The checkpoint of `ivisnav fuzz`: the campaign's identity and progress,
//! written atomically, read back by `--resume`.
//!
//! Only the fields and the outcome counts are here; the atomic write and
//! the `key = value` reader are the campaign layer's ([`crate::campaign`]).

use super::*;

/// The column names of the outcome counts, in report order: the
/// coverage model's outcome bins.
pub(super) use ivisnav_model::funcov::groups::OUTCOMES;

/// The state of a campaign after a prefix of its shard.
#[derive(Debug, Clone, PartialEq)]
pub struct Checkpoint {
    /// Campaign seed.
    pub seed: u64,
    /// The shard.
    pub shard: Shard,
    /// Cases of the whole campaign.
    pub cases: u64,
    /// The kind of top.
    pub top: TopKind,
    /// Positions of the shard done (cases `shard.index(0..done)`).
    pub done: u64,
    /// Failing cases among them.
    pub failures: u64,
    /// Cases that ran on the RTL.
    pub solves: u64,
    /// Largest error / bound among the solved cases.
    pub worst_ratio: f64,
    /// Length of `cases.csv` covering exactly the `done` cases.
    pub cases_csv_bytes: u64,
    /// Wall seconds spent so far, over all runs.
    pub elapsed_s: f64,
    /// Counts per (family, outcome or "failed").
    pub counts: BTreeMap<(String, String), u64>,
}

impl Checkpoint {
    pub(super) fn new(id: Ident) -> Checkpoint {
        Checkpoint {
            seed: id.seed,
            shard: id.shard,
            cases: id.cases,
            top: id.top,
            done: 0,
            failures: 0,
            solves: 0,
            worst_ratio: 0.0,
            cases_csv_bytes: 0,
            elapsed_s: 0.0,
            counts: BTreeMap::new(),
        }
    }

    pub(super) fn add(&mut self, r: &CaseRecord) {
        self.done += 1;
        if r.cycles.is_some() || matches!(r.verdict, Err(CaseFailure::Rtl(_))) {
            self.solves += 1;
        }
        let outcome = match &r.verdict {
            Ok(o) => {
                if let Outcome::Solved { error, bound, .. } = o {
                    self.worst_ratio = self.worst_ratio.max(error / bound);
                }
                o.name()
            }
            Err(_) => {
                self.failures += 1;
                "failed"
            }
        };
        *self
            .counts
            .entry((r.spec.family.name().to_string(), outcome.to_string()))
            .or_insert(0) += 1;
    }

    /// The file's text.
    pub fn to_text(&self) -> String {
        let mut t = String::from(
            "# ivisnav fuzz checkpoint (written atomically; `ivisnav fuzz --resume` continues from it)\n",
        );
        t += "format = 1\n";
        t += &format!("seed = {}\n", self.seed);
        t += &format!("shard = {}\n", self.shard);
        t += &format!("cases = {}\n", self.cases);
        t += &format!("top = {}\n", self.top.name());
        t += &format!("done = {}\n", self.done);
        t += &format!("failures = {}\n", self.failures);
        t += &format!("solves = {}\n", self.solves);
        t += &format!("worst_ratio = {}\n", csvio::fmt_f64(self.worst_ratio));
        t += &format!("cases_csv_bytes = {}\n", self.cases_csv_bytes);
        t += &format!("elapsed_s = {:.3}\n", self.elapsed_s);
        for ((f, o), n) in &self.counts {
            t += &format!("count.{f}.{o} = {n}\n");
        }
        t
    }

    /// Parses [`Checkpoint::to_text`]; `path` names the file in errors.
    pub fn parse(path: &Path, text: &str) -> Result<Checkpoint, FuzzError> {
        let mut counts = BTreeMap::new();
        let kv = KeyValues::parse_with(path, text, |k, v| {
            let Some(rest) = k.strip_prefix("count.") else {
                return Ok(false);
            };
            let (f, o) = rest
                .split_once('.')
                .ok_or_else(|| format!("bad count key `{k}`"))?;
            let n: u64 = v
                .parse()
                .map_err(|_| format!("`{k}`: not a count: `{v}`"))?;
            counts.insert((f.to_string(), o.to_string()), n);
            Ok(true)
        })?;
        let format: u32 = kv.get("format")?;
        if format != 1 {
            return Err(kv.error(0, format!("format {format} (this ivisnav writes 1)")));
        }
        let shard_text: String = kv.get("shard")?;
        let shard = Shard::parse(&shard_text)
            .map_err(|e| kv.error(kv.line("shard"), format!("bad shard: {e}")))?;
        let top_text: String = kv.get("top")?;
        let top = TopKind::from_name(&top_text).ok_or_else(|| {
            kv.error(
                kv.line("top"),
                format!("unknown top `{top_text}` (full or datapath)"),
            )
        })?;
        let cp = Checkpoint {
            top,
            seed: kv.get("seed")?,
            shard,
            cases: kv.get("cases")?,
            done: kv.get("done")?,
            failures: kv.get("failures")?,
            solves: kv.get("solves")?,
            worst_ratio: kv.get("worst_ratio")?,
            cases_csv_bytes: kv.get("cases_csv_bytes")?,
            elapsed_s: kv.get("elapsed_s")?,
            counts,
        };
        if cp.done > cp.shard.len(cp.cases) {
            return Err(kv.error(
                0,
                format!(
                    "done = {} but shard {} of {} cases has only {}",
                    cp.done,
                    cp.shard,
                    cp.cases,
                    cp.shard.len(cp.cases)
                ),
            ));
        }
        Ok(cp)
    }
}
