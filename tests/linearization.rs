//! Feedback linearization (paper eq. 9, 13): with the controller's model equal to the plant's,
//! the efforts it computes give the segment exactly the task acceleration its laws command.
//! Checked twice: through our own forward dynamics (to round-off), and through one step of
//! the rapier multibody (to the engine's semi-implicit integration error).
#![allow(non_snake_case)]
use erector::control::HybridController as Controller;
use erector::dynamics::{self, crba::crba, jacobian, DynData};
use erector::plant::Multibody;
use erector::scenario::load_scenario;
use erector::scene::constraint_frame;
use erector::sensor::Measurements;
use erector::sim;
use nalgebra::{DMatrix, DVector, Matrix3, Vector6};

/// The commanded task acceleration in W from the status (a in C, turned by R_WC).
fn a_world(a_C: &[f64; 6], R_WC: &Matrix3<f64>) -> Vector6<f64> {
    let l = R_WC * nalgebra::Vector3::new(a_C[0], a_C[1], a_C[2]);
    let o = R_WC * nalgebra::Vector3::new(a_C[3], a_C[4], a_C[5]);
    Vector6::new(l.x, l.y, l.z, o.x, o.y, o.z)
}

#[test]
fn nominal_feedback_linearization_gives_the_commanded_acceleration() {
    let path = concat!(env!("CARGO_MANIFEST_DIR"), "/scenarios/paper.toml");
    for point in ["cog", "leading_face"] {
        one_step_check(path, point);
    }
}

/// One case: with `controller.control_point = point`, the commanded acceleration is that of
/// the control point F, `a_F = a_T + α × r + ω × (ω × r)` (at rest, `ω = 0`).
fn one_step_check(path: &str, point: &str) {
    let sc = load_scenario(
        path.as_ref(),
        &[
            "model_error.enabled=false".into(),
            "controller.dob_hz=0".into(),
            format!("controller.control_point=\"{point}\""),
            // a zero F/T reading means no contact only for the ideal sensor (a flange
            // reading that omits the weight would be compensated into a 12 kN push)
            "sensor.model=\"ideal\"".into(),
        ],
    )
    .unwrap();
    let urdf = sim::setup::resolve_urdf(&sc, path.as_ref());
    let b = sim::build(&sc, &urdf).unwrap();
    let m = b.nominal.clone();
    let setup = erector::control::builtin::setup(&b);
    let seg = setup.segment_frame;
    let mut ctrl = Controller::new(m.clone(), &sc.controller, setup.clone());
    let mut meas = Measurements::new(7, setup.cylinders.p0_W.len());
    let mut q = vec![sc.robot.q0_rad];
    q.extend_from_slice(&sc.robot.q_start);
    meas.q.copy_from_slice(&q);
    ctrl.update(&meas); // holds this pose
                        // 5 mm / 5 mrad off the hold pose, at rest: the position laws command a ≠ 0
    for k in 1..7 {
        meas.q[k] += 0.005 * if k % 2 == 0 { 1.0 } else { -1.0 };
    }
    let st = *ctrl.update(&meas);
    let tau = ctrl.tau().to_vec();
    assert_eq!(tau[0], 0.0, "the locked joint gets no effort");
    let mut tips = vec![nalgebra::Vector3::zeros(); meas.strokes.len()];
    setup.cylinders.tips_into(&meas.strokes, &mut tips);
    let (_, R_WC) = constraint_frame(&tips, &st.estimate.p_WT);
    let a_cmd = a_world(&st.a_C, &R_WC);
    assert!(a_cmd.norm() > 1e-3, "a non-trivial command: {a_cmd}");

    // (1) our forward dynamics: D q̈ = τ - (C q̇ + φ) - F_v q̇ on q1..q6, q̇ = 0
    let mut d = DynData::new(&m);
    let dm = crba(&m, &mut d, &meas.q).clone();
    let mut phi = vec![0.0; 7];
    dynamics::gravity(&m, &mut d, &meas.q, &mut phi);
    let d6 = dm.view((1, 1), (6, 6)).into_owned();
    let rhs = DVector::from_iterator(6, (1..7).map(|k| tau[k] - phi[k]));
    let qdd = d6.lu().solve(&rhs).unwrap();
    let j = jacobian::frame_jacobian(&m, &mut d, &meas.q, seg).clone();
    let j6: DMatrix<f64> = j.view((0, 1), (6, 6)).into_owned();
    // from the segment frame T to the control point F (at rest: a_F = a_T + α × r)
    let x_wt = erector::dynamics::kinematics::frame_pose(&m, &d, seg);
    let r = if point == "cog" {
        nalgebra::Vector3::zeros()
    } else {
        let s = &setup.sector;
        x_wt.rot * s.face_centre(s.w / 2.0)
    };
    let to_f = |a: DVector<f64>| {
        let (l, o) = (
            a.fixed_rows::<3>(0).into_owned(),
            a.fixed_rows::<3>(3).into_owned(),
        );
        let l = l + o.cross(&r);
        DVector::from_column_slice(&[l.x, l.y, l.z, o.x, o.y, o.z])
    };
    let a_model = to_f(&j6 * &qdd);
    let err =
        (a_model.clone() - DVector::from_column_slice(a_cmd.as_slice())).norm() / a_cmd.norm();
    // round-off of the 6x6 solves and the effort sums: measured 2.4e-15; a dropped bias
    // term or a wrong joint index gives errors of order 1
    assert!(err < 1e-12, "{point}: model: relative error {err:.2e}");

    // (2) one step of the rapier multibody from rest, without joint damping (F_v q̇ = 0
    // at rest, and rapier's damping acts implicitly within the step)
    let dt = sc.sim.dt_s;
    let mut p = Multibody::new(&m, true, &[(0, sc.robot.q0_rad)], dt);
    p.set_damping(&[0.0; 7]);
    p.set_state(&meas.q, &[0.0; 7]);
    p.set_torques(&tau);
    p.step();
    let qdd_engine = DVector::from_iterator(6, p.qd()[1..].iter().map(|v| v / dt));
    let a_engine = to_f(&j6 * &qdd_engine);
    let err_e = (a_engine - DVector::from_column_slice(a_cmd.as_slice())).norm() / a_cmd.norm();
    // rapier's semi-implicit step against the exact q̈(0): measured 7.2e-7 here (the
    // plant-vs-model test measures up to 5.2e-6 on random torques); 5e-5 as there
    assert!(err_e < 5e-5, "engine: relative error {err_e:.2e}");
    eprintln!(
        "commanded |a| {:.3e}: model error {err:.2e}, engine {err_e:.2e}",
        a_cmd.norm()
    );
}

/// Which tips act is eq. (7)-(8) at every update, on the controller's own segment estimate
/// and the tips its stroke sensors place: a tip off the segment's span does not steer C.
/// (It was decided once from the start pose, for the plant and the controller alike.)
#[test]
fn the_constraint_frame_uses_the_tips_that_act_now() {
    use erector::control::{ControllerSetup, CylinderGeometry};
    use erector::scene::around;
    let path = concat!(env!("CARGO_MANIFEST_DIR"), "/scenarios/paper.toml");
    let sc = load_scenario(path.as_ref(), &[]).unwrap();
    let urdf = sim::setup::resolve_urdf(&sc, path.as_ref());
    let b = sim::build(&sc, &urdf).unwrap();
    let base = erector::control::builtin::setup(&b);
    let y = base.cylinders.p0_W[0].y;
    let tip = |deg: f64| {
        let mut p = around(deg.to_radians()) * 2.425;
        p.y = y;
        p
    };
    let mut q = vec![sc.robot.q0_rad];
    q.extend_from_slice(&sc.robot.q_start);
    for (third, acting) in [(33.75, 2), (18.0, 3)] {
        let setup = ControllerSetup {
            cylinders: CylinderGeometry {
                p0_W: vec![tip(-11.25), tip(11.25), tip(third)],
                axis_W: nalgebra::Vector3::y(),
            },
            ..base.clone()
        };
        let mut ctrl = Controller::new(b.nominal.clone(), &sc.controller, setup.clone());
        let mut meas = Measurements::new(7, 3);
        meas.q.copy_from_slice(&q);
        let st = *ctrl.update(&meas);
        assert_eq!(st.tips_acting, acting, "third tip at {third}°");
        let want = setup.cylinders.p0_W[..acting]
            .iter()
            .fold(nalgebra::Vector3::zeros(), |s, p| s + p)
            / acting as f64;
        assert!(
            (st.p_WC - want).norm() < 1e-12,
            "C at {} vs {want}",
            st.p_WC
        );
    }
}
