//! Tests of the bench-top figures: four valid PNGs of the documented size
//! with something drawn on them, and errors that leave no partial output.

use std::path::Path;

use ivisnav::plots::{
    load_font, read_font, write_benchtop_plots, PlotError, DEFAULT_FONT_PATH, FILE_NAMES, FONT_ENV,
    FONT_PACKAGE, PLOT_HEIGHT, PLOT_WIDTH,
};
use ivisnav_model::bench::{Report, SampleRow};
use ivisnav_model::benchtop::{VZ_PEAK, WZ_PEAK};
use ivisnav_model::evaluate::{evaluate, SampleResult};
use nalgebra::{Matrix6, Vector6};

/// A deterministic value in [-1, 1).
fn noise(i: u64, j: usize) -> f64 {
    let mut z = i
        .wrapping_mul(0x9E37_79B9_7F4A_7C15)
        .wrapping_add(j as u64 * 0xBF58_476D_1CE4_E5B9);
    z ^= z >> 31;
    z = z.wrapping_mul(0x94D0_49BB_1331_11EB);
    z ^= z >> 29;
    (z >> 11) as f64 / (1u64 << 52) as f64 - 1.0
}

/// A trapezoid from 0 to `peak` and back over `n` samples.
fn ramp(i: u64, n: u64, peak: f64) -> f64 {
    let q = n / 4;
    let k = i.min(n - 1 - i) as f64;
    peak * (k / q as f64).min(1.0)
}

/// `n` samples at 1 kHz: v_z and w_z move (w_z reversed), the others rest.
fn synthetic_report(n: u64) -> Report {
    let sig = [2e-3, 2e-3, 1e-3, 4e-3, 4e-3, 3e-3];
    let mut rows = Vec::new();
    let mut results = Vec::new();
    for i in 0..n {
        let mut truth = Vector6::zeros();
        truth[2] = ramp(i, n, VZ_PEAK);
        truth[5] = -ramp(i, n, WZ_PEAK);
        let x_ref = Vector6::from_fn(|j, _| truth[j] + sig[j] * noise(i, j));
        let x = Vector6::from_fn(|j, _| {
            // Sample 7 is exact, to exercise the log-axis floor.
            if i == 7 {
                x_ref[j]
            } else {
                x_ref[j] * (1.0 + 1e-7 * noise(i, j + 6))
            }
        });
        let p = Matrix6::from_diagonal(&Vector6::from_fn(|j, _| sig[j] * sig[j]));
        rows.push(SampleRow {
            sample: i,
            x,
            p,
            cycles: 589,
            x_ref,
            truth,
            bit_exact: true,
        });
        results.push(SampleResult {
            sample: i,
            x,
            p,
            x_ref,
            p_ref: p,
            truth,
        });
    }
    Report {
        metrics: evaluate(&results),
        rows,
        mismatches: 0,
        first_mismatch: None,
        cycles: (589, 589),
    }
}

/// Names of the entries of a directory.
fn entries(dir: &Path) -> Vec<String> {
    let mut v: Vec<String> = std::fs::read_dir(dir)
        .unwrap()
        .map(|e| e.unwrap().file_name().to_string_lossy().into_owned())
        .collect();
    v.sort();
    v
}

#[test]
fn writes_four_valid_pngs() {
    let report = synthetic_report(400);
    assert!(report.metrics.channels[2].moving > 100);
    let tmp = tempfile::tempdir().unwrap();
    let dir = tmp.path().join("figs");
    let paths = write_benchtop_plots(&report, &dir, 1000.0).expect("plots written");
    assert_eq!(paths.len(), 4);
    let mut sorted_names: Vec<String> = FILE_NAMES.iter().map(|s| s.to_string()).collect();
    sorted_names.sort();
    assert_eq!(
        entries(&dir),
        sorted_names,
        "only the four figures, no temp files"
    );
    for (p, name) in paths.iter().zip(FILE_NAMES) {
        assert_eq!(p, &dir.join(name));
        let bytes = std::fs::read(p).unwrap();
        assert_eq!(&bytes[..8], b"\x89PNG\r\n\x1a\n", "{name}: PNG signature");
        assert_eq!(&bytes[12..16], b"IHDR");
        let w = u32::from_be_bytes(bytes[16..20].try_into().unwrap());
        let h = u32::from_be_bytes(bytes[20..24].try_into().unwrap());
        assert_eq!((w, h), (PLOT_WIDTH, PLOT_HEIGHT), "{name}: size");

        // Full decode (checks every chunk CRC and the zlib stream).
        let dec = png::Decoder::new(std::io::Cursor::new(&bytes));
        let mut reader = dec.read_info().expect("header");
        let mut buf = vec![0; reader.output_buffer_size()];
        let info = reader.next_frame(&mut buf).expect("image data");
        assert_eq!((info.width, info.height), (PLOT_WIDTH, PLOT_HEIGHT));
        assert_eq!(info.color_type, png::ColorType::Rgb);
        let px = &buf[..info.buffer_size()];
        let pixels = px.len() / 3;
        let white = px.chunks(3).filter(|c| c == &[255, 255, 255]).count();
        let dark = px.chunks(3).filter(|c| c.iter().all(|&v| v < 80)).count();
        let blue = px
            .chunks(3)
            .filter(|c| c[2] > 150 && c[0] < 80 && c[1] > 90 && c[1] < 150)
            .count();
        let red = px
            .chunks(3)
            .filter(|c| c[0] > 180 && c[1] < 80 && c[2] < 80)
            .count();
        assert!(white > pixels / 2, "{name}: mostly white background");
        assert!(
            dark > 2000,
            "{name}: text and axes drawn ({dark} dark pixels)"
        );
        assert!(
            blue > 500,
            "{name}: the core's curve is drawn ({blue} pixels)"
        );
        assert!(red > 500, "{name}: the red curve is drawn ({red} pixels)");
    }
    // To look at the figures: IVISNAV_PLOTS_DIR=/tmp/figs cargo test ...
    if let Some(keep) = std::env::var_os("IVISNAV_PLOTS_DIR") {
        write_benchtop_plots(&report, Path::new(&keep), 1000.0).expect("plots kept");
    }
}

#[test]
fn overwrites_previous_figures() {
    let tmp = tempfile::tempdir().unwrap();
    let stale = tmp.path().join(FILE_NAMES[0]);
    std::fs::write(&stale, b"stale").unwrap();
    write_benchtop_plots(&synthetic_report(50), tmp.path(), 1000.0).expect("plots written");
    let bytes = std::fs::read(&stale).unwrap();
    assert_eq!(&bytes[..4], b"\x89PNG");
}

#[test]
fn single_sample_and_nan_are_drawn() {
    let mut report = synthetic_report(1);
    report.rows[0].x[0] = f64::NAN;
    report.rows[0].p[(1, 1)] = -1.0;
    let tmp = tempfile::tempdir().unwrap();
    let paths = write_benchtop_plots(&report, tmp.path(), 1000.0).expect("plots written");
    assert_eq!(paths.len(), 4);
}

#[test]
fn unwritable_directory_fails_without_output() {
    let tmp = tempfile::tempdir().unwrap();
    // A directory below a regular file cannot be created, even by root.
    let file = tmp.path().join("not_a_dir");
    std::fs::write(&file, b"x").unwrap();
    let err = write_benchtop_plots(&synthetic_report(50), &file.join("figs"), 1000.0)
        .expect_err("cannot create the directory");
    assert!(matches!(err, PlotError::Io { .. }), "{err:?}");
    assert_eq!(entries(tmp.path()), ["not_a_dir"]);
}

#[test]
fn failure_midway_removes_earlier_figures() {
    let tmp = tempfile::tempdir().unwrap();
    // A directory in the way of the third figure makes its rename fail
    // after the first two were written.
    let blocker = tmp.path().join(FILE_NAMES[2]);
    std::fs::create_dir(&blocker).unwrap();
    std::fs::write(blocker.join("keep"), b"x").unwrap();
    let err = write_benchtop_plots(&synthetic_report(50), tmp.path(), 1000.0)
        .expect_err("rename onto a directory fails");
    match &err {
        PlotError::Io { path, .. } => assert_eq!(path, &blocker),
        e => panic!("unexpected {e:?}"),
    }
    assert_eq!(
        entries(tmp.path()),
        [FILE_NAMES[2]],
        "no figure and no temporary file left"
    );
    assert_eq!(entries(&blocker), ["keep"]);
}

#[test]
fn bad_inputs_are_rejected() {
    let tmp = tempfile::tempdir().unwrap();
    let mut empty = synthetic_report(3);
    empty.rows.clear();
    assert!(matches!(
        write_benchtop_plots(&empty, tmp.path(), 1000.0),
        Err(PlotError::Empty)
    ));
    for rate in [0.0, -1.0, f64::NAN, f64::INFINITY] {
        assert!(matches!(
            write_benchtop_plots(&synthetic_report(3), tmp.path(), rate),
            Err(PlotError::SampleRate(_))
        ));
    }
    assert!(entries(tmp.path()).is_empty());
}

#[test]
fn missing_font_names_file_and_package() {
    let missing = Path::new("/nonexistent/fonts/NoSuchFont.ttf");
    let err = read_font(missing).expect_err("no such file");
    assert!(matches!(err, PlotError::FontMissing { .. }), "{err:?}");
    let msg = err.to_string();
    assert!(msg.contains("/nonexistent/fonts/NoSuchFont.ttf"), "{msg}");
    assert!(msg.contains("apt-get install fonts-dejavu-core"), "{msg}");
    assert!(msg.contains(FONT_ENV), "{msg}");

    let tmp = tempfile::tempdir().unwrap();
    let not_font = tmp.path().join("x.ttf");
    std::fs::write(&not_font, b"this is not a font file at all").unwrap();
    match read_font(&not_font) {
        Err(PlotError::FontInvalid { path }) => assert_eq!(path, not_font),
        r => panic!("unexpected {r:?}"),
    }
    assert_eq!(FONT_PACKAGE, "fonts-dejavu-core");
}

#[test]
fn default_font_is_readable_here() {
    let bytes = read_font(Path::new(DEFAULT_FONT_PATH)).expect("fonts-dejavu-core installed");
    assert!(bytes.len() > 100_000);
    load_font(Path::new(DEFAULT_FONT_PATH)).expect("registers");
}
