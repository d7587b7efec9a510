//! Scenarios (`scenarios/*.toml`): serde types with defaults for everything but what defines
//! the case, validation, and `--set key.path=value` overrides.
//!
//! Units are in the key names (`_m`, `_s`, `_n`, `_rad`, `_deg`, `_hz`, ...). Frames as
//! DESIGN.md §2: W tunnel frame, C constraint frame (x radial, y thrust, z = x × y).
mod load;

pub use load::{
    apply_sets, fnv64, load_scenario, parse_scenario, scenario_hash, validate, ScenarioError,
};

use crate::model::perturb::PerturbSpec;
use crate::Real;
use serde::{Deserialize, Serialize};

#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Scenario {
    /// Name of the case (default output directory `results/<name>/`).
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
    #[serde(default)]
    pub controller: Controller,
    /// Injected faults (issue 7); all off by default.
    #[serde(default)]
    pub faults: Faults,
    /// The file the scenario was read from (for messages; not part of the scenario).
    #[serde(skip)]
    pub file: std::path::PathBuf,
}

fn default_urdf() -> String {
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
    /// Health: stop if any |q̇| exceeds this (rad/s or m/s).
    pub max_joint_speed: Real,
}

impl Default for Sim {
    fn default() -> Self {
        Sim {
            dt_s: 0.001,
            t_end_s: 14.0,
            solver_iterations: 4,
            contact_natural_frequency_hz: 60.0,
            contact_damping_ratio: 10.0,
            dynamic_contact_natural_frequency_hz: 300.0,
            dynamic_contact_damping_ratio: 1.0,
            allowed_penetration_m: 0.0005,
            max_joint_speed: 5.0,
        }
    }
}

/// The robot's placement and start configuration.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct Robot {
    /// Rotation around the spine (slot around the ring), fixed during a placement (rad).
    pub q0_rad: Real,
    /// Start configuration of q1..q6 (rad or m).
    pub q_start: [Real; 6],
    /// Frame names in the URDF.
    pub sensor_link: String,
    pub segment_link: String,
}

impl Default for Robot {
    fn default() -> Self {
        Robot {
            q0_rad: 0.0,
            q_start: [0.0; 6],
            sensor_link: "sensor".into(),
            segment_link: "segment".into(),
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
    /// Convex pieces along the arc of the collider compound.
    pub pieces: usize,
    /// Mass (kg); its inertia follows from the sector geometry (uniform density).
    pub mass_kg: Real,
}

impl Default for Segment {
    fn default() -> Self {
        Segment {
            r1_m: 2.35,
            r2_m: 2.50,
            phi_deg: 44.0,
            w_m: 1.0,
            pieces: 24,
            mass_kg: 1200.0,
        }
    }
}

/// The ring already built: `count` segments with joint gaps.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct Ring {
    /// Axial position (W.y) of the ring face where the new segment first meets it (m).
    pub face_y_m: Real,
    /// Misalignment about C.x (the paper's "yaw", rad) and about C.z (rad).
    pub rot_x_rad: Real,
    pub rot_z_rad: Real,
    /// Radial offset of the ring relative to the segment's slot (m, along C.x).
    pub radial_offset_m: Real,
    pub segments: usize,
    /// Angle of the ring's joints relative to the new segment's slot (deg): built rings are
    /// staggered, so by default a joint of the ring lies behind the middle of the new
    /// segment (22.5° = half a segment), not behind its ends.
    pub stagger_deg: Real,
    /// Gap between neighbouring ring segments (m, at the mean radius).
    pub joint_gap_m: Real,
    /// Ring width along the tunnel (m).
    pub width_m: Real,
    /// Engine mode: the ring face is the paper's mass-spring-damper environment (§2.2): a
    /// body of `mount_mass_kg` (the face's effective moving mass) on an axial spring
    /// `mount_stiffness_n_m` and damper `mount_damping_n_s_m` (the compliance of the built
    /// lining and its gaskets); the segment-ring contact itself is rapier's.
    /// `mount_stiffness_n_m = 0`: a rigid, fixed ring (rapier's contact alone, which the
    /// paper's force gains cannot hold: see results/paper/README.md).
    pub mount_mass_kg: Real,
    pub mount_stiffness_n_m: Real,
    pub mount_damping_n_s_m: Real,
}

impl Default for Ring {
    fn default() -> Self {
        Ring {
            face_y_m: 0.25,
            rot_x_rad: 0.05,
            rot_z_rad: 0.0,
            radial_offset_m: 0.0,
            segments: 8,
            stagger_deg: 22.5,
            joint_gap_m: 0.005,
            width_m: 1.0,
            mount_mass_kg: 5.0,
            mount_stiffness_n_m: 1.0e6,
            mount_damping_n_s_m: 1.0e4,
        }
    }
}

/// The hydraulic thrust cylinders (paper §2.3): velocity-commanded tips along W.y.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct Cylinders {
    pub count: usize,
    /// Radius of the cylinder axes around the spine (m); default (r1 + r2) / 2.
    pub radius_m: Option<Real>,
    /// Angle of cylinder 0 from the crown, and spacing (deg); angles turn about +W.y.
    pub angle0_deg: Real,
    pub spacing_deg: Option<Real>,
    pub tip_radius_m: Real,
    pub tip_mass_kg: Real,
    /// Gap between the tips and the segment's rear face at t = 0 (m).
    pub start_gap_m: Real,
    /// Schedule: the tips advance at `speed_m_s` from `start_s` until `stroke_m` is used,
    /// then hold.
    pub start_s: Real,
    pub speed_m_s: Real,
    pub stroke_m: Real,
    /// Relief pressure × piston area (N).
    pub force_limit_n: Real,
    /// Oil-column stiffness (N/m) and the valve's damping (N s/m).
    pub stiffness_n_m: Real,
    pub damping_n_s_m: Real,
}

impl Default for Cylinders {
    fn default() -> Self {
        Cylinders {
            count: 16,
            radius_m: None,
            angle0_deg: 11.25,
            spacing_deg: None,
            tip_radius_m: 0.05,
            tip_mass_kg: 20.0,
            start_gap_m: 0.375,
            start_s: 0.0,
            speed_m_s: 0.078125,
            stroke_m: 1.0,
            force_limit_n: 700.0,
            stiffness_n_m: 2.0e7,
            damping_n_s_m: 2.0e4,
        }
    }
}

/// Analytic contact law, paper eq. (2)-(3).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct Analytic {
    /// `unilateral` (push only, default) or `exact` (eq. 3 as written: pulls before contact).
    pub law: ContactLaw,
    pub ring: ContactParams,
    pub tips: ContactParams,
    /// Optional Coulomb friction coefficient (0: normal force only, as the paper).
    pub friction: Real,
    /// `exact` law only: points farther than this from the environment feel no force (m);
    /// eq. (3) as written pulls with about `Ke / (π α)` at any distance.
    pub exact_cutoff_m: Real,
}

impl Default for Analytic {
    fn default() -> Self {
        Analytic {
            law: ContactLaw::Unilateral,
            ring: ContactParams {
                alpha_per_m: 1.0e4,
                ke_n_m: 1.0e6,
                de_n_s_m: 1.0e4,
            },
            tips: ContactParams {
                alpha_per_m: 1.0e4,
                ke_n_m: 2.0e6,
                de_n_s_m: 2.0e4,
            },
            friction: 0.0,
            exact_cutoff_m: 0.01,
        }
    }
}

#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize, Default)]
#[serde(rename_all = "snake_case")]
pub enum ContactLaw {
    #[default]
    Unilateral,
    Exact,
}

/// One contact source's law, eq. (3): `x - x_e` is the source's deepest penetration, the
/// force acts at the penetration-weighted centre of the penetrating points (the centre of
/// pressure of a flat face on linear springs).
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct ContactParams {
    /// Steepness of the switching function g (1/m).
    pub alpha_per_m: Real,
    pub ke_n_m: Real,
    pub de_n_s_m: Real,
}

/// The 6-axis F/T sensor in S.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct Sensor {
    /// White noise standard deviation per axis (N, N m).
    pub noise_force_n: Real,
    pub noise_torque_nm: Real,
    /// Constant bias (N, N m), in S.
    pub bias_force_n: [Real; 3],
    pub bias_torque_nm: [Real; 3],
    /// First-order low-pass cut-off (Hz); 0 = off.
    pub lowpass_hz: Real,
    /// Probability per sample that a reading is lost (NaN).
    pub dropout_probability: Real,
    /// Measuring range per axis (N, N m): the transducer clips beyond it and flags the
    /// sample saturated; 0 = unlimited.
    pub range_force_n: Real,
    pub range_torque_nm: Real,
}

impl Default for Sensor {
    fn default() -> Self {
        Sensor {
            noise_force_n: 0.0,
            noise_torque_nm: 0.0,
            bias_force_n: [0.0; 3],
            bias_torque_nm: [0.0; 3],
            lowpass_hz: 0.0,
            dropout_probability: 0.0,
            range_force_n: 0.0,
            range_torque_nm: 0.0,
        }
    }
}

#[derive(Debug, Clone, PartialEq, Serialize, Deserialize, Default)]
#[serde(deny_unknown_fields, default)]
pub struct Encoder {
    /// Quantization step of q (rad or m); 0 = exact.
    pub quantization: Real,
    /// White noise on q and q̇ (standard deviations).
    pub noise_q: Real,
    pub noise_qd: Real,
}

/// Which law drives a C axis.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum Law {
    Position,
    Force,
    Impedance,
}

/// The hybrid controller (paper §3); defaults are paper §3.7 and DESIGN.md §7.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct Controller {
    pub rate_hz: Real,
    /// Law of each C axis: translations x, y, z and rotations rx, ry, rz.
    pub laws: Laws,
    /// Desired contact force on the segment along C.y (N) (what the sensor should read).
    pub f_d_n: Real,
    pub selection: Selection,
    pub position: PositionGains,
    pub force: ForceGains,
    pub impedance: ImpedanceGains,
    /// Damped least-squares inverse of J when its condition number exceeds `cond_max`.
    pub cond_max: Real,
    pub damping_lambda: Real,
    /// Integral action on the position-controlled axes (1/s^3 per m); 0 = off (paper).
    pub position_ki: Real,
    /// Bandwidth (Hz) of a task-space disturbance observer that learns the residual of the
    /// feedback linearization (eq. 9 on the mismatched model: measured segment acceleration
    /// minus the commanded one, low-passed) and subtracts it from the commanded
    /// acceleration; 0 = off (the paper). Not in the paper: see results/montecarlo/README.md.
    pub dob_hz: Real,
    /// F/T supervision: a reading that is lost (NaN), frozen (bit-identical and non-zero,
    /// which a live sensor never is) or saturated is replaced by the last good one and
    /// flagged; after `ft_timeout_s` of such readings in a row the controller falls back to
    /// position control, holding the pose it has then, with S ramped to 0 over
    /// `ft_fallback_ramp_s` (latched for the rest of the run).
    pub ft_timeout_s: Real,
    pub ft_fallback_ramp_s: Real,
    /// Contact supervision: a raw C.y force inside the dead band of eq. (16),
    /// (`selection.f_ref2_n`, `selection.f_ref1_n`), for `contact_loss_s`
    /// in a row while engaged (longer than the tips' bounces on first contact, up to 30 ms
    /// in the paper run) releases the contact: the pose at that moment is held, the force
    /// and impedance laws' outputs are frozen and S fades to 0 over `release_ramp_s`, after
    /// which the selection's filter restarts from 0 (a new contact engages smoothly). When
    /// the lost contact had lasted 10 × `contact_loss_s`, the laws' outputs are frozen from
    /// the first lost sample on (no reaction to the vanished force).
    pub contact_loss_s: Real,
    pub release_ramp_s: Real,
    /// Clamp joint efforts to the URDF `<limit effort>` (flagged either way).
    pub saturate_efforts: bool,
}

#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Laws {
    pub x: Law,
    pub y: Law,
    pub z: Law,
    pub rx: Law,
    pub ry: Law,
    pub rz: Law,
}

/// Eq. (16)-(18): smooth selection triggered by the C.y force.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct Selection {
    /// Upper threshold (N) and lower threshold (N) of eq. (16).
    pub f_ref1_n: Real,
    pub f_ref2_n: Real,
    /// Steepness (1/N) of eq. (17).
    pub alpha_per_n: Real,
    /// First-order low-pass (Hz) on the trigger force (0 = raw sensor force): keeps S from
    /// following single-sample force transients (the ring impact), not in the paper.
    pub filter_hz: Real,
}

impl Default for Selection {
    fn default() -> Self {
        Selection {
            f_ref1_n: 20.0,
            f_ref2_n: -20.0,
            alpha_per_n: 0.02,
            filter_hz: 1.0,
        }
    }
}

/// Eq. (19)-(20).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct PositionGains {
    pub p_l: Real,
    pub d_l: Real,
    pub p_o: Real,
    pub d_o: Real,
}

impl Default for PositionGains {
    fn default() -> Self {
        PositionGains {
            p_l: 10.0,
            d_l: 6.3,
            p_o: 10.0,
            d_o: 6.3,
        }
    }
}

/// Eq. (22)-(23).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct ForceGains {
    pub p_fp: Real,
    pub d_f: Real,
    pub p_f: Real,
    pub p_i: Real,
}

impl Default for ForceGains {
    fn default() -> Self {
        ForceGains {
            p_fp: 10.0,
            d_f: 6.3,
            p_f: 5.0e-3,
            p_i: 5.0e-3,
        }
    }
}

/// Eq. (24): translational (z) and rotational impedance.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct ImpedanceGains {
    pub m_li: Real,
    pub d_li: Real,
    pub p_li: Real,
    pub m_oi: Real,
    pub d_oi: Real,
    pub p_oi: Real,
}

impl Default for ImpedanceGains {
    fn default() -> Self {
        ImpedanceGains {
            m_li: 100.0,
            d_li: 250.0,
            p_li: 500.0,
            m_oi: 300.0,
            d_oi: 50000.0,
            p_oi: 100.0,
        }
    }
}

impl Default for Laws {
    fn default() -> Self {
        use Law::*;
        Laws {
            x: Position,
            y: Force,
            z: Impedance,
            rx: Impedance,
            ry: Position,
            rz: Impedance,
        }
    }
}

impl Default for Controller {
    fn default() -> Self {
        Controller {
            rate_hz: 1000.0,
            laws: Laws::default(),
            f_d_n: 500.0,
            selection: Selection::default(),
            position: PositionGains::default(),
            force: ForceGains::default(),
            impedance: ImpedanceGains::default(),
            cond_max: 100.0,
            damping_lambda: 0.05,
            position_ki: 0.0,
            dob_hz: 0.0,
            ft_timeout_s: 0.05,
            ft_fallback_ramp_s: 0.5,
            contact_loss_s: 0.05,
            release_ramp_s: 0.5,
            saturate_efforts: true,
        }
    }
}

impl Cylinders {
    pub fn radius(&self, seg: &Segment) -> Real {
        self.radius_m.unwrap_or((seg.r1_m + seg.r2_m) / 2.0)
    }
    pub fn spacing_deg(&self) -> Real {
        self.spacing_deg
            .unwrap_or(360.0 / self.count.max(1) as Real)
    }
}

impl Scenario {
    /// All defaults (the paper's case) under a name.
    pub fn default_named(name: &str) -> Scenario {
        toml::from_str(&format!("name = {:?}", name)).expect("defaults deserialize")
    }
}

/// Faults injected into a run (issue 7), each off unless `enabled`. Times are sim times (s);
/// tips are indices into the acting cylinders (0 = the first acting one; an empty list
/// means all of them).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize, Default)]
#[serde(deny_unknown_fields, default)]
pub struct Faults {
    pub ft_dropout: FtDropout,
    pub ft_bias_step: FtBiasStep,
    pub tip_retreat: TipRetreat,
    pub tip_stuck: TipStuck,
    pub encoder_glitch: EncoderGlitch,
}

/// How a dropped-out F/T sensor reads.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize, Default)]
#[serde(rename_all = "snake_case")]
pub enum DropoutKind {
    /// Lost samples (NaN, flagged invalid by the interface).
    #[default]
    Nan,
    /// The last reading repeats unchanged (a hung interface: looks valid).
    Frozen,
}

/// The F/T sensor stops reading from `start_s` for `duration_s`.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct FtDropout {
    pub enabled: bool,
    pub start_s: Real,
    pub duration_s: Real,
    pub kind: DropoutKind,
}
impl Default for FtDropout {
    fn default() -> Self {
        FtDropout {
            enabled: false,
            start_s: 9.0,
            duration_s: 0.02,
            kind: DropoutKind::Nan,
        }
    }
}

/// The F/T bias jumps at `t_s` by the given amounts (in S), e.g. a temperature step.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct FtBiasStep {
    pub enabled: bool,
    pub t_s: Real,
    pub force_n: [Real; 3],
    pub torque_nm: [Real; 3],
}
impl Default for FtBiasStep {
    fn default() -> Self {
        FtBiasStep {
            enabled: false,
            t_s: 9.0,
            force_n: [0.0; 3],
            torque_nm: [0.0; 3],
        }
    }
}

/// From `t_s` the tips retract at `speed_m_s` (contact is lost; slower than the force law
/// can follow, about 0.13 m/s here, the segment chases them and contact is regained).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct TipRetreat {
    pub enabled: bool,
    pub t_s: Real,
    pub speed_m_s: Real,
    pub tips: Vec<usize>,
}
impl Default for TipRetreat {
    fn default() -> Self {
        TipRetreat {
            enabled: false,
            t_s: 6.0,
            speed_m_s: 0.5,
            tips: Vec::new(),
        }
    }
}

/// From `t_s` the tips' valves stick open: each pushes at its force limit whatever the
/// schedule, following the segment.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct TipStuck {
    pub enabled: bool,
    pub t_s: Real,
    pub tips: Vec<usize>,
}
impl Default for TipStuck {
    fn default() -> Self {
        TipStuck {
            enabled: false,
            t_s: 6.0,
            tips: vec![0],
        }
    }
}

/// Encoder `joint` (1..6) reads `offset` (rad or m) off for `duration_s` from `start_s`.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct EncoderGlitch {
    pub enabled: bool,
    pub joint: usize,
    pub start_s: Real,
    pub duration_s: Real,
    pub offset: Real,
}
impl Default for EncoderGlitch {
    fn default() -> Self {
        EncoderGlitch {
            enabled: false,
            joint: 2,
            start_s: 9.5,
            duration_s: 0.005,
            offset: 0.01,
        }
    }
}

/// Bits of the trace's `faults` column (which injected faults are active at a sample).
pub mod fault_bits {
    pub const FT_DROPOUT: u32 = 1;
    pub const FT_SATURATED: u32 = 2;
    pub const FT_BIAS_STEP: u32 = 4;
    pub const TIP_RETREAT: u32 = 8;
    pub const TIP_STUCK: u32 = 16;
    pub const ENCODER_GLITCH: u32 = 32;
}
