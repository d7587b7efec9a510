//! An in-memory trace (issue 32: the Python package returns a run's trace as arrays): every
//! row kept as numbers, in the schema's column order, `mode` as its code
//! ([`mode_code`]: 0 free, 1 tips, 2 ring).
use super::schema::{Mode, Record, Schema};
use super::Sink;
use crate::error::Result;
use crate::Real;

/// The code of a mode in [`MemoryTrace`]'s `mode` column.
pub fn mode_code(m: Mode) -> Real {
    match m {
        Mode::Free => 0.0,
        Mode::Tips => 1.0,
        Mode::Ring => 2.0,
    }
}

/// Rows kept in memory, row-major: `rows() x header().len()` numbers.
#[derive(Debug, Clone)]
pub struct MemoryTrace {
    header: Vec<String>,
    data: Vec<Real>,
    values: Vec<Real>,
}

impl MemoryTrace {
    pub fn new(schema: &Schema) -> MemoryTrace {
        let header = schema.header();
        MemoryTrace {
            values: Vec::with_capacity(header.len()),
            header,
            data: Vec::new(),
        }
    }

    /// The column names (the CSV trace's header).
    pub fn header(&self) -> &[String] {
        &self.header
    }

    pub fn rows(&self) -> usize {
        self.data.len() / self.header.len()
    }

    /// Every row's numbers, row after row.
    pub fn data(&self) -> &[Real] {
        &self.data
    }
}

impl Sink for MemoryTrace {
    fn row(&mut self, r: &Record) -> Result<()> {
        r.values_into(&mut self.values);
        debug_assert_eq!(self.values.len() + 2, self.header.len());
        self.data.push(r.t);
        self.data.push(mode_code(r.mode));
        self.data.extend_from_slice(&self.values);
        Ok(())
    }
}
