//! The segment's environment in a scenario: the ring already built, the thrust cylinders,
//! and the paper's analytic contact law (eq. 2-3).
use super::Segment;
use crate::Real;
use serde::{Deserialize, Serialize};

/// The ring already built: `count` segments with joint gaps.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct Ring {
    /// Axial position (W.y) of the ring face where the new segment first meets it (m).
    pub face_y_m: Real,
    /// Misalignment about C.x (the paper's "yaw", rad) and about C.z (rad).
    pub rot_x_rad: Real,
    pub rot_z_rad: Real,
    /// Radial offset of the ring relative to the segment's slot (m, along C.x).
    pub radial_offset_m: Real,
    pub segments: usize,
    /// Angle of the ring's joints relative to the new segment's slot (deg): built rings are
    /// staggered, so by default a joint of the ring lies behind the middle of the new
    /// segment (22.5° = half a segment), not behind its ends.
    pub stagger_deg: Real,
    /// Gap between neighbouring ring segments (m, at the mean radius).
    pub joint_gap_m: Real,
    /// Ring width along the tunnel (m).
    pub width_m: Real,
    /// Engine mode: the ring face is the paper's mass-spring-damper environment (§2.2): a
    /// body of `mount_mass_kg` (the face's effective moving mass) on an axial spring
    /// `mount_stiffness_n_m` and damper `mount_damping_n_s_m` (the compliance of the built
    /// lining and its gaskets); the segment-ring contact itself is rapier's.
    /// `mount_stiffness_n_m = 0`: a rigid, fixed ring (rapier's contact alone, which the
    /// paper's force gains cannot hold: see results/paper/README.md).
    pub mount_mass_kg: Real,
    pub mount_stiffness_n_m: Real,
    pub mount_damping_n_s_m: Real,
    /// `slot` (default): the ring is placed relative to the segment's start (face, tilts and
    /// offset about the slot's C axes); `tunnel` (a ring build): absolute, its face at
    /// W.y = `face_y_m`, tilted by `rot_x_rad` about W.x then `rot_z_rad` about W.z through
    /// the tunnel axis on the face, its axis offset by `radial_offset_m` along W.x, its
    /// joints at `stagger_deg + k · 360/segments` from the crown.
    #[serde(default, skip_serializing_if = "RingFrame::is_slot")]
    pub frame: RingFrame,
    /// What the new segment meets (issue 30; in analytic mode it only gates the probes, which
    /// test ring material): `plane` (default), the face as
    /// one plane (a box whose face is the ring's), or `pieces`, the ring's convex pieces,
    /// whose coplanar edges (facet boundaries, the joint behind the segment's middle) gave
    /// contact normals along the face (a tangential wall, kept by contact recycling:
    /// results/convergence/draws/).
    pub face_contact: RingFace,
}

#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize, Default)]
#[serde(rename_all = "snake_case")]
pub enum RingFace {
    #[default]
    Plane,
    Pieces,
}

#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize, Default)]
#[serde(rename_all = "snake_case")]
pub enum RingFrame {
    #[default]
    Slot,
    Tunnel,
}

impl RingFrame {
    fn is_slot(&self) -> bool {
        *self == RingFrame::Slot
    }
}

impl Default for Ring {
    fn default() -> Self {
        Ring {
            face_y_m: 0.25,
            rot_x_rad: 0.05,
            rot_z_rad: 0.0,
            radial_offset_m: 0.0,
            segments: 8,
            stagger_deg: 22.5,
            joint_gap_m: 0.005,
            width_m: 1.0,
            mount_mass_kg: 5.0,
            mount_stiffness_n_m: 1.0e6,
            mount_damping_n_s_m: 1.0e4,
            frame: RingFrame::Slot,
            face_contact: RingFace::Plane,
        }
    }
}

/// The hydraulic thrust cylinders (paper §2.3): velocity-commanded tips along W.y.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct Cylinders {
    pub count: usize,
    /// Radius of the cylinder axes around the spine (m); default (r1 + r2) / 2.
    pub radius_m: Option<Real>,
    /// Angle of cylinder 0 from the crown, and spacing (deg); angles turn about +W.y.
    pub angle0_deg: Real,
    pub spacing_deg: Option<Real>,
    pub tip_radius_m: Real,
    pub tip_mass_kg: Real,
    /// Gap between the tips and the segment's rear face at t = 0 (m).
    pub start_gap_m: Real,
    /// Schedule: the tips advance at `speed_m_s` from `start_s` until `stroke_m` is used,
    /// then hold.
    pub start_s: Real,
    pub speed_m_s: Real,
    pub stroke_m: Real,
    /// Relief pressure × piston area (N).
    pub force_limit_n: Real,
    /// Oil-column stiffness (N/m) and the valve's damping (N s/m).
    pub stiffness_n_m: Real,
    pub damping_n_s_m: Real,
    /// Cylinders whose tips lie within this distance of the segment's outline at the start
    /// (m; 0 = eq. (7)-(8) exactly) are built movable and extend with the schedule; the
    /// others stay retracted. A margin lets a cylinder beside the segment extend and scrape
    /// its end face (seen: 2.1 kN sideways on a 67° segment, 56 mm off its slot).
    pub reach_margin_m: Real,
}

impl Default for Cylinders {
    fn default() -> Self {
        Cylinders {
            count: 16,
            radius_m: None,
            angle0_deg: 11.25,
            spacing_deg: None,
            tip_radius_m: 0.05,
            tip_mass_kg: 20.0,
            start_gap_m: 0.375,
            start_s: 0.0,
            speed_m_s: 0.078125,
            stroke_m: 1.0,
            force_limit_n: 700.0,
            stiffness_n_m: 2.0e7,
            damping_n_s_m: 2.0e4,
            reach_margin_m: 0.0,
        }
    }
}

/// Analytic contact law, paper eq. (2)-(3).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct Analytic {
    /// `unilateral` (push only, default) or `exact` (eq. 3 as written: pulls before contact).
    pub law: ContactLaw,
    pub ring: ContactParams,
    pub tips: ContactParams,
    /// Optional Coulomb friction coefficient (0: normal force only, as the paper).
    pub friction: Real,
    /// `exact` law only: points farther than this from the environment feel no force (m);
    /// eq. (3) as written pulls with about `Ke / (π α)` at any distance.
    pub exact_cutoff_m: Real,
}

impl Default for Analytic {
    fn default() -> Self {
        Analytic {
            law: ContactLaw::Unilateral,
            ring: ContactParams {
                alpha_per_m: 1.0e4,
                ke_n_m: 1.0e6,
                de_n_s_m: 1.0e4,
            },
            tips: ContactParams {
                alpha_per_m: 1.0e4,
                ke_n_m: 2.0e6,
                de_n_s_m: 2.0e4,
            },
            friction: 0.0,
            exact_cutoff_m: 0.01,
        }
    }
}

#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize, Default)]
#[serde(rename_all = "snake_case")]
pub enum ContactLaw {
    #[default]
    Unilateral,
    Exact,
}

/// One contact source's law, eq. (3): `x - x_e` is the source's deepest penetration, the
/// force acts at the penetration-weighted centre of the penetrating points (the centre of
/// pressure of a flat face on linear springs).
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct ContactParams {
    /// Steepness of the switching function g (1/m).
    pub alpha_per_m: Real,
    pub ke_n_m: Real,
    pub de_n_s_m: Real,
}

impl Cylinders {
    pub fn radius(&self, seg: &Segment) -> Real {
        self.radius_m.unwrap_or((seg.r1_m + seg.r2_m) / 2.0)
    }
    pub fn spacing_deg(&self) -> Real {
        self.spacing_deg
            .unwrap_or(360.0 / self.count.max(1) as Real)
    }
}
