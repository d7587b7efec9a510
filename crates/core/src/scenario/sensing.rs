//! What the controller may see: the F/T sensor, the joint encoders and the cylinders' stroke
//! sensors, their noise, bias, filter, range and dropout.
use crate::Real;
use serde::{Deserialize, Serialize};

/// What the F/T sensor measures.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize, Default)]
#[serde(rename_all = "snake_case")]
pub enum SensorModel {
    /// At the flange (the URDF's sensor link): the wrench the payload below it transmits,
    /// its weight and inertial forces included; the controller compensates them with its
    /// own payload model.
    #[default]
    Flange,
    /// The contact wrench on the segment alone (perfect payload compensation): the sensor of
    /// the paper's simulation, kept for comparison.
    Ideal,
}

/// The 6-axis F/T sensor in S.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct Sensor {
    pub model: SensorModel,
    /// Zero the compensated reading (its mean over the tare window, the segment hanging
    /// still before the tips touch), as practised with real F/T sensors.
    pub tare: bool,
    pub tare_start_s: Real,
    pub tare_duration_s: Real,
    /// Compensate the payload's inertial wrench too (from the controller's estimated motion),
    /// not only its weight.
    pub compensate_inertia: bool,
    /// With `tare`: identify the payload's mass from the weight read in the tare window
    /// (the model's mass and inertia scaled to it).
    pub identify_mass: bool,
    /// Temperature-like drift (N, N m, in S): the offset approaches it as `1 - exp(-t /
    /// drift_time_s)`.
    pub drift_force_n: [Real; 3],
    pub drift_torque_nm: [Real; 3],
    pub drift_time_s: Real,
    /// White noise standard deviation per axis (N, N m).
    pub noise_force_n: Real,
    pub noise_torque_nm: Real,
    /// Constant bias (N, N m), in S.
    pub bias_force_n: [Real; 3],
    pub bias_torque_nm: [Real; 3],
    /// First-order low-pass cut-off (Hz); 0 = off.
    pub lowpass_hz: Real,
    /// Probability per sample that a reading is lost (NaN).
    pub dropout_probability: Real,
    /// Measuring range per axis (N, N m): the transducer clips beyond it and flags the
    /// sample saturated; 0 = unlimited.
    pub range_force_n: Real,
    pub range_torque_nm: Real,
}

impl Default for Sensor {
    fn default() -> Self {
        Sensor {
            model: SensorModel::Flange,
            tare: true,
            // the paper run's segment hangs still from about 3 s; the tips touch at 4.8 s
            tare_start_s: 3.5,
            tare_duration_s: 1.0,
            compensate_inertia: true,
            identify_mass: true,
            drift_force_n: [0.0; 3],
            drift_torque_nm: [0.0; 3],
            drift_time_s: 600.0,
            noise_force_n: 0.0,
            noise_torque_nm: 0.0,
            bias_force_n: [0.0; 3],
            bias_torque_nm: [0.0; 3],
            lowpass_hz: 0.0,
            dropout_probability: 0.0,
            range_force_n: 0.0,
            range_torque_nm: 0.0,
        }
    }
}

#[derive(Debug, Clone, PartialEq, Serialize, Deserialize, Default)]
#[serde(deny_unknown_fields, default)]
pub struct Encoder {
    /// Quantization step of q (rad or m); 0 = exact.
    pub quantization: Real,
    /// White noise on q and q̇ (standard deviations).
    pub noise_q: Real,
    pub noise_qd: Real,
}

/// The stroke sensor of each thrust cylinder (its piston position along the cylinder axis),
/// from which the controller computes the tip positions with the cylinder geometry it is
/// given at build time.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize, Default)]
#[serde(deny_unknown_fields, default)]
pub struct Stroke {
    /// Quantization step (m); 0 = exact.
    pub quantization_m: Real,
    /// White noise standard deviation (m).
    pub noise_m: Real,
    /// Constant offset of every reading (m).
    pub bias_m: Real,
}

impl Stroke {
    /// Whether every option is off (the exact reading); such a section is not written out.
    pub fn is_default(&self) -> bool {
        *self == Stroke::default()
    }
}
