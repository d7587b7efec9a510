//! From a scenario to a ready run: the nominal model (truth's description), the controller's
//! perturbed model (paper §3.7), the plant (rapier multibody and tunnel scene), and what the
//! controller is told at build time (its frames, the locked joints, the cylinder geometry).
use crate::model::perturb::PerturbFactors;
use crate::model::{self, ModelError, RobotModel};
use crate::plant::Plant;
use crate::scenario::Scenario;
use crate::scene::Sector;
use crate::sensor::effort::EffortSensors;
use nalgebra::Vector3;
use std::path::{Path, PathBuf};

use super::joints::{check_start_limits, check_task_rank};
pub use super::joints::{locked_joints, solve_pose, start_configuration, start_q};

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
    #[error("{file}: {key}: {urdf} has {n} movable joints, {free} free besides the locked ones [{locked}]: the erector controller needs at least 6 free joints")]
    JointCount {
        file: PathBuf,
        urdf: PathBuf,
        key: &'static str,
        n: usize,
        free: usize,
        locked: String,
    },
    #[error("{file}: controller.force_source = \"observer\": the momentum observer is built for exactly 6 free joints, this placement has {free} (lock the others with robot.locked_joints)")]
    ObserverJoints { file: PathBuf, free: usize },
    #[error("{file}: robot.locked_joints: '{joint}' is given twice")]
    LockedTwice { file: PathBuf, joint: String },
    #[error("{file}: robot.{key}: joint {joint} starts at {q}: not a number")]
    StartNotFinite {
        file: PathBuf,
        key: &'static str,
        joint: String,
        q: crate::Real,
    },
    #[error("{file}: robot.locked_joints: with [{locked}] locked, the free joints [{free}] cannot move the segment along every task axis at the start (the Jacobian's smallest singular value is {ratio:.1e} of its largest): lock another joint")]
    TaskSingular {
        file: PathBuf,
        locked: String,
        free: String,
        ratio: crate::Real,
    },
    #[error("{file}: robot.locked_joints: '{joint}' is not a movable joint of {urdf} (movable: {movable})")]
    UnknownJoint {
        file: PathBuf,
        urdf: PathBuf,
        joint: String,
        movable: String,
    },
    #[error("{file}: robot.q_start has {given} values for the {n} joints after the first of {urdf} ({names})")]
    StartLength {
        file: PathBuf,
        urdf: PathBuf,
        given: usize,
        n: usize,
        names: String,
    },
    #[error("{file}: robot.place_at_slot: the erector cannot hold the segment in its slot: {why}")]
    Unreachable { file: PathBuf, why: String },
    #[error("{file}: the scene cannot start: {why}")]
    Overlap { file: PathBuf, why: String },
    #[error("{file}: robot.q_start: joint {joint} starts at {q:.4}, outside its limits [{lower}, {upper}]")]
    StartOutside {
        file: PathBuf,
        joint: String,
        q: crate::Real,
        lower: crate::Real,
        upper: crate::Real,
    },
    #[error("{file}: robot.sensor_link (sensor.model = \"flange\"): {why}")]
    NotRigid { file: PathBuf, why: String },
    #[error(transparent)]
    Scenario(#[from] crate::scenario::ScenarioError),
}

impl SetupError {
    /// The scenario key at fault, where there is one.
    pub fn key(&self) -> Option<String> {
        use SetupError as E;
        Some(match self {
            E::MissingLink { key, .. } | E::StartNotFinite { key, .. } => format!("robot.{key}"),
            E::FaultTip { key, .. } => format!("faults.{key}.tips"),
            E::JointCount { .. }
            | E::LockedTwice { .. }
            | E::TaskSingular { .. }
            | E::UnknownJoint { .. } => "robot.locked_joints".into(),
            E::ObserverJoints { .. } => "controller.force_source".into(),
            E::StartLength { .. } | E::StartOutside { .. } => "robot.q_start".into(),
            E::Unreachable { .. } => "robot.place_at_slot".into(),
            E::NotRigid { .. } => "robot.sensor_link".into(),
            E::Model(_) | E::Scenario(_) | E::Overlap { .. } => return None,
        })
    }
}

/// Bad input: a wrapped model or scenario error as its own kind, the others of kind `Setup`
/// with their key.
impl From<SetupError> for crate::error::Error {
    fn from(e: SetupError) -> Self {
        match e {
            SetupError::Model(e) => e.into(),
            SetupError::Scenario(e) => e.into(),
            e => crate::error::Error::invalid(crate::error::InputKind::Setup, e.key(), e),
        }
    }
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
    /// The actuators' effort sensors and friction draws (issue 16).
    pub efforts: EffortSensors,
    /// Frame ids (in both models) of the segment T and the sensor S.
    pub segment_frame: usize,
    pub sensor_frame: usize,
    /// Joints held during the placement (model indices): q0, the spine rotation.
    pub locked: Vec<usize>,
}

/// Seed of the controller-model perturbation of a run with seed `seed`.
pub fn model_seed(seed: u64) -> u64 {
    seed ^ 0x6d6f_6465_6c5f_6572 // "model_er": keeps the model draw apart from sensor noise
}

/// Builds the run. `urdf_path` is already resolved (relative paths are relative to the
/// scenario file, see [`resolve_urdf`]). Every failure is bad input.
pub fn build(sc: &Scenario, urdf_path: &Path) -> crate::error::Result<Built> {
    Ok(try_build(sc, urdf_path)?)
}

/// As [`build`], with the setup's own error type.
pub fn try_build(sc: &Scenario, urdf_path: &Path) -> Result<Built, SetupError> {
    let robot = model::read_urdf(urdf_path)?;
    // named links first: a misspelt one would otherwise surface as its missing mesh
    for name in &sc.robot.ignore_collisions {
        if !robot.links.iter().any(|l| &l.name == name) {
            return Err(SetupError::MissingLink {
                file: sc.file.clone(),
                urdf: urdf_path.into(),
                key: "ignore_collisions",
                link: name.clone(),
            });
        }
    }
    let opts = sc.robot.load_options(&sc.file, urdf_path)?;
    let mut desc =
        model::RobotDescription::from_urdf_with(&robot, &opts).map_err(|e| e.in_file(urdf_path))?;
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
    let sensor_link = link_index("sensor_link", &sc.robot.sensor_link)?;
    // the segment carried is the scenario's: uniform sector, COG at the segment frame
    let sector = Sector::from_segment(&sc.segment);
    {
        let l = &mut desc.links[seg_link];
        l.mass = sc.segment.mass_kg;
        if sc.segment.taper_deg == [0.0; 2] {
            l.com = Vector3::zeros();
            l.inertia = sector.inertia(sc.segment.mass_kg);
        } else {
            // a tapered ring segment: T stays the mean sector's, the COG moves off it
            let t = crate::scene::Tapered::new(sector, sc.segment.taper_deg);
            let (_, com, inertia) = t.mass_properties(sc.segment.mass_kg);
            l.com = com;
            l.inertia = inertia;
        }
    }
    let nominal = RobotModel::compile(desc).map_err(|e| e.in_file(urdf_path))?;
    let locked = locked_joints(sc, &nominal, urdf_path)?;
    let free = nominal.nq() - locked.len();
    if free > 6 && sc.controller.force_source == crate::scenario::ForceSource::Observer {
        return Err(SetupError::ObserverJoints {
            file: sc.file.clone(),
            free,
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
    let q = start_configuration(sc, &nominal, urdf_path, &locked)?;
    check_start_limits(sc, &nominal, &q)?;
    check_task_rank(
        sc,
        &nominal,
        &q,
        &locked,
        nominal.frame_id(&sc.robot.segment_link)?,
    )?;
    let held: Vec<(usize, crate::Real)> = locked.iter().map(|&k| (k, q[k])).collect();
    let mut plant = Plant::build(&nominal, sc, &held, &q, seg_link);
    check_start_overlaps(sc, &plant)?;
    // the actuators: effort limits of the free joints (a locked one has no actuator here)
    let limits: Vec<crate::Real> = (0..nominal.nq())
        .map(|k| {
            if locked.contains(&k) {
                0.0
            } else {
                nominal.joints[k].effort
            }
        })
        .collect();
    let efforts = EffortSensors::new(&sc.actuators, &limits, sc.seed);
    plant.set_friction(
        &efforts.coulomb_true,
        sc.actuators.coulomb_velocity,
        &efforts.viscous_scale,
    );
    if sc.sensor.model == crate::scenario::SensorModel::Flange {
        let payload =
            nominal
                .description
                .payload(sensor_link)
                .map_err(|why| SetupError::NotRigid {
                    file: sc.file.clone(),
                    why,
                })?;
        let frame = nominal.frame_id(&sc.robot.sensor_link)?;
        plant.track_flange(&nominal, frame, &payload);
    }
    check_fault_tips(sc, plant.truth().n_tips())?;
    let segment_frame = nominal.frame_id(&sc.robot.segment_link)?;
    let sensor_frame = nominal.frame_id(&sc.robot.sensor_link)?;
    Ok(Built {
        scenario: sc.clone(),
        nominal,
        controller_model,
        perturbation,
        plant,
        efforts,
        segment_frame,
        sensor_frame,
        locked,
    })
}

/// Start overlaps deeper than this are a scene that cannot start (m): 10 times rapier's
/// allowed penetration default, 0.5 mm, so that a segment resting on its contact passes.
const START_OVERLAP_MAX_M: crate::Real = 0.005;

/// The start must not put the segment into the ring or a tip into the segment: the engine
/// would push them apart in the first step and the run die of a joint speed.
fn check_start_overlaps(sc: &Scenario, plant: &Plant) -> Result<(), SetupError> {
    let deep: Vec<String> = plant
        .start_overlaps()
        .into_iter()
        .filter(|(_, d)| *d > START_OVERLAP_MAX_M)
        .map(|(s, d)| match s {
            0 => format!(
                "the segment's leading face starts {:.0} mm inside the ring (ring.face_y_m = {}, \
                 ring.rot_x_rad = {}, ring.rot_z_rad = {})",
                d * 1e3,
                sc.ring.face_y_m,
                sc.ring.rot_x_rad,
                sc.ring.rot_z_rad
            ),
            k => format!(
                "acting tip {} starts {:.0} mm inside the segment (cylinders.start_gap_m = {})",
                k - 1,
                d * 1e3,
                sc.cylinders.start_gap_m
            ),
        })
        .collect();
    if deep.is_empty() {
        return Ok(());
    }
    Err(SetupError::Overlap {
        file: sc.file.clone(),
        why: deep.join("; "),
    })
}

/// The faults' tip lists must name acting cylinders.
fn check_fault_tips(sc: &Scenario, n: usize) -> Result<(), SetupError> {
    let f = &sc.faults;
    for (key, on, tips) in [
        ("tip_retreat", f.tip_retreat.enabled, &f.tip_retreat.tips),
        ("tip_stuck", f.tip_stuck.enabled, &f.tip_stuck.tips),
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
    Ok(())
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
