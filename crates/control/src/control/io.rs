//! The controller's inputs at build time (its frames, the locked joints, the cylinders'
//! geometry) and what it reports each update.
use crate::Real;
use nalgebra::Vector3;

type V3 = Vector3<Real>;

/// What the controller reports each update (for the trace).
#[derive(Debug, Clone, Copy, Default)]
pub struct ControlStatus {
    /// Selection diagonal (C axes x, y, z, rx, ry, rz).
    pub s: [Real; 6],
    /// Condition number of the 6x6 Jacobian and whether the damped inverse was used.
    pub cond: Real,
    pub damped: bool,
    /// Whether any effort hit the URDF limit (saturated).
    pub saturated: bool,
    /// What the loop reads of the update (the seam's [`crate::sim::Estimate`]): the segment
    /// pose by the controller's kinematics; C's axes and the control point F (T, or the
    /// leading face centre, `controller.control_point`); the sensed wrench in C about F; the
    /// F/T reading as supervised (a suspect one replaced by the last good one) and after
    /// compensation (the raw one for the ideal sensor), about S; the momentum observer's
    /// wrench estimate in C about F.
    pub estimate: crate::sim::Estimate,
    /// Resolved acceleration in C.
    pub a_C: [Real; 6],
    /// Whether the F/T reading was held from an earlier sample (lost, frozen or saturated).
    pub ft_held: bool,
    /// Whether the controller has fallen back to position control (F/T timeout).
    pub ft_fallback: bool,
    /// The constraint frame's origin (W) and how many tips act (eq. 7-8) at this update.
    pub p_WC: V3,
    pub tips_acting: usize,
    /// The momentum observer's residual's part outside the range of Jᵀ.
    pub est_outside: Real,
}

/// Where the acting thrust cylinders are: each tip (ball centre) at stroke 0 and the axis it
/// strokes along (W). The controller's only knowledge of the tips besides their strokes.
#[derive(Debug, Clone, PartialEq)]
pub struct CylinderGeometry {
    pub p0_W: Vec<V3>,
    pub axis_W: V3,
}

impl CylinderGeometry {
    /// Tip positions from the strokes: `p0 + axis · stroke`.
    pub fn tips_into(&self, strokes: &[Real], out: &mut [V3]) {
        for ((o, p0), s) in out.iter_mut().zip(&self.p0_W).zip(strokes) {
            *o = p0 + self.axis_W * *s;
        }
    }
}

/// The frames the controller needs (frame ids of its model) and which joints stay locked.
#[derive(Debug, Clone)]
pub struct ControllerSetup {
    pub segment_frame: usize,
    pub sensor_frame: usize,
    /// The segment's section (its control point).
    pub sector: crate::scene::Sector,
    /// The span eq. (7)-(8) takes (the rear face's: see [`crate::scene::Layout::reach`]).
    pub reach: crate::scene::Sector,
    /// Joints held during a placement (q0); the other six are the controller's.
    pub locked: Vec<usize>,
    pub cylinders: CylinderGeometry,
    /// The flange sensor's payload compensation; `None` for the ideal sensor (its reading is
    /// the contact wrench).
    pub payload: Option<super::payload::PayloadSetup>,
    /// The Coulomb friction the controller believes per model joint (N m or N) and its
    /// smoothing velocity (issue 16: subtracted from the measured efforts).
    pub coulomb_model: Vec<Real>,
    pub coulomb_velocity: Real,
    /// Free-space travel before the placement (issue 18), if any.
    pub travel: Option<super::travel::TravelSetup>,
}
