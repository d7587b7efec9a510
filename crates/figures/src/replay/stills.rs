//! Stills of a replay with plotters (no GPU, no viewer): a flat-shaded orthographic render of
//! the scene at one controller sample (painter's algorithm over convex faces), the contact
//! forces and the sensed wrench as labelled arrows (forces at 1 m per
//! [`FORCE_N_PER_M`] N; the torque as an arc about its axis, a full turn at
//! [`TORQUE_NM_PER_TURN`] N m), the constraint frame C as axes and the controller's estimate
//! of the segment as an orange wireframe ghost. Both views turn with the slot (any `q0`):
//! the overview as at the crown with C.x (radial) up, and beside it a view onto the slot
//! radially in (along −C.x: the turn about C.x shows); below, the sensed torque, face angle
//! and force curves (min/max decimated, peaks kept) with the sample marked.
use super::draw2d::*;
use super::{Mesh, Replay, Snapshot};
use crate::error::IoContext;
use crate::figures::plot::{axis, read_columns, tick_label, PALETTE};
use crate::figures::slot::{slot_angle_deg, slot_name};
use crate::Real;
use nalgebra::Vector3;
use plotters::coord::Shift;
use plotters::prelude::*;
use std::collections::HashMap;
use std::path::{Path, PathBuf};

type V3 = Vector3<Real>;

/// The scene's faces at a snapshot.
fn scene_faces(r: &Replay, s: &Snapshot) -> Vec<Face> {
    let mut faces = Vec::new();
    let mut add = |m: &Mesh, color: RGBColor| {
        for f in &m.faces {
            faces.push(Face {
                pts: f.iter().map(|&i| m.vertices[i]).collect(),
                color,
            });
        }
    };
    for ring in r.ring_meshes() {
        add(&ring, RGBColor(150, 160, 175));
    }
    for ls in &r.scene.link_shapes {
        add(
            &ls.mesh.transformed(&s.links_W[ls.link]),
            RGBColor(230, 180, 40),
        );
    }
    add(
        &r.segment_mesh().transformed(&s.segment_W),
        RGBColor(120, 170, 210),
    );
    for (cyl, tip) in r.scene.cylinders.iter().zip(&s.tips_W) {
        let (back, front, rad) = r.barrel(cyl);
        add(&tube(&back, &front, rad), RGBColor(90, 90, 95));
        add(&tube(&front, tip, 0.04), RGBColor(190, 190, 195));
        let ball = super::sphere_mesh(r.scene.tip_radius_m, 5);
        let x = crate::model::Iso::translation(tip.x, tip.y, tip.z);
        let c = if cyl.acting.is_some() {
            RGBColor(200, 40, 40)
        } else {
            RGBColor(120, 60, 60)
        };
        add(&ball.transformed(&x), c);
    }
    faces
}

/// A cylinder mesh from `a` to `b` (W).
fn tube(a: &V3, b: &V3, r: Real) -> Mesh {
    let d = b - a;
    let len = d.norm().max(1e-6);
    let rot = nalgebra::UnitQuaternion::rotation_between(&V3::z(), &d).unwrap_or_else(|| {
        nalgebra::UnitQuaternion::from_axis_angle(&V3::x_axis(), std::f64::consts::PI)
    });
    let x = crate::model::Iso::from_parts(nalgebra::Translation3::from((a + b) / 2.0), rot);
    super::cylinder_mesh(r, len / 2.0, 10).transformed(&x)
}

/// Forces, wrench, C axes and the estimate ghost over the painted scene.
fn overlays<DB: DrawingBackend>(
    area: &DrawingArea<DB, Shift>,
    cam: &Camera,
    r: &Replay,
    s: &Snapshot,
) -> anyhow::Result<()> {
    let labels = &mut Labels::default();
    // the controller's estimate of the segment: wireframe ghost
    for strip in r.segment_outline() {
        let px: Vec<(i32, i32)> = strip
            .iter()
            .map(|p| {
                let q = cam.project(&s.estimate_W.transform_point(&(*p).into()).coords);
                (q.0, q.1)
            })
            .collect();
        polyline(area, cam, &px, PALETTE[4].stroke_width(2))?;
    }
    // C axes (0.4 m)
    let names = ["x", "y", "z"];
    let cols = [PALETTE[1], PALETTE[2], PALETTE[0]];
    for k in 0..3 {
        let e = s.p_WC + s.R_WC.column(k) * 0.4;
        line(area, cam, &s.p_WC, &e, cols[k].stroke_width(2))?;
        let p = cam.project(&e);
        let name = format!("C.{}", names[k]);
        let at = labels.place((p.0 + 3, p.1 - 6), &name);
        text(area, &name, at, cols[k])?;
    }
    // contact forces on the segment, at their application points
    for (name, p, f) in &s.contacts {
        let mag = f.norm();
        if mag < 1.0 {
            continue;
        }
        let color = if name == "ring" {
            PALETTE[0]
        } else {
            PALETTE[3]
        };
        arrow(
            area,
            cam,
            labels,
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
            labels,
            &o,
            &(o + s.sensor_force_W / FORCE_N_PER_M),
            PALETTE[6],
            &format!("sensor F {fm:.0} N"),
        )?;
    }
    let tm = s.sensor_torque_W.norm();
    if tm >= 1.0 {
        torque_arc(
            area,
            cam,
            labels,
            &o,
            &s.sensor_torque_W,
            PALETTE[5],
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
    labels: &mut Labels,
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
    arrow(area, cam, labels, &a, &pts[n], color, label)
}

/// The stills' curves: their columns and titles, and the scale each is drawn at.
const CURVES: [(&str, &str, Real); 3] = [
    ("sensor_C_tx_nm", "sensed torque about C.x (N m)", 1.0),
    ("face_angle_rad", "face angle to the ring (mrad)", 1e3),
    ("sensor_C_fy_n", "sensed force along C.y (N)", 1.0),
];

/// The columns the curves draw, read from the run's whole trace with min/max decimation
/// to about 1500 points (a one-sample peak survives; every N-th row dropped it).
pub fn curve_columns(r: &Replay) -> anyhow::Result<HashMap<String, Vec<Real>>> {
    let rows = crate::error::input::read_text(
        &r.scene.dir.join("summary.json"),
        crate::error::input::TOML_MAX,
    )
    .ok()
    .and_then(|t| serde_json::from_str::<serde_json::Value>(&t).ok())
    .and_then(|v| v["trace_rows"].as_u64())
    .map(|n| n as usize);
    let names: Vec<&str> = std::iter::once("t_s")
        .chain(CURVES.iter().map(|c| c.0))
        .collect();
    read_columns(&r.trace.path, &names, 1500, rows)
}

/// The sensed torque about C.x, the face angle and the C.y force, the sample's time marked.
fn curves<DB: DrawingBackend>(
    area: &DrawingArea<DB, Shift>,
    c: &HashMap<String, Vec<Real>>,
    t_mark: Real,
) -> anyhow::Result<()>
where
    DB::ErrorType: 'static,
{
    let t = &c["t_s"];
    let areas = area.split_evenly((CURVES.len(), 1));
    for (a, (col, title, k)) in areas.iter().zip(CURVES) {
        let pts: Vec<(Real, Real)> = (t.iter().zip(&c[col]))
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
            .margin_right(24)
            .x_label_area_size(30)
            .y_label_area_size(60)
            .build_cartesian_2d(axis(0.0, t1), axis(lo - pad, hi + pad))
            .map_err(err)?;
        chart
            .configure_mesh()
            .x_desc("time (s)")
            .x_label_formatter(&|v| tick_label(*v, t1))
            .y_label_formatter(&|v| tick_label(*v, hi - lo + 2.0 * pad))
            .label_style(("sans-serif", 12))
            .light_line_style(BLACK.mix(0.05))
            .bold_line_style(BLACK.mix(0.12))
            .draw()
            .map_err(err)?;
        chart
            .draw_series(LineSeries::new(
                pts.iter().copied(),
                PALETTE[0].stroke_width(2),
            ))
            .map_err(err)?;
        let mark = PALETTE[1];
        chart
            .draw_series(LineSeries::new(
                vec![(t_mark, lo - pad), (t_mark, hi + pad)],
                mark.stroke_width(2),
            ))
            .map_err(err)?;
        if let Some(p) = pts
            .iter()
            .min_by(|a, b| (a.0 - t_mark).abs().total_cmp(&(b.0 - t_mark).abs()))
        {
            chart
                .draw_series(std::iter::once(Circle::new(*p, 4, mark.filled())))
                .map_err(err)?;
        }
    }
    Ok(())
}

/// What each phase of the stills shows.
fn phase_words(phase: &str) -> &'static str {
    match phase {
        "free" => "free motion",
        "tips" => "the tips pushing",
        "ring" => "on the ring, turning flush",
        _ => "",
    }
}

/// The still's headline: run, slot, time, phase (and the contact mode when it is not the
/// phase's own), face angle and gap, sensed C.y force and τx.
pub fn headline(r: &Replay, s: &Snapshot, phase: &str) -> String {
    let contact = if s.mode == phase {
        String::new()
    } else {
        format!(", contact {}", s.mode)
    };
    format!(
        "{} ({}), {}: t = {:.3} s, {phase} phase ({}{contact}); face angle {:.2} mrad, gap {:.1} mm; sensor C.y {} N, τx {} N m",
        r.scene.scenario.name,
        r.scene.label,
        slot_name(slot_angle_deg(&s.R_WC.column(0).into_owned())),
        s.t_s,
        phase_words(phase),
        s.face_angle_rad * 1e3,
        s.face_gap_m * 1e3,
        n0(s.sensor_C[1]),
        n0(s.sensor_C[3])
    )
}

/// Renders the still of trace row `row` into `path` (PNG), its curves from `c`
/// ([`curve_columns`]).
pub fn render(
    r: &Replay,
    c: &HashMap<String, Vec<Real>>,
    row: usize,
    phase: &str,
    path: &Path,
) -> anyhow::Result<()> {
    let mut data = r.scratch();
    let s = r.snapshot(row, &mut data);
    let (w, h) = (1600u32, 1000u32);
    let tmp = path.with_extension("partial.png");
    {
        let root = BitMapBackend::new(&tmp, (w, h)).into_drawing_area();
        root.fill(&WHITE).map_err(err)?;
        let root = (root.titled(&headline(r, &s, phase), ("sans-serif", 19))).map_err(err)?;
        let (left, right) = root.split_horizontally(1000);
        let (top_r, bottom_r) = right.split_vertically(470);
        let faces = scene_faces(r, &s);
        // the crown's views turned about W.y onto the slot: the same picture at every slot
        let (cx, cy) = (s.R_WC.column(0).into_owned(), s.R_WC.column(1).into_owned());
        let turn =
            nalgebra::Rotation3::from_axis_angle(&V3::y_axis(), slot_angle_deg(&cx).to_radians());
        // overview: from behind, beside and outside the slot
        let (lw, lh) = left.dim_in_pixel();
        let cam = Camera::looking(
            turn * V3::new(0.55, 0.75, -0.42),
            cx,
            turn * V3::new(0.0, -0.6, 1.1),
            150.0,
            (lw as i32, lh as i32),
        );
        paint(&left, &cam, &faces)?;
        overlays(&left, &cam, r, &s)?;
        let grey = RGBColor(60, 60, 60);
        let note =
            "overview (orthographic, C.x radial up); orange wireframe: the controller's estimate";
        text(&left, note, (10, 8), grey)?;
        // onto the slot, radially in (at the crown: from above), thrust up
        let (tw, th) = top_r.dim_in_pixel();
        let seg = s.segment_W.translation.vector;
        let onto = Camera::looking(-cx, cy, seg + cy * 0.35, 175.0, (tw as i32, th as i32));
        top_r.fill(&RGBColor(250, 250, 250)).map_err(err)?;
        paint(&top_r, &onto, &faces)?;
        overlays(&top_r, &onto, r, &s)?;
        let note = "onto the slot radially in (along −C.x), C.y (thrust) up";
        text(&top_r, note, (8, 4), grey)?;
        curves(&bottom_r, c, s.t_s)?;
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
    let c = curve_columns(r)?;
    for (phase, row) in r.phase_rows() {
        let name = if prefix_label {
            format!("replay_{}_{phase}.png", r.scene.label)
        } else {
            format!("replay_{phase}.png")
        };
        let p = out.join(name);
        // plotters reports a failed write as a drawing error: an I/O failure naming the file
        render(r, &c, row, phase, &p).map_err(|e| match e.downcast::<crate::error::Error>() {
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
