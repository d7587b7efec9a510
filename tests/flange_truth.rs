//! The payload's transmitted wrench (`dynamics::payload::transmitted_wrench`, which both the
//! flange truth and the controller's payload model use) against an independent source: a
//! free rapier rigid body pushed by a known wrench at its "flange" point. What the payload
//! exerts on its support is minus what the support exerts on it, so the formula applied to
//! the body's motion must give back minus the applied wrench. A sign error in the inertial
//! or gyroscopic term (shared by truth and controller, so invisible in tests/sensing.rs)
//! fails here.
use erector::dynamics::payload::transmitted_wrench;
use nalgebra::{Matrix3, UnitQuaternion, Vector3};
use rapier3d_f64::prelude::*;

type V3 = Vector3<f64>;

fn v3(v: Vector) -> V3 {
    V3::new(v.x, v.y, v.z)
}

/// 2 s of a 1200 kg payload (the segment's inertia, principal axes turned off the body's,
/// COM 0.35 m from the flange point) pushed and twisted by a wrench that changes
/// sinusoidally: accelerations up to about 1 m/s² and 1 rad/s², spin up to about 0.5 rad/s.
/// At every step the formula, on the body's COM acceleration and angular acceleration over
/// the step (rapier's velocity change) and its pose and spin at the step's start, returns the
/// applied wrench negated within 0.5% of its size. The tolerance: rapier integrates the
/// gyroscopic term implicitly (its angular velocity correction), the formula is explicit;
/// they differ at O(dt·|ω|) relative (measured: 7.6e-4 at most, the inertial force up to
/// 11% of the push). Planted errors fail by far more: the acceleration's sign flipped
/// 0.24, the gyroscopic term's sign flipped 0.50.
#[test]
fn the_transmitted_wrench_balances_a_known_push_on_a_free_body() {
    let (m, dt) = (1200.0, 1e-3);
    let com_l = V3::new(0.25, 0.1, -0.22); // from the flange point (the body's origin)
    let principal = V3::new(437.0, 342.5, 105.5);
    let frame = UnitQuaternion::from_euler_angles(0.3, -0.2, 0.5);
    let g = V3::new(0.0, 0.0, -9.81);
    let mut bodies = RigidBodySet::new();
    let mut colliders = ColliderSet::new();
    let mp = MassProperties::with_principal_inertia_frame(
        Vector::new(com_l.x, com_l.y, com_l.z),
        m,
        Vector::new(principal.x, principal.y, principal.z),
        Rotation::from_xyzw(frame.i, frame.j, frame.k, frame.w),
    );
    let h = bodies.insert(RigidBodyBuilder::dynamic().additional_mass_properties(mp));
    let mut pipeline = PhysicsPipeline::new();
    let params = IntegrationParameters {
        dt,
        ..Default::default()
    };
    let (mut islands, mut broad, mut narrow) = (
        IslandManager::new(),
        BroadPhaseBvh::new(),
        NarrowPhase::new(),
    );
    let (mut ij, mut mj, mut soft, mut ccd) = (
        ImpulseJointSet::new(),
        MultibodyJointSet::new(),
        SoftBodySet::new(),
        CCDSolver::new(),
    );
    let gravity = Vector::new(g.x, g.y, g.z);
    let mut step = |bodies: &mut RigidBodySet, colliders: &mut ColliderSet| {
        pipeline.step(
            gravity,
            &params,
            &mut islands,
            &mut broad,
            &mut narrow,
            bodies,
            colliders,
            &mut ij,
            &mut mj,
            &mut soft,
            &mut ccd,
            &(),
            &(),
        );
    };
    // one step first: add_force_at_point needs the body's world COM, set by a step
    step(&mut bodies, &mut colliders);
    let i_l = frame.to_rotation_matrix()
        * Matrix3::from_diagonal(&principal)
        * frame.to_rotation_matrix().transpose();
    let (mut worst, mut largest_inertial) = (0.0f64, 0.0f64);
    for k in 0..2000 {
        let t = k as f64 * dt;
        // the support's push on the payload at the flange point o: holds the weight and
        // drives it around
        let f_app = -g * m
            + V3::new(
                900.0 * (2.0 * t).sin(),
                700.0 * (3.0 * t).cos(),
                1100.0 * t.sin(),
            );
        let t_app = V3::new(
            300.0 * (1.5 * t).sin(),
            250.0 * t.cos(),
            120.0 * (2.5 * t).sin(),
        );
        let b = &mut bodies[h];
        let pose = *b.position();
        let o = v3(pose.translation);
        let r = nalgebra::UnitQuaternion::from_quaternion(nalgebra::Quaternion::new(
            pose.rotation.w,
            pose.rotation.x,
            pose.rotation.y,
            pose.rotation.z,
        ));
        let c = o + r * com_l;
        let (v0, w0) = (v3(b.linvel()), v3(b.angvel()));
        b.reset_forces(false);
        b.reset_torques(false);
        b.add_force_at_point(
            Vector::new(f_app.x, f_app.y, f_app.z),
            Vector::new(o.x, o.y, o.z),
            true,
        );
        b.add_torque(Vector::new(t_app.x, t_app.y, t_app.z), true);
        step(&mut bodies, &mut colliders);
        let b = &bodies[h];
        let (v1, w1) = (v3(b.linvel()), v3(b.angvel()));
        let (a, alpha) = ((v1 - v0) / dt, (w1 - w0) / dt);
        let i_w = r.to_rotation_matrix() * i_l * r.to_rotation_matrix().transpose();
        let (f, tau) = transmitted_wrench(m, &c, &o, &i_w, &a, &alpha, &w0, &g);
        // the push's torque about o is t_app (the force acts at o)
        let err = ((f + f_app).norm() + (tau + t_app).norm()) / (f_app.norm() + t_app.norm());
        worst = worst.max(err);
        largest_inertial = largest_inertial.max((a * m).norm() / f_app.norm());
    }
    assert!(
        largest_inertial > 0.05,
        "the motion is too gentle to test the inertial term: {largest_inertial}"
    );
    assert!(worst < 5e-3, "relative error {worst}");
}
