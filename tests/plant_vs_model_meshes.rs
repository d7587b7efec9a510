//! The controller's model and the rapier plant read the URDF the same way (continued from
//! `plant_vs_model.rs`): semidefinite fixed links, mesh colliders, skew joint axes.
use erector::dynamics::{self, crba::crba, kinematics, DynData};
use erector::model::{self, RobotModel};
use erector::plant::Multibody as Plant;
use nalgebra::DVector;

/// Issue 17: the robot whose fixed links carry zero and semidefinite inertias
/// (`tests/urdf/fixed_frames.urdf`) loads into the engine through our loader, and the
/// engine's q̈ from rest equals D⁻¹(τ − φ) of the model (same 5e-5 as above).
#[test]
fn engine_loads_semidefinite_fixed_links_and_matches_the_model() {
    let path = concat!(env!("CARGO_MANIFEST_DIR"), "/tests/urdf/fixed_frames.urdf");
    let m = RobotModel::from_file(path).unwrap();
    for (q, tau) in [([0.3, -0.5], [4.0, -2.0]), ([-1.0, 1.2], [-3.0, 5.0])] {
        assert_engine_step_matches_model(&m, &q, &tau);
    }
}

/// Issue 17: the third-party-style robot of `tests/urdf/pkg/my_erector` (collision meshes by
/// `package://` and a relative path, STL and OBJ, scaled) loads into the engine with its mesh
/// colliders, which carry no mass: q̈ from rest equals the model's (5e-5 as above).
#[test]
fn a_robot_with_mesh_colliders_loads_into_the_engine_and_matches_the_model() {
    let root = env!("CARGO_MANIFEST_DIR");
    let opts = model::LoadOptions {
        package_dirs: vec![format!("{root}/tests/urdf/pkg").into()],
        ..Default::default()
    };
    let path = format!("{root}/tests/urdf/pkg/my_erector/urdf/my_erector.urdf");
    let m = RobotModel::from_file_with(path, &opts).unwrap();
    assert_engine_step_matches_model(&m, &[0.4, -0.7], &[6.0, -3.0]);
}

/// The engine's q̈ over one step from rest at `q` with efforts `tau` (no joint locked, no
/// damping) equals D⁻¹(τ − φ) of the model, relative 5e-5 (as above).
fn assert_engine_step_matches_model(m: &RobotModel, q: &[f64], tau: &[f64]) {
    let (n, dt) = (q.len(), 1e-3);
    let mut d = DynData::new(m);
    let mut plant = Plant::new(m, true, &[], dt);
    plant.set_damping(&vec![0.0; n]);
    plant.set_state(q, &vec![0.0; n]);
    plant.set_torques(tau);
    plant.step();
    let qdd: Vec<f64> = plant.qd().iter().map(|v| v / dt).collect();
    let dm = crba(m, &mut d, q).clone();
    let mut phi = vec![0.0; n];
    dynamics::gravity(m, &mut d, q, &mut phi);
    let want = dm
        .lu()
        .solve(&DVector::from_iterator(n, (0..n).map(|k| tau[k] - phi[k])))
        .unwrap();
    let err = (DVector::from_vec(qdd.clone()) - &want).abs().max() / want.abs().max();
    assert!(
        err < 5e-5,
        "relative error {err}: engine {qdd:?}, model {want}"
    );
}

/// Issue 17: a continuous joint about a tilted axis, a prismatic axis given as (1, 1, 0)
/// and a revolute axis (0, 0, 2) (`tests/urdf/skew_axes.urdf`): the frame Jacobian equals
/// the central finite difference of the forward kinematics (step 1e-6, 1e-7 absolute: the
/// difference's truncation error is about 1e-12), and the engine's one-step q̈ from rest
/// equals D⁻¹(τ − φ) (5e-5 as above).
#[test]
fn skew_axes_agree_with_finite_differences_and_the_engine() {
    let path = concat!(env!("CARGO_MANIFEST_DIR"), "/tests/urdf/skew_axes.urdf");
    let m = RobotModel::from_file(path).unwrap();
    let tcp = m.frame_id("tcp").unwrap();
    let mut d = DynData::new(&m);
    let q = [0.7, 0.12, -0.4];
    let j = erector::dynamics::jacobian::frame_jacobian(&m, &mut d, &q, tcp).clone();
    // the slide's q is metres along its unit axis, whatever length the URDF gave it
    let slide = j.column(1).rows(0, 3).norm();
    assert!(
        (slide - 1.0).abs() < 1e-12,
        "prismatic column length {slide}"
    );
    let h = 1e-6;
    for k in 0..3 {
        let (mut qp, mut qm) = (q, q);
        qp[k] += h;
        qm[k] -= h;
        kinematics::forward_kinematics(&m, &mut d, &qp);
        let xp = kinematics::frame_pose(&m, &d, tcp);
        kinematics::forward_kinematics(&m, &mut d, &qm);
        let xm = kinematics::frame_pose(&m, &d, tcp);
        let v = (xp.pos - xm.pos) / (2.0 * h);
        // angular: the skew part of R+ R-ᵀ over 2h (sin θ ≈ θ; an axis-angle through acos
        // of the trace loses 5e-5 of a 2e-6 rad angle to round-off)
        let e = xp.rot * xm.rot.transpose();
        let w = nalgebra::Vector3::new(
            e[(2, 1)] - e[(1, 2)],
            e[(0, 2)] - e[(2, 0)],
            e[(1, 0)] - e[(0, 1)],
        ) / (4.0 * h);
        for r in 0..3 {
            assert!(
                (j[(r, k)] - v[r]).abs() < 1e-7,
                "v[{r}] of joint {k}: {} vs {}",
                j[(r, k)],
                v[r]
            );
            assert!(
                (j[(r + 3, k)] - w[r]).abs() < 1e-7,
                "w[{r}] of joint {k}: {} vs {}",
                j[(r + 3, k)],
                w[r]
            );
        }
    }
    assert_engine_step_matches_model(&m, &q, &[3.0, -20.0, 1.5]);
}
