//! Replays a finished run: the scene rebuilt from the run's scenario copy and posed from its
//! trace, sample by sample, for the Rerun recording ([`rerun`], behind the `rerun` feature)
//! and the plotters stills ([`stills`], always built).
//!
//! Where everything comes from (nothing is re-simulated):
//! - `DIR/scenario.toml`, the resolved scenario `run` and `compare` write next to the trace
//!   (its `urdf` relative to `DIR`): the URDF (the erector's `<visual>` shapes, else its `<collision>` ones; the model
//!   for forward kinematics), and through [`crate::scene::Layout`], the same geometry code
//!   the plant is built from, the segment sector, the ring (its pieces at their built,
//!   misaligned pose) and the thrust cylinders (their stroke-0 tip positions);
//! - `DIR/trace.csv`, read through the trace schema ([`crate::trace::schema`]): `q` (truth, posed through our forward kinematics
//!   on the nominal model, which is the URDF the rapier truth was built from), the true
//!   segment pose `seg_*` and the controller's estimate `est_*` (position in W, rotation
//!   vector of `R_WT(t) R_WT(0)ᵀ`), the tips' strokes, each contact source's force on the
//!   segment and application point (W), the sensed wrench in C, S, face angle and gap.
//!
//! Frames: W tunnel frame (+y along the tunnel towards the ring, +z up); T segment frame at
//! its COG; C constraint frame (origin at the acting tips' midpoint, x radial, y thrust,
//! z = x × y, [`crate::scene::constraint_frame`]). The ring face is drawn at its built
//! pose: on its axial mount (engine mode) it moves by force / `ring.mount_stiffness_n_m`,
//! well under a millimetre, which the trace does not record.
mod draw2d;
pub mod stills;

#[cfg(feature = "rerun")]
pub mod rerun;

pub mod mesh;
mod snapshot;

pub use snapshot::Snapshot;

pub use mesh::{box_mesh, cylinder_mesh, sector_mesh, sphere_mesh, LinkShape, Mesh};

use crate::dynamics::DynData;
use crate::error::Error;
use crate::model::{Iso, RobotModel};
use crate::report::criteria;
use crate::scene::{RingGeometry, Sector};
use crate::trace::{Mode, Trace};
use crate::Real;
use nalgebra::Vector3;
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
    Error::Input(msg).into()
}

/// The run directories under `dir`: `dir` itself when it holds a `trace.csv` (a `run`), or
/// its `engine/` and `analytic/` (a `compare`), labelled by contact mode.
pub fn run_dirs(dir: &Path) -> anyhow::Result<Vec<(String, PathBuf)>> {
    let is_run = |d: &Path| {
        [
            "summary.json",
            "trace.csv",
            "trace.csv.unfinished",
            "trace.csv.partial",
        ]
        .iter()
        .any(|f| d.join(f).is_file())
    };
    if is_run(dir) {
        // a finished run only: its manifest checked against the files beside it
        crate::output::check_run_dir(dir)?;
        let label = summary_contact(dir).unwrap_or_else(|| "run".into());
        return Ok(vec![(label, dir.to_path_buf())]);
    }
    let both: Vec<(String, PathBuf)> = ["engine", "analytic"]
        .iter()
        .map(|m| (m.to_string(), dir.join(m)))
        .filter(|(_, d)| is_run(d))
        .collect();
    if !both.is_empty() {
        // a compare directory: its manifest and both halves, each of its own mode
        crate::output::check_compare_dir(dir)?;
    }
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
    let text =
        crate::error::input::read_text(&dir.join("summary.json"), crate::error::input::TOML_MAX)
            .ok()?;
    let v: serde_json::Value = serde_json::from_str(&text).ok()?;
    v.get(key)?.as_str().map(String::from)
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
    /// The URDF the model was read from.
    pub urdf: PathBuf,
    pub link_names: Vec<String>,
    pub link_shapes: Vec<LinkShape>,
    /// Links drawn otherwise than their URDF says (a visual mesh that cannot be read), one
    /// line each, for the command to print.
    pub notes: Vec<String>,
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

/// A run: its scene and its trace.
pub struct Replay {
    pub scene: Scene,
    pub trace: Trace,
}

impl Replay {
    /// Loads the run in `dir` (its `scenario.toml` and `trace.csv`).
    pub fn load(label: &str, dir: &Path) -> anyhow::Result<Replay> {
        Replay::load_at_most(label, dir, usize::MAX)
    }

    /// As [`Self::load`], the trace thinned to about `max_rows` rows (for stills: memory
    /// bounded by the figure, not by the trace).
    pub fn load_at_most(label: &str, dir: &Path, max_rows: usize) -> anyhow::Result<Replay> {
        Replay::load_with(label, dir, max_rows, &[])
    }

    /// As [`Self::load_at_most`], the URDF's packages also searched in `package_dirs` (after
    /// the run's own `robot.package_paths`: the command line's `--package-path`).
    pub fn load_with(
        label: &str,
        dir: &Path,
        max_rows: usize,
        package_dirs: &[PathBuf],
    ) -> anyhow::Result<Replay> {
        let crate::sim::RunStart {
            sc,
            sc_path,
            urdf,
            model,
            segment_frame,
            X_WT0,
            layout,
        } = crate::sim::RunStart::of_with(dir, package_dirs)?;
        let trace = Trace::read_at_most(&dir.join("trace.csv"), max_rows)?;
        let n_tips = trace.n_tips();
        if n_tips != layout.acting().count() || trace.schema.joints.len() != model.nq() {
            return Err(input(format!(
                "{}: {} tips and {} joints traced, but {} gives {} acting cylinders and {} joints: the trace is not this scenario's",
                trace.path.display(),
                n_tips,
                trace.schema.joints.len(),
                sc_path.display(),
                layout.acting().count(),
                model.nq()
            )));
        }
        if trace.is_empty() {
            return Err(input(format!("{}: no samples", trace.path.display())));
        }
        let mut a = 0;
        let cylinders = layout
            .cylinders
            .iter()
            .map(|c| CylinderView {
                index: c.index,
                p0_W: c.p0_W,
                acting: c.acts.then(|| {
                    a += 1;
                    a - 1
                }),
            })
            .collect();
        let (link_shapes, notes) = mesh::link_shapes(&model.description);
        let scene = Scene {
            label: label.into(),
            dir: dir.into(),
            link_names: model
                .description
                .links
                .iter()
                .map(|l| l.name.clone())
                .collect(),
            link_shapes,
            notes,
            urdf,
            segment_frame,
            sector: layout.sector,
            pieces: layout.pieces,
            X_WT0,
            ring: layout.ring.clone(),
            cylinders,
            tip_radius_m: sc.cylinders.tip_radius_m,
            stroke_m: sc.cylinders.stroke_m,
            model,
            scenario_hash: summary_field(dir, "scenario_hash")
                .unwrap_or_else(|| crate::scenario::scenario_hash(&sc)),
            scenario: sc,
        };
        Ok(Replay { scene, trace })
    }

    /// A fresh scratch for [`Self::snapshot`].
    pub fn scratch(&self) -> DynData {
        DynData::new(&self.scene.model)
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
        let first = |m: Mode| modes.iter().position(|x| *x == m);
        let (tips, ring) = (first(Mode::Tips), first(Mode::Ring));
        let contact = tips.into_iter().chain(ring).min();
        let mut out = Vec::new();
        if contact.is_none_or(|c| c > 0) {
            out.push(("free", contact.unwrap_or(n) / 2));
        }
        if let Some(t) = tips {
            out.push(("tips", (t + ring.unwrap_or(n)) / 2));
        }
        if let Some(r) = ring {
            let fa = self.trace.cols.face_angle();
            let aligned = (r..n)
                .find(|&i| self.trace.rows[i][fa] < criteria::FACE_ANGLE_MAX_RAD)
                .unwrap_or(n);
            out.push(("ring", (r + aligned) / 2));
        }
        out
    }
}
