//! What a finished run's directory says about its start (`DIR/scenario.toml`): read by the
//! replay and the figures, which simulate nothing.
use crate::dynamics::{kinematics, DynData};
use crate::error::Error;
use crate::model::{Iso, RobotModel};
use crate::scene::Layout;
use nalgebra::{Rotation3, Translation3, UnitQuaternion};
use std::path::{Path, PathBuf};

fn input(msg: String) -> anyhow::Error {
    anyhow::Error::from(Error::Input(msg))
}

/// A kinematics pose as an isometry.
pub(crate) fn iso(x: &crate::dynamics::Xform) -> Iso {
    Iso::from_parts(
        Translation3::from(x.pos),
        UnitQuaternion::from_rotation_matrix(&Rotation3::from_matrix_unchecked(x.rot)),
    )
}

/// What a finished run's directory says about its start: the resolved scenario copy, the
/// model of its URDF, the segment's start pose (forward kinematics at the start state) and
/// the scene's layout. Shared by the replay and the figures.
pub struct RunStart {
    pub sc: crate::scenario::Scenario,
    pub sc_path: PathBuf,
    pub urdf: PathBuf,
    pub model: RobotModel,
    pub segment_frame: usize,
    pub X_WT0: Iso,
    pub layout: Layout,
}

impl RunStart {
    /// From `DIR/scenario.toml`; every failure is bad input naming the file.
    pub fn of(dir: &Path) -> anyhow::Result<RunStart> {
        Self::of_with(dir, &[])
    }

    /// As [`Self::of`], the URDF's packages also searched in `package_dirs` (after the
    /// copy's own `robot.package_paths`: the command line's `--package-path`).
    pub fn of_with(dir: &Path, package_dirs: &[PathBuf]) -> anyhow::Result<RunStart> {
        let sc_path = dir.join("scenario.toml");
        if !sc_path.is_file() {
            return Err(input(format!(
                "{}: missing: the run's scenario copy (written next to the trace by `erector run` and `compare`); run the scenario again with --out {}",
                sc_path.display(),
                dir.display()
            )));
        }
        let mut sc = crate::scenario::load_scenario(&sc_path, &[]).map_err(Error::from)?;
        sc.robot.extra_package_dirs = package_dirs.to_vec();
        let urdf = crate::sim::setup::resolve_urdf(&sc, &sc_path);
        let opts = (sc.robot.load_options(&sc_path, &urdf)).map_err(Error::from)?;
        let model = RobotModel::from_file_with(&urdf, &opts).map_err(Error::from)?;
        let segment_frame = model
            .frame_id(&sc.robot.segment_link)
            .map_err(|e| input(format!("{}: robot.segment_link: {e}", sc_path.display())))?;
        let setup = Error::from;
        let locked = crate::sim::setup::locked_joints(&sc, &model, &urdf).map_err(setup)?;
        let q =
            crate::sim::setup::start_configuration(&sc, &model, &urdf, &locked).map_err(setup)?;
        let mut data = DynData::new(&model);
        kinematics::forward_kinematics(&model, &mut data, &q);
        let X_WT0 = iso(&kinematics::frame_pose(&model, &data, segment_frame));
        let layout = Layout::new(&sc, &X_WT0);
        Ok(RunStart {
            sc,
            sc_path,
            urdf,
            model,
            segment_frame,
            X_WT0,
            layout,
        })
    }
}
