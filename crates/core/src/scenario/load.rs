//! Loading scenarios: TOML with `deny_unknown_fields`, `--set key.path=value` overrides
//! (the path must exist in the scenario with its defaults filled in), validation.
use super::{validate, ContactMode, Scenario};
use std::path::{Path, PathBuf};

/// A bad scenario: one line naming the file and the key.
#[derive(Debug, Clone, thiserror::Error)]
#[error("{}: {message}", file.display())]
pub struct ScenarioError {
    pub file: PathBuf,
    pub message: String,
    /// The file (this one or its base) and the OS error, when reading it failed for an
    /// environment reason (`error::environment_failure`): an I/O failure, exit 74.
    pub read_failed: Option<(PathBuf, i32)>,
    /// The scenario key the message names (`robot.q_start`), when it names one.
    pub key: Option<String>,
}

/// Bad input of kind `Scenario`, the error kept with its key; a file the OS failed to read
/// (too many open files) is an I/O failure naming it.
impl From<ScenarioError> for crate::error::Error {
    fn from(e: ScenarioError) -> Self {
        match e.read_failed {
            Some((f, os)) => crate::error::read_failed(f, os),
            None => {
                let key = e.key.clone();
                crate::error::Error::invalid(crate::error::InputKind::Scenario, key, e)
            }
        }
    }
}

pub(super) fn err(file: &Path, message: impl Into<String>) -> ScenarioError {
    let message = message.into();
    ScenarioError {
        file: file.into(),
        key: key_in(&message),
        message,
        read_failed: None,
    }
}

/// `err(file, message)` for a failed read of `read`, kept as an I/O failure when it is the
/// environment's.
pub(super) fn read_err(
    file: &Path,
    read: &Path,
    e: &std::io::Error,
    message: String,
) -> ScenarioError {
    ScenarioError {
        read_failed: crate::error::environment_failure(e).map(|os| (read.to_path_buf(), os)),
        ..err(file, message)
    }
}

/// The scenario key a message names, by the forms the messages take: `KEY = VALUE: ..`,
/// `--set KEY: ..`, `--set KEY=VALUE: ..` (or a sweep's `param`), `line L, column C: KEY:
/// ..`; a key is dotted lowercase words. None for a message naming no key.
pub fn key_in(message: &str) -> Option<String> {
    let mut m = message;
    if m.starts_with("line ") {
        m = m.split_once(": ")?.1;
    }
    if let Some((label, rest)) = m.split_once(' ') {
        if label == "--set" || label == "param" {
            m = rest;
        }
    }
    let end = m.find(|c: char| !(c.is_ascii_alphanumeric() || c == '_' || c == '.'))?;
    let (key, after) = m.split_at(end);
    let named = [": ", " = ", "="].iter().any(|s| after.starts_with(s));
    (named && key.starts_with(|c: char| c.is_ascii_lowercase())).then(|| key.to_string())
}

/// 1-based line and column of a byte offset.
fn line_col(text: &str, offset: usize) -> (usize, usize) {
    let before = &text[..offset.min(text.len())];
    let line = before.matches('\n').count() + 1;
    let col = before.len() - before.rfind('\n').map(|i| i + 1).unwrap_or(0) + 1;
    (line, col)
}

/// Levenshtein distance (for "did you mean").
fn edit_distance(a: &str, b: &str) -> usize {
    let b: Vec<char> = b.chars().collect();
    let mut row: Vec<usize> = (0..=b.len()).collect();
    for (i, ca) in a.chars().enumerate() {
        let mut prev = row[0];
        row[0] = i + 1;
        for (j, cb) in b.iter().enumerate() {
            let cur = row[j + 1];
            row[j + 1] = (prev + (ca != *cb) as usize).min(row[j] + 1).min(cur + 1);
            prev = cur;
        }
    }
    row[b.len()]
}

/// Rewrites serde's "unknown field `x`, expected one of `a`, `b`, ..." into a one-line error
/// with the nearest valid key.
pub fn suggest_unknown(msg: &str) -> String {
    let Some(rest) = msg.strip_prefix("unknown field `") else {
        return msg.to_string();
    };
    let Some((field, tail)) = rest.split_once('`') else {
        return msg.to_string();
    };
    let options: Vec<&str> = tail.split('`').skip(1).step_by(2).collect();
    match options.iter().min_by_key(|o| edit_distance(field, o)) {
        Some(best) if edit_distance(field, best) <= best.len().max(3) / 2 + 1 => {
            format!(
                "unknown key `{field}`: did you mean `{best}`? (valid here: {})",
                options.join(", ")
            )
        }
        _ if !options.is_empty() => {
            format!("unknown key `{field}` (valid here: {})", options.join(", "))
        }
        _ => msg.to_string(),
    }
}

pub(super) fn toml_error(text: &str, file: &Path, e: &toml::de::Error) -> ScenarioError {
    let msg = suggest_unknown(&e.message().split_whitespace().collect::<Vec<_>>().join(" "));
    match e.span() {
        Some(s) => {
            let (l, c) = line_col(text, s.start);
            match key_at(text, l) {
                Some(k) if !msg.contains(&format!("`{}`", k.rsplit('.').next().unwrap_or(""))) => {
                    err(file, format!("line {l}, column {c}: {k}: {msg}"))
                }
                _ => err(file, format!("line {l}, column {c}: {msg}")),
            }
        }
        None => err(file, msg),
    }
}

/// The dotted key assigned on line `line` (1-based) of a TOML text: the last `[table]`
/// header above it and the name left of `=`; None when the line assigns nothing.
fn key_at(text: &str, line: usize) -> Option<String> {
    let lines: Vec<&str> = text.lines().collect();
    let here = lines.get(line.checked_sub(1)?)?;
    let (name, _) = here.split_once('=')?;
    let name = name.trim();
    if name.is_empty() || name.starts_with('[') || name.starts_with('#') {
        return None;
    }
    let table = lines[..line - 1].iter().rev().find_map(|l| {
        let t = l.trim();
        (t.starts_with('[') && t.ends_with(']'))
            .then(|| t.trim_matches(|c| c == '[' || c == ']').trim())
    });
    Some(match table {
        Some(t) if !t.is_empty() => format!("{t}.{name}"),
        _ => name.to_string(),
    })
}

/// Parses scenario text (no overrides).
pub fn parse_scenario(text: &str, file: &Path) -> Result<Scenario, ScenarioError> {
    let mut sc: Scenario = toml::from_str(text).map_err(|e| toml_error(text, file, &e))?;
    sc.resolve_derived();
    sc.robot.resolve_package_paths(file);
    validate(&sc, file)?;
    Ok(sc)
}

/// The one way to get a resolved scenario: the file, its `key.path=value` overrides, then the
/// command line's seed and contact mode (applied as overrides, so they are validated alike).
pub fn load(
    path: &Path,
    sets: &[String],
    seed: Option<u64>,
    contact: Option<ContactMode>,
) -> crate::error::Result<Scenario> {
    let mut sets = sets.to_vec();
    if let Some(s) = seed {
        sets.push(format!("seed={s}"));
    }
    if let Some(c) = contact {
        sets.push(format!("contact=\"{}\"", c.as_str()));
    }
    Ok(load_scenario(path, &sets)?)
}

/// Reads a scenario file and applies `key.path=value` overrides.
pub fn load_scenario(path: &Path, sets: &[String]) -> Result<Scenario, ScenarioError> {
    let text = crate::error::input::read_text(path, crate::error::input::TOML_MAX)
        .map_err(|e| read_err(path, path, &e, format!("cannot read the file: {e}")))?;
    let mut sc: Scenario = match super::inherit::merged_table(&text, path)? {
        None => toml::from_str(&text).map_err(|e| toml_error(&text, path, &e))?,
        Some(t) => toml::Value::Table(t)
            .try_into()
            .map_err(|e: toml::de::Error| err(path, format!("with its base: {}", e.message())))?,
    };
    sc.resolve_derived();
    sc.robot.resolve_package_paths(path);
    if !sets.is_empty() {
        sc = apply_sets(&sc, sets, path)?;
    } else {
        validate(&sc, path)?;
    }
    sc.file = path.into();
    Ok(sc)
}

/// Applies overrides to a scenario.
pub fn apply_sets(sc: &Scenario, sets: &[String], file: &Path) -> Result<Scenario, ScenarioError> {
    apply_sets_as(sc, sets, file, "--set")
}

/// As [`apply_sets`], the messages naming each override as `label key` (`--set`, or a sweep
/// file's `param`).
pub fn apply_sets_as(
    sc: &Scenario,
    sets: &[String],
    file: &Path,
    label: &str,
) -> Result<Scenario, ScenarioError> {
    let mut table = full_table(sc).map_err(|e| err(file, e))?;
    for s in sets {
        let (key, value) = s
            .split_once('=')
            .ok_or_else(|| err(file, format!("{label} {s}: expected key.path=value")))?;
        let key = key.trim();
        let value = parse_value(value.trim());
        let parts: Vec<&str> = key.split('.').collect();
        let mut t = &mut table;
        for (i, p) in parts.iter().enumerate() {
            if i + 1 == parts.len() {
                if !t.contains_key(*p) && !option_key(key) {
                    let valid: Vec<&str> = t.keys().map(|k| k.as_str()).collect();
                    let near = valid
                        .iter()
                        .min_by_key(|k| edit_distance(p, k))
                        .filter(|k| edit_distance(p, k) <= k.len().max(3) / 2 + 1);
                    let hint = near
                        .map(|k| {
                            format!(
                                ": did you mean `{}`?",
                                parts[..i]
                                    .iter()
                                    .chain([k])
                                    .copied()
                                    .collect::<Vec<_>>()
                                    .join(".")
                            )
                        })
                        .unwrap_or_default();
                    return Err(err(
                        file,
                        format!("{label} {key}: no such key in the scenario{hint}"),
                    ));
                }
                // a known key or an optional one: the value must fit it, checked here so
                // that the message names the --set that is wrong
                t.insert(p.to_string(), value.clone());
                let probe = toml::to_string(&table)
                    .ok()
                    .map(|text| toml::from_str::<Scenario>(&text));
                if let Some(Err(e)) = probe {
                    return Err(err(file, format!("{label} {s}: {}", e.message())));
                }
                break;
            } else {
                t = match t.get_mut(*p) {
                    Some(toml::Value::Table(inner)) => inner,
                    _ => {
                        return Err(err(
                            file,
                            format!("{label} {key}: no such key in the scenario"),
                        ))
                    }
                };
            }
        }
    }
    let text = toml::to_string(&table).map_err(|e| err(file, e.to_string()))?;
    let mut out: Scenario =
        toml::from_str(&text).map_err(|e| err(file, format!("{label}: {}", e.message())))?;
    out.resolve_derived();
    validate(&out, file)?;
    out.file = file.into();
    // package paths an override gives are relative to its file; the others keep theirs
    if out.robot.package_paths == sc.robot.package_paths {
        out.robot.package_dirs = sc.robot.package_dirs.clone();
    } else {
        out.robot.resolve_package_paths(file);
    }
    out.robot.extra_package_dirs = sc.robot.extra_package_dirs.clone();
    Ok(out)
}

/// The scenario as a TOML table with every section, also those left out of the written
/// scenario while at their defaults (so that `--set` finds their keys).
pub(super) fn full_table(sc: &Scenario) -> Result<toml::Table, String> {
    let mut table = toml::Table::try_from(sc).map_err(|e| e.to_string())?;
    let value = |v: Result<toml::Value, toml::ser::Error>| v.map_err(|e| e.to_string());
    if !table.contains_key("stroke") {
        table.insert("stroke".into(), value(toml::Value::try_from(&sc.stroke))?);
    }
    if !table.contains_key("travel") {
        table.insert("travel".into(), value(toml::Value::try_from(&sc.travel))?);
    }
    if !table.contains_key("actuators") {
        table.insert(
            "actuators".into(),
            value(toml::Value::try_from(&sc.actuators))?,
        );
    }
    if let Some(toml::Value::Table(c)) = table.get_mut("controller") {
        if !c.contains_key("force_source") {
            let v = value(toml::Value::try_from(sc.controller.force_source))?;
            c.insert("force_source".into(), v);
        }
        if !c.contains_key("observer") {
            let v = value(toml::Value::try_from(&sc.controller.observer))?;
            c.insert("observer".into(), v);
        }
    }
    Ok(table)
}

/// Keys whose default is "absent" (optional values), settable although not serialized.
fn option_key(key: &str) -> bool {
    matches!(
        key,
        "cylinders.radius_m"
            | "cylinders.spacing_deg"
            | "segment.thickness_m"
            | "robot.place_at_slot"
            | "robot.locked_joints"
            | "robot.package_paths"
            | "robot.ignore_collisions"
    )
}

fn parse_value(s: &str) -> toml::Value {
    // a TOML value if it parses as one (numbers, booleans, quoted strings, arrays), else a
    // bare string: `--set contact=analytic`
    let doc = format!("v = {s}");
    match doc.parse::<toml::Table>() {
        Ok(mut t) => t.remove("v").unwrap(),
        Err(_) => toml::Value::String(s.to_string()),
    }
}

/// FNV-1a 64 of a text (stable across platforms and versions).
pub fn fnv64(text: &str) -> u64 {
    let mut h: u64 = 0xcbf2_9ce4_8422_2325;
    for b in text.bytes() {
        h ^= b as u64;
        h = h.wrapping_mul(0x0000_0100_0000_01b3);
    }
    h
}

/// A stable hash of the scenario (FNV-1a 64 over its canonical TOML).
pub fn scenario_hash(sc: &Scenario) -> String {
    format!("{:016x}", fnv64(&toml::to_string(sc).unwrap_or_default()))
}

/// `path` relative to directory `base` (both made absolute first).
pub fn relative_to(path: &Path, base: &Path) -> Option<PathBuf> {
    let p = std::fs::canonicalize(path).ok()?;
    let b = std::fs::canonicalize(base).ok()?;
    let pc: Vec<_> = p.components().collect();
    let bc: Vec<_> = b.components().collect();
    let common = pc.iter().zip(&bc).take_while(|(a, b)| a == b).count();
    if common <= 1 {
        return None; // only the root in common: absolute is clearer
    }
    let mut out = PathBuf::new();
    for _ in common..bc.len() {
        out.push("..");
    }
    for c in &pc[common..] {
        out.push(c);
    }
    Some(out)
}
