//! The tunnel scene in the rapier world: the segment's compound collider on the segment
//! link, the ring already built (one fixed body), the thrust cylinders (dynamic tips on
//! prismatic impulse joints with a force-limited position motor: the oil column and the
//! relief valve), and contact in two modes (DESIGN.md §5):
//! - `engine`: rapier's solver; the wrench on the segment is summed from the solver
//!   manifolds (normal impulse / dt at each solver contact);
//! - `analytic`: solver groups switch off the engine's response between the segment and the
//!   environment (geometry stays); paper eq. (2)-(3) give each contact's normal force from
//!   parry point projections (penetration, normal, point), applied as external forces on the
//!   segment (eq. 4-6 follow from the rigid body) and, reversed, on the tips.
//!
//! Both modes report, per source (ring, each acting tip), the force on the segment, its
//! application point and the penetration, measured the same way (parry projections).
use super::{groups, Plant};
use crate::model::Iso;
use crate::scenario::{Analytic, ContactLaw, ContactMode, ContactParams, Scenario};
use crate::scene::{self, Cylinder, RingGeometry, Sector};
use crate::Real;
use nalgebra::{Point3, Vector3};
use rapier3d_f64::math::{Pose, Vector};
use rapier3d_f64::prelude::*;

type V3 = Vector3<Real>;

fn v(x: &V3) -> Vector {
    Vector::new(x.x, x.y, x.z)
}
fn n(x: Vector) -> V3 {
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

/// A thrust cylinder in the world.
#[derive(Debug, Clone)]
pub struct Tip {
    pub cylinder: Cylinder,
    pub body: RigidBodyHandle,
    pub collider: ColliderHandle,
    /// The prismatic joint of an acting cylinder (idle ones are fixed bodies).
    pub joint: Option<ImpulseJointHandle>,
    /// Motor target stroke (m) and the cylinder's own force (N, from the motor impulse).
    pub stroke_cmd_m: Real,
    pub cylinder_force_n: Real,
}

/// Everything the environment adds to the plant.
pub struct Environment {
    pub mode: ContactMode,
    pub analytic: Analytic,
    pub sector: Sector,
    pub pieces: usize,
    pub segment_link: usize,
    pub segment_body: RigidBodyHandle,
    /// T in the segment body's frame.
    pub segment_offset: Iso,
    pub segment_collider: ColliderHandle,
    segment_link_id: usize,
    pub ring: RingGeometry,
    pub ring_body: RigidBodyHandle,
    pub ring_collider: ColliderHandle,
    /// The ring's pieces as half-space sets in the ring body's frame (the probes' test of
    /// ring material, see [`Environment::ring_contains`]).
    ring_cells: Vec<HalfSpaces>,
    pub tips: Vec<Tip>,
    /// Indices in `tips` of the cylinders that act on the segment.
    pub acting: Vec<usize>,
    /// Leading-face sample points in T (compound vertices on y = +w/2).
    face_points_T: Vec<V3>,
    cyl: crate::scenario::Cylinders,
    faults: crate::scenario::Faults,
    /// Per-source reports of the last step: `[ring, acting tips...]`.
    pub sources: Vec<ContactSource>,
    /// Scratch of `read_engine_contacts`, one per source.
    acc: Vec<Accum>,
}

impl Environment {
    /// Adds the scene to `plant` (whose segment link must already carry the scenario's
    /// segment inertia).
    pub fn build(plant: &mut Plant, sc: &Scenario, segment_link: usize) -> Environment {
        let sector = Sector::from_segment(&sc.segment);
        let pieces = sc.segment.pieces;
        let w = &mut plant.world;
        let segment_body = plant.link_bodies[segment_link];
        // T in its body (the segment link may be merged into the wrist's body)
        let segment_offset = plant.link_offsets[segment_link];
        let analytic_mode = sc.contact == ContactMode::Analytic;
        let env_groups = groups::RING | groups::TIPS;
        // analytic: no solver response between the segment and the ring/tips
        let solver = |member: Group, no: Group| {
            if analytic_mode {
                InteractionGroups::new(member, Group::ALL.difference(no), InteractionTestMode::And)
            } else {
                InteractionGroups::all()
            }
        };
        let seg_col = ColliderBuilder::new(sector.compound(pieces))
            .position(segment_offset.into())
            .density(0.0)
            .friction(sc.analytic.friction)
            .collision_groups(InteractionGroups::new(
                groups::SEGMENT,
                env_groups,
                InteractionTestMode::And,
            ))
            .solver_groups(solver(groups::SEGMENT, env_groups));
        let segment_collider = w
            .colliders
            .insert_with_parent(seg_col, segment_body, &mut w.bodies);
        let (_, segment_link_id) = w
            .multibody_joints
            .get(MultibodyJointHandle(segment_body.0))
            .expect("segment link is in the multibody");
        let X_WT0: Iso = Iso::from(*w.bodies[segment_body].position()) * segment_offset;
        // the ring: one fixed body, one compound collider of all its pieces
        let ring = scene::ring(&sc.ring, &sector, pieces, sc.robot.q0_rad, &X_WT0);
        // engine mode: the paper's mass-spring-damper environment, a ring body on an axial
        // spring-damper mount (force-based motor towards the built pose); else fixed
        let mounted = !analytic_mode && sc.ring.mount_stiffness_n_m > 0.0;
        let ring_body = if mounted {
            let m = sc.ring.mount_mass_kg;
            let body = w.bodies.insert(
                RigidBodyBuilder::dynamic()
                    .pose(ring.X_WR.into())
                    .gravity_scale(0.0)
                    .can_sleep(false)
                    .additional_mass_properties(MassProperties::new(
                        Vector::ZERO,
                        m,
                        Vector::splat(m),
                    )),
            );
            let base = w
                .bodies
                .insert(RigidBodyBuilder::fixed().pose(ring.X_WR.into()));
            let joint = PrismaticJointBuilder::new(Vector::Y)
                .motor_model(MotorModel::ForceBased)
                .set_motor(
                    0.0,
                    0.0,
                    sc.ring.mount_stiffness_n_m,
                    sc.ring.mount_damping_n_s_m,
                )
                .contacts_enabled(false);
            w.impulse_joints.insert(base, body, joint, true);
            body
        } else {
            w.bodies
                .insert(RigidBodyBuilder::fixed().pose(ring.X_WR.into()))
        };
        let mut parts = Vec::new();
        for p in &ring.pieces {
            parts.push((Pose::from(p.X_RP), p.shape.clone()));
        }
        let ring_cells = ring
            .pieces
            .iter()
            .map(|p| HalfSpaces::of(&p.X_RP, &p.shape))
            .collect();
        let ring_shape = SharedShape::compound(parts);
        let ring_col = ColliderBuilder::new(ring_shape.clone())
            .density(0.0)
            .friction(sc.analytic.friction)
            .collision_groups(InteractionGroups::new(
                groups::RING,
                groups::SEGMENT | groups::ROBOT,
                InteractionTestMode::And,
            ))
            .solver_groups(solver(groups::RING, groups::SEGMENT));
        let ring_collider = w
            .colliders
            .insert_with_parent(ring_col, ring_body, &mut w.bodies);
        // thrust cylinders
        let y_rear = X_WT0.translation.vector.y - sector.w / 2.0;
        let cyls = scene::cylinders(&sc.cylinders, &sc.segment, &sector, &X_WT0, y_rear);
        let c = &sc.cylinders;
        let mut tips = Vec::new();
        let mut acting = Vec::new();
        for cyl in cyls {
            let p0 = v(&cyl.p0_W);
            let ball = ColliderBuilder::ball(c.tip_radius_m)
                .density(0.0)
                .friction(sc.analytic.friction)
                .collision_groups(InteractionGroups::new(
                    groups::TIPS,
                    groups::SEGMENT | groups::ROBOT,
                    InteractionTestMode::And,
                ))
                .solver_groups(solver(groups::TIPS, groups::SEGMENT));
            let (body, joint) = if cyl.acts {
                let inertia = 0.4 * c.tip_mass_kg * c.tip_radius_m.powi(2);
                let body = w.bodies.insert(
                    RigidBodyBuilder::dynamic()
                        .translation(p0)
                        .can_sleep(false)
                        .lock_rotations()
                        .additional_mass_properties(MassProperties::new(
                            Vector::ZERO,
                            c.tip_mass_kg,
                            Vector::splat(inertia),
                        )),
                );
                let base = w.bodies.insert(RigidBodyBuilder::fixed().translation(p0));
                let joint = PrismaticJointBuilder::new(Vector::Y)
                    .limits([0.0, c.stroke_m])
                    .motor_model(MotorModel::ForceBased)
                    .set_motor(0.0, 0.0, c.stiffness_n_m, c.damping_n_s_m)
                    .motor_max_force(c.force_limit_n)
                    .contacts_enabled(false);
                let jh = w.impulse_joints.insert(base, body, joint, true);
                (body, Some(jh))
            } else {
                (
                    w.bodies.insert(RigidBodyBuilder::fixed().translation(p0)),
                    None,
                )
            };
            let collider = w.colliders.insert_with_parent(ball, body, &mut w.bodies);
            if cyl.acts {
                acting.push(tips.len());
            }
            tips.push(Tip {
                cylinder: cyl,
                body,
                collider,
                joint,
                stroke_cmd_m: 0.0,
                cylinder_force_n: 0.0,
            });
        }
        let face_points_T = sector.face_points(pieces, sector.w / 2.0);
        let sources = vec![ContactSource::default(); 1 + acting.len()];
        plant.refresh_mass_properties();
        Environment {
            mode: sc.contact,
            analytic: sc.analytic.clone(),
            sector,
            pieces,
            segment_link,
            segment_body,
            segment_offset,
            segment_collider,
            segment_link_id,
            ring,
            ring_body,
            ring_collider,
            ring_cells,
            tips,
            acting,
            face_points_T,
            cyl: sc.cylinders.clone(),
            faults: sc.faults.clone(),
            acc: vec![Accum::default(); sources.len()],
            sources,
        }
    }

    /// Pose of the segment frame T in W.
    pub fn segment_pose(&self, plant: &Plant) -> Iso {
        Iso::from(*plant.world.bodies[self.segment_body].position()) * self.segment_offset
    }

    /// Twist of the segment at its COM `[v; ω]` (W), from the multibody Jacobian (link
    /// body velocities lag a substep).
    pub fn segment_twist(&self, plant: &Plant) -> (V3, V3, V3) {
        let (mb, _) = plant
            .world
            .multibody_joints
            .get(MultibodyJointHandle(self.segment_body.0))
            .unwrap();
        let t = mb.body_jacobian(self.segment_link_id) * mb.generalized_velocity();
        let com = n(plant.world.bodies[self.segment_body]
            .mass_properties()
            .world_com);
        (V3::new(t[0], t[1], t[2]), V3::new(t[3], t[4], t[5]), com)
    }

    /// Velocity of the segment's material point at `p` (W).
    fn segment_velocity_at(&self, twist: &(V3, V3, V3), p: &V3) -> V3 {
        twist.0 + twist.1.cross(&(p - twist.2))
    }

    /// Sets the cylinders' motor targets for the step from `t` to `t + dt`: the schedule's
    /// stroke at `t + dt` (the motor spring acts at the end of the step), except that the
    /// relief valve stops the flow, so the target never leads the tip by more than one
    /// step's advance plus `force_limit / stiffness`.
    ///
    /// Faults: a retreating tip's target runs back at the fault's speed from its last
    /// target; a stuck valve keeps the target ahead of the tip in position and speed, so
    /// that its motor sits at the force limit whatever the schedule.
    pub fn command_cylinders(&mut self, plant: &mut Plant, t: Real) {
        let dt = plant.world.params.dt;
        let sched = scene::stroke_command(&self.cyl, t + dt);
        let moving = t + dt > self.cyl.start_s && sched < self.cyl.stroke_m;
        let v_cmd = if moving { self.cyl.speed_m_s } else { 0.0 };
        let lead = self.cyl.force_limit_n / self.cyl.stiffness_n_m + v_cmd * dt;
        for a in 0..self.acting.len() {
            let (retreat, stuck) = (self.tip_retreats(a, t), self.tip_stuck(a, t));
            let tip = &mut self.tips[self.acting[a]];
            let y = plant.world.bodies[tip.body].translation().y;
            let stroke = y - tip.cylinder.p0_W.y;
            let (cmd, v_cmd) = if retreat {
                let v = self.faults.tip_retreat.speed_m_s;
                ((tip.stroke_cmd_m - v * dt).max(0.0), -v)
            } else if stuck {
                // no flow control: rapier's motor is a soft velocity constraint, so a target
                // speed 1 m/s above the tip's (20 kN for a 20 kg tip in one step) keeps
                // its impulse at the force limit
                let v_tip = plant.world.bodies[tip.body].linvel().y;
                (
                    stroke + 2.0 * self.cyl.force_limit_n / self.cyl.stiffness_n_m,
                    v_tip + 1.0,
                )
            } else {
                (sched.min(stroke + lead), v_cmd)
            };
            tip.stroke_cmd_m = cmd;
            if let Some(j) = tip.joint {
                let joint = plant.world.impulse_joints.get_mut(j, false).unwrap();
                joint.data.set_motor(
                    JointAxis::LinX,
                    cmd,
                    v_cmd,
                    self.cyl.stiffness_n_m,
                    self.cyl.damping_n_s_m,
                );
            }
        }
    }

    /// Whether acting tip `a` (an index into `acting`) is retreating at time `t` (fault).
    pub fn tip_retreats(&self, a: usize, t: Real) -> bool {
        let f = &self.faults.tip_retreat;
        f.enabled && t >= f.t_s && (f.tips.is_empty() || f.tips.contains(&a))
    }

    /// Whether acting tip `a`'s valve is stuck open at time `t` (fault).
    pub fn tip_stuck(&self, a: usize, t: Real) -> bool {
        let f = &self.faults.tip_stuck;
        f.enabled && t >= f.t_s && (f.tips.is_empty() || f.tips.contains(&a))
    }

    /// Whether the engine's broad and narrow phase have `other` near the segment (contact
    /// points within rapier's prediction distance, 2 cm, after the last step): only then
    /// are the parry probes run (their GJK queries were 14% of a run's time).
    fn near(&self, plant: &Plant, other: ColliderHandle) -> bool {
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
    fn ring_probe(
        &self,
        plant: &Plant,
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
        for p_T in &self.face_points_T {
            let p = X_WT.transform_point(&Point3::from(*p_T)).coords;
            let depth = n_r.dot(&(p - p_r));
            if depth <= -max_dist && !(depth == 0.0 && max_dist == 0.0) {
                continue;
            }
            // the point's foot just behind the face must be ring material
            let foot = p + n_r * (1e-6 - depth.min(0.0));
            if !self.ring_contains(&x_wr, &foot) {
                continue;
            }
            f(p, depth, -n_r);
        }
    }

    /// Whether the ring (body pose `x_wr`) has material at `p` (W): the half-space test of
    /// its convex pieces, which is what parry's `contains_point` on the ring compound
    /// decides (tested equal away from the surface), at a fraction of its GJK's cost.
    pub fn ring_contains(&self, x_wr: &Pose, p: &V3) -> bool {
        let x: Iso = (*x_wr).into();
        let p_r = x.inverse_transform_point(&Point3::from(*p)).coords;
        self.ring_cells.iter().any(|c| c.contains(&p_r))
    }

    /// Penetration of tip `k`'s ball into the segment: (delta, n_out on the segment, point on
    /// the segment surface), if within `max_dist`.
    fn tip_probe(
        &self,
        plant: &Plant,
        X_WT: &Iso,
        k: usize,
        max_dist: Real,
    ) -> Option<(Real, V3, V3)> {
        let tip = &self.tips[k];
        let c = n(plant.world.bodies[tip.body].translation());
        let seg_shape = plant.world.colliders[self.segment_collider]
            .shared_shape()
            .clone();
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

    /// Computes the analytic contact forces (paper eq. 2-6) from the current state, applies
    /// them to the segment and (reversed) to the tips, and records them. Call after the
    /// plant's joint torques were applied (which reset the user forces) and before the step.
    pub fn apply_analytic(&mut self, plant: &mut Plant) {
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
        let ring_near = self.near(plant, self.ring_collider);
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
                let tb = self.tips[k].body;
                plant.world.bodies[tb].reset_forces(false);
                plant.world.bodies[tb].add_force(v(&-f), false);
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
    pub fn read_engine_contacts(&mut self, plant: &Plant) {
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
                // the normal points from collider 1 to collider 2; body 2 receives +n·impulse
                let nrm = n(m.data.normal) * if seg_is_1 { -1.0 } else { 1.0 };
                for sc in &m.data.solver_contacts {
                    let id = (sc.contact_id[0] & 0x7fff_ffff) as usize;
                    let imp = m.points.get(id).map(|p| p.data.impulse).unwrap_or(0.0);
                    if imp == 0.0 {
                        continue;
                    }
                    let (p1, p2) = m.data.solver_contact_world_points(sc, &plant.world.bodies);
                    let p = (n(p1) + n(p2)) / 2.0;
                    acc[src].add(p, nrm * (imp / dt), 0.0);
                }
            }
        }
        // penetrations, measured as in the analytic mode
        let X_WT = self.segment_pose(plant);
        let mut pen = 0.0_f64;
        let mut deepest = None;
        let ring_near = self.near(plant, self.ring_collider);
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
        if c == self.ring_collider {
            return Some(0);
        }
        self.acting
            .iter()
            .position(|&k| self.tips[k].collider == c)
            .map(|s| 1 + s)
    }

    /// The cylinders' own forces (from the motor impulses of the last step).
    pub fn read_cylinders(&mut self, plant: &Plant) {
        let sub_dt =
            plant.world.params.dt / plant.world.params.num_solver_iterations.max(1) as Real;
        for k in &self.acting {
            let tip = &mut self.tips[*k];
            if let Some(j) = tip.joint {
                let jd = plant.world.impulse_joints.get(j).unwrap();
                tip.cylinder_force_n = -jd.data.motors[JointAxis::LinX as usize].impulse / sub_dt;
            }
        }
    }

    /// Sum of the contact wrench on the segment about the point `p` (W): (force, torque).
    pub fn wrench_about(&self, p: &V3) -> (V3, V3) {
        let mut f = V3::zeros();
        let mut t = V3::zeros();
        for s in &self.sources {
            f += s.force_W;
            t += (s.point_W - p).cross(&s.force_W);
        }
        (f, t)
    }

    /// Current pose of the ring frame (it moves on its mount in engine mode).
    pub fn ring_pose(&self, plant: &Plant) -> Iso {
        (*plant.world.bodies[self.ring_body].position()).into()
    }

    /// Tip position (ball centre, W) of tip `k`.
    pub fn tip_position(&self, plant: &Plant, k: usize) -> V3 {
        n(plant.world.bodies[self.tips[k].body].translation())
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

/// A convex piece as the intersection of its faces' half-spaces `n·p <= d` (and its
/// bounding box), in the frame it was placed in.
#[derive(Debug, Clone)]
struct HalfSpaces {
    lo: V3,
    hi: V3,
    planes: Vec<(V3, Real)>,
}

impl HalfSpaces {
    /// From a convex polyhedron placed by `x`: each face's outward normal, and as its offset
    /// the largest `n·p` over the vertices (the face's own plane).
    fn of(x: &Iso, shape: &SharedShape) -> HalfSpaces {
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
    fn contains(&self, p: &V3) -> bool {
        (0..3).all(|k| p[k] >= self.lo[k] && p[k] <= self.hi[k])
            && self.planes.iter().all(|(nrm, d)| nrm.dot(p) <= *d)
    }
}

/// Force-weighted accumulation of a source's contact points.
#[derive(Debug, Clone, Copy, Default)]
struct Accum {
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
