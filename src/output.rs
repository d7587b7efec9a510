//! The one owner of what a command writes: atomic file writes (a temporary name, then a
//! rename into place), and a run directory's contents: the resolved scenario copy, the
//! trace (written under `trace.csv.partial` until it is complete) and the summary (last).
use crate::error::{Error, IoContext, Result};
use crate::report::Summary;
use crate::scenario::{scenario_hash, Scenario};
use crate::trace::{Schema, TraceWriter};
use std::path::{Path, PathBuf};

/// Writes `text` to `path` atomically: to `path.partial`, synced, then renamed over `path`.
pub fn write_atomic(path: &Path, text: &str) -> Result<()> {
    let tmp = partial(path);
    std::fs::write(&tmp, text).at(&tmp, "writing")?;
    std::fs::File::open(&tmp)
        .and_then(|f| f.sync_all())
        .at(&tmp, "syncing")?;
    std::fs::rename(&tmp, path).at(path, "renaming into place")
}

/// `name.ext` → `name.ext.partial`: the temporary name of a file being written.
pub fn partial(path: &Path) -> PathBuf {
    let mut s = path.as_os_str().to_owned();
    s.push(".partial");
    PathBuf::from(s)
}

/// Writes a value as pretty JSON with a final newline, atomically.
pub fn write_json(path: &Path, v: &impl serde::Serialize) -> Result<()> {
    let text = serde_json::to_string_pretty(v)
        .map_err(|e| Error::io(path, "serializing", std::io::Error::other(e)))?;
    write_atomic(path, &(text + "\n"))
}

/// A run's output directory: `scenario.toml`, `trace.csv`, `summary.json`.
pub struct RunDir {
    pub path: PathBuf,
}

impl RunDir {
    /// Creates the directory (and its parents).
    pub fn create(path: &Path) -> Result<RunDir> {
        std::fs::create_dir_all(path).at(path, "creating the output directory")?;
        Ok(RunDir { path: path.into() })
    }

    pub fn trace_path(&self) -> PathBuf {
        self.path.join("trace.csv")
    }

    /// Writes the scenario copy `scenario.toml` that replays read: the resolved scenario
    /// (overrides, seed and contact mode applied) with its `urdf` made relative to this
    /// directory (absolute when no relative path exists), so `erector run DIR/scenario.toml`
    /// runs it again.
    pub fn write_scenario(&self, sc: &Scenario, urdf: &Path) -> Result<()> {
        let mut copy = sc.clone();
        copy.urdf = relative_to(urdf, &self.path)
            .or_else(|| std::fs::canonicalize(urdf).ok())
            .unwrap_or_else(|| urdf.to_path_buf())
            .to_string_lossy()
            .into_owned();
        let body = toml::to_string(&copy).map_err(|e| {
            Error::io(
                self.path.join("scenario.toml"),
                "serializing the scenario",
                std::io::Error::other(e),
            )
        })?;
        let text = format!(
            "# The resolved scenario of this run, written by erector (overrides applied; `urdf`\n# relative to this directory where one exists). scenario_hash of the run: {}.\n{}",
            scenario_hash(sc),
            body
        );
        write_atomic(&self.path.join("scenario.toml"), &text)
    }

    /// A trace writer on the temporary name; [`RunDir::finish`] puts it in place.
    pub fn trace_writer(&self, schema: &Schema) -> Result<TraceWriter> {
        TraceWriter::create(&partial(&self.trace_path()), schema)
    }

    /// Completes the run's files: the trace renamed into place, then the summary.
    pub fn finish(&self, trace: Option<TraceWriter>, summary: &Summary) -> Result<()> {
        if let Some(w) = trace {
            let tmp = w.path().to_path_buf();
            w.finish()?;
            std::fs::rename(&tmp, self.trace_path())
                .at(&self.trace_path(), "renaming into place")?;
        }
        write_json(&self.path.join("summary.json"), summary)
    }
}

/// `path` relative to directory `base` (both made absolute first).
fn relative_to(path: &Path, base: &Path) -> Option<PathBuf> {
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
