//! The tunnel scene in the rapier world, built from a [`Layout`]: the segment's compound
//! collider on the segment link, the ring already built (one body, fixed, or on an axial
//! spring-damper mount in engine mode: the paper's mass-spring-damper environment), and the
//! thrust cylinders' tips ([`super::cylinders`]). Contact in [`super::contact`].
use super::contact::{n, Accum, ContactSource, HalfSpaces};
use super::cylinders::Tip;
use super::multibody::Multibody;
use super::world::groups;
use crate::model::Iso;
use crate::scenario::{Analytic, ContactMode, RingFace, Scenario, SegmentCollider};
use crate::scene::{Layout, Sector};
use crate::Real;
use nalgebra::Vector3;
use rapier3d_f64::math::Vector;
use rapier3d_f64::prelude::*;

type V3 = Vector3<Real>;

/// Everything the environment adds to the plant.
pub struct Environment {
    pub(super) mode: ContactMode,
    pub(super) analytic: Analytic,
    pub(super) layout: Layout,
    pub(super) segment_body: RigidBodyHandle,
    /// T in the segment body's frame.
    pub(super) segment_offset: Iso,
    pub(super) segment_collider: ColliderHandle,
    pub(super) segment_link_id: usize,
    pub(super) ring_body: RigidBodyHandle,
    /// The ring's pieces (what the robot's links meet, and what figures draw).
    pub(super) ring_collider: ColliderHandle,
    /// The collider the segment meets on the ring: its face as one plane
    /// (`ring.face_contact = "plane"`), else the pieces (`ring_collider`).
    pub(super) ring_contact: ColliderHandle,
    /// The placed segments of a ring build, on the ring body: together the last contact
    /// source (after the tips), so the sensors see them.
    pub(super) placed_colliders: Vec<ColliderHandle>,
    /// The ring's pieces as half-space sets in the ring body's frame (the probes' test of
    /// ring material, see [`Environment::ring_contains`]).
    pub(super) ring_cells: Vec<HalfSpaces>,
    pub(super) tips: Vec<Tip>,
    /// Indices in `tips` of the cylinders that act on the segment.
    pub(super) acting: Vec<usize>,
    /// Leading-face sample points in T (compound vertices on y = +w/2).
    pub(super) face_points_T: Vec<V3>,
    pub(super) cyl: crate::scenario::Cylinders,
    pub(super) faults: crate::scenario::Faults,
    /// Per-source reports of the last step: `[ring, acting tips...]`.
    pub(super) sources: Vec<ContactSource>,
    /// Scratch of `read_engine_contacts`, one per source.
    pub(super) acc: Vec<Accum>,
}

/// Analytic mode: no solver response between the segment and the ring/tips (geometry
/// stays); engine mode: every pair responds.
fn solver_groups(analytic: bool, member: Group, no: Group) -> InteractionGroups {
    if analytic {
        InteractionGroups::new(member, Group::ALL.difference(no), InteractionTestMode::And)
    } else {
        InteractionGroups::all()
    }
}

impl Environment {
    /// Adds the scene to `mb` (whose segment link must already carry the scenario's segment
    /// inertia).
    pub fn build(mb: &mut Multibody, sc: &Scenario, segment_link: usize) -> Environment {
        let analytic = sc.contact == ContactMode::Analytic;
        let segment_body = mb.link_bodies[segment_link];
        // T in its body (the segment link may be merged into the wrist's body)
        let segment_offset = mb.link_offsets[segment_link];
        let sector = Sector::from_segment(&sc.segment);
        let w = &mut mb.world;
        let tapered = sc.segment.taper_deg != [0.0; 2];
        let shape = match sc.segment.collider {
            SegmentCollider::Trimesh if tapered => {
                crate::scene::Tapered::new(sector, sc.segment.taper_deg).trimesh(sc.segment.pieces)
            }
            SegmentCollider::Trimesh => sector.trimesh(sc.segment.pieces),
            SegmentCollider::Compound => sector.compound_with(sc.segment.pieces, false),
            SegmentCollider::CompoundFixedEdges => sector.compound_with(sc.segment.pieces, true),
        };
        let seg_col = ColliderBuilder::new(shape)
            .position(segment_offset.into())
            .density(0.0)
            .friction(sc.analytic.friction)
            .collision_groups(InteractionGroups::new(
                groups::SEGMENT,
                groups::RING | groups::TIPS,
                InteractionTestMode::And,
            ))
            .solver_groups(solver_groups(
                analytic,
                groups::SEGMENT,
                groups::RING | groups::TIPS,
            ));
        let segment_collider = w
            .colliders
            .insert_with_parent(seg_col, segment_body, &mut w.bodies);
        let (_, segment_link_id) = w
            .multibody_joints
            .get(MultibodyJointHandle(segment_body.0))
            .expect("segment link is in the multibody");
        let X_WT0: Iso = Iso::from(*w.bodies[segment_body].position()) * segment_offset;
        let layout = Layout::new(sc, &X_WT0);
        let (ring_body, (ring_collider, ring_contact), ring_cells) = insert_ring(mb, sc, &layout);
        let placed_colliders = insert_placed(mb, sc, &layout, ring_body);
        let (tips, acting) = insert_tips(mb, sc, &layout);
        let face_points_T = layout
            .sector
            .face_points(layout.pieces, layout.sector.w / 2.0);
        let n_sources = 1 + acting.len() + usize::from(!placed_colliders.is_empty());
        let sources = vec![ContactSource::default(); n_sources];
        mb.refresh_mass_properties();
        Environment {
            mode: sc.contact,
            analytic: sc.analytic.clone(),
            layout,
            segment_body,
            segment_offset,
            segment_collider,
            segment_link_id,
            ring_body,
            ring_collider,
            ring_contact,
            placed_colliders,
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
    pub fn segment_pose(&self, mb: &Multibody) -> Iso {
        Iso::from(*mb.world.bodies[self.segment_body].position()) * self.segment_offset
    }

    /// Twist of the segment at its COM `[v; ω]` (W), from the multibody Jacobian (link
    /// body velocities lag a substep), and the COM.
    pub(super) fn segment_twist(&self, mb: &Multibody) -> (V3, V3, V3) {
        let (m, _) = mb
            .world
            .multibody_joints
            .get(MultibodyJointHandle(self.segment_body.0))
            .unwrap();
        let t = m.body_jacobian(self.segment_link_id) * m.generalized_velocity();
        let com = n(mb.world.bodies[self.segment_body]
            .mass_properties()
            .world_com);
        (V3::new(t[0], t[1], t[2]), V3::new(t[3], t[4], t[5]), com)
    }

    /// Velocity of the segment's material point at `p` (W).
    pub(super) fn segment_velocity_at(&self, twist: &(V3, V3, V3), p: &V3) -> V3 {
        twist.0 + twist.1.cross(&(p - twist.2))
    }

    /// Current pose of the ring frame (it moves on its mount in engine mode).
    pub fn ring_pose(&self, mb: &Multibody) -> Iso {
        (*mb.world.bodies[self.ring_body].position()).into()
    }

    /// Tip position (ball centre, W) of tip `k` (an index into all tips).
    pub fn tip_position(&self, mb: &Multibody, k: usize) -> V3 {
        n(mb.world.bodies[self.tips[k].body].translation())
    }
}

/// The ring: one body (on an axial spring-damper mount in engine mode, else fixed) with one
/// compound collider of all its pieces, the face box the segment meets
/// (`ring.face_contact = "plane"`; `(pieces, contact)`, the same handle twice otherwise), and
/// the pieces' half-space sets.
fn insert_ring(
    mb: &mut Multibody,
    sc: &Scenario,
    layout: &Layout,
) -> (
    RigidBodyHandle,
    (ColliderHandle, ColliderHandle),
    Vec<HalfSpaces>,
) {
    let w = &mut mb.world;
    let ring = &layout.ring;
    let analytic = sc.contact == ContactMode::Analytic;
    let mounted = !analytic && sc.ring.mount_stiffness_n_m > 0.0;
    let ring_body = if mounted {
        let m = sc.ring.mount_mass_kg;
        let body = w.bodies.insert(
            RigidBodyBuilder::dynamic()
                .pose(ring.X_WR.into())
                .gravity_scale(0.0)
                .can_sleep(false)
                .additional_mass_properties(MassProperties::new(Vector::ZERO, m, Vector::splat(m))),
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
    let cells = ring
        .pieces
        .iter()
        .map(|p| HalfSpaces::of(&p.X_RP, &p.shape))
        .collect();
    let plane = sc.ring.face_contact == RingFace::Plane;
    let mut col = ring_collider(ring.compound(), sc).solver_groups(solver_groups(
        analytic,
        groups::RING,
        groups::SEGMENT,
    ));
    if plane {
        // the robot's links still meet the pieces; the segment meets the face plane below
        col = col.collision_groups(InteractionGroups::new(
            groups::RING,
            groups::ROBOT,
            InteractionTestMode::And,
        ));
    }
    let pieces = w
        .colliders
        .insert_with_parent(col, ring_body, &mut w.bodies);
    if !plane {
        return (ring_body, (pieces, pieces), cells);
    }
    // The face the segment meets: the plane y_R = 0 bounding the ring (y_R > 0), as one box
    // reaching 1 m beyond the outer radius (its edges far from any segment), so every contact
    // normal is the face's, recycled or not (issue 30); a half-space would do the same but
    // its infinite bounds keep rapier from ever recycling the pair (twice the run's cost).
    // It also backs the joint gaps, a few mm under a rigid face 2 m wide, and a face that
    // overhangs r1 or r2; the probes still test ring material for the penetration they report.
    // In analytic mode it gives no response (solver groups) and only says the ring is near.
    let (reach, depth) = (ring.sector.r2 + 1.0, sc.ring.width_m / 2.0);
    let face = ColliderBuilder::cuboid(reach, depth, reach)
        .position(Pose::from_translation(Vector::new(0.0, depth, 0.0)))
        .density(0.0)
        .friction(sc.analytic.friction)
        .collision_groups(InteractionGroups::new(
            groups::RING,
            groups::SEGMENT,
            InteractionTestMode::And,
        ))
        .solver_groups(solver_groups(analytic, groups::RING, groups::SEGMENT));
    let face = w
        .colliders
        .insert_with_parent(face, ring_body, &mut w.bodies);
    (ring_body, (pieces, face), cells)
}

/// A collider of the ring body: massless, the scenario's friction, meeting the segment and
/// the robot.
fn ring_collider(shape: SharedShape, sc: &Scenario) -> ColliderBuilder {
    ColliderBuilder::new(shape)
        .density(0.0)
        .friction(sc.analytic.friction)
        .collision_groups(InteractionGroups::new(
            groups::RING,
            groups::SEGMENT | groups::ROBOT,
            InteractionTestMode::And,
        ))
}

/// The placed segments of a ring build: each a compound of convex pieces on the ring body
/// (bolted to the ring behind), in the ring's groups. Inserted after the segment's
/// collider, as every scene collider (parry's internal-edge fix needs the segment's triangle
/// mesh first in a pair, see the loader).
fn insert_placed(
    mb: &mut Multibody,
    sc: &Scenario,
    layout: &Layout,
    ring_body: RigidBodyHandle,
) -> Vec<ColliderHandle> {
    let w = &mut mb.world;
    let X_RW = layout.ring.X_WR.inverse();
    layout
        .placed
        .iter()
        .map(|p| {
            let col = ring_collider(p.shape.clone(), sc).position((X_RW * p.X_WT).into());
            w.colliders
                .insert_with_parent(col, ring_body, &mut w.bodies)
        })
        .collect()
}

/// The cylinders' tips: acting ones dynamic on a prismatic joint with a force-limited
/// motor, idle ones fixed. Returns the tips and the indices of the acting ones.
fn insert_tips(mb: &mut Multibody, sc: &Scenario, layout: &Layout) -> (Vec<Tip>, Vec<usize>) {
    let w = &mut mb.world;
    let c = &sc.cylinders;
    let analytic = sc.contact == ContactMode::Analytic;
    let mut tips = Vec::new();
    let mut acting = Vec::new();
    for cyl in &layout.cylinders {
        let p0 = super::contact::v(&cyl.p0_W);
        let ball = ColliderBuilder::ball(c.tip_radius_m)
            .density(0.0)
            .friction(sc.analytic.friction)
            .collision_groups(InteractionGroups::new(
                groups::TIPS,
                groups::SEGMENT | groups::ROBOT,
                InteractionTestMode::And,
            ))
            .solver_groups(solver_groups(analytic, groups::TIPS, groups::SEGMENT));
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
            cylinder: cyl.clone(),
            body,
            collider,
            joint,
            stroke_cmd_m: 0.0,
            cylinder_force_n: 0.0,
            v_start: 0.0,
        });
    }
    (tips, acting)
}
