//! The errors that stop a campaign ([`CampaignError`]) and the one helper
//! that makes the I/O kind of them ([`io_err`]).

use std::fmt;
use std::path::{Path, PathBuf};

/// Errors of a campaign (all exit 1: [`crate::exit::Exit::Error`]).
#[derive(Debug, thiserror::Error)]
pub enum CampaignError {
    /// Arguments that cannot be run.
    #[error("{0}")]
    Args(String),
    /// `--resume` against a checkpoint of another campaign.
    #[error("cannot resume: {0}")]
    Resume(String),
    /// A file that cannot be read or written.
    #[error("{path}: {msg}")]
    Io {
        /// The file.
        path: PathBuf,
        /// What went wrong.
        msg: String,
    },
    /// A checkpoint file that does not parse.
    #[error("{path}, line {line}: {msg}")]
    Checkpoint {
        /// The file.
        path: PathBuf,
        /// 1-based line (0: the file as a whole).
        line: usize,
        /// What is wrong.
        msg: String,
    },
    /// A line of a campaign's record file that does not parse.
    #[error("{path}, line {line}, column {column} (`{field}`): {msg}")]
    Record {
        /// The file.
        path: PathBuf,
        /// 1-based line.
        line: usize,
        /// 1-based column (field) of the line.
        column: usize,
        /// The column's name.
        field: &'static str,
        /// What is wrong.
        msg: String,
    },
    /// A functional-coverage file or sample that cannot be used.
    #[error("{0}")]
    Coverage(#[from] ivisnav_model::funcov::CoverError),
    /// The RTL cannot be opened, or the harness itself failed.
    #[error("{0}")]
    Harness(String),
}

/// [`CampaignError::Io`] for `path`, with `e` as the message.
pub fn io_err(path: &Path, e: impl fmt::Display) -> CampaignError {
    CampaignError::Io {
        path: path.to_path_buf(),
        msg: e.to_string(),
    }
}
