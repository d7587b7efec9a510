//! Parametric geometry of the tunnel scene (paper §2.2-2.3, docs/DESIGN.md §4), from the scenario:
//! the segment (hollow-cylinder sector, paper Fig. 6) as a compound of convex pieces, the
//! ring already built (8 fixed segments with joint gaps, misaligned), and the 16 thrust
//! cylinders with the eq. (7)-(8) test of which tips can act on the segment.
//!
//! Angles around the tunnel are measured from the crown, turning about +W.y: the direction
//! of angle θ is `(sin θ, 0, cos θ)`. In the segment frame T (x radial, y axial, z
//! tangential, origin at the COG), the cylinder axis is the line `x = -x_c, z = 0` and a
//! point of the segment at radius r, arc angle θ, axial y is `(r cos θ - x_c, y, r sin θ)`.
mod sector;
mod tapered;
mod tunnel;

pub use sector::Sector;
pub use tapered::Tapered;
use tunnel::ring_pieces;
pub use tunnel::{pose6, ring_tunnel, to_pose6, tunnel_tilt, PlacedPiece};

use crate::model::Iso;
use crate::scenario::{Cylinders, Ring, Segment};
use crate::Real;
use nalgebra::{Matrix3, Point3, Translation3, UnitQuaternion, Vector3};
use parry3d_f64::shape::SharedShape;

/// Direction of angle `theta` (rad) around the tunnel axis.
pub fn around(theta: Real) -> Vector3<Real> {
    Vector3::new(theta.sin(), 0.0, theta.cos())
}

/// Eq. (7)-(8): can a thrust-cylinder tip at `p_T` (tip position in the segment frame T)
/// act on the segment? It must lie between `r1` and `r2` and inside the span `phi`
/// (boundaries included); its axial position does not matter.
pub fn tip_can_act(sector: &Sector, p_T: &Vector3<Real>) -> bool {
    tip_within(sector, p_T, 0.0)
}

/// Whether a tip at `p_T` lies within `margin` (m, radially and along the arc) of the
/// sector's outline in its face plane: eq. (7)-(8) widened.
pub fn tip_within(sector: &Sector, p_T: &Vector3<Real>, margin: Real) -> bool {
    let (x, z) = (p_T.x + sector.x_c(), p_T.z);
    let r = x.hypot(z);
    let theta = z.atan2(x);
    let eps = 1e-12 + margin;
    r >= sector.r1 - eps && r <= sector.r2 + eps && theta.abs() * r <= (sector.phi / 2.0) * r + eps
}

/// One fixed segment of the ring, in the ring frame R (face at y_R = 0).
#[derive(Debug, Clone)]
pub struct RingPiece {
    /// Angle of its centre line around the tunnel (rad).
    pub angle: Real,
    /// Pose of the piece's own sector frame in R.
    pub X_RP: Iso,
    pub shape: SharedShape,
}

/// The ring already built.
#[derive(Debug, Clone)]
pub struct RingGeometry {
    /// Pose of the ring frame in W (face plane `y_R = 0`, ring in `y_R > 0`).
    pub X_WR: Iso,
    pub pieces: Vec<RingPiece>,
    pub sector: Sector,
    /// The new segment's slot on the face, in R: its target point (the slot's centre line at
    /// the mean radius, on the face) and its radial and tangential axes.
    pub slot_R: Vector3<Real>,
    pub slot_x_R: Vector3<Real>,
    pub slot_z_R: Vector3<Real>,
}

/// A point's offset from the slot target in the ring face's plane (m).
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct InPlane {
    /// Along the slot's radial axis (C.x of the ring).
    pub radial_m: Real,
    /// Along the slot's tangential axis (C.z of the ring).
    pub tangential_m: Real,
}

impl InPlane {
    pub fn norm(&self) -> Real {
        self.radial_m.hypot(self.tangential_m)
    }
}

impl RingGeometry {
    /// The ring's collider shape: one compound of all its pieces, in the ring frame R.
    pub fn compound(&self) -> SharedShape {
        SharedShape::compound(
            self.pieces
                .iter()
                .map(|p| (parry3d_f64::math::Pose::from(p.X_RP), p.shape.clone()))
                .collect(),
        )
    }

    /// Unit normal of the ring face in W, pointing into the ring (towards +y).
    pub fn face_normal_W(&self) -> Vector3<Real> {
        self.X_WR.rotation * Vector3::y()
    }

    /// The in-plane offset of the point `p_W` from the slot target, with the ring at `X_WR`
    /// (its live pose: on its mount it moves along its normal only).
    pub fn in_plane(&self, X_WR: &Iso, p_W: &Vector3<Real>) -> InPlane {
        let d = X_WR.inverse_transform_point(&Point3::from(*p_W)).coords - self.slot_R;
        InPlane {
            radial_m: d.dot(&self.slot_x_R),
            tangential_m: d.dot(&self.slot_z_R),
        }
    }
}

/// Pose of a sector frame (T-like axes) whose centre line is at angle `angle` around the
/// tunnel, COG at axial `y`: x radial, y axial, z = x × y.
pub fn sector_pose(sector: &Sector, angle: Real, y: Real) -> Iso {
    let x = around(angle);
    let yv = Vector3::y();
    let z = x.cross(&yv);
    let rot = nalgebra::Rotation3::from_matrix_unchecked(Matrix3::from_columns(&[x, yv, z]));
    Iso::from_parts(
        Translation3::from(x * sector.x_c() + yv * y),
        UnitQuaternion::from_rotation_matrix(&rot),
    )
}

/// Builds the ring for a segment whose start pose is `X_WT0` (sector `seg`, slot angle `q0`).
///
/// `face_y_m` is the axial position of the ring face where the segment's leading face first
/// meets it: the misalignment rotations (about C.x, then C.z, through the slot's centre on
/// the face) are applied first, then the ring is shifted along W.y so that the first of the
/// leading-face corners to touch has exactly `face_y_m - y_lead` to travel, `y_lead` being
/// the leading face's start position.
pub fn ring(ring: &Ring, seg: &Sector, pieces: usize, q0: Real, X_WT0: &Iso) -> RingGeometry {
    let (sector, pieces_list) = ring_pieces(ring, seg, pieces, q0);
    let r_mean = (seg.r1 + seg.r2) / 2.0;
    // misalignment about the slot's C axes through the slot centre on the face
    let cx = around(q0);
    let cy = Vector3::y();
    let cz = cx.cross(&cy);
    let rot = UnitQuaternion::from_axis_angle(&nalgebra::Unit::new_normalize(cx), ring.rot_x_rad)
        * UnitQuaternion::from_axis_angle(&nalgebra::Unit::new_normalize(cz), ring.rot_z_rad);
    let p0 = cx * r_mean;
    let x0 = Iso::from_parts(Translation3::from(p0), rot)
        * Iso::from_parts(
            Translation3::from(-p0 + cx * ring.radial_offset_m),
            UnitQuaternion::identity(),
        );
    // shift along W.y: first contact after `face_y - y_lead` of travel
    let n_w = x0.rotation * Vector3::y();
    let corners: Vec<Vector3<Real>> = [seg.r1, seg.r2]
        .iter()
        .flat_map(|&r| {
            [-seg.phi / 2.0, seg.phi / 2.0].map(|t| {
                X_WT0
                    .transform_point(&Point3::from(seg.point(r, t, seg.w / 2.0)))
                    .coords
            })
        })
        .collect();
    let y_lead = corners
        .iter()
        .map(|c| c.y)
        .fold(Real::NEG_INFINITY, Real::max);
    let p_face = x0.translation.vector;
    let travel = corners
        .iter()
        .map(|c| n_w.dot(&(p_face - c)) / n_w.y)
        .fold(Real::INFINITY, Real::min);
    let shift = (ring.face_y_m - y_lead) - travel;
    let X_WR = Iso::from_parts(
        Translation3::new(0.0, shift, 0.0),
        UnitQuaternion::identity(),
    ) * x0;
    // the slot in R: before the misalignment and the axial shift, R is W; the ring's own
    // axis is offset by `radial_offset_m` from the segment's slot
    let slot_x_R = cx;
    RingGeometry {
        X_WR,
        pieces: pieces_list,
        sector,
        slot_R: cx * r_mean,
        slot_x_R,
        slot_z_R: slot_x_R.cross(&Vector3::y()),
    }
}

/// One thrust cylinder.
#[derive(Debug, Clone, PartialEq)]
pub struct Cylinder {
    pub index: usize,
    /// Angle around the tunnel (rad).
    pub angle: Real,
    /// Tip (ball centre) position at stroke 0, in W.
    pub p0_W: Vector3<Real>,
    /// Whether its tip can reach the segment: within `cylinders.reach_margin_m` of the
    /// segment's outline at the start pose (such cylinders are built movable and extend on
    /// the schedule; which of them act at a sample is eq. (7)-(8) then).
    pub acts: bool,
}

/// The thrust cylinders for a segment at `X_WT0` whose rear face is at `y_rear`.
pub fn cylinders(
    c: &Cylinders,
    seg: &Segment,
    sector: &Sector,
    X_WT0: &Iso,
    y_rear: Real,
) -> Vec<Cylinder> {
    let radius = c.radius(seg);
    let spacing = c.spacing_deg().to_radians();
    (0..c.count)
        .map(|k| {
            let angle = c.angle0_deg.to_radians() + spacing * k as Real;
            let mut p = around(angle) * radius;
            p.y = y_rear - c.start_gap_m - c.tip_radius_m;
            let p_T = X_WT0.inverse_transform_point(&Point3::from(p)).coords;
            Cylinder {
                index: k,
                angle,
                p0_W: p,
                acts: tip_within(sector, &p_T, c.reach_margin_m),
            }
        })
        .collect()
}

/// The static scene of a placement, from the scenario and the segment's start pose `X_WT0`:
/// what the plant builds its bodies from and the replay draws, so both see the same geometry.
#[derive(Debug, Clone)]
pub struct Layout {
    pub sector: Sector,
    /// The span the tips' eq. (7)-(8) test takes: the rear face's, which a tapered segment
    /// has narrower or wider than its mean (the sector itself otherwise).
    pub reach: Sector,
    /// Convex pieces of the segment collider.
    pub pieces: usize,
    /// The segment frame T at t = 0 (W).
    pub X_WT0: Iso,
    pub ring: RingGeometry,
    /// Every thrust cylinder; those that can reach the segment have `acts`.
    pub cylinders: Vec<Cylinder>,
    /// The segments of the ring under construction already placed (a ring build).
    pub placed: Vec<PlacedPiece>,
}

impl Layout {
    pub fn new(sc: &crate::scenario::Scenario, X_WT0: &Iso) -> Layout {
        let sector = Sector::from_segment(&sc.segment);
        let pieces = sc.segment.pieces;
        // a ring build's travel starts away from the slot: the slot's pose places the scene
        let X_slot = sc.ring_state.slot_pose_W.map_or(*X_WT0, |p| pose6(&p));
        // the slot's angle: the first joint's (it faces the slot), or the slot pose's
        let q_slot = match sc.ring_state.slot_pose_W {
            Some(p) => p[0].atan2(p[2]),
            None => sc.robot.q0_rad,
        };
        let ring = match sc.ring.frame {
            crate::scenario::RingFrame::Slot => ring(&sc.ring, &sector, pieces, q_slot, &X_slot),
            crate::scenario::RingFrame::Tunnel => ring_tunnel(&sc.ring, &sector, pieces, q_slot),
        };
        let y_rear = X_slot.translation.vector.y - sector.w / 2.0;
        // the tips push the rear face: a tapered segment's is narrower or wider than its
        // mean span (the narrower side counts, symmetric about the centre line)
        let reach = if sc.segment.taper_deg == [0.0; 2] {
            sector
        } else {
            let t = Tapered::new(sector, sc.segment.taper_deg);
            let rm = (sector.r1 + sector.r2) / 2.0;
            let (a, b) = (
                t.side_angle(0, rm, -sector.w / 2.0),
                t.side_angle(1, rm, -sector.w / 2.0),
            );
            Sector {
                phi: 2.0 * (-a).min(b),
                ..sector
            }
        };
        let cylinders = cylinders(&sc.cylinders, &sc.segment, &reach, &X_slot, y_rear);
        let placed = sc
            .ring_state
            .placed
            .iter()
            .map(|p| PlacedPiece {
                slot: p.slot,
                X_WT: pose6(&p.pose_W),
                shape: Tapered::new(
                    Sector {
                        phi: p.phi_deg.to_radians(),
                        ..sector
                    },
                    p.taper_deg,
                )
                .compound(pieces),
            })
            .collect();
        Layout {
            sector,
            reach,
            pieces,
            X_WT0: *X_WT0,
            ring,
            cylinders,
            placed,
        }
    }

    /// The cylinders that can reach the segment, in order (the trace's `tip0`, `tip1`, ...).
    pub fn acting(&self) -> impl Iterator<Item = &Cylinder> {
        self.cylinders.iter().filter(|c| c.acts)
    }
}

/// Commanded stroke of a cylinder at time `t` (m): advance at `speed` from `start_s` until the
/// stroke is used, then hold.
pub fn stroke_command(c: &Cylinders, t: Real) -> Real {
    (c.speed_m_s * (t - c.start_s)).clamp(0.0, c.stroke_m)
}

/// C from the tips that act on a segment at (`p_T`, `R_WT`) by eq. (7)-(8), or from every
/// tip if none does: the one rule of the controller and the metrics. `acting` is scratch
/// (reserved by the caller: no allocation per sample).
pub fn acting_constraint_frame(
    sector: &Sector,
    tips_W: &[Vector3<Real>],
    p_T: &Vector3<Real>,
    R_WT: &Matrix3<Real>,
    acting: &mut Vec<Vector3<Real>>,
) -> (Vector3<Real>, Matrix3<Real>) {
    acting.clear();
    for p in tips_W {
        if tip_can_act(sector, &(R_WT.transpose() * (p - p_T))) {
            acting.push(*p);
        }
    }
    let tips = if acting.is_empty() {
        tips_W
    } else {
        &acting[..]
    };
    constraint_frame(tips, p_T)
}

/// The constraint frame C (paper Fig. 7): origin at the midpoint of the acting tips, y along
/// the thrust (W.y), x radial through the midpoint, z = x × y. Without tips, C sits at the
/// segment with x radial through it.
pub fn constraint_frame(
    tips_W: &[Vector3<Real>],
    p_T: &Vector3<Real>,
) -> (Vector3<Real>, Matrix3<Real>) {
    let p = if tips_W.is_empty() {
        *p_T
    } else {
        tips_W.iter().fold(Vector3::zeros(), |s, t| s + t) / tips_W.len() as Real
    };
    let y = Vector3::y();
    let mut x = Vector3::new(p.x, 0.0, p.z);
    if x.norm() < 1e-9 {
        x = Vector3::z();
    }
    x.normalize_mut();
    let z = x.cross(&y);
    (p, Matrix3::from_columns(&[x, y, z]))
}
