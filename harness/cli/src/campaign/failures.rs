//! The failure store of a campaign ([`FailureStore`]): the folder
//! `DIR/failures/`, created when the first failure is saved, and its files,
//! each written atomically (a temporary file in the same folder, then a
//! rename), so that a killed campaign leaves no half-written failure.

use std::path::{Path, PathBuf};

use super::{io_err, write_atomic, CampaignError};

/// The folder `DIR/failures/` of a campaign writing under `DIR`.
#[derive(Debug, Clone)]
pub struct FailureStore {
    dir: PathBuf,
}

impl FailureStore {
    /// The name of the folder under `DIR`.
    pub const FOLDER: &'static str = "failures";

    /// `out/failures`, whether or not it exists.
    pub fn dir_in(out: &Path) -> PathBuf {
        out.join(Self::FOLDER)
    }

    /// The store under `out`, creating `out/failures` (and `out`) if need
    /// be: call it when there is a failure to save.
    pub fn open(out: &Path) -> Result<FailureStore, CampaignError> {
        let dir = Self::dir_in(out);
        std::fs::create_dir_all(&dir).map_err(|e| io_err(&dir, e))?;
        Ok(FailureStore { dir })
    }

    /// The folder.
    pub fn dir(&self) -> &Path {
        &self.dir
    }

    /// The path of the file `name` in the store.
    pub fn path(&self, name: &str) -> PathBuf {
        self.dir.join(name)
    }

    /// Writes `text` to the file `name` atomically; returns its path.
    pub fn write(&self, name: &str, text: &str) -> Result<PathBuf, CampaignError> {
        let path = self.path(name);
        write_atomic(&path, text)?;
        Ok(path)
    }

    /// The temporary path (`.<name>.tmp-<pid>`, in the same folder) where
    /// another writer (e.g. a waveform trace) writes the file `name`
    /// before [`FailureStore::commit`] renames it into place.
    pub fn staging(&self, name: &str) -> PathBuf {
        self.dir.join(format!(".{name}.tmp-{}", std::process::id()))
    }

    /// Renames [`FailureStore::staging`]`(name)` to the file `name`;
    /// returns its path.
    pub fn commit(&self, name: &str) -> Result<PathBuf, CampaignError> {
        let path = self.path(name);
        std::fs::rename(self.staging(name), &path).map_err(|e| io_err(&path, e))?;
        Ok(path)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn failures_are_created_on_demand_and_written_whole() {
        let out = tempfile::tempdir().expect("tmp");
        let root = out.path().join("campaign");
        assert_eq!(FailureStore::dir_in(&root), root.join("failures"));
        assert!(!root.exists());
        let store = FailureStore::open(&root).expect("opens");
        assert_eq!(store.dir(), root.join("failures"));
        let p = store.write("case-3.txt", "a = 1\n").expect("writes");
        assert_eq!(p, root.join("failures/case-3.txt"));
        assert_eq!(std::fs::read_to_string(&p).expect("reads"), "a = 1\n");
        let staged = store.staging("case-3.fst");
        assert_eq!(staged.parent(), Some(store.dir()));
        std::fs::write(&staged, "trace").expect("stages");
        let fst = store.commit("case-3.fst").expect("commits");
        assert_eq!(std::fs::read_to_string(fst).expect("reads"), "trace");
        let mut names: Vec<String> = std::fs::read_dir(store.dir())
            .expect("lists")
            .flatten()
            .map(|e| e.file_name().to_string_lossy().into_owned())
            .collect();
        names.sort();
        assert_eq!(names, ["case-3.fst", "case-3.txt"]);
    }
}
