//! The controller seam (issue 29): what a controller of the erector is to the loop. Drake's
//! controller systems are the model: measurements in (its input port), joint efforts out,
//! and its own telemetry as named outputs declared once; MuJoCo's `mjcb_control` is the
//! callback that the loop calls once a controller sample.
//!
//! The loop hands a controller only what the sensors deliver ([`Measurements`]); it never
//! sees engine truth. What it reports back is optional and read only for traces and the
//! summary's diagnostics: the pass criteria judge the truth alone.
//!
//! ```no_run
//! use erector::sim::{Controller, Measurements};
//! /// Holds every joint where it started, on a PD law (no gravity model: it sags).
//! struct Hold { q0: Option<Vec<f64>> }
//! impl Controller for Hold {
//!     fn update(&mut self, m: &Measurements, tau: &mut [f64]) {
//!         let q0 = self.q0.get_or_insert_with(|| m.q.clone());
//!         for k in 0..tau.len() {
//!             tau[k] = 5.0e4 * (q0[k] - m.q[k]) - 1.0e4 * m.qd[k];
//!         }
//!     }
//! }
//! ```
use crate::Real;
use nalgebra::{Matrix3, Vector3};

pub use crate::sensor::Measurements;

type V3 = Vector3<Real>;

/// A controller: called once a controller sample (`controller.rate_hz`) with what the sensors
/// deliver; writes an effort (N m or N) for every joint of the URDF, in model order. Efforts
/// on locked joints are ignored by the plant.
pub trait Controller: Send {
    /// One update: `m` at the sample's time, `tau` the efforts held until the next sample.
    fn update(&mut self, m: &Measurements, tau: &mut [Real]);

    /// The names (units in them, as the trace's) of the controller's own telemetry, written
    /// as one group of the trace; declared once, read once when the trace opens.
    fn telemetry_names(&self) -> Vec<String> {
        Vec::new()
    }

    /// The last update's telemetry, in [`Controller::telemetry_names`] order.
    fn telemetry(&self, _out: &mut [Real]) {}

    /// What the controller believes after the last update, if it keeps such an estimate: the
    /// trace's `est_*` and sensing-beside-truth columns compare it with the truth.
    fn estimate(&self) -> Option<&Estimate> {
        None
    }

    /// Flags of the last update that the summary counts (not criteria).
    fn diagnostics(&self) -> Diagnostics {
        Diagnostics::default()
    }
}

/// A controller's estimate at its last update (all in W unless said).
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct Estimate {
    /// The segment frame T's pose by the controller's own kinematics.
    pub p_WT: V3,
    pub R_WT: Matrix3<Real>,
    /// The frame its laws act in (the constraint frame C) and its control point F.
    pub R_WC: Matrix3<Real>,
    pub p_WF: V3,
    /// The wrench it acts on: in C, about F, `[f; τ]`.
    pub wrench_C: [Real; 6],
    /// The F/T reading as it supervised it (about S, in S), and after its own compensation.
    pub raw_S: [Real; 6],
    pub comp_S: [Real; 6],
    /// A sensorless estimate of the contact wrench (in C about F; NaN if it has none).
    pub est_C: [Real; 6],
}

/// Flags of one update. The default is a controller that reports none of them.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Diagnostics {
    /// Selection diagonal of a hybrid law (C axes x, y, z, rx, ry, rz; 0 if none).
    pub s: [Real; 6],
    /// Condition number of its task Jacobian (NaN if none), and whether it was damped.
    pub cond: Real,
    pub damped: bool,
    /// Whether an effort was clamped to its limit.
    pub saturated: bool,
    /// Whether it held an earlier F/T reading, and whether it fell back to position control.
    pub ft_held: bool,
    pub ft_fallback: bool,
}

impl Default for Diagnostics {
    fn default() -> Self {
        Diagnostics {
            s: [0.0; 6],
            cond: Real::NAN,
            damped: false,
            saturated: false,
            ft_held: false,
            ft_fallback: false,
        }
    }
}
