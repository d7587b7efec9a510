//! The trace: one CSV row per controller sample, units in the header, streamed to disk
//! (flushed every 100 rows and at the end, so a failed run keeps what it wrote).
use crate::Real;
use std::fmt::Write as _;
use std::fs::File;
use std::io::{BufWriter, Write};
use std::path::Path;

pub struct TraceWriter {
    out: BufWriter<File>,
    line: String,
    rows: usize,
    columns: usize,
    num: ryu::Buffer,
}

impl TraceWriter {
    pub fn create(path: &Path, header: &[String]) -> std::io::Result<Self> {
        let mut out = BufWriter::new(File::create(path)?);
        writeln!(out, "{}", header.join(","))?;
        Ok(TraceWriter {
            out,
            line: String::with_capacity(4096),
            rows: 0,
            columns: header.len(),
            num: ryu::Buffer::new(),
        })
    }

    /// Writes one row: the mode label, then numbers (shortest round-trip form, by ryu:
    /// 3x faster than `Display`, which was 5% of a traced run; NaN and inf as `Display`).
    pub fn row(&mut self, t: Real, mode: &str, values: &[Real]) -> std::io::Result<()> {
        debug_assert_eq!(values.len() + 2, self.columns);
        self.line.clear();
        let _ = write!(self.line, "{t}");
        self.line.push(',');
        self.line.push_str(mode);
        for v in values {
            self.line.push(',');
            if v.is_finite() {
                self.line.push_str(self.num.format_finite(*v));
            } else {
                let _ = write!(self.line, "{v}");
            }
        }
        self.line.push('\n');
        self.out.write_all(self.line.as_bytes())?;
        self.rows += 1;
        if self.rows % 100 == 0 {
            self.out.flush()?;
        }
        Ok(())
    }

    pub fn finish(mut self) -> std::io::Result<usize> {
        self.out.flush()?;
        Ok(self.rows)
    }
}
