//! Reading a trace back: the header must be one the [`Schema`] writes (same columns, same
//! order), every cell a number (the `mode` column one of its labels), every row complete.
//! [`TraceReader`] streams rows (memory bounded by one row); [`Trace`] holds them all.
use super::schema::{Columns, Mode, Schema};
use crate::error::input::read_line_capped;
use crate::error::{Error, IoContext, Result};
use crate::Real;
use std::collections::HashMap;
use std::io::BufReader;
use std::path::{Path, PathBuf};

fn bad(path: &Path, msg: String) -> Error {
    Error::input(format!("{}: {msg}", path.display()))
}

/// A line longer than any row erector writes (a crash's tail of NUL bytes): refused before
/// it is held in memory (issue 31).
fn too_long(path: &Path, n: usize) -> Error {
    bad(
        path,
        format!(
            "line {n}: longer than {} bytes, not a trace row (a damaged file?)",
            crate::error::input::LINE_MAX
        ),
    )
}

/// A trace read row by row.
pub struct TraceReader {
    pub path: PathBuf,
    pub header: Vec<String>,
    pub schema: Schema,
    pub cols: Columns,
    input: BufReader<std::fs::File>,
    line: String,
    line_no: usize,
    last_t: Real,
}

impl TraceReader {
    pub fn open(path: &Path) -> Result<TraceReader> {
        if std::fs::metadata(path).is_ok_and(|m| !m.is_file()) {
            return Err(bad(
                path,
                "not a regular file (a device, a FIFO or a socket)".into(),
            ));
        }
        let f = std::fs::File::open(path).at(path, "opening the trace")?;
        let mut input = BufReader::new(f);
        let mut first = String::new();
        let got = read_line_capped(&mut input, &mut first).at(path, "reading the trace")?;
        if got.is_none() {
            return Err(too_long(path, 1));
        }
        if first.is_empty() {
            return Err(bad(path, "empty file: no header".into()));
        }
        let header: Vec<String> = first.trim_end().split(',').map(String::from).collect();
        let schema = Schema::of_header(&header).ok_or_else(|| {
            bad(
                path,
                format!(
                    "line 1: not a trace header erector writes: {}",
                    Schema::header_mismatch(&header)
                ),
            )
        })?;
        let cols = schema.columns();
        Ok(TraceReader {
            path: path.into(),
            header,
            schema,
            cols,
            input,
            line: String::new(),
            line_no: 1,
            last_t: Real::NEG_INFINITY,
        })
    }

    /// Reads the next row into `row` (the `mode` cell as NaN); `None` at the end. A row
    /// must end its line (the writer ends every one), and time must increase.
    pub fn next_row(&mut self, row: &mut Vec<Real>) -> Result<Option<Mode>> {
        let got = read_line_capped(&mut self.input, &mut self.line)
            .at(&self.path, "reading the trace")?;
        self.line_no += 1;
        let n = self.line_no;
        match got {
            None => return Err(too_long(&self.path, n)),
            Some(0) => return Ok(None),
            Some(_) => {}
        }
        let Some(line) = self.line.strip_suffix('\n') else {
            return Err(bad(
                &self.path,
                format!("line {n}: cut (the file ends inside a row)"),
            ));
        };
        let line = line.strip_suffix('\r').unwrap_or(line);
        row.clear();
        let mut mode = None;
        for (i, cell) in line.split(',').enumerate() {
            if i >= self.header.len() {
                break;
            }
            if i == self.cols.mode {
                mode = Some(match cell {
                    "free" => Mode::Free,
                    "tips" => Mode::Tips,
                    "ring" => Mode::Ring,
                    _ => {
                        return Err(bad(
                            &self.path,
                            format!("line {n}: mode '{cell}' is not free, tips or ring"),
                        ))
                    }
                });
                row.push(Real::NAN);
                continue;
            }
            row.push(cell.parse::<Real>().map_err(|_| {
                bad(
                    &self.path,
                    format!(
                        "line {n}: column {}: '{cell}' is not a number",
                        self.header[i]
                    ),
                )
            })?);
        }
        let cells = line.split(',').count();
        if cells != self.header.len() {
            return Err(bad(
                &self.path,
                format!(
                    "line {n}: {cells} values for {} columns (a cut or spliced row)",
                    self.header.len()
                ),
            ));
        }
        let t = row[self.cols.t];
        if !t.is_finite() {
            // time is finite in every row a run writes: an inf or NaN is a damaged trace
            return Err(bad(
                &self.path,
                format!(
                    "line {n}: column {}: '{}' is not a finite number",
                    self.header[self.cols.t],
                    line.split(',').nth(self.cols.t).unwrap_or_default()
                ),
            ));
        }
        if !(t > self.last_t) {
            return Err(bad(
                &self.path,
                format!(
                    "line {n}: time {t} s after {} s: rows out of order (a spliced trace)",
                    self.last_t
                ),
            ));
        }
        self.last_t = t;
        Ok(mode)
    }
}

/// A trace read whole.
pub struct Trace {
    pub path: PathBuf,
    pub header: Vec<String>,
    pub schema: Schema,
    pub cols: Columns,
    index: HashMap<String, usize>,
    /// Row-major numbers; the `mode` column is NaN here, its labels are in `modes`.
    pub rows: Vec<Vec<Real>>,
    pub modes: Vec<Mode>,
}

impl Trace {
    pub fn read(path: &Path) -> Result<Trace> {
        Trace::read_at_most(path, usize::MAX)
    }

    /// The trace with at most about `max_rows` rows kept (every k-th, and the last), every
    /// row still validated: memory bounded by what is drawn, not by the trace.
    pub fn read_at_most(path: &Path, max_rows: usize) -> Result<Trace> {
        let every = if max_rows == usize::MAX {
            1
        } else {
            crate::trace::count_rows(path)?
                .div_ceil(max_rows.max(1))
                .max(1)
        };
        let mut r = TraceReader::open(path)?;
        let mut rows = Vec::new();
        let mut modes = Vec::new();
        let mut row = Vec::new();
        let (mut k, mut last, mut last_mode) = (0usize, Vec::new(), None);
        while let Some(m) = r.next_row(&mut row)? {
            if k % every == 0 {
                rows.push(row.clone());
                modes.push(m);
                last_mode = None;
            } else {
                last.clone_from(&row);
                last_mode = Some(m);
            }
            k += 1;
        }
        if let Some(m) = last_mode {
            rows.push(last);
            modes.push(m);
        }
        let index = r
            .header
            .iter()
            .enumerate()
            .map(|(i, h)| (h.clone(), i))
            .collect();
        Ok(Trace {
            path: r.path,
            header: r.header,
            schema: r.schema,
            cols: r.cols,
            index,
            rows,
            modes,
        })
    }

    /// Index of column `name`, or a bad-input error naming the file.
    pub fn col(&self, name: &str) -> Result<usize> {
        self.index
            .get(name)
            .copied()
            .ok_or_else(|| bad(&self.path, format!("no column '{name}'")))
    }

    pub fn len(&self) -> usize {
        self.rows.len()
    }

    pub fn is_empty(&self) -> bool {
        self.rows.is_empty()
    }

    /// The whole column at index `i`.
    pub fn column_at(&self, i: usize) -> Vec<Real> {
        self.rows.iter().map(|r| r[i]).collect()
    }

    /// The whole column `name`.
    pub fn column(&self, name: &str) -> Result<Vec<Real>> {
        Ok(self.column_at(self.col(name)?))
    }

    pub fn times(&self) -> Vec<Real> {
        self.column_at(self.cols.t)
    }

    /// Number of acting tips traced.
    pub fn n_tips(&self) -> usize {
        self.schema.tips
    }
}
