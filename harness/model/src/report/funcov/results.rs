//! What a coverage says about closure: the [`Summary`] (goal bins met of
//! total), the [`Hole`]s (goal bins below their goal), and a cross as a
//! [`Grid`]; with the [`Coverage`] queries that make them.

use std::fmt;

use super::Coverage;

/// Totals over every bin of a coverage.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub struct Summary {
    /// Coverpoint bins with a goal (goal > 0).
    pub point_bins: u64,
    /// Of those, the bins at or above their goal.
    pub point_bins_met: u64,
    /// Cross bins with a goal (cross goal > 0, pair not ignored).
    pub cross_bins: u64,
    /// Of those, the bins at or above their goal.
    pub cross_bins_met: u64,
    /// Informational bins (goal 0), of points and crosses.
    pub info_bins: u64,
    /// Ignored cross bins.
    pub ignored_bins: u64,
    /// Ignored cross bins that were hit (a combination thought unreachable
    /// happened).
    pub ignored_hit: u64,
}

impl Summary {
    /// Goal bins, points and crosses.
    pub fn total(&self) -> u64 {
        self.point_bins.saturating_add(self.cross_bins)
    }

    /// Goal bins met, points and crosses.
    pub fn met(&self) -> u64 {
        self.point_bins_met.saturating_add(self.cross_bins_met)
    }

    /// `100 met / total`; 100 when there are no goal bins.
    pub fn percent(&self) -> f64 {
        match self.total() {
            0 => 100.0,
            t => 100.0 * self.met() as f64 / t as f64,
        }
    }

    /// Whether every goal bin is met (also when there are none).
    pub fn closed(&self) -> bool {
        self.met() == self.total()
    }
}

impl fmt::Display for Summary {
    /// `N of M goal bins met (P %), closed` (or `open`). `P` has one
    /// decimal, rounded down, so it shows 100.0 only when closed.
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        let (met, total) = (self.met(), self.total());
        let per_mille = match total {
            0 => 1000,
            t => u128::from(met) * 1000 / u128::from(t),
        };
        write!(
            f,
            "{met} of {total} goal bins met ({}.{} %), {}",
            per_mille / 10,
            per_mille % 10,
            if self.closed() { "closed" } else { "open" }
        )
    }
}

/// Whether a hole is a coverpoint bin or a cross bin.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum HoleItem {
    /// A bin of a coverpoint.
    Point,
    /// A bin of a cross.
    Cross,
}

/// A goal bin below its goal.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct Hole {
    /// The group.
    pub group: String,
    /// The point or cross.
    pub item: String,
    /// Which of the two [`item`](Hole::item) is.
    pub kind: HoleItem,
    /// The bin: its name, or `a x b` (the two bin names) for a cross bin.
    pub bin: String,
    /// Its hits.
    pub count: u64,
    /// Its goal.
    pub goal: u64,
}

impl fmt::Display for Hole {
    /// `group.item bin: count of goal`.
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        write!(
            f,
            "{}.{} {}: {} of {}",
            self.group, self.item, self.bin, self.count, self.goal
        )
    }
}

/// A cross as a table: rows are the bins of its first point, columns the
/// bins of its second.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct Grid {
    /// The group.
    pub group: String,
    /// The cross.
    pub cross: String,
    /// The first point (rows).
    pub a: String,
    /// The second point (columns).
    pub b: String,
    /// The bins of [`a`](Grid::a).
    pub rows: Vec<String>,
    /// The bins of [`b`](Grid::b).
    pub cols: Vec<String>,
    /// `cells[r][c]`: the hits of (`rows[r]`, `cols[c]`), `None` if that
    /// pair is ignored.
    pub cells: Vec<Vec<Option<u64>>>,
    /// The cross's goal (0: informational): the goal of every cell that
    /// is not ignored and whose row and column bins are goals
    /// ([`Grid::goal_at`]).
    pub goal: u64,
    /// `row_info[r]`: the bin `rows[r]` is informational (goal 0).
    pub row_info: Vec<bool>,
    /// `col_info[c]`: the bin `cols[c]` is informational (goal 0).
    pub col_info: Vec<bool>,
}

impl Grid {
    /// The goal of cell (`r`, `c`): 0 where its row or column bin is
    /// informational, else the cross's.
    pub fn goal_at(&self, r: usize, c: usize) -> u64 {
        let info = self.row_info.get(r).copied().unwrap_or(true)
            || self.col_info.get(c).copied().unwrap_or(true);
        if info {
            0
        } else {
            self.goal
        }
    }

    /// Whether cell (`r`, `c`) is a hole: not ignored, and below a goal > 0.
    /// False outside the grid.
    pub fn is_hole(&self, r: usize, c: usize) -> bool {
        match self.cells.get(r).and_then(|row| row.get(c)) {
            Some(Some(n)) => *n < self.goal_at(r, c),
            _ => false,
        }
    }
}

/// One bin, as [`Coverage::visit`] sees it.
pub(super) struct Cell<'a> {
    /// The group.
    pub group: &'a str,
    /// The point or cross.
    pub item: &'a str,
    /// Which of the two.
    pub kind: HoleItem,
    /// The bin name (for a cross, the bin of its first point).
    pub bin: &'a str,
    /// For a cross, the bin of its second point.
    pub bin_b: Option<&'a str>,
    /// Hits.
    pub count: u64,
    /// Goal (0: informational).
    pub goal: u64,
    /// An ignored cross bin.
    pub ignored: bool,
}

impl Cell<'_> {
    /// A goal bin (goal > 0, not ignored).
    fn is_goal(&self) -> bool {
        self.goal > 0 && !self.ignored
    }

    /// The bin's label: its name, or `a x b`.
    fn label(&self) -> String {
        match self.bin_b {
            Some(b) => format!("{} x {b}", self.bin),
            None => self.bin.to_string(),
        }
    }
}

impl Coverage {
    /// Calls `f` with every bin, point bins then cross bins (row-major) of
    /// each group, in model order.
    pub(super) fn visit(&self, mut f: impl FnMut(Cell<'_>)) {
        for ((g, gi), counts) in self.model.groups.iter().zip(&self.index).zip(&self.counts) {
            for (p, pc) in g.points.iter().zip(&counts.points) {
                for (b, &count) in p.bins.iter().zip(pc) {
                    f(Cell {
                        group: &g.name,
                        item: &p.name,
                        kind: HoleItem::Point,
                        bin: &b.name,
                        bin_b: None,
                        count,
                        goal: b.goal,
                        ignored: false,
                    });
                }
            }
            for ((c, x), cc) in g.crosses.iter().zip(&gi.axes).zip(&counts.crosses) {
                for (r, row) in g.points[x.a].bins.iter().enumerate() {
                    for (s, col) in g.points[x.b].bins.iter().enumerate() {
                        let k = r * x.cols + s;
                        f(Cell {
                            group: &g.name,
                            item: &c.name,
                            kind: HoleItem::Cross,
                            bin: &row.name,
                            bin_b: Some(&col.name),
                            count: cc[k],
                            // a pair with an informational bin is
                            // informational too
                            goal: if row.goal == 0 || col.goal == 0 {
                                0
                            } else {
                                c.goal
                            },
                            ignored: x.ignored[k],
                        });
                    }
                }
            }
        }
    }

    /// The totals: goal bins and how many are met, informational and
    /// ignored bins.
    pub fn summary(&self) -> Summary {
        self.summary_where(|_| true)
    }

    /// [`Coverage::summary`] of one group (a campaign that samples only
    /// that group closes on it); `None` if the model has no such group.
    pub fn group_summary(&self, group: &str) -> Option<Summary> {
        self.group_index.get(group)?;
        Some(self.summary_where(|g| g == group))
    }

    /// [`Coverage::holes`] of one group (empty for an unknown group).
    pub fn group_holes(&self, group: &str) -> Vec<Hole> {
        let mut h = self.holes();
        h.retain(|x| x.group == group);
        h
    }

    fn summary_where(&self, keep: impl Fn(&str) -> bool) -> Summary {
        let mut s = Summary::default();
        self.visit(|c| {
            if !keep(c.group) {
                return;
            }
            let met = u64::from(c.count >= c.goal);
            match (c.kind, c.ignored, c.goal) {
                (_, true, _) => {
                    s.ignored_bins += 1;
                    s.ignored_hit += u64::from(c.count > 0);
                }
                (_, false, 0) => s.info_bins += 1,
                (HoleItem::Point, false, _) => {
                    s.point_bins += 1;
                    s.point_bins_met += met;
                }
                (HoleItem::Cross, false, _) => {
                    s.cross_bins += 1;
                    s.cross_bins_met += met;
                }
            }
        });
        s
    }

    /// Every goal bin below its goal, in model order.
    pub fn holes(&self) -> Vec<Hole> {
        let mut holes = Vec::new();
        self.visit(|c| {
            if c.is_goal() && c.count < c.goal {
                holes.push(Hole {
                    group: c.group.to_string(),
                    item: c.item.to_string(),
                    kind: c.kind,
                    bin: c.label(),
                    count: c.count,
                    goal: c.goal,
                });
            }
        });
        holes
    }

    /// The ignored cross bins that were hit, as holes would be listed
    /// (`goal` 0): combinations thought unreachable that happened.
    pub fn ignored_hits(&self) -> Vec<Hole> {
        let mut hits = Vec::new();
        self.visit(|c| {
            if c.ignored && c.count > 0 {
                hits.push(Hole {
                    group: c.group.to_string(),
                    item: c.item.to_string(),
                    kind: c.kind,
                    bin: c.label(),
                    count: c.count,
                    goal: 0,
                });
            }
        });
        hits
    }

    /// Whether every goal bin has reached its goal (true when there are no
    /// goal bins).
    pub fn is_closed(&self) -> bool {
        let mut closed = true;
        self.visit(|c| closed &= !(c.is_goal() && c.count < c.goal));
        closed
    }

    /// Cross `cross` of `group` as a [`Grid`]; `None` if either is unknown.
    pub fn cross_grid(&self, group: &str, cross: &str) -> Option<Grid> {
        let g = *self.group_index.get(group)?;
        let c = *self.index[g].crosses.get(cross)?;
        Some(self.grid_at(g, c))
    }

    /// Every cross of the model as a [`Grid`], in model order.
    pub fn grids(&self) -> Vec<Grid> {
        let mut out = Vec::new();
        for (g, group) in self.model.groups.iter().enumerate() {
            for c in 0..group.crosses.len() {
                out.push(self.grid_at(g, c));
            }
        }
        out
    }

    /// The grid of cross `c` of group `g` (both in range).
    pub(super) fn grid_at(&self, g: usize, c: usize) -> Grid {
        let group = &self.model.groups[g];
        let cross = &group.crosses[c];
        let x = &self.index[g].axes[c];
        let names = |p: usize| -> Vec<String> {
            group.points[p]
                .bins
                .iter()
                .map(|b| b.name.clone())
                .collect()
        };
        let counts = &self.counts[g].crosses[c];
        let cells = counts
            .chunks(x.cols.max(1))
            .zip(x.ignored.chunks(x.cols.max(1)))
            .map(|(row, ign)| {
                row.iter()
                    .zip(ign)
                    .map(|(&n, &i)| (!i).then_some(n))
                    .collect()
            })
            .collect();
        Grid {
            group: group.name.clone(),
            cross: cross.name.clone(),
            a: cross.a.clone(),
            b: cross.b.clone(),
            rows: names(x.a),
            cols: names(x.b),
            cells,
            goal: cross.goal,
            row_info: group.points[x.a].bins.iter().map(|b| b.goal == 0).collect(),
            col_info: group.points[x.b].bins.iter().map(|b| b.goal == 0).collect(),
        }
    }
}
