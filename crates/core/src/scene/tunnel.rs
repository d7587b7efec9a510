//! The ring build's geometry (issue 18): the ring behind in the tunnel frame, the segments
//! already placed, and poses as the scenario writes them.
use super::{around, sector_pose, RingGeometry, RingPiece, Sector};
use crate::model::Iso;
use crate::scenario::Ring;
use crate::Real;
use nalgebra::{Translation3, UnitQuaternion, Vector3};
use parry3d_f64::shape::SharedShape;

/// The ring's segments: `ring.segments` sectors with joint gaps, the first at
/// `angle0 + stagger_deg` (slot frame: `angle0` is the slot's angle; tunnel frame: 0).
pub(super) fn ring_pieces(
    ring: &Ring,
    seg: &Sector,
    pieces: usize,
    angle0: Real,
) -> (Sector, Vec<RingPiece>) {
    let n = ring.segments;
    let pitch = std::f64::consts::TAU / n as Real;
    let r_mean = (seg.r1 + seg.r2) / 2.0;
    let sector = Sector {
        r1: seg.r1,
        r2: seg.r2,
        phi: pitch - ring.joint_gap_m / r_mean,
        w: ring.width_m,
    };
    let list = (0..n)
        .map(|k| {
            let angle = angle0 + ring.stagger_deg.to_radians() + pitch * k as Real;
            RingPiece {
                angle,
                X_RP: sector_pose(&sector, angle, ring.width_m / 2.0),
                shape: sector.hull(pieces),
            }
        })
        .collect();
    (sector, list)
}

/// The ring in the tunnel frame (`ring.frame = "tunnel"`, a ring build): face at
/// `W.y = face_y_m`, tilted about W.x then W.z through the tunnel axis on the face, the
/// axis offset along W.x; the slot at angle `q0`.
pub fn ring_tunnel(ring: &Ring, seg: &Sector, pieces: usize, q0: Real) -> RingGeometry {
    let (sector, pieces_list) = ring_pieces(ring, seg, pieces, 0.0);
    let slot_x_R = around(q0);
    RingGeometry {
        X_WR: Translation3::new(ring.radial_offset_m, ring.face_y_m, 0.0) * tunnel_tilt(ring),
        pieces: pieces_list,
        sector,
        slot_R: slot_x_R * (seg.r1 + seg.r2) / 2.0,
        slot_x_R,
        slot_z_R: slot_x_R.cross(&Vector3::y()),
    }
}

/// The tunnel-frame ring's tilt: about W.x by `rot_x_rad`, then about W.z by `rot_z_rad`.
pub fn tunnel_tilt(ring: &Ring) -> UnitQuaternion<Real> {
    UnitQuaternion::from_axis_angle(&Vector3::x_axis(), ring.rot_x_rad)
        * UnitQuaternion::from_axis_angle(&Vector3::z_axis(), ring.rot_z_rad)
}

/// A pose from translation and rotation vector `[x, y, z, rx, ry, rz]`, and back.
pub fn pose6(p: &[Real; 6]) -> Iso {
    Iso::new(
        Vector3::new(p[0], p[1], p[2]),
        Vector3::new(p[3], p[4], p[5]),
    )
}

pub fn to_pose6(x: &Iso) -> [Real; 6] {
    let t = x.translation.vector;
    let r = x.rotation.scaled_axis();
    [t.x, t.y, t.z, r.x, r.y, r.z]
}

/// A segment of the ring under construction, bolted (issue 18).
#[derive(Debug, Clone)]
pub struct PlacedPiece {
    pub slot: usize,
    /// Its segment frame in W.
    pub X_WT: Iso,
    /// Its collider in its frame (one convex piece a facet).
    pub shape: SharedShape,
}
