//! The loop's stages on one run's state: sense (encoders, F/T, strokes read the truth),
//! control (one controller update), record (metrics and the trace row), health (the checks
//! that stop a diverging run), and the final state the summary judges.
use super::controller::{Controller, Diagnostics, Estimate};
use super::Built;
use crate::model::Iso;
use crate::report::sensing::SenseSample;
use crate::report::{Metrics, Sample};
use crate::scene::acting_constraint_frame;
use crate::sensor::{Encoders, FtSensor, Measurements, StrokeSensors};
use crate::trace::{Mode, Record, Sensing, Sink, SourceRecord, Status};
use crate::Real;
use nalgebra::{Rotation3, UnitQuaternion, Vector3};

type V3 = Vector3<Real>;

/// The state of one run's loop: sensors, controller, metrics and scratch, made once.
pub(super) struct Loop {
    pub(super) b: Built,
    /// The controller (None: the efforts set from outside, zero until set).
    pub(super) ctrl: Option<Box<dyn Controller>>,
    /// Its telemetry at the last update (the trace's controller group).
    pub(super) telemetry: Vec<Real>,
    /// Efforts given from outside for the current controller period
    /// ([`super::Simulation::advance_period`]), used while `external_on`; made once.
    pub(super) external: Vec<Real>,
    pub(super) external_on: bool,
    pub(super) ft: FtSensor,
    pub(super) enc: Encoders,
    pub(super) strokes: StrokeSensors,
    pub(super) meas: Measurements,
    pub(super) metrics: Metrics,
    /// True joint state, true strokes, commanded efforts.
    pub(super) q: Vec<Real>,
    pub(super) qd: Vec<Real>,
    pub(super) stroke_true: Vec<Real>,
    pub(super) tau: Vec<Real>,
    /// The sensor's URDF link (looked up once).
    pub(super) sensor_link: usize,
    pub(super) X_WT0: Iso,
    /// Scratch of the trace row.
    pub(super) sources: Vec<SourceRecord>,
    pub(super) cylinders: Vec<(Real, Real, Real)>,
    pub(super) tips_W: Vec<V3>,
    pub(super) acting_W: Vec<V3>,
    pub(super) stroke_err: Vec<Real>,
    /// Free joints (checked for health; locked ones do not move).
    pub(super) free: Vec<usize>,
    pub(super) dt_ctrl: Real,
    /// The F/T element's wrench (S, about S) summed over the engine steps since the last
    /// sample, and their count; used when the period holds more than one step.
    pub(super) ft_sum: (V3, V3, u32),
    pub(super) average_ft: bool,
}

impl Loop {
    pub(super) fn new(b: Built, ctrl: Option<Box<dyn Controller>>) -> Loop {
        let sc = &b.scenario;
        let every = samples_every(&b);
        let n_tel = ctrl.as_ref().map_or(0, |c| c.telemetry_names().len());
        let nq = b.nominal.nq();
        let n_tips = b.plant.truth().n_tips();
        let sensor_link = b.nominal.frames[b.sensor_frame].body_link(&b.nominal);
        let free = (0..nq).filter(|k| !b.locked.contains(k)).collect();
        Loop {
            ft: FtSensor::new(&sc.sensor, &sc.faults, sc.seed),
            enc: Encoders::new(&sc.encoder, &sc.faults, sc.seed, &b.locked),
            strokes: StrokeSensors::new(&sc.stroke, sc.seed),
            meas: Measurements::new(nq, n_tips),
            metrics: Metrics::default(),
            q: vec![0.0; nq],
            qd: vec![0.0; nq],
            stroke_true: vec![0.0; n_tips],
            tau: vec![0.0; nq],
            sensor_link,
            X_WT0: b.plant.truth().segment_pose(),
            sources: vec![SourceRecord::default(); 1 + n_tips],
            cylinders: vec![(0.0, 0.0, 0.0); n_tips],
            tips_W: vec![V3::zeros(); n_tips],
            acting_W: Vec::with_capacity(n_tips),
            stroke_err: vec![0.0; n_tips],
            free,
            dt_ctrl: sc.sim.dt_s * every as Real,
            ft_sum: (V3::zeros(), V3::zeros(), 0),
            average_ft: every > 1,
            ctrl,
            telemetry: vec![0.0; n_tel],
            external: vec![0.0; nq],
            external_on: false,
            b,
        }
    }

    /// After each engine step of a period of several: the F/T element's wrench of that step
    /// (at the flange: what the payload transmits about S; ideal: the contact wrench), in S.
    pub(super) fn accumulate_ft(&mut self) {
        if !self.average_ft {
            return;
        }
        let (f, t) = self.element_wrench().1;
        let s = &mut self.ft_sum;
        (s.0, s.1, s.2) = (s.0 + f, s.1 + t, s.2 + 1);
    }

    /// The sensor's pose and the wrench its element takes now, in S about S's origin.
    fn element_wrench(&self) -> (Iso, (V3, V3)) {
        let truth = self.b.plant.truth();
        let x_ws = truth.link_pose(self.sensor_link);
        let (f_w, t_w) = truth.flange_wrench_about(&x_ws.translation.vector);
        let r_sw = x_ws.rotation.to_rotation_matrix().inverse();
        (x_ws, (r_sw * f_w, r_sw * t_w))
    }

    /// Sense, as the hardware delivers at the sample `t`: the encoders (joint positions and
    /// the drives' velocities) and the stroke sensors latch the truth at `t`; the F/T sensor
    /// delivers the mean of its element's wrench over the engine steps of the period that
    /// ends at `t` (a boxcar anti-aliasing filter). Its acceleration part is then the
    /// payload's mean acceleration over the period, `(v_k - v_{k-1}) / T`: the finite
    /// difference of latched velocities the controller's compensation takes (issue 30: the
    /// last engine step's acceleration against it was 91 N RMS off at dt 0.25 ms, 1 kHz).
    /// The weight and the ω terms are averaged over the period's orientations (the
    /// compensation takes them at the sample's), and the range clips the mean, not each
    /// step.
    pub(super) fn sense(&mut self, t: Real) -> Iso {
        // the period's mean when steps were summed (the last of them is this state), else now
        let (sf, st, n) = self.ft_sum;
        let (x_ws, (f_s, t_s)) = if n > 0 {
            self.ft_sum = (V3::zeros(), V3::zeros(), 0);
            let x = self.b.plant.truth().link_pose(self.sensor_link);
            (x, (sf / n as Real, st / n as Real))
        } else {
            self.element_wrench()
        };
        let truth = self.b.plant.truth();
        truth.q_into(&mut self.q);
        truth.qd_into(&mut self.qd);
        for (a, s) in self.stroke_true.iter_mut().enumerate() {
            *s = truth.stroke(a);
        }
        let m = &mut self.meas;
        m.t = t;
        self.enc.sample(t, &self.q, &self.qd, &mut m.q, &mut m.qd);
        m.ft = self.ft.sample_S(t, &f_s, &t_s, self.dt_ctrl);
        self.strokes.sample(&self.stroke_true, &mut m.strokes);
        // the efforts delivered over the last step (the command, before the joints' friction)
        self.b.efforts.sample(&self.tau, &mut m.efforts);
        let c = &self.b.scenario.controller;
        if c.alignment_hz > 0.0 {
            (m.step_radial_m, m.step_roll_rad) = truth.alignment_step(c.alignment_resolution_m);
        }
        x_ws
    }

    /// Control, first half: one controller update (if there is a controller); its efforts
    /// become the command.
    pub(super) fn update_controller(&mut self) {
        if let Some(c) = &mut self.ctrl {
            c.update(&self.meas, &mut self.tau);
            c.telemetry(&mut self.telemetry);
        }
    }

    /// Control, second half: efforts set from outside for this sample replace the
    /// controller's (those are held, as a zero-order hold).
    pub(super) fn apply_external(&mut self) {
        if self.external_on {
            self.tau.copy_from_slice(&self.external);
        }
    }

    /// The controller's estimate and flags of its last update.
    pub(super) fn reported(&self) -> (Option<Estimate>, Diagnostics) {
        match &self.ctrl {
            Some(c) => (c.estimate().copied(), c.diagnostics()),
            None => (None, Diagnostics::default()),
        }
    }

    /// Record: the metrics' sample (the reading in the true C frame, from the true tips) and
    /// the trace row.
    pub(super) fn record(
        &mut self,
        t: Real,
        x_ws: &Iso,
        trace: &mut dyn Sink,
    ) -> crate::error::Result<()> {
        let (est, diag) = self.reported();
        let truth = self.b.plant.truth();
        let t_end = self.b.scenario.sim.t_end_s;
        let x_wt = truth.segment_pose();
        for (a, p) in self.tips_W.iter_mut().enumerate() {
            *p = truth.tip_position(a);
        }
        // the tips that act by eq. (7)-(8) on the true pose, as the controller's rule
        let (_, r_wc) = acting_constraint_frame(
            &truth.layout().reach,
            &self.tips_W,
            &x_wt.translation.vector,
            &x_wt.rotation.to_rotation_matrix().into_inner(),
            &mut self.acting_W,
        );
        // the reading the controller uses (compensated for the flange sensor), in S; the
        // raw reading for a controller that reports no compensation
        let ft = &self.meas.ft;
        let w = match &est {
            Some(e) => e.comp_S,
            None => {
                let (f, t) = (&ft.force_S, &ft.torque_S);
                [f.x, f.y, f.z, t.x, t.y, t.z]
            }
        };
        let r_ws = x_ws.rotation.to_rotation_matrix();
        let fc = r_wc.transpose() * (r_ws * V3::new(w[0], w[1], w[2]));
        let tc = r_wc.transpose() * (r_ws * V3::new(w[3], w[4], w[5]));
        let tip_f = (0..truth.n_tips())
            .map(|a| truth.tip(a).force_W.norm())
            .fold(0.0, Real::max);
        let ring_f = truth.ring().force_W.norm();
        let (fa, fg) = truth.face_metrics();
        self.metrics.push(&Sample {
            t,
            t_end,
            tip_force_n: tip_f,
            ring_force_n: ring_f,
            sensor_fy: if ft.valid { fc.y } else { Real::NAN },
            sensor_tx: if ft.valid { tc.x } else { 0.0 },
            s: &diag.s,
            cond: diag.cond,
            damped: diag.damped,
            saturated: diag.saturated,
            ft_held: diag.ft_held,
            ft_fallback: diag.ft_fallback,
            face_angle: fa,
            speed_ratio: self.speed_ratio(),
            face_gap: fg,
            f_d: self.b.scenario.controller.f_d_n,
        });
        let in_contact = tip_f > 1.0 || ring_f > 1.0;
        let judging = self.metrics.force_window(t);
        if !in_contact && !judging && !trace.wants_rows() {
            // sensing beside truth is for the contact statistics, the force-tracking
            // criteria and the trace
            return Ok(());
        }
        let q_est = est.as_ref().map(|e| {
            UnitQuaternion::from_rotation_matrix(&Rotation3::from_matrix_unchecked(e.R_WT))
        });
        let sensing = sensing_beside_truth(est.as_ref(), &truth, &x_wt, q_est.as_ref(), &r_wc);
        if judging {
            let f_d = self.b.scenario.controller.f_d_n;
            self.metrics.push_force_tracking(t, sensing.true_C[1], f_d);
        }
        if in_contact {
            for (a, e) in self.stroke_err.iter_mut().enumerate() {
                *e = self.meas.strokes[a] - truth.stroke(a);
            }
            self.metrics.sensing.push(&SenseSample {
                wrench_err_C: &sensing.sense_err_C,
                true_fy: sensing.true_C[1],
                pose_err_C: &sensing.pose_err_C,
                stroke_err: &self.stroke_err,
                est_err_C: &sensing.est_err_C,
                t,
            });
        }
        if !trace.wants_rows() {
            return Ok(());
        }
        let row = Row {
            est: est.as_ref().zip(q_est.as_ref()),
            diag: &diag,
            sensing,
            faces: (fa, fg),
            forces: (ring_f, tip_f),
        };
        self.write_row(trace, t, &x_wt, row)
    }

    /// The trace row of the sample.
    fn write_row(
        &mut self,
        w: &mut dyn Sink,
        t: Real,
        x_wt: &Iso,
        row: Row,
    ) -> crate::error::Result<()> {
        let Row {
            est,
            diag,
            sensing,
            faces: (fa, fg),
            forces: (ring_f, tip_f),
        } = row;
        let truth = self.b.plant.truth();
        for (r, s) in self.sources.iter_mut().zip(truth.sources()) {
            *r = SourceRecord {
                force_W: s.force_W.into(),
                point_W: s.point_W.into(),
                penetration_m: s.penetration_m,
            };
        }
        for (a, c) in self.cylinders.iter_mut().enumerate() {
            *c = (
                truth.stroke(a),
                truth.cylinder_force(a),
                self.meas.strokes[a],
            );
        }
        let rv0 = self.X_WT0.rotation;
        let pose6 = |p: &V3, r: &UnitQuaternion<Real>| {
            let rv = (r * rv0.inverse()).scaled_axis();
            [p.x, p.y, p.z, rv.x, rv.y, rv.z]
        };
        let status = Status {
            cond: diag.cond,
            damped: diag.damped,
            saturated: diag.saturated,
            ft_held: diag.ft_held,
            face_angle_rad: fa,
            face_gap_m: fg,
            ft_fallback: diag.ft_fallback,
            faults: self.fault_bits(t),
        };
        let none = [Real::NAN; 6];
        w.row(&Record {
            t,
            mode: Mode::of(ring_f, tip_f),
            q: &self.q,
            qd: &self.qd,
            tau: &self.tau,
            seg: pose6(&x_wt.translation.vector, &x_wt.rotation),
            est: est.map_or(none, |(e, q)| pose6(&e.p_WT, q)),
            sensor_C: est.map_or(none, |(e, _)| e.wrench_C),
            sensing,
            sources: &self.sources,
            cylinders: &self.cylinders,
            controller: &self.telemetry,
            status,
        })
    }
}

/// Plant steps per controller sample.
pub(super) fn samples_every(b: &Built) -> usize {
    let s = &b.scenario;
    (1.0 / (s.controller.rate_hz * s.sim.dt_s)).round().max(1.0) as usize
}

/// What a trace row takes besides the loop's own state.
struct Row<'a> {
    est: Option<(&'a Estimate, &'a UnitQuaternion<Real>)>,
    diag: &'a Diagnostics,
    sensing: Sensing,
    /// Face angle and gap; ring and largest tip force.
    faces: (Real, Real),
    forces: (Real, Real),
}

/// Sensing beside truth (issue 15): the true contact wrench the way the controller uses its
/// reading (in its C, about its control point), the reading's error, and the estimated
/// segment pose's error along C. A controller without an estimate: the true wrench in the
/// true C (`r_wc`) about T, the errors NaN.
pub(super) fn sensing_beside_truth(
    est: Option<&Estimate>,
    truth: &crate::plant::Truth,
    x_wt: &Iso,
    q_est: Option<&UnitQuaternion<Real>>,
    r_wc: &nalgebra::Matrix3<Real>,
) -> Sensing {
    let (Some(st), Some(q_est)) = (est, q_est) else {
        let rc = r_wc.transpose();
        let (f, t) = truth.wrench_about(&x_wt.translation.vector);
        let (f, t) = (rc * f, rc * t);
        let none = [Real::NAN; 6];
        return Sensing {
            raw_S: none,
            true_C: [f.x, f.y, f.z, t.x, t.y, t.z],
            sense_err_C: none,
            pose_err_C: none,
            est_C: none,
            est_err_C: none,
        };
    };
    let rc = st.R_WC.transpose();
    let (f, t) = truth.wrench_about(&st.p_WF);
    let (f, t) = (rc * f, rc * t);
    let true_C = [f.x, f.y, f.z, t.x, t.y, t.z];
    let sense_err_C = std::array::from_fn(|k| st.wrench_C[k] - true_C[k]);
    let dp = rc * (st.p_WT - x_wt.translation.vector);
    let dr = rc * (q_est * x_wt.rotation.inverse()).scaled_axis();
    Sensing {
        raw_S: st.raw_S,
        true_C,
        sense_err_C,
        pose_err_C: [dp.x, dp.y, dp.z, dr.x, dr.y, dr.z],
        est_C: st.est_C,
        est_err_C: std::array::from_fn(|k| st.est_C[k] - true_C[k]),
    }
}
