//! Cross-checks of the controller's dynamics model (Pinocchio-style: CRBA against RNEA
//! columns, derivatives against finite differences, a closed-form two-link arm).
use erector::dynamics::{self, crba::crba, jacobian, kinematics, rnea::rnea, DynData};
use erector::model::RobotModel;
use nalgebra::{DMatrix, DVector, Matrix3, Vector3};
use rand::{Rng, SeedableRng};
use rand_chacha::ChaCha8Rng;

const ERECTOR: &str = concat!(env!("CARGO_MANIFEST_DIR"), "/models/erector.urdf");
const TWO_LINK: &str = concat!(env!("CARGO_MANIFEST_DIR"), "/tests/urdf/two_link.urdf");

fn erector() -> RobotModel {
    RobotModel::from_file(ERECTOR).expect("erector.urdf loads")
}

/// A random state inside the joint limits (continuous joints in [-pi, pi]).
fn random_state(m: &RobotModel, rng: &mut ChaCha8Rng) -> (Vec<f64>, Vec<f64>, Vec<f64>) {
    let q = m
        .joints
        .iter()
        .map(|j| {
            let (lo, hi) = if j.continuous {
                (-3.1, 3.1)
            } else {
                (j.lower, j.upper)
            };
            rng.random_range(lo..=hi)
        })
        .collect();
    let qd = (0..m.nq()).map(|_| rng.random_range(-0.5..0.5)).collect();
    let qdd = (0..m.nq()).map(|_| rng.random_range(-1.0..1.0)).collect();
    (q, qd, qdd)
}

fn rel_err(a: &DMatrix<f64>, b: &DMatrix<f64>) -> f64 {
    (a - b).abs().max() / b.abs().max().max(1e-300)
}

#[test]
fn crba_is_symmetric_positive_definite_and_matches_rnea_columns() {
    let m = erector();
    let n = m.nq();
    let mut d = DynData::new(&m);
    let mut rng = ChaCha8Rng::seed_from_u64(1);
    for _ in 0..50 {
        let (q, qd, _) = random_state(&m, &mut rng);
        let dm = crba(&m, &mut d, &q).clone();
        // symmetric to round-off, positive definite (Cholesky exists)
        assert!((&dm - dm.transpose()).abs().max() < 1e-9 * dm.abs().max());
        assert!(
            dm.clone().cholesky().is_some(),
            "D(q) not positive definite at {q:?}"
        );
        // column i of D = RNEA(q, q̇, e_i) - RNEA(q, q̇, 0)
        let mut b = vec![0.0; n];
        dynamics::bias(&m, &mut d, &q, &qd, &mut b);
        let mut cols = DMatrix::zeros(n, n);
        for i in 0..n {
            let mut e = vec![0.0; n];
            e[i] = 1.0;
            let t = rnea(&m, &mut d, &q, &qd, &e).clone();
            for r in 0..n {
                cols[(r, i)] = t[r] - b[r];
            }
        }
        // tolerance: pure round-off in sums of terms up to ~1e4 (kg m^2): 1e-10 relative
        assert!(
            rel_err(&cols, &dm) < 1e-10,
            "D vs RNEA columns: {}",
            rel_err(&cols, &dm)
        );
    }
}

#[test]
fn rnea_equals_mass_matrix_plus_bias() {
    let m = erector();
    let n = m.nq();
    let mut d = DynData::new(&m);
    let mut rng = ChaCha8Rng::seed_from_u64(2);
    for _ in 0..50 {
        let (q, qd, qdd) = random_state(&m, &mut rng);
        let tau = rnea(&m, &mut d, &q, &qd, &qdd).clone();
        let dm = crba(&m, &mut d, &q).clone();
        let (mut c, mut g) = (vec![0.0; n], vec![0.0; n]);
        dynamics::coriolis(&m, &mut d, &q, &qd, &mut c);
        dynamics::gravity(&m, &mut d, &q, &mut g);
        let rhs = &dm * DVector::from_row_slice(&qdd) + DVector::from_vec(c) + DVector::from_vec(g);
        let err = (&tau - &rhs).abs().max() / tau.abs().max();
        assert!(err < 1e-10, "RNEA vs D q̈ + C q̇ + φ: {err}");
    }
}

/// Rotation vector of a small rotation R: vee((R - Rᵀ)/2), exact to O(θ³) (an acos-based
/// log loses half the digits at θ ~ 1e-6).
fn log_so3(r: &Matrix3<f64>) -> Vector3<f64> {
    Vector3::new(
        r[(2, 1)] - r[(1, 2)],
        r[(0, 2)] - r[(2, 0)],
        r[(1, 0)] - r[(0, 1)],
    ) / 2.0
}

#[test]
fn jacobian_and_jdot_qdot_match_finite_differences() {
    let m = erector();
    let n = m.nq();
    let seg = m.frame_id("segment").unwrap();
    let mut d = DynData::new(&m);
    let mut rng = ChaCha8Rng::seed_from_u64(3);
    let h = 1e-6;
    for _ in 0..30 {
        let (q, qd, _) = random_state(&m, &mut rng);
        let j = jacobian::frame_jacobian(&m, &mut d, &q, seg).clone();
        let pose = |d: &mut DynData, q: &[f64]| {
            kinematics::forward_kinematics(&m, d, q);
            kinematics::frame_pose(&m, d, seg)
        };
        for i in 0..n {
            let (mut qp, mut qm) = (q.clone(), q.clone());
            qp[i] += h;
            qm[i] -= h;
            let (xp, xm) = (pose(&mut d, &qp), pose(&mut d, &qm));
            let dv = (xp.pos - xm.pos) / (2.0 * h);
            let dw = log_so3(&(xp.rot * xm.rot.transpose())) / (2.0 * h);
            for r in 0..3 {
                // central differences: O(h^2) truncation plus ~1e-16/h round-off -> 1e-7
                assert!((j[(r, i)] - dv[r]).abs() < 1e-7, "J v[{r},{i}]");
                assert!(
                    (j[(r + 3, i)] - dw[r]).abs() < 1e-7,
                    "J w[{r},{i}]: {} vs {}",
                    j[(r + 3, i)],
                    dw[r]
                );
            }
        }
        // J̇q̇ = d/dt(J) q̇ along q(t) = q + t q̇
        let jdqd = jacobian::frame_jdot_qdot(&m, &mut d, &q, &qd, seg);
        let (mut qp, mut qm) = (q.clone(), q.clone());
        for i in 0..n {
            qp[i] += h * qd[i];
            qm[i] -= h * qd[i];
        }
        let jp = jacobian::frame_jacobian(&m, &mut d, &qp, seg).clone();
        let jm = jacobian::frame_jacobian(&m, &mut d, &qm, seg).clone();
        let fd = (jp - jm) / (2.0 * h) * DVector::from_row_slice(&qd);
        for r in 0..6 {
            assert!(
                (jdqd[r] - fd[r]).abs() < 1e-7,
                "J̇q̇[{r}]: {} vs {}",
                jdqd[r],
                fd[r]
            );
        }
    }
}

#[test]
fn coriolis_is_skew_consistent_qd_ddot_minus_2c_qd_is_zero() {
    // q̇ᵀ(Ḋ - 2C)q̇ = 0 for any valid C: q̇ᵀḊq̇ = 2 q̇ᵀ(C q̇), with Ḋ by central differences.
    let m = erector();
    let n = m.nq();
    let mut d = DynData::new(&m);
    let mut rng = ChaCha8Rng::seed_from_u64(4);
    let h = 1e-6;
    for _ in 0..30 {
        let (q, qd, _) = random_state(&m, &mut rng);
        let qdv = DVector::from_row_slice(&qd);
        let (mut qp, mut qm) = (q.clone(), q.clone());
        for i in 0..n {
            qp[i] += h * qd[i];
            qm[i] -= h * qd[i];
        }
        let ddot = (crba(&m, &mut d, &qp).clone() - crba(&m, &mut d, &qm).clone()) / (2.0 * h);
        let mut c = vec![0.0; n];
        dynamics::coriolis(&m, &mut d, &q, &qd, &mut c);
        let lhs = qdv.dot(&(&ddot * &qdv));
        let rhs = 2.0 * qdv.dot(&DVector::from_vec(c));
        let scale = qdv.dot(&(crba(&m, &mut d, &q).clone() * &qdv)).abs();
        // FD of D: ~1e-9 relative to the kinetic-energy scale q̇ᵀDq̇
        assert!(
            (lhs - rhs).abs() < 1e-6 * scale,
            "q̇ᵀḊq̇ = {lhs}, 2q̇ᵀCq̇ = {rhs}"
        );
    }
}

#[test]
fn two_link_arm_matches_closed_form() {
    let m = RobotModel::from_file(TWO_LINK).unwrap();
    assert_eq!(m.joint_names(), ["j1", "j2"]);
    let (m1, l1, lc1, i1) = (3.0, 1.0, 0.4, 0.2);
    let (m2, lc2, i2) = (2.0, 0.3, 0.1);
    let g = 9.81;
    let mut d = DynData::new(&m);
    let mut rng = ChaCha8Rng::seed_from_u64(5);
    for _ in 0..20 {
        let q: [f64; 2] = [rng.random_range(-3.0..3.0), rng.random_range(-3.0..3.0)];
        let qd: [f64; 2] = [rng.random_range(-2.0..2.0), rng.random_range(-2.0..2.0)];
        let c2 = q[1].cos();
        let s2 = q[1].sin();
        let d11 = m1 * lc1 * lc1 + m2 * (l1 * l1 + lc2 * lc2 + 2.0 * l1 * lc2 * c2) + i1 + i2;
        let d12 = m2 * (lc2 * lc2 + l1 * lc2 * c2) + i2;
        let d22 = m2 * lc2 * lc2 + i2;
        let dm = crba(&m, &mut d, &q).clone();
        let want = DMatrix::from_row_slice(2, 2, &[d11, d12, d12, d22]);
        assert!(
            (&dm - &want).abs().max() < 1e-12,
            "D = {dm}, closed form {want}"
        );
        // about +y a positive angle turns x towards -z: COM heights are -lc sin(.)
        let h = m2 * l1 * lc2 * s2;
        let cq = [
            -h * (2.0 * qd[0] * qd[1] + qd[1] * qd[1]),
            h * qd[0] * qd[0],
        ];
        let phi = [
            -g * (m1 * lc1 * q[0].cos() + m2 * (l1 * q[0].cos() + lc2 * (q[0] + q[1]).cos())),
            -g * m2 * lc2 * (q[0] + q[1]).cos(),
        ];
        let (mut c, mut gv) = ([0.0; 2], [0.0; 2]);
        dynamics::coriolis(&m, &mut d, &q, &qd, &mut c);
        dynamics::gravity(&m, &mut d, &q, &mut gv);
        for k in 0..2 {
            assert!(
                (c[k] - cq[k]).abs() < 1e-12,
                "C q̇[{k}]: {} vs {}",
                c[k],
                cq[k]
            );
            assert!(
                (gv[k] - phi[k]).abs() < 1e-12,
                "φ[{k}]: {} vs {}",
                gv[k],
                phi[k]
            );
        }
    }
}

#[test]
fn erector_start_pose_puts_the_segment_at_the_crown_and_is_well_conditioned() {
    let m = erector();
    assert_eq!(m.nq(), 7);
    assert_eq!(
        m.joint_names(),
        [
            "q0_spine",
            "q1_shoulder",
            "q2_elbow",
            "q3_slide",
            "q4_roll",
            "q5_pitch",
            "q6_yaw"
        ]
    );
    let seg = m.frame_id("segment").unwrap();
    let mut d = DynData::new(&m);
    let q = [0.0; 7];
    let j = jacobian::frame_jacobian(&m, &mut d, &q, seg).clone();
    let x = kinematics::frame_pose(&m, &d, seg);
    // COG of the r1 = 2.35, r2 = 2.5, 44° sector: 2.3666 m above the spine, mid-width y = -0.5
    assert!(
        (x.pos - Vector3::new(0.0, -0.5, 2.366604)).norm() < 1e-6,
        "{}",
        x.pos
    );
    // T axes = C axes at the crown: x radial (W.z), y axial (W.y), z tangential (-W.x)
    let want = Matrix3::new(0.0, 0.0, -1.0, 0.0, 1.0, 0.0, 1.0, 0.0, 0.0);
    assert!((x.rot - want).abs().max() < 1e-12);
    let j6 = j.columns(1, 6).into_owned();
    let sv = j6.singular_values();
    let cond = sv.max() / sv.min();
    assert!(cond < 100.0, "condition number {cond}");
}

#[test]
fn all_terms_in_one_pass_equals_the_separate_algorithms() {
    let m = erector();
    let seg = m.frame_id("segment").unwrap();
    let mut d = DynData::new(&m);
    let mut rng = ChaCha8Rng::seed_from_u64(6);
    for _ in 0..20 {
        let (q, qd, _) = random_state(&m, &mut rng);
        let jd = jacobian::frame_jdot_qdot(&m, &mut d, &q, &qd, seg);
        let j = jacobian::frame_jacobian(&m, &mut d, &q, seg).clone();
        let dm = crba(&m, &mut d, &q).clone();
        let mut b = vec![0.0; 7];
        dynamics::bias(&m, &mut d, &q, &qd, &mut b);
        let jd2 = jacobian::all_terms(&m, &mut d, &q, &qd, seg);
        // same arithmetic up to the order of a gravity term: round-off only
        assert!((jd - jd2).abs().max() < 1e-9, "J̇q̇ {jd} vs {jd2}");
        assert!((&j - &d.jacobian).abs().max() < 1e-12);
        assert!((&dm - &d.mass_matrix).abs().max() < 1e-9);
        assert!(b
            .iter()
            .zip(d.tau.iter())
            .all(|(x, y)| (x - y).abs() < 1e-9));
    }
}

/// The controller's CRBA skips the locked q0 (`DynData::locked_leading = 1`): the rest of D
/// is bit for bit the full CRBA's, the skipped row and column are zero.
#[test]
fn crba_with_a_locked_leading_joint_keeps_the_rest_exactly() {
    let m = erector();
    let mut rng = ChaCha8Rng::seed_from_u64(11);
    for _ in 0..20 {
        let (q, _, _) = random_state(&m, &mut rng);
        let mut full = DynData::new(&m);
        let d_full = crba(&m, &mut full, &q).clone();
        let mut part = DynData::new(&m);
        part.locked_leading = 1;
        let d_part = crba(&m, &mut part, &q).clone();
        let n = m.nq();
        for i in 0..n {
            for j in 0..n {
                if i == 0 || j == 0 {
                    assert_eq!(d_part[(i, j)], 0.0);
                } else {
                    assert_eq!(
                        d_part[(i, j)].to_bits(),
                        d_full[(i, j)].to_bits(),
                        "{i},{j}"
                    );
                }
            }
        }
    }
}

/// The per-joint transform cache (`DynData::x_parent_q`): one `DynData` driven through
/// states that change some joints and repeat others (q0 held, as in a placement; a state
/// revisited; a joint returned to an earlier value) gives, bit for bit, what a fresh
/// `DynData` gives for each state. A stale transform would differ by the joint's motion.
#[test]
fn reused_dyndata_with_cached_joint_transforms_equals_a_fresh_one() {
    let m = erector();
    let seg = m.frame_id("segment").unwrap();
    let mut rng = ChaCha8Rng::seed_from_u64(12);
    let mut reused = DynData::new(&m);
    let (mut q, qd, _) = random_state(&m, &mut rng);
    let first = q.clone();
    for step in 0..30 {
        match step % 3 {
            // some joints move, q0 and one other stay
            0 => {
                for k in [1, 3, 5] {
                    q[k] += rng.random_range(-0.01..0.01);
                }
            }
            1 => q = first.clone(),
            _ => q[2] += 1e-9,
        }
        let mut fresh = DynData::new(&m);
        let a = jacobian::all_terms(&m, &mut reused, &q, &qd, seg);
        let b = jacobian::all_terms(&m, &mut fresh, &q, &qd, seg);
        let bits = |x: &[f64]| x.iter().map(|v| v.to_bits()).collect::<Vec<_>>();
        assert_eq!(bits(a.as_slice()), bits(b.as_slice()), "J̇q̇, step {step}");
        assert_eq!(bits(reused.tau.as_slice()), bits(fresh.tau.as_slice()));
        assert_eq!(
            bits(reused.mass_matrix.as_slice()),
            bits(fresh.mass_matrix.as_slice())
        );
        assert_eq!(
            bits(reused.jacobian.as_slice()),
            bits(fresh.jacobian.as_slice())
        );
        let pr = kinematics::frame_pose(&m, &reused, seg);
        let pf = kinematics::frame_pose(&m, &fresh, seg);
        assert_eq!(pr, pf, "segment pose, step {step}");
    }
}
