//! The trace: one CSV row per controller sample, units in the header. Its layout is defined
//! once, in [`schema`] (MuJoCo's `mjxmacro.h` idea): the header, the writer ([`writer`]) and
//! the reader ([`reader`]) all derive from it, so a column cannot reach one and miss another.
pub mod reader;
pub mod schema;
pub mod writer;

pub use reader::Trace;
pub use schema::{Columns, JointUnit, Mode, Record, Schema, SourceRecord, Status};
pub use writer::TraceWriter;
