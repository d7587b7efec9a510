//! Sizes a reader can hold (issue 29): no Rust source file of the workspace over 400 lines,
//! no function over 120. Functions are found by their `fn` line and measured to the brace
//! that closes their body (braces in strings, chars and comments skipped).
use std::path::{Path, PathBuf};

const MAX_FILE_LINES: usize = 400;
const MAX_FN_LINES: usize = 120;

fn rust_files(dir: &Path, out: &mut Vec<PathBuf>) {
    for e in std::fs::read_dir(dir).unwrap() {
        let p = e.unwrap().path();
        let name = p.file_name().unwrap().to_string_lossy().into_owned();
        if p.is_dir() && name != "target" && !name.starts_with('.') {
            rust_files(&p, out);
        } else if name.ends_with(".rs") {
            out.push(p);
        }
    }
}

/// The workspace's Rust sources: src, crates, tests, benches, examples.
fn sources() -> Vec<PathBuf> {
    let root = Path::new(env!("CARGO_MANIFEST_DIR"));
    let mut out = Vec::new();
    for d in ["src", "crates", "tests", "benches", "examples"] {
        if root.join(d).is_dir() {
            rust_files(&root.join(d), &mut out);
        }
    }
    out
}

/// The text with string and char literals and comments blanked (their braces do not count).
fn code_only(text: &str) -> String {
    let b = text.as_bytes();
    let mut out = String::with_capacity(text.len());
    let mut i = 0;
    while i < b.len() {
        let c = b[i];
        if c == b'/' && b.get(i + 1) == Some(&b'/') {
            while i < b.len() && b[i] != b'\n' {
                i += 1;
            }
        } else if c == b'"' {
            i += 1;
            while i < b.len() && b[i] != b'"' {
                if b[i] == b'\\' {
                    i += 1;
                } else if b[i] == b'\n' {
                    out.push('\n');
                }
                i += 1;
            }
            i += 1;
        } else if c == b'\'' && b.get(i + 2) == Some(&b'\'') {
            i += 3; // 'x'
        } else if c == b'\'' && b.get(i + 1) == Some(&b'\\') {
            i += 4; // '\n', '\''
        } else {
            out.push(c as char);
            i += 1;
        }
    }
    out
}

/// `(name, first line, lines)` of every function with a body.
fn functions(text: &str) -> Vec<(String, usize, usize)> {
    let code = code_only(text);
    let lines: Vec<&str> = code.lines().collect();
    let mut out = Vec::new();
    for (k, l) in lines.iter().enumerate() {
        let t = l.trim_start();
        let Some(at) = t.find("fn ") else { continue };
        let head = &t[..at];
        let words_ok = head.split_whitespace().all(|w| {
            matches!(w, "pub" | "const" | "async" | "unsafe" | "extern") || w.starts_with("pub(")
        });
        if !words_ok {
            continue;
        }
        let name: String = t[at + 3..]
            .chars()
            .take_while(|c| c.is_alphanumeric() || *c == '_')
            .collect();
        // the body: from the first `{` after the signature (a `;` first: no body)
        let (mut depth, mut opened) = (0i32, false);
        'scan: for (j, l2) in lines.iter().enumerate().skip(k) {
            for ch in l2.chars() {
                match ch {
                    ';' if !opened => break 'scan,
                    '{' => {
                        depth += 1;
                        opened = true;
                    }
                    '}' => {
                        depth -= 1;
                        if opened && depth == 0 {
                            out.push((name.clone(), k + 1, j - k + 1));
                            break 'scan;
                        }
                    }
                    _ => {}
                }
            }
        }
    }
    out
}

#[test]
fn no_file_or_function_is_too_long() {
    let mut bad = Vec::new();
    for f in sources() {
        let text = std::fs::read_to_string(&f).unwrap();
        let n = text.lines().count();
        if n > MAX_FILE_LINES {
            bad.push(format!("{}: {n} lines", f.display()));
        }
        for (name, at, len) in functions(&text) {
            if len > MAX_FN_LINES {
                bad.push(format!("{}:{at}: fn {name}: {len} lines", f.display()));
            }
        }
    }
    assert!(bad.is_empty(), "over the limits:\n{}", bad.join("\n"));
}

/// The measure itself: a body's lines counted to its closing brace, braces in strings and
/// comments ignored, declarations without a body skipped.
#[test]
fn functions_are_measured_to_their_closing_brace() {
    let text = "pub fn a() {\n    let s = \"}\"; // }\n    if x { y }\n}\nfn b();\nfn c() { }\n";
    let f = functions(text);
    assert_eq!(
        f,
        vec![("a".to_string(), 1, 4), ("c".to_string(), 6, 1)],
        "{f:?}"
    );
}
