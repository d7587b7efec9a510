//! Payload compensation of a flange F/T reading (issue 15): the controller subtracts what its
//! own model says the payload below the sensor transmits (its weight and, optionally, its
//! inertial wrench from the estimated motion), and a tare offset, as practised with real
//! F/T sensors. The model is the controller's: as wrong as the rest of it (paper §3.7).
use crate::dynamics::payload::transmitted_wrench;
use crate::model::Body;
use crate::Real;
use nalgebra::{Matrix3, Vector3, Vector6};

type V3 = Vector3<Real>;

/// The compensation's settings, from the scenario's `[sensor]`.
#[derive(Debug, Clone, PartialEq)]
pub struct PayloadSetup {
    /// The payload as the controller's model has it (mass properties in S).
    pub payload: Body,
    pub gravity_W: V3,
    pub inertia: bool,
    /// The tare window `[start, end)` (s), if any.
    pub tare: Option<(Real, Real)>,
    /// Identify the payload's mass in the tare window from the weight it reads (`|f| / |g|`;
    /// needs the sensor's offset small against the weight and the payload at rest), and
    /// scale the model's mass and inertia to it.
    pub identify_mass: bool,
    /// The sensor's own first-order low-pass (Hz; 0 = off), applied to the model's wrench
    /// too: the reading's weight and inertial parts went through it, so the model's must.
    pub lowpass_hz: Real,
}

/// The compensation's state: the estimated payload motion and the tare.
#[derive(Debug, Clone)]
pub struct PayloadCompensation {
    setup: PayloadSetup,
    dt: Real,
    prev: Option<(V3, V3)>,
    /// Sums of the raw reading and of the model's payload wrench over the tare window, and
    /// their count; the offset once it ended.
    sum_raw: Vector6<Real>,
    sum_model: Vector6<Real>,
    tare_n: u64,
    /// The identified mass over the model's (1 without identification).
    mass_scale: Real,
    offset: Option<Vector6<Real>>,
    /// The last compensated reading (what a held reading keeps).
    last: Vector6<Real>,
    /// The low-passed model wrench.
    filt: Option<Vector6<Real>>,
}

/// The controller's estimate of where the sensor is and how the segment moves.
pub struct Motion<'a> {
    pub p_S: &'a V3,
    pub R_WS: &'a Matrix3<Real>,
    /// The control point F and its twist `[v_F; ω]` (W).
    pub p_F: &'a V3,
    pub twist_F: &'a Vector6<Real>,
}

impl PayloadCompensation {
    pub fn new(setup: PayloadSetup, dt: Real) -> Self {
        PayloadCompensation {
            setup,
            dt,
            prev: None,
            sum_raw: Vector6::zeros(),
            sum_model: Vector6::zeros(),
            tare_n: 0,
            mass_scale: 1.0,
            offset: None,
            last: Vector6::zeros(),
            filt: None,
        }
    }

    /// The compensated reading `raw − model − offset` at time `t`, with `model` the wrench
    /// the payload model transmits to the sensor (in S `[f; τ]` about S). A `held` reading
    /// (the supervisor's last good one) keeps the last compensated value: compensating a
    /// stale reading with the present motion fed the payload's inertia back unopposed.
    pub fn compensate(
        &mut self,
        t: Real,
        raw: &Vector6<Real>,
        held: bool,
        x: &Motion,
    ) -> Vector6<Real> {
        let p = &self.setup.payload;
        let c_W = x.p_S + x.R_WS * p.com;
        let w = x.twist_F.fixed_rows::<3>(3).into_owned();
        let v_c = x.twist_F.fixed_rows::<3>(0) + w.cross(&(c_W - x.p_F));
        let (mut a, mut alpha) = (V3::zeros(), V3::zeros());
        if let Some((pv, pw)) = self.prev {
            a = (v_c - pv) / self.dt;
            alpha = (w - pw) / self.dt;
        }
        self.prev = Some((v_c, w));
        // without inertial compensation the motion is left out altogether (weight only)
        let omega = if self.setup.inertia { w } else { V3::zeros() };
        if !self.setup.inertia {
            (a, alpha) = (V3::zeros(), V3::zeros());
        }
        // the wrench at the model's own mass: it is linear in mass and inertia together, so
        // the identified mass scales it after the filter (filter state and tare sums alike)
        let i_w = x.R_WS * p.inertia * x.R_WS.transpose();
        let (f_p, t_p) = transmitted_wrench(
            p.mass,
            &c_W,
            x.p_S,
            &i_w,
            &a,
            &alpha,
            &omega,
            &self.setup.gravity_W,
        );
        let rt = x.R_WS.transpose();
        let (f_S, t_S) = (rt * f_p, rt * t_p);
        let mut unit = Vector6::new(f_S.x, f_S.y, f_S.z, t_S.x, t_S.y, t_S.z);
        if self.setup.lowpass_hz > 0.0 {
            // the sensor's discretisation (sensor/ft.rs), started on the first value
            let k = 1.0 - (-std::f64::consts::TAU * self.setup.lowpass_hz * self.dt).exp();
            let y = self.filt.get_or_insert(unit);
            *y += (unit - *y) * k;
            unit = *y;
        }
        if held {
            return self.last;
        }
        if let Some((t0, t1)) = self.setup.tare {
            if t >= t0 && t < t1 {
                self.sum_raw += raw;
                self.sum_model += unit;
                self.tare_n += 1;
            } else if t >= t1 && self.offset.is_none() && self.tare_n > 0 {
                let n = self.tare_n as Real;
                let (raw_m, model_m) = (self.sum_raw / n, self.sum_model / n);
                if self.setup.identify_mass {
                    let w = raw_m.fixed_rows::<3>(0).norm() / self.setup.gravity_W.norm();
                    // a reading 20% off the model's weight is no payload at rest (a contact
                    // or a swing in the window): the model's mass is kept
                    if (w / p.mass - 1.0).abs() <= 0.2 {
                        self.mass_scale = w / p.mass;
                    }
                }
                self.offset = Some(raw_m - model_m * self.mass_scale);
            }
        }
        let model = unit * self.mass_scale;
        self.last = match (self.setup.tare, self.offset) {
            // until the tare has zeroed it the reading is not used (reads zero): the model's
            // payload error would act on the arm as a phantom contact (829 N at seed 1)
            (Some(_), None) => Vector6::zeros(),
            (_, offset) => raw - model - offset.unwrap_or_else(Vector6::zeros),
        };
        self.last
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn setup(tare: Option<(Real, Real)>) -> PayloadSetup {
        PayloadSetup {
            payload: Body {
                name: "p".into(),
                mass: 100.0,
                com: V3::new(0.5, 0.0, 0.0),
                inertia: Matrix3::identity() * 2.0,
            },
            gravity_W: V3::new(0.0, 0.0, -9.81),
            inertia: true,
            tare,
            identify_mass: false,
            lowpass_hz: 0.0,
        }
    }

    /// At rest with S = W, a reading of exactly the payload's weight (981 N down, its
    /// moment 0.5 m × 981 N about S.y) compensates to zero; the tare then removes a
    /// constant offset and nothing else. A compensation that left the weight in, or took
    /// the COM on the wrong side, would read 981 N or 981 N m.
    #[test]
    fn a_hanging_payload_compensates_to_zero_and_the_tare_removes_an_offset() {
        let (p_S, R, p_F, tw) = (
            V3::zeros(),
            Matrix3::identity(),
            V3::zeros(),
            Vector6::zeros(),
        );
        let x = Motion {
            p_S: &p_S,
            R_WS: &R,
            p_F: &p_F,
            twist_F: &tw,
        };
        let weight = Vector6::new(0.0, 0.0, -981.0, 0.0, 490.5, 0.0);
        let mut c = PayloadCompensation::new(setup(None), 1e-3);
        assert!(c.compensate(0.0, &weight, false, &x).norm() < 1e-9);
        let offset = Vector6::new(3.0, -2.0, 1.0, 0.5, 0.0, -0.5);
        let mut c = PayloadCompensation::new(setup(Some((0.0, 0.01))), 1e-3);
        for k in 0..10 {
            let r = c.compensate(k as Real * 1e-3, &(weight + offset), false, &x);
            assert!(
                r.norm() == 0.0,
                "before the tare ends the reading is not used"
            );
        }
        let r = c.compensate(0.01, &(weight + offset), false, &x);
        assert!(r.norm() < 1e-9, "after the tare: {r}");
    }
}
