//! Reports: consistency statistics, bench-top figures, and a data set run
//! through a core.

pub mod bench;
pub mod evaluate;
pub mod stats;
