//! The built ring's quality as a builder measures it (issue 18), from the bolted poses:
//! (T's +z points to decreasing angle round the tunnel: a segment's side 0, at -φ/2, is
//! its higher-angle side) the radial step at every longitudinal joint (inner surfaces of the two segments at the
//! joint, rear face, mid-width and leading face), the joint gap (the distance of one side's
//! corners from the other side's plane: positive open, negative interference), the step
//! against the ring behind (the inner surface at the leading face against its radius `r1`),
//! and the ovality `(D_max − D_min) / D` of the inner diameters at mid-width (5° bins).
use super::plan::Slot;
use crate::scenario::{Placed, Tolerances};
use crate::scene::{pose6, Sector, Tapered};
use crate::Real;
use nalgebra::{Point3, Vector3};

type V3 = Vector3<Real>;

#[derive(Debug, Clone, serde::Serialize)]
pub struct Joint {
    /// The slots on its lower- and higher-angle side.
    pub slots: [usize; 2],
    pub radial_step_mm: Real,
    pub gap_min_mm: Real,
    pub gap_max_mm: Real,
}

#[derive(Debug, Clone, serde::Serialize)]
pub struct Quality {
    /// Joints between two placed segments.
    pub joints: Vec<Joint>,
    /// Per placed segment: its largest radial step against the ring behind (mm).
    pub ring_step_mm: Vec<(usize, Real)>,
    pub ovality_permille: Option<Real>,
    pub radial_step_max_mm: Real,
    pub ring_step_max_mm: Real,
    /// The smallest and largest joint gap (None without a joint between placed segments).
    pub gap_min_mm: Option<Real>,
    pub gap_max_mm: Option<Real>,
    /// Every measure within `Tolerances` (a gap may close to the engine's allowed
    /// penetration, 0.5 mm, and no further).
    pub within_tolerance: bool,
}

/// A placed segment's geometry: its frame and its tapered shape.
struct Body {
    x: crate::model::Iso,
    t: Tapered,
}

impl Body {
    fn side(&self, s: usize, r: Real, y: Real) -> V3 {
        let sec = &self.t.sector;
        let p = sec.point(r, self.t.side_angle(s, r, y), y);
        self.x.transform_point(&Point3::from(p)).coords
    }
    fn arc(&self, u: Real, r: Real, y: Real) -> V3 {
        let (a, b) = (self.t.side_angle(0, r, y), self.t.side_angle(1, r, y));
        let p = self.t.sector.point(r, a + (b - a) * u, y);
        self.x.transform_point(&Point3::from(p)).coords
    }
}

/// The quality of `placed` (slots `slots`, section `seg`, the ring's axis offset `x_axis`
/// along W.x) against `tol`.
pub fn measure(
    slots: &[Slot],
    placed: &[Placed],
    seg: &Sector,
    x_axis: Real,
    tol: &Tolerances,
) -> Quality {
    let n = slots.len();
    let radius = |p: &V3| (p.x - x_axis).hypot(p.z);
    let body = |k: usize| {
        placed.iter().find(|p| p.slot == k).map(|p| Body {
            x: pose6(&p.pose_W),
            t: Tapered::new(
                Sector {
                    phi: p.phi_deg.to_radians(),
                    ..*seg
                },
                p.taper_deg,
            ),
        })
    };
    let hw = seg.w / 2.0;
    let mut joints = Vec::new();
    for a in 0..n {
        let b = (a + 1) % n;
        let (Some(ba), Some(bb)) = (body(a), body(b)) else {
            continue;
        };
        let step = [-hw, 0.0, hw]
            .iter()
            .map(|&y| radius(&ba.side(0, seg.r1, y)) - radius(&bb.side(1, seg.r1, y)))
            .fold(0.0, |m: Real, s| if s.abs() > m.abs() { s } else { m });
        // b's lower-angle side's plane, its normal out of b (towards a)
        let (p0, p1, p2) = (
            bb.side(1, seg.r1, -hw),
            bb.side(1, seg.r2, -hw),
            bb.side(1, seg.r1, hw),
        );
        let mut nrm = (p1 - p0).cross(&(p2 - p0)).normalize();
        if nrm.dot(&(bb.x.translation.vector - p0)) > 0.0 {
            nrm = -nrm;
        }
        let gaps: Vec<Real> = [seg.r1, seg.r2]
            .iter()
            .flat_map(|&r| [-hw, hw].map(|y| nrm.dot(&(ba.side(0, r, y) - p0))))
            .collect();
        joints.push(Joint {
            slots: [a, b],
            radial_step_mm: step * 1e3,
            gap_min_mm: gaps.iter().cloned().fold(Real::INFINITY, Real::min) * 1e3,
            gap_max_mm: gaps.iter().cloned().fold(Real::NEG_INFINITY, Real::max) * 1e3,
        });
    }
    let mut ring_step_mm = Vec::new();
    let mut bins = vec![(0.0, 0usize); 72];
    for p in placed {
        let b = body(p.slot).expect("placed");
        let s = [0.0, 0.5, 1.0]
            .iter()
            .map(|&u| radius(&b.arc(u, seg.r1, hw)) - seg.r1)
            .fold(0.0, |m: Real, s| if s.abs() > m.abs() { s } else { m });
        ring_step_mm.push((p.slot, s * 1e3));
        for i in 0..=20 {
            let q = b.arc(i as Real / 20.0, seg.r1, 0.0);
            let ang = (q.x - x_axis).atan2(q.z).rem_euclid(std::f64::consts::TAU);
            let bin = ((ang.to_degrees() / 5.0) as usize).min(71);
            bins[bin].0 += radius(&q);
            bins[bin].1 += 1;
        }
    }
    let r_of = |i: usize| (bins[i].1 > 0).then(|| bins[i].0 / bins[i].1 as Real);
    let diameters: Vec<Real> = (0..36)
        .filter_map(|i| Some(r_of(i)? + r_of(i + 36)?))
        .collect();
    let ovality_permille = (!diameters.is_empty()).then(|| {
        let (lo, hi) = diameters
            .iter()
            .fold((Real::INFINITY, Real::NEG_INFINITY), |(l, h), d| {
                (l.min(*d), h.max(*d))
            });
        (hi - lo) / (2.0 * seg.r1) * 1e3
    });
    let max_abs = |v: &mut dyn Iterator<Item = Real>| v.fold(0.0, |m: Real, x| m.max(x.abs()));
    let radial_step_max_mm = max_abs(&mut joints.iter().map(|j| j.radial_step_mm));
    let ring_step_max_mm = max_abs(&mut ring_step_mm.iter().map(|r| r.1));
    let gap_min_mm = joints.iter().map(|j| j.gap_min_mm).reduce(Real::min);
    let gap_max_mm = joints.iter().map(|j| j.gap_max_mm).reduce(Real::max);
    let within_tolerance = radial_step_max_mm <= tol.radial_step_mm
        && ring_step_max_mm <= tol.ring_step_mm
        && ovality_permille.is_none_or(|o| o <= tol.ovality_permille)
        && gap_min_mm.is_none_or(|g| g >= -0.5)
        && gap_max_mm.is_none_or(|g| g <= tol.joint_gap_mm);
    Quality {
        joints,
        ring_step_mm,
        ovality_permille,
        radial_step_max_mm,
        ring_step_max_mm,
        gap_min_mm,
        gap_max_mm,
        within_tolerance,
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::scene::{sector_pose, to_pose6};

    /// The nominal ring (every segment at its slot pose) has no steps, the design gaps at
    /// every joint (0.2 mm, the key's 2 mm, at the mean radius),
    /// no ovality; moving one segment 2 mm outwards along its centre line shows at both its
    /// joints (as 2 cos(φ/2): 1e-3 mm for the side's span being its own) and as 2 mm against
    /// the ring behind.
    #[test]
    fn the_nominal_ring_is_perfect_and_a_moved_segment_shows() {
        let rb = crate::scenario::RingBuild::default();
        let seg = Sector {
            r1: 2.35,
            r2: 2.5,
            phi: 0.0,
            w: 1.0,
        };
        let slots = super::super::plan::slots(&rb, 2.425);
        let pose = |s: &Slot, dr: Real| {
            let sec = Sector { phi: s.phi, ..seg };
            let x = sector_pose(&sec, s.angle, -0.25);
            nalgebra::Translation3::from(crate::scene::around(s.angle) * dr) * x
        };
        let placed = |dr: Real| -> Vec<Placed> {
            slots
                .iter()
                .map(|s| Placed {
                    slot: s.index,
                    pose_W: to_pose6(&pose(s, if s.index == 3 { dr } else { 0.0 })),
                    phi_deg: s.phi.to_degrees(),
                    taper_deg: s.taper_deg,
                })
                .collect()
        };
        let tol = Tolerances::default();
        let q = measure(&slots, &placed(0.0), &seg, 0.0, &tol);
        assert_eq!(q.joints.len(), 8);
        assert!(q.radial_step_max_mm < 1e-9 && q.ring_step_max_mm < 1e-9);
        assert!(q.ovality_permille.unwrap() < 1e-9);
        for j in &q.joints {
            // the design gap is at the mean radius: between two radial planes it grows as r
            let design = if j.slots.contains(&0) { 2.0 } else { 0.2 };
            let (lo, hi) = (design * 2.35 / 2.425, design * 2.5 / 2.425);
            // 0.02 mm: the tapered planes' distance is the arc offset times cos 5° (0.4% of 2 mm)
            assert!((j.gap_min_mm - lo).abs() < 0.02, "{j:?}");
            assert!((j.gap_max_mm - hi).abs() < 0.02, "{j:?}");
        }
        assert!(q.within_tolerance);
        let q = measure(&slots, &placed(0.002), &seg, 0.0, &tol);
        let steps: Vec<Real> = q.joints.iter().map(|j| j.radial_step_mm).collect();
        // the sides see the centre's radial move projected on their radius: 2 cos(φ/2)
        let side = 2.0 * (slots[3].phi / 2.0).cos();
        assert!(
            (steps[2] + side).abs() < 1e-3 && (steps[3] - side).abs() < 1e-3,
            "{steps:?}"
        );
        assert!((q.ring_step_max_mm - 2.0).abs() < 1e-6);
    }
}
