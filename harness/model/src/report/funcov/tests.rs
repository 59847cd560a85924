//! Unit tests of the functional-coverage library: sampling, errors,
//! ignored pairs, closure, goal-0 bins, merge, the JSON file, the text
//! report and the decade bins.

use super::bins::{decade_index, decade_names, decade_of};
use super::*;

/// A group `solve` with points `beacons` (6 goal 3, 7 and 8 goal 1, 9
/// informational) and `mode` (a, b goal 1), crossed with goal 1 and the
/// pair 8 x b ignored; and a group `bus` with one point. 12 goal bins:
/// 7 point bins, 5 cross bins (9 x a and 9 x b are informational, as 9 is).
fn model() -> Model {
    Model::new("test")
        .group(
            Covergroup::new("solve")
                .point(
                    Coverpoint::new("beacons")
                        .bin("6", 3)
                        .bins(["7", "8"], 1)
                        .bin("9", 0),
                )
                .point(Coverpoint::new("mode").bins(["a", "b"], 1))
                .cross(Cross::new("beacons_x_mode", "beacons", "mode", 1).ignore(
                    "8",
                    "b",
                    "mode b needs fewer beacons",
                )),
        )
        .group(Covergroup::new("bus").point(Coverpoint::new("op").bins(["read", "write"], 1)))
}

fn cov() -> Coverage {
    Coverage::new(model()).unwrap()
}

/// Samples that meet every goal of [`model`] but `solve.beacons 6` (2 of
/// 3 hits).
fn nearly_closed() -> Coverage {
    let mut c = cov();
    for (b, m) in [
        ("6", "a"),
        ("6", "b"),
        ("7", "a"),
        ("7", "b"),
        ("8", "a"),
        ("9", "a"),
        ("9", "b"),
    ] {
        c.sample("solve", &[("beacons", b), ("mode", m)]).unwrap();
    }
    c.sample("bus", &[("op", "read")]).unwrap();
    c.sample("bus", &[("op", "write")]).unwrap();
    c
}

#[test]
fn sampling_counts_bins_and_crosses() {
    let mut c = cov();
    c.sample("solve", &[("beacons", "7"), ("mode", "b")])
        .unwrap();
    c.sample("solve", &[("mode", "b"), ("beacons", "7")])
        .unwrap();
    c.sample("solve", &[("beacons", "6")]).unwrap();
    c.sample("solve", &[]).unwrap();
    assert_eq!(c.samples("solve"), Some(4));
    assert_eq!(c.samples("bus"), Some(0));
    assert_eq!(c.samples("nope"), None);
    assert_eq!(c.count("solve", "beacons", "7"), Some(2));
    assert_eq!(c.count("solve", "beacons", "6"), Some(1));
    assert_eq!(c.count("solve", "beacons", "8"), Some(0));
    assert_eq!(c.count("solve", "mode", "b"), Some(2));
    assert_eq!(c.count("solve", "mode", "a"), Some(0));
    // The cross is hit only when both of its points are in the sample.
    assert_eq!(c.cross_count("solve", "beacons_x_mode", "7", "b"), Some(2));
    assert_eq!(c.cross_count("solve", "beacons_x_mode", "6", "a"), Some(0));
    assert_eq!(c.cross_count("solve", "beacons_x_mode", "6", "b"), Some(0));
    assert_eq!(c.count("solve", "beacons", "10"), None);
    assert_eq!(c.count("solve", "nope", "6"), None);
    assert_eq!(c.cross_count("solve", "nope", "6", "a"), None);
    assert_eq!(c.cross_count("solve", "beacons_x_mode", "a", "6"), None);

    let g = c.cross_grid("solve", "beacons_x_mode").unwrap();
    assert_eq!(g.rows, ["6", "7", "8", "9"]);
    assert_eq!(g.cols, ["a", "b"]);
    assert_eq!(g.a, "beacons");
    assert_eq!(g.b, "mode");
    assert_eq!(g.goal, 1);
    assert_eq!(
        g.cells,
        vec![
            vec![Some(0), Some(0)],
            vec![Some(0), Some(2)],
            vec![Some(0), None],
            vec![Some(0), Some(0)],
        ]
    );
    assert!(g.is_hole(0, 0) && !g.is_hole(1, 1) && !g.is_hole(2, 1) && !g.is_hole(9, 9));
    assert_eq!(c.grids(), vec![g]);
    assert!(c.cross_grid("bus", "beacons_x_mode").is_none());
}

#[test]
fn unknown_names_are_typed_errors_and_change_nothing() {
    let mut c = cov();
    let before = c.clone();
    match c.sample("solv", &[("beacons", "6")]) {
        Err(CoverError::UnknownGroup { group }) => assert_eq!(group, "solv"),
        r => panic!("{r:?}"),
    }
    match c.sample("solve", &[("beacons", "6"), ("moda", "a")]) {
        Err(CoverError::UnknownPoint { group, point }) => {
            assert_eq!((group.as_str(), point.as_str()), ("solve", "moda"))
        }
        r => panic!("{r:?}"),
    }
    match c.sample("solve", &[("beacons", "6"), ("mode", "c")]) {
        Err(CoverError::UnknownBin { group, point, bin }) => assert_eq!(
            (group.as_str(), point.as_str(), bin.as_str()),
            ("solve", "mode", "c")
        ),
        r => panic!("{r:?}"),
    }
    match c.sample("solve", &[("mode", "a"), ("beacons", "6"), ("mode", "a")]) {
        Err(CoverError::RepeatedPoint { group, point }) => {
            assert_eq!((group.as_str(), point.as_str()), ("solve", "mode"))
        }
        r => panic!("{r:?}"),
    }
    // A point of another group is unknown here.
    assert!(matches!(
        c.sample("bus", &[("beacons", "6")]),
        Err(CoverError::UnknownPoint { .. })
    ));
    assert_eq!(c, before, "a failed sample changes no count");
    let msg = c.sample("solve", &[("mode", "c")]).unwrap_err().to_string();
    assert!(
        msg.contains("`solve`") && msg.contains("`mode`") && msg.contains("`c`"),
        "{msg}"
    );
}

#[test]
fn invalid_models_are_rejected() {
    let bad = |m: Model| match Coverage::new(m) {
        Err(CoverError::Model(e)) => e,
        r => panic!("{r:?}"),
    };
    let dup_group = model().group(Covergroup::new("bus"));
    assert_eq!(
        bad(dup_group),
        ModelError::DuplicateGroup {
            group: "bus".into()
        }
    );
    let mut m = model();
    m.groups[1].crosses.push(Cross::new("op", "op", "op", 1));
    assert!(matches!(bad(m), ModelError::DuplicateItem { name, .. } if name == "op"));
    let mut m = model();
    m.groups[1].points[0].bins.push(Bin {
        name: "read".into(),
        goal: 1,
    });
    assert!(matches!(bad(m), ModelError::DuplicateBin { bin, .. } if bin == "read"));
    let mut m = model();
    m.groups[1].points.push(Coverpoint::new("empty"));
    assert!(matches!(bad(m), ModelError::NoBins { point, .. } if point == "empty"));
    let mut m = model();
    m.groups[0].crosses[0].b = "mood".into();
    assert!(
        matches!(bad(m), ModelError::UnknownCrossPoint { cross, point, .. }
            if cross == "beacons_x_mode" && point == "mood")
    );
    let mut m = model();
    m.groups[0].crosses[0].b = "beacons".into();
    m.groups[0].crosses[0].ignore.clear();
    assert!(matches!(bad(m), ModelError::SelfCross { .. }));
    let mut m = model();
    m.groups[0].crosses[0] = m.groups[0].crosses[0].clone().ignore("6", "z", "why");
    assert!(
        matches!(bad(m), ModelError::UnknownIgnoreBin { point, bin, .. }
            if point == "mode" && bin == "z")
    );
    let mut m = model();
    m.groups[0].crosses[0] = m.groups[0].crosses[0].clone().ignore("8", "b", "again");
    assert!(matches!(bad(m), ModelError::DuplicateIgnore { a, b, .. } if a == "8" && b == "b"));
    let mut m = model();
    m.groups[0].points[1].bins[0].name.clear();
    assert!(matches!(bad(m), ModelError::EmptyName { what } if what.contains("`mode`")));
    assert!(model().validate().is_ok());
}

#[test]
fn ignored_pairs_are_left_out_of_the_totals() {
    let c = cov();
    let s = c.summary();
    // points: beacons 6, 7, 8 and mode a, b; bus read, write
    assert_eq!(s.point_bins, 7);
    // cross: 4 x 2 pairs, one ignored, two with the informational 9
    assert_eq!(s.cross_bins, 5);
    assert_eq!(s.ignored_bins, 1);
    // beacons 9, and its pairs 9 x a, 9 x b
    assert_eq!(s.info_bins, 3);
    assert_eq!((s.met(), s.total()), (0, 12));
    assert!(c.holes().iter().all(|h| h.bin != "8 x b"));
    assert!(c.holes().iter().all(|h| !h.bin.starts_with("9")));
    assert_eq!(c.holes().len(), 12);

    // Hitting the ignored pair counts it, but it never becomes a goal.
    let mut c = cov();
    c.sample("solve", &[("beacons", "8"), ("mode", "b")])
        .unwrap();
    assert_eq!(c.cross_count("solve", "beacons_x_mode", "8", "b"), Some(1));
    let s = c.summary();
    assert_eq!((s.cross_bins, s.cross_bins_met, s.ignored_hit), (5, 0, 1));
    let hits = c.ignored_hits();
    assert_eq!(hits.len(), 1);
    assert_eq!(
        (hits[0].item.as_str(), hits[0].bin.as_str()),
        ("beacons_x_mode", "8 x b")
    );
}

#[test]
fn closure_flips_when_the_last_hole_reaches_its_goal() {
    let mut c = nearly_closed();
    assert_eq!(c.summary().total(), 12);
    assert!(!c.is_closed());
    assert!(!c.summary().closed());
    assert_eq!(
        c.holes(),
        vec![Hole {
            group: "solve".into(),
            item: "beacons".into(),
            kind: HoleItem::Point,
            bin: "6".into(),
            count: 2,
            goal: 3,
        }]
    );
    assert_eq!(c.holes()[0].to_string(), "solve.beacons 6: 2 of 3");
    assert_eq!(
        c.summary().to_string(),
        "11 of 12 goal bins met (91.6 %), open"
    );
    // Samples that hit no hole leave it open.
    c.sample("solve", &[("beacons", "7")]).unwrap();
    c.sample("bus", &[("op", "read")]).unwrap();
    assert!(!c.is_closed());
    c.sample("solve", &[("beacons", "6")]).unwrap();
    assert!(c.is_closed());
    assert!(c.summary().closed());
    assert!(c.holes().is_empty());
    assert_eq!(
        c.summary().to_string(),
        "12 of 12 goal bins met (100.0 %), closed"
    );
    assert_eq!(c.summary().percent(), 100.0);
}

#[test]
fn goal_zero_bins_do_not_count() {
    // beacons 9 is informational, and so are its cross pairs: never a
    // hole, whatever the count.
    let c = cov();
    assert_eq!(c.summary().info_bins, 3);
    assert!(c
        .holes()
        .iter()
        .all(|h| h.item != "beacons" || h.bin != "9"));

    // A goal-0 cross: its pairs are informational too.
    let m = Model::new("m").group(
        Covergroup::new("g")
            .point(Coverpoint::new("p").bin("x", 1).bin("info", 0))
            .point(Coverpoint::new("q").bin("y", 0))
            .cross(Cross::new("pq", "p", "q", 0)),
    );
    let mut c = Coverage::new(m).unwrap();
    let s = c.summary();
    assert_eq!((s.total(), s.info_bins), (1, 4));
    assert!(!c.is_closed());
    c.sample("g", &[("p", "x")]).unwrap();
    assert!(c.is_closed());
    assert_eq!(
        c.summary().to_string(),
        "1 of 1 goal bins met (100.0 %), closed"
    );
    let g = c.cross_grid("g", "pq").unwrap();
    assert!(!g.is_hole(0, 0) && !g.is_hole(1, 0));

    // No goals at all: vacuously closed.
    let c = Coverage::new(Model::new("empty")).unwrap();
    assert!(c.is_closed());
    assert_eq!(
        c.summary().to_string(),
        "0 of 0 goal bins met (100.0 %), closed"
    );
}

#[test]
fn merge_adds_counts_and_rejects_another_model() {
    let mut a = nearly_closed();
    let mut b = cov();
    b.sample("solve", &[("beacons", "6"), ("mode", "a")])
        .unwrap();
    b.sample("bus", &[("op", "read")]).unwrap();
    assert!(!a.is_closed() && !b.is_closed());
    a.merge(&b).unwrap();
    assert!(a.is_closed());
    assert_eq!(a.samples("solve"), Some(8));
    assert_eq!(a.samples("bus"), Some(3));
    assert_eq!(a.count("solve", "beacons", "6"), Some(3));
    assert_eq!(a.count("solve", "mode", "a"), Some(5));
    assert_eq!(a.count("bus", "op", "read"), Some(2));
    assert_eq!(a.cross_count("solve", "beacons_x_mode", "6", "a"), Some(2));
    assert_eq!(a.cross_count("solve", "beacons_x_mode", "6", "b"), Some(1));

    // One bin goal changed: a different model.
    let mut m = model();
    m.groups[0].points[0].bins[2].goal = 5;
    let other = Coverage::new(m).unwrap();
    let before = a.clone();
    match a.merge(&other) {
        Err(CoverError::ModelMismatch { difference }) => {
            assert!(difference.contains("`beacons`"), "{difference}");
            assert!(difference.contains("`8`"), "{difference}");
            assert!(difference.contains("goal 1 vs 5"), "{difference}");
        }
        r => panic!("{r:?}"),
    }
    assert_eq!(a, before, "a failed merge adds nothing");
    // Other differences are named too.
    let mut m = model();
    m.groups[0].crosses[0].ignore[0].reason = "other".into();
    let err = a.merge(&Coverage::new(m).unwrap()).unwrap_err();
    assert!(err.to_string().contains("ignored pairs"), "{err}");
    let m = model().group(Covergroup::new("extra").point(Coverpoint::new("p").bin("x", 1)));
    let err = a.merge(&Coverage::new(m).unwrap()).unwrap_err();
    assert!(err.to_string().contains("2 groups vs 3"), "{err}");

    // Saturating.
    let mut x = cov();
    x.counts[1].points[0][0] = u64::MAX - 1;
    let mut y = cov();
    y.sample("bus", &[("op", "read")]).unwrap();
    y.sample("bus", &[("op", "read")]).unwrap();
    x.merge(&y).unwrap();
    assert_eq!(x.count("bus", "op", "read"), Some(u64::MAX));
}

#[test]
fn json_round_trip_preserves_everything() {
    let mut c = nearly_closed();
    c.sample("solve", &[("beacons", "8"), ("mode", "b")])
        .unwrap();
    c.sample("solve", &[("beacons", "9"), ("mode", "a")])
        .unwrap();
    let text = c.to_json();
    assert!(text.contains("\"format\": \"ivisnav-funcov\""), "{text}");
    assert!(text.contains("\"version\": 1"), "{text}");
    let back = Coverage::from_json(&text, "mem").unwrap();
    assert_eq!(back, c);
    assert_eq!(back.report_text(), c.report_text());
    assert_eq!(back.to_json(), text);
    assert_eq!(
        back.cross_count("solve", "beacons_x_mode", "8", "b"),
        Some(1)
    );
    assert_eq!(back.samples("solve"), c.samples("solve"));

    // And through a file, atomically.
    let dir = std::env::temp_dir().join(format!("ivisnav-funcov-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let path = dir.join("cov.json");
    std::fs::write(&path, "stale").unwrap();
    c.write(&path).unwrap();
    let read = Coverage::read(&path).unwrap();
    assert_eq!(read, c);
    let names: Vec<_> = std::fs::read_dir(&dir)
        .unwrap()
        .map(|e| e.unwrap().file_name())
        .collect();
    assert_eq!(names, ["cov.json"], "no temporary file left");
    // A file that is not there: an I/O error naming it.
    let missing = dir.join("missing.json");
    match Coverage::read(&missing) {
        Err(CoverError::Io { path, .. }) => assert_eq!(path, missing),
        r => panic!("{r:?}"),
    }
    // A write into a directory that is not there fails and leaves nothing.
    assert!(matches!(
        c.write(&dir.join("no_dir").join("x.json")),
        Err(CoverError::Io { .. })
    ));
    std::fs::remove_dir_all(&dir).unwrap();
}

#[test]
fn corrupted_json_names_origin_line_and_column() {
    let text = cov().to_json();
    // Break the first `"count": 0` with a stray character after the 0.
    let at = text.find("\"count\": 0").unwrap() + "\"count\": 0".len();
    let mut bad = text.clone();
    bad.insert(at, 'x');
    let line = text[..at].matches('\n').count() + 1;
    let line_start = text[..at].rfind('\n').map_or(0, |i| i + 1);
    let column = at - line_start + 1;
    match Coverage::from_json(&bad, "runs/a.json") {
        Err(CoverError::Json {
            origin,
            line: l,
            column: c,
            message,
        }) => {
            assert_eq!(origin, "runs/a.json");
            assert_eq!((l, c), (line, column), "{message}");
            assert!(!message.contains(" at line "), "{message}");
        }
        r => panic!("{r:?}"),
    }
    let err = Coverage::from_json(&bad, "runs/a.json").unwrap_err();
    assert!(
        err.to_string()
            .starts_with(&format!("runs/a.json:{line}:{column}: ")),
        "{err}"
    );

    // A wrong type: the position of the value.
    let bad = text.replacen("\"samples\": 0", "\"samples\": \"many\"", 1);
    let at = bad.find("\"many\"").unwrap();
    let line = bad[..at].matches('\n').count() + 1;
    match Coverage::from_json(&bad, "x") {
        Err(CoverError::Json {
            line: l, message, ..
        }) => {
            assert_eq!(l, line);
            assert!(message.contains("invalid type"), "{message}");
        }
        r => panic!("{r:?}"),
    }
    // An unknown field is an error too.
    let bad = text.replacen("\"samples\": 0", "\"samples\": 0, \"extra\": 1", 1);
    assert!(matches!(
        Coverage::from_json(&bad, "x"),
        Err(CoverError::Json { .. })
    ));
    // Truncated.
    assert!(matches!(
        Coverage::from_json(&text[..text.len() / 2], "x"),
        Err(CoverError::Json { .. })
    ));
}

#[test]
fn wrong_format_version_model_or_shape_are_their_own_errors() {
    let text = cov().to_json();
    match Coverage::from_json("{\"rows\": []}", "o") {
        Err(CoverError::Format { origin, found }) => {
            assert_eq!((origin.as_str(), found.as_str()), ("o", "missing"))
        }
        r => panic!("{r:?}"),
    }
    let other = text.replacen("ivisnav-funcov", "lcov", 1);
    assert!(matches!(
        Coverage::from_json(&other, "o"),
        Err(CoverError::Format { found, .. }) if found == "\"lcov\""
    ));
    assert!(matches!(
        Coverage::from_json("[1, 2]", "o"),
        Err(CoverError::Format { .. })
    ));
    let v2 = text.replacen("\"version\": 1", "\"version\": 2", 1);
    match Coverage::from_json(&v2, "o") {
        Err(e @ CoverError::Version { .. }) => {
            assert!(e.to_string().contains("version 2"), "{e}");
        }
        r => panic!("{r:?}"),
    }
    // A consistent file with an inconsistent model.
    let bad_model = text.replacen("\"a\": \"beacons\"", "\"a\": \"nobody\"", 1);
    match Coverage::from_json(&bad_model, "o") {
        Err(CoverError::FileModel { origin, source }) => {
            assert_eq!(origin, "o");
            assert!(matches!(*source, ModelError::UnknownCrossPoint { .. }));
        }
        r => panic!("{r:?}"),
    }
    // A cross count matrix missing a row.
    let mut file: serde_json::Value = serde_json::from_str(&text).unwrap();
    let counts = &mut file["groups"][0]["crosses"][0]["counts"];
    counts.as_array_mut().unwrap().pop();
    let short = serde_json::to_string_pretty(&file).unwrap();
    match Coverage::from_json(&short, "o") {
        Err(e @ CoverError::Counts { .. }) => {
            let msg = e.to_string();
            assert!(
                msg.contains("`beacons_x_mode`") && msg.contains("4 rows of 2"),
                "{msg}"
            );
        }
        r => panic!("{r:?}"),
    }
}

#[test]
fn report_text_has_bins_grid_summary_and_holes() {
    let mut c = cov();
    for (b, m) in [("6", "a"), ("6", "a"), ("7", "b"), ("8", "b"), ("9", "a")] {
        c.sample("solve", &[("beacons", b), ("mode", m)]).unwrap();
    }
    c.sample("bus", &[("op", "read")]).unwrap();
    let r = c.report_text();
    println!("{r}");
    assert!(r.starts_with("functional coverage `test`\n"), "{r}");
    assert!(r.contains("group `solve`: 5 samples"), "{r}");
    assert!(r.contains("group `bus`: 1 sample\n"), "{r}");
    assert!(
        r.contains("  point `beacons`\n    6  2 of 3  HOLE\n"),
        "{r}"
    );
    assert!(r.contains("    7  1 of 1  met\n"), "{r}");
    assert!(r.contains("    9       1  info\n"), "{r}");
    assert!(r.contains("    write  0 of 1  HOLE\n"), "{r}");
    assert!(
        r.contains("  cross `beacons_x_mode`: beacons x mode, goal 1 per pair\n"),
        "{r}"
    );
    // rows = beacons bins, columns = mode bins; '!' holes, '-' ignored
    let grid = [
        "    beacons \\ mode  a   b",
        "    6               2   0!",
        "    7               0!  1",
        "    8               0!  -",
        "    9               1   0",
        "    (! below goal, - ignored)",
        "    ignored 8 x b: mode b needs fewer beacons (but hit 1 time)",
        "",
    ]
    .join("\n");
    assert!(r.contains(&grid), "{r}");
    assert!(
        r.contains("\nsummary: 7 of 12 goal bins met (58.3 %), open\n"),
        "{r}"
    );
    assert!(
        r.contains("  point bins 5 of 7 met, cross bins 2 of 5 met, 3 informational, 1 ignored\n"),
        "{r}"
    );
    let holes = [
        "holes (5):",
        "  solve.beacons 6: 2 of 3",
        "  solve.beacons_x_mode 6 x b: 0 of 1",
        "  solve.beacons_x_mode 7 x a: 0 of 1",
        "  solve.beacons_x_mode 8 x a: 0 of 1",
        "  bus.op write: 0 of 1",
        "ignored cross bins that were hit (1):",
        "  solve.beacons_x_mode 8 x b: 1",
        "",
    ]
    .join("\n");
    assert!(r.ends_with(&holes), "{r}");

    let closed = {
        let mut c = nearly_closed();
        c.sample("solve", &[("beacons", "6")]).unwrap();
        c.report_text()
    };
    assert!(closed.contains("    (- ignored)\n"), "{closed}");
    assert!(closed.ends_with("closed\n  point bins 7 of 7 met, cross bins 5 of 5 met, 3 informational, 1 ignored\nholes: none\n"), "{closed}");
}

#[test]
fn doc_example_holds() {
    let model = Model::new("demo").group(
        Covergroup::new("solve")
            .point(Coverpoint::new("beacons").bins(["6", "7"], 1))
            .point(Coverpoint::new("mode").bin("a", 1).bin("b", 0))
            .cross(Cross::new("bxm", "beacons", "mode", 1).ignore("7", "b", "no such case")),
    );
    let mut cov = Coverage::new(model).unwrap();
    cov.sample("solve", &[("beacons", "6"), ("mode", "a")])
        .unwrap();
    let holes: Vec<String> = cov.holes().iter().map(|h| h.bin.clone()).collect();
    // (6 x b is informational: mode b is)
    assert_eq!(holes, ["7", "7 x a"]);
}

#[test]
fn decades() {
    assert_eq!(decade_names(3, 5), ["<1e3", "1e3", "1e4", ">=1e5"]);
    assert_eq!(decade_names(2, 2), ["<1e2", ">=1e2"]);
    assert_eq!(decade_names(2, 1), ["<1e2", ">=1e2"]);
    assert_eq!(decade_names(-1, 1), ["<1e-1", "1e-1", "1e0", ">=1e1"]);
    let of = |x: f64| decade_of(x, 3, 12);
    for (x, bin) in [
        (0.0, "<1e3"),
        (-0.0, "<1e3"),
        (5e-324, "<1e3"),
        (0.5, "<1e3"),
        (0.99e3, "<1e3"),
        (999.999_999_999_9, "<1e3"),
        (1e3, "1e3"),
        (1_000.000_000_000_1, "1e3"),
        (9.99e3, "1e3"),
        (9_999.999_999_999_9, "1e3"),
        (1e4, "1e4"),
        (1e11, "1e11"),
        (9.999_999_999_999e11, "1e11"),
        (1e12, ">=1e12"),
        (1e13, ">=1e12"),
        (f64::MAX, ">=1e12"),
        (f64::INFINITY, ">=1e12"),
    ] {
        assert_eq!(of(x).as_deref(), Some(bin), "{x:e}");
    }
    for x in [-1.0, -1e-300, f64::NEG_INFINITY, f64::NAN] {
        assert_eq!(of(x), None, "{x}");
    }
    // Every exact power of ten, and its neighbours, across the f64 range:
    // the boundaries are the literals, whatever log10 rounds to.
    for k in -300..=300 {
        let p: f64 = format!("1e{k}").parse().unwrap();
        let (lo, hi) = (-305, 305);
        let names = decade_names(lo, hi);
        let i = decade_index(p, lo, hi).unwrap();
        assert_eq!(names[i], format!("1e{k}"), "1e{k}");
        let below = f64::from_bits(p.to_bits() - 1);
        assert_eq!(
            names[decade_index(below, lo, hi).unwrap()],
            format!("1e{}", k - 1)
        );
        assert_eq!(decade_of(p, lo, hi).as_deref(), Some(names[i].as_str()));
    }
    // The index agrees with the names everywhere.
    for x in [0.0, 1.0, 2.5, 10.0, 99.0, 100.0, 1e7] {
        let names = decade_names(0, 3);
        assert_eq!(
            Some(names[decade_index(x, 0, 3).unwrap()].clone()),
            decade_of(x, 0, 3),
            "{x}"
        );
    }
}
