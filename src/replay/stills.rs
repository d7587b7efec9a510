//! Stills of a replay with plotters (no GPU, no viewer): a flat-shaded orthographic render of
//! the scene at one controller sample (painter's algorithm over convex faces), the contact
//! forces and the sensed wrench as labelled arrows (forces at 1 m per
//! [`FORCE_N_PER_M`] N; the torque as an arc about its axis, a full turn at
//! [`TORQUE_NM_PER_TURN`] N m), the constraint frame C as axes and the controller's estimate
//! of the segment as an orange wireframe ghost; next to it, a top view of the crown
//! (looking down W.z: the turn about C.x shows) and the sensed torque and face angle curves
//! with the sample marked.
use super::draw2d::*;
use super::{Replay, Snapshot};
use crate::error::IoContext;
use crate::Real;
use nalgebra::Vector3;
use plotters::coord::Shift;
use plotters::prelude::*;
use std::path::{Path, PathBuf};

type V3 = Vector3<Real>;

/// Forces, wrench, C axes and the estimate ghost over the painted scene.
fn overlays<DB: DrawingBackend>(
    area: &DrawingArea<DB, Shift>,
    cam: &Camera,
    r: &Replay,
    s: &Snapshot,
) -> anyhow::Result<()> {
    // the controller's estimate of the segment: wireframe ghost
    for strip in r.segment_outline() {
        let px: Vec<(i32, i32)> = strip
            .iter()
            .map(|p| {
                let q = cam.project(&s.estimate_W.transform_point(&(*p).into()).coords);
                (q.0, q.1)
            })
            .collect();
        polyline(area, cam, &px, RGBColor(255, 120, 0).stroke_width(2))?;
    }
    // C axes (0.4 m)
    let names = ["x", "y", "z"];
    let cols = [
        RGBColor(220, 30, 30),
        RGBColor(30, 160, 30),
        RGBColor(30, 60, 220),
    ];
    for k in 0..3 {
        let e = s.p_WC + s.R_WC.column(k) * 0.4;
        line(area, cam, &s.p_WC, &e, cols[k].stroke_width(2))?;
        let p = cam.project(&e);
        text(
            area,
            &format!("C.{}", names[k]),
            (p.0 + 3, p.1 - 6),
            cols[k],
        )?;
    }
    // contact forces on the segment, at their application points
    for (name, p, f) in &s.contacts {
        let mag = f.norm();
        if mag < 1.0 {
            continue;
        }
        let color = if name == "ring" {
            RGBColor(20, 70, 200)
        } else {
            RGBColor(200, 0, 160)
        };
        arrow(
            area,
            cam,
            p,
            &(p + f / FORCE_N_PER_M),
            color,
            &format!("{name} {mag:.0} N"),
        )?;
    }
    // sensed wrench at the segment's COG
    let o = s.segment_W.translation.vector;
    let fm = s.sensor_force_W.norm();
    if fm >= 1.0 {
        arrow(
            area,
            cam,
            &o,
            &(o + s.sensor_force_W / FORCE_N_PER_M),
            RGBColor(0, 140, 60),
            &format!("sensor F {fm:.0} N"),
        )?;
    }
    let tm = s.sensor_torque_W.norm();
    if tm >= 1.0 {
        torque_arc(
            area,
            cam,
            &o,
            &s.sensor_torque_W,
            RGBColor(130, 0, 200),
            &format!("sensor τ {tm:.0} N m (τx {})", n0(s.sensor_C[3])),
        )?;
    }
    Ok(())
}

/// A torque as an arc of radius 0.35 m about its axis through `o`, sweep proportional to the
/// magnitude (right-hand sense), with an arrowhead and label at its end.
fn torque_arc<DB: DrawingBackend>(
    area: &DrawingArea<DB, Shift>,
    cam: &Camera,
    o: &V3,
    t: &V3,
    color: RGBColor,
    label: &str,
) -> anyhow::Result<()> {
    let axis = t.normalize();
    let u = axis
        .cross(&if axis.x.abs() < 0.9 { V3::x() } else { V3::y() })
        .normalize();
    let v = axis.cross(&u);
    let sweep = (t.norm() / TORQUE_NM_PER_TURN).min(0.95) * std::f64::consts::TAU;
    let n = 40;
    let pts: Vec<V3> = (0..=n)
        .map(|k| {
            let a = sweep * k as Real / n as Real;
            o + (u * a.cos() + v * a.sin()) * 0.35
        })
        .collect();
    let px: Vec<(i32, i32)> = pts
        .iter()
        .map(|p| {
            let q = cam.project(p);
            (q.0, q.1)
        })
        .collect();
    polyline(area, cam, &px, color.stroke_width(3))?;
    let a = pts[n - 2];
    arrow(area, cam, &a, &pts[n], color, label)
}

/// The sensed torque about C.x and the face angle, with the sample's time marked.
fn curves<DB: DrawingBackend>(
    area: &DrawingArea<DB, Shift>,
    r: &Replay,
    t_mark: Real,
) -> anyhow::Result<()>
where
    DB::ErrorType: 'static,
{
    let t = r.trace.times();
    let step = (t.len() / 1500).max(1);
    let panels = [
        ("sensor_C_tx_nm", "sensed torque about C.x (N m)", 1.0),
        ("face_angle_rad", "face angle (mrad)", 1e3),
        ("sensor_C_fy_n", "sensed force along C.y (N)", 1.0),
    ];
    let areas = area.split_evenly((panels.len(), 1));
    for (a, (col, title, k)) in areas.iter().zip(panels) {
        let y = r.trace.column(col)?;
        let pts: Vec<(Real, Real)> = t
            .iter()
            .zip(&y)
            .step_by(step)
            .map(|(a, b)| (*a, b * k))
            .filter(|p| p.1.is_finite())
            .collect();
        let (lo, hi) = pts
            .iter()
            .fold((Real::INFINITY, Real::NEG_INFINITY), |(l, h), p| {
                (l.min(p.1), h.max(p.1))
            });
        let (lo, hi) = if lo.is_finite() { (lo, hi) } else { (0.0, 1.0) };
        let pad = ((hi - lo) * 0.08).max(1e-6);
        let t1 = t.last().copied().unwrap_or(1.0).max(1e-6);
        let mut chart = ChartBuilder::on(a)
            .caption(title, ("sans-serif", 15))
            .margin(6)
            .x_label_area_size(26)
            .y_label_area_size(56)
            .build_cartesian_2d(0.0..t1, (lo - pad)..(hi + pad))
            .map_err(err)?;
        chart
            .configure_mesh()
            .x_desc("t (s)")
            .label_style(("sans-serif", 11))
            .draw()
            .map_err(err)?;
        chart
            .draw_series(LineSeries::new(pts.iter().copied(), BLUE.stroke_width(1)))
            .map_err(err)?;
        chart
            .draw_series(LineSeries::new(
                vec![(t_mark, lo - pad), (t_mark, hi + pad)],
                RED.stroke_width(2),
            ))
            .map_err(err)?;
        let i = t.iter().position(|&x| x >= t_mark).unwrap_or(t.len() - 1);
        if y[i].is_finite() {
            chart
                .draw_series(std::iter::once(Circle::new(
                    (t[i], y[i] * k),
                    4,
                    RED.filled(),
                )))
                .map_err(err)?;
        }
    }
    Ok(())
}

/// Renders the still of trace row `row` into `path` (PNG).
pub fn render(r: &Replay, row: usize, phase: &str, path: &Path) -> anyhow::Result<()> {
    let mut data = r.scratch();
    let s = r.snapshot(row, &mut data);
    let (w, h) = (1600u32, 1000u32);
    let tmp = path.with_extension("partial.png");
    {
        let root = BitMapBackend::new(&tmp, (w, h)).into_drawing_area();
        root.fill(&WHITE).map_err(err)?;
        let head = format!(
            "{} ({}): t = {:.3} s, mode {} ({phase}); face angle {:.2} mrad, gap {:.1} mm; sensor C.y {} N, τx {} N m",
            r.scene.scenario.name,
            r.scene.label,
            s.t_s,
            s.mode,
            s.face_angle_rad * 1e3,
            s.face_gap_m * 1e3,
            n0(s.sensor_C[1]),
            n0(s.sensor_C[3])
        );
        let root = root.titled(&head, ("sans-serif", 20)).map_err(err)?;
        let (left, right) = root.split_horizontally(1000);
        let (top_r, bottom_r) = right.split_vertically(470);
        let faces = scene_faces(r, &s);
        // overview: from behind, left and above the crown
        let (lw, lh) = left.dim_in_pixel();
        let cam = Camera::looking(
            V3::new(0.55, 0.75, -0.42),
            V3::new(0.0, -0.6, 1.1),
            150.0,
            (lw as i32, lh as i32),
        );
        paint(&left, &cam, &faces)?;
        overlays(&left, &cam, r, &s)?;
        text(
            &left,
            "overview (orthographic); orange wireframe: the controller's estimate",
            (10, 8),
            RGBColor(60, 60, 60),
        )?;
        // top view of the crown
        let (tw, th) = top_r.dim_in_pixel();
        let seg = s.segment_W.translation.vector;
        let top = Camera::looking(
            -V3::z(),
            V3::new(seg.x, seg.y + 0.35, seg.z),
            175.0,
            (tw as i32, th as i32),
        );
        top_r.fill(&RGBColor(250, 250, 250)).map_err(err)?;
        paint(&top_r, &top, &faces)?;
        overlays(&top_r, &top, r, &s)?;
        text(
            &top_r,
            "top view of the crown (W.z down), +y (thrust) up",
            (8, 4),
            RGBColor(60, 60, 60),
        )?;
        curves(&bottom_r, r, s.t_s)?;
        root.present().map_err(err)?;
    }
    std::fs::rename(&tmp, path).at(path, "renaming into place")?;
    Ok(())
}

/// Writes `replay_<phase>.png` (or `replay_<label>_<phase>.png` when `prefix_label`) for the
/// free, tips and ring phases of the run into `out`. Returns the files written.
pub fn write_stills(r: &Replay, out: &Path, prefix_label: bool) -> anyhow::Result<Vec<PathBuf>> {
    crate::output::make_dir(out)?;
    let mut files = Vec::new();
    for (phase, row) in r.phase_rows() {
        let name = if prefix_label {
            format!("replay_{}_{phase}.png", r.scene.label)
        } else {
            format!("replay_{phase}.png")
        };
        let p = out.join(name);
        // plotters reports a failed write as a drawing error: an I/O failure naming the file
        render(r, row, phase, &p).map_err(|e| match e.downcast::<crate::error::Error>() {
            Ok(x) => x,
            Err(e) => crate::error::Error::io(
                &p,
                "writing the still",
                std::io::Error::other(e.to_string()),
            ),
        })?;
        files.push(p);
    }
    Ok(files)
}
