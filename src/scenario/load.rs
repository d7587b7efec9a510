//! Loading scenarios: TOML with `deny_unknown_fields`, `--set` overrides, validation.
use super::Scenario;
use std::path::{Path, PathBuf};

#[derive(Debug, Clone, thiserror::Error)]
#[error("{file}: {message}")]
pub struct ScenarioError {
    pub file: PathBuf,
    pub message: String,
}

pub fn parse_scenario(text: &str, file: &Path) -> Result<Scenario, ScenarioError> {
    toml::from_str(text).map_err(|e| ScenarioError {
        file: file.into(),
        message: e.message().to_string(),
    })
}

pub fn load_scenario(path: &Path) -> Result<Scenario, ScenarioError> {
    let text = std::fs::read_to_string(path).map_err(|e| ScenarioError {
        file: path.into(),
        message: format!("cannot read the file: {e}"),
    })?;
    parse_scenario(&text, path)
}
