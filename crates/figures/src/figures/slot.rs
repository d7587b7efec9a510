//! The slot a run places its segment in: the constraint frame C of the placement (x radial
//! through the acting tips' midpoint, y thrust, z = x × y; DESIGN §2) from the run's scenario
//! copy, so the figures name and project their axes in C at any `robot.q0_rad`, not in W.
use crate::scene::constraint_frame;
use crate::Real;
use nalgebra::{Matrix3, Vector3};
use std::path::{Path, PathBuf};

/// The orientation of C in W and the segment's start position, of one run.
pub struct Slot {
    /// Columns: C.x (radial), C.y (thrust), C.z (tangential), in W.
    pub R_WC: Matrix3<Real>,
    /// The segment's COG at the start state (W).
    pub p_WT0: Vector3<Real>,
}

impl Slot {
    /// The slot's angle around the tunnel from the crown (degrees, positive towards +W.x).
    pub fn angle_deg(&self) -> Real {
        slot_angle_deg(&self.R_WC.column(0).into_owned())
    }
}

/// The angle of a radial direction `x_W` from the crown (W.z), about W.y (degrees, towards
/// +W.x positive: the sense of `q0` in `models/erector.urdf`).
pub fn slot_angle_deg(x_W: &Vector3<Real>) -> Real {
    x_W.x.atan2(x_W.z).to_degrees()
}

/// The slot named by its angle: "crown slot (0°)", "slot at 90°", "invert slot (180°)".
pub fn slot_name(angle_deg: Real) -> String {
    let a = format!("{angle_deg:.1}");
    let a = a.trim_end_matches('0').trim_end_matches('.');
    let a = if a == "-0" { "0" } else { a };
    if angle_deg.abs() < 0.5 {
        format!("crown slot ({a}°)")
    } else if angle_deg.abs() > 179.5 {
        format!("invert slot ({a}°)")
    } else {
        format!("slot at {a}° from the crown")
    }
}

/// The slot of the run in `dir`, from `DIR/scenario.toml` (the model's forward kinematics
/// at the start state, the scene's layout, C from the tips that can act, as the sim does).
pub fn slot_of_run(dir: &Path) -> anyhow::Result<Slot> {
    slot_of_run_with(dir, &[])
}

/// As [`slot_of_run`], the URDF's packages also searched in `package_dirs` (the command
/// line's `--package-path`).
pub fn slot_of_run_with(dir: &Path, package_dirs: &[PathBuf]) -> anyhow::Result<Slot> {
    let start = crate::sim::RunStart::of_with(dir, package_dirs)?;
    let p = start.X_WT0.translation.vector;
    let tips: Vec<Vector3<Real>> = start.layout.acting().map(|c| c.p0_W).collect();
    let (_, R_WC) = constraint_frame(&tips, &p);
    Ok(Slot { R_WC, p_WT0: p })
}

/// Without a scenario copy (a run from before it was written): C radial through the
/// segment's first traced position (the rule without tips), so the axes are still the slot's.
pub fn slot_of_trace(path: &Path) -> anyhow::Result<Slot> {
    let mut r = crate::trace::reader::TraceReader::open(path)?;
    let idx = ["seg_x_m", "seg_y_m", "seg_z_m"]
        .map(|n| r.header.iter().position(|h| h == n).unwrap_or(usize::MAX));
    let mut row = Vec::new();
    r.next_row(&mut row)?;
    let at = |i: usize| row.get(i).copied().unwrap_or(0.0);
    let p = Vector3::new(at(idx[0]), at(idx[1]), at(idx[2]));
    let (_, R_WC) = constraint_frame(&[], &p);
    Ok(Slot { R_WC, p_WT0: p })
}
