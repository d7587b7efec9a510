//! A whole ring (issue 18): the slots and build order ([`plan`]), the build in the engine
//! ([`build`]), the quality of what was built ([`quality`]), the outputs ([`report`]).
pub mod build;
mod phases;
pub mod plan;
pub mod quality;
mod record;
pub mod report;

pub use build::{build_ring, RingOutcome, SegmentRecord};
