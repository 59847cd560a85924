//! What the campaigns share (`ivisnav fuzz` through the core, `ivisnav
//! fuzz-fp` through the binary32 units): the slice of a campaign a process
//! runs ([`Shard`]), the errors that stop one ([`CampaignError`]), and the
//! lock around the creation of Verilated models ([`MODEL_LOCK`]).
//!
//! Also the rest of the campaign layer both use: the progress bar on
//! stderr with its `failures: N` message ([`Progress`]), the folder of
//! failure files `DIR/failures/` ([`FailureStore`]), and the checkpoint
//! primitives ([`write_atomic`], the `key = value` reader [`KeyValues`]).
//! What a campaign writes into a failure file or a checkpoint stays with
//! the campaign.
//!
//! The parts: `shard` (the `K/M` slice), `error` (the errors), `progress`
//! (the bar), `failures` (the failure store), `checkpoint` (atomic writes
//! and the reader); the model lock is here.

use std::sync::Mutex;

mod checkpoint;
mod error;
mod failures;
mod progress;
mod shard;

pub use checkpoint::{write_atomic, KeyValues};
pub use error::{io_err, CampaignError};
pub use failures::FailureStore;
pub use progress::{Progress, Unit};
pub use shard::Shard;

/// Serializes the creation of Verilated models (Verilator 5.006 reseeds a
/// process-wide random generator whenever a context is given a seed).
pub static MODEL_LOCK: Mutex<()> = Mutex::new(());
