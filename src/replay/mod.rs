//! Replays a finished run: the scene rebuilt from the run's scenario copy and posed from its
//! trace, sample by sample, for the Rerun recording ([`rerun`], behind the `rerun` feature)
//! and the plotters stills ([`stills`], always built).
//!
//! Where everything comes from (nothing is re-simulated):
//! - `DIR/scenario.toml`, the resolved scenario `run` and `compare` write next to the trace
//!   (its `urdf` relative to `DIR`): the URDF (the erector's `<collision>` shapes, the nominal
//!   model for forward kinematics), the segment sector, the ring (8 pieces at their built,
//!   misaligned pose) and the 16 thrust cylinders (their stroke-0 tip positions);
//! - `DIR/trace.csv`, read by column name: `q` (truth, posed through our forward kinematics
//!   on the nominal model, which is the URDF the rapier truth was built from), the true
//!   segment pose `seg_*` and the controller's estimate `est_*` (position in W, rotation
//!   vector of `R_WT(t) R_WT(0)ᵀ`), the tips' strokes, each contact source's force on the
//!   segment and application point (W), the sensed wrench in C, S, face angle and gap.
//!
//! Frames: W tunnel frame (+y along the tunnel towards the ring, +z up); T segment frame at
//! its COG; C constraint frame (origin at the acting tips' midpoint, x radial, y thrust,
//! z = x × y, [`crate::control::constraint_frame`]). The ring face is drawn at its built
//! pose: on its axial mount (engine mode) it moves by force / `ring.mount_stiffness_n_m`,
//! well under a millimetre, which the trace does not record.
pub mod stills;

#[cfg(feature = "rerun")]
pub mod rerun;

use crate::cli::InputError;
use crate::dynamics::{kinematics, DynData};
use crate::model::{Iso, RobotModel};
use crate::scene::{RingGeometry, Sector};
use crate::Real;
use nalgebra::{Matrix3, Point3, Rotation3, Translation3, UnitQuaternion, Vector3};
use std::collections::HashMap;
use std::path::{Path, PathBuf};

type V3 = Vector3<Real>;

/// The one-line message of a replay asked for in a build without the `rerun` feature.
pub fn feature_missing(dir: &Path) -> String {
    format!(
        "replay needs the `rerun` feature: cargo run --release --features rerun -- replay {}",
        dir.display()
    )
}

/// Whether this build can write Rerun recordings.
pub const HAS_RERUN: bool = cfg!(feature = "rerun");

fn input(msg: String) -> anyhow::Error {
    InputError(msg).into()
}

/// The run directories under `dir`: `dir` itself when it holds a `trace.csv` (a `run`), or
/// its `engine/` and `analytic/` (a `compare`), labelled by contact mode.
pub fn run_dirs(dir: &Path) -> anyhow::Result<Vec<(String, PathBuf)>> {
    if dir.join("trace.csv").is_file() {
        let label = summary_contact(dir).unwrap_or_else(|| "run".into());
        return Ok(vec![(label, dir.to_path_buf())]);
    }
    let both: Vec<(String, PathBuf)> = ["engine", "analytic"]
        .iter()
        .map(|m| (m.to_string(), dir.join(m)))
        .filter(|(_, d)| d.join("trace.csv").is_file())
        .collect();
    if both.is_empty() {
        if !dir.is_dir() {
            return Err(input(format!("{}: no such directory", dir.display())));
        }
        return Err(input(format!(
            "{}: no trace.csv (nor engine/trace.csv, analytic/trace.csv of a compare); write one with `erector run SCENARIO --out {}`",
            dir.join("trace.csv").display(),
            dir.display()
        )));
    }
    Ok(both)
}

fn summary_contact(dir: &Path) -> Option<String> {
    summary_field(dir, "contact")
}

fn summary_field(dir: &Path, key: &str) -> Option<String> {
    let text = std::fs::read_to_string(dir.join("summary.json")).ok()?;
    let v: serde_json::Value = serde_json::from_str(&text).ok()?;
    v.get(key)?.as_str().map(String::from)
}

/// A trace read whole, columns addressed by name.
pub struct Trace {
    pub path: PathBuf,
    pub header: Vec<String>,
    index: HashMap<String, usize>,
    /// Row-major numbers; the `mode` column is NaN here, its labels are in `modes`.
    pub rows: Vec<Vec<Real>>,
    pub modes: Vec<String>,
}

impl Trace {
    pub fn read(path: &Path) -> anyhow::Result<Trace> {
        let text = std::fs::read_to_string(path)
            .map_err(|e| input(format!("{}: cannot read the file: {e}", path.display())))?;
        let mut lines = text.lines();
        let header: Vec<String> = lines
            .next()
            .unwrap_or_default()
            .split(',')
            .map(String::from)
            .collect();
        let index: HashMap<String, usize> = header
            .iter()
            .enumerate()
            .map(|(i, h)| (h.clone(), i))
            .collect();
        let mode_col = index.get("mode").copied();
        let mut rows = Vec::new();
        let mut modes = Vec::new();
        for (n, line) in lines.enumerate() {
            if line.is_empty() {
                continue;
            }
            let cells: Vec<&str> = line.split(',').collect();
            if cells.len() != header.len() {
                return Err(input(format!(
                    "{}: line {}: {} values for {} columns",
                    path.display(),
                    n + 2,
                    cells.len(),
                    header.len()
                )));
            }
            let mut row = Vec::with_capacity(cells.len());
            for (i, c) in cells.iter().enumerate() {
                if Some(i) == mode_col {
                    modes.push(c.to_string());
                    row.push(Real::NAN);
                    continue;
                }
                row.push(c.parse::<Real>().map_err(|_| {
                    input(format!(
                        "{}: line {}: column {}: '{c}' is not a number",
                        path.display(),
                        n + 2,
                        header[i]
                    ))
                })?);
            }
            rows.push(row);
        }
        if mode_col.is_none() {
            modes = vec![String::new(); rows.len()];
        }
        let t = Trace {
            path: path.into(),
            header,
            index,
            rows,
            modes,
        };
        t.col("t_s")?;
        Ok(t)
    }

    /// Index of column `name`, or a bad-input error naming the file.
    pub fn col(&self, name: &str) -> anyhow::Result<usize> {
        self.index
            .get(name)
            .copied()
            .ok_or_else(|| input(format!("{}: no column '{name}'", self.path.display())))
    }

    /// Index of the one column whose name starts with `prefix` (`q3_` finds `q3_m`).
    pub fn col_prefix(&self, prefix: &str) -> anyhow::Result<usize> {
        self.header
            .iter()
            .position(|h| h.starts_with(prefix))
            .ok_or_else(|| {
                input(format!(
                    "{}: no column starting with '{prefix}'",
                    self.path.display()
                ))
            })
    }

    pub fn has(&self, name: &str) -> bool {
        self.index.contains_key(name)
    }

    pub fn len(&self) -> usize {
        self.rows.len()
    }

    pub fn is_empty(&self) -> bool {
        self.rows.is_empty()
    }

    /// The whole column `name`.
    pub fn column(&self, name: &str) -> anyhow::Result<Vec<Real>> {
        let i = self.col(name)?;
        Ok(self.rows.iter().map(|r| r[i]).collect())
    }

    pub fn times(&self) -> Vec<Real> {
        let i = self.index["t_s"];
        self.rows.iter().map(|r| r[i]).collect()
    }

    /// Number of acting tips traced (`tip0_fx_n`, `tip1_fx_n`, ...).
    pub fn n_tips(&self) -> usize {
        (0..)
            .take_while(|k| self.has(&format!("tip{k}_fx_n")))
            .count()
    }
}

/// A convex, planar polygon mesh (faces as vertex index loops, counter-clockwise seen from
/// outside), in the frame of whatever it belongs to.
#[derive(Debug, Clone, Default)]
pub struct Mesh {
    pub vertices: Vec<V3>,
    pub faces: Vec<Vec<usize>>,
}

impl Mesh {
    /// Adds a face from points, flipped if needed so that its normal points along `outward`.
    fn face(&mut self, pts: &[V3], outward: &V3) {
        let n = (pts[1] - pts[0]).cross(&(pts[2] - pts[0]));
        let base = self.vertices.len();
        let mut idx: Vec<usize> = (base..base + pts.len()).collect();
        if n.dot(outward) < 0.0 {
            idx.reverse();
        }
        self.vertices.extend_from_slice(pts);
        self.faces.push(idx);
    }

    pub fn transformed(&self, x: &Iso) -> Mesh {
        Mesh {
            vertices: self
                .vertices
                .iter()
                .map(|v| x.transform_point(&Point3::from(*v)).coords)
                .collect(),
            faces: self.faces.clone(),
        }
    }

    pub fn append(&mut self, other: &Mesh) {
        let base = self.vertices.len();
        self.vertices.extend_from_slice(&other.vertices);
        self.faces.extend(
            other
                .faces
                .iter()
                .map(|f| f.iter().map(|i| i + base).collect()),
        );
    }

    /// Unit normal of face `f` (Newell's method).
    pub fn normal(&self, f: &[usize]) -> V3 {
        let mut n = V3::zeros();
        for (k, &i) in f.iter().enumerate() {
            let a = self.vertices[i];
            let b = self.vertices[f[(k + 1) % f.len()]];
            n += a.cross(&b);
        }
        n.try_normalize(1e-15).unwrap_or_else(V3::z)
    }

    /// Flat-shaded triangles: (positions, normals, triangle indices), each face's vertices
    /// its own so that every triangle carries its face normal.
    pub fn triangles(&self) -> (Vec<[f32; 3]>, Vec<[f32; 3]>, Vec<[u32; 3]>) {
        let (mut p, mut n, mut t) = (Vec::new(), Vec::new(), Vec::new());
        for f in &self.faces {
            let nf = self.normal(f);
            let base = p.len() as u32;
            for &i in f {
                let v = self.vertices[i];
                p.push([v.x as f32, v.y as f32, v.z as f32]);
                n.push([nf.x as f32, nf.y as f32, nf.z as f32]);
            }
            for k in 1..f.len() as u32 - 1 {
                t.push([base, base + k, base + k + 1]);
            }
        }
        (p, n, t)
    }
}

/// A box of half extents `h` centred at the origin.
pub fn box_mesh(h: &V3) -> Mesh {
    let mut m = Mesh::default();
    for axis in 0..3 {
        for s in [-1.0, 1.0] {
            let (u, w) = ((axis + 1) % 3, (axis + 2) % 3);
            let mut out = V3::zeros();
            out[axis] = s;
            let pts: Vec<V3> = [(-1.0, -1.0), (1.0, -1.0), (1.0, 1.0), (-1.0, 1.0)]
                .iter()
                .map(|&(a, b)| {
                    let mut p = V3::zeros();
                    p[axis] = s * h[axis];
                    p[u] = a * h[u];
                    p[w] = b * h[w];
                    p
                })
                .collect();
            m.face(&pts, &out);
        }
    }
    m
}

/// A cylinder of radius `r` along local z from `-half` to `+half` (`sides` facets).
pub fn cylinder_mesh(r: Real, half: Real, sides: usize) -> Mesh {
    let mut m = Mesh::default();
    let ring = |z: Real| -> Vec<V3> {
        (0..sides)
            .map(|k| {
                let a = std::f64::consts::TAU * k as Real / sides as Real;
                V3::new(r * a.cos(), r * a.sin(), z)
            })
            .collect()
    };
    let (lo, hi) = (ring(-half), ring(half));
    for k in 0..sides {
        let j = (k + 1) % sides;
        let mid = (lo[k] + lo[j]) / 2.0;
        m.face(&[lo[k], lo[j], hi[j], hi[k]], &V3::new(mid.x, mid.y, 0.0));
    }
    m.face(&hi, &V3::z());
    m.face(&lo, &-V3::z());
    m
}

/// A sphere of radius `r` (latitude-longitude facets).
pub fn sphere_mesh(r: Real, n: usize) -> Mesh {
    let mut m = Mesh::default();
    let p = |i: usize, j: usize| {
        let th = std::f64::consts::PI * i as Real / n as Real;
        let ph = std::f64::consts::TAU * j as Real / (2 * n) as Real;
        V3::new(th.sin() * ph.cos(), th.sin() * ph.sin(), th.cos()) * r
    };
    for i in 0..n {
        for j in 0..2 * n {
            let q = [p(i, j), p(i + 1, j), p(i + 1, j + 1), p(i, j + 1)];
            let out = (q[0] + q[2]) / 2.0;
            if i == 0 {
                m.face(&[q[0], q[1], q[2]], &out);
            } else if i + 1 == n {
                m.face(&[q[0], q[1], q[3]], &out);
            } else {
                m.face(&q, &out);
            }
        }
    }
    m
}

/// A hollow-cylinder sector in its own frame (T axes: x radial, y axial, z tangential,
/// origin at the COG), `pieces` facets along the arcs.
pub fn sector_mesh(s: &Sector, pieces: usize) -> Mesh {
    let mut m = Mesh::default();
    let th: Vec<Real> = s.piece_angles(pieces.max(1)).collect();
    let hw = s.w / 2.0;
    let axis = V3::new(-s.x_c(), 0.0, 0.0); // the tunnel axis in T
    for a in th.windows(2) {
        let (t0, t1) = (a[0], a[1]);
        let radial = s.point(1.0, (t0 + t1) / 2.0, 0.0) - axis;
        for (r, out) in [(s.r2, radial), (s.r1, -radial)] {
            m.face(
                &[
                    s.point(r, t0, -hw),
                    s.point(r, t1, -hw),
                    s.point(r, t1, hw),
                    s.point(r, t0, hw),
                ],
                &out,
            );
        }
        for y in [-hw, hw] {
            m.face(
                &[
                    s.point(s.r1, t0, y),
                    s.point(s.r2, t0, y),
                    s.point(s.r2, t1, y),
                    s.point(s.r1, t1, y),
                ],
                &V3::new(0.0, y, 0.0),
            );
        }
    }
    for (t, sign) in [(th[0], -1.0), (th[th.len() - 1], 1.0)] {
        let tangent = V3::new(-t.sin(), 0.0, t.cos()) * sign;
        m.face(
            &[
                s.point(s.r1, t, -hw),
                s.point(s.r2, t, -hw),
                s.point(s.r2, t, hw),
                s.point(s.r1, t, hw),
            ],
            &tangent,
        );
    }
    m
}

/// One URDF `<collision>` shape as a mesh in its link's frame.
pub struct LinkShape {
    /// URDF link index (= frame index of the model).
    pub link: usize,
    pub name: String,
    pub mesh: Mesh,
}

fn urdf_shapes(robot: &urdf_rs::Robot) -> Vec<LinkShape> {
    let mut out = Vec::new();
    for (l, link) in robot.links.iter().enumerate() {
        for c in &link.collision {
            use urdf_rs::Geometry::*;
            let mesh = match &c.geometry {
                Box { size } => box_mesh(&(V3::new(size.0[0], size.0[1], size.0[2]) * 0.5)),
                Cylinder { radius, length } => cylinder_mesh(*radius, length / 2.0, 24),
                Capsule { radius, length } => {
                    // drawn as its cylinder with the caps' length
                    cylinder_mesh(*radius, length / 2.0 + radius, 24)
                }
                Sphere { radius } => sphere_mesh(*radius, 8),
                Mesh { .. } => continue,
            };
            let o = &c.origin;
            let x = Iso::from_parts(
                Translation3::new(o.xyz.0[0], o.xyz.0[1], o.xyz.0[2]),
                UnitQuaternion::from_euler_angles(o.rpy.0[0], o.rpy.0[1], o.rpy.0[2]),
            );
            out.push(LinkShape {
                link: l,
                name: link.name.clone(),
                mesh: mesh.transformed(&x),
            });
        }
    }
    out
}

/// One thrust cylinder as drawn: its barrel from `base_W` to the stroke-0 tip position and,
/// for the acting ones, the trace's stroke.
pub struct CylinderView {
    pub index: usize,
    /// Tip (ball centre) at stroke 0 (W).
    pub p0_W: V3,
    /// Position in the trace's `tipK` / `cylK` columns, if it acts on the segment.
    pub acting: Option<usize>,
}

/// A run's static scene.
pub struct Scene {
    pub label: String,
    pub dir: PathBuf,
    pub scenario: crate::scenario::Scenario,
    /// The run's `scenario_hash` (from its summary.json; else the copy's own hash).
    pub scenario_hash: String,
    pub model: RobotModel,
    pub link_names: Vec<String>,
    pub link_shapes: Vec<LinkShape>,
    pub segment_frame: usize,
    pub sector: Sector,
    pub pieces: usize,
    /// The segment frame T at t = 0 (W).
    pub X_WT0: Iso,
    pub ring: RingGeometry,
    pub cylinders: Vec<CylinderView>,
    pub tip_radius_m: Real,
    pub stroke_m: Real,
}

/// Everything posed at one controller sample (W).
pub struct Snapshot {
    pub t_s: Real,
    pub mode: String,
    /// Pose of every URDF link (by link index).
    pub links_W: Vec<Iso>,
    pub segment_W: Iso,
    pub estimate_W: Iso,
    /// Tip (ball centre) of every cylinder, idle ones at stroke 0.
    pub tips_W: Vec<V3>,
    /// Contact forces on the segment: (name, application point, force) for the ring and
    /// each acting tip.
    pub contacts: Vec<(String, V3, V3)>,
    /// The constraint frame C: origin and axes (columns x, y, z) in W.
    pub p_WC: V3,
    pub R_WC: Matrix3<Real>,
    /// The sensed wrench (environment on the segment, torque about the segment's COG),
    /// turned from C into W.
    pub sensor_force_W: V3,
    pub sensor_torque_W: V3,
    /// The same in C (the trace's `sensor_C_*`).
    pub sensor_C: [Real; 6],
    pub face_angle_rad: Real,
    pub face_gap_m: Real,
}

impl Snapshot {
    /// Whether every pose is finite (a diverged run's last rows may not be).
    pub fn finite(&self) -> bool {
        let ok = |x: &Iso| {
            x.translation.vector.iter().all(|v| v.is_finite())
                && x.rotation.coords.iter().all(|v| v.is_finite())
        };
        self.links_W.iter().all(ok) && ok(&self.segment_W) && ok(&self.estimate_W)
    }
}

/// A run: its scene and its trace.
pub struct Replay {
    pub scene: Scene,
    pub trace: Trace,
    cols: Cols,
}

/// Column indices used per sample.
struct Cols {
    t: usize,
    q: [usize; 7],
    seg: [usize; 6],
    est: [usize; 6],
    sensor: [usize; 6],
    /// ring, tip0.. : fx fy fz px py pz
    sources: Vec<(String, [usize; 6])>,
    strokes: Vec<usize>,
    face_angle: usize,
    face_gap: usize,
}

/// Writes the scenario copy `dir/scenario.toml` that replays read: the resolved scenario
/// (overrides, seed and contact mode applied) with its `urdf` made relative to `dir`
/// (absolute when no relative path exists), so `erector run dir/scenario.toml` runs it again.
pub fn write_scenario_copy(
    sc: &crate::scenario::Scenario,
    urdf: &Path,
    dir: &Path,
) -> anyhow::Result<()> {
    let mut copy = sc.clone();
    copy.urdf = relative_to(urdf, dir)
        .or_else(|| std::fs::canonicalize(urdf).ok())
        .unwrap_or_else(|| urdf.to_path_buf())
        .to_string_lossy()
        .into_owned();
    let text = format!(
        "# The resolved scenario of this run, written by erector (overrides applied; `urdf`\n# relative to this directory where one exists). scenario_hash of the run: {}.\n{}",
        crate::scenario::scenario_hash(sc),
        toml::to_string(&copy)?
    );
    let tmp = dir.join("scenario.toml.partial");
    std::fs::write(&tmp, text)?;
    std::fs::rename(&tmp, dir.join("scenario.toml"))?;
    Ok(())
}

/// `path` relative to directory `base` (both made absolute first).
fn relative_to(path: &Path, base: &Path) -> Option<PathBuf> {
    let p = std::fs::canonicalize(path).ok()?;
    let b = std::fs::canonicalize(base).ok()?;
    let pc: Vec<_> = p.components().collect();
    let bc: Vec<_> = b.components().collect();
    let common = pc.iter().zip(&bc).take_while(|(a, b)| a == b).count();
    if common <= 1 {
        return None; // only the root in common: absolute is clearer
    }
    let mut out = PathBuf::new();
    for _ in common..bc.len() {
        out.push("..");
    }
    for c in &pc[common..] {
        out.push(c);
    }
    Some(out)
}

impl Replay {
    /// Loads the run in `dir` (its `scenario.toml` and `trace.csv`).
    pub fn load(label: &str, dir: &Path) -> anyhow::Result<Replay> {
        let sc_path = dir.join("scenario.toml");
        if !sc_path.is_file() {
            return Err(input(format!(
                "{}: missing: the run's scenario copy, written by `erector run`/`compare` since the replay was added; run the scenario again with --out {}",
                sc_path.display(),
                dir.display()
            )));
        }
        let sc = crate::scenario::load_scenario(&sc_path, &[]).map_err(|e| input(e.to_string()))?;
        let urdf = crate::sim::setup::resolve_urdf(&sc, &sc_path);
        let robot = crate::model::read_urdf(&urdf).map_err(|e| input(e.to_string()))?;
        let built = crate::sim::build(&sc, &urdf).map_err(|e| input(e.to_string()))?;
        let trace = Trace::read(&dir.join("trace.csv"))?;
        let n_tips = trace.n_tips();
        if n_tips != built.env.acting.len() {
            return Err(input(format!(
                "{}: {} tips traced, but {} gives {} acting cylinders: the trace is not this scenario's",
                trace.path.display(),
                n_tips,
                sc_path.display(),
                built.env.acting.len()
            )));
        }
        let env = &built.env;
        let cylinders = env
            .tips
            .iter()
            .enumerate()
            .map(|(k, t)| CylinderView {
                index: t.cylinder.index,
                p0_W: t.cylinder.p0_W,
                acting: env.acting.iter().position(|&a| a == k),
            })
            .collect();
        let scene = Scene {
            label: label.into(),
            dir: dir.into(),
            link_names: built
                .nominal
                .description
                .links
                .iter()
                .map(|l| l.name.clone())
                .collect(),
            link_shapes: urdf_shapes(&robot),
            segment_frame: built.segment_frame,
            sector: env.sector,
            pieces: env.pieces,
            X_WT0: env.segment_pose(&built.plant),
            ring: env.ring.clone(),
            cylinders,
            tip_radius_m: sc.cylinders.tip_radius_m,
            stroke_m: sc.cylinders.stroke_m,
            model: built.nominal.clone(),
            scenario_hash: summary_field(dir, "scenario_hash")
                .unwrap_or_else(|| crate::scenario::scenario_hash(&sc)),
            scenario: sc,
        };
        let six = |p: &str, names: [&str; 6]| -> anyhow::Result<[usize; 6]> {
            let mut o = [0; 6];
            for (k, n) in names.iter().enumerate() {
                o[k] = trace.col(&format!("{p}{n}"))?;
            }
            Ok(o)
        };
        let pose = ["x_m", "y_m", "z_m", "rotx_rad", "roty_rad", "rotz_rad"];
        let force = ["fx_n", "fy_n", "fz_n", "px_m", "py_m", "pz_m"];
        let mut q = [0; 7];
        for (k, slot) in q.iter_mut().enumerate() {
            *slot = trace.col_prefix(&format!("q{k}_"))?;
        }
        let mut sources = vec![("ring".to_string(), six("ring_", force)?)];
        let mut strokes = Vec::new();
        for k in 0..n_tips {
            sources.push((format!("tip{k}"), six(&format!("tip{k}_"), force)?));
            strokes.push(trace.col(&format!("cyl{k}_stroke_m"))?);
        }
        let cols = Cols {
            t: trace.col("t_s")?,
            q,
            seg: six("seg_", pose)?,
            est: six("est_", pose)?,
            sensor: six(
                "sensor_C_",
                ["fx_n", "fy_n", "fz_n", "tx_nm", "ty_nm", "tz_nm"],
            )?,
            sources,
            strokes,
            face_angle: trace.col("face_angle_rad")?,
            face_gap: trace.col("face_gap_m")?,
        };
        if trace.is_empty() {
            return Err(input(format!("{}: no samples", trace.path.display())));
        }
        Ok(Replay { scene, trace, cols })
    }

    /// A fresh scratch for [`Self::snapshot`].
    pub fn scratch(&self) -> DynData {
        DynData::new(&self.scene.model)
    }

    /// The scene at trace row `i`.
    pub fn snapshot(&self, i: usize, data: &mut DynData) -> Snapshot {
        let r = &self.trace.rows[i];
        let c = &self.cols;
        let s = &self.scene;
        let q: Vec<Real> = c.q.iter().map(|&k| r[k]).collect();
        let links_W = if q.iter().all(|v| v.is_finite()) {
            kinematics::forward_kinematics(&s.model, data, &q);
            (0..s.model.frames.len())
                .map(|f| {
                    let x = kinematics::frame_pose(&s.model, data, f);
                    Iso::from_parts(
                        Translation3::from(x.pos),
                        UnitQuaternion::from_rotation_matrix(&Rotation3::from_matrix_unchecked(
                            x.rot,
                        )),
                    )
                })
                .collect()
        } else {
            vec![
                Iso::from_parts(
                    Translation3::new(Real::NAN, 0.0, 0.0),
                    UnitQuaternion::identity()
                );
                s.model.frames.len()
            ]
        };
        let pose = |k: &[usize; 6]| {
            let p = V3::new(r[k[0]], r[k[1]], r[k[2]]);
            let rv = V3::new(r[k[3]], r[k[4]], r[k[5]]);
            Iso::from_parts(
                Translation3::from(p),
                UnitQuaternion::from_scaled_axis(rv) * s.X_WT0.rotation,
            )
        };
        let segment_W = pose(&c.seg);
        let estimate_W = pose(&c.est);
        let tips_W: Vec<V3> = s
            .cylinders
            .iter()
            .map(|cyl| match cyl.acting {
                Some(a) => cyl.p0_W + V3::y() * r[c.strokes[a]],
                None => cyl.p0_W,
            })
            .collect();
        let acting_tips: Vec<V3> = s
            .cylinders
            .iter()
            .zip(&tips_W)
            .filter(|(cyl, _)| cyl.acting.is_some())
            .map(|(_, p)| *p)
            .collect();
        let (p_WC, R_WC) =
            crate::control::constraint_frame(&acting_tips, &segment_W.translation.vector);
        let contacts = c
            .sources
            .iter()
            .map(|(n, k)| {
                (
                    n.clone(),
                    V3::new(r[k[3]], r[k[4]], r[k[5]]),
                    V3::new(r[k[0]], r[k[1]], r[k[2]]),
                )
            })
            .collect();
        let w: [Real; 6] = std::array::from_fn(|k| r[c.sensor[k]]);
        Snapshot {
            t_s: r[c.t],
            mode: self.trace.modes[i].clone(),
            links_W,
            segment_W,
            estimate_W,
            tips_W,
            contacts,
            p_WC,
            R_WC,
            sensor_force_W: R_WC * V3::new(w[0], w[1], w[2]),
            sensor_torque_W: R_WC * V3::new(w[3], w[4], w[5]),
            sensor_C: w,
            face_angle_rad: r[c.face_angle],
            face_gap_m: r[c.face_gap],
        }
    }

    /// The ring's 8 pieces as meshes in W (at the built pose).
    pub fn ring_meshes(&self) -> Vec<Mesh> {
        let s = &self.scene;
        let m = sector_mesh(&s.ring.sector, s.pieces.max(4));
        s.ring
            .pieces
            .iter()
            .map(|p| m.transformed(&(s.ring.X_WR * p.X_RP)))
            .collect()
    }

    /// The sector's outline in its own frame: the four arcs (inner and outer radius, both
    /// faces) and the edges at the two ends, as polylines (the estimate's ghost).
    pub fn segment_outline(&self) -> Vec<Vec<V3>> {
        let s = &self.scene.sector;
        let hw = s.w / 2.0;
        let th: Vec<Real> = s.piece_angles(48).collect();
        let mut out = Vec::new();
        for r in [s.r1, s.r2] {
            for y in [-hw, hw] {
                out.push(th.iter().map(|&t| s.point(r, t, y)).collect());
            }
        }
        for t in [th[0], th[th.len() - 1]] {
            out.push(vec![
                s.point(s.r1, t, -hw),
                s.point(s.r2, t, -hw),
                s.point(s.r2, t, hw),
                s.point(s.r1, t, hw),
                s.point(s.r1, t, -hw),
            ]);
        }
        out
    }

    /// The segment as a mesh in T.
    pub fn segment_mesh(&self) -> Mesh {
        sector_mesh(&self.scene.sector, self.scene.pieces.max(4))
    }

    /// Barrel of a thrust cylinder in W: a 0.1 m-radius tube behind the tip, from the
    /// tip's stroke-0 position back by the stroke plus 0.3 m.
    pub fn barrel(&self, cyl: &CylinderView) -> (V3, V3, Real) {
        let front = cyl.p0_W - V3::y() * self.scene.tip_radius_m;
        let back = front - V3::y() * (self.scene.stroke_m + 0.3);
        (back, front, 0.1)
    }

    /// Rows of the three phases shown by the stills: halfway to the first tip contact (free
    /// motion), halfway from it to the first ring contact (the tips pushing), and halfway
    /// from the ring contact to the first sample after it with a face angle under 0.005 rad
    /// (turning flush; the rest of the run when it never aligns). A phase the run never
    /// reaches is left out.
    pub fn phase_rows(&self) -> Vec<(&'static str, usize)> {
        let modes = &self.trace.modes;
        let n = self.trace.len();
        let first = |m: &str| modes.iter().position(|x| x == m);
        let (tips, ring) = (first("tips"), first("ring"));
        let contact = tips.into_iter().chain(ring).min();
        let mut out = Vec::new();
        if contact.is_none_or(|c| c > 0) {
            out.push(("free", contact.unwrap_or(n) / 2));
        }
        if let Some(t) = tips {
            out.push(("tips", (t + ring.unwrap_or(n)) / 2));
        }
        if let Some(r) = ring {
            let fa = self.cols.face_angle;
            let aligned = (r..n)
                .find(|&i| self.trace.rows[i][fa] < 0.005)
                .unwrap_or(n);
            out.push(("ring", (r + aligned) / 2));
        }
        out
    }
}
