//! Issue 29's acceptance checks of the controller seam: a controller that a user writes
//! against `erector::sim::Controller` (not the built-in hybrid one) places the paper's
//! segment, and the plant runs without any controller.
mod common;
use common::paper;
use erector::dynamics::{gravity, jacobian::frame_jacobian, kinematics::frame_pose, DynData};
use erector::model::RobotModel;
use erector::sensor::Measurements;
use erector::sim::{run::run, Built, Controller, Simulation};
use nalgebra::{Matrix3, Rotation3, Vector3, Vector6};

type V3 = Vector3<f64>;

// The example controller: the struct, its constructor and the impl, doc comments and blank
// lines included, are 97 lines.

/// A Jacobian-transpose impedance of the leading face's centre F in the slot frame C (x
/// radial, y thrust), gravity and joint damping compensated from the controller's own model:
/// stiff, except about the radial axis (soft and heavily damped, so that the face turns flush
/// on the tilted ring) and along y once the tips touch (a force law: f_d against the tips,
/// damped relative to their speed, and an integral of the force error).
pub struct FaceImpedance {
    model: RobotModel,
    data: DynData,
    /// Frames of T and S, F in T, f_d (N) and the controller period (s).
    seg: usize,
    sensor: usize,
    r_tf: V3,
    f_d: f64,
    dt: f64,
    /// F's start position, T's start orientation and C's axes (columns), at the first update.
    hold: Option<(V3, Matrix3<f64>, Matrix3<f64>)>,
    /// The position integral per C axis (it learns the model's gravity error while the
    /// segment hangs free; held from the touch on), whether the tips touched, the force
    /// integral (N), the tips' mean stroke at the last update (m), and φ(q).
    bias: [f64; 6],
    touched: bool,
    f_int: f64,
    stroke: Option<f64>,
    g: Vec<f64>,
}

impl FaceImpedance {
    /// Stiffness and damping of the C axes x, y, z, rx, ry, rz (N/m, N s/m, N m/rad, N m s/rad).
    const K: [f64; 6] = [2e6, 2e6, 2e6, 5e3, 2e5, 2e5];
    const D: [f64; 6] = [1e5, 1e5, 1e5, 5e4, 2e4, 2e4];

    pub fn new(b: &Built) -> FaceImpedance {
        let sector = erector::scene::Sector::from_segment(&b.scenario.segment);
        FaceImpedance {
            data: DynData::new(&b.controller_model),
            g: vec![0.0; b.controller_model.nq()],
            model: b.controller_model.clone(),
            seg: b.segment_frame,
            sensor: b.sensor_frame,
            r_tf: sector.face_centre(sector.w / 2.0),
            f_d: b.scenario.controller.f_d_n,
            dt: 1.0 / b.scenario.controller.rate_hz,
            hold: None,
            bias: [0.0; 6],
            touched: false,
            f_int: 0.0,
            stroke: None,
        }
    }
}

impl Controller for FaceImpedance {
    fn update(&mut self, m: &Measurements, tau: &mut [f64]) {
        gravity(&self.model, &mut self.data, &m.q, &mut self.g);
        frame_jacobian(&self.model, &mut self.data, &m.q, self.seg);
        let x_wt = frame_pose(&self.model, &self.data, self.seg);
        let r_ws = frame_pose(&self.model, &self.data, self.sensor).rot;
        let j = &self.data.jacobian;
        let tw: [f64; 6] =
            std::array::from_fn(|r| (0..m.q.len()).map(|k| j[(r, k)] * m.qd[k]).sum());
        let (r, w) = (x_wt.rot * self.r_tf, V3::new(tw[3], tw[4], tw[5]));
        let (p_f, v_f) = (x_wt.pos + r, V3::new(tw[0], tw[1], tw[2]) + w.cross(&r));
        let (p0, r0, c) = *self.hold.get_or_insert_with(|| {
            let x = (p_f - V3::y() * p_f.y).normalize(); // radial, off the tunnel axis W.y
            let c = Matrix3::from_columns(&[x, V3::y(), x.cross(&V3::y())]);
            (p_f, x_wt.rot, c)
        });
        let ct = c.transpose();
        let (e_p, v_c, w_c) = (ct * (p0 - p_f), ct * v_f, ct * w);
        let e_r = ct * Rotation3::from_matrix_unchecked(r0 * x_wt.rot.transpose()).scaled_axis();
        // the F/T sensor reads the environment's force on the segment, in S
        let f_y = (ct * r_ws * m.ft.force_S).y;
        self.touched |= f_y > 0.2 * self.f_d;
        let e = [e_p.x, e_p.y, e_p.z, e_r.x, e_r.y, e_r.z];
        let v = [v_c.x, v_c.y, v_c.z, w_c.x, w_c.y, w_c.z];
        let (k, d) = (Self::K, Self::D);
        let mut u: [f64; 6] = std::array::from_fn(|i| {
            if !self.touched {
                self.bias[i] += k[i] * e[i] * self.dt / 0.5; // integral time 0.5 s
            }
            k[i] * e[i] - d[i] * v[i] + self.bias[i]
        });
        let s = m.strokes.iter().sum::<f64>() / m.strokes.len().max(1) as f64;
        let v_tip = (s - self.stroke.replace(s).unwrap_or(s)) / self.dt;
        if self.touched {
            self.f_int += 5.0 * (self.f_d - f_y) * self.dt; // integral gain 5 /s
            u[1] = -self.f_d - self.f_int - d[1] * (v_c.y - v_tip);
        }
        // the wrench on the segment at F, moved to T, through Jᵀ (locked joints ignore theirs)
        let f = c * V3::new(u[0], u[1], u[2]);
        let m_t = c * V3::new(u[3], u[4], u[5]) + r.cross(&f);
        let wrench = Vector6::new(f.x, f.y, f.z, m_t.x, m_t.y, m_t.z);
        for (q, t) in tau.iter_mut().enumerate() {
            *t = self.g[q] + self.model.joints[q].damping * m.qd[q] + j.column(q).dot(&wrench);
        }
    }
}

/// The paper's placement as shipped, no sets: the flange F/T sensor, the paper's 10%/1%
/// model error (seed 1), engine contact, 30 s. The law reads the flange sensor raw, without
/// a payload model or a tare: it uses only the C.y force, which the segment's weight does
/// not reach (C.y is the horizontal tunnel axis; the leak through the model's estimate of
/// the sensor's orientation was under 3 N at rest for seeds 1-3), and the payload's inertia
/// enters only in the tips' impact. It must pass every criterion of src/report/criteria.rs.
/// Measured (seed 1): face angle 9.2e-5 rad, gap 0.19 mm, the face centre 0.16 mm off its
/// slot, push RMS 3.0 N, hold RMS 2e-6 N (the built-in hybrid: 2.9 N and 0.02 N). Seeds 2-12,
/// `sensor.model = "ideal"` and `contact = "analytic"` passed as well (at worst: face angle
/// 0.44 mrad, gap 0.94 mm, in-plane 0.23 mm, push RMS 4.8 N). Tuned on this scene only: at
/// the 90° slot (`robot.q0_rad = 1.5708`) it fails the push (96-100 N RMS), and a ring met
/// flush (`ring.rot_x_rad = 0`) is lost at 8.15 s.
#[test]
fn a_user_controller_places_the_segment() {
    let b = paper(&[]);
    let c = FaceImpedance::new(&b);
    let sim = Simulation::new(b, Some(Box::new(c)));
    let s = run(sim, &mut erector::trace::NoTrace, |_| {})
        .unwrap()
        .summary;
    println!(
        "face angle {:.3e} rad, gap {:.3e} m, in-plane {:.3e} m (radial {:.3e}, tangential \
         {:.3e}), push RMS {:?} N, hold RMS {:?} N, flush at {:?} s",
        s.face_angle_final_rad,
        s.face_gap_final_m,
        s.inplane_error_final_m,
        s.inplane_radial_final_m,
        s.inplane_tangential_final_m,
        s.force_y_push_rms_error_n,
        s.force_y_hold_rms_error_n,
        s.t_aligned_s
    );
    assert!(
        s.pass,
        "the example controller fails: {:?}",
        erector::report::criteria::failing(&s.criteria)
    );
}

/// No controller: `Simulation::new(b, None)` commands zero efforts, and the plant, traced,
/// still advances and writes a valid trace. Measured on paper.toml: the unheld arm falls;
/// q2_elbow passes 2 x its URDF speed limit (0.6 rad/s) at t = 0.043 s, having turned
/// 13.6 mrad (q1 6.4 mrad, q4 7.0 mrad), the segment 9.0 mm lower, and the health check
/// stops the run there as a runaway: 43 steps, 44 rows (t = 0 to 43 ms), not stable.
#[test]
fn the_plant_advances_without_a_controller() {
    let b = paper(&["sim.t_end_s=2.0"]);
    let dt = b.scenario.sim.dt_s;
    let sim = Simulation::new(b, None);
    let path = std::env::temp_dir().join(format!(
        "erector-own_controller-{}-trace.csv",
        std::process::id()
    ));
    let mut w = erector::trace::TraceWriter::create(&path, &sim.trace_schema()).unwrap();
    let s = run(sim, &mut w, |_| {}).unwrap().summary;
    let written = w.finish().unwrap();
    // the summary: not a pass, and (as measured) not stable: the falling arm's runaway,
    // well before the 2 s end (bound 0.1 s against the measured 0.043 s)
    assert!(!s.pass && !s.stable, "{:?}", s.stop_reason);
    let why = s.stop_reason.clone().unwrap_or_default();
    assert!(why.starts_with("runaway"), "{why}");
    assert!(s.steps as f64 * dt < 0.1, "stopped after {} steps", s.steps);
    // the trace reads back valid: one row per controller sample (the controller period is
    // the plant step), the stopping sample's included
    let t = erector::trace::Trace::read(&path).unwrap();
    assert_eq!((t.len(), written), (s.steps + 1, s.steps + 1));
    let times = t.times();
    assert_eq!(times[0], 0.0);
    assert!((times[s.steps] - s.steps as f64 * dt).abs() < 1e-9);
    // every commanded effort zero
    assert_eq!(t.cols.tau.len(), 7);
    for &c in &t.cols.tau {
        assert!(t.column_at(c).iter().all(|&x| x == 0.0), "{}", t.header[c]);
    }
    // no controller telemetry, no estimate (est_* pose, est_C_*, est_err_C_*: all NaN)
    assert!(t.schema.controller.is_empty() && t.cols.controller.is_empty());
    let est: Vec<usize> = (0..t.header.len())
        .filter(|&i| t.header[i].starts_with("est_"))
        .collect();
    assert_eq!(est.len(), 18);
    for &c in &est {
        assert!(t.column_at(c).iter().all(|x| x.is_nan()), "{}", t.header[c]);
    }
    // the segment moves under gravity: the locked q0 stays, some free joint turns by over
    // 5 mrad (q2: 13.6 measured) and the segment drops by over 4 mm (9.0 measured)
    let moved = |c: usize| {
        let q = t.column_at(c);
        (q[q.len() - 1] - q[0]).abs()
    };
    assert_eq!(moved(t.cols.q[0]), 0.0);
    let most = t.cols.q[1..].iter().map(|&c| moved(c)).fold(0.0, f64::max);
    assert!(most > 5e-3, "the largest joint motion is {most}");
    let z = t.column_at(t.cols.seg[2]);
    assert!(
        z[0] - z[z.len() - 1] > 4e-3,
        "segment z {} -> {}",
        z[0],
        z[z.len() - 1]
    );
    std::fs::remove_file(&path).unwrap();
}
