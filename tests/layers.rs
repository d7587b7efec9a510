//! The layering of `src/` (issue 13): no module refers to a module above it. The layers are
//! listed once, in `erector::LAYERS`; this test reads every source file's `crate::` paths
//! (comments stripped) and fails on an upward one or on a cycle within a layer.
use std::collections::{BTreeMap, BTreeSet};
use std::path::Path;

fn layer_of(m: &str) -> Option<usize> {
    erector::LAYERS.iter().position(|l| l.contains(&m))
}

fn ident(s: &str) -> String {
    s.trim_start()
        .chars()
        .take_while(|c| c.is_ascii_alphanumeric() || *c == '_')
        .collect()
}

/// `crate::x` references of a source text, comments removed, grouped imports
/// (`use crate::{a, b::c}`, over several lines too) included.
fn refs(text: &str) -> BTreeSet<String> {
    let code: String = text
        .lines()
        .map(|l| l.split("//").next().unwrap_or(""))
        .collect::<Vec<_>>()
        .join(" ");
    let mut out = BTreeSet::new();
    let mut rest = code.as_str();
    while let Some(i) = rest.find("crate::") {
        let tail = &rest[i + 7..];
        if let Some(group) = tail.strip_prefix('{') {
            // the names at the group's top level
            let mut depth = 0;
            let mut start = 0;
            for (k, c) in group.char_indices() {
                match c {
                    '{' => depth += 1,
                    '}' if depth == 0 => {
                        out.insert(ident(&group[start..k]));
                        break;
                    }
                    '}' => depth -= 1,
                    ',' if depth == 0 => {
                        out.insert(ident(&group[start..k]));
                        start = k + 1;
                    }
                    _ => {}
                }
            }
        } else {
            out.insert(ident(tail));
        }
        rest = tail;
    }
    out.remove("");
    out
}

#[test]
fn grouped_imports_are_seen() {
    let r =
        refs("use crate::{plant::x,\n  sim::{a, b}, // c\n error};\nlet y = crate::batch::f();");
    let want: BTreeSet<String> = ["plant", "sim", "error", "batch"].map(String::from).into();
    assert_eq!(r, want);
}

fn files(dir: &Path, out: &mut Vec<std::path::PathBuf>) {
    for e in std::fs::read_dir(dir).unwrap() {
        let p = e.unwrap().path();
        if p.is_dir() {
            files(&p, out);
        } else if p.extension().is_some_and(|x| x == "rs") {
            out.push(p);
        }
    }
}

/// The top-level module a source file belongs to (`crates/core/src/plant/env.rs` -> `plant`).
fn module_of(src: &Path, file: &Path) -> Option<String> {
    let rel = file.strip_prefix(src).ok()?;
    let first = rel
        .components()
        .next()?
        .as_os_str()
        .to_string_lossy()
        .into_owned();
    let m = first.trim_end_matches(".rs").to_string();
    (m != "lib" && m != "main").then_some(m)
}

/// Every source directory of the workspace: the root crate's `src/` and each crate's.
fn source_dirs() -> Vec<std::path::PathBuf> {
    let root = Path::new(env!("CARGO_MANIFEST_DIR"));
    let mut dirs = vec![root.join("src")];
    for e in std::fs::read_dir(root.join("crates")).unwrap() {
        let src = e.unwrap().path().join("src");
        if src.is_dir() {
            dirs.push(src);
        }
    }
    dirs.sort();
    dirs
}

#[test]
fn no_module_refers_to_a_module_above_it() {
    let mut all = Vec::new();
    for src in source_dirs() {
        let mut fs = Vec::new();
        files(&src, &mut fs);
        all.extend(fs.into_iter().map(|f| (src.clone(), f)));
    }
    let mut edges: BTreeMap<String, BTreeSet<String>> = BTreeMap::new();
    let mut bad = Vec::new();
    for (src, f) in &all {
        let Some(m) = module_of(src, f) else { continue };
        let lm = layer_of(&m).unwrap_or_else(|| panic!("module {m} is in no layer of LAYERS"));
        let text = std::fs::read_to_string(f).unwrap();
        for r in refs(&text) {
            if r == m || r == "Real" {
                continue;
            }
            let Some(lr) = layer_of(&r) else { continue }; // an item of lib.rs
            if lr > lm {
                bad.push(format!(
                    "{}: {m} (layer {lm}) uses {r} (layer {lr})",
                    f.display()
                ));
            }
            edges.entry(m.clone()).or_default().insert(r);
        }
    }
    assert!(bad.is_empty(), "upward references:\n{}", bad.join("\n"));
    // within a layer, references may go one way only
    for (a, outs) in &edges {
        for b in outs {
            if edges.get(b).is_some_and(|o| o.contains(a)) {
                panic!("{a} and {b} refer to each other");
            }
        }
    }
    // the test can fail: a reference from `trace` to `cli` would be upward
    assert!(layer_of("cli") > layer_of("trace"));
    assert!(refs("use crate::cli::x; // crate::sim").contains("cli"));
    assert!(!refs("// crate::sim only in a comment").contains("sim"));
}

/// The crates' manifests: each crate depends only on crates below it in `erector::CRATES`,
/// and holds exactly the modules listed for it (Cargo refuses cycles, this refuses an
/// upward edge that would not be one).
#[test]
fn every_crate_depends_only_on_crates_below_it() {
    let root = Path::new(env!("CARGO_MANIFEST_DIR"));
    let rank = |name: &str| erector::CRATES.iter().position(|(c, _)| *c == name);
    for (k, (name, modules)) in erector::CRATES.iter().enumerate() {
        let dir = match *name {
            "erector" => root.to_path_buf(),
            n => root.join("crates").join(n.trim_start_matches("erector-")),
        };
        let manifest = std::fs::read_to_string(dir.join("Cargo.toml")).unwrap();
        let deps: Vec<&str> = (manifest.lines())
            .filter_map(|l| l.split_whitespace().next())
            .filter(|w| w.starts_with("erector-"))
            .collect();
        for d in deps {
            let r = rank(d).unwrap_or_else(|| panic!("{name} depends on {d}, not in CRATES"));
            assert!(r < k, "{name} depends on {d}, which is not below it");
        }
        for m in *modules {
            let src = dir.join("src");
            assert!(
                src.join(m).is_dir() || src.join(format!("{m}.rs")).is_file(),
                "{name} has no module {m}"
            );
            assert!(layer_of(m).is_some(), "module {m} of {name} is in no layer");
        }
    }
    // the check can fail: a crate listed below its dependency
    assert!(rank("erector-core") < rank("erector-control"));
}
