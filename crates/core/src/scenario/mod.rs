//! Scenarios (`scenarios/*.toml`): serde types with defaults for everything but what defines
//! the case, validation, and `--set key.path=value` overrides.
//!
//! Units are in the key names (`_m`, `_s`, `_n`, `_rad`, `_deg`, `_hz`, ...). Frames as
//! docs/DESIGN.md §2: W tunnel frame, C constraint frame (x radial, y thrust, z = x × y).
pub mod bounds;
mod controller;
mod environment;
mod faults;
mod inherit;
mod load;
mod ring_build;
mod sensing;
mod sensorless;
mod validate;

pub use controller::*;
pub use environment::*;
pub use faults::*;
pub use inherit::is_sweep_table;
pub use load::{
    apply_sets, apply_sets_as, fnv64, load, load_scenario, parse_scenario, relative_to,
    scenario_hash, suggest_unknown, ScenarioError,
};
pub use ring_build::*;
pub use sensing::*;
pub use sensorless::*;
pub use validate::validate;

use crate::model::perturb::PerturbSpec;
use crate::model::LoadOptions;
use crate::Real;
use serde::{Deserialize, Serialize};
use std::path::Path;

#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Scenario {
    /// Name of the case (default output directory `runs/<name>/`). A scenario may start
    /// from another: `base = "paper.toml"` (a file key, read by the loader, see `inherit`).
    pub name: String,
    #[serde(default)]
    pub description: String,
    /// Robot URDF, relative to the scenario file.
    #[serde(default = "default_urdf")]
    pub urdf: String,
    /// Seed of every random draw of the run (model error, sensor noise).
    #[serde(default = "one")]
    pub seed: u64,
    /// `engine`: rapier's contact solver; `analytic`: paper eq. (2)-(6).
    #[serde(default)]
    pub contact: ContactMode,
    #[serde(default)]
    pub sim: Sim,
    #[serde(default)]
    pub robot: Robot,
    #[serde(default)]
    pub model_error: ModelError,
    #[serde(default)]
    pub segment: Segment,
    #[serde(default)]
    pub ring: Ring,
    #[serde(default)]
    pub cylinders: Cylinders,
    #[serde(default)]
    pub analytic: Analytic,
    #[serde(default)]
    pub sensor: Sensor,
    #[serde(default)]
    pub encoder: Encoder,
    /// The cylinders' stroke sensors (left out of the written scenario while exact).
    #[serde(default, skip_serializing_if = "Stroke::is_default")]
    pub stroke: Stroke,
    /// The joints' effort measurement and friction (left out of the written scenario while
    /// at their defaults: ideal, frictionless beyond the URDF's viscous damping).
    #[serde(default, skip_serializing_if = "Actuators::is_default")]
    pub actuators: Actuators,
    #[serde(default)]
    pub controller: Controller,
    /// Injected faults (issue 7); all off by default.
    #[serde(default)]
    pub faults: Faults,
    /// A placement within a ring build (issue 18): the segments already bolted, the slot.
    #[serde(default, skip_serializing_if = "RingState::is_default")]
    pub ring_state: RingState,
    /// Free-space travel before the placement (issue 18).
    #[serde(default, skip_serializing_if = "Travel::is_default")]
    pub travel: Travel,
    /// The ring `erector ring` builds (ignored by the single-placement commands).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub ring_build: Option<RingBuild>,
    /// The file the scenario was read from (for messages; not part of the scenario).
    #[serde(skip)]
    pub file: std::path::PathBuf,
}

pub(crate) fn default_urdf() -> String {
    "../models/erector.urdf".into()
}
fn one() -> u64 {
    1
}

#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize, Default)]
#[serde(rename_all = "snake_case")]
pub enum ContactMode {
    #[default]
    Engine,
    Analytic,
}

impl ContactMode {
    /// The scenario's spelling: `engine` or `analytic`.
    pub fn as_str(self) -> &'static str {
        match self {
            ContactMode::Engine => "engine",
            ContactMode::Analytic => "analytic",
        }
    }
}

/// Plant stepping.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct Sim {
    /// Plant (engine) step (s).
    pub dt_s: Real,
    /// End time (s).
    pub t_end_s: Real,
    /// Rapier solver iterations per step.
    pub solver_iterations: usize,
    /// Rapier `static_contact_softness` natural frequency (Hz) and damping ratio: contacts
    /// with fixed bodies.
    pub contact_natural_frequency_hz: Real,
    pub contact_damping_ratio: Real,
    /// Rapier `contact_softness`: contacts between moving bodies (segment with the tips and
    /// the mounted ring face). Its stiffness is the pair's reduced mass times (2πf)².
    pub dynamic_contact_natural_frequency_hz: Real,
    pub dynamic_contact_damping_ratio: Real,
    /// Rapier's allowed penetration before it corrects positions (m); its default, 5 mm,
    /// is a visible face gap at the precision the paper asks (0.01 m).
    pub allowed_penetration_m: Real,
    /// Health: stop if a joint's |q̇| exceeds `speed_limit_factor` times its URDF velocity
    /// limit (a hydraulic axis cannot go faster: a run past it is diverging), or, for a joint
    /// without a limit, `max_joint_speed` (rad/s or m/s).
    pub speed_limit_factor: Real,
    pub max_joint_speed: Real,
    /// Health: stop if a contact source's force exceeds this (N): ten times the 2 t
    /// segment's weight; the paper run's largest is the tips' 4.4 kN impact.
    pub max_contact_force_n: Real,
    /// Rapier's contact recycling (reuse a pair's manifold, its normal frozen, while the pair
    /// moved less than `contact_recycle_distance_m` relative). On by default at 2 mm, where
    /// it agrees with no recycling at a quarter of the cost (results/convergence/); at
    /// rapier's 5 cm a slowly turning segment kept the tips' contact normals of the moment
    /// they touched.
    pub contact_recycling: bool,
    /// The relative motion (m, translation plus rotation arc) below which a recycled pair
    /// keeps its manifold (default 0.002; rapier's is 0.05).
    pub contact_recycle_distance_m: Real,
    /// Parry's spatial coherence: keep a manifold (its normal frozen in the shapes' frames)
    /// while the pair turned less than 1° and its points moved less than 1 mm. On by
    /// default: without it the ring face's reference face flips between the two near-parallel
    /// faces and the hold chatters (60 N std at 30 s); with it a normal may lag the turning
    /// segment by up to 1° (17 mrad), which moved no outcome of the convergence study.
    pub contact_coherence: bool,
    /// Rapier's contact clustering (the manifolds of one contact plane merged into at most 4
    /// solver points).
    pub contact_clustering: bool,
}

impl Default for Sim {
    fn default() -> Self {
        Sim {
            dt_s: 0.001,
            t_end_s: 14.0,
            // the converged engine setting paper.toml ships (results/convergence/)
            solver_iterations: 1,
            contact_natural_frequency_hz: 60.0,
            contact_damping_ratio: 10.0,
            dynamic_contact_natural_frequency_hz: 300.0,
            dynamic_contact_damping_ratio: 1.0,
            allowed_penetration_m: 0.0005,
            speed_limit_factor: 2.0,
            max_joint_speed: 5.0,
            max_contact_force_n: 2.0e5,
            contact_recycling: true,
            contact_recycle_distance_m: 0.002,
            contact_clustering: true,
            contact_coherence: true,
        }
    }
}

/// The robot's placement and start configuration.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct Robot {
    /// The first joint's start value: the rotation about the tunnel axis that faces the slot
    /// around the ring (rad; the spine of models/erector.urdf, the ring carriage of
    /// models/erector6.urdf).
    pub q0_rad: Real,
    /// Start values of the joints after the first (rad or m), one per joint.
    pub q_start: Vec<Real>,
    /// The joints held at their start value during the placement, by URDF name. Not given:
    /// the first joint when the robot has more than six, none otherwise (the controller
    /// needs six free joints for the six task axes).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub locked_joints: Option<Vec<String>>,
    /// Place the segment in its slot at the start: solve for the free joints (from `q_start`) so that
    /// its centre of gravity sits at the sector's radius on the slot's centre line, axes
    /// radial/axial/tangential, at the axial position `q_start` gives. For segments other
    /// than the one the erector's start pose was made for (another radius or section).
    #[serde(default, skip_serializing_if = "std::ops::Not::not")]
    pub place_at_slot: bool,
    /// Frame names in the URDF.
    pub sensor_link: String,
    pub segment_link: String,
    /// Directories holding the URDF's `package://NAME/...` packages (NAME a directory in
    /// one), relative to the scenario file; searched before [`Robot::extra_package_dirs`]
    /// (`--package-path`) and `ROS_PACKAGE_PATH`.
    #[serde(default, skip_serializing_if = "Vec::is_empty")]
    pub package_paths: Vec<String>,
    /// Links whose URDF `<collision>` elements the plant leaves out (their meshes not read:
    /// a missing one there is no error).
    #[serde(default, skip_serializing_if = "Vec::is_empty")]
    pub ignore_collisions: Vec<String>,
    /// `package_paths` resolved against the file that gave them (set by the loader).
    #[serde(skip)]
    pub package_dirs: Vec<std::path::PathBuf>,
    /// Package roots from outside the scenario, searched after `package_dirs`: the command
    /// line's `--package-path`, set by the caller after loading (not read from the file, not
    /// part of its hash; a run's scenario copy lists them in its `package_paths`).
    #[serde(skip)]
    pub extra_package_dirs: Vec<std::path::PathBuf>,
}

impl Default for Robot {
    fn default() -> Self {
        Robot {
            q0_rad: 0.0,
            q_start: vec![0.0; 6],
            locked_joints: None,
            place_at_slot: false,
            sensor_link: "sensor".into(),
            segment_link: "segment".into(),
            package_paths: Vec::new(),
            ignore_collisions: Vec::new(),
            package_dirs: Vec::new(),
            extra_package_dirs: Vec::new(),
        }
    }
}

/// Paper §3.7: the controller's model is a perturbed copy of the URDF.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct ModelError {
    pub enabled: bool,
    #[serde(flatten)]
    pub spec: PerturbSpec,
}

impl Default for ModelError {
    fn default() -> Self {
        ModelError {
            enabled: true,
            spec: PerturbSpec::default(),
        }
    }
}

/// The segment being placed: a hollow-cylinder sector (paper Fig. 6).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct Segment {
    pub r1_m: Real,
    pub r2_m: Real,
    pub phi_deg: Real,
    pub w_m: Real,
    /// Wall thickness (m): when given, `r2_m = r1_m + thickness_m` (for sweeps of the
    /// section at a fixed inner radius).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub thickness_m: Option<Real>,
    /// Facets along the arcs of the collider (triangle mesh or compound pieces).
    pub pieces: usize,
    /// The collider: `trimesh` (default: a closed triangle mesh with parry's internal-edge
    /// fix), `compound` (convex pieces, the former collider: its contact depends on where
    /// the cuts fall) or `compound_fixed_edges` (parry's compound internal-edge flags),
    /// the latter two kept for the convergence study.
    pub collider: SegmentCollider,
    /// Mass (kg); its inertia follows from the sector geometry (uniform density).
    pub mass_kg: Real,
    /// Taper of its two sides, the one at -φ/2 and the one at +φ/2 (deg, the side plane's
    /// angle to the tunnel axis): positive narrows the segment towards its leading face (a
    /// ring's key), negative widens it (the key's neighbours). Each side stays a plane
    /// through the radial line at mid-width; the mass properties follow by quadrature.
    #[serde(default, skip_serializing_if = "is_zero2")]
    pub taper_deg: [Real; 2],
}

fn is_zero2(v: &[Real; 2]) -> bool {
    v.iter().all(|x| *x == 0.0)
}

impl Default for Segment {
    fn default() -> Self {
        Segment {
            r1_m: 2.35,
            r2_m: 2.50,
            phi_deg: 44.0,
            w_m: 1.0,
            thickness_m: None,
            pieces: 8,
            collider: SegmentCollider::Trimesh,
            mass_kg: 1200.0,
            taper_deg: [0.0; 2],
        }
    }
}

/// How the segment's collider is built (see `Segment::collider`).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize, Default)]
#[serde(rename_all = "snake_case")]
pub enum SegmentCollider {
    #[default]
    Trimesh,
    Compound,
    CompoundFixedEdges,
}

impl Robot {
    /// `package_paths` resolved against the directory of `file` (the scenario giving them).
    pub fn resolve_package_paths(&mut self, file: &Path) {
        let dir = file.parent().unwrap_or(Path::new(""));
        self.package_dirs = self.package_paths.iter().map(|p| dir.join(p)).collect();
    }

    /// How the URDF at `urdf` finds its meshes (`package_paths`, each a directory, then
    /// `extra_package_dirs`) and which links' collisions it leaves out; `file` is the
    /// scenario, for the message.
    pub fn load_options(&self, file: &Path, urdf: &Path) -> Result<LoadOptions, ScenarioError> {
        for (given, dir) in self.package_paths.iter().zip(&self.package_dirs) {
            if !dir.is_dir() {
                let why = format!(
                    "robot.package_paths: '{given}' ({}) is not a directory",
                    dir.display()
                );
                return Err(load::err(file, why));
            }
        }
        let opts = LoadOptions {
            urdf_dir: None,
            package_dirs: [&self.package_dirs[..], &self.extra_package_dirs].concat(),
            ignore_collisions: self.ignore_collisions.clone(),
        };
        Ok(opts.for_file(urdf))
    }
}

impl Scenario {
    /// Values that follow from others: `segment.r2_m` from `segment.thickness_m`.
    pub fn resolve_derived(&mut self) {
        if let Some(th) = self.segment.thickness_m {
            self.segment.r2_m = self.segment.r1_m + th;
        }
    }

    /// All defaults (the paper's case) under a name.
    pub fn default_named(name: &str) -> Scenario {
        toml::from_str(&format!("name = {:?}", name)).expect("defaults deserialize")
    }
}
