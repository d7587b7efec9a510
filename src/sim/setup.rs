//! From a scenario to a ready world: the nominal model (truth's description), the
//! controller's perturbed model (paper §3.7), the rapier plant and the tunnel scene.
use crate::model::perturb::PerturbFactors;
use crate::model::{self, ModelError, RobotModel};
use crate::plant::env::Environment;
use crate::plant::Plant;
use crate::scenario::Scenario;
use crate::scene::Sector;
use nalgebra::Vector3;
use std::path::{Path, PathBuf};

#[derive(Debug, thiserror::Error)]
pub enum SetupError {
    #[error(transparent)]
    Model(#[from] ModelError),
    #[error("{file}: robot.{key}: link '{link}' is not in the URDF ({urdf})")]
    MissingLink {
        file: PathBuf,
        urdf: PathBuf,
        key: &'static str,
        link: String,
    },
    #[error("{file}: faults.{key}.tips: index {index} is not an acting cylinder ({n} act on the segment: 0..{last})", last = n.saturating_sub(1))]
    FaultTip {
        file: PathBuf,
        key: &'static str,
        index: usize,
        n: usize,
    },
    #[error("{file}: the robot must have 7 movable joints (q0..q6) for the erector controller, it has {n}")]
    JointCount { file: PathBuf, n: usize },
}

/// Everything a run needs, built from one scenario.
pub struct Built {
    pub scenario: Scenario,
    /// The truth's description (URDF with the scenario's segment inertia).
    pub nominal: RobotModel,
    /// What the controller believes: nominal, or perturbed from the run's seed.
    pub controller_model: RobotModel,
    pub perturbation: Option<PerturbFactors>,
    pub plant: Plant,
    pub env: Environment,
    /// Frame ids (in both models) of the segment T and the sensor S.
    pub segment_frame: usize,
    pub sensor_frame: usize,
    /// Wall time spent inside the engine's own step (`world.step()`), for the benchmark's
    /// loop-overhead figure (not an output of the simulation).
    pub engine_time: std::time::Duration,
}

/// Seed of the controller-model perturbation of a run with seed `seed`.
pub fn model_seed(seed: u64) -> u64 {
    seed ^ 0x6d6f_6465_6c5f_6572 // "model_er": keeps the model draw apart from sensor noise
}

/// Builds the run. `urdf_path` is already resolved (relative paths are relative to the
/// scenario file, see [`resolve_urdf`]).
pub fn build(sc: &Scenario, urdf_path: &Path) -> Result<Built, SetupError> {
    let robot = model::read_urdf(urdf_path)?;
    let mut desc = model::RobotDescription::from_urdf(&robot).map_err(|e| e.in_file(urdf_path))?;
    let link_index = |key: &'static str, name: &str| {
        desc.links
            .iter()
            .position(|l| l.name == name)
            .ok_or_else(|| SetupError::MissingLink {
                file: sc.file.clone(),
                urdf: urdf_path.into(),
                key,
                link: name.into(),
            })
    };
    let seg_link = link_index("segment_link", &sc.robot.segment_link)?;
    link_index("sensor_link", &sc.robot.sensor_link)?;
    // the segment carried is the scenario's: uniform sector, COG at the segment frame
    let sector = Sector::from_segment(&sc.segment);
    {
        let l = &mut desc.links[seg_link];
        l.mass = sc.segment.mass_kg;
        l.com = Vector3::zeros();
        l.inertia = sector.inertia(sc.segment.mass_kg);
    }
    let nominal = RobotModel::compile(desc).map_err(|e| e.in_file(urdf_path))?;
    if nominal.nq() != 7 {
        return Err(SetupError::JointCount {
            file: urdf_path.into(),
            n: nominal.nq(),
        });
    }
    let (controller_model, perturbation) = if sc.model_error.enabled {
        let (m, f) = nominal
            .perturbed(&sc.model_error.spec, model_seed(sc.seed))
            .map_err(|e| e.in_file(urdf_path))?;
        (m, Some(f))
    } else {
        (nominal.clone(), None)
    };
    let mut plant = Plant::new(&nominal, Some(&robot), &[(0, sc.robot.q0_rad)], sc.sim.dt_s);
    plant.world.params.num_solver_iterations = sc.sim.solver_iterations.max(1);
    plant.world.params.normalized_allowed_linear_error =
        sc.sim.allowed_penetration_m / plant.world.params.length_unit;
    plant.world.params.contact_softness = rapier3d_f64::prelude::SpringCoefficients::new(
        sc.sim.dynamic_contact_natural_frequency_hz,
        sc.sim.dynamic_contact_damping_ratio,
    );
    plant.world.params.static_contact_softness = rapier3d_f64::prelude::SpringCoefficients::new(
        sc.sim.contact_natural_frequency_hz,
        sc.sim.contact_damping_ratio,
    );
    let mut q = vec![sc.robot.q0_rad];
    q.extend_from_slice(&sc.robot.q_start);
    plant.set_state(&q, &[0.0; 7]);
    let env = Environment::build(&mut plant, sc, seg_link);
    let n = env.acting.len();
    for (key, on, tips) in [
        (
            "tip_retreat",
            sc.faults.tip_retreat.enabled,
            &sc.faults.tip_retreat.tips,
        ),
        (
            "tip_stuck",
            sc.faults.tip_stuck.enabled,
            &sc.faults.tip_stuck.tips,
        ),
    ] {
        if let Some(&index) = tips.iter().find(|&&i| on && i >= n) {
            return Err(SetupError::FaultTip {
                file: sc.file.clone(),
                key,
                index,
                n,
            });
        }
    }
    let segment_frame = nominal.frame_id(&sc.robot.segment_link)?;
    let sensor_frame = nominal.frame_id(&sc.robot.sensor_link)?;
    Ok(Built {
        scenario: sc.clone(),
        nominal,
        controller_model,
        perturbation,
        plant,
        env,
        segment_frame,
        sensor_frame,
        engine_time: std::time::Duration::ZERO,
    })
}

/// The URDF path of a scenario: relative to the scenario file's directory.
pub fn resolve_urdf(sc: &Scenario, scenario_file: &Path) -> PathBuf {
    let p = Path::new(&sc.urdf);
    if p.is_absolute() {
        p.into()
    } else {
        scenario_file.parent().unwrap_or(Path::new(".")).join(p)
    }
}

impl Built {
    /// The plant stage of a loop step at time `t` with the joint efforts already commanded:
    /// cylinder targets, joint torques, analytic contact (if selected), engine step, contact
    /// and cylinder read-back.
    pub fn step_plant(&mut self, t: f64) {
        self.env.command_cylinders(&mut self.plant, t);
        self.plant.apply_torques();
        if self.env.mode == crate::scenario::ContactMode::Analytic {
            self.env.apply_analytic(&mut self.plant);
        }
        let t0 = std::time::Instant::now();
        self.plant.world.step();
        self.engine_time += t0.elapsed();
        if self.env.mode == crate::scenario::ContactMode::Engine {
            self.env.read_engine_contacts(&self.plant);
        }
        self.env.read_cylinders(&self.plant);
    }
}
