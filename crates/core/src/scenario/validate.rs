//! Scenario validation: values that must be positive, bounded, ordered or finite, and the
//! controller gains' discrete-loop stability.
use super::load::{err, ScenarioError};
use super::Scenario;
use std::path::Path;

/// Checks values that must be positive, ordered or finite.
pub fn validate(sc: &Scenario, file: &Path) -> Result<(), ScenarioError> {
    validate_ranges(sc, file)?;
    validate_geometry(sc, file)?;
    let e = |k: &str, v: f64, want: &str| Err(err(file, format!("{k} = {v}: must be {want}")));
    let c = &sc.controller;
    let sn = &sc.sensor;
    if sn.model == super::SensorModel::Flange && sn.tare && sn.tare_duration_s < 1.0 / c.rate_hz {
        return e(
            "sensor.tare_duration_s",
            sn.tare_duration_s,
            &format!(
                ">= one controller period (1 / controller.rate_hz = {})",
                1.0 / c.rate_hz
            ),
        );
    }
    if !(c.dob_hz.is_finite() && c.dob_hz >= 0.0 && c.dob_hz <= c.rate_hz / 20.0) {
        return e(
            "controller.dob_hz",
            c.dob_hz,
            &format!(
                "in [0, controller.rate_hz / 20 = {}] (an observer must be slower than the loop)",
                c.rate_hz / 20.0
            ),
        );
    }
    validate_gains(sc, file)?;
    validate_sensing_and_faults(sc, file)?;
    validate_sensorless(sc, file)?;
    super::ring_build::validate(sc, file)?;
    let ratio = 1.0 / (sc.controller.rate_hz * sc.sim.dt_s);
    if ratio < 0.999 || (ratio - ratio.round()).abs() > 1e-6 {
        return Err(err(
            file,
            format!(
                "controller.rate_hz = {}: the controller period must be a whole multiple of sim.dt_s = {}",
                sc.controller.rate_hz, sc.sim.dt_s
            ),
        ));
    }
    // every numeric key within its stated range, the run's steps bounded (issue 31)
    super::bounds::check(sc, file)
}

/// Values that must be positive and finite, or within a physical range.
fn validate_ranges(sc: &Scenario, file: &Path) -> Result<(), ScenarioError> {
    let e = |k: &str, v: f64, want: &str| Err(err(file, format!("{k} = {v}: must be {want}")));
    // r2_m follows from it: a bad thickness is named as itself
    if let Some(th) = sc.segment.thickness_m {
        if !(th.is_finite() && th > 0.0 && th <= 100.0) {
            return e("segment.thickness_m", th, "finite, > 0 and <= 100");
        }
    }
    let positive: [(&str, f64); 23] = [
        ("sim.max_contact_force_n", sc.sim.max_contact_force_n),
        ("sim.contact_damping_ratio", sc.sim.contact_damping_ratio),
        (
            "sim.dynamic_contact_natural_frequency_hz",
            sc.sim.dynamic_contact_natural_frequency_hz,
        ),
        (
            "sim.dynamic_contact_damping_ratio",
            sc.sim.dynamic_contact_damping_ratio,
        ),
        ("sim.allowed_penetration_m", sc.sim.allowed_penetration_m),
        (
            "sim.contact_recycle_distance_m",
            sc.sim.contact_recycle_distance_m,
        ),
        ("sim.dt_s", sc.sim.dt_s),
        ("sim.t_end_s", sc.sim.t_end_s),
        ("sim.max_joint_speed", sc.sim.max_joint_speed),
        ("sim.speed_limit_factor", sc.sim.speed_limit_factor),
        (
            "sim.contact_natural_frequency_hz",
            sc.sim.contact_natural_frequency_hz,
        ),
        ("segment.r1_m", sc.segment.r1_m),
        ("segment.w_m", sc.segment.w_m),
        ("segment.mass_kg", sc.segment.mass_kg),
        ("ring.width_m", sc.ring.width_m),
        ("cylinders.tip_radius_m", sc.cylinders.tip_radius_m),
        ("cylinders.tip_mass_kg", sc.cylinders.tip_mass_kg),
        ("cylinders.force_limit_n", sc.cylinders.force_limit_n),
        ("cylinders.stiffness_n_m", sc.cylinders.stiffness_n_m),
        ("cylinders.stroke_m", sc.cylinders.stroke_m),
        ("controller.rate_hz", sc.controller.rate_hz),
        ("analytic.ring.ke_n_m", sc.analytic.ring.ke_n_m),
        ("analytic.tips.ke_n_m", sc.analytic.tips.ke_n_m),
    ];
    for (k, v) in positive {
        if !(v.is_finite() && v > 0.0) {
            return e(k, v, "finite and > 0");
        }
    }
    // physical ranges: beyond them the geometry degenerates in floating point (found by
    // tests/fuzz_inputs.rs: w_m = 1e308 made an empty convex hull)
    let bounded: [(&str, f64, f64); 16] = [
        (
            "sim.allowed_penetration_m",
            sc.sim.allowed_penetration_m,
            0.1,
        ),
        (
            "sim.contact_recycle_distance_m",
            sc.sim.contact_recycle_distance_m,
            1.0,
        ),
        (
            "sim.dynamic_contact_natural_frequency_hz",
            sc.sim.dynamic_contact_natural_frequency_hz,
            1e5,
        ),
        ("segment.r1_m", sc.segment.r1_m, 100.0),
        ("segment.r2_m", sc.segment.r2_m, 100.0),
        ("segment.w_m", sc.segment.w_m, 100.0),
        ("segment.mass_kg", sc.segment.mass_kg, 1e6),
        ("ring.width_m", sc.ring.width_m, 100.0),
        ("ring.joint_gap_m", sc.ring.joint_gap_m, 1.0),
        ("cylinders.tip_radius_m", sc.cylinders.tip_radius_m, 1.0),
        ("cylinders.tip_mass_kg", sc.cylinders.tip_mass_kg, 1e5),
        ("cylinders.start_gap_m", sc.cylinders.start_gap_m, 100.0),
        ("cylinders.stroke_m", sc.cylinders.stroke_m, 100.0),
        (
            "cylinders.reach_margin_m",
            sc.cylinders.reach_margin_m,
            10.0,
        ),
        ("sim.t_end_s", sc.sim.t_end_s, 1e6),
        ("sim.dt_s", sc.sim.dt_s, 1.0),
    ];
    for (k, v, hi) in bounded {
        if !(v.abs() <= hi) {
            return e(k, v, &format!("within ±{hi}"));
        }
    }
    // relative bounds of the controller's model error (paper §3.7): a factor 1 ± bound must
    // stay positive, or a mass or a length of the model turns zero or negative
    let me = &sc.model_error.spec;
    for (k, v) in [
        ("model_error.mass", me.mass),
        ("model_error.inertia", me.inertia),
        ("model_error.length", me.length),
    ] {
        if !(v.is_finite() && (0.0..1.0).contains(&v)) {
            return e(k, v, "in [0, 1) (a relative bound: the factors are 1 ± it)");
        }
    }
    Ok(())
}

/// The segment's and the ring's geometry: ordered radii, an arc, pieces, ring segments.
fn validate_geometry(sc: &Scenario, file: &Path) -> Result<(), ScenarioError> {
    let e = |k: &str, v: f64, want: &str| Err(err(file, format!("{k} = {v}: must be {want}")));
    if sc.segment.pieces > 1000 {
        return Err(err(
            file,
            format!("segment.pieces = {}: must be <= 1000", sc.segment.pieces),
        ));
    }
    if !(sc.segment.r2_m.is_finite() && sc.segment.r2_m > sc.segment.r1_m) {
        return e(
            "segment.r2_m",
            sc.segment.r2_m,
            &format!("> segment.r1_m ({})", sc.segment.r1_m),
        );
    }
    if !(sc.segment.phi_deg > 0.0 && sc.segment.phi_deg < 360.0) {
        return e("segment.phi_deg", sc.segment.phi_deg, "in (0, 360)");
    }
    if sc.segment.pieces == 0 {
        return Err(err(file, "segment.pieces = 0: must be >= 1"));
    }
    // the ring: 1 to 64 segments (real rings have 5-10), each a sector of positive arc
    let n = sc.ring.segments;
    if !(1..=64).contains(&n) {
        return Err(err(file, format!("ring.segments = {n}: must be in 1..=64")));
    }
    let r_mean = (sc.segment.r1_m + sc.segment.r2_m) / 2.0;
    let pitch_arc = std::f64::consts::TAU / n as f64 * r_mean;
    if !(sc.ring.joint_gap_m >= 0.0 && sc.ring.joint_gap_m < 0.5 * pitch_arc) {
        return e(
            "ring.joint_gap_m",
            sc.ring.joint_gap_m,
            &format!(
                "in [0, {:.4}) (half a ring segment's arc at the mean radius, {} segments)",
                0.5 * pitch_arc,
                n
            ),
        );
    }
    Ok(())
}

/// The second-order loops `ẍ = -d ẋ - p x` of the laws, closed once per controller period
/// `T` by the semi-implicit step: stable iff `p > 0` (`p >= 0` for an impedance, which may
/// be a pure damper), `0 < d T < 2` and `p T² + 2 d T < 4` (Jury's test on the step's
/// matrix; trace `2 - pT² - dT`, determinant `1 - dT`). Impedances are checked per unit
/// mass (`d/M`, `p/M`).
fn validate_gains(sc: &Scenario, file: &Path) -> Result<(), ScenarioError> {
    let c = &sc.controller;
    let t = 1.0 / c.rate_hz;
    let (g, f, i) = (&c.position, &c.force, &c.impedance);
    let loops: [(&str, f64, f64, f64, bool); 5] = [
        ("position.p_l/d_l", g.p_l, g.d_l, 1.0, false),
        ("position.p_o/d_o", g.p_o, g.d_o, 1.0, false),
        ("force.p_fp/d_f", f.p_fp, f.d_f, 1.0, false),
        ("impedance.p_li/d_li/m_li", i.p_li, i.d_li, i.m_li, true),
        ("impedance.p_oi/d_oi/m_oi", i.p_oi, i.d_oi, i.m_oi, true),
    ];
    for (k, p, d, m, may_be_zero) in loops {
        if !(p.is_finite() && d.is_finite() && m.is_finite()) || m <= 0.0 {
            return Err(err(
                file,
                format!("controller.{k} = {p}/{d}/{m}: gains must be finite, masses > 0"),
            ));
        }
        let (p, d) = (p / m, d / m);
        let ok = (if may_be_zero { p >= 0.0 } else { p > 0.0 })
            && d * t > 0.0
            && d * t < 2.0
            && p * t * t + 2.0 * d * t < 4.0;
        if !ok {
            return Err(err(
                file,
                format!(
                    "controller.{k}: p = {p}, d = {d} (per unit mass) make the loop unstable at T = {t} s: needs p {} 0, 0 < d·T < 2 and p·T² + 2·d·T < 4",
                    if may_be_zero { ">=" } else { ">" }
                ),
            ));
        }
    }
    // the force law's outer PI (eq. 23) acts through the unknown contact stiffness: only
    // its sign can be checked
    for (k, v) in [("force.p_f", f.p_f), ("force.p_i", f.p_i)] {
        if !(v.is_finite() && v >= 0.0) {
            return Err(err(file, format!("controller.{k} = {v}: must be >= 0")));
        }
    }
    Ok(())
}

fn validate_sensing_and_faults(sc: &Scenario, file: &Path) -> Result<(), ScenarioError> {
    let e = |k: &str, v: f64, want: &str| Err(err(file, format!("{k} = {v}: must be {want}")));
    let (s, en, c, f) = (&sc.sensor, &sc.encoder, &sc.controller, &sc.faults);
    let nonneg: [(&str, f64); 17] = [
        ("sensor.tare_start_s", s.tare_start_s),
        ("sensor.noise_force_n", s.noise_force_n),
        ("sensor.noise_torque_nm", s.noise_torque_nm),
        ("sensor.lowpass_hz", s.lowpass_hz),
        ("sensor.range_force_n", s.range_force_n),
        ("sensor.range_torque_nm", s.range_torque_nm),
        ("encoder.quantization", en.quantization),
        ("encoder.noise_q", en.noise_q),
        ("encoder.noise_qd", en.noise_qd),
        ("stroke.quantization_m", sc.stroke.quantization_m),
        ("stroke.noise_m", sc.stroke.noise_m),
        ("controller.ft_fallback_ramp_s", c.ft_fallback_ramp_s),
        ("faults.ft_dropout.start_s", f.ft_dropout.start_s),
        ("faults.ft_bias_step.t_s", f.ft_bias_step.t_s),
        ("faults.tip_retreat.t_s", f.tip_retreat.t_s),
        ("faults.tip_stuck.t_s", f.tip_stuck.t_s),
        ("faults.encoder_glitch.start_s", f.encoder_glitch.start_s),
    ];
    for (k, v) in nonneg {
        if !(v.is_finite() && v >= 0.0) {
            return e(k, v, "finite and >= 0");
        }
    }
    let positive: [(&str, f64); 8] = [
        ("sensor.tare_duration_s", s.tare_duration_s),
        ("sensor.drift_time_s", s.drift_time_s),
        ("controller.ft_timeout_s", c.ft_timeout_s),
        ("controller.contact_loss_s", c.contact_loss_s),
        ("controller.release_ramp_s", c.release_ramp_s),
        ("faults.ft_dropout.duration_s", f.ft_dropout.duration_s),
        ("faults.tip_retreat.speed_m_s", f.tip_retreat.speed_m_s),
        (
            "faults.encoder_glitch.duration_s",
            f.encoder_glitch.duration_s,
        ),
    ];
    for (k, v) in positive {
        if !(v.is_finite() && v > 0.0) {
            return e(k, v, "finite and > 0");
        }
    }
    if !(0.0..=1.0).contains(&s.dropout_probability) {
        return e(
            "sensor.dropout_probability",
            s.dropout_probability,
            "in [0, 1]",
        );
    }
    let finite3 = [
        ("sensor.bias_force_n", s.bias_force_n),
        ("sensor.bias_torque_nm", s.bias_torque_nm),
        ("sensor.drift_force_n", s.drift_force_n),
        ("sensor.drift_torque_nm", s.drift_torque_nm),
        ("faults.ft_bias_step.force_n", f.ft_bias_step.force_n),
        ("faults.ft_bias_step.torque_nm", f.ft_bias_step.torque_nm),
    ];
    for (k, v) in finite3 {
        if let Some(x) = v.iter().find(|x| !x.is_finite()) {
            return e(k, *x, "finite");
        }
    }
    if !sc.stroke.bias_m.is_finite() {
        return e("stroke.bias_m", sc.stroke.bias_m, "finite");
    }
    if !f.encoder_glitch.offset.is_finite() {
        return e(
            "faults.encoder_glitch.offset",
            f.encoder_glitch.offset,
            "finite",
        );
    }
    if !(1..=6).contains(&f.encoder_glitch.joint) {
        return Err(err(
            file,
            format!(
                "faults.encoder_glitch.joint = {}: must be 1..6 (q0 is locked, its encoder unused)",
                f.encoder_glitch.joint
            ),
        ));
    }
    Ok(())
}

/// The effort measurement, the friction and the momentum observer (issue 16).
fn validate_sensorless(sc: &Scenario, file: &Path) -> Result<(), ScenarioError> {
    let (a, o) = (&sc.actuators, &sc.controller.observer);
    let nonneg = [
        ("actuators.effort_noise", a.effort_noise),
        ("actuators.effort_resolution", a.effort_resolution),
        ("actuators.effort_offset", a.effort_offset),
        ("actuators.coulomb", a.coulomb),
        ("actuators.coulomb_model_error", a.coulomb_model_error),
        ("actuators.viscous_error", a.viscous_error),
        ("controller.observer.tare_start_s", o.tare_start_s),
        ("controller.observer.tare_duration_s", o.tare_duration_s),
        ("controller.observer.damping_lambda", o.damping_lambda),
    ];
    for (k, v) in nonneg {
        if !(v.is_finite() && v >= 0.0) {
            return Err(err(file, format!("{k} = {v}: must be >= 0")));
        }
    }
    if !(a.coulomb_velocity.is_finite() && a.coulomb_velocity > 0.0) {
        let v = a.coulomb_velocity;
        return Err(err(
            file,
            format!("actuators.coulomb_velocity = {v}: must be > 0"),
        ));
    }
    if a.viscous_error >= 1.0 || a.coulomb_model_error >= 1.0 {
        return Err(err(
            file,
            "actuators.viscous_error and coulomb_model_error must be < 1 (a fraction)",
        ));
    }
    // the observer is a first-order filter integrated at the controller rate: K_O dt < 1
    let k = o.gain_rad_s;
    if !(k.is_finite() && k > 0.0 && k < 0.5 * sc.controller.rate_hz) {
        return Err(err(
            file,
            format!(
                "controller.observer.gain_rad_s = {k}: must be > 0 and below half the controller rate ({} /s)",
                sc.controller.rate_hz
            ),
        ));
    }
    Ok(())
}
