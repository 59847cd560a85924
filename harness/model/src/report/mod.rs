//! Reports: consistency statistics, bench-top figures, a data set run
//! through a core, and functional coverage (covergroups, goals, closure).

pub mod bench;
pub mod evaluate;
pub mod funcov;
pub mod stats;
