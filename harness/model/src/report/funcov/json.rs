//! The functional-coverage file: one JSON object holding the whole model
//! and its counts, so a file alone can be merged or reported
//! ([`Coverage::to_json`], [`Coverage::from_json`]), and its atomic file
//! writes ([`Coverage::write`], [`Coverage::read`]).
//!
//! The object (every field required, no others allowed):
//!
//! ```text
//! { "format": "ivisnav-funcov", "version": 1, "name": <model name>,
//!   "groups": [ { "name": ..., "samples": <u64>,
//!     "points": [ { "name": ..., "bins": [ { "name": ..., "goal": <u64>, "count": <u64> } ] } ],
//!     "crosses": [ { "name": ..., "a": <point>, "b": <point>, "goal": <u64>,
//!       "ignore": [ { "a": <bin of a>, "b": <bin of b>, "reason": ... } ],
//!       "counts": [ [ <u64>, ... one per bin of b ], ... one row per bin of a ] } ] } ] }
//! ```
//!
//! Cross counts include the ignored pairs.

use std::io::Write as _;
use std::path::Path;
use std::sync::atomic::{AtomicU64, Ordering};

use serde::{Deserialize, Serialize};

use super::{Bin, CoverError, Coverage, Covergroup, Coverpoint, Cross, Ignore, Model};

/// The `format` field of every functional-coverage file.
pub const FORMAT: &str = "ivisnav-funcov";
/// The `version` field this build writes and reads.
pub const VERSION: u64 = 1;

#[derive(Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
struct FileV1 {
    format: String,
    version: u64,
    name: String,
    groups: Vec<GroupV1>,
}

#[derive(Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
struct GroupV1 {
    name: String,
    samples: u64,
    points: Vec<PointV1>,
    crosses: Vec<CrossV1>,
}

#[derive(Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
struct PointV1 {
    name: String,
    bins: Vec<BinV1>,
}

#[derive(Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
struct BinV1 {
    name: String,
    goal: u64,
    count: u64,
}

#[derive(Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
struct CrossV1 {
    name: String,
    a: String,
    b: String,
    goal: u64,
    ignore: Vec<IgnoreV1>,
    counts: Vec<Vec<u64>>,
}

#[derive(Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
struct IgnoreV1 {
    a: String,
    b: String,
    reason: String,
}

impl Coverage {
    /// The model and counts as pretty-printed JSON (see the module doc of
    /// `json.rs`), ending in a newline.
    pub fn to_json(&self) -> String {
        let file = self.to_file();
        match serde_json::to_string_pretty(&file) {
            Ok(mut s) => {
                s.push('\n');
                s
            }
            // Strings, integers and sequences of them, no maps: serde_json
            // has nothing that can fail.
            Err(e) => unreachable!("serializing functional coverage: {e}"),
        }
    }

    /// Reads a coverage from JSON text; `origin` (a path, or any name)
    /// prefixes every error. Malformed JSON, a missing or extra field or a
    /// wrong type is [`CoverError::Json`] with serde_json's line and
    /// column; a JSON object that is not a functional-coverage file is
    /// [`CoverError::Format`], one of another version
    /// [`CoverError::Version`]; an inconsistent model
    /// [`CoverError::FileModel`]; cross counts of the wrong shape
    /// [`CoverError::Counts`].
    pub fn from_json(text: &str, origin: &str) -> Result<Coverage, CoverError> {
        let json_error = |e: serde_json::Error| {
            let full = e.to_string();
            let suffix = format!(" at line {} column {}", e.line(), e.column());
            CoverError::Json {
                origin: origin.to_string(),
                line: e.line(),
                column: e.column(),
                message: full.strip_suffix(&suffix).unwrap_or(&full).to_string(),
            }
        };
        // Syntax first, then what kind of file it is, then its shape.
        let value: serde_json::Value = serde_json::from_str(text).map_err(json_error)?;
        let field = |name: &str| match value.get(name) {
            Some(v) => v.to_string(),
            None => "missing".to_string(),
        };
        if value.get("format").and_then(|v| v.as_str()) != Some(FORMAT) {
            return Err(CoverError::Format {
                origin: origin.to_string(),
                found: field("format"),
            });
        }
        if value.get("version").and_then(|v| v.as_u64()) != Some(VERSION) {
            return Err(CoverError::Version {
                origin: origin.to_string(),
                found: field("version"),
            });
        }
        let file: FileV1 = serde_json::from_str(text).map_err(json_error)?;
        Coverage::from_file(file, origin)
    }

    /// Reads a coverage file ([`Coverage::from_json`], with the path as
    /// origin). A read error is [`CoverError::Io`] naming the path.
    pub fn read(path: &Path) -> Result<Coverage, CoverError> {
        let text = std::fs::read_to_string(path).map_err(|source| CoverError::Io {
            path: path.to_path_buf(),
            source,
        })?;
        Coverage::from_json(&text, &path.display().to_string())
    }

    /// Writes [`Coverage::to_json`] to `path` atomically: a temporary file
    /// in the same directory, flushed to disk, then renamed over `path`; on
    /// error the temporary file is removed and `path` is untouched.
    pub fn write(&self, path: &Path) -> Result<(), CoverError> {
        write_atomic(path, self.to_json().as_bytes())
    }

    /// The file structure of this coverage.
    fn to_file(&self) -> FileV1 {
        let groups = self
            .model
            .groups
            .iter()
            .zip(&self.counts)
            .map(|(g, counts)| GroupV1 {
                name: g.name.clone(),
                samples: counts.samples,
                points: g
                    .points
                    .iter()
                    .zip(&counts.points)
                    .map(|(p, pc)| PointV1 {
                        name: p.name.clone(),
                        bins: p
                            .bins
                            .iter()
                            .zip(pc)
                            .map(|(b, &count)| BinV1 {
                                name: b.name.clone(),
                                goal: b.goal,
                                count,
                            })
                            .collect(),
                    })
                    .collect(),
                crosses: g
                    .crosses
                    .iter()
                    .zip(&counts.crosses)
                    .map(|(c, cc)| {
                        let cols = g.point_named(&c.b).map_or(1, |p| p.bins.len().max(1));
                        CrossV1 {
                            name: c.name.clone(),
                            a: c.a.clone(),
                            b: c.b.clone(),
                            goal: c.goal,
                            ignore: c
                                .ignore
                                .iter()
                                .map(|i| IgnoreV1 {
                                    a: i.a.clone(),
                                    b: i.b.clone(),
                                    reason: i.reason.clone(),
                                })
                                .collect(),
                            counts: cc.chunks(cols).map(<[u64]>::to_vec).collect(),
                        }
                    })
                    .collect(),
            })
            .collect();
        FileV1 {
            format: FORMAT.to_string(),
            version: VERSION,
            name: self.model.name.clone(),
            groups,
        }
    }

    /// The coverage a parsed file describes: its model, validated, and its
    /// counts, checked against the model's shape.
    fn from_file(file: FileV1, origin: &str) -> Result<Coverage, CoverError> {
        let model = Model {
            name: file.name,
            groups: file
                .groups
                .iter()
                .map(|g| Covergroup {
                    name: g.name.clone(),
                    points: g
                        .points
                        .iter()
                        .map(|p| Coverpoint {
                            name: p.name.clone(),
                            bins: p
                                .bins
                                .iter()
                                .map(|b| Bin {
                                    name: b.name.clone(),
                                    goal: b.goal,
                                })
                                .collect(),
                        })
                        .collect(),
                    crosses: g
                        .crosses
                        .iter()
                        .map(|c| Cross {
                            name: c.name.clone(),
                            a: c.a.clone(),
                            b: c.b.clone(),
                            goal: c.goal,
                            ignore: c
                                .ignore
                                .iter()
                                .map(|i| Ignore {
                                    a: i.a.clone(),
                                    b: i.b.clone(),
                                    reason: i.reason.clone(),
                                })
                                .collect(),
                        })
                        .collect(),
                })
                .collect(),
        };
        model.validate().map_err(|source| CoverError::FileModel {
            origin: origin.to_string(),
            source: Box::new(source),
        })?;
        let mut cov = Coverage::new(model)?;
        for ((g, counts), index) in file.groups.iter().zip(&mut cov.counts).zip(&cov.index) {
            counts.samples = g.samples;
            for (p, pc) in g.points.iter().zip(&mut counts.points) {
                for (b, n) in p.bins.iter().zip(pc.iter_mut()) {
                    *n = b.count;
                }
            }
            for ((c, cc), x) in g.crosses.iter().zip(&mut counts.crosses).zip(&index.axes) {
                let rows = cc.len() / x.cols.max(1);
                let shape_ok =
                    c.counts.len() == rows && c.counts.iter().all(|row| row.len() == x.cols);
                if !shape_ok {
                    let found: Vec<String> =
                        c.counts.iter().map(|row| row.len().to_string()).collect();
                    return Err(CoverError::Counts {
                        origin: origin.to_string(),
                        detail: format!(
                            "group `{}`, cross `{}`: counts must be {rows} rows of {} \
                             (the bins of `{}` by the bins of `{}`), found {} rows of [{}]",
                            g.name,
                            c.name,
                            x.cols,
                            c.a,
                            c.b,
                            c.counts.len(),
                            found.join(", ")
                        ),
                    });
                }
                for (n, &v) in cc.iter_mut().zip(c.counts.iter().flatten()) {
                    *n = v;
                }
            }
        }
        Ok(cov)
    }
}

/// Tells temporary files of one process apart.
static TEMP_SEQ: AtomicU64 = AtomicU64::new(0);

/// Writes `bytes` to `path` through a new temporary file in the same
/// directory and a rename.
fn write_atomic(path: &Path, bytes: &[u8]) -> Result<(), CoverError> {
    let io = |path: &Path| {
        let path = path.to_path_buf();
        move |source| CoverError::Io { path, source }
    };
    let Some(file_name) = path.file_name() else {
        return Err(CoverError::Io {
            path: path.to_path_buf(),
            source: std::io::Error::new(std::io::ErrorKind::InvalidInput, "not a file path"),
        });
    };
    let dir = match path.parent() {
        Some(d) if !d.as_os_str().is_empty() => d,
        _ => Path::new("."),
    };
    let tmp = dir.join(format!(
        ".{}.{}-{}.tmp",
        file_name.to_string_lossy(),
        std::process::id(),
        TEMP_SEQ.fetch_add(1, Ordering::Relaxed)
    ));
    let mut f = std::fs::OpenOptions::new()
        .write(true)
        .create_new(true)
        .open(&tmp)
        .map_err(io(&tmp))?;
    let written = f
        .write_all(bytes)
        .and_then(|()| f.sync_all())
        .map_err(io(&tmp))
        .and_then(|()| std::fs::rename(&tmp, path).map_err(io(path)));
    drop(f);
    if written.is_err() {
        let _ = std::fs::remove_file(&tmp);
    }
    written
}
