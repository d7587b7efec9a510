//! Reading a trace back: the header must be one the [`Schema`] writes (same columns, same
//! order), every cell a number (the `mode` column one of its labels), every row complete.
//! [`TraceReader`] streams rows (memory bounded by one row); [`Trace`] holds them all.
use super::schema::{Columns, Mode, Schema};
use crate::error::{Error, IoContext, Result};
use crate::Real;
use std::collections::HashMap;
use std::io::{BufRead, BufReader};
use std::path::{Path, PathBuf};

fn bad(path: &Path, msg: String) -> Error {
    Error::input(format!("{}: {msg}", path.display()))
}

/// A trace read row by row.
pub struct TraceReader {
    pub path: PathBuf,
    pub header: Vec<String>,
    pub schema: Schema,
    pub cols: Columns,
    lines: std::io::Lines<BufReader<std::fs::File>>,
    line_no: usize,
}

impl TraceReader {
    pub fn open(path: &Path) -> Result<TraceReader> {
        let f = std::fs::File::open(path).at(path, "opening the trace")?;
        let mut lines = BufReader::new(f).lines();
        let first = lines
            .next()
            .transpose()
            .at(path, "reading the trace")?
            .ok_or_else(|| bad(path, "empty file: no header".into()))?;
        let header: Vec<String> = first.split(',').map(String::from).collect();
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
            lines,
            line_no: 1,
        })
    }

    /// Reads the next row into `row` (the `mode` cell as NaN); `None` at the end.
    pub fn next_row(&mut self, row: &mut Vec<Real>) -> Result<Option<Mode>> {
        let Some(line) = self.lines.next() else {
            return Ok(None);
        };
        let line = line.at(&self.path, "reading the trace")?;
        self.line_no += 1;
        let n = self.line_no;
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
        let mut r = TraceReader::open(path)?;
        let mut rows = Vec::new();
        let mut modes = Vec::new();
        let mut row = Vec::new();
        while let Some(m) = r.next_row(&mut row)? {
            rows.push(row.clone());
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
