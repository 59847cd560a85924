//! PNG figures of a bench-top run, after the paper's figures.
//!
//! [`write_benchtop_plots`] owns the four figures of `ivisnav benchtop`:
//!
//! | file | what |
//! |---|---|
//! | `benchtop_moving.png` | estimate, f64 reference and truth of the moving channels `v_z`, `w_z` |
//! | `benchtop_rest.png` | the same for the four channels at rest, `v_x`, `v_y`, `w_x`, `w_y` |
//! | `benchtop_pct_error.png` | the paper's equation 9, `100 |x_core - x_f64| / |x_f64|`, on the moving samples of `v_z`, `w_z` (log scale) |
//! | `benchtop_3sigma.png` | per channel, the error against the truth, `x_core - x_true`, inside its `+-3 sigma_j` envelope, `sigma_j = sqrt(P_jj)` of the core's own P |
//!
//! All four are rendered in memory first; each file is then written to a
//! temporary file in the output directory and renamed over its final name,
//! so a reader never sees a partial PNG. If any write fails, the files this
//! call already renamed into place are removed again, so an error leaves none
//! of the four behind (and no temporary file either).
//!
//! Text is drawn by plotters' pure-Rust `ab_glyph` rasteriser (no fontconfig
//! or FreeType), with a TrueType font read at run time from
//! [`DEFAULT_FONT_PATH`] (Debian package [`FONT_PACKAGE`]) or from the file
//! named by the environment variable [`FONT_ENV`].

use std::io::Write as _;
use std::path::{Path, PathBuf};
use std::sync::Mutex;

use ivisnav_model::bench::{Report, SampleRow};
use ivisnav_model::benchtop;
use ivisnav_model::evaluate::CHANNELS;
use ivisnav_model::stats;
use plotters::coord::Shift;
use plotters::prelude::*;
use plotters::style::FontStyle;

/// Width of every figure, pixels.
pub const PLOT_WIDTH: u32 = 1280;
/// Height of every figure, pixels.
pub const PLOT_HEIGHT: u32 = 960;

/// The font read when [`FONT_ENV`] is not set.
pub const DEFAULT_FONT_PATH: &str = "/usr/share/fonts/truetype/dejavu/DejaVuSans.ttf";
/// The Debian package that installs [`DEFAULT_FONT_PATH`].
pub const FONT_PACKAGE: &str = "fonts-dejavu-core";
/// Environment variable naming another TrueType font file to use.
pub const FONT_ENV: &str = "IVISNAV_FONT";

/// File names of the figures, in the order [`write_benchtop_plots`] returns
/// their paths.
pub const FILE_NAMES: [&str; 4] = [
    "benchtop_moving.png",
    "benchtop_rest.png",
    "benchtop_pct_error.png",
    "benchtop_3sigma.png",
];

/// The font family name the figures ask plotters for.
const FAMILY: &str = "sans-serif";

/// Why the figures could not be written.
#[derive(Debug, thiserror::Error)]
pub enum PlotError {
    /// The font file could not be read.
    #[error(
        "font file {} cannot be read ({source}); install the Debian package {package} \
         (apt-get install {package}) or set {env} to a TrueType font file",
        path.display(),
        package = FONT_PACKAGE,
        env = FONT_ENV
    )]
    FontMissing {
        /// The file tried.
        path: PathBuf,
        /// The read error.
        source: std::io::Error,
    },
    /// The font file is not a TrueType/OpenType font.
    #[error(
        "font file {} is not a usable TrueType/OpenType font; install the Debian package {package} \
         or set {env} to a TrueType font file",
        path.display(),
        package = FONT_PACKAGE,
        env = FONT_ENV
    )]
    FontInvalid {
        /// The file tried.
        path: PathBuf,
    },
    /// The report has no rows.
    #[error("the bench-top report has no samples to plot")]
    Empty,
    /// The sample rate is not a positive finite number.
    #[error("sample rate must be positive and finite, got {0} Hz")]
    SampleRate(f64),
    /// plotters failed while drawing a figure.
    #[error("drawing {figure}: {msg}")]
    Draw {
        /// The figure's file name.
        figure: &'static str,
        /// plotters' message.
        msg: String,
    },
    /// The PNG encoder failed.
    #[error("encoding {figure}: {source}")]
    Encode {
        /// The figure's file name.
        figure: &'static str,
        /// The encoder's error.
        source: png::EncodingError,
    },
    /// A file or directory operation failed.
    #[error("{}: {source}", path.display())]
    Io {
        /// The path concerned.
        path: PathBuf,
        /// The error.
        source: std::io::Error,
    },
}

/// The font file registered so far in this process, if any.
static REGISTERED_FONT: Mutex<Option<PathBuf>> = Mutex::new(None);

/// Reads a font file and checks that it starts like a TrueType/OpenType
/// font (sfnt version 1.0, `true`, `OTTO` or a `ttcf` collection). Touches
/// no global state.
pub fn read_font(path: &Path) -> Result<Vec<u8>, PlotError> {
    let bytes = std::fs::read(path).map_err(|source| PlotError::FontMissing {
        path: path.to_path_buf(),
        source,
    })?;
    let magic_ok =
        bytes.len() >= 12 && matches!(&bytes[..4], [0, 1, 0, 0] | b"true" | b"OTTO" | b"ttcf");
    if !magic_ok {
        return Err(PlotError::FontInvalid {
            path: path.to_path_buf(),
        });
    }
    Ok(bytes)
}

/// Reads a font file ([`read_font`]) and registers it with plotters as the
/// family every figure uses. Only the first successful call in a process
/// registers a font; later calls return `Ok` at once without reading `path`.
///
/// The font bytes live for the rest of the process (plotters keeps a
/// `'static` reference to them).
pub fn load_font(path: &Path) -> Result<(), PlotError> {
    let mut reg = REGISTERED_FONT
        .lock()
        .unwrap_or_else(|poisoned| poisoned.into_inner());
    if reg.is_some() {
        return Ok(());
    }
    let bytes = read_font(path)?;
    let leaked: &'static [u8] = Box::leak(bytes.into_boxed_slice());
    plotters::style::register_font(FAMILY, FontStyle::Normal, leaked).map_err(|_| {
        PlotError::FontInvalid {
            path: path.to_path_buf(),
        }
    })?;
    *reg = Some(path.to_path_buf());
    Ok(())
}

/// The font file to use: [`FONT_ENV`] if set and non-empty, else
/// [`DEFAULT_FONT_PATH`].
pub fn font_path() -> PathBuf {
    match std::env::var_os(FONT_ENV) {
        Some(p) if !p.is_empty() => PathBuf::from(p),
        _ => PathBuf::from(DEFAULT_FONT_PATH),
    }
}

/// Writes the four bench-top figures ([`FILE_NAMES`]) into `dir`, creating
/// it if needed, and returns their paths in that order.
///
/// Time on the x axes is `sample / sample_rate_hz` seconds. Non-finite
/// values (a NaN estimate, a negative `P_jj`) are left out of the curves.
/// On error no figure of this call is left in `dir` (see the module doc).
pub fn write_benchtop_plots(
    report: &Report,
    dir: &Path,
    sample_rate_hz: f64,
) -> Result<Vec<PathBuf>, PlotError> {
    if report.rows.is_empty() {
        return Err(PlotError::Empty);
    }
    if !(sample_rate_hz.is_finite() && sample_rate_hz > 0.0) {
        return Err(PlotError::SampleRate(sample_rate_hz));
    }
    load_font(&font_path())?;

    let figs: [(&'static str, Figure); 4] = [
        (FILE_NAMES[0], Figure::Moving),
        (FILE_NAMES[1], Figure::Rest),
        (FILE_NAMES[2], Figure::PctError),
        (FILE_NAMES[3], Figure::Sigma),
    ];
    let mut encoded = Vec::with_capacity(figs.len());
    for (name, fig) in figs {
        encoded.push((name, render(report, sample_rate_hz, name, fig)?));
    }

    std::fs::create_dir_all(dir).map_err(|source| PlotError::Io {
        path: dir.to_path_buf(),
        source,
    })?;
    let mut written: Vec<PathBuf> = Vec::with_capacity(encoded.len());
    for (name, bytes) in &encoded {
        match write_atomic(dir, name, bytes) {
            Ok(p) => written.push(p),
            Err(e) => {
                for p in &written {
                    let _ = std::fs::remove_file(p);
                }
                return Err(e);
            }
        }
    }
    Ok(written)
}

/// Writes `bytes` to `dir/name` through a temporary file in `dir` and a
/// rename. The temporary file is removed on every error path.
pub(crate) fn write_atomic(dir: &Path, name: &str, bytes: &[u8]) -> Result<PathBuf, PlotError> {
    let io = |path: &Path| {
        let path = path.to_path_buf();
        move |source| PlotError::Io { path, source }
    };
    let prefix = format!(".{name}.");
    let mut builder = tempfile::Builder::new();
    builder.prefix(&prefix).suffix(".tmp");
    // tempfile creates 0600 files; a figure is an ordinary file (0644,
    // less the umask, which the kernel applies at creation).
    #[cfg(unix)]
    {
        use std::os::unix::fs::PermissionsExt as _;
        builder.permissions(std::fs::Permissions::from_mode(0o644));
    }
    let mut tmp = builder.tempfile_in(dir).map_err(io(dir))?;
    tmp.write_all(bytes).map_err(io(tmp.path()))?;
    tmp.as_file().sync_all().map_err(io(tmp.path()))?;
    let path = dir.join(name);
    // On failure `persist` hands the temporary file back inside the error;
    // dropping it deletes it.
    tmp.persist(&path).map_err(|e| PlotError::Io {
        path: path.clone(),
        source: e.error,
    })?;
    Ok(path)
}

/// Which figure to draw.
#[derive(Clone, Copy)]
enum Figure {
    Moving,
    Rest,
    PctError,
    Sigma,
}

/// Renders one figure and returns it encoded as PNG.
fn render(
    report: &Report,
    rate: f64,
    name: &'static str,
    fig: Figure,
) -> Result<Vec<u8>, PlotError> {
    let (w, h) = (PLOT_WIDTH, PLOT_HEIGHT);
    let mut rgb = vec![0u8; w as usize * h as usize * 3];
    {
        let root = BitMapBackend::with_buffer(&mut rgb, (w, h)).into_drawing_area();
        let drawn = match fig {
            Figure::Moving => draw_tracks(
                &root,
                report,
                rate,
                &[2, 5],
                (2, 1),
                "Bench-top, moving channels: core vs f64 reference vs truth",
            ),
            Figure::Rest => draw_tracks(
                &root,
                report,
                rate,
                &[0, 1, 3, 4],
                (2, 2),
                "Bench-top, channels at rest: core vs f64 reference vs truth",
            ),
            Figure::PctError => draw_pct_error(&root, report, rate),
            Figure::Sigma => draw_sigma(&root, report, rate),
        };
        drawn
            .and_then(|()| root.present().text())
            .map_err(|msg| PlotError::Draw { figure: name, msg })?;
    }
    let mut out = Vec::new();
    {
        let mut enc = png::Encoder::new(&mut out, w, h);
        enc.set_color(png::ColorType::Rgb);
        enc.set_depth(png::BitDepth::Eight);
        let encode = |source| PlotError::Encode {
            figure: name,
            source,
        };
        let mut writer = enc.write_header().map_err(encode)?;
        writer.write_image_data(&rgb).map_err(encode)?;
        writer.finish().map_err(encode)?;
    }
    Ok(out)
}

/// plotters errors as text.
trait Text<T> {
    fn text(self) -> Result<T, String>;
}

impl<T, E: std::fmt::Display> Text<T> for Result<T, E> {
    fn text(self) -> Result<T, String> {
        self.map_err(|e| e.to_string())
    }
}

/// Axis label of channel `j`.
fn label(j: usize) -> String {
    let unit = if j < 3 { "m/s" } else { "rad/s" };
    format!("{} ({unit})", pretty(j))
}

/// `v_z` style name of channel `j`.
fn pretty(j: usize) -> String {
    let c = CHANNELS[j];
    format!("{}_{}", &c[..1], &c[1..])
}

/// Time of a row, seconds.
fn time(r: &SampleRow, rate: f64) -> f64 {
    r.sample as f64 / rate
}

/// The time axis range, never empty.
fn time_range(report: &Report, rate: f64) -> std::ops::Range<f64> {
    let (lo, hi) = report
        .rows
        .iter()
        .map(|r| time(r, rate))
        .fold((f64::INFINITY, f64::NEG_INFINITY), |(lo, hi), t| {
            (lo.min(t), hi.max(t))
        });
    if hi > lo {
        lo..hi
    } else {
        let pad = 0.5 / rate;
        lo - pad..hi + pad
    }
}

/// A padded linear range around the finite values, never empty, with room
/// at the top for the legend.
fn value_range(values: impl Iterator<Item = f64>) -> std::ops::Range<f64> {
    let (lo, hi) = values
        .filter(|v| v.is_finite())
        .fold((f64::INFINITY, f64::NEG_INFINITY), |(lo, hi), v| {
            (lo.min(v), hi.max(v))
        });
    if !lo.is_finite() {
        return -1.0..1.0;
    }
    let span = hi - lo;
    let pad = if span > 0.0 {
        0.08 * span
    } else if lo != 0.0 {
        0.1 * lo.abs()
    } else {
        1.0
    };
    lo - pad..hi + 3.5 * pad
}

/// Tick labels of a linear axis spanning `span`: fixed-point with as many
/// decimals as the tick step needs, scientific when that would be more
/// than four, and an exact "0" for the tick at (numerically) zero.
fn tick_label(v: f64, span: f64) -> String {
    if span > 0.0 && v.abs() < 1e-9 * span {
        return "0".into();
    }
    let step = span / 8.0;
    let decimals = if step > 0.0 {
        (-step.log10().floor()).max(0.0) as usize
    } else {
        1
    };
    if decimals > 4 || v.abs() >= 1e5 {
        format!("{v:.1e}")
    } else {
        format!("{v:.decimals$}")
    }
}

/// Finite `(t, v)` points of one curve.
fn points<'a>(
    report: &'a Report,
    rate: f64,
    f: impl Fn(&SampleRow) -> f64 + 'a,
) -> impl Iterator<Item = (f64, f64)> + Clone + 'a {
    let f: std::rc::Rc<dyn Fn(&SampleRow) -> f64 + 'a> = std::rc::Rc::new(f);
    report
        .rows
        .iter()
        .map(move |r| (time(r, rate), f(r)))
        .filter(|(_, v)| v.is_finite())
}

const TITLE_SIZE: u32 = 30;
const PANEL_TITLE_SIZE: u32 = 22;
const LABEL_SIZE: u32 = 17;

fn core_color() -> RGBColor {
    RGBColor(31, 119, 180)
}
fn ref_color() -> RGBColor {
    RGBColor(214, 39, 40)
}

/// Figures (a) and (b): estimate, reference and truth of `channels`, one
/// panel each on a `grid` = (rows, columns) layout.
fn draw_tracks(
    root: &DrawingArea<BitMapBackend<'_>, Shift>,
    report: &Report,
    rate: f64,
    channels: &[usize],
    grid: (usize, usize),
    title: &str,
) -> Result<(), String> {
    root.fill(&WHITE).text()?;
    let body = root
        .margin(10, 6, 6, 10)
        .titled(title, (FAMILY, TITLE_SIZE).into_font())
        .text()?;
    let panels = body.split_evenly(grid);
    let tr = time_range(report, rate);
    for (panel, &j) in panels.iter().zip(channels) {
        let yr = value_range(
            report
                .rows
                .iter()
                .flat_map(|r| [r.x[j], r.x_ref[j], r.truth[j]]),
        );
        let span = yr.end - yr.start;
        let mut chart = ChartBuilder::on(panel)
            .caption(pretty(j), (FAMILY, PANEL_TITLE_SIZE).into_font())
            .margin(12)
            .x_label_area_size(42)
            .y_label_area_size(90)
            .build_cartesian_2d(tr.clone(), yr)
            .text()?;
        chart
            .configure_mesh()
            .x_desc("time (s)")
            .y_desc(label(j))
            .y_label_formatter(&|v| tick_label(*v, span))
            .label_style((FAMILY, LABEL_SIZE).into_font())
            .axis_desc_style((FAMILY, LABEL_SIZE).into_font())
            .light_line_style(RGBColor(235, 235, 235))
            .draw()
            .text()?;
        // The reference wide and the core thin on top of it, so where they
        // agree the core shows with a red outline; the truth last.
        chart
            .draw_series(LineSeries::new(
                points(report, rate, move |r| r.x_ref[j]),
                ref_color().stroke_width(3),
            ))
            .text()?
            .label("f64 reference")
            .legend(|(x, y)| PathElement::new([(x, y), (x + 24, y)], ref_color().stroke_width(3)));
        chart
            .draw_series(LineSeries::new(
                points(report, rate, move |r| r.x[j]),
                core_color().stroke_width(1),
            ))
            .text()?
            .label("core")
            .legend(|(x, y)| PathElement::new([(x, y), (x + 24, y)], core_color().stroke_width(2)));
        chart
            .draw_series(LineSeries::new(
                points(report, rate, move |r| r.truth[j]),
                BLACK.stroke_width(2),
            ))
            .text()?
            .label("truth")
            .legend(|(x, y)| PathElement::new([(x, y), (x + 24, y)], BLACK.stroke_width(2)));
        chart
            .configure_series_labels()
            .position(SeriesLabelPosition::UpperRight)
            .label_font((FAMILY, LABEL_SIZE).into_font())
            .background_style(WHITE.mix(0.85))
            .border_style(BLACK)
            .draw()
            .text()?;
    }
    Ok(())
}

/// Figure (c): the paper's percent error on the moving samples of `v_z` and
/// `w_z`, log scale. Exact zeros cannot be drawn on a log axis and are drawn
/// on its bottom edge.
fn draw_pct_error(
    root: &DrawingArea<BitMapBackend<'_>, Shift>,
    report: &Report,
    rate: f64,
) -> Result<(), String> {
    root.fill(&WHITE).text()?;
    let body = root
        .margin(10, 6, 6, 10)
        .titled(
            "Percent error vs f64 reference on moving samples: 100 |x_core - x_f64| / |x_f64|",
            (FAMILY, TITLE_SIZE - 4).into_font(),
        )
        .text()?;
    let channels = [2usize, 5];
    let colors = [core_color(), ref_color()];
    // Per channel: runs of consecutive moving samples, (t, pct).
    let mut runs: Vec<Vec<Vec<(f64, f64)>>> = Vec::new();
    for &j in &channels {
        let mut ch_runs: Vec<Vec<(f64, f64)>> = Vec::new();
        let mut cur: Vec<(f64, f64)> = Vec::new();
        for r in &report.rows {
            let pct = stats::percent_error(r.x[j], r.x_ref[j]);
            if benchtop::is_moving(&r.truth, j) && pct.is_finite() {
                cur.push((time(r, rate), pct));
            } else if !cur.is_empty() {
                ch_runs.push(std::mem::take(&mut cur));
            }
        }
        if !cur.is_empty() {
            ch_runs.push(cur);
        }
        runs.push(ch_runs);
    }
    let positive = runs
        .iter()
        .flatten()
        .flatten()
        .map(|&(_, p)| p)
        .filter(|&p| p > 0.0);
    let (lo, hi) = positive.fold((f64::INFINITY, f64::NEG_INFINITY), |(lo, hi), p| {
        (lo.min(p), hi.max(p))
    });
    let (ylo, yhi) = if lo.is_finite() {
        // Two decades above the largest value leave room for the legend.
        let ylo = 10f64.powf(lo.log10().floor());
        let yhi = 10f64.powf(hi.log10().floor() + 2.0);
        (ylo, yhi)
    } else {
        (1e-9, 1.0)
    };
    let floor = ylo;
    let mut chart = ChartBuilder::on(&body)
        .margin(16)
        .x_label_area_size(48)
        .y_label_area_size(100)
        .build_cartesian_2d(time_range(report, rate), (ylo..yhi).log_scale())
        .text()?;
    chart
        .configure_mesh()
        .x_desc("time (s)")
        .y_desc("percent error (%)")
        .y_label_formatter(&|v| format!("{v:.0e}"))
        .label_style((FAMILY, LABEL_SIZE + 2).into_font())
        .axis_desc_style((FAMILY, LABEL_SIZE + 2).into_font())
        .light_line_style(RGBColor(235, 235, 235))
        .draw()
        .text()?;
    for ((k, &j), ch_runs) in channels.iter().enumerate().zip(&runs) {
        let color = colors[k];
        let m = &report.metrics.channels[j];
        let name = if m.moving > 0 {
            format!(
                "{}: max {:.2e} %, mean {:.2e} % ({} moving samples)",
                pretty(j),
                m.max_pct,
                m.mean_pct,
                m.moving
            )
        } else {
            format!("{}: no moving samples", pretty(j))
        };
        let clamp = move |(t, p): (f64, f64)| (t, p.max(floor));
        let mut first = true;
        for run in ch_runs {
            let anno = if run.len() == 1 {
                chart
                    .draw_series(
                        run.iter()
                            .map(|&q| Circle::new(clamp(q), 3, color.filled())),
                    )
                    .text()?
            } else {
                chart
                    .draw_series(LineSeries::new(
                        run.iter().map(|&q| clamp(q)),
                        color.stroke_width(2),
                    ))
                    .text()?
            };
            if first {
                anno.label(name.clone()).legend(move |(x, y)| {
                    PathElement::new([(x, y), (x + 24, y)], color.stroke_width(2))
                });
                first = false;
            }
        }
    }
    chart
        .configure_series_labels()
        .position(SeriesLabelPosition::UpperRight)
        .label_font((FAMILY, LABEL_SIZE + 2).into_font())
        .background_style(WHITE.mix(0.85))
        .border_style(BLACK)
        .draw()
        .text()?;
    Ok(())
}

/// Figure (d): per channel, `x_core - x_true` and `+-3 sqrt(P_jj)`.
fn draw_sigma(
    root: &DrawingArea<BitMapBackend<'_>, Shift>,
    report: &Report,
    rate: f64,
) -> Result<(), String> {
    root.fill(&WHITE).text()?;
    let body = root
        .margin(10, 6, 6, 10)
        .titled(
            "Error against truth with its 3-sigma envelope (sigma_j = sqrt(P_jj) of the core)",
            (FAMILY, TITLE_SIZE - 4).into_font(),
        )
        .text()?;
    let panels = body.split_evenly((3, 2));
    let tr = time_range(report, rate);
    // Row-major panels: left column v, right column w.
    let order = [0usize, 3, 1, 4, 2, 5];
    for (panel, &j) in panels.iter().zip(&order) {
        let sigma3 = move |r: &SampleRow| 3.0 * r.p[(j, j)].sqrt();
        let yr = value_range(report.rows.iter().flat_map(|r| {
            let s = sigma3(r);
            [r.x[j] - r.truth[j], s, -s]
        }));
        let span = yr.end - yr.start;
        let within = report.metrics.channels[j].within_3sigma;
        let mut chart = ChartBuilder::on(panel)
            .caption(
                format!("{}: {:.1} % within 3 sigma", pretty(j), 100.0 * within),
                (FAMILY, PANEL_TITLE_SIZE - 2).into_font(),
            )
            .margin(10)
            .x_label_area_size(36)
            .y_label_area_size(90)
            .build_cartesian_2d(tr.clone(), yr)
            .text()?;
        chart
            .configure_mesh()
            .x_desc("time (s)")
            .y_desc(format!("error {}", label(j)))
            .y_label_formatter(&|v| tick_label(*v, span))
            .label_style((FAMILY, LABEL_SIZE - 2).into_font())
            .axis_desc_style((FAMILY, LABEL_SIZE - 2).into_font())
            .light_line_style(RGBColor(235, 235, 235))
            .draw()
            .text()?;
        chart
            .draw_series(LineSeries::new(
                points(report, rate, move |r| r.x[j] - r.truth[j]),
                core_color().stroke_width(1),
            ))
            .text()?
            .label("core - truth")
            .legend(|(x, y)| PathElement::new([(x, y), (x + 24, y)], core_color().stroke_width(2)));
        chart
            .draw_series(LineSeries::new(
                points(report, rate, sigma3),
                ref_color().stroke_width(2),
            ))
            .text()?
            .label("+-3 sigma")
            .legend(|(x, y)| PathElement::new([(x, y), (x + 24, y)], ref_color().stroke_width(2)));
        chart
            .draw_series(LineSeries::new(
                points(report, rate, move |r| -sigma3(r)),
                ref_color().stroke_width(2),
            ))
            .text()?;
        chart
            .configure_series_labels()
            .position(SeriesLabelPosition::UpperRight)
            .label_font((FAMILY, LABEL_SIZE - 2).into_font())
            .background_style(WHITE.mix(0.85))
            .border_style(BLACK)
            .draw()
            .text()?;
    }
    Ok(())
}
