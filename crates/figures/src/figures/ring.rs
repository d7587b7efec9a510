//! The built ring (issue 18), `ring.svg`/`.png`: left, every longitudinal joint's radial
//! step and gap (bars, mm) against their tolerances (dashed), the key's joints marked;
//! right, the build's timeline: a bar a segment, its phases (travel, push, align, bolting)
//! in ring time.
use super::plot::{color, drawing_failed};
use crate::ring::report::RingSummary;
use crate::ring::RingOutcome;
use plotters::coord::Shift;
use plotters::prelude::*;
use std::path::Path;

pub fn draw(dir: &Path, o: &RingOutcome, s: &RingSummary) -> anyhow::Result<()> {
    let stem = dir.join("ring");
    let (svg, png) = (stem.with_extension("svg"), stem.with_extension("png"));
    let size = (1400, 560);
    draw_on(SVGBackend::new(&svg, size).into_drawing_area(), o, s)
        .map_err(|e| drawing_failed(&svg, e))?;
    draw_on(BitMapBackend::new(&png, size).into_drawing_area(), o, s)
        .map_err(|e| drawing_failed(&png, e))?;
    Ok(())
}

fn draw_on<DB: DrawingBackend>(
    root: DrawingArea<DB, Shift>,
    o: &RingOutcome,
    s: &RingSummary,
) -> anyhow::Result<()>
where
    DB::ErrorType: 'static,
{
    root.fill(&WHITE)?;
    let (left, right) = root.split_horizontally(620);
    joints_panel(&left, s)?;
    timeline_panel(&right, o, s)?;
    root.present()?;
    Ok(())
}

/// Every joint's radial step and gap against the tolerances.
fn joints_panel<DB: DrawingBackend>(
    left: &DrawingArea<DB, Shift>,
    s: &RingSummary,
) -> anyhow::Result<()>
where
    DB::ErrorType: 'static,
{
    let q = &s.quality;
    let tol = &s.tolerances;
    let n = q.joints.len().max(1);
    let top = [
        q.radial_step_max_mm,
        q.gap_max_mm.unwrap_or(0.0),
        tol.radial_step_mm,
        tol.joint_gap_mm,
    ]
    .iter()
    .cloned()
    .fold(1.0, f64::max)
        * 1.15;
    let bottom = q
        .joints
        .iter()
        .map(|j| j.radial_step_mm.min(j.gap_min_mm))
        .fold(0.0, f64::min)
        * 1.15;
    let mut c = ChartBuilder::on(left)
        .caption(
            format!(
                "Joints: radial step and gap (ovality {})",
                q.ovality_permille
                    .map_or("-".into(), |v| format!("{v:.2} ‰"))
            ),
            ("sans-serif", 20),
        )
        .margin(15)
        .x_label_area_size(40)
        .y_label_area_size(55)
        .build_cartesian_2d(
            super::plot::axis(0.0, n as f64),
            super::plot::axis(bottom.min(-tol.radial_step_mm * 1.15), top),
        )?;
    c.configure_mesh()
        .x_desc("joint (slots either side; K: the key's)")
        .y_desc("mm")
        .disable_x_mesh()
        .x_label_formatter(&|_| String::new())
        .draw()?;
    let y_text = bottom.min(-tol.radial_step_mm * 1.15) + 0.2;
    c.draw_series(q.joints.iter().enumerate().map(|(i, j)| {
        let k = if j.slots.contains(&0) { "K" } else { "" };
        Text::new(
            format!("{}|{}{k}", j.slots[0], j.slots[1]),
            (i as f64 + 0.25, y_text),
            ("sans-serif", 14),
        )
    }))?;
    let bar = |i: usize, off: f64, v: f64| {
        let x = i as f64 + off;
        Rectangle::new([(x, 0.0), (x + 0.35, v)], color(0).filled())
    };
    c.draw_series(
        q.joints
            .iter()
            .enumerate()
            .map(|(i, j)| bar(i, 0.1, j.radial_step_mm)),
    )?
    .label("radial step")
    .legend(|(x, y)| Rectangle::new([(x, y - 5), (x + 12, y + 5)], color(0).filled()));
    c.draw_series(q.joints.iter().enumerate().map(|(i, j)| {
        let x = i as f64 + 0.5;
        Rectangle::new(
            [(x, j.gap_min_mm), (x + 0.35, j.gap_max_mm)],
            color(1).filled(),
        )
    }))?
    .label("gap (min..max over the joint)")
    .legend(|(x, y)| Rectangle::new([(x, y - 5), (x + 12, y + 5)], color(1).filled()));
    for (v, k, what) in [
        (tol.radial_step_mm, 0, "step tolerance"),
        (-tol.radial_step_mm, 0, ""),
        (tol.joint_gap_mm, 1, "gap tolerance"),
    ] {
        let s = c.draw_series(DashedLineSeries::new(
            [(0.0, v), (n as f64, v)],
            6,
            4,
            color(k).stroke_width(1),
        ))?;
        if !what.is_empty() {
            s.label(what).legend(move |(x, y)| {
                PathElement::new([(x, y), (x + 12, y)], color(k).stroke_width(1))
            });
        }
    }
    c.configure_series_labels()
        .position(SeriesLabelPosition::UpperRight)
        .background_style(WHITE.mix(0.8))
        .border_style(BLACK)
        .draw()?;
    Ok(())
}

/// A bar a segment: its phases in ring time.
fn timeline_panel<DB: DrawingBackend>(
    right: &DrawingArea<DB, Shift>,
    o: &RingOutcome,
    s: &RingSummary,
) -> anyhow::Result<()>
where
    DB::ErrorType: 'static,
{
    let segs = &o.segments;
    let t_end = segs
        .iter()
        .map(|r| r.t_release_s.unwrap_or(r.t_arrival_s))
        .fold(1.0, f64::max)
        / 60.0;
    let m = segs.len().max(1);
    let mut t = ChartBuilder::on(right)
        .caption(
            format!(
                "Build timeline ({}; boring one ring width takes {:.0} min)",
                s.ring_cycle_s
                    .map_or("not closed".into(), |c| format!("ring {:.1} min", c / 60.0)),
                s.bore_time_s / 60.0
            ),
            ("sans-serif", 20),
        )
        .margin(15)
        .x_label_area_size(40)
        .y_label_area_size(80)
        .build_cartesian_2d(
            super::plot::axis(0.0, t_end * 1.05),
            super::plot::axis(0.0, m as f64),
        )?;
    t.configure_mesh()
        .x_desc("ring time (min)")
        .disable_y_mesh()
        .y_label_formatter(&|_| String::new())
        .draw()?;
    t.draw_series(segs.iter().enumerate().map(|(i, r)| {
        let name = format!(
            "{}: slot {}{}",
            r.order,
            r.slot,
            if r.key { " (key)" } else { "" }
        );
        Text::new(name, (0.02 * t_end, i as f64 + 0.95), ("sans-serif", 13))
    }))?;
    let phases = ["travel", "push", "align", "bolting"];
    for (p, name) in phases.iter().enumerate() {
        let rects: Vec<_> = segs
            .iter()
            .enumerate()
            .filter_map(|(i, r)| {
                let push0 = r.t_arrival_s;
                let (a, b) = match p {
                    0 => (Some(r.t_pickup_s), Some(r.t_arrival_s)),
                    1 => (Some(push0), r.t_contact_s),
                    2 => (r.t_contact_s, r.t_flush_s),
                    _ => (r.t_flush_s, r.t_release_s),
                };
                let (a, b) = (a?, b?);
                let y = i as f64;
                Some(Rectangle::new(
                    [(a / 60.0, y + 0.2), (b / 60.0, y + 0.8)],
                    color(p + 2).filled(),
                ))
            })
            .collect();
        t.draw_series(rects)?.label(*name).legend(move |(x, y)| {
            Rectangle::new([(x, y - 5), (x + 12, y + 5)], color(p + 2).filled())
        });
    }
    t.configure_series_labels()
        .position(SeriesLabelPosition::LowerRight)
        .background_style(WHITE.mix(0.8))
        .border_style(BLACK)
        .draw()?;
    Ok(())
}
