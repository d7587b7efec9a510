//! `erector model inspect|check URDF`: what the controller's model makes of a URDF.
use super::parse_list;
use crate::dynamics::{self, crba::crba, jacobian, DynData};
use crate::error::Error;
use crate::model::RobotModel;
use clap::{Args, Subcommand};
use serde::Serialize;
use std::path::PathBuf;

#[derive(Subcommand, Debug)]
pub enum ModelCmd {
    /// Print joint names, D(q), C(q,q̇)q̇, φ(q), the frame Jacobian, J̇q̇, the frame pose and
    /// the condition number of its 6x6 block.
    ///
    /// Example: erector model inspect models/erector.urdf --q 0,0.1,0,0.2,0,0,0 --json
    Inspect(InspectArgs),
    /// Validate a URDF only (exit 0 if the model loads, 2 with the error otherwise).
    ///
    /// Example: erector model check models/erector.urdf
    Check {
        /// The URDF file.
        urdf: PathBuf,
    },
}

#[derive(Args, Debug)]
pub struct InspectArgs {
    /// The URDF file.
    pub urdf: PathBuf,
    /// Joint positions, comma separated, URDF order (default all zero).
    #[arg(long, allow_hyphen_values = true)]
    pub q: Option<String>,
    /// Joint velocities, comma separated (default all zero).
    #[arg(long, allow_hyphen_values = true)]
    pub qd: Option<String>,
    /// The frame (URDF link) of the Jacobian and pose (default `segment` if the robot has
    /// one, else its last link, said on stderr).
    #[arg(long)]
    pub frame: Option<String>,
    /// Print JSON instead of text.
    #[arg(long)]
    pub json: bool,
}

#[derive(Serialize)]
struct Pose {
    position: [f64; 3],
    rotation: [[f64; 3]; 3],
}

#[derive(Serialize)]
struct Inspect {
    joint_names: Vec<String>,
    /// Each joint's unit: `rad` (revolute) or `m` (prismatic).
    units: Vec<&'static str>,
    q: Vec<f64>,
    qd: Vec<f64>,
    mass_matrix: Vec<Vec<f64>>,
    coriolis: Vec<f64>,
    gravity: Vec<f64>,
    friction: Vec<f64>,
    frame: String,
    jacobian: Vec<Vec<f64>>,
    jdot_qdot: Vec<f64>,
    segment_pose: Pose,
    /// Condition number of the 6x6 block of the Jacobian over the joints after the first
    /// (q1..q6 of the erector: q0 is fixed during a placement).
    /// A number, or the string `"inf"` (fewer than six joints, or a singular block): JSON has
    /// no infinity, and `null` read as "not computed".
    #[serde(serialize_with = "finite_or_inf")]
    condition_number: f64,
}

/// The URDF at `path`, its `package://` meshes searched in `package_dirs` first.
fn load(path: &PathBuf, package_dirs: &[PathBuf]) -> anyhow::Result<RobotModel> {
    let opts = crate::model::LoadOptions {
        package_dirs: package_dirs.to_vec(),
        ..Default::default()
    };
    Ok(RobotModel::from_file_with(path, &opts).map_err(Error::from)?)
}

fn vector(arg: &Option<String>, n: usize, what: &str, file: &PathBuf) -> anyhow::Result<Vec<f64>> {
    match arg {
        None => Ok(vec![0.0; n]),
        Some(s) => {
            let v = parse_list(s).map_err(|e| Error::Input(format!("--{what}: {e}")))?;
            if v.len() != n {
                return Err(Error::Input(format!(
                    "--{what}: expected {n} values (the movable joints of {}), got {}",
                    file.display(),
                    v.len()
                ))
                .into());
            }
            if let Some(k) = v.iter().position(|x| !x.is_finite()) {
                return Err(Error::Input(format!(
                    "--{what}: value {} is {}: every value must be a finite number",
                    k + 1,
                    v[k]
                ))
                .into());
            }
            Ok(v)
        }
    }
}

fn finite_or_inf<S: serde::Serializer>(v: &f64, s: S) -> Result<S::Ok, S::Error> {
    if v.is_finite() {
        s.serialize_f64(*v)
    } else {
        s.serialize_str("inf")
    }
}

/// Condition number of the 6 x 6 Jacobian block over joints `1..7` (or all six joints of a
/// six-joint robot); `inf` if the robot has fewer than six joints.
pub fn condition_number(j: &nalgebra::DMatrix<f64>) -> f64 {
    let n = j.ncols();
    if n < 6 {
        return f64::INFINITY;
    }
    let first = n - 6;
    let sv = j.columns(first, 6).into_owned().singular_values();
    sv.max() / sv.min()
}

/// `package_dirs`: the command line's `--package-path` roots.
pub fn run(cmd: ModelCmd, package_dirs: &[PathBuf]) -> anyhow::Result<()> {
    match cmd {
        ModelCmd::Check { urdf } => {
            let m = load(&urdf, package_dirs)?;
            let meshes: Vec<usize> = (m.description.links.iter())
                .flat_map(|l| &l.collision)
                .filter_map(|c| match &c.shape {
                    crate::model::Shape::Mesh(mesh) => Some(mesh.triangles.len()),
                    _ => None,
                })
                .collect();
            let read = if meshes.is_empty() {
                String::new()
            } else {
                let t: usize = meshes.iter().sum();
                format!(", {} collision meshes ({t} triangles)", meshes.len())
            };
            outln!(
                "{}: ok, robot '{}', {} movable joints ({}), {} links{read}",
                urdf.display(),
                m.name,
                m.nq(),
                m.joint_names().join(", "),
                m.frames.len()
            );
            Ok(())
        }
        ModelCmd::Inspect(a) => {
            let m = load(&a.urdf, package_dirs)?;
            let n = m.nq();
            let q = vector(&a.q, n, "q", &a.urdf)?;
            let qd = vector(&a.qd, n, "qd", &a.urdf)?;
            let name = match &a.frame {
                Some(f) => f.clone(),
                None if m.frame_id("segment").is_ok() => "segment".into(),
                None => {
                    let last = m.frames.last().map(|f| f.name.clone()).unwrap_or_default();
                    eprintln!(
                        "{}: no link 'segment': the frame is the last link, '{last}' (--frame to choose)",
                        a.urdf.display()
                    );
                    last
                }
            };
            let frame = m.frame_id(&name).map_err(|e| {
                let names: Vec<&str> = m.frames.iter().map(|f| f.name.as_str()).collect();
                Error::Input(format!(
                    "{}: --frame: {} (its links: {})",
                    a.urdf.display(),
                    e.issue,
                    names.join(", ")
                ))
            })?;
            let mut d = DynData::new(&m);
            let dm = crba(&m, &mut d, &q).clone();
            let (mut c, mut g, mut f) = (vec![0.0; n], vec![0.0; n], vec![0.0; n]);
            dynamics::coriolis(&m, &mut d, &q, &qd, &mut c);
            dynamics::gravity(&m, &mut d, &q, &mut g);
            m.friction(&qd, &mut f);
            let j = jacobian::frame_jacobian(&m, &mut d, &q, frame).clone();
            let x = dynamics::kinematics::frame_pose(&m, &d, frame);
            let jd = jacobian::frame_jdot_qdot(&m, &mut d, &q, &qd, frame);
            let rows = |mm: &nalgebra::DMatrix<f64>| {
                (0..mm.nrows())
                    .map(|r| mm.row(r).iter().copied().collect())
                    .collect()
            };
            let units = m
                .joints
                .iter()
                .map(|j| match j.kind {
                    crate::model::JointKind::Revolute => "rad",
                    crate::model::JointKind::Prismatic => "m",
                    crate::model::JointKind::Fixed => "-",
                })
                .collect();
            let out = Inspect {
                units,
                joint_names: m.joint_names().iter().map(|s| s.to_string()).collect(),
                q,
                qd,
                mass_matrix: rows(&dm),
                coriolis: c,
                gravity: g,
                friction: f,
                frame: name.clone(),
                jacobian: rows(&j),
                jdot_qdot: jd.iter().copied().collect(),
                segment_pose: Pose {
                    position: [x.pos.x, x.pos.y, x.pos.z],
                    rotation: [0, 1, 2].map(|r| [0, 1, 2].map(|k| x.rot[(r, k)])),
                },
                condition_number: condition_number(&j),
            };
            if a.json {
                outln!("{}", serde_json::to_string_pretty(&out)?);
            } else {
                print_text(&out);
            }
            Ok(())
        }
    }
}

fn print_text(o: &Inspect) {
    let v = |x: &[f64]| {
        x.iter()
            .map(|v| format!("{v:12.5}"))
            .collect::<Vec<_>>()
            .join(" ")
    };
    outln!("joints: {}", o.joint_names.join(", "));
    outln!("units:  {}", o.units.join(", "));
    outln!("q (rad or m):      {}", v(&o.q));
    outln!("qd (rad/s or m/s): {}", v(&o.qd));
    outln!("mass matrix D(q) (kg m^2 between revolute joints, kg m mixed, kg prismatic):");
    for r in &o.mass_matrix {
        outln!("  {}", v(r));
    }
    outln!("efforts below: N m (revolute) or N (prismatic)");
    outln!("coriolis C(q,qd)qd: {}", v(&o.coriolis));
    outln!("gravity phi(q):     {}", v(&o.gravity));
    outln!("friction Fv qd:     {}", v(&o.friction));
    outln!(
        "jacobian of '{}' (rows vx vy vz (m/s), wx wy wz (rad/s) per unit qd, in W):",
        o.frame
    );
    for r in &o.jacobian {
        outln!("  {}", v(r));
    }
    outln!("jdot_qdot (m/s^2, rad/s^2): {}", v(&o.jdot_qdot));
    outln!(
        "pose of '{}' in W: position (m) {}",
        o.frame,
        v(&o.segment_pose.position)
    );
    outln!("rotation matrix R_W (columns: the frame's axes in W):");
    for r in &o.segment_pose.rotation {
        outln!("  {}", v(r));
    }
    outln!("condition number (6x6 block): {:.3}", o.condition_number);
}
