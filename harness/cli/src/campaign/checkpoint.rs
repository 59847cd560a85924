//! The checkpoint primitives of the campaigns: the atomic write
//! ([`write_atomic`]) and the reader of `key = value` text with
//! line-numbered errors ([`KeyValues`]). Which keys a checkpoint holds is
//! the campaign's (`fuzz/checkpoint.rs`).

use std::collections::BTreeMap;
use std::path::{Path, PathBuf};

use ivisnav_model::csvio;

use super::{io_err, CampaignError};

/// Writes `text` to `path` atomically (a temporary file in the same folder,
/// then a rename), so that readers see the old file or the new one whole.
pub fn write_atomic(path: &Path, text: &str) -> Result<(), CampaignError> {
    csvio::write_atomic(path, text).map_err(|e| io_err(path, e))
}

/// `key = value` lines read from a file, each with its line number.
///
/// Blank lines and lines starting with `#` are skipped; keys and values
/// are trimmed; a key given twice keeps its last value. Errors are
/// [`CampaignError::Checkpoint`] naming the file and the 1-based line (0
/// for the file as a whole).
#[derive(Debug, Clone)]
pub struct KeyValues {
    path: PathBuf,
    values: BTreeMap<String, (usize, String)>,
}

impl KeyValues {
    /// Reads `text`, the contents of `path` (named in errors).
    pub fn parse(path: &Path, text: &str) -> Result<KeyValues, CampaignError> {
        Self::parse_with(path, text, |_, _| Ok(false))
    }

    /// Reads `text` as [`KeyValues::parse`] does, offering each line's key
    /// and value to `claim` first, in file order: `Ok(true)` takes the line
    /// away (a family of keys the caller collects itself), `Ok(false)`
    /// keeps it, and `Err(msg)` is reported at that line.
    pub fn parse_with(
        path: &Path,
        text: &str,
        mut claim: impl FnMut(&str, &str) -> Result<bool, String>,
    ) -> Result<KeyValues, CampaignError> {
        let mut kv = KeyValues {
            path: path.to_path_buf(),
            values: BTreeMap::new(),
        };
        for (i, raw) in text.lines().enumerate() {
            let line = raw.trim();
            if line.is_empty() || line.starts_with('#') {
                continue;
            }
            let (k, v) = line.split_once('=').ok_or_else(|| {
                kv.error(i + 1, format!("expected `key = value`, found `{line}`"))
            })?;
            let (k, v) = (k.trim(), v.trim());
            if !claim(k, v).map_err(|msg| kv.error(i + 1, msg))? {
                kv.values.insert(k.to_string(), (i + 1, v.to_string()));
            }
        }
        Ok(kv)
    }

    /// The value of `key`, parsed: an error if it is missing (line 0) or
    /// does not parse (its line).
    pub fn get<T: std::str::FromStr>(&self, key: &str) -> Result<T, CampaignError> {
        let (line, v) = self
            .values
            .get(key)
            .ok_or_else(|| self.error(0, format!("missing `{key}`")))?;
        v.parse()
            .map_err(|_| self.error(*line, format!("`{key}`: cannot read `{v}`")))
    }

    /// The line of `key` (0 if it is missing).
    pub fn line(&self, key: &str) -> usize {
        self.values.get(key).map_or(0, |(l, _)| *l)
    }

    /// An error at `line` of the file (0: the file as a whole).
    pub fn error(&self, line: usize, msg: String) -> CampaignError {
        CampaignError::Checkpoint {
            path: self.path.clone(),
            line,
            msg,
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn key_values_name_their_lines() {
        let p = Path::new("ck");
        let text = "# head\n\na = 1\n b =  two \nc.x = 3\na = 4\n";
        let kv = KeyValues::parse(p, text).expect("parses");
        assert_eq!(kv.get::<u32>("a").ok(), Some(4));
        assert_eq!(kv.line("a"), 6);
        assert_eq!(kv.get::<String>("b").ok().as_deref(), Some("two"));
        assert_eq!(kv.line("nope"), 0);
        let e = kv.get::<u32>("b").expect_err("not a number");
        assert_eq!(e.to_string(), "ck, line 4: `b`: cannot read `two`");
        let e = kv.get::<u32>("nope").expect_err("missing");
        assert_eq!(e.to_string(), "ck, line 0: missing `nope`");
        let e = KeyValues::parse(p, "a = 1\noops\n").expect_err("no =");
        assert_eq!(
            e.to_string(),
            "ck, line 2: expected `key = value`, found `oops`"
        );
        // claimed lines stay out; a claim's error names its line
        let mut claimed = Vec::new();
        let kv = KeyValues::parse_with(p, text, |k, v| {
            Ok(k.starts_with("c.") && {
                claimed.push((k.to_string(), v.to_string()));
                true
            })
        })
        .expect("parses");
        assert_eq!(claimed, [("c.x".to_string(), "3".to_string())]);
        assert!(kv.get::<String>("c.x").is_err());
        let e = KeyValues::parse_with(p, text, |k, _| {
            if k == "b" {
                Err("no b".into())
            } else {
                Ok(false)
            }
        })
        .expect_err("refused");
        assert_eq!(e.to_string(), "ck, line 4: no b");
    }
}
