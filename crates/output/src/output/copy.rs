//! A run directory's scenario copy checked by its content, and a compare directory checked
//! half by half (issue 31, class 5).
use crate::error::input::{read_text, TOML_MAX};
use crate::error::{Error, Result};
use crate::scenario::{scenario_hash, Scenario};
use std::path::Path;

/// The header comment that carries the copy's own hash (since issue 31).
pub(super) const COPY_TAG: &str = "scenario_hash of this copy: ";
const RUN_TAG: &str = "scenario_hash of the run: ";

/// The hash of a copy's body, parsed as the loader parses a scenario; `None` when the body
/// is not a scenario.
pub(super) fn copy_hash(body: &str) -> Option<String> {
    let sc: Scenario = toml::from_str(body).ok()?;
    Some(scenario_hash(&sc))
}

/// The 16 hex digits after `tag` in the copy's header comments.
fn tagged<'a>(text: &'a str, tag: &str) -> Option<&'a str> {
    let header = text.lines().take_while(|l| l.starts_with('#'));
    header
        .filter_map(|l| {
            l.find(tag)
                .and_then(|i| l.get(i + tag.len()..i + tag.len() + 16))
        })
        .next()
}

/// `dir/scenario.toml`: present, a scenario, its content hashing to what its header says
/// (a copy written before issue 31 has no such line: then its body must still parse), and
/// the copy of the run `summary.json` describes (`run_hash`).
pub(super) fn check_copy(dir: &Path, run_hash: &str) -> Result<()> {
    let cp = dir.join("scenario.toml");
    let sp = dir.join("summary.json");
    let bad = |why: String| Error::input(format!("{}: {why}", cp.display()));
    let text = read_text(&cp, TOML_MAX).map_err(|e| {
        bad(format!(
            "{e}: a run directory holds the copy of its scenario (the directory is not whole)"
        ))
    })?;
    let body_at = text
        .lines()
        .take_while(|l| l.starts_with('#'))
        .map(|l| l.len() + 1)
        .sum::<usize>();
    let body = text.get(body_at.min(text.len())..).unwrap_or_default();
    let Some(own) = copy_hash(body) else {
        return Err(bad("not a scenario (edited?)".into()));
    };
    match tagged(&text, COPY_TAG) {
        Some(h) if h != own => {
            return Err(bad(format!(
                "its content hashes to {own} where its header says {h}: the copy was edited"
            )))
        }
        _ => {}
    }
    match tagged(&text, RUN_TAG) {
        Some(h) if h == run_hash => Ok(()),
        Some(h) => Err(bad(format!(
            "scenario_hash {h}, {} says {run_hash}: the files are of different runs",
            sp.display()
        ))),
        None => Err(bad(format!(
            "no '{RUN_TAG}' header: not the copy erector writes"
        ))),
    }
}

/// A compare directory (`erector compare`'s output): `compare.json` a valid manifest naming
/// the scenario, and `engine/` and `analytic/` each a finished run of its own contact mode
/// whose summary's hash is the one the manifest holds for that half.
pub fn check_compare_dir(dir: &Path) -> Result<[super::RunManifest; 2]> {
    let mp = dir.join("compare.json");
    let bad = |why: String| Error::input(format!("{}: {why}", mp.display()));
    let text = read_text(&mp, TOML_MAX).map_err(|e| {
        bad(format!(
            "{e}: the comparison did not finish (it is written last)"
        ))
    })?;
    let j: serde_json::Value = serde_json::from_str(&text)
        .map_err(|e| bad(format!("not a comparison's manifest: {e}")))?;
    if !j["scenario_hash"].is_string() {
        return Err(bad("no scenario_hash: not a comparison's manifest".into()));
    }
    let half = |m: &str| -> Result<super::RunManifest> {
        let r = super::check_run_dir(&dir.join(m))?;
        let sp = dir.join(m).join("summary.json");
        if r.summary.contact != m {
            return Err(Error::input(format!(
                "{}: contact {}, in the comparison's {m}/ half (halves swapped?)",
                sp.display(),
                r.summary.contact
            )));
        }
        let want = j[m]["scenario_hash"].as_str().unwrap_or_default();
        if r.summary.scenario_hash != want {
            return Err(Error::input(format!(
                "{}: scenario_hash {}, {} says {want} for {m}: not this comparison's run",
                sp.display(),
                r.summary.scenario_hash,
                mp.display()
            )));
        }
        Ok(r)
    };
    Ok([half("engine")?, half("analytic")?])
}
