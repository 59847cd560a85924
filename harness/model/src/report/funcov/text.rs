//! The human-readable report of a coverage ([`Coverage::report_text`]).

use std::fmt::Write as _;

use super::{Coverage, Grid};

/// The mark of a grid cell below its goal.
const HOLE_MARK: char = '!';
/// A grid cell that is ignored.
const IGNORED_CELL: &str = "-";

impl Coverage {
    /// The report: per group (with its sample count), per point every bin
    /// with `count of goal` and a mark (`met`, `HOLE`, or `info` for goal
    /// 0); per cross a grid (rows the bins of its first point, columns those
    /// of its second; a cell is its count, `!` after it marks a hole, `-`
    /// an ignored pair), then its ignored pairs with their reasons. Then the
    /// summary line ([`Summary`](super::Summary)'s `Display`: `N of M goal
    /// bins met (P %), closed|open`), its breakdown, the holes, and the
    /// ignored pairs that were hit.
    pub fn report_text(&self) -> String {
        let mut out = String::new();
        let _ = writeln!(out, "functional coverage `{}`", self.model.name);
        for (g, group) in self.model.groups.iter().enumerate() {
            let counts = &self.counts[g];
            let _ = writeln!(
                out,
                "\ngroup `{}`: {} sample{}",
                group.name,
                counts.samples,
                plural(counts.samples)
            );
            for (p, point) in group.points.iter().enumerate() {
                let _ = writeln!(out, "  point `{}`", point.name);
                let progress: Vec<String> = point
                    .bins
                    .iter()
                    .zip(&counts.points[p])
                    .map(|(b, n)| match b.goal {
                        0 => n.to_string(),
                        goal => format!("{n} of {goal}"),
                    })
                    .collect();
                let name_w = width(point.bins.iter().map(|b| b.name.as_str()));
                let prog_w = width(progress.iter().map(String::as_str));
                for ((b, n), prog) in point.bins.iter().zip(&counts.points[p]).zip(&progress) {
                    let mark = match b.goal {
                        0 => "info",
                        goal if *n >= goal => "met",
                        _ => "HOLE",
                    };
                    let _ = writeln!(out, "    {:<name_w$}  {prog:>prog_w$}  {mark}", b.name);
                }
            }
            for (c, cross) in group.crosses.iter().enumerate() {
                let grid = self.grid_at(g, c);
                let goal = match cross.goal {
                    0 => "informational".to_string(),
                    n => format!("goal {n} per pair"),
                };
                let _ = writeln!(
                    out,
                    "  cross `{}`: {} x {}, {goal}",
                    cross.name, cross.a, cross.b
                );
                write_grid(&mut out, &grid);
                for i in &cross.ignore {
                    let hits = self
                        .cross_count(&group.name, &cross.name, &i.a, &i.b)
                        .unwrap_or(0);
                    let hit = match hits {
                        0 => String::new(),
                        n => format!(" (but hit {n} time{})", plural(n)),
                    };
                    let _ = writeln!(out, "    ignored {} x {}: {}{hit}", i.a, i.b, i.reason);
                }
            }
        }

        let s = self.summary();
        let _ = writeln!(out, "\nsummary: {s}");
        let _ = writeln!(
            out,
            "  point bins {} of {} met, cross bins {} of {} met, {} informational, {} ignored",
            s.point_bins_met,
            s.point_bins,
            s.cross_bins_met,
            s.cross_bins,
            s.info_bins,
            s.ignored_bins
        );
        let holes = self.holes();
        if holes.is_empty() {
            let _ = writeln!(out, "holes: none");
        } else {
            let _ = writeln!(out, "holes ({}):", holes.len());
            for h in &holes {
                let _ = writeln!(out, "  {h}");
            }
        }
        let hits = self.ignored_hits();
        if !hits.is_empty() {
            let _ = writeln!(out, "ignored cross bins that were hit ({}):", hits.len());
            for h in &hits {
                let _ = writeln!(out, "  {}.{} {}: {}", h.group, h.item, h.bin, h.count);
            }
        }
        out
    }
}

/// Writes `grid` as an aligned table, indented four spaces, and a legend
/// line if it has holes or ignored cells.
fn write_grid(out: &mut String, grid: &Grid) {
    let corner = format!("{} \\ {}", grid.a, grid.b);
    // With a goal every cell (and column name) ends in its mark or a
    // space, so the numbers line up.
    let pad = if grid.goal > 0 { " " } else { "" };
    let cols: Vec<String> = grid.cols.iter().map(|c| format!("{c}{pad}")).collect();
    let cells: Vec<Vec<String>> = grid
        .cells
        .iter()
        .enumerate()
        .map(|(r, row)| {
            row.iter()
                .enumerate()
                .map(|(c, cell)| match cell {
                    None => format!("{IGNORED_CELL}{pad}"),
                    Some(n) if grid.is_hole(r, c) => format!("{n}{HOLE_MARK}"),
                    Some(n) => format!("{n}{pad}"),
                })
                .collect()
        })
        .collect();
    let row_w = width(
        grid.rows
            .iter()
            .map(String::as_str)
            .chain([corner.as_str()]),
    );
    let col_w: Vec<usize> = cols
        .iter()
        .enumerate()
        .map(|(c, name)| {
            width(
                cells
                    .iter()
                    .filter_map(|row| row.get(c).map(String::as_str))
                    .chain([name.as_str()]),
            )
        })
        .collect();
    let mut line = format!("    {corner:<row_w$}");
    for (name, w) in cols.iter().zip(&col_w) {
        let _ = write!(line, "  {name:>w$}");
    }
    let _ = writeln!(out, "{}", line.trim_end());
    for (name, row) in grid.rows.iter().zip(&cells) {
        let mut line = format!("    {name:<row_w$}");
        for (cell, w) in row.iter().zip(&col_w) {
            let _ = write!(line, "  {cell:>w$}");
        }
        let _ = writeln!(out, "{}", line.trim_end());
    }
    let holes = cells.iter().flatten().any(|c| c.ends_with(HOLE_MARK));
    let ignored = grid.cells.iter().flatten().any(Option::is_none);
    let legend: Vec<String> = [
        holes.then(|| format!("{HOLE_MARK} below goal")),
        ignored.then(|| format!("{IGNORED_CELL} ignored")),
    ]
    .into_iter()
    .flatten()
    .collect();
    if !legend.is_empty() {
        let _ = writeln!(out, "    ({})", legend.join(", "));
    }
}

/// The widest of `items`, in characters.
fn width<'a>(items: impl IntoIterator<Item = &'a str>) -> usize {
    items
        .into_iter()
        .map(|s| s.chars().count())
        .max()
        .unwrap_or(0)
}

/// "s" unless `n` is 1.
fn plural(n: u64) -> &'static str {
    if n == 1 {
        ""
    } else {
        "s"
    }
}
