//! The loop. Every controller sample: sense (encoders, F/T, strokes), control, record
//! (metrics and the trace row); every plant step: check health, apply the command and step
//! the plant (MuJoCo's `mj_step` idea: stages in a visible order, each a call).
use super::controller::Controller;
use super::stages::{samples_every, Loop};
use super::{Built, StopFlag};
use crate::report::{RunInfo, Summary};
use crate::scenario::scenario_hash;
use crate::sensor::Measurements;
use crate::trace::{JointUnit, Schema, Sink};
use crate::Real;

/// Result of a run: its summary (also for divergence: `stable: false`).
pub struct RunResult {
    pub summary: Summary,
}

/// A run that owns its plant and its controller (issue 29: no borrowed lifetime, so that a
/// Python object or an FMU instance can hold one). [`Simulation::advance`] steps the plant
/// once; at every controller sample it senses, asks the controller (if any) for efforts,
/// and records. Efforts given to [`Simulation::advance_period`] replace the controller's for
/// that period; without a controller and without them, the last efforts hold (zero at first).
pub struct Simulation {
    lp: Loop,
    every: usize,
    dt: Real,
    t_end: Real,
    n_steps: usize,
    step: usize,
    /// The current sample's sensor pose once its measurements are taken (once a sample).
    sensed: Option<crate::model::Iso>,
    /// Whether the controller has updated at this sample ([`Simulation::controller_efforts`]).
    controlled: bool,
    stop: Option<String>,
    interrupted: bool,
    /// Whether `advance` has said stop (the end time's sample recorded, or a stop).
    ended: bool,
    flag: StopFlag,
    wall: std::time::Instant,
}

impl Simulation {
    /// The run of `b` driven by `controller` (None: efforts from outside, zero by default).
    pub fn new(b: Built, controller: Option<Box<dyn Controller>>) -> Simulation {
        let every = samples_every(&b);
        let (dt, t_end) = (b.scenario.sim.dt_s, b.scenario.sim.t_end_s);
        Simulation {
            every,
            dt,
            t_end,
            n_steps: (t_end / dt).round() as usize,
            step: 0,
            sensed: None,
            controlled: false,
            stop: None,
            interrupted: false,
            ended: false,
            flag: StopFlag::default(),
            wall: std::time::Instant::now(),
            lp: Loop::new(b, controller),
        }
    }

    /// Stops at the next controller sample once `flag` is raised (a signal handler's, a
    /// batch's), reporting the run incomplete.
    pub fn with_stop(mut self, flag: StopFlag) -> Simulation {
        self.flag = flag;
        self
    }

    /// The trace schema of this run: its joints' units, its acting cylinders and the
    /// controller's telemetry columns.
    pub fn trace_schema(&self) -> Schema {
        let b = &self.lp.b;
        let units = (b.nominal.joints.iter())
            .map(|j| match j.kind {
                crate::model::JointKind::Prismatic => JointUnit::M,
                _ => JointUnit::Rad,
            })
            .collect();
        let controller = self
            .lp
            .ctrl
            .as_ref()
            .map_or(Vec::new(), |c| c.telemetry_names());
        Schema::new(units, b.plant.truth().n_tips(), controller)
    }

    /// Time of the next step (s).
    pub fn t(&self) -> Real {
        self.step as Real * self.dt
    }

    /// The controller's period (s).
    pub fn period(&self) -> Real {
        self.dt * self.every as Real
    }

    /// Whether the run has ended (its end time, a divergence or a stop).
    pub fn done(&self) -> bool {
        self.ended
    }

    /// One loop iteration at the current time: the controller sample (if due), then the
    /// health checks and one plant step. Returns whether the run goes on.
    pub fn advance(&mut self, trace: &mut dyn Sink) -> crate::error::Result<bool> {
        if self.ended {
            return Ok(false);
        }
        let on = self.iterate(trace)?;
        self.ended = !on;
        Ok(on)
    }

    fn iterate(&mut self, trace: &mut dyn Sink) -> crate::error::Result<bool> {
        let (step, t) = (self.step, self.t());
        let sample = step % self.every == 0;
        if sample {
            let x_ws = self.sense();
            if !self.controlled {
                self.lp.update_controller();
            }
            self.lp.apply_external();
            self.lp.record(t, &x_ws, trace)?;
            self.sensed = None;
            self.controlled = false;
        }
        if step == self.n_steps {
            return Ok(false);
        }
        if sample && self.flag.raised() {
            self.interrupted = true;
            return Ok(false);
        }
        if let Some(why) = self.lp.health(t) {
            self.stop = Some(why);
            return Ok(false);
        }
        self.lp.b.plant.step(t, &self.lp.tau);
        self.lp.accumulate_ft();
        self.step += 1;
        Ok(true)
    }

    /// Advances to the next controller sample (one controller period of the plant), with
    /// the efforts `tau` for this sample when given. Returns whether the run goes on.
    pub fn advance_period(
        &mut self,
        tau: Option<&[Real]>,
        trace: &mut dyn Sink,
    ) -> crate::error::Result<bool> {
        if let Some(tau) = tau {
            self.lp.external.copy_from_slice(tau);
            self.lp.external_on = true;
        }
        let on = loop {
            if !self.advance(trace)? {
                break false;
            }
            if self.step % self.every == 0 {
                break true;
            }
        };
        self.lp.external_on = false;
        Ok(on)
    }

    /// Senses at the current sample if not yet done (the readings of a sample are taken
    /// once: the sensors' noise streams advance once a sample).
    fn sense(&mut self) -> crate::model::Iso {
        match self.sensed {
            Some(x) => x,
            None => {
                let x = self.lp.sense(self.t());
                self.sensed = Some(x);
                x
            }
        }
    }

    /// What the sensors deliver at the current controller sample (taken now if the current
    /// step is a sample and they were not yet; else those of the last sample).
    pub fn measurements(&mut self) -> &Measurements {
        if self.step % self.every == 0 && !self.done() {
            self.sense();
        }
        &self.lp.meas
    }

    /// The controller's efforts at the current controller sample, before the sample is
    /// stepped: the controller updates now (once a sample; the coming step uses this update,
    /// its telemetry and estimate, and does not update it again), so that stepping with
    /// exactly these efforts (`advance_period(Some(..))`) runs as the controller alone would.
    /// None without a controller, once the run has ended, or between samples.
    pub fn controller_efforts(&mut self) -> Option<&[Real]> {
        if self.lp.ctrl.is_none() || self.done() || self.step % self.every != 0 {
            return None;
        }
        if !self.controlled {
            self.sense();
            self.lp.update_controller();
            self.controlled = true;
        }
        Some(&self.lp.tau)
    }

    /// Replaces the controller from the next sample on (a phase of a procedure), keeping
    /// the plant's state. The trace's controller group was declared by the first one, so a
    /// controller with other telemetry columns is refused (its names in the error).
    pub fn set_controller(
        &mut self,
        controller: Option<Box<dyn Controller>>,
    ) -> Result<(), Vec<String>> {
        let names = |c: &Option<Box<dyn Controller>>| {
            c.as_ref().map_or(Vec::new(), |c| c.telemetry_names())
        };
        let new = names(&controller);
        if new != names(&self.lp.ctrl) {
            return Err(new);
        }
        self.lp.ctrl = controller;
        self.controlled = false;
        Ok(())
    }

    /// The joint efforts commanded at the last sample (every joint).
    pub fn efforts(&self) -> &[Real] {
        &self.lp.tau
    }

    /// The built run: scenario, models, plant.
    pub fn built(&self) -> &Built {
        &self.lp.b
    }

    /// The plant, read-only, between steps.
    pub fn plant(&self) -> &crate::plant::Plant {
        &self.lp.b.plant
    }

    /// The plant, for settings such as [`crate::plant::Plant::set_engine_observer`].
    pub fn plant_mut(&mut self) -> &mut crate::plant::Plant {
        &mut self.lp.b.plant
    }

    /// The summary of what ran so far (the final one once [`Simulation::done`]).
    pub fn summary(&self) -> Summary {
        let stable = self.stop.is_none();
        let mut stop = self.stop.clone();
        if self.interrupted {
            let name = self.flag.signal().map_or("SIGINT", |s| s.0);
            stop = Some(format!(
                "interrupted ({name}) at t = {:.3} s",
                self.step as Real * self.dt
            ));
        }
        let sc = &self.lp.b.scenario;
        let info = RunInfo {
            scenario: sc.name.clone(),
            scenario_hash: scenario_hash(sc),
            seed: sc.seed,
            contact: sc.contact.as_str().into(),
            t_end_s: self.t_end,
            steps: self.step,
            wall_s: self.wall.elapsed().as_secs_f64(),
            stop_reason: stop,
            stable,
            complete: !self.interrupted,
            f_d_n: sc.controller.f_d_n,
        };
        Summary::build(info, &self.lp.metrics, &self.lp.final_state())
    }

    /// The summary of what ran, and the built run back.
    pub fn finish(self) -> (RunResult, Built) {
        let summary = self.summary();
        (RunResult { summary }, self.lp.b)
    }
}

/// Runs `sim` to its end (`trace`: [`crate::trace::NoTrace`] for none) (or until it diverges or is stopped), streaming the trace.
pub fn run(
    mut sim: Simulation,
    trace: &mut dyn Sink,
    mut progress: impl FnMut(Real),
) -> crate::error::Result<RunResult> {
    let every100 = sim.every * 100;
    loop {
        if sim.step % every100 == 0 {
            progress(sim.t() / sim.t_end);
        }
        if !sim.advance(trace)? {
            break;
        }
    }
    progress(1.0);
    Ok(sim.finish().0)
}
