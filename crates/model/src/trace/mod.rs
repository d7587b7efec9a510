//! The trace: one CSV row per controller sample, units in the header. Its layout is defined
//! once, in [`schema`] (MuJoCo's `mjxmacro.h` idea): the header, the writer ([`writer`]) and
//! the reader ([`reader`]) all derive from it, so a column cannot reach one and miss another.
pub mod memory;
pub mod reader;
pub mod record;
pub mod schema;
pub mod writer;

pub use memory::MemoryTrace;
pub use reader::Trace;
pub use schema::{Columns, JointUnit, Mode, Record, Schema, Sensing, SourceRecord, Status};
pub use writer::TraceWriter;

/// Where a run's rows go (issue 29: the loop writes to a sink, not to a file): the CSV
/// writer, an in-memory table, or nothing.
pub trait Sink {
    /// Whether rows are wanted at all (the loop skips the row's sensing when not).
    fn wants_rows(&self) -> bool {
        true
    }
    /// Takes one row.
    fn row(&mut self, r: &Record) -> Result<()>;
}

impl Sink for TraceWriter {
    fn row(&mut self, r: &Record) -> Result<()> {
        self.write(r)
    }
}

/// No trace.
pub struct NoTrace;

impl Sink for NoTrace {
    fn wants_rows(&self) -> bool {
        false
    }
    fn row(&mut self, _r: &Record) -> Result<()> {
        Ok(())
    }
}

use crate::error::{IoContext, Result};
use std::path::Path;

/// Data rows of a CSV file: its complete lines after the header, counted in 64 KiB
/// chunks (no line is held).
pub fn count_rows(path: &Path) -> Result<usize> {
    use std::io::Read;
    // a device or a FIFO (trace.csv -> /dev/zero) never ends: a regular file only
    if std::fs::metadata(path).is_ok_and(|m| !m.is_file()) {
        return Err(crate::error::Error::input(format!(
            "{}: not a regular file (a device, a FIFO or a socket)",
            path.display()
        )));
    }
    let mut f = std::fs::File::open(path).at(path, "opening")?;
    let mut buf = vec![0u8; 1 << 16];
    let mut n = 0usize;
    loop {
        let k = f.read(&mut buf).at(path, "reading")?;
        if k == 0 {
            break;
        }
        n += buf[..k].iter().filter(|&&b| b == b'\n').count();
    }
    Ok(n.saturating_sub(1))
}
