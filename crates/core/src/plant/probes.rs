//! The contact probes both modes measure with: whether the engine has a pair near the
//! segment, the leading face's sample points against the ring face (depth along the face
//! normal, ring material behind), a tip's ball against the segment (parry projection), and
//! the ring's pieces as half-space sets.
use super::contact::{n, v};
use super::env::Environment;
use super::multibody::Multibody;
use crate::model::Iso;
use crate::Real;
use nalgebra::{Point3, Vector3};
use rapier3d_f64::math::Pose;
use rapier3d_f64::prelude::*;

type V3 = Vector3<Real>;

impl Environment {
    /// Whether the engine's broad and narrow phase have `other` near the segment (contact
    /// points within rapier's prediction distance, 2 cm, after the last step): only then
    /// are the parry probes run (their GJK queries were 14% of a run's time).
    pub(super) fn near(&self, plant: &Multibody, other: ColliderHandle) -> bool {
        plant
            .world
            .narrow_phase
            .contact_pair(self.segment_collider, other)
            .is_some_and(|p| p.manifolds().iter().any(|m| !m.points.is_empty()))
    }

    /// Penetration, outward normal (direction that pushes the segment out) and point of each
    /// leading-face sample point against the ring, for points inside the ring or within
    /// `max_dist` in front of its face. `f(point_W, delta, n_out_W)`; `delta > 0` inside.
    ///
    /// The ring's face is flat (paper §2.2: "the surface of the segment's side is considered
    /// flat and only the normal force ... is taken into account"): the depth is measured along
    /// the face normal, and parry decides whether ring material backs the point (a point in a
    /// joint gap or off the wall feels nothing). Nearest-surface projections gave side-face
    /// normals at the ring's joint gaps (a 95 N pull, then a 2 kN spike, seen at 10.77 s).
    pub(super) fn ring_probe(
        &self,
        plant: &Multibody,
        X_WT: &Iso,
        max_dist: Real,
        mut f: impl FnMut(V3, Real, V3),
    ) {
        if max_dist == Real::NEG_INFINITY {
            return; // nothing near: see `near`
        }
        let x_wr: Pose = *plant.world.bodies[self.ring_body].position();
        let n_r = n(x_wr.rotation * Vector::Y); // into the ring
        let p_r = n(x_wr.translation);
        let x_wr_iso: Iso = x_wr.into();
        for p_T in &self.face_points_T {
            let p = X_WT.transform_point(&Point3::from(*p_T)).coords;
            let depth = n_r.dot(&(p - p_r));
            if depth <= -max_dist && !(depth == 0.0 && max_dist == 0.0) {
                continue;
            }
            // the point's foot just behind the face must be ring material
            let foot = p + n_r * (1e-6 - depth.min(0.0));
            if !self.ring_contains_iso(&x_wr_iso, &foot) {
                continue;
            }
            f(p, depth, -n_r);
        }
    }

    /// Whether the ring (body pose `x_wr`) has material at `p` (W): the half-space test of
    /// its convex pieces, which is what parry's `contains_point` on the ring compound
    /// decides (tested equal away from the surface), at a fraction of its GJK's cost.
    pub fn ring_contains(&self, x_wr: &Pose, p: &V3) -> bool {
        self.ring_contains_iso(&(*x_wr).into(), p)
    }

    /// [`Environment::ring_contains`] with the pose converted once for many points.
    fn ring_contains_iso(&self, x_wr: &Iso, p: &V3) -> bool {
        let p_r = x_wr.inverse_transform_point(&Point3::from(*p)).coords;
        self.ring_cells.iter().any(|c| c.contains(&p_r))
    }

    /// Penetration of tip `k`'s ball into the segment: (delta, n_out on the segment, point on
    /// the segment surface), if within `max_dist`.
    pub(super) fn tip_probe(
        &self,
        plant: &Multibody,
        X_WT: &Iso,
        k: usize,
        max_dist: Real,
    ) -> Option<(Real, V3, V3)> {
        let tip = &self.tips[k];
        let c = n(plant.world.bodies[tip.body].translation());
        let seg_shape = plant.world.colliders[self.segment_collider].shape();
        let x_wt: Pose = (*X_WT).into();
        let r = self.cyl.tip_radius_m;
        let proj =
            seg_shape.project_point_with_max_dist(&x_wt, v(&c), false, max_dist.max(0.1) + r)?;
        let q = n(proj.point);
        if !proj.is_inside && (q - c).norm() > max_dist + r {
            return None;
        }
        let d = (q - c).norm().max(1e-15);
        // n_out: pushes the segment away from the tip
        let (delta, n_out) = if proj.is_inside {
            (r + d, (c - q) / d)
        } else {
            (r - d, (q - c) / d)
        };
        Some((delta, n_out, q))
    }
}

impl Environment {
    /// At the start: how deep the segment's leading face lies in the ring and each acting
    /// tip in the segment (m), `(source index, depth)` for each positive depth (source 0 the
    /// ring, 1.. the acting tips), whether or not the engine found the pair near.
    pub(super) fn start_overlaps(&self, plant: &Multibody) -> Vec<(usize, Real)> {
        let X_WT = self.segment_pose(plant);
        let mut ring = 0.0_f64;
        self.ring_probe(plant, &X_WT, 0.0, |_, d, _| ring = ring.max(d));
        let mut out = Vec::new();
        if ring > 0.0 {
            out.push((0, ring));
        }
        for (s, &k) in self.acting.iter().enumerate() {
            if let Some((d, _, _)) = self.tip_probe(plant, &X_WT, k, 0.0) {
                if d > 0.0 {
                    out.push((1 + s, d));
                }
            }
        }
        out
    }
}

/// A convex piece as the intersection of its faces' half-spaces `n·p <= d` (and its
/// bounding box), in the frame it was placed in.
#[derive(Debug, Clone)]
pub(super) struct HalfSpaces {
    lo: V3,
    hi: V3,
    planes: Vec<(V3, Real)>,
}

impl HalfSpaces {
    /// From a convex polyhedron placed by `x`: each face's outward normal, and as its offset
    /// the largest `n·p` over the vertices (the face's own plane).
    pub(super) fn of(x: &Iso, shape: &SharedShape) -> HalfSpaces {
        let poly = shape
            .as_convex_polyhedron()
            .expect("ring pieces are convex hulls");
        let pts: Vec<V3> = poly
            .points()
            .iter()
            .map(|p| x.transform_point(&Point3::from(n(*p))).coords)
            .collect();
        let planes = poly
            .faces()
            .iter()
            .map(|f| {
                let nrm = x.rotation * n(f.normal);
                let d = pts.iter().map(|p| nrm.dot(p)).fold(Real::MIN, Real::max);
                (nrm, d)
            })
            .collect();
        let lo = pts.iter().fold(V3::repeat(Real::MAX), |a, p| a.inf(p));
        let hi = pts.iter().fold(V3::repeat(Real::MIN), |a, p| a.sup(p));
        HalfSpaces { lo, hi, planes }
    }

    #[inline]
    pub(super) fn contains(&self, p: &V3) -> bool {
        (0..3).all(|k| p[k] >= self.lo[k] && p[k] <= self.hi[k])
            && self.planes.iter().all(|(nrm, d)| nrm.dot(p) <= *d)
    }
}
