//! Scenario inheritance: `base = "paper.toml"` (relative to the file) starts a scenario from
//! another one; the file's own keys replace the base's, tables merged key by key, so that a
//! case says only what differs. Each file's own keys are checked against the schema with its
//! own line numbers before the merge.
use super::load::{err, toml_error, ScenarioError};
use super::Scenario;
use std::path::{Path, PathBuf};

/// The top-level keys only a sweep file has (`erector sweep`'s format).
pub const SWEEP_ONLY_KEYS: [&str; 5] =
    ["param", "runs_per_point", "samples", "common_seeds", "set"];

/// Whether a TOML table is a sweep file's: a key only sweeps have.
pub fn is_sweep_table(table: &toml::Table) -> bool {
    SWEEP_ONLY_KEYS.iter().any(|k| table.contains_key(*k))
}

/// A sweep file (its `[[param]]` or a key only sweeps have) read as a scenario by mistake.
pub(super) fn refuse_sweep(table: &toml::Table, file: &Path) -> Result<(), ScenarioError> {
    if is_sweep_table(table) {
        return Err(err(
            file,
            "this is a sweep file (it has [[param]]): run it with `erector sweep FILE`",
        ));
    }
    Ok(())
}

/// The file's table with its base chain merged in, or None when it has no `base` (the
/// caller then reads the text as it is, with its spans).
pub(super) fn merged_table(text: &str, file: &Path) -> Result<Option<toml::Table>, ScenarioError> {
    let table: toml::Table = text.parse().map_err(|e| toml_error(text, file, &e))?;
    refuse_sweep(&table, file)?;
    if !table.contains_key("base") {
        return Ok(None);
    }
    let mut chain = vec![canonical(file)];
    Ok(Some(with_base(text, table, file, &mut chain)?))
}

fn canonical(p: &Path) -> PathBuf {
    std::fs::canonicalize(p).unwrap_or_else(|_| p.to_path_buf())
}

fn with_base(
    text: &str,
    mut own: toml::Table,
    file: &Path,
    chain: &mut Vec<PathBuf>,
) -> Result<toml::Table, ScenarioError> {
    let base = match own.remove("base") {
        None => return Ok(own),
        Some(toml::Value::String(b)) => b,
        Some(v) => {
            return Err(err(
                file,
                format!("base: expected a scenario file name (a string), got {v}"),
            ))
        }
    };
    check_own_keys(text, &own, file)?;
    let dir = file.parent().unwrap_or(Path::new("."));
    let base_file = dir.join(&base);
    let base_text = crate::error::input::read_text(&base_file, crate::error::input::TOML_MAX)
        .map_err(|e| {
            let m = format!("base = {base:?}: cannot read {}: {e}", base_file.display());
            super::load::read_err(file, &base_file, &e, m)
        })?;
    let key = canonical(&base_file);
    if chain.contains(&key) {
        return Err(err(
            file,
            format!(
                "base = {base:?}: the base chain comes back to {}",
                base_file.display()
            ),
        ));
    }
    chain.push(key);
    let base_table: toml::Table = base_text
        .parse()
        .map_err(|e| toml_error(&base_text, &base_file, &e))?;
    refuse_sweep(&base_table, &base_file)?;
    let mut merged = with_base(&base_text, base_table, &base_file, chain)?;
    // the base's paths are relative to the base's file: rewritten relative to this one
    let rebase = |p: &str| {
        let at = base_file.parent().unwrap_or(Path::new(".")).join(p);
        let rel = if Path::new(p).is_absolute() {
            PathBuf::from(p)
        } else {
            super::load::relative_to(&at, dir).unwrap_or_else(|| canonical(&at))
        };
        toml::Value::from(rel.to_string_lossy().into_owned())
    };
    if !own.contains_key("urdf") {
        let urdf = merged
            .get("urdf")
            .and_then(|v| v.as_str().map(String::from))
            .unwrap_or_else(super::default_urdf);
        merged.insert("urdf".into(), rebase(&urdf));
    }
    let own_packages = own
        .get("robot")
        .and_then(|r| r.as_table())
        .is_some_and(|r| r.contains_key("package_paths"));
    if let (false, Some(toml::Value::Table(robot))) = (own_packages, merged.get_mut("robot")) {
        if let Some(toml::Value::Array(paths)) = robot.get_mut("package_paths") {
            for p in paths.iter_mut() {
                if let Some(s) = p.as_str().map(String::from) {
                    *p = rebase(&s);
                }
            }
        }
    }
    merge(&mut merged, own);
    Ok(merged)
}

/// Tables merged key by key (recursively), any other value replaced.
fn merge(into: &mut toml::Table, over: toml::Table) {
    for (k, v) in over {
        match (into.get_mut(&k), v) {
            (Some(toml::Value::Table(a)), toml::Value::Table(b)) => merge(a, b),
            (_, v) => {
                into.insert(k, v);
            }
        }
    }
}

/// The file's own keys against the schema, with the file's line numbers: the text with its
/// `base` line blanked (or made the `name` the schema requires, when the file has none).
fn check_own_keys(text: &str, own: &toml::Table, file: &Path) -> Result<(), ScenarioError> {
    let mut in_table = false;
    let masked: Vec<String> = text
        .lines()
        .map(|l| {
            let t = l.trim_start();
            in_table |= t.starts_with('[');
            let is_base = !in_table
                && t.strip_prefix("base")
                    .is_some_and(|r| r.trim_start().starts_with('='));
            match (is_base, own.contains_key("name")) {
                (true, true) => String::new(),
                (true, false) => "name = \"\"".into(),
                _ => l.to_string(),
            }
        })
        .collect();
    let masked = masked.join("\n");
    toml::from_str::<Scenario>(&masked)
        .map(drop)
        .map_err(|e| toml_error(&masked, file, &e))
}
