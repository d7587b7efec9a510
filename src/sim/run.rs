//! The loop, in its stages: plant step, sensor sample, controller update, apply command,
//! trace push; and its health checks (NaN/inf, runaway joint speed).
use super::Built;
use crate::control::{constraint_frame, Controller};
use crate::report::{passes, Metrics, Sample, Summary};
use crate::scenario::{scenario_hash, ContactMode};
use crate::sensor::{Encoders, FtSensor, Measurements};
use crate::trace::TraceWriter;
use crate::Real;
use nalgebra::{Point3, Rotation3, Vector3};

type V3 = Vector3<Real>;

/// Trace column names (units in the names).
pub fn trace_header(n_tips: usize) -> Vec<String> {
    let mut h: Vec<String> = vec!["t_s".into(), "mode".into()];
    let units = ["rad", "rad", "rad", "m", "rad", "rad", "rad"];
    for (k, u) in units.iter().enumerate() {
        h.push(format!("q{k}_{u}"));
    }
    for (k, u) in units.iter().enumerate() {
        h.push(format!("qd{k}_{u}_s"));
    }
    for k in 0..7 {
        h.push(format!("tau{k}_{}", if k == 3 { "n" } else { "nm" }));
    }
    for p in ["seg", "est"] {
        for a in ["x", "y", "z"] {
            h.push(format!("{p}_{a}_m"));
        }
        for a in ["x", "y", "z"] {
            h.push(format!("{p}_rot{a}_rad"));
        }
    }
    for a in ["fx_n", "fy_n", "fz_n", "tx_nm", "ty_nm", "tz_nm"] {
        h.push(format!("sensor_C_{a}"));
    }
    let mut src = vec!["ring".to_string()];
    src.extend((0..n_tips).map(|k| format!("tip{k}")));
    for s in &src {
        for a in ["fx_n", "fy_n", "fz_n", "px_m", "py_m", "pz_m", "pen_m"] {
            h.push(format!("{s}_{a}"));
        }
    }
    for k in 0..n_tips {
        h.push(format!("cyl{k}_stroke_m"));
        h.push(format!("cyl{k}_force_n"));
    }
    for a in ["x", "y", "z", "rx", "ry", "rz"] {
        h.push(format!("S_{a}"));
    }
    // the controller's resolved acceleration in C (m/s², rad/s²): its laws' output,
    // before the feedback linearization adds the model terms and -Jᵀ F
    for a in [
        "x_m_s2",
        "y_m_s2",
        "z_m_s2",
        "rx_rad_s2",
        "ry_rad_s2",
        "rz_rad_s2",
    ] {
        h.push(format!("a_C_{a}"));
    }
    for c in [
        "cond",
        "damped",
        "saturated",
        "ft_held",
        "face_angle_rad",
        "face_gap_m",
        "ft_fallback",
        "faults",
    ] {
        h.push(c.into());
    }
    h
}

/// Result of a run: its summary (also for divergence: `stable: false`).
pub struct RunResult {
    pub summary: Summary,
}

/// Face angle and gap of the segment's leading face against the ring face (truth).
pub fn face_metrics(b: &Built) -> (Real, Real) {
    let x_wt = b.env.segment_pose(&b.plant);
    let n_t = x_wt.rotation * V3::y();
    let x_wr = b.env.ring_pose(&b.plant);
    let n_r = x_wr.rotation * V3::y();
    let angle = n_t.dot(&n_r).clamp(-1.0, 1.0).acos();
    let p_r = x_wr.translation.vector;
    let s = &b.env.sector;
    let mut gap: Real = 0.0;
    for r in [s.r1, s.r2] {
        for th in [-s.phi / 2.0, s.phi / 2.0] {
            let c = x_wt
                .transform_point(&Point3::from(s.point(r, th, s.w / 2.0)))
                .coords;
            gap = gap.max(n_r.dot(&(c - p_r)).abs());
        }
    }
    (angle, gap)
}

/// The trace's `faults` column: which injected faults act at time `t`
/// ([`crate::scenario::fault_bits`]).
fn fault_bits(b: &Built, ft: &FtSensor, enc: &Encoders, meas: &Measurements, t: Real) -> u32 {
    use crate::scenario::fault_bits::*;
    let mut bits = 0;
    if ft.dropout_active(t) {
        bits |= FT_DROPOUT;
    }
    if meas.ft.saturated {
        bits |= FT_SATURATED;
    }
    if ft.bias_step_active(t) {
        bits |= FT_BIAS_STEP;
    }
    let n = b.env.acting.len();
    if (0..n).any(|a| b.env.tip_retreats(a, t)) {
        bits |= TIP_RETREAT;
    }
    if (0..n).any(|a| b.env.tip_stuck(a, t)) {
        bits |= TIP_STUCK;
    }
    if enc.glitch_active(t) {
        bits |= ENCODER_GLITCH;
    }
    bits
}

/// Runs the scenario to its end (or until it diverges), streaming the trace.
pub fn run(
    b: &mut Built,
    mut trace: Option<&mut TraceWriter>,
    mut progress: impl FnMut(Real),
) -> std::io::Result<RunResult> {
    let wall = std::time::Instant::now();
    let sc = b.scenario.clone();
    let dt = sc.sim.dt_s;
    let every = (1.0 / (sc.controller.rate_hz * dt)).round().max(1.0) as usize;
    let dt_ctrl = dt * every as Real;
    let n_steps = (sc.sim.t_end_s / dt).round() as usize;
    let mut ctrl = Controller::new(
        b.controller_model.clone(),
        &sc.controller,
        b.segment_frame,
        b.sensor_frame,
    );
    let mut ft = FtSensor::new(&sc.sensor, &sc.faults, sc.seed);
    let mut enc = Encoders::new(&sc.encoder, &sc.faults, sc.seed);
    let n_tips = b.env.acting.len();
    let mut meas = Measurements {
        t: 0.0,
        q: vec![0.0; 7],
        qd: vec![0.0; 7],
        ft: crate::sensor::FtReading {
            force_S: V3::zeros(),
            torque_S: V3::zeros(),
            valid: true,
            saturated: false,
        },
        tips_W: vec![V3::zeros(); n_tips],
    };
    let mut metrics = Metrics::default();
    let mut q = vec![0.0; 7];
    let mut qd = vec![0.0; 7];
    let mut row = Vec::with_capacity(256);
    let x_wt0 = b.env.segment_pose(&b.plant);
    let p_d = x_wt0.translation.vector;
    let mut stop: Option<String> = None;
    // the sensor's URDF link, looked up once (not per sample)
    let sensor_link = b.nominal.frames[b.sensor_frame].body_link(&b.nominal);
    let mut interrupted = false;
    let mut steps = 0;
    let mut tau = [0.0; 7];
    let mut est = (V3::zeros(), nalgebra::Matrix3::identity());
    for step in 0..=n_steps {
        let t = step as Real * dt;
        // sensor sample + controller update + trace, at the controller rate
        if step % every == 0 {
            b.plant.q_into(&mut q);
            b.plant.qd_into(&mut qd);
            let x_ws: nalgebra::Isometry3<Real> = b.plant.link_pose(sensor_link);
            let (f_w, t_w) = b.env.wrench_about(&x_ws.translation.vector);
            meas.t = t;
            enc.sample(t, &q, &qd, &mut meas.q, &mut meas.qd);
            meas.ft = ft.sample(t, &f_w, &t_w, &x_ws.rotation.to_rotation_matrix(), dt_ctrl);
            for (s, k) in b.env.acting.iter().enumerate() {
                meas.tips_W[s] = b.env.tip_position(&b.plant, *k);
            }
            let st = ctrl.update(&meas);
            tau = st.tau;
            est = (st.p_WT, st.R_WT);
            // metrics: the sensor reading in the true C frame (from the true tips)
            let x_wt = b.env.segment_pose(&b.plant);
            let (_, r_wc) = constraint_frame(&meas.tips_W, &x_wt.translation.vector);
            let f_s = meas.ft.force_S;
            let t_s = meas.ft.torque_S;
            let r_ws = x_ws.rotation.to_rotation_matrix();
            let fc = r_wc.transpose() * (r_ws * f_s);
            let tc = r_wc.transpose() * (r_ws * t_s);
            let tip_f = b.env.sources[1..]
                .iter()
                .map(|s| s.force_W.norm())
                .fold(0.0, Real::max);
            let ring_f = b.env.sources[0].force_W.norm();
            let (fa, fg) = face_metrics(b);
            metrics.push(&Sample {
                t,
                t_end: sc.sim.t_end_s,
                tip_force_n: tip_f,
                ring_force_n: ring_f,
                sensor_fy: if meas.ft.valid { fc.y } else { Real::NAN },
                sensor_tx: if meas.ft.valid { tc.x } else { 0.0 },
                s: &st.s,
                cond: st.cond,
                damped: st.damped,
                saturated: st.saturated,
                ft_held: st.ft_held,
                ft_fallback: st.ft_fallback,
                face_angle: fa,
            });
            if let Some(w) = trace.as_deref_mut() {
                row.clear();
                row.extend_from_slice(&q);
                row.extend_from_slice(&qd);
                row.extend_from_slice(&tau);
                let rv0 = x_wt0.rotation;
                for (p, r) in [
                    (x_wt.translation.vector, x_wt.rotation),
                    (
                        est.0,
                        nalgebra::UnitQuaternion::from_rotation_matrix(
                            &Rotation3::from_matrix_unchecked(est.1),
                        ),
                    ),
                ] {
                    row.extend_from_slice(p.as_slice());
                    row.extend_from_slice((r * rv0.inverse()).scaled_axis().as_slice());
                }
                row.extend_from_slice(&st.wrench_C);
                for s in &b.env.sources {
                    row.extend_from_slice(s.force_W.as_slice());
                    row.extend_from_slice(s.point_W.as_slice());
                    row.push(s.penetration_m);
                }
                for k in &b.env.acting {
                    let tip = &b.env.tips[*k];
                    row.push(b.env.tip_position(&b.plant, *k).y - tip.cylinder.p0_W.y);
                    row.push(tip.cylinder_force_n);
                }
                row.extend_from_slice(&st.s);
                row.extend_from_slice(&st.a_C);
                row.extend_from_slice(&[
                    st.cond,
                    st.damped as u8 as Real,
                    st.saturated as u8 as Real,
                    st.ft_held as u8 as Real,
                    fa,
                    fg,
                    st.ft_fallback as u8 as Real,
                    fault_bits(b, &ft, &enc, &meas, t) as Real,
                ]);
                let mode = if ring_f > 1.0 {
                    "ring"
                } else if tip_f > 1.0 {
                    "tips"
                } else {
                    "free"
                };
                w.row(t, mode, &row)?;
            }
            if step % (every * 100) == 0 {
                progress(t / sc.sim.t_end_s);
            }
        }
        if step == n_steps {
            break;
        }
        if step % every == 0 && super::interrupted() {
            interrupted = true;
            break;
        }
        // health: NaN/inf and runaway speeds stop the run
        if let Some(k) =
            (1..7).find(|&k| !q[k].is_finite() || !qd[k].is_finite() || !tau[k].is_finite())
        {
            stop = Some(format!(
                "non-finite state or torque at joint {} (t = {t:.3} s)",
                b.nominal.joints[k].name
            ));
            break;
        }
        if let Some(k) = (1..7).find(|&k| qd[k].abs() > sc.sim.max_joint_speed) {
            stop = Some(format!(
                "runaway: |q̇| of joint {} = {:.3} > sim.max_joint_speed = {} (t = {t:.3} s)",
                b.nominal.joints[k].name, qd[k], sc.sim.max_joint_speed
            ));
            break;
        }
        // apply command + plant step
        b.plant.set_torques(&tau);
        b.step_plant(t);
        steps += 1;
    }
    progress(1.0);
    let stable = stop.is_none();
    if interrupted {
        stop = Some(format!(
            "interrupted (Ctrl-C) at t = {:.3} s",
            steps as Real * dt
        ));
    }
    let (fa, fg) = face_metrics(b);
    let x_wt = b.env.segment_pose(&b.plant);
    let n_r = b.env.ring.face_normal_W();
    let inplane = |p: V3| {
        let e = p - p_d;
        (e - n_r * n_r.dot(&e)).norm()
    };
    let summary = Summary {
        scenario: sc.name.clone(),
        scenario_hash: scenario_hash(&sc),
        seed: sc.seed,
        contact: match sc.contact {
            ContactMode::Engine => "engine".into(),
            ContactMode::Analytic => "analytic".into(),
        },
        t_cylinder_contact_s: metrics.t_cyl,
        t_ring_contact_s: metrics.t_ring,
        force_y_mean_n: metrics.force_y_mean(),
        force_y_std_n: metrics.force_y_std(),
        force_y_final_n: metrics.force_y_final(),
        torque_x_peak_nm: metrics.torque_x_peak(),
        face_angle_final_rad: fa,
        face_gap_final_m: fg,
        inplane_error_final_m: inplane(x_wt.translation.vector),
        stable,
        pass: passes(stable, fa, fg) && !interrupted,
        steps,
        wall_s: wall.elapsed().as_secs_f64(),
        stop_reason: stop,
        t_end_s: sc.sim.t_end_s,
        selection_max_jump: metrics.s_jump,
        torque_x_peak_after_impact_nm: metrics.torque_x_peak_late(),
        torque_x_align_mean_nm: metrics.torque_x_align_mean(),
        t_aligned_s: metrics.t_aligned,
        cond_max: metrics.cond_max,
        damped_samples: metrics.damped,
        saturated_samples: metrics.saturated,
        ft_held_samples: metrics.ft_held,
        inplane_error_estimate_final_m: inplane(est.0),
        complete: !interrupted,
        t_ft_fallback_s: metrics.t_fallback,
    };
    Ok(RunResult { summary })
}
