//! Stills of a replay with plotters (no GPU, no viewer): a flat-shaded orthographic render of
//! the scene at one controller sample (painter's algorithm over convex faces), the contact
//! forces and the sensed wrench as labelled arrows (forces at 1 m per
//! [`FORCE_N_PER_M`] N; the torque as an arc about its axis, a full turn at
//! [`TORQUE_NM_PER_TURN`] N m), the constraint frame C as axes and the controller's estimate
//! of the segment as an orange wireframe ghost; next to it, a top view of the crown
//! (looking down W.z: the turn about C.x shows) and the sensed torque and face angle curves
//! with the sample marked.
use super::{Mesh, Replay, Snapshot};
use crate::Real;
use nalgebra::{Matrix3, Vector3};
use plotters::coord::Shift;
use plotters::prelude::*;
use std::path::{Path, PathBuf};

type V3 = Vector3<Real>;

/// Force arrows: this many newtons per metre of arrow.
pub const FORCE_N_PER_M: Real = 1000.0;
/// Torque arcs: a full turn at this many newton metres.
pub const TORQUE_NM_PER_TURN: Real = 2000.0;

/// An orthographic camera: `rot` rows are the screen's right, up and towards-the-viewer
/// axes in W; `center` (W) lands at the middle of the area, `px_per_m` sets the zoom.
struct Camera {
    rot: Matrix3<Real>,
    center: V3,
    px_per_m: Real,
    size: (i32, i32),
}

impl Camera {
    /// Looking along `forward` (W) with W.z up on screen (or W.y when looking along ±z).
    fn looking(forward: V3, center: V3, px_per_m: Real, size: (i32, i32)) -> Camera {
        let f = forward.normalize();
        let up_hint = if f.z.abs() > 0.99 { V3::y() } else { V3::z() };
        let right = f.cross(&up_hint).normalize();
        let up = right.cross(&f);
        Camera {
            rot: Matrix3::from_rows(&[right.transpose(), up.transpose(), (-f).transpose()]),
            center,
            px_per_m,
            size,
        }
    }

    /// Pixel position and depth (larger = nearer the viewer).
    fn project(&self, p: &V3) -> (i32, i32, Real) {
        let c = self.rot * (p - self.center);
        (
            (self.size.0 as Real / 2.0 + c.x * self.px_per_m).round() as i32,
            (self.size.1 as Real / 2.0 - c.y * self.px_per_m).round() as i32,
            c.z,
        )
    }

    fn toward_viewer(&self) -> V3 {
        self.rot.row(2).transpose()
    }
}

/// A value rounded to whole units, without a "-0".
pub(crate) fn n0(x: Real) -> String {
    format!("{:.0}", if x.abs() < 0.5 { 0.0 } else { x })
}

fn err<E: std::fmt::Debug>(e: E) -> anyhow::Error {
    anyhow::anyhow!("drawing failed: {e:?}")
}

/// A face to paint: its points (W) and base colour.
struct Face {
    pts: Vec<V3>,
    color: RGBColor,
}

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

/// Paints the faces (far first) with flat shading.
fn paint<DB: DrawingBackend>(
    area: &DrawingArea<DB, Shift>,
    cam: &Camera,
    faces: &[Face],
) -> anyhow::Result<()> {
    let light = (cam.toward_viewer() * 0.8 + V3::new(0.2, -0.3, 0.6)).normalize();
    let mut order: Vec<(Real, usize)> = faces
        .iter()
        .enumerate()
        .filter(|(_, f)| f.pts.iter().all(|p| p.iter().all(|v| v.is_finite())))
        .map(|(i, f)| {
            let d = f.pts.iter().map(|p| cam.project(p).2).sum::<Real>() / f.pts.len() as Real;
            (d, i)
        })
        .collect();
    order.sort_by(|a, b| a.0.total_cmp(&b.0));
    let (w, h) = cam.size;
    for (_, i) in order {
        let f = &faces[i];
        let px: Vec<(i32, i32)> = f
            .pts
            .iter()
            .map(|p| {
                let (x, y, _) = cam.project(p);
                (x, y)
            })
            .collect();
        if px
            .iter()
            .all(|&(x, y)| x < -w || x > 2 * w || y < -h || y > 2 * h)
        {
            continue;
        }
        let n = (f.pts[1] - f.pts[0]).cross(&(f.pts[2] - f.pts[0]));
        let n = n.try_normalize(1e-12).unwrap_or_else(V3::z);
        let k = 0.45 + 0.55 * n.dot(&light).abs();
        let c = RGBColor(
            (f.color.0 as Real * k) as u8,
            (f.color.1 as Real * k) as u8,
            (f.color.2 as Real * k) as u8,
        );
        let clipped = clip_polygon(&px, cam.size);
        if clipped.len() < 3 {
            continue;
        }
        area.draw(&Polygon::new(clipped, c.filled())).map_err(err)?;
        let mut outline = px;
        outline.push(outline[0]);
        polyline(
            area,
            cam,
            &outline,
            RGBColor(40, 40, 40).mix(0.35).stroke_width(1),
        )?;
    }
    Ok(())
}

/// A convex polygon (pixels) clipped to the area `[0, w] x [0, h]` (Sutherland-Hodgman):
/// plotters does not clip to a sub-area, so a view would paint over its neighbours.
fn clip_polygon(px: &[(i32, i32)], size: (i32, i32)) -> Vec<(i32, i32)> {
    let mut pts: Vec<(Real, Real)> = px.iter().map(|&(x, y)| (x as Real, y as Real)).collect();
    let (w, h) = (size.0 as Real, size.1 as Real);
    // each edge: inside test and intersection
    let edges: [(usize, Real, bool); 4] =
        [(0, 0.0, true), (0, w, false), (1, 0.0, true), (1, h, false)];
    for (axis, bound, keep_above) in edges {
        let inside = |p: &(Real, Real)| {
            let v = if axis == 0 { p.0 } else { p.1 };
            if keep_above {
                v >= bound
            } else {
                v <= bound
            }
        };
        let mut out = Vec::with_capacity(pts.len() + 2);
        for k in 0..pts.len() {
            let (a, b) = (pts[k], pts[(k + 1) % pts.len()]);
            let (ia, ib) = (inside(&a), inside(&b));
            if ia {
                out.push(a);
            }
            if ia != ib {
                let (va, vb) = if axis == 0 { (a.0, b.0) } else { (a.1, b.1) };
                let s = (bound - va) / (vb - va);
                out.push((a.0 + (b.0 - a.0) * s, a.1 + (b.1 - a.1) * s));
            }
        }
        pts = out;
        if pts.is_empty() {
            break;
        }
    }
    pts.iter()
        .map(|&(x, y)| (x.round() as i32, y.round() as i32))
        .collect()
}

/// A segment (pixels) clipped to the area (Liang-Barsky), if any of it is inside.
fn clip_segment(
    a: (i32, i32),
    b: (i32, i32),
    size: (i32, i32),
) -> Option<((i32, i32), (i32, i32))> {
    let (x0, y0) = (a.0 as Real, a.1 as Real);
    let (dx, dy) = ((b.0 - a.0) as Real, (b.1 - a.1) as Real);
    let (mut t0, mut t1) = (0.0, 1.0);
    for (p, q) in [
        (-dx, x0),
        (dx, size.0 as Real - x0),
        (-dy, y0),
        (dy, size.1 as Real - y0),
    ] {
        if p == 0.0 {
            if q < 0.0 {
                return None;
            }
            continue;
        }
        let r = q / p;
        if p < 0.0 {
            t0 = Real::max(t0, r);
        } else {
            t1 = Real::min(t1, r);
        }
        if t0 > t1 {
            return None;
        }
    }
    let at = |t: Real| ((x0 + dx * t).round() as i32, (y0 + dy * t).round() as i32);
    Some((at(t0), at(t1)))
}

fn inside(p: (i32, i32), size: (i32, i32)) -> bool {
    p.0 >= 0 && p.1 >= 0 && p.0 <= size.0 && p.1 <= size.1
}

/// A polyline (pixels) clipped to the area, segment by segment.
fn polyline<DB: DrawingBackend>(
    area: &DrawingArea<DB, Shift>,
    cam: &Camera,
    px: &[(i32, i32)],
    style: ShapeStyle,
) -> anyhow::Result<()> {
    for w in px.windows(2) {
        if let Some((a, b)) = clip_segment(w[0], w[1], cam.size) {
            area.draw(&PathElement::new(vec![a, b], style))
                .map_err(err)?;
        }
    }
    Ok(())
}

fn line<DB: DrawingBackend>(
    area: &DrawingArea<DB, Shift>,
    cam: &Camera,
    a: &V3,
    b: &V3,
    style: ShapeStyle,
) -> anyhow::Result<()> {
    let (pa, pb) = (cam.project(a), cam.project(b));
    polyline(area, cam, &[(pa.0, pa.1), (pb.0, pb.1)], style)
}

/// An arrow from `a` to `b` (W) with a screen-space head and a label at its tip.
fn arrow<DB: DrawingBackend>(
    area: &DrawingArea<DB, Shift>,
    cam: &Camera,
    a: &V3,
    b: &V3,
    color: RGBColor,
    label: &str,
) -> anyhow::Result<()> {
    let (pa, pb) = (cam.project(a), cam.project(b));
    let style = color.stroke_width(3);
    polyline(area, cam, &[(pa.0, pa.1), (pb.0, pb.1)], style)?;
    if !inside((pb.0, pb.1), cam.size) {
        return Ok(());
    }
    let (dx, dy) = ((pb.0 - pa.0) as Real, (pb.1 - pa.1) as Real);
    let l = dx.hypot(dy);
    if l > 4.0 {
        let (ux, uy) = (dx / l, dy / l);
        let hl = 12.0_f64.min(l * 0.5);
        let p = |s: Real| {
            (
                (pb.0 as Real - ux * hl + uy * hl * 0.5 * s) as i32,
                (pb.1 as Real - uy * hl - ux * hl * 0.5 * s) as i32,
            )
        };
        area.draw(&Polygon::new(
            vec![(pb.0, pb.1), p(1.0), p(-1.0)],
            color.filled(),
        ))
        .map_err(err)?;
    }
    text(area, label, (pb.0 + 6, pb.1 - 8), color)
}

fn text<DB: DrawingBackend>(
    area: &DrawingArea<DB, Shift>,
    s: &str,
    at: (i32, i32),
    color: RGBColor,
) -> anyhow::Result<()> {
    let (w, h) = area.dim_in_pixel();
    if s.is_empty() || !inside(at, (w as i32 - 40, h as i32 - 10)) {
        return Ok(());
    }
    area.draw(&Text::new(
        s.to_string(),
        at,
        ("sans-serif", 15).into_font().color(&color),
    ))
    .map_err(err)
}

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
    std::fs::rename(&tmp, path)?;
    Ok(())
}

/// Writes `replay_<phase>.png` (or `replay_<label>_<phase>.png` when `prefix_label`) for the
/// free, tips and ring phases of the run into `out`. Returns the files written.
pub fn write_stills(r: &Replay, out: &Path, prefix_label: bool) -> anyhow::Result<Vec<PathBuf>> {
    std::fs::create_dir_all(out)
        .map_err(|e| anyhow::anyhow!("{}: cannot create the directory: {e}", out.display()))?;
    let mut files = Vec::new();
    for (phase, row) in r.phase_rows() {
        let name = if prefix_label {
            format!("replay_{}_{phase}.png", r.scene.label)
        } else {
            format!("replay_{phase}.png")
        };
        let p = out.join(name);
        render(r, row, phase, &p)?;
        files.push(p);
    }
    Ok(files)
}
