//! Contact between the segment and its environment (the ring face, the cylinder tips), in
//! the two modes of docs/DESIGN.md §5:
//! - `analytic`: paper eq. (2)-(3) give each contact's normal force from parry point queries
//!   (penetration, normal, point), applied as external forces on the segment (eq. 4-6
//!   follow from the rigid body) and, reversed, on the tips;
//! - `engine`: rapier's solver; the wrench on the segment is read back from the solver
//!   manifolds (normal impulse / dt at each solver contact).
//!
//! Both modes report, per source (ring, each acting tip), the force on the segment, its
//! application point and the penetration, measured the same way (the same probes).
use super::env::Environment;
use super::multibody::Multibody;
pub(super) use super::probes::HalfSpaces;
use crate::scenario::{ContactLaw, ContactParams};
use crate::Real;
use nalgebra::Vector3;
use rapier3d_f64::math::Vector;
use rapier3d_f64::prelude::*;

type V3 = Vector3<Real>;

pub(super) fn v(x: &V3) -> Vector {
    Vector::new(x.x, x.y, x.z)
}
/// Rapier's friction tangent for a force direction (its `OrthonormalBasis::orthonormal_vector`,
/// Frisvad/Pixar, branchless): rapier does not export it.
trait RapierTangent {
    fn any_orthonormal_vector_rapier(self) -> Vector;
}

impl RapierTangent for Vector {
    fn any_orthonormal_vector_rapier(self) -> Vector {
        let sign = Real::copysign(1.0, self.z);
        let a = -1.0 / (sign + self.z);
        let b = self.x * self.y * a;
        Vector::new(b, sign + self.y * self.y * a, -self.y)
    }
}

pub(super) fn n(x: Vector) -> V3 {
    V3::new(x.x, x.y, x.z)
}

/// Eq. (2): smooth switching function `g = atan(α (x - x_e)) / π + 1/2`, with `delta = x - x_e`
/// the penetration (positive inside the environment).
pub fn switching(alpha: Real, delta: Real) -> Real {
    (alpha * delta).atan() / std::f64::consts::PI + 0.5
}

/// Eq. (3) normal force magnitude for penetration `delta` and its rate `delta_dot`
/// (`x_e` stationary). `Exact`: as written (pulls for `delta < 0`); `Unilateral`: zero
/// for `delta <= 0` and never negative.
pub fn normal_force(law: ContactLaw, p: &ContactParams, delta: Real, delta_dot: Real) -> Real {
    let f = switching(p.alpha_per_m, delta) * (p.ke_n_m * delta + p.de_n_s_m * delta_dot);
    match law {
        ContactLaw::Exact => f,
        ContactLaw::Unilateral => {
            if delta > 0.0 {
                f.max(0.0)
            } else {
                0.0
            }
        }
    }
}

/// One contact source's state over the last step.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct ContactSource {
    /// Force on the segment (N, W).
    pub force_W: V3,
    /// Application point (W): force-weighted mean of the contact points (the deepest point
    /// when there is no force).
    pub point_W: V3,
    /// Largest penetration (m, >= 0).
    pub penetration_m: Real,
}

impl Environment {
    /// Computes the analytic contact forces (paper eq. 2-6) from the current state, applies
    /// them to the segment and (reversed) to the tips, and records them. Call after the
    /// plant's joint torques were applied (which reset the user forces) and before the step.
    pub fn apply_analytic(&mut self, plant: &mut Multibody) {
        let X_WT = self.segment_pose(plant);
        let twist = self.segment_twist(plant);
        let a = self.analytic.clone();
        let cutoff = if a.law == ContactLaw::Exact {
            a.exact_cutoff_m
        } else {
            0.0
        };
        // ring, eq. (3) on the deepest penetration, applied at the centre of pressure
        // (penetration-weighted mean of the penetrating points); normal of the deepest point
        let mut deepest: Option<(V3, Real, V3)> = None;
        let mut cop = V3::zeros();
        let mut wsum = 0.0;
        let x_wt = X_WT;
        let ring_near = self.near(plant, self.ring_contact);
        self.ring_probe(
            plant,
            &x_wt,
            if ring_near {
                cutoff
            } else {
                Real::NEG_INFINITY
            },
            |p, delta, n_out| {
                if deepest.is_none_or(|(_, d, _)| delta > d) {
                    deepest = Some((p, delta, n_out));
                }
                if delta > 0.0 {
                    cop += p * delta;
                    wsum += delta;
                }
            },
        );
        let mut ring = Accum::default();
        if let Some((p_deep, delta, n_out)) = deepest {
            let p = if wsum > 0.0 { cop / wsum } else { p_deep };
            let vp = self.segment_velocity_at(&twist, &p_deep);
            let fnorm = normal_force(a.law, &a.ring, delta, -vp.dot(&n_out));
            let f = n_out * fnorm + friction(a.friction, fnorm, &vp, &n_out);
            ring.add(p, f, delta);
        }
        self.sources[0] = ring.finish();
        for s in 0..self.acting.len() {
            let k = self.acting[s];
            // user forces persist in rapier: last step's reaction goes whether or not it touches
            plant.world.bodies[self.tips[k].body].reset_forces(false);
            let mut acc = Accum::default();
            let tip_near = self.near(plant, self.tips[k].collider);
            if let Some((delta, n_out, q)) = tip_near
                .then(|| self.tip_probe(plant, &X_WT, k, cutoff))
                .flatten()
            {
                let vt = n(plant.world.bodies[self.tips[k].body].linvel());
                let vrel = self.segment_velocity_at(&twist, &q) - vt;
                let fnorm = normal_force(a.law, &a.tips, delta, -vrel.dot(&n_out));
                let f = n_out * fnorm + friction(a.friction, fnorm, &vrel, &n_out);
                acc.add(q, f, delta);
                plant.world.bodies[self.tips[k].body].add_force(v(&-f), false);
            }
            self.sources[1 + s] = acc.finish();
        }
        let seg = &mut plant.world.bodies[self.segment_body];
        for s in &self.sources {
            if s.force_W != V3::zeros() {
                seg.add_force_at_point(v(&s.force_W), v(&s.point_W), false);
            }
        }
    }

    /// Engine mode: reads the contact forces the solver applied during the last step, and
    /// the penetrations by the same parry probes as the analytic mode.
    pub fn read_engine_contacts(&mut self, plant: &Multibody) {
        let dt = plant.world.params.dt;
        // the scratch of the last step (no allocation per step)
        let mut acc = std::mem::take(&mut self.acc);
        acc.clear();
        acc.resize(self.sources.len(), Accum::default());
        for pair in plant
            .world
            .narrow_phase
            .contact_pairs_with(self.segment_collider)
        {
            let (other, seg_is_1) = if pair.collider1 == self.segment_collider {
                (pair.collider2, true)
            } else {
                (pair.collider1, false)
            };
            let Some(src) = self.source_of(other) else {
                continue;
            };
            for m in pair.solver_manifolds() {
                if !m
                    .data
                    .solver_flags
                    .contains(SolverFlags::COMPUTE_RIGID_IMPULSES)
                {
                    continue;
                }
                // rapier's force direction on body 1 is -normal (the normal points from
                // collider 1 to collider 2); its friction basis is the Pixar orthonormal basis
                // of that direction (`compute_tangent_contact_directions`), tangent impulses
                // acting on body 1 too: the segment gets +, or - as body 2
                let dir1 = -m.data.normal;
                let t1 = n(dir1.any_orthonormal_vector_rapier());
                let t2 = n(dir1).cross(&t1);
                let sign = if seg_is_1 { 1.0 } else { -1.0 };
                for sc in &m.data.solver_contacts {
                    let id = (sc.contact_id[0] & 0x7fff_ffff) as usize;
                    let Some(pt) = m.points.get(id) else { continue };
                    let (imp, ti) = (pt.data.impulse, pt.data.tangent_impulse);
                    if imp == 0.0 && ti.x == 0.0 && ti.y == 0.0 {
                        continue;
                    }
                    let (p1, p2) = m.data.solver_contact_world_points(sc, &plant.world.bodies);
                    let p = (n(p1) + n(p2)) / 2.0;
                    let f = (n(dir1) * imp + t1 * ti.x + t2 * ti.y) * (sign / dt);
                    acc[src].add(p, f, 0.0);
                }
            }
        }
        // penetrations, measured as in the analytic mode
        let X_WT = self.segment_pose(plant);
        let mut pen = 0.0_f64;
        let mut deepest = None;
        let ring_near = self.near(plant, self.ring_contact);
        self.ring_probe(
            plant,
            &X_WT,
            if ring_near { 0.0 } else { Real::NEG_INFINITY },
            |p, d, _| {
                if d > pen {
                    pen = d;
                    deepest = Some(p);
                }
            },
        );
        acc[0].depth = pen;
        if let Some(p) = deepest {
            acc[0].deepest = p;
        }
        for (s, &k) in self.acting.iter().enumerate() {
            let tip_near = self.near(plant, self.tips[k].collider);
            if let Some((d, _, q)) = tip_near
                .then(|| self.tip_probe(plant, &X_WT, k, 0.0))
                .flatten()
            {
                acc[1 + s].depth = acc[1 + s].depth.max(d);
                acc[1 + s].deepest = q;
            }
        }
        for (s, a) in acc.iter().enumerate() {
            self.sources[s] = a.finish();
        }
        self.acc = acc;
    }

    fn source_of(&self, c: ColliderHandle) -> Option<usize> {
        if c == self.ring_contact {
            return Some(0);
        }
        if let Some(s) = self.acting.iter().position(|&k| self.tips[k].collider == c) {
            return Some(1 + s);
        }
        self.placed_colliders
            .contains(&c)
            .then_some(1 + self.acting.len())
    }
}

/// Regularized Coulomb friction on the segment opposing the tangential slip `v_rel`.
fn friction(mu: Real, fnorm: Real, v_rel: &V3, n_out: &V3) -> V3 {
    if mu <= 0.0 || fnorm <= 0.0 {
        return V3::zeros();
    }
    let vt = v_rel - n_out * v_rel.dot(n_out);
    let s = vt.norm();
    if s < 1e-12 {
        return V3::zeros();
    }
    // tanh regularization over 1 mm/s
    -vt / s * mu * fnorm * (s / 1e-3).tanh()
}

/// Force-weighted accumulation of a source's contact points.
#[derive(Debug, Clone, Copy, Default)]
pub(super) struct Accum {
    f: V3,
    moment_point: V3,
    weight: Real,
    depth: Real,
    deepest: V3,
    have_deepest: bool,
}

impl Accum {
    fn add(&mut self, p: V3, f: V3, delta: Real) {
        self.f += f;
        let w = f.norm();
        self.moment_point += p * w;
        self.weight += w;
        if delta > self.depth || !self.have_deepest {
            if delta > self.depth {
                self.depth = delta;
            }
            self.deepest = p;
            self.have_deepest = true;
        }
    }
    fn finish(&self) -> ContactSource {
        let point = if self.weight > 0.0 {
            self.moment_point / self.weight
        } else {
            self.deepest
        };
        ContactSource {
            force_W: self.f,
            point_W: point,
            penetration_m: self.depth.max(0.0),
        }
    }
}
