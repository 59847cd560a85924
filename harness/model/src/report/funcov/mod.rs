//! Functional coverage: covergroups of coverpoints with goal bins, crosses
//! of two points, sampling, closure, merging, a JSON file format and a text
//! report. Generic: it knows nothing of the rest of the crate, except
//! [`groups`], the project's covergroups.
//!
//! A [`Model`] names [`Covergroup`]s; a group has [`Coverpoint`]s, each with
//! [`Bin`]s, and [`Cross`]es of two of its points. A bin's goal is the
//! number of hits that closes it; goal 0 makes it informational. Every
//! pair of bins of a cross is a cross bin with the cross's goal, except the
//! [`Ignore`]d pairs (unreachable or illegal combinations), which are
//! counted but never goals, and the pairs with an informational bin, which
//! are informational. A [`Coverage`] is a validated model and its
//! counts: [`Coverage::sample`] records one sample of a group,
//! [`Coverage::summary`], [`Coverage::holes`] and [`Coverage::is_closed`]
//! say how far it is from closure, [`Coverage::merge`] adds the counts of
//! another run of the same model, and [`Coverage::to_json`] /
//! [`Coverage::from_json`] (files: [`Coverage::write`], [`Coverage::read`])
//! keep model and counts together, so one file alone can be merged or
//! reported. Everything is reported in model order. Counts saturate at
//! `u64::MAX`.
//!
//! ```
//! use ivisnav_model::funcov::{Coverage, Covergroup, Coverpoint, Cross, Model};
//!
//! let model = Model::new("demo").group(
//!     Covergroup::new("solve")
//!         .point(Coverpoint::new("beacons").bins(["6", "7"], 1))
//!         .point(Coverpoint::new("mode").bin("a", 1).bin("b", 0))
//!         .cross(Cross::new("bxm", "beacons", "mode", 1).ignore("7", "b", "no such case")),
//! );
//! let mut cov = Coverage::new(model)?;
//! cov.sample("solve", &[("beacons", "6"), ("mode", "a")])?;
//! assert_eq!(cov.count("solve", "beacons", "6"), Some(1));
//! assert_eq!(cov.cross_count("solve", "bxm", "6", "a"), Some(1));
//! assert!(!cov.is_closed()); // beacons 7 and the pair 7 x a are holes (6 x b
//!                             // is informational, as mode b is)
//! # Ok::<(), ivisnav_model::funcov::CoverError>(())
//! ```
//!
//! The parts:
//! - `model.rs`: the model types, their builders and [`Model::validate`];
//! - `error.rs`: [`ModelError`] and [`CoverError`];
//! - this file: [`Coverage`], its name index, sampling, queries and merge;
//! - `results.rs`: [`Summary`], [`Hole`], [`Grid`] and the queries that make
//!   them;
//! - `text.rs`: [`Coverage::report_text`];
//! - `json.rs`: the file format and atomic file writes;
//! - [`bins`]: binning helpers (decades);
//! - [`groups`]: the project's covergroups (problem space, binary32
//!   operands) and how a case or an operation is binned; [`bus`]: the
//!   AXI4-Lite group and how a transaction is binned;
//! - `tests.rs`: the unit tests.

pub mod bins;
pub mod bus;
mod error;
pub mod groups;
mod json;
mod model;
mod results;
mod text;

pub use error::{CoverError, ModelError};
pub use json::{FORMAT, VERSION};
pub use model::{Bin, Covergroup, Coverpoint, Cross, Ignore, Model};
pub use results::{Grid, Hole, HoleItem, Summary};

use std::collections::BTreeMap;

/// A validated [`Model`] and its counts.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct Coverage {
    model: Model,
    /// Group name to index in `model.groups`.
    group_index: BTreeMap<String, usize>,
    /// Per group: its names and cross layout.
    index: Vec<GroupIndex>,
    /// Per group: its counts.
    counts: Vec<Counts>,
}

/// The names and cross layout of one group, built from the model.
#[derive(Debug, Clone, PartialEq, Eq)]
struct GroupIndex {
    /// Point name to index.
    points: BTreeMap<String, usize>,
    /// Per point: bin name to index.
    bins: Vec<BTreeMap<String, usize>>,
    /// Cross name to index.
    crosses: BTreeMap<String, usize>,
    /// Per cross: its layout.
    axes: Vec<Axes>,
}

/// The layout of one cross: its two points and the ignored cells of its
/// row-major count matrix.
#[derive(Debug, Clone, PartialEq, Eq)]
struct Axes {
    /// Index of the first point (rows).
    a: usize,
    /// Index of the second point (columns).
    b: usize,
    /// Bins of the second point (the row length).
    cols: usize,
    /// Per cell, row-major: ignored.
    ignored: Vec<bool>,
}

/// The counts of one group.
#[derive(Debug, Clone, PartialEq, Eq)]
struct Counts {
    /// Samples of the group.
    samples: u64,
    /// Per point, per bin.
    points: Vec<Vec<u64>>,
    /// Per cross, row-major (`a` bin times the bins of `b`, plus `b` bin).
    crosses: Vec<Vec<u64>>,
}

impl Coverage {
    /// Validates `model` ([`Model::validate`]) and starts with every count
    /// at zero.
    pub fn new(model: Model) -> Result<Coverage, CoverError> {
        model.validate()?;
        let mut group_index = BTreeMap::new();
        let mut index = Vec::with_capacity(model.groups.len());
        let mut counts = Vec::with_capacity(model.groups.len());
        for (k, g) in model.groups.iter().enumerate() {
            group_index.insert(g.name.clone(), k);
            let points: BTreeMap<String, usize> = g
                .points
                .iter()
                .enumerate()
                .map(|(i, p)| (p.name.clone(), i))
                .collect();
            let bins: Vec<BTreeMap<String, usize>> = g
                .points
                .iter()
                .map(|p| {
                    p.bins
                        .iter()
                        .enumerate()
                        .map(|(i, b)| (b.name.clone(), i))
                        .collect()
                })
                .collect();
            let mut axes = Vec::with_capacity(g.crosses.len());
            for c in &g.crosses {
                // validate() checked that both points and every ignored bin exist.
                let (Some(&a), Some(&b)) = (points.get(&c.a), points.get(&c.b)) else {
                    continue;
                };
                let (rows, cols) = (g.points[a].bins.len(), g.points[b].bins.len());
                let mut ignored = vec![false; rows * cols];
                for i in &c.ignore {
                    if let (Some(r), Some(s)) = (bins[a].get(&i.a), bins[b].get(&i.b)) {
                        ignored[r * cols + s] = true;
                    }
                }
                axes.push(Axes {
                    a,
                    b,
                    cols,
                    ignored,
                });
            }
            counts.push(Counts {
                samples: 0,
                points: g.points.iter().map(|p| vec![0; p.bins.len()]).collect(),
                crosses: axes.iter().map(|x| vec![0; x.ignored.len()]).collect(),
            });
            index.push(GroupIndex {
                points,
                bins,
                crosses: g
                    .crosses
                    .iter()
                    .enumerate()
                    .map(|(i, c)| (c.name.clone(), i))
                    .collect(),
                axes,
            });
        }
        Ok(Coverage {
            model,
            group_index,
            index,
            counts,
        })
    }

    /// The model.
    pub fn model(&self) -> &Model {
        &self.model
    }

    /// Records one sample of `group`: each `(point, bin)` of `values` hits
    /// that bin, and every cross whose two points are both in `values` hits
    /// the cross bin of their two bins (also when that pair is ignored: it
    /// is counted, but never a goal). Points of the group not in `values`
    /// are not sampled; the group's sample count goes up by one either way.
    ///
    /// An unknown group, point or bin, or a point given twice, is an error
    /// naming it, and leaves every count as it was.
    pub fn sample(&mut self, group: &str, values: &[(&str, &str)]) -> Result<(), CoverError> {
        self.sample_n(group, values, 1)
    }

    /// [`Coverage::sample`] `n` times over (a campaign that tallies equal
    /// samples first records each tally once).
    pub fn sample_n(
        &mut self,
        group: &str,
        values: &[(&str, &str)],
        n: u64,
    ) -> Result<(), CoverError> {
        let g = self.group_at(group)?;
        let gi = &self.index[g];
        let mut hit: Vec<Option<usize>> = vec![None; gi.bins.len()];
        for &(point, bin) in values {
            let &p = gi
                .points
                .get(point)
                .ok_or_else(|| CoverError::UnknownPoint {
                    group: group.to_string(),
                    point: point.to_string(),
                })?;
            let &b = gi.bins[p].get(bin).ok_or_else(|| CoverError::UnknownBin {
                group: group.to_string(),
                point: point.to_string(),
                bin: bin.to_string(),
            })?;
            if hit[p].replace(b).is_some() {
                return Err(CoverError::RepeatedPoint {
                    group: group.to_string(),
                    point: point.to_string(),
                });
            }
        }
        let counts = &mut self.counts[g];
        counts.samples = counts.samples.saturating_add(n);
        for (p, b) in hit.iter().enumerate() {
            if let Some(b) = *b {
                bump(&mut counts.points[p][b], n);
            }
        }
        for (c, x) in gi.axes.iter().enumerate() {
            if let (Some(r), Some(s)) = (hit[x.a], hit[x.b]) {
                bump(&mut counts.crosses[c][r * x.cols + s], n);
            }
        }
        Ok(())
    }

    /// How many samples `group` got; `None` if the model has no such group.
    pub fn samples(&self, group: &str) -> Option<u64> {
        let g = *self.group_index.get(group)?;
        Some(self.counts[g].samples)
    }

    /// The hits of bin `bin` of point `point` of `group`; `None` if any of
    /// the three is unknown.
    pub fn count(&self, group: &str, point: &str, bin: &str) -> Option<u64> {
        let g = *self.group_index.get(group)?;
        let gi = &self.index[g];
        let p = *gi.points.get(point)?;
        let b = *gi.bins[p].get(bin)?;
        Some(self.counts[g].points[p][b])
    }

    /// The hits of the cross bin (`a_bin`, `b_bin`) of cross `cross` of
    /// `group` (ignored pairs too); `None` if any name is unknown.
    pub fn cross_count(&self, group: &str, cross: &str, a_bin: &str, b_bin: &str) -> Option<u64> {
        let g = *self.group_index.get(group)?;
        let gi = &self.index[g];
        let c = *gi.crosses.get(cross)?;
        let x = &gi.axes[c];
        let r = *gi.bins[x.a].get(a_bin)?;
        let s = *gi.bins[x.b].get(b_bin)?;
        Some(self.counts[g].crosses[c][r * x.cols + s])
    }

    /// Adds the counts of `other` (sample counts too), saturating at
    /// `u64::MAX`. The two models must be identical, else
    /// [`CoverError::ModelMismatch`] names the first difference and nothing
    /// is added.
    pub fn merge(&mut self, other: &Coverage) -> Result<(), CoverError> {
        if let Some(difference) = model::first_difference(&self.model, &other.model) {
            return Err(CoverError::ModelMismatch { difference });
        }
        for (mine, theirs) in self.counts.iter_mut().zip(&other.counts) {
            mine.samples = mine.samples.saturating_add(theirs.samples);
            let pairs = mine
                .points
                .iter_mut()
                .zip(&theirs.points)
                .chain(mine.crosses.iter_mut().zip(&theirs.crosses));
            for (m, t) in pairs {
                for (x, y) in m.iter_mut().zip(t) {
                    *x = x.saturating_add(*y);
                }
            }
        }
        Ok(())
    }

    /// The index of `group`, or [`CoverError::UnknownGroup`].
    fn group_at(&self, group: &str) -> Result<usize, CoverError> {
        self.group_index
            .get(group)
            .copied()
            .ok_or_else(|| CoverError::UnknownGroup {
                group: group.to_string(),
            })
    }
}

/// Adds one hit, saturating.
fn bump(count: &mut u64, n: u64) {
    *count = count.saturating_add(n);
}

#[cfg(test)]
mod tests;
