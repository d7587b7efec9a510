//! Force control without a force sensor (issue 16, paper §4's open question): the joints'
//! effort measurement (chamber pressures times piston areas), the friction the controller
//! does not know exactly, and the generalized-momentum observer that estimates the contact
//! wrench from them.
use crate::Real;
use serde::{Deserialize, Serialize};

/// The actuators as the plant has them and as their pressure sensors measure them. Effort
/// quantities are fractions of each joint's URDF effort limit (a pressure transducer's
/// accuracy is quoted in % of full scale, and full scale is the relief pressure).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct Actuators {
    /// White noise of the measured effort (standard deviation, fraction of the limit).
    pub effort_noise: Real,
    /// Resolution of the measured effort (quantization step, fraction of the limit).
    pub effort_resolution: Real,
    /// Offset of each joint's measured effort: uniform in ±this (fraction of the limit),
    /// seeded per joint (a pressure sensor's zero error).
    pub effort_offset: Real,
    /// The true Coulomb friction of each joint (seals, guides), a fraction of its limit,
    /// smoothed as `c tanh(q̇ / coulomb_velocity)` (rad/s or m/s).
    pub coulomb: Real,
    pub coulomb_velocity: Real,
    /// What the controller's friction model gets wrong: its Coulomb level is the true one
    /// times `1 + u`, its viscous damping the URDF's while the plant's is the URDF's times
    /// `1 + v`; `u`, `v` uniform in ±these, seeded per joint.
    pub coulomb_model_error: Real,
    pub viscous_error: Real,
}

impl Default for Actuators {
    fn default() -> Self {
        Actuators {
            effort_noise: 0.0,
            effort_resolution: 0.0,
            effort_offset: 0.0,
            coulomb: 0.0,
            coulomb_velocity: 0.05,
            coulomb_model_error: 0.0,
            viscous_error: 0.0,
        }
    }
}

impl Actuators {
    pub fn is_default(&self) -> bool {
        *self == Actuators::default()
    }
}

/// Which wrench the force and impedance laws close on.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize, Default)]
#[serde(rename_all = "snake_case")]
pub enum ForceSource {
    /// The flange F/T sensor (compensated for the payload).
    #[default]
    Ft,
    /// The momentum observer's estimate from the joint efforts and encoders alone.
    Observer,
}

impl ForceSource {
    pub fn is_default(&self) -> bool {
        *self == ForceSource::Ft
    }
}

/// The generalized-momentum observer (De Luca and Mattone 2003; Haddadin, De Luca and
/// Albu-Schäffer 2017, eq. 19): `r = K_O (p − ∫(τ + Cᵀq̇ − g + r) dt − p0)`, `p = D(q) q̇`,
/// on the controller's own model; `ṙ = K_O (τ_ext − r)`.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct Observer {
    /// `K_O` (rad/s): the estimate's bandwidth (its lag is 1 / K_O).
    pub gain_rad_s: Real,
    /// Zero the estimate with its mean over the window (at rest, before contact): what the
    /// model's gravity and the friction model get wrong there.
    pub tare: bool,
    pub tare_start_s: Real,
    pub tare_duration_s: Real,
    /// Damping of the pseudo-inverse of Jᵀ that maps the residual to a wrench (its units:
    /// those of J's entries, m or 1).
    pub damping_lambda: Real,
}

impl Default for Observer {
    fn default() -> Self {
        Observer {
            gain_rad_s: 20.0,
            tare: true,
            tare_start_s: 3.5,
            tare_duration_s: 1.0,
            damping_lambda: 0.0,
        }
    }
}

impl Observer {
    pub fn is_default(&self) -> bool {
        *self == Observer::default()
    }
}
