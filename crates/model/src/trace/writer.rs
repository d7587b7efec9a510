//! The trace writer: rows streamed to disk in the [`Schema`]'s order. The loop only copies
//! each row's numbers into a chunk of rows; a writer thread formats and writes the chunks
//! (issue 22: the formatting and the writes were 0.4 of a traced run's loop). Chunks go
//! round between the two threads, made once: no allocation per row on either side.
use super::memory::mode_code;
use super::schema::{Mode, Record, Schema};
use crate::error::{Error, IoContext, Result};
use crate::Real;
use std::collections::VecDeque;
use std::fmt::Write as _;
use std::fs::File;
use std::io::Write;
use std::path::{Path, PathBuf};
use std::sync::{Arc, Condvar, Mutex, MutexGuard};

/// Rows per chunk (written with one `write` of about 140 KB) and chunks in flight (16: 20 ms
/// of the loop, more than a 4 MB sync takes, 4-6 ms here).
const CHUNK_ROWS: usize = 64;
const CHUNKS: usize = 16;
/// The writer thread asks the OS to put the file on disk every 4 MB, so that
/// the final sync (the loop waits for it) finds little left (65 MB took 60-75 ms here).
const SYNC_EVERY: usize = 4 << 20;

pub struct TraceWriter {
    path: PathBuf,
    /// The row being copied: its numbers after `t_s` and `mode`.
    values: Vec<Real>,
    /// The chunk being filled: per row `t`, the mode's code, then `values`.
    chunk: Vec<Real>,
    rows: usize,
    columns: usize,
    shared: Arc<Shared>,
    thread: Option<std::thread::JoinHandle<()>>,
}

/// What the two threads share, under one lock.
struct Shared {
    state: Mutex<State>,
    changed: Condvar,
}

struct State {
    /// Filled chunks, oldest first, for the writer thread.
    full: VecDeque<Vec<Real>>,
    /// Written chunks, for the loop to fill again.
    free: Vec<Vec<Real>>,
    /// No more chunks will come; `Some(true)`: sync the file after the last.
    end: Option<bool>,
    /// The writer thread's first error (it writes nothing after it).
    error: Option<Error>,
    /// The writer thread has returned (or panicked).
    exited: bool,
}

fn lock(s: &Shared) -> MutexGuard<'_, State> {
    s.state.lock().unwrap_or_else(|e| e.into_inner())
}

fn mode_str(code: Real) -> &'static str {
    match code as u8 {
        0 => Mode::Free.as_str(),
        1 => Mode::Tips.as_str(),
        _ => Mode::Ring.as_str(),
    }
}

impl TraceWriter {
    pub fn create(path: &Path, schema: &Schema) -> Result<Self> {
        let header = schema.header();
        let file = File::create(path).at(path, "creating the trace")?;
        let columns = header.len();
        // written with the first chunk (a write error surfaces as a row's would)
        let header = header.join(",") + "\n";
        let shared = Arc::new(Shared {
            state: Mutex::new(State {
                full: VecDeque::with_capacity(CHUNKS),
                free: (0..CHUNKS - 1)
                    .map(|_| Vec::with_capacity(CHUNK_ROWS * columns))
                    .collect(),
                end: None,
                error: None,
                exited: false,
            }),
            changed: Condvar::new(),
        });
        let thread = {
            let (shared, p) = (shared.clone(), path.to_path_buf());
            std::thread::Builder::new()
                .name("trace writer".into())
                .spawn(move || write_chunks(&shared, file, &p, header, columns))
                .at(path, "starting the trace writer")?
        };
        Ok(TraceWriter {
            path: path.into(),
            values: Vec::with_capacity(columns),
            chunk: Vec::with_capacity(CHUNK_ROWS * columns),
            rows: 0,
            columns,
            shared,
            thread: Some(thread),
        })
    }

    /// Takes one row (written by the writer thread; an error of its writes is returned by
    /// a later call or by [`TraceWriter::finish`]).
    pub fn write(&mut self, r: &Record) -> Result<()> {
        r.values_into(&mut self.values);
        debug_assert_eq!(self.values.len() + 2, self.columns);
        self.chunk.push(r.t);
        self.chunk.push(mode_code(r.mode));
        self.chunk.extend_from_slice(&self.values);
        self.rows += 1;
        if self.chunk.len() >= CHUNK_ROWS * self.columns {
            self.hand_over()?;
        }
        Ok(())
    }

    /// Gives the filled chunk to the writer thread and takes an empty one (waiting while
    /// the writer is behind).
    fn hand_over(&mut self) -> Result<()> {
        let mut s = lock(&self.shared);
        if let Some(e) = s.error.take() {
            return Err(e);
        }
        let next = loop {
            if let Some(c) = s.free.pop() {
                break c;
            }
            if s.exited {
                return Err(gone(&self.path));
            }
            s = self
                .shared
                .changed
                .wait(s)
                .unwrap_or_else(|e| e.into_inner());
            if let Some(e) = s.error.take() {
                return Err(e);
            }
        };
        s.full.push_back(std::mem::replace(&mut self.chunk, next));
        drop(s);
        self.shared.changed.notify_all();
        Ok(())
    }

    pub fn rows(&self) -> usize {
        self.rows
    }

    pub fn path(&self) -> &Path {
        &self.path
    }

    /// Writes what is left, syncs the file; returns the rows written.
    pub fn finish(mut self) -> Result<usize> {
        self.end(true)?;
        Ok(self.rows)
    }

    /// Hands over the last chunk, tells the writer thread the end and waits for it.
    fn end(&mut self, sync: bool) -> Result<()> {
        let Some(thread) = self.thread.take() else {
            return Ok(());
        };
        {
            let mut s = lock(&self.shared);
            if !self.chunk.is_empty() {
                s.full.push_back(std::mem::take(&mut self.chunk));
            }
            s.end = Some(sync);
        }
        self.shared.changed.notify_all();
        let panicked = thread.join().is_err();
        let mut s = lock(&self.shared);
        match s.error.take() {
            Some(e) => Err(e),
            None if panicked => Err(gone(&self.path)),
            None => Ok(()),
        }
    }
}

impl Drop for TraceWriter {
    /// A writer dropped unfinished (a failed run) still writes what it took, unsynced.
    fn drop(&mut self) {
        let _ = self.end(false);
    }
}

fn gone(path: &Path) -> Error {
    Error::io(
        path,
        "writing the trace",
        std::io::Error::other("the trace writer thread stopped"),
    )
}

/// Marks the writer thread as returned, also when it panics.
struct Exited<'a>(&'a Shared);
impl Drop for Exited<'_> {
    fn drop(&mut self) {
        lock(self.0).exited = true;
        self.0.changed.notify_all();
    }
}

/// The writer thread: formats and writes chunks as they come, until the end.
fn write_chunks(shared: &Shared, mut file: File, path: &Path, header: String, columns: usize) {
    let _exited = Exited(shared);
    let mut fmt = RowFormat::new(columns);
    let mut out: Vec<u8> = Vec::with_capacity(CHUNK_ROWS * columns * 24);
    let mut header = Some(header);
    let mut unsynced = 0usize;
    loop {
        let (chunk, end) = {
            let mut s = lock(shared);
            loop {
                if let Some(c) = s.full.pop_front() {
                    break (Some(c), None);
                }
                if let Some(sync) = s.end {
                    break (None, Some(sync));
                }
                s = shared.changed.wait(s).unwrap_or_else(|e| e.into_inner());
            }
        };
        let result = match (chunk, end) {
            (Some(mut c), _) => {
                out.clear();
                if let Some(h) = header.take() {
                    out.extend_from_slice(h.as_bytes());
                }
                for row in c.chunks_exact(columns) {
                    fmt.row(row, &mut out);
                }
                unsynced += out.len();
                let r = file.write_all(&out).at(path, "writing the trace");
                let r = r.and_then(|_| {
                    if unsynced >= SYNC_EVERY {
                        unsynced = 0;
                        file.sync_data().at(path, "syncing the trace")
                    } else {
                        Ok(())
                    }
                });
                c.clear();
                let mut s = lock(shared);
                s.free.push(c);
                drop(s);
                shared.changed.notify_all();
                r
            }
            (None, Some(sync)) => {
                // a trace of no rows still gets its header
                let mut r = match header.take() {
                    Some(h) => file.write_all(h.as_bytes()).at(path, "writing the trace"),
                    None => Ok(()),
                };
                if sync {
                    r = r.and_then(|_| file.sync_all().at(path, "syncing the trace"));
                }
                if let Err(e) = r {
                    lock(shared).error = Some(e);
                }
                return;
            }
            (None, None) => unreachable!("the wait ends with a chunk or the end"),
        };
        if let Err(e) = result {
            lock(shared).error = Some(e);
            return;
        }
    }
}

/// A row's text: numbers in their shortest round-trip form (ryu: 3x faster than `Display`,
/// which was 5% of a traced run), NaN and inf as `Display` writes them, `t_s` by `Display`.
/// A column whose number is bitwise the previous row's repeats its text (a fifth of the
/// paper trace's cells).
struct RowFormat {
    num: ryu::Buffer,
    text: String,
    last: Vec<u64>,
    cache: Vec<([u8; 24], u8)>,
}

impl RowFormat {
    fn new(columns: usize) -> Self {
        RowFormat {
            num: ryu::Buffer::new(),
            text: String::with_capacity(64),
            // as if every column had been 0.0 (ryu's "0.0")
            last: vec![0.0_f64.to_bits(); columns],
            cache: vec![(*b"0.0\0\0\0\0\0\0\0\0\0\0\0\0\0\0\0\0\0\0\0\0\0", 3); columns],
        }
    }

    fn row(&mut self, row: &[Real], out: &mut Vec<u8>) {
        self.text.clear();
        let _ = write!(self.text, "{}", row[0]);
        out.extend_from_slice(self.text.as_bytes());
        out.push(b',');
        out.extend_from_slice(mode_str(row[1]).as_bytes());
        for (k, v) in row.iter().enumerate().skip(2) {
            out.push(b',');
            let bits = v.to_bits();
            let (buf, len) = &mut self.cache[k];
            if bits != self.last[k] {
                let s = if v.is_finite() {
                    self.num.format_finite(*v)
                } else {
                    self.text.clear();
                    let _ = write!(self.text, "{v}");
                    &self.text
                };
                buf[..s.len()].copy_from_slice(s.as_bytes());
                *len = s.len() as u8;
                self.last[k] = bits;
            }
            out.extend_from_slice(&buf[..*len as usize]);
        }
        out.push(b'\n');
    }
}

#[cfg(test)]
#[path = "writer_tests.rs"]
mod tests;
