//! A heat map of the crosses of a functional coverage
//! ([`ivisnav_model::funcov`]) as one PNG: [`write_cross_heatmaps`].
//!
//! One panel per cross of every group, in model order, on a grid of
//! panels (as square as it goes, [`PANEL_WIDTH`] by [`PANEL_HEIGHT`]
//! pixels each, under a header with the model's name, its summary line and
//! the colour key). A panel is titled `group.cross`; its rows are the bins
//! of the cross's first point, its columns those of its second, each cell
//! coloured by `count / goal`:
//!
//! | cell | colour |
//! |---|---|
//! | no hit (a hole) | red |
//! | hit, below the goal (a hole) | orange (few) to yellow (nearly there) |
//! | at or above the goal | green |
//! | ignored pair | grey |
//! | informational cross (goal 0), no hit / hit | white / light blue |
//!
//! and, where it fits, the count written in it (`-` for an ignored pair).
//!
//! A model without crosses has nothing to draw: that is
//! [`HeatmapError::NoCrosses`], and no file is written. The PNG is rendered
//! in memory, then written to a temporary file in the target's directory
//! and renamed over the target, so a reader never sees a partial file. Text
//! uses the font of [`crate::plots`] ([`load_font`], [`font_path`]).

use std::path::{Path, PathBuf};

use ivisnav_model::funcov::{Coverage, Grid};
use plotters::coord::Shift;
use plotters::prelude::*;
use plotters::style::text_anchor::{HPos, Pos, VPos};

use crate::plots::{font_path, load_font, PlotError};

/// Width of one panel, pixels.
pub const PANEL_WIDTH: u32 = 560;
/// Height of one panel, pixels.
pub const PANEL_HEIGHT: u32 = 440;
/// Height of the header above the panels, pixels.
pub const HEADER_HEIGHT: u32 = 76;

/// The widest a cell gets, pixels.
const MAX_CELL_WIDTH: i32 = 120;
/// The tallest a cell gets, pixels.
const MAX_CELL_HEIGHT: i32 = 60;

/// The family [`load_font`] registers.
const FAMILY: &str = "sans-serif";

/// Why the heat map could not be written.
#[derive(Debug, thiserror::Error)]
pub enum HeatmapError {
    /// The model has no crosses, so there is no heat map to draw.
    #[error("coverage model `{model}` has no crosses: no heat map to draw")]
    NoCrosses {
        /// The model's name.
        model: String,
    },
    /// The font could not be loaded (see [`crate::plots::PlotError`]).
    #[error(transparent)]
    Font(#[from] PlotError),
    /// plotters failed while drawing.
    #[error("drawing the cross heat map: {0}")]
    Draw(String),
    /// The PNG encoder failed.
    #[error("encoding the cross heat map: {0}")]
    Encode(#[from] png::EncodingError),
    /// Writing the file failed.
    #[error("{}: {source}", path.display())]
    Io {
        /// The path concerned.
        path: PathBuf,
        /// The error.
        source: std::io::Error,
    },
}

/// Writes the heat map of every cross of `cov` to `path` (a PNG; see the
/// module doc), atomically.
pub fn write_cross_heatmaps(cov: &Coverage, path: &Path) -> Result<(), HeatmapError> {
    let grids = cov.grids();
    if grids.is_empty() {
        return Err(HeatmapError::NoCrosses {
            model: cov.model().name.clone(),
        });
    }
    load_font(&font_path())?;
    let png = render(cov, &grids)?;
    write_atomic(path, &png)
}

/// `(rows, columns)` of panels for `n` panels: `ceil(sqrt n)` columns.
fn layout(n: usize) -> (usize, usize) {
    let mut cols = 1;
    while cols * cols < n {
        cols += 1;
    }
    (n.div_ceil(cols), cols)
}

/// Renders the figure and returns it encoded as PNG.
fn render(cov: &Coverage, grids: &[Grid]) -> Result<Vec<u8>, HeatmapError> {
    let (rows, cols) = layout(grids.len());
    let dim = |n: usize, each: u32| u32::try_from(n).ok().and_then(|n| n.checked_mul(each));
    let (Some(w), Some(body_h)) = (dim(cols, PANEL_WIDTH), dim(rows, PANEL_HEIGHT)) else {
        return Err(HeatmapError::Draw(format!(
            "{} crosses make too large a figure",
            grids.len()
        )));
    };
    let h = body_h.saturating_add(HEADER_HEIGHT);
    let mut rgb = vec![0u8; w as usize * h as usize * 3];
    {
        let root = BitMapBackend::with_buffer(&mut rgb, (w, h)).into_drawing_area();
        draw(&root, cov, grids, (rows, cols))
            .and_then(|()| root.present().text())
            .map_err(HeatmapError::Draw)?;
    }
    let mut out = Vec::new();
    {
        let mut enc = png::Encoder::new(&mut out, w, h);
        enc.set_color(png::ColorType::Rgb);
        enc.set_depth(png::BitDepth::Eight);
        let mut writer = enc.write_header()?;
        writer.write_image_data(&rgb)?;
        writer.finish()?;
    }
    Ok(out)
}

/// plotters errors as text.
trait AsText<T> {
    fn text(self) -> Result<T, String>;
}

impl<T, E: std::fmt::Display> AsText<T> for Result<T, E> {
    fn text(self) -> Result<T, String> {
        self.map_err(|e| e.to_string())
    }
}

type Area<'a> = DrawingArea<BitMapBackend<'a>, Shift>;

/// A text style of the figure's family.
fn style(size: u32, color: &RGBColor, pos: Pos) -> TextStyle<'_> {
    (FAMILY, size).into_font().color(color).pos(pos)
}

/// Anchors.
const TOP_LEFT: Pos = Pos {
    h_pos: HPos::Left,
    v_pos: VPos::Top,
};
const CENTER: Pos = Pos {
    h_pos: HPos::Center,
    v_pos: VPos::Center,
};

/// No hit.
const NO_HIT: RGBColor = RGBColor(215, 48, 39);
/// A few hits of the goal.
const FEW: RGBColor = RGBColor(244, 130, 50);
/// Nearly the goal.
const NEARLY: RGBColor = RGBColor(250, 220, 80);
/// At or above the goal.
const MET: RGBColor = RGBColor(40, 160, 80);
/// An ignored pair.
const IGNORED: RGBColor = RGBColor(190, 190, 190);
/// An informational cell, no hit.
const INFO_EMPTY: RGBColor = RGBColor(250, 250, 250);
/// An informational cell, hit.
const INFO_HIT: RGBColor = RGBColor(160, 200, 235);
/// Text.
const INK: RGBColor = RGBColor(20, 20, 20);
/// Frames and secondary text.
const FRAME: RGBColor = RGBColor(120, 120, 120);

/// The colour of a cell with `count` hits of `goal` (`None`: ignored).
fn cell_color(cell: Option<u64>, goal: u64) -> RGBColor {
    match (cell, goal) {
        (None, _) => IGNORED,
        (Some(0), 0) => INFO_EMPTY,
        (Some(_), 0) => INFO_HIT,
        (Some(0), _) => NO_HIT,
        (Some(n), g) if n >= g => MET,
        (Some(n), g) => {
            // between orange (a few hits) and yellow (nearly there)
            let t = n as f64 / g as f64;
            let mix =
                |a: u8, b: u8| (f64::from(a) + t * (f64::from(b) - f64::from(a))).round() as u8;
            RGBColor(
                mix(FEW.0, NEARLY.0),
                mix(FEW.1, NEARLY.1),
                mix(FEW.2, NEARLY.2),
            )
        }
    }
}

/// The header (title, summary, colour key) and one panel per grid.
fn draw(
    root: &Area<'_>,
    cov: &Coverage,
    grids: &[Grid],
    layout: (usize, usize),
) -> Result<(), String> {
    root.fill(&WHITE).text()?;
    let (header, body) = root.split_vertically(HEADER_HEIGHT);
    let title = format!("Functional coverage `{}`: crosses", cov.model().name);
    header
        .draw(&Text::new(title, (14, 10), style(26, &INK, TOP_LEFT)))
        .text()?;
    header
        .draw(&Text::new(
            cov.summary().to_string(),
            (14, 46),
            style(17, &INK, TOP_LEFT),
        ))
        .text()?;
    // The colour key, right-aligned on the summary's line.
    let key: [(&str, RGBColor); 5] = [
        ("no hit", NO_HIT),
        ("below goal", FEW),
        ("met", MET),
        ("ignored", IGNORED),
        ("info", INFO_HIT),
    ];
    let (w, _) = header.dim_in_pixel();
    let key_style = style(15, &INK, TOP_LEFT);
    let mut widths = Vec::with_capacity(key.len());
    for (label, _) in &key {
        widths.push(header.estimate_text_size(label, &key_style).text()?.0 as i32);
    }
    let total: i32 = widths.iter().map(|w| w + 40).sum();
    let mut x = (w as i32 - total - 14).max(420);
    for ((label, color), tw) in key.iter().zip(&widths) {
        header
            .draw(&Rectangle::new([(x, 46), (x + 16, 62)], color.filled()))
            .text()?;
        header
            .draw(&Rectangle::new([(x, 46), (x + 16, 62)], FRAME))
            .text()?;
        header
            .draw(&Text::new(
                label.to_string(),
                (x + 21, 46),
                key_style.clone(),
            ))
            .text()?;
        x += tw + 40;
    }
    for (panel, grid) in body.split_evenly(layout).iter().zip(grids) {
        draw_panel(panel, grid)?;
    }
    Ok(())
}

/// One cross: title, column labels on top, row labels on the left, cells.
fn draw_panel(area: &Area<'_>, grid: &Grid) -> Result<(), String> {
    let (pw, ph) = area.dim_in_pixel();
    let (pw, ph) = (pw as i32, ph as i32);
    let margin = 14;
    area.draw(&Text::new(
        format!("{}.{}", grid.group, grid.cross),
        (margin, 8),
        style(19, &INK, TOP_LEFT),
    ))
    .text()?;
    let goal = match grid.goal {
        0 => "informational".to_string(),
        g => format!("goal {g} per pair"),
    };
    area.draw(&Text::new(
        format!("rows {}, columns {}, {goal}", grid.a, grid.b),
        (margin, 32),
        style(14, &FRAME, TOP_LEFT),
    ))
    .text()?;

    let (nr, nc) = (grid.rows.len().max(1) as i32, grid.cols.len().max(1) as i32);
    let top = 56;
    // Label size: at most 14 px, smaller for many rows.
    let avail_h = ph - top - margin;
    let label_size = (avail_h / (nr + 1) - 4).clamp(8, 14) as u32;
    let label_style = style(label_size, &INK, TOP_LEFT);
    let mut row_w = 0;
    for r in &grid.rows {
        row_w = row_w.max(area.estimate_text_size(r, &label_style).text()?.0 as i32);
    }
    let row_w = row_w.min(pw / 3) + 8;
    let col_h = label_size as i32 + 8;
    let x0 = margin + row_w;
    let y0 = top + col_h;
    // Cells fill the panel, up to a size where a small cross still reads
    // as a table.
    let cw = ((pw - x0 - margin) / nc).clamp(1, MAX_CELL_WIDTH);
    let ch = ((ph - y0 - margin) / nr).clamp(1, MAX_CELL_HEIGHT);

    for (c, name) in grid.cols.iter().enumerate() {
        let x = x0 + c as i32 * cw + cw / 2;
        let s = style(label_size, &INK, Pos::new(HPos::Center, VPos::Bottom));
        area.draw(&Text::new(name.clone(), (x, y0 - 4), s)).text()?;
    }
    for (r, name) in grid.rows.iter().enumerate() {
        let y = y0 + r as i32 * ch + ch / 2;
        let s = style(label_size, &INK, Pos::new(HPos::Right, VPos::Center));
        area.draw(&Text::new(name.clone(), (x0 - 6, y), s)).text()?;
    }
    let count_size = (ch / 2).clamp(7, 16) as u32;
    for (r, row) in grid.cells.iter().enumerate() {
        for (c, cell) in row.iter().enumerate() {
            let (x, y) = (x0 + c as i32 * cw, y0 + r as i32 * ch);
            let color = cell_color(*cell, grid.goal_at(r, c));
            area.draw(&Rectangle::new(
                [(x + 1, y + 1), (x + cw - 1, y + ch - 1)],
                color.filled(),
            ))
            .text()?;
            let label = cell.map_or_else(|| "-".to_string(), |n| n.to_string());
            let ink = if color == NO_HIT || color == MET {
                &WHITE
            } else {
                &INK
            };
            let s = style(count_size, ink, CENTER);
            let (tw, th) = area.estimate_text_size(&label, &s).text()?;
            if (tw as i32) < cw - 4 && (th as i32) < ch - 2 {
                area.draw(&Text::new(label, (x + cw / 2, y + ch / 2), s))
                    .text()?;
            }
        }
    }
    area.draw(&Rectangle::new(
        [(x0, y0), (x0 + nc * cw, y0 + nr * ch)],
        FRAME,
    ))
    .text()?;
    Ok(())
}

/// Writes `bytes` to `path` whole or not at all (the bench-top figures'
/// writer: a temporary file in the same directory, then a rename).
fn write_atomic(path: &Path, bytes: &[u8]) -> Result<(), HeatmapError> {
    let name = path
        .file_name()
        .map(|n| n.to_string_lossy().into_owned())
        .ok_or_else(|| HeatmapError::Io {
            path: path.to_path_buf(),
            source: std::io::Error::new(std::io::ErrorKind::InvalidInput, "not a file path"),
        })?;
    let dir = match path.parent() {
        Some(d) if !d.as_os_str().is_empty() => d,
        _ => Path::new("."),
    };
    crate::plots::write_atomic(dir, &name, bytes)
        .map(|_| ())
        .map_err(|e| match e {
            PlotError::Io { path, source } => HeatmapError::Io { path, source },
            other => HeatmapError::Font(other),
        })
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::plots::read_font;
    use ivisnav_model::funcov::{Covergroup, Coverpoint, Cross, Model};

    fn coverage() -> Coverage {
        let model = Model::new("demo")
            .group(
                Covergroup::new("solve")
                    .point(Coverpoint::new("beacons").bins(["6", "7", "8", "9"], 1))
                    .point(Coverpoint::new("mode").bins(["a", "b", "c"], 1))
                    .cross(Cross::new("beacons_x_mode", "beacons", "mode", 4).ignore(
                        "9",
                        "c",
                        "unreachable",
                    )),
            )
            .group(
                Covergroup::new("bus")
                    .point(Coverpoint::new("op").bins(["read", "write"], 1))
                    .point(Coverpoint::new("resp").bins(["okay", "slverr"], 0))
                    .cross(Cross::new("op_x_resp", "op", "resp", 0)),
            );
        let mut cov = Coverage::new(model).unwrap();
        for (k, (b, m)) in [("6", "a"), ("7", "b"), ("8", "c"), ("6", "b")]
            .iter()
            .enumerate()
        {
            for _ in 0..=k {
                cov.sample("solve", &[("beacons", b), ("mode", m)]).unwrap();
            }
        }
        cov.sample("bus", &[("op", "read"), ("resp", "okay")])
            .unwrap();
        cov
    }

    #[test]
    fn heat_map_is_a_png() {
        if let Err(e) = read_font(&font_path()) {
            eprintln!("skipping heat_map_is_a_png: {e}");
            return;
        }
        let tmp = tempfile::tempdir().unwrap();
        let path = tmp.path().join("crosses.png");
        write_cross_heatmaps(&coverage(), &path).unwrap();
        let bytes = std::fs::read(&path).unwrap();
        assert!(bytes.len() > 1000, "{} bytes", bytes.len());
        assert_eq!(&bytes[..8], b"\x89PNG\r\n\x1a\n");
        assert_eq!(&bytes[12..16], b"IHDR");
        let w = u32::from_be_bytes(bytes[16..20].try_into().unwrap());
        let h = u32::from_be_bytes(bytes[20..24].try_into().unwrap());
        // two crosses: one row of two panels
        assert_eq!((w, h), (2 * PANEL_WIDTH, PANEL_HEIGHT + HEADER_HEIGHT));
        let names: Vec<_> = std::fs::read_dir(tmp.path())
            .unwrap()
            .map(|e| e.unwrap().file_name())
            .collect();
        assert_eq!(names, ["crosses.png"], "no temporary file left");
        // To look at it: IVISNAV_PLOTS_DIR=/tmp/figs cargo test ...
        if let Some(keep) = std::env::var_os("IVISNAV_PLOTS_DIR") {
            let keep = Path::new(&keep);
            std::fs::create_dir_all(keep).unwrap();
            write_cross_heatmaps(&coverage(), &keep.join("funcov_crosses.png")).unwrap();
        }
    }

    #[test]
    fn no_crosses_is_an_error_and_writes_nothing() {
        let model =
            Model::new("flat").group(Covergroup::new("g").point(Coverpoint::new("p").bin("x", 1)));
        let cov = Coverage::new(model).unwrap();
        let tmp = tempfile::tempdir().unwrap();
        let path = tmp.path().join("none.png");
        match write_cross_heatmaps(&cov, &path) {
            Err(HeatmapError::NoCrosses { model }) => assert_eq!(model, "flat"),
            r => panic!("{r:?}"),
        }
        assert!(!path.exists());
    }

    #[test]
    fn colours_follow_count_over_goal() {
        assert_eq!(cell_color(None, 4), IGNORED);
        assert_eq!(cell_color(Some(0), 4), NO_HIT);
        assert_eq!(cell_color(Some(4), 4), MET);
        assert_eq!(cell_color(Some(9), 4), MET);
        let (few, most) = (cell_color(Some(1), 4), cell_color(Some(3), 4));
        assert!(few.1 < most.1, "more hits are more yellow");
        assert_eq!(cell_color(Some(0), 0), INFO_EMPTY);
        assert_eq!(cell_color(Some(2), 0), INFO_HIT);
        assert_eq!(layout(1), (1, 1));
        assert_eq!(layout(2), (1, 2));
        assert_eq!(layout(5), (2, 3));
        assert_eq!(layout(9), (3, 3));
    }
}
