//! The errors of the functional-coverage library: what is wrong with a
//! model ([`ModelError`]) and everything else that can fail, naming the
//! group, point, bin, file, line and column concerned ([`CoverError`]).

use std::path::PathBuf;

/// What is wrong with a [`Model`](super::Model) (see
/// [`Model::validate`](super::Model::validate)).
#[derive(Debug, Clone, PartialEq, Eq, thiserror::Error)]
pub enum ModelError {
    /// A name is empty; `what` says whose (e.g. "a bin of point `p` of
    /// group `g`").
    #[error("{what} has an empty name")]
    EmptyName {
        /// Whose name is empty.
        what: String,
    },
    /// Two groups of the model have the same name.
    #[error("group `{group}` is defined twice")]
    DuplicateGroup {
        /// The group.
        group: String,
    },
    /// Two items (coverpoints or crosses, which share one namespace) of a
    /// group have the same name.
    #[error("group `{group}`: `{name}` is defined twice (points and crosses share names)")]
    DuplicateItem {
        /// The group.
        group: String,
        /// The repeated name.
        name: String,
    },
    /// A coverpoint has no bins.
    #[error("group `{group}`: point `{point}` has no bins")]
    NoBins {
        /// The group.
        group: String,
        /// The point.
        point: String,
    },
    /// Two bins of a coverpoint have the same name.
    #[error("group `{group}`: point `{point}` has bin `{bin}` twice")]
    DuplicateBin {
        /// The group.
        group: String,
        /// The point.
        point: String,
        /// The repeated bin.
        bin: String,
    },
    /// A cross names a coverpoint its group does not have.
    #[error(
        "group `{group}`: cross `{cross}` names point `{point}`, which the group does not have"
    )]
    UnknownCrossPoint {
        /// The group.
        group: String,
        /// The cross.
        cross: String,
        /// The missing point.
        point: String,
    },
    /// A cross crosses a coverpoint with itself.
    #[error("group `{group}`: cross `{cross}` crosses point `{point}` with itself")]
    SelfCross {
        /// The group.
        group: String,
        /// The cross.
        cross: String,
        /// The point.
        point: String,
    },
    /// An ignored pair of a cross names a bin its coverpoint does not have.
    #[error(
        "group `{group}`: cross `{cross}` ignores bin `{bin}` of point `{point}`, \
         which the point does not have"
    )]
    UnknownIgnoreBin {
        /// The group.
        group: String,
        /// The cross.
        cross: String,
        /// The point the bin should belong to.
        point: String,
        /// The missing bin.
        bin: String,
    },
    /// A cross ignores the same pair twice.
    #[error("group `{group}`: cross `{cross}` ignores `{a} x {b}` twice")]
    DuplicateIgnore {
        /// The group.
        group: String,
        /// The cross.
        cross: String,
        /// The bin of the cross's first point.
        a: String,
        /// The bin of the cross's second point.
        b: String,
    },
}

/// Everything that can fail in the functional-coverage library.
#[derive(Debug, thiserror::Error)]
pub enum CoverError {
    /// The model is inconsistent.
    #[error("invalid coverage model: {0}")]
    Model(#[from] ModelError),
    /// A sample or query names a group the model does not have.
    #[error("no covergroup `{group}`")]
    UnknownGroup {
        /// The name given.
        group: String,
    },
    /// A sample names a coverpoint its group does not have.
    #[error("group `{group}` has no point `{point}`")]
    UnknownPoint {
        /// The group.
        group: String,
        /// The name given.
        point: String,
    },
    /// A sample names a bin its coverpoint does not have.
    #[error("group `{group}`: point `{point}` has no bin `{bin}`")]
    UnknownBin {
        /// The group.
        group: String,
        /// The point.
        point: String,
        /// The name given.
        bin: String,
    },
    /// One sample gives a coverpoint twice.
    #[error("group `{group}`: one sample gives point `{point}` twice")]
    RepeatedPoint {
        /// The group.
        group: String,
        /// The point.
        point: String,
    },
    /// Two coverages to merge have different models.
    #[error("cannot merge coverage of different models: {difference}")]
    ModelMismatch {
        /// The first difference found, in model order.
        difference: String,
    },
    /// A coverage file is not valid JSON, or not of the expected shape.
    #[error("{origin}:{line}:{column}: {message}")]
    Json {
        /// Where the text came from (a path, or a name the caller chose).
        origin: String,
        /// 1-based line (0 when serde_json gives no position).
        line: usize,
        /// 1-based column (0 when serde_json gives no position).
        column: usize,
        /// serde_json's message, without its position.
        message: String,
    },
    /// A JSON file is not a functional-coverage file.
    #[error(
        "{origin}: not a functional-coverage file (\"format\" is {found}, expected \"{expected}\")",
        expected = super::json::FORMAT
    )]
    Format {
        /// Where the text came from.
        origin: String,
        /// The `format` field as found (JSON text), or "missing".
        found: String,
    },
    /// A functional-coverage file of a version this build does not read.
    #[error(
        "{origin}: functional-coverage file version {found}, this build reads version {expected}",
        expected = super::json::VERSION
    )]
    Version {
        /// Where the text came from.
        origin: String,
        /// The `version` field as found (JSON text), or "missing".
        found: String,
    },
    /// A file's model is inconsistent.
    #[error("{origin}: invalid coverage model: {source}")]
    FileModel {
        /// Where the text came from.
        origin: String,
        /// What is wrong.
        source: Box<ModelError>,
    },
    /// A file's counts do not fit its model (a cross's count matrix of the
    /// wrong shape).
    #[error("{origin}: {detail}")]
    Counts {
        /// Where the text came from.
        origin: String,
        /// What does not fit.
        detail: String,
    },
    /// Reading or writing a file failed.
    #[error("{}: {source}", path.display())]
    Io {
        /// The file.
        path: PathBuf,
        /// The error.
        source: std::io::Error,
    },
}
