//! The one owner of what a command writes: atomic file writes (a temporary name, then a
//! rename into place), and a run directory's contents: the resolved scenario copy, the
//! trace (written under `trace.csv.partial` until it is complete) and the summary (last).
use crate::error::{Error, IoContext, Result};
use crate::report::Summary;
use crate::scenario::{scenario_hash, Scenario};
use crate::trace::{Schema, TraceWriter};
use std::path::{Path, PathBuf};

mod copy;
pub use copy::check_compare_dir;
use copy::{copy_hash, COPY_TAG};

/// Writes `text` to `path` atomically: to `path.partial`, synced, then renamed over `path`.
pub fn write_atomic(path: &Path, text: impl AsRef<[u8]>) -> Result<()> {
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

/// Creates an output directory and its parents, saying so plainly when a file is in the way.
pub fn make_dir(path: &Path) -> Result<()> {
    let action = "creating the output directory";
    if let Some(p) = path.ancestors().find(|p| p.exists()) {
        if !p.is_dir() {
            return Err(Error::io(
                path,
                action,
                std::io::Error::other(format!("{} is a file, not a directory", p.display())),
            ));
        }
    }
    std::fs::create_dir_all(path).at(path, action)
}

/// An exclusive lock on an output directory (`DIR/.erector.lock`, held while the writer
/// lives; the OS releases it when the process ends, however it ends).
pub struct DirLock {
    _file: std::fs::File,
}

/// Takes the directory's lock, or says that another process holds it.
pub fn lock_dir(dir: &Path) -> Result<DirLock> {
    let p = dir.join(".erector.lock");
    let f = std::fs::OpenOptions::new()
        .create(true)
        .truncate(false)
        .write(true)
        .open(&p)
        .at(&p, "opening the output directory's lock")?;
    match f.try_lock() {
        Ok(()) => Ok(DirLock { _file: f }),
        Err(std::fs::TryLockError::WouldBlock) => Err(Error::io(
            dir,
            "taking the output directory",
            std::io::Error::other(
                "another erector process is writing here; wait for it or choose another --out",
            ),
        )),
        Err(std::fs::TryLockError::Error(e)) => Err(Error::io(&p, "locking", e)),
    }
}

/// What a directory holds, by its manifest files.
#[derive(Debug, Clone, PartialEq)]
pub enum Holds {
    Nothing,
    /// A run's result, with its scenario hash (empty if its summary is missing).
    Run(String),
    /// A batch (`batch.json`).
    Batch,
}

/// What `dir` holds: a batch's `batch.json`, a run's `summary.json` or trace, or nothing.
pub fn holds(dir: &Path) -> Holds {
    if dir.join("batch.json").is_file() {
        return Holds::Batch;
    }
    let hash =
        crate::error::input::read_text(&dir.join("summary.json"), crate::error::input::TOML_MAX)
            .ok()
            .and_then(|t| serde_json::from_str::<serde_json::Value>(&t).ok())
            .and_then(|v| v["scenario_hash"].as_str().map(String::from));
    match hash {
        Some(h) => Holds::Run(h),
        None if dir.join("trace.csv").is_file() => Holds::Run(String::new()),
        None => Holds::Nothing,
    }
}

/// The files a run writes (removed before a run writes there again, the manifest first).
const RUN_FILES: [&str; 12] = [
    "summary.json",
    "trace.csv",
    "trace.csv.partial",
    "trace.csv.unfinished",
    "scenario.toml",
    "replay.rrd",
    "fig09_position.svg",
    "fig09_position.png",
    "fig10_orientation.svg",
    "fig10_orientation.png",
    "fig11_sensor.svg",
    "fig11_sensor.png",
];

/// A run's output directory: `scenario.toml`, `trace.csv`, `summary.json` (its manifest).
pub struct RunDir {
    pub path: PathBuf,
    _lock: DirLock,
}

impl RunDir {
    /// Creates and takes the directory for a run of the scenario with hash `hash`: refused
    /// while another process writes there, and over another scenario's result or a batch
    /// unless `force`. The previous result's files are removed, its summary first, so that
    /// a run killed midway never leaves an old summary beside a new trace.
    pub fn create(path: &Path, hash: &str, force: bool) -> Result<RunDir> {
        make_dir(path)?;
        let lock = lock_dir(path)?;
        match holds(path) {
            Holds::Batch if !force => {
                return Err(Error::input(format!(
                    "{}: holds a batch (batch.json): a run would overwrite its summary; choose another --out, or --force to replace it",
                    path.display()
                )))
            }
            Holds::Run(h) if h != hash && !force => {
                return Err(Error::input(format!(
                    "{}: holds the result of another scenario (scenario_hash {}, this one {hash}); choose another --out, or --force to replace it",
                    path.display(),
                    if h.is_empty() { "unknown" } else { &h }
                )))
            }
            _ => {}
        }
        let mut clear: Vec<&str> = RUN_FILES.to_vec();
        if force {
            clear.extend(["batch.json", "runs.csv", "runs.journal"]);
        }
        for f in clear {
            let p = path.join(f);
            if p.exists() {
                std::fs::remove_file(&p).at(&p, "removing the previous result")?;
            }
        }
        Ok(RunDir {
            path: path.into(),
            _lock: lock,
        })
    }

    pub fn trace_path(&self) -> PathBuf {
        self.path.join("trace.csv")
    }

    /// Writes the scenario copy `scenario.toml` that replays read: the resolved scenario
    /// (overrides, seed and contact mode applied) with its `urdf` and `robot.package_paths`
    /// made relative to this directory (absolute when no relative path exists), so `erector
    /// run DIR/scenario.toml` runs it again.
    pub fn write_scenario(&self, sc: &Scenario, urdf: &Path) -> Result<()> {
        let mut copy = sc.clone();
        let here = |p: &Path| {
            crate::scenario::relative_to(p, &self.path)
                .or_else(|| std::fs::canonicalize(p).ok())
                .unwrap_or_else(|| p.to_path_buf())
                .to_string_lossy()
                .into_owned()
        };
        copy.urdf = here(urdf);
        // the package roots the run searched (the scenario's, then --package-path), so that
        // the replay finds the same meshes
        let dirs = sc.robot.package_dirs.iter();
        let dirs = dirs.chain(&sc.robot.extra_package_dirs);
        copy.robot.package_paths = dirs.map(|d| here(d)).collect();
        let body = toml::to_string(&copy).map_err(|e| {
            Error::io(
                self.path.join("scenario.toml"),
                "serializing the scenario",
                std::io::Error::other(e),
            )
        })?;
        // the copy's own hash, of its body parsed as the loader parses it: readers recompute
        // it (an edited copy), the run's hash ties the copy to summary.json
        let own = copy_hash(&body).unwrap_or_default();
        let text = format!(
            "# The resolved scenario of this run, written by erector (overrides applied; `urdf`\n# relative to this directory where one exists). scenario_hash of the run: {}.\n# {COPY_TAG}{own}.\n{}",
            scenario_hash(sc),
            body
        );
        write_atomic(&self.path.join("scenario.toml"), &text)
    }

    /// A trace writer on the temporary name; [`RunDir::finish`] puts it in place.
    pub fn trace_writer(&self, schema: &Schema) -> Result<TraceWriter> {
        TraceWriter::create(&partial(&self.trace_path()), schema)
    }

    /// Completes the run's files: the trace renamed into place (as `trace.csv.unfinished`
    /// for a run stopped by a signal), then the summary, the manifest readers check the
    /// directory against (its `trace_rows`).
    pub fn finish(&self, trace: Option<TraceWriter>, summary: &Summary) -> Result<()> {
        let mut s = summary.clone();
        if let Some(w) = trace {
            let tmp = w.path().to_path_buf();
            s.trace_rows = Some(w.finish()?);
            let to = if summary.complete {
                self.trace_path()
            } else {
                self.path.join("trace.csv.unfinished")
            };
            std::fs::rename(&tmp, &to).at(&to, "renaming into place")?;
        }
        write_json(&self.path.join("summary.json"), &s)
    }
}

/// A finished run directory as its manifest describes it.
pub struct RunManifest {
    pub summary: Summary,
}

/// Reads and checks a run directory (for plot, replay, compare): `summary.json` present and
/// complete, `trace.csv` with as many rows as the summary says, the scenario copy of the
/// same scenario hash. One line naming the file at fault otherwise.
pub fn check_run_dir(dir: &Path) -> Result<RunManifest> {
    let sp = dir.join("summary.json");
    let text = crate::error::input::read_text(&sp, crate::error::input::TOML_MAX).map_err(|e| {
        Error::input(format!(
            "{}: {e}: not a finished run (its manifest is written last)",
            sp.display()
        ))
    })?;
    let summary: Summary = serde_json::from_str(&text)
        .map_err(|e| Error::input(format!("{}: not a run summary: {e}", sp.display())))?;
    if !summary.complete {
        return Err(Error::input(format!(
            "{}: the run was interrupted ({}); its trace is trace.csv.unfinished",
            sp.display(),
            summary.stop_reason.clone().unwrap_or_default()
        )));
    }
    let tp = dir.join("trace.csv");
    if summary.trace_rows.is_some() && !tp.is_file() {
        return Err(Error::input(format!(
            "{}: missing, where {} lists a trace: the directory is not whole",
            tp.display(),
            sp.display()
        )));
    }
    if let Some(want) = summary.trace_rows {
        let got = crate::trace::count_rows(&tp)?;
        if got != want {
            return Err(Error::input(format!(
                "{}: {got} rows where {} says {want}: the trace is not this run's, or was cut",
                tp.display(),
                sp.display()
            )));
        }
    }
    copy::check_copy(dir, &summary.scenario_hash)?;
    Ok(RunManifest { summary })
}
