//! The trace writer: rows streamed to disk in the [`Schema`]'s order (flushed every 100 rows
//! and at the end, so a failed run keeps what it wrote). No allocation per row.
use super::schema::{Record, Schema};
use crate::error::{IoContext, Result};
use crate::Real;
use std::fmt::Write as _;
use std::fs::File;
use std::io::{BufWriter, Write};
use std::path::{Path, PathBuf};

pub struct TraceWriter {
    path: PathBuf,
    out: BufWriter<File>,
    line: String,
    values: Vec<Real>,
    rows: usize,
    columns: usize,
    num: ryu::Buffer,
}

impl TraceWriter {
    pub fn create(path: &Path, schema: &Schema) -> Result<Self> {
        let header = schema.header();
        let mut out = BufWriter::new(File::create(path).at(path, "creating the trace")?);
        writeln!(out, "{}", header.join(",")).at(path, "writing the trace")?;
        Ok(TraceWriter {
            path: path.into(),
            out,
            line: String::with_capacity(4096),
            values: Vec::with_capacity(header.len()),
            rows: 0,
            columns: header.len(),
            num: ryu::Buffer::new(),
        })
    }

    /// Writes one row. Numbers in their shortest round-trip form (ryu: 3x faster than
    /// `Display`, which was 5% of a traced run); NaN and inf as `Display` writes them.
    pub fn write(&mut self, r: &Record) -> Result<()> {
        r.values_into(&mut self.values);
        debug_assert_eq!(self.values.len() + 2, self.columns);
        self.line.clear();
        let _ = write!(self.line, "{}", r.t);
        self.line.push(',');
        self.line.push_str(r.mode.as_str());
        for v in &self.values {
            self.line.push(',');
            if v.is_finite() {
                self.line.push_str(self.num.format_finite(*v));
            } else {
                let _ = write!(self.line, "{v}");
            }
        }
        self.line.push('\n');
        let p = &self.path;
        self.out
            .write_all(self.line.as_bytes())
            .at(p, "writing the trace")?;
        self.rows += 1;
        if self.rows % 100 == 0 {
            self.out.flush().at(p, "writing the trace")?;
        }
        Ok(())
    }

    pub fn rows(&self) -> usize {
        self.rows
    }

    pub fn path(&self) -> &Path {
        &self.path
    }

    /// Flushes and syncs the file; returns the rows written.
    pub fn finish(mut self) -> Result<usize> {
        self.out.flush().at(&self.path, "writing the trace")?;
        self.out
            .get_ref()
            .sync_all()
            .at(&self.path, "syncing the trace")?;
        Ok(self.rows)
    }
}
