//! The rapier world and its settings, configured from the scenario in one place.
use crate::scenario::Sim;
use crate::Real;
use rapier3d_f64::math::Vector;
use rapier3d_f64::prelude::*;

/// Collision groups of the world.
pub mod groups {
    use rapier3d_f64::prelude::Group;
    pub const ROBOT: Group = Group::GROUP_1;
    pub const SEGMENT: Group = Group::GROUP_2;
    pub const RING: Group = Group::GROUP_3;
    pub const TIPS: Group = Group::GROUP_4;
}

/// All rapier state of one world.
pub struct World {
    pub pipeline: PhysicsPipeline,
    pub gravity: Vector,
    pub params: IntegrationParameters,
    pub islands: IslandManager,
    pub broad_phase: BroadPhaseBvh,
    pub narrow_phase: NarrowPhase,
    pub bodies: RigidBodySet,
    pub colliders: ColliderSet,
    pub impulse_joints: ImpulseJointSet,
    pub multibody_joints: MultibodyJointSet,
    pub soft_bodies: SoftBodySet,
    pub ccd: CCDSolver,
}

impl World {
    pub fn new(dt: Real) -> Self {
        let params = IntegrationParameters {
            dt,
            ..Default::default()
        };
        World {
            pipeline: PhysicsPipeline::new(),
            gravity: Vector::new(0.0, 0.0, -9.81),
            params,
            islands: IslandManager::new(),
            broad_phase: BroadPhaseBvh::new(),
            narrow_phase: NarrowPhase::new(),
            bodies: RigidBodySet::new(),
            colliders: ColliderSet::new(),
            impulse_joints: ImpulseJointSet::new(),
            multibody_joints: MultibodyJointSet::new(),
            soft_bodies: SoftBodySet::new(),
            ccd: CCDSolver::new(),
        }
    }

    /// The engine settings a scenario chooses (docs/DESIGN.md §5; `scenario::Sim`): solver
    /// iterations, allowed penetration, and the softness of contacts with fixed and with
    /// moving bodies.
    pub fn configure(&mut self, sim: &Sim) {
        let p = &mut self.params;
        // per-contact Coulomb friction, whose impulses the contact read-back turns into
        // forces (rapier's default, one friction constraint a manifold plus a twist one,
        // leaves no per-contact impulse to read)
        p.friction_model = FrictionModel::Coulomb;
        p.contact_recycling = sim.contact_recycling;
        p.normalized_contact_recycle_distance = sim.contact_recycle_distance_m / p.length_unit;
        p.contact_clustering = sim.contact_clustering;
        if !sim.contact_coherence {
            self.narrow_phase
                .set_query_dispatcher(super::dispatch::FreshContacts);
        }
        p.num_solver_iterations = sim.solver_iterations.max(1);
        p.normalized_allowed_linear_error = sim.allowed_penetration_m / p.length_unit;
        p.contact_softness = SpringCoefficients::new(
            sim.dynamic_contact_natural_frequency_hz,
            sim.dynamic_contact_damping_ratio,
        );
        p.static_contact_softness =
            SpringCoefficients::new(sim.contact_natural_frequency_hz, sim.contact_damping_ratio);
    }

    pub fn step(&mut self) {
        self.pipeline.step(
            self.gravity,
            &self.params,
            &mut self.islands,
            &mut self.broad_phase,
            &mut self.narrow_phase,
            &mut self.bodies,
            &mut self.colliders,
            &mut self.impulse_joints,
            &mut self.multibody_joints,
            &mut self.soft_bodies,
            &mut self.ccd,
            &(),
            &(),
        );
    }
}
