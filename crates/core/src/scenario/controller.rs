//! The hybrid controller's configuration (paper §3): the law of each C axis, the gains of
//! eq. (16)-(24) with the paper's §3.7 values as defaults, the supervision's timings.
use super::{ForceSource, Observer};
use crate::Real;
use serde::{Deserialize, Serialize};

/// The point of the segment whose position the laws control (and about which the sensed
/// torque is taken).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize, Default)]
#[serde(rename_all = "snake_case")]
pub enum ControlPoint {
    /// The centre of gravity, the paper's body b4 frame.
    #[default]
    Cog,
    /// The leading face's centre at the mean radius, where the segment meets the ring: a turn
    /// about C.x to lie flush then leaves the face where it was (a remote centre of
    /// compliance at the contact).
    LeadingFace,
}

/// Which law drives a C axis.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum Law {
    Position,
    Force,
    Impedance,
}

fn is_zero(v: &Real) -> bool {
    *v == 0.0
}
fn alignment_resolution() -> Real {
    1e-4
}
fn is_alignment_resolution(v: &Real) -> bool {
    *v == alignment_resolution()
}
fn is_zero3(v: &[Real; 3]) -> bool {
    v.iter().all(|x| *x == 0.0)
}

/// The hybrid controller (paper §3); defaults are the controller `paper.toml` ships (paper
/// §3.7's gains, with the three extensions of docs/DESIGN.md §7).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct Controller {
    pub rate_hz: Real,
    /// Law of each C axis: translations x, y, z and rotations rx, ry, rz.
    pub laws: Laws,
    /// The controlled point of the segment (default `leading_face`; the paper's is `cog`).
    pub control_point: ControlPoint,
    /// Desired contact force on the segment along C.y (N) (what the sensor should read).
    pub f_d_n: Real,
    /// The wrench the laws close on: `ft` (the flange sensor) or `observer` (estimated from
    /// the joint efforts, issue 16). Left out of the written scenario while `ft`.
    #[serde(skip_serializing_if = "ForceSource::is_default")]
    pub force_source: ForceSource,
    /// The momentum observer (runs beside the F/T sensor in every run, for the trace).
    #[serde(skip_serializing_if = "Observer::is_default")]
    pub observer: Observer,
    pub selection: Selection,
    pub position: PositionGains,
    pub force: ForceGains,
    pub impedance: ImpedanceGains,
    /// Damped least-squares inverse of J when its condition number exceeds `cond_max`.
    pub cond_max: Real,
    pub damping_lambda: Real,
    /// Integral action on the position-controlled axes (1/s^3 per m); 0 = off (paper).
    pub position_ki: Real,
    /// Bandwidth (Hz) of a task-space disturbance observer that learns the residual of the
    /// feedback linearization (eq. 9 on the mismatched model: measured segment acceleration
    /// minus the commanded one, low-passed) and subtracts it from the commanded
    /// acceleration; 0 = off (the paper). Default 1 Hz, not in the paper: see
    /// results/montecarlo/README.md.
    pub dob_hz: Real,
    /// F/T supervision: a reading that is lost (NaN), frozen (bit-identical and non-zero,
    /// which a live sensor never is) or saturated is replaced by the last good one and
    /// flagged; after `ft_timeout_s` of such readings in a row the controller falls back to
    /// position control, holding the pose it has then, with S ramped to 0 over
    /// `ft_fallback_ramp_s` (latched for the rest of the run).
    pub ft_timeout_s: Real,
    pub ft_fallback_ramp_s: Real,
    /// Contact supervision: a raw C.y force inside the dead band of eq. (16),
    /// (`selection.f_ref2_n`, `selection.f_ref1_n`), for `contact_loss_s`
    /// in a row while engaged (longer than the tips' bounces on first contact, up to 30 ms
    /// in the paper run) releases the contact: the pose at that moment is held, the force
    /// and impedance laws' outputs are frozen and S fades to 0 over `release_ramp_s`, after
    /// which the selection's filter restarts from 0 (a new contact engages smoothly). When
    /// the lost contact had lasted 10 × `contact_loss_s`, the laws' outputs are frozen from
    /// the first lost sample on (no reaction to the vanished force).
    pub contact_loss_s: Real,
    pub release_ramp_s: Real,
    /// Clamp joint efforts to the URDF `<limit effort>` (flagged either way).
    pub saturate_efforts: bool,
    /// Offset of the impedance laws' set-point from the hold pose (m, along C; issue 18: a
    /// ring segment pressed into its placed neighbour along C.z with `p_li` times it).
    #[serde(default, skip_serializing_if = "is_zero3")]
    pub impedance_setpoint_C_m: [Real; 3],
    /// Alignment sensing (issue 18; 0: off): two laser line sensors at the ends of the
    /// leading face read the radial step of the segment against the ring behind it (with
    /// `alignment_resolution_m`); the radial axis (C.x) and the roll about T.y (through the centre of gravity)
    /// (C.y rotation), both position laws, then servo their mean and difference to zero,
    /// low-passed at this frequency (Hz), instead of holding the model's estimate of the
    /// start pose.
    #[serde(default, skip_serializing_if = "is_zero")]
    pub alignment_hz: Real,
    #[serde(
        default = "alignment_resolution",
        skip_serializing_if = "is_alignment_resolution"
    )]
    pub alignment_resolution_m: Real,
}

#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Laws {
    pub x: Law,
    pub y: Law,
    pub z: Law,
    pub rx: Law,
    pub ry: Law,
    pub rz: Law,
}

/// Eq. (16)-(18): smooth selection triggered by the C.y force.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct Selection {
    /// Upper threshold (N) and lower threshold (N) of eq. (16).
    pub f_ref1_n: Real,
    pub f_ref2_n: Real,
    /// Steepness (1/N) of eq. (17).
    pub alpha_per_n: Real,
    /// First-order low-pass (Hz) on the trigger force (0 = raw sensor force): keeps S from
    /// following single-sample force transients (the ring impact), not in the paper.
    pub filter_hz: Real,
}

impl Default for Selection {
    fn default() -> Self {
        Selection {
            f_ref1_n: 20.0,
            f_ref2_n: -20.0,
            alpha_per_n: 0.02,
            filter_hz: 1.0,
        }
    }
}

/// Eq. (19)-(20).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct PositionGains {
    pub p_l: Real,
    pub d_l: Real,
    pub p_o: Real,
    pub d_o: Real,
}

impl Default for PositionGains {
    fn default() -> Self {
        PositionGains {
            p_l: 10.0,
            d_l: 6.3,
            p_o: 10.0,
            d_o: 6.3,
        }
    }
}

/// Eq. (22)-(23).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct ForceGains {
    pub p_fp: Real,
    pub d_f: Real,
    pub p_f: Real,
    pub p_i: Real,
}

impl Default for ForceGains {
    fn default() -> Self {
        ForceGains {
            p_fp: 10.0,
            d_f: 6.3,
            p_f: 5.0e-3,
            p_i: 5.0e-3,
        }
    }
}

/// Eq. (24): translational (z) and rotational impedance.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct ImpedanceGains {
    pub m_li: Real,
    pub d_li: Real,
    pub p_li: Real,
    pub m_oi: Real,
    pub d_oi: Real,
    pub p_oi: Real,
}

impl Default for ImpedanceGains {
    fn default() -> Self {
        ImpedanceGains {
            // the shipped tangential impedance (paper.toml; the paper's is 500 N/m, 250 N s/m)
            m_li: 100.0,
            d_li: 1000.0,
            p_li: 5000.0,
            m_oi: 300.0,
            d_oi: 50000.0,
            p_oi: 100.0,
        }
    }
}

impl Default for Laws {
    fn default() -> Self {
        use Law::*;
        Laws {
            x: Position,
            y: Force,
            z: Impedance,
            rx: Impedance,
            ry: Position,
            rz: Impedance,
        }
    }
}

impl Default for Controller {
    fn default() -> Self {
        Controller {
            rate_hz: 1000.0,
            laws: Laws::default(),
            // the shipped controller (paper.toml); the paper's is `cog` and `dob_hz = 0`
            control_point: ControlPoint::LeadingFace,
            f_d_n: 500.0,
            force_source: ForceSource::Ft,
            observer: Observer::default(),
            selection: Selection::default(),
            position: PositionGains::default(),
            force: ForceGains::default(),
            impedance: ImpedanceGains::default(),
            cond_max: 100.0,
            damping_lambda: 0.05,
            position_ki: 0.0,
            dob_hz: 1.0,
            ft_timeout_s: 0.05,
            ft_fallback_ramp_s: 0.5,
            contact_loss_s: 0.05,
            release_ramp_s: 0.5,
            saturate_efforts: true,
            impedance_setpoint_C_m: [0.0; 3],
            alignment_hz: 0.0,
            alignment_resolution_m: alignment_resolution(),
        }
    }
}
