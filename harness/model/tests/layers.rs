//! The crate's layers (lib.rs): every module imports only modules of its
//! own layer or of the layers before it, so no module imports one that
//! imports it. Test code (after `#[cfg(test)]`) and comments are left out:
//! a module's tests may compare it with a later layer.

use std::collections::BTreeMap;
use std::path::Path;

const LAYERS: &[(&str, &[&str])] = &[
    ("arith", &["fp32", "fixed", "tri", "softfloat_ref"]),
    ("engine", &["fpe"]),
    ("model", &["core_model"]),
    ("problem", &["sensor", "reference"]),
    (
        "device",
        &[
            "regs",
            "bus",
            "quantize",
            "precision",
            "driver",
            "model_device",
        ],
    ),
    ("data", &["csvio", "benchtop"]),
    ("campaign", &["generators", "cases", "fpvec"]),
    ("report", &["stats", "evaluate", "bench", "funcov"]),
    ("", &["rtl_gen"]),
];

/// The code of module `m` in a layer folder: `m.rs`, or every file of a
/// folder `m/` but its `tests.rs` (test code, like what follows
/// `#[cfg(test)]`).
fn module_sources(folder: &Path, m: &str) -> Vec<(std::path::PathBuf, String)> {
    let read = |p: std::path::PathBuf| {
        let text = std::fs::read_to_string(&p).unwrap_or_else(|e| panic!("{}: {e}", p.display()));
        (p, text)
    };
    let file = folder.join(format!("{m}.rs"));
    let dir = folder.join(m);
    if dir.is_dir() {
        assert!(
            !file.exists(),
            "{} and {} both exist",
            file.display(),
            dir.display()
        );
        let mut out: Vec<_> = std::fs::read_dir(&dir)
            .unwrap_or_else(|e| panic!("{}: {e}", dir.display()))
            .flatten()
            .map(|e| e.path())
            .filter(|p| p.extension().is_some_and(|x| x == "rs") && !p.ends_with("tests.rs"))
            .map(read)
            .collect();
        out.sort();
        assert!(!out.is_empty(), "{}: no source", dir.display());
        out
    } else {
        vec![read(file)]
    }
}

/// The modules a source file names as `crate::<module>` in its code.
fn imports(text: &str) -> Vec<String> {
    let code = text.split("#[cfg(test)]").next().unwrap_or("");
    let mut out = Vec::new();
    for line in code.lines() {
        let l = line.trim_start();
        if l.starts_with("//") {
            continue;
        }
        let l = l.split("//").next().unwrap_or("");
        for (i, _) in l.match_indices("crate::") {
            let name: String = l[i + 7..]
                .chars()
                .take_while(|c| c.is_ascii_alphanumeric() || *c == '_')
                .collect();
            out.push(name);
        }
    }
    out
}

#[test]
fn every_module_imports_only_earlier_layers() {
    let src = Path::new(env!("CARGO_MANIFEST_DIR")).join("src");
    let mut layer_of: BTreeMap<&str, usize> = BTreeMap::new();
    for (k, (folder, mods)) in LAYERS.iter().enumerate() {
        if !folder.is_empty() {
            layer_of.insert(folder, k);
        }
        for m in *mods {
            layer_of.insert(m, k);
        }
    }
    let mut checked = 0;
    for (k, (folder, mods)) in LAYERS.iter().enumerate() {
        for m in *mods {
            for (path, text) in module_sources(&src.join(folder), m) {
                for dep in imports(&text) {
                    let Some(&dk) = layer_of.get(dep.as_str()) else {
                        panic!("{}: crate::{dep} is in no layer", path.display());
                    };
                    assert!(
                        dk <= k,
                        "{} (layer {folder}) imports crate::{dep} of a later layer ({})",
                        path.display(),
                        LAYERS[dk].0
                    );
                    if dk == k && dep != *m {
                        // within a layer: the later module may import the earlier
                        let pos = |x: &str| mods.iter().position(|y| *y == x);
                        if let (Some(a), Some(b)) = (pos(m), pos(&dep)) {
                            assert!(
                                b < a,
                                "{}: crate::{dep} comes later in its layer",
                                path.display()
                            );
                        }
                    }
                }
            }
            checked += 1;
        }
    }
    // every source file of the crate is in a layer
    let mut files = 0;
    for entry in std::fs::read_dir(&src).expect("src").flatten() {
        let p = entry.path();
        if p.is_dir() && p.file_name().is_some_and(|n| n != "bin") {
            files += std::fs::read_dir(&p)
                .expect("layer folder")
                .flatten()
                .filter(|e| e.file_name() != "mod.rs")
                .count();
        } else if p.extension().is_some_and(|x| x == "rs")
            && p.file_name().is_some_and(|n| n != "lib.rs")
        {
            files += 1;
        }
    }
    assert_eq!(files, checked, "a source file outside the layers");
}
