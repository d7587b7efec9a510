//! The proof that the controller's model and the rapier plant read the URDF the same way.
use erector::dynamics::{self, crba::crba, kinematics, DynData};
use erector::model::{self, RobotModel};
use erector::plant::Multibody as Plant;
use nalgebra::{DMatrix, DVector};
use rand::{Rng, SeedableRng};
use rand_chacha::ChaCha8Rng;

const ERECTOR: &str = concat!(env!("CARGO_MANIFEST_DIR"), "/models/erector.urdf");

fn load() -> RobotModel {
    let robot = model::read_urdf(ERECTOR.as_ref()).unwrap();
    RobotModel::from_urdf(&robot).unwrap()
}

fn random_q(m: &RobotModel, rng: &mut ChaCha8Rng, q0: f64) -> Vec<f64> {
    let mut q: Vec<f64> = m
        .joints
        .iter()
        .map(|j| {
            if j.continuous {
                0.0
            } else {
                rng.random_range(0.7 * j.lower..0.7 * j.upper)
            }
        })
        .collect();
    q[0] = q0;
    q
}

/// Random efforts in ±`max` on the movable joints, 0 on the locked q0.
fn random_tau(rng: &mut ChaCha8Rng, max: f64) -> Vec<f64> {
    (0..7)
        .map(|k| {
            if k == 0 {
                0.0
            } else {
                rng.random_range(-max..max)
            }
        })
        .collect()
}

#[test]
fn every_link_pose_matches_our_forward_kinematics() {
    let m = load();
    let mut rng = ChaCha8Rng::seed_from_u64(10);
    let mut d = DynData::new(&m);
    for q0 in [0.0, 0.7, -2.0] {
        let mut plant = Plant::new(&m, true, &[(0, q0)], 1e-3);
        let q = random_q(&m, &mut rng, q0);
        plant.set_state(&q, &[0.0; 7]);
        let qp = plant.q();
        for k in 0..7 {
            assert!(
                (qp[k] - q[k]).abs() < 1e-12,
                "q[{k}]: engine {} set {}",
                qp[k],
                q[k]
            );
        }
        kinematics::forward_kinematics(&m, &mut d, &q);
        for (l, link) in m.description.links.iter().enumerate() {
            let f = m.frame_id(&link.name).unwrap();
            let x = kinematics::frame_pose(&m, &d, f);
            let e = plant.link_pose(l);
            let dp = (e.translation.vector - x.pos).norm();
            let dr = (e.rotation.to_rotation_matrix().matrix() - x.rot)
                .abs()
                .max();
            // both are exact compositions of the same transforms: round-off only
            assert!(
                dp < 1e-9 && dr < 1e-9,
                "link {}: dp {dp}, dr {dr}",
                link.name
            );
        }
    }
}

#[test]
fn engine_damping_is_the_urdf_damping() {
    let m = load();
    let plant = Plant::new(&m, true, &[(0, 0.0)], 1e-3);
    let d = plant.damping();
    assert_eq!(d[0], 0.0, "locked q0 has no DOF");
    for k in 1..7 {
        assert_eq!(d[k], m.joints[k].damping, "joint {}", m.joints[k].name);
    }
}

/// From rest, gravity plus a torque: the engine's q̈ over one step equals
/// D⁻¹(τ - φ) of the unperturbed model on q1..q6 (q0 locked).
#[test]
fn engine_acceleration_from_rest_matches_model() {
    let m = load();
    let mut rng = ChaCha8Rng::seed_from_u64(11);
    let mut d = DynData::new(&m);
    let dt = 1e-3;
    let mut worst: f64 = 0.0;
    for trial in 0..8 {
        let q0 = [0.0, 0.5, -1.0, 2.5][trial % 4];
        let q = random_q(&m, &mut rng, q0);
        let tau = random_tau(&mut rng, 2000.0);
        let mut plant = Plant::new(&m, true, &[(0, q0)], dt);
        plant.set_damping(&[0.0; 7]); // friction is not part of D⁻¹(τ - φ)
        plant.set_state(&q, &[0.0; 7]);
        plant.set_torques(&tau);
        plant.step();
        let qdd_engine: Vec<f64> = plant.qd()[1..].iter().map(|v| v / dt).collect();
        let dm = crba(&m, &mut d, &q).clone();
        let mut phi = vec![0.0; 7];
        dynamics::gravity(&m, &mut d, &q, &mut phi);
        let d6 = dm.view((1, 1), (6, 6)).into_owned();
        let rhs = DVector::from_iterator(6, (1..7).map(|k| tau[k] - phi[k]));
        let want = d6.lu().solve(&rhs).unwrap();
        let err = (DVector::from_vec(qdd_engine.clone()) - &want).abs().max() / want.abs().max();
        worst = worst.max(err);
        // measured worst 5.2e-6 (rapier's semi-implicit multibody step against the exact
        // q̈(0)); 5e-5 leaves 10x margin. A mis-read axis, frame or inertia gives errors of
        // 1e-4 (parry's eigensolver on the sensor disc gave 7.6e-5) to order 1.
        assert!(
            err < 5e-5,
            "trial {trial}: relative error {err}\n engine {qdd_engine:?}\n model {want}"
        );
    }
    eprintln!("worst relative q̈ error engine vs model: {worst:.2e}");
    let _ = DMatrix::<f64>::zeros(1, 1);
}

#[test]
fn rapier_mass_properties_reproduce_every_urdf_inertia() {
    // regression: parry's with_inertia_matrix got the turned sensor disc 45% wrong
    let m = load();
    for l in &m.description.links {
        let mp = erector::plant::mass_properties(l.mass, &l.com, &l.inertia);
        let back: nalgebra::Matrix3<f64> = mp.reconstruct_inertia_matrix().into();
        let err = (back - l.inertia).abs().max() / l.inertia.abs().max();
        assert!(err < 1e-12, "{}: {err}", l.name);
        assert!((mp.mass() - l.mass).abs() < 1e-9 * l.mass);
    }
}

/// Energy of a passive, undamped engine run: T + V from our model along the engine's
/// trajectory. Returns (max |E - E0|, peak kinetic energy).
fn passive_run(dt: f64, gravity: bool, t_end: f64) -> (f64, f64) {
    let m = load();
    let mut d = DynData::new(&m);
    let mut plant = Plant::new(&m, true, &[(0, 0.0)], dt);
    if !gravity {
        plant.set_gravity(nalgebra::Vector3::zeros());
    }
    plant.set_damping(&[0.0; 7]);
    plant.set_state(
        &[0.0, 0.1, -0.1, 0.1, 0.05, -0.05, 0.05],
        &[0.0, 0.1, -0.1, 0.05, 0.1, 0.1, -0.1],
    );
    let mut energy = |plant: &Plant| {
        let (q, qd) = (plant.q(), plant.qd());
        let dm = crba(&m, &mut d, &q).clone();
        let v = DVector::from_vec(qd);
        let t = 0.5 * v.dot(&(&dm * &v));
        let pot: f64 = m
            .bodies
            .iter()
            .enumerate()
            .map(|(b, body)| -body.mass * m.gravity.dot(&d.x_world[b].point(&body.com)))
            .sum();
        (t, if gravity { pot } else { 0.0 })
    };
    let (t0, v0) = energy(&plant);
    let (mut dev, mut t_max): (f64, f64) = (0.0, t0);
    for _ in 0..(t_end / dt).round() as usize {
        plant.step();
        let (t, v) = energy(&plant);
        dev = dev.max((t + v - t0 - v0).abs());
        t_max = t_max.max(t);
        let q = plant.q();
        for k in 1..7 {
            assert!(
                q[k] > m.joints[k].lower + 1e-3 && q[k] < m.joints[k].upper - 1e-3,
                "joint {k} reached its limit"
            );
        }
    }
    (dev, t_max)
}

/// Torque-free, gravity-free motion keeps its kinetic energy; under gravity (the arm falls
/// for 0.35 s, no limit reached) the energy error is the first-order error of rapier's
/// semi-implicit Euler step: it shrinks 4x when dt shrinks 4x. A modelling error (a wrong
/// inertia, axis or frame) would not vanish with dt.
#[test]
fn passive_undamped_engine_run_conserves_energy() {
    let (dev, t_max) = passive_run(1e-3, false, 1.0);
    eprintln!("no gravity: |ΔE| {dev:.3e} J, T {t_max:.2} J");
    // measured 8.5e-5 J of 29.9 J (2.8e-6 relative): 1e-4 relative allowed
    assert!(dev < 1e-4 * t_max, "kinetic energy drift {dev} of {t_max}");
    let (dev1, t1) = passive_run(1e-3, true, 0.35);
    let (dev4, _) = passive_run(2.5e-4, true, 0.35);
    eprintln!("gravity: |ΔE| {dev1:.3e} J at dt 1 ms, {dev4:.3e} J at 0.25 ms, peak T {t1:.1} J");
    assert!(t1 > 100.0, "the arm must really fall: peak T {t1} J");
    // measured 8.2 J of 15371 J (5.3e-4) at 1 ms: 5e-3 allowed; convergence ratio near 4
    assert!(dev1 < 5e-3 * t1, "energy error {dev1} J vs peak T {t1} J");
    let ratio = dev1 / dev4;
    assert!(
        (3.0..5.0).contains(&ratio),
        "energy error does not converge at first order: ratio {ratio}"
    );
}

/// The loader merges links on fixed and locked joints into one rapier body (10 links → 7
/// for the erector). Against the per-link plant (`merge = false`: every link its own body,
/// rapier's fixed multibody joints holding them), the same torques from the same state must
/// give the same motion: both are the same rigid system, so only round-off may differ. A
/// merged body with a wrong COM, inertia, collider or joint frame (a missing offset) moves
/// differently at once (tried: 1% more inertia in every merged body gives |Δq| = 7.4e-8 rad
/// after the first 1 ms step, and growing). Measured here: 5e-16 rad over 0.5 s.
#[test]
fn merged_and_per_link_plants_move_alike() {
    let m = load();
    let mut rng = ChaCha8Rng::seed_from_u64(13);
    let dt = 1e-3;
    let mut worst: f64 = 0.0;
    for q0 in [0.0, 0.9] {
        let q = random_q(&m, &mut rng, q0);
        let tau = random_tau(&mut rng, 3000.0);
        let mut a = Plant::new_with(&m, true, &[(0, q0)], dt, true);
        let mut b = Plant::new_with(&m, true, &[(0, q0)], dt, false);
        assert!(a.body_count() < b.body_count());
        for p in [&mut a, &mut b] {
            p.set_state(&q, &[0.0, 0.05, -0.05, 0.02, 0.1, -0.1, 0.1]);
            p.set_torques(&tau);
        }
        for step in 0..500 {
            a.step();
            b.step();
            let (qa, qb) = (a.q(), b.q());
            let e = qa
                .iter()
                .zip(&qb)
                .map(|(x, y)| (x - y).abs())
                .fold(0.0, f64::max);
            worst = worst.max(e);
            // 1e-9 rad: 10⁶ × the measured round-off, 1/70 of the 1% inertia error's first step
            assert!(e < 1e-9, "q0 {q0}, step {step}: |Δq| {e}");
            if step % 100 == 0 {
                for l in 0..m.description.links.len() {
                    let (xa, xb) = (a.link_pose(l), b.link_pose(l));
                    let dp = (xa.translation.vector - xb.translation.vector).norm();
                    assert!(dp < 1e-9, "link {l}, step {step}: {dp} m");
                }
            }
        }
    }
    eprintln!("merged vs per-link plant: worst |Δq| {worst:.2e} over 0.5 s");
}

/// Rapier's limit constraints are kept only for joints within a margin of a limit
/// (`Plant::activate_limits`). Driving the slide (q3) into its upper limit with a constant
/// force, the arm must move bit for bit as with every limit always on, and the limit must
/// hold (it stops the slide within 2 mm: rapier's soft limit at the push of 20 kN).
#[test]
fn limit_active_set_moves_bit_for_bit_as_all_limits_on_and_holds_the_limit() {
    let m = load();
    let dt = 1e-3;
    let upper = m.joints[3].upper;
    let mut runs = Vec::new();
    for active_set in [true, false] {
        let mut p = Plant::new(&m, true, &[(0, 0.0)], dt);
        p.limit_active_set = active_set;
        p.set_gravity(nalgebra::Vector3::zeros());
        let mut q = vec![0.0; 7];
        q[3] = upper - 0.02;
        p.set_state(&q, &[0.0; 7]);
        let mut tau = [0.0; 7];
        tau[3] = 2e4;
        p.set_torques(&tau);
        let mut traj = Vec::new();
        for _ in 0..500 {
            p.step();
            traj.push(
                p.q()
                    .iter()
                    .chain(p.qd().iter())
                    .map(|v| v.to_bits())
                    .collect::<Vec<_>>(),
            );
        }
        runs.push(traj);
    }
    // bit for bit: (an active set evaluated only at the step's start, without the margin,
    // was tried and fails here: the slide crosses its limit within a step, and rapier
    // holds it in that step)
    assert!(runs[0] == runs[1], "the active set changed the motion");
    let q3: Vec<f64> = runs[0].iter().map(|s| f64::from_bits(s[3])).collect();
    let peak = q3.iter().cloned().fold(f64::MIN, f64::max);
    eprintln!(
        "slide pushed into its limit {upper}: peak {peak}, final {}",
        q3[499]
    );
    assert!(
        peak > upper - 1e-4,
        "the slide must reach its limit: peak {peak}"
    );
    assert!(
        peak < upper + 2e-3,
        "the limit must hold: peak {peak} vs {upper}"
    );
}

/// The paper run's trace is byte-identical with the limit active set and with every limit
/// on (the arm stays far inside its limits: the left-out constraints could only apply zero).
#[test]
fn limit_active_set_leaves_the_paper_trace_byte_identical() {
    use erector::sim;
    let path = concat!(env!("CARGO_MANIFEST_DIR"), "/scenarios/paper.toml");
    let sc = erector::scenario::load_scenario(path.as_ref(), &[]).unwrap();
    let urdf = sim::setup::resolve_urdf(&sc, path.as_ref());
    let dir = std::env::temp_dir().join(format!("erector-limits-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let mut bytes = Vec::new();
    for active_set in [true, false] {
        let mut b = sim::build(&sc, &urdf).unwrap();
        b.plant.set_limit_active_set(active_set);
        let f = dir.join(format!("{active_set}.csv"));
        let s = erector::control::simulation(b);
        let mut tw = erector::trace::TraceWriter::create(&f, &s.trace_schema()).unwrap();
        let r = sim::run::run(s, &mut tw, |_| {}).unwrap();
        tw.finish().unwrap();
        assert!(r.summary.pass, "the paper run passes");
        bytes.push(std::fs::read(&f).unwrap());
    }
    let _ = std::fs::remove_dir_all(&dir);
    assert!(bytes[0].len() > 1_000_000);
    assert!(bytes[0] == bytes[1], "traces differ");
}
