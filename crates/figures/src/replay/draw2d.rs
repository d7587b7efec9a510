//! The stills' 2D drawing: an orthographic camera, painter's-algorithm painting of faces,
//! clipping to the drawing area, lines, arrows and labels (plotters primitives).
use crate::Real;
use nalgebra::{Matrix3, Vector3};
use plotters::coord::Shift;
use plotters::prelude::*;

type V3 = Vector3<Real>;

/// Force arrows: this many newtons per metre of arrow.
pub const FORCE_N_PER_M: Real = 1000.0;
/// Torque arcs: a full turn at this many newton metres.
pub const TORQUE_NM_PER_TURN: Real = 2000.0;

/// An orthographic camera: `rot` rows are the screen's right, up and towards-the-viewer
/// axes in W; `center` (W) lands at the middle of the area, `px_per_m` sets the zoom.
pub(super) struct Camera {
    pub(super) rot: Matrix3<Real>,
    pub(super) center: V3,
    pub(super) px_per_m: Real,
    pub(super) size: (i32, i32),
}

impl Camera {
    /// Looking along `forward` (W) with `up_hint` (W) as near screen-up as it can be.
    pub(super) fn looking(
        forward: V3,
        up_hint: V3,
        center: V3,
        px_per_m: Real,
        size: (i32, i32),
    ) -> Camera {
        let f = forward.normalize();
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
    pub(super) fn project(&self, p: &V3) -> (i32, i32, Real) {
        let c = self.rot * (p - self.center);
        (
            (self.size.0 as Real / 2.0 + c.x * self.px_per_m).round() as i32,
            (self.size.1 as Real / 2.0 - c.y * self.px_per_m).round() as i32,
            c.z,
        )
    }

    pub(super) fn toward_viewer(&self) -> V3 {
        self.rot.row(2).transpose()
    }
}

/// A value rounded to whole units, without a "-0".
pub(crate) fn n0(x: Real) -> String {
    format!("{:.0}", if x.abs() < 0.5 { 0.0 } else { x })
}

pub(super) fn err<E: std::fmt::Display>(e: E) -> anyhow::Error {
    anyhow::anyhow!("drawing failed: {e}")
}

/// A face to paint: its points (W) and base colour.
pub(super) struct Face {
    pub(super) pts: Vec<V3>,
    pub(super) color: RGBColor,
}

/// Paints the faces (far first) with flat shading.
pub(super) fn paint<DB: DrawingBackend>(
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
pub(super) fn clip_polygon(px: &[(i32, i32)], size: (i32, i32)) -> Vec<(i32, i32)> {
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
pub(super) fn clip_segment(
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

pub(super) fn inside(p: (i32, i32), size: (i32, i32)) -> bool {
    p.0 >= 0 && p.1 >= 0 && p.0 <= size.0 && p.1 <= size.1
}

/// A polyline (pixels) clipped to the area, segment by segment.
pub(super) fn polyline<DB: DrawingBackend>(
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

pub(super) fn line<DB: DrawingBackend>(
    area: &DrawingArea<DB, Shift>,
    cam: &Camera,
    a: &V3,
    b: &V3,
    style: ShapeStyle,
) -> anyhow::Result<()> {
    let (pa, pb) = (cam.project(a), cam.project(b));
    polyline(area, cam, &[(pa.0, pa.1), (pb.0, pb.1)], style)
}

/// An arrow from `a` to `b` (W) with a screen-space head and a label at its tip (moved
/// off the labels already placed).
pub(super) fn arrow<DB: DrawingBackend>(
    area: &DrawingArea<DB, Shift>,
    cam: &Camera,
    labels: &mut Labels,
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
    let at = labels.place((pb.0 + 6, pb.1 - 8), label);
    text(area, label, at, color)
}

pub(super) fn text<DB: DrawingBackend>(
    area: &DrawingArea<DB, Shift>,
    s: &str,
    at: (i32, i32),
    color: RGBColor,
) -> anyhow::Result<()> {
    let (w, h) = area.dim_in_pixel();
    if s.is_empty() || !inside(at, (w as i32 - 40, h as i32 - 10)) {
        return Ok(());
    }
    // on a translucent white box: readable over the painted scene
    let b = label_box(at, s);
    let bg = Rectangle::new(
        [(b[0] - 2, b[1] - 1), (b[2], b[3])],
        WHITE.mix(0.75).filled(),
    );
    area.draw(&bg).map_err(err)?;
    let font = ("sans-serif", 15).into_font().color(&color);
    area.draw(&Text::new(s.to_string(), at, font)).map_err(err)
}

/// The labels placed in one view, so that a new one moves clear of them (the two tips'
/// force labels were drawn over each other).
#[derive(Default)]
pub(super) struct Labels {
    boxes: Vec<[i32; 4]>,
}

/// A label's box at `at` (its top-left corner): 15 px sans-serif, about 8.5 px a character.
pub(super) fn label_box(at: (i32, i32), s: &str) -> [i32; 4] {
    let w = (s.chars().count() as f64 * 8.5).ceil() as i32;
    [at.0, at.1, at.0 + w, at.1 + 18]
}

fn overlap(a: &[i32; 4], b: &[i32; 4]) -> bool {
    a[0] < b[2] && b[0] < a[2] && a[1] < b[3] && b[1] < a[3]
}

impl Labels {
    /// Where to draw `s` wanted at `at`: there, or the nearest free place a line or more
    /// below or above it; the place is taken.
    pub(super) fn place(&mut self, at: (i32, i32), s: &str) -> (i32, i32) {
        let free = |p: (i32, i32), boxes: &[[i32; 4]]| {
            let b = label_box(p, s);
            !boxes.iter().any(|o| overlap(&b, o))
        };
        let p = (0..40)
            .map(|k| {
                (
                    at.0,
                    at.1 + 19 * if k % 2 == 0 { k / 2 } else { -(k + 1) / 2 },
                )
            })
            .find(|p| free(*p, &self.boxes))
            .unwrap_or(at);
        self.boxes.push(label_box(p, s));
        p
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Two tips' labels wanted at the same place (or a few pixels apart) end up apart.
    #[test]
    fn labels_do_not_overlap() {
        let mut l = Labels::default();
        let a = l.place((300, 200), "tip0 350 N");
        let b = l.place((300, 200), "tip1 351 N");
        let c = l.place((306, 195), "sensor F 700 N");
        assert_eq!(a, (300, 200));
        let bx = [
            label_box(a, "tip0 350 N"),
            label_box(b, "tip1 351 N"),
            label_box(c, "sensor F 700 N"),
        ];
        for i in 0..3 {
            for j in 0..i {
                assert!(!overlap(&bx[i], &bx[j]), "{:?} {:?}", bx[i], bx[j]);
            }
        }
    }
}
