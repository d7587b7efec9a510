//! The hybrid controller behind the loop's [`Controller`] seam (issue 29), and what a built
//! run tells it at build time (its frames, the locked joints, the cylinder geometry).
use super::{ControllerSetup, CylinderGeometry, HybridController, PayloadSetup};
use crate::sensor::Measurements;
use crate::sim::{Built, Controller, Diagnostics, Estimate, Simulation};
use crate::Real;
use nalgebra::Vector3;

impl Controller for HybridController {
    fn update(&mut self, m: &Measurements, tau: &mut [Real]) {
        HybridController::update(self, m);
        tau.copy_from_slice(self.tau());
    }

    /// The selection diagonal `S_*`, then the resolved acceleration `a_C_*` (eq. 14, 21).
    fn telemetry_names(&self) -> Vec<String> {
        hybrid_columns()
    }

    fn telemetry(&self, out: &mut [Real]) {
        out[..6].copy_from_slice(&self.status.s);
        out[6..12].copy_from_slice(&self.status.a_C);
    }

    fn estimate(&self) -> Option<&Estimate> {
        Some(&self.status.estimate)
    }

    fn diagnostics(&self) -> Diagnostics {
        let st = &self.status;
        Diagnostics {
            s: st.s,
            cond: st.cond,
            damped: st.damped,
            saturated: st.saturated,
            ft_held: st.ft_held,
            ft_fallback: st.ft_fallback,
        }
    }
}

/// The hybrid controller's telemetry columns: the selection diagonal `S_*`, then the
/// resolved acceleration in C `a_C_*`.
pub fn hybrid_columns() -> Vec<String> {
    use crate::trace::schema::{ACCEL, AXES};
    (AXES.iter().map(|a| format!("S_{a}")))
        .chain(ACCEL.iter().map(|a| format!("a_C_{a}")))
        .collect()
}

/// The scenario's built-in controller for the run `b`.
pub fn builtin(b: &Built) -> Box<dyn Controller> {
    Box::new(HybridController::new(
        b.controller_model.clone(),
        &b.scenario.controller,
        setup(b),
    ))
}

/// The run `b` driven by its scenario's built-in controller.
pub fn simulation(b: Built) -> Simulation {
    let c = builtin(&b);
    Simulation::new(b, Some(c))
}

/// What the controller is told at build time: its frames, the locked joints and where the
/// acting cylinders are (their stroke-0 tips, stroking along W.y).
pub fn setup(b: &Built) -> ControllerSetup {
    let layout = b.plant.truth().layout().clone();
    ControllerSetup {
        segment_frame: b.segment_frame,
        sensor_frame: b.sensor_frame,
        sector: layout.sector,
        reach: layout.reach,
        locked: b.locked.clone(),
        cylinders: CylinderGeometry {
            p0_W: layout.acting().map(|c| c.p0_W).collect(),
            axis_W: Vector3::y(),
        },
        payload: payload_setup(b),
        coulomb_model: b.efforts.coulomb_model.clone(),
        coulomb_velocity: b.scenario.actuators.coulomb_velocity,
        travel: (b.scenario.travel.enabled()).then(|| super::travel::TravelSetup {
            cfg: b.scenario.travel.clone(),
            q_start: b.plant.truth().q(),
        }),
    }
}

/// The flange sensor's payload as the controller's model has it (the links below the
/// sensor link, with the model's own mass, COM, inertia and joint origins); `None` for the
/// ideal sensor.
fn payload_setup(b: &Built) -> Option<PayloadSetup> {
    let s = &b.scenario.sensor;
    if s.model != crate::scenario::SensorModel::Flange {
        return None;
    }
    let m = &b.controller_model;
    let link = m.frames[b.sensor_frame].body_link(m);
    let payload = m
        .description
        .payload(link)
        .expect("the payload is rigid (checked at build)");
    Some(PayloadSetup {
        payload,
        gravity_W: m.gravity,
        inertia: s.compensate_inertia,
        identify_mass: s.identify_mass,
        lowpass_hz: s.lowpass_hz,
        tare: s
            .tare
            .then_some((s.tare_start_s, s.tare_start_s + s.tare_duration_s)),
    })
}
