//! The Rerun recording (`.rrd`) of one or more runs (feature `rerun`).
//!
//! One entity tree per run, rooted at its contact mode (`/engine`, `/analytic`):
//! - `world/`: W (right-handed, z up). `ring/piece{k}` (static meshes at the built pose),
//!   `erector/{link}` (each URDF link's collision shapes, posed by its link frame at every
//!   sample), `segment` (truth), `segment_estimate` (the controller's belief: a wireframe
//!   ghost), `cylinders/{barrels,rods,tips}`, `C` (the constraint frame as axes),
//!   `forces/{ring,tipK}` (each contact force on the segment at its application point,
//!   1 m of arrow per [`FORCE_N_PER_M`] N, labelled in N) and `forces/sensor_force`,
//!   `forces/sensor_torque` (the sensed wrench at the segment's COG, the torque as an arrow
//!   along its axis, 1 m per [`TORQUE_NM_PER_M`] N m, labelled in N m);
//! - `plots/{sensor_force,sensor_torque,selection,face_angle,face_gap,joint_torque}/<trace
//!   column>`: scalar series named as the trace's columns, in the trace's units;
//! - `mode`: a text log entry at every change of free / tips / ring.
//!
//! Everything is on one timeline, `time` (the trace's `t_s`, as a duration). The SDK's
//! wall-clock timelines (`log_time`, `log_tick`) are switched off and the recording id is
//! derived from the scenario (its name and hash), so the same run directory gives the same
//! recording content; the bytes still differ between writes, because the format's chunk
//! and row ids are time-based (TUIDs).
use super::{Replay, Snapshot};
use crate::Real;
use ::rerun::blueprint::{
    Blueprint, ContainerLike, Horizontal, Spatial3DView, TextLogView, TimeSeriesView, Vertical,
};
use ::rerun::{RecordingStream, RecordingStreamBuilder};
use nalgebra::Vector3;
use std::path::Path;

type V3 = Vector3<Real>;

/// Force arrows: newtons per metre of arrow.
pub const FORCE_N_PER_M: Real = super::draw2d::FORCE_N_PER_M;
/// Torque arrows: newton metres per metre of arrow.
pub const TORQUE_NM_PER_M: Real = 1000.0;
/// The timeline every entity is logged on.
pub const TIMELINE: &str = "time";

fn f3(v: &V3) -> [f32; 3] {
    [v.x as f32, v.y as f32, v.z as f32]
}

fn transform(x: &crate::model::Iso) -> ::rerun::Transform3D {
    let q = x.rotation.coords;
    ::rerun::Transform3D::from_translation_rotation(
        f3(&x.translation.vector),
        ::rerun::Quaternion::from_xyzw([q.x as f32, q.y as f32, q.z as f32, q.w as f32]),
    )
}

fn mesh(m: &super::Mesh, rgb: [u8; 3]) -> ::rerun::Mesh3D {
    let (p, n, t) = m.triangles();
    ::rerun::Mesh3D::new(p)
        .with_vertex_normals(n)
        .with_triangle_indices(t)
        .with_albedo_factor(::rerun::Rgba32::from_rgb(rgb[0], rgb[1], rgb[2]))
}

/// Which trace columns go to which plot (entity under `plots/`).
fn plot_groups(r: &Replay) -> Vec<(&'static str, Vec<String>)> {
    let h = &r.trace.header;
    let pick =
        |f: &dyn Fn(&str) -> bool| -> Vec<String> { h.iter().filter(|c| f(c)).cloned().collect() };
    vec![
        (
            "sensor_force",
            pick(&|c| c.starts_with("sensor_C_f") && c.ends_with("_n")),
        ),
        (
            "sensor_torque",
            pick(&|c| c.starts_with("sensor_C_t") && c.ends_with("_nm")),
        ),
        ("selection", pick(&|c| c.starts_with("S_"))),
        ("face_angle", pick(&|c| c == "face_angle_rad")),
        ("face_gap", pick(&|c| c == "face_gap_m")),
        ("joint_torque", pick(&|c| c.starts_with("tau"))),
    ]
}

/// The default layout: the 3D view(s) and the mode log on the left, the curves on the right
/// (each plot holding every run's series, so a compare overlays them).
fn blueprint(roots: &[String]) -> Blueprint {
    let mut left: Vec<ContainerLike> = roots
        .iter()
        .map(|r| {
            Spatial3DView::new(format!("{r}: scene"))
                .with_origin(format!("/{r}/world"))
                .into()
        })
        .collect();
    left.push(
        TextLogView::new("mode")
            .with_contents(roots.iter().map(|r| format!("+ /{r}/mode")))
            .into(),
    );
    let plots = [
        ("sensor_force", "sensed force in C (N)"),
        ("sensor_torque", "sensed torque in C (N m)"),
        ("selection", "selection diagonal S"),
        ("face_angle", "face angle (rad)"),
        ("face_gap", "face gap (m)"),
        ("joint_torque", "joint torques (N m; q3: N)"),
    ];
    let right: Vec<ContainerLike> = plots
        .iter()
        .map(|(e, name)| {
            TimeSeriesView::new(*name)
                .with_contents(roots.iter().map(|r| format!("+ /{r}/plots/{e}/**")))
                .into()
        })
        .collect();
    Blueprint::new(
        Horizontal::new([Vertical::new(left).into(), Vertical::new(right).into()])
            .with_column_shares([0.6, 0.4]),
    )
}

/// Logs one run under `/{root}`: static geometry, then every `every`-th sample's poses and
/// forces, then the scalar columns and the mode log.
fn log_run(rec: &RecordingStream, r: &Replay, every: usize) -> anyhow::Result<()> {
    let root = r.scene.label.clone();
    let w = format!("{root}/world");
    rec.log_static(w.as_str(), &::rerun::ViewCoordinates::RIGHT_HAND_Z_UP())?;
    for (k, m) in r.ring_meshes().iter().enumerate() {
        rec.log_static(format!("{w}/ring/piece{k}"), &mesh(m, [150, 160, 175]))?;
    }
    for (l, name) in r.scene.link_names.iter().enumerate() {
        let mut m = super::Mesh::default();
        for s in r.scene.link_shapes.iter().filter(|s| s.link == l) {
            m.append(&s.mesh);
        }
        if !m.faces.is_empty() {
            rec.log_static(format!("{w}/erector/{name}"), &mesh(&m, [230, 180, 40]))?;
        }
    }
    let seg = r.segment_mesh();
    rec.log_static(format!("{w}/segment"), &mesh(&seg, [120, 170, 210]))?;
    let ghost: Vec<Vec<[f32; 3]>> = r
        .segment_outline()
        .iter()
        .map(|strip| strip.iter().map(f3).collect())
        .collect();
    rec.log_static(
        format!("{w}/segment_estimate"),
        &::rerun::LineStrips3D::new(ghost)
            .with_colors([::rerun::Color::from_rgb(255, 140, 0)])
            .with_radii([0.006_f32]),
    )?;
    let mut barrels = super::Mesh::default();
    for c in &r.scene.cylinders {
        let (a, b, rad) = r.barrel(c);
        let len = (b - a).norm();
        // barrels lie along W.y: a z-axis cylinder turned by -90 degrees about x
        let x = crate::model::Iso::from_parts(
            nalgebra::Translation3::from((a + b) / 2.0),
            nalgebra::UnitQuaternion::from_axis_angle(&V3::x_axis(), -std::f64::consts::FRAC_PI_2),
        );
        barrels.append(&super::cylinder_mesh(rad, len / 2.0, 12).transformed(&x));
    }
    rec.log_static(
        format!("{w}/cylinders/barrels"),
        &mesh(&barrels, [90, 90, 95]),
    )?;
    rec.log_static(format!("{w}/C"), &::rerun::TransformAxes3D::new(0.4))?;

    let mut data = r.scratch();
    let links_with_shapes: Vec<usize> = (0..r.scene.link_names.len())
        .filter(|l| r.scene.link_shapes.iter().any(|s| s.link == *l))
        .collect();
    for i in (0..r.trace.len()).step_by(every.max(1)) {
        let s = r.snapshot(i, &mut data);
        if !s.finite() {
            continue;
        }
        rec.set_duration_secs(TIMELINE, s.t_s);
        log_sample(rec, r, &w, &s, &links_with_shapes)?;
    }
    // scalars: one column per trace column, on the same timeline
    let times = r.trace.times();
    for (group, cols) in plot_groups(r) {
        for c in cols {
            let v = r.trace.column(&c)?;
            rec.send_columns(
                format!("{root}/plots/{group}/{c}"),
                [::rerun::TimeColumn::new_duration_secs(
                    TIMELINE,
                    times.iter().copied(),
                )],
                ::rerun::Scalars::new(v).columns_of_unit_batches()?,
            )?;
        }
    }
    // the mode as a text log, at each change
    let mut last = "";
    for (i, m) in r.trace.modes.iter().map(|m| m.as_str()).enumerate() {
        if m != last {
            rec.set_duration_secs(TIMELINE, times[i]);
            rec.log(
                format!("{root}/mode"),
                &::rerun::TextLog::new(format!("{root}: {m}"))
                    .with_level(::rerun::TextLogLevel::INFO),
            )?;
            last = m;
        }
    }
    Ok(())
}

fn log_sample(
    rec: &RecordingStream,
    r: &Replay,
    w: &str,
    s: &Snapshot,
    links: &[usize],
) -> anyhow::Result<()> {
    for &l in links {
        rec.log(
            format!("{w}/erector/{}", r.scene.link_names[l]),
            &transform(&s.links_W[l]),
        )?;
    }
    rec.log(format!("{w}/segment"), &transform(&s.segment_W))?;
    rec.log(format!("{w}/segment_estimate"), &transform(&s.estimate_W))?;
    rec.log(
        format!("{w}/C"),
        &transform(&crate::model::Iso::from_parts(
            nalgebra::Translation3::from(s.p_WC),
            nalgebra::UnitQuaternion::from_rotation_matrix(
                &nalgebra::Rotation3::from_matrix_unchecked(s.R_WC),
            ),
        )),
    )?;
    let rad = r.scene.tip_radius_m as f32;
    rec.log(
        format!("{w}/cylinders/tips"),
        &::rerun::Ellipsoids3D::from_centers_and_radii(
            s.tips_W.iter().map(f3),
            std::iter::repeat_n(rad, s.tips_W.len()),
        )
        .with_colors([::rerun::Color::from_rgb(200, 40, 40)])
        .with_fill_mode(::rerun::FillMode::Solid),
    )?;
    let rods: Vec<Vec<[f32; 3]>> = r
        .scene
        .cylinders
        .iter()
        .zip(&s.tips_W)
        .map(|(c, tip)| vec![f3(&r.barrel(c).1), f3(tip)])
        .collect();
    rec.log(
        format!("{w}/cylinders/rods"),
        &::rerun::LineStrips3D::new(rods)
            .with_radii([0.04_f32])
            .with_colors([::rerun::Color::from_rgb(190, 190, 195)]),
    )?;
    let arrow = |name: &str, o: &V3, v: &V3, label: String, rgb: [u8; 3]| {
        let path = format!("{w}/forces/{name}");
        if v.norm() == 0.0 || label.is_empty() {
            rec.log(path, &::rerun::Arrows3D::clear_fields())
        } else {
            rec.log(
                path,
                &::rerun::Arrows3D::from_vectors([f3(v)])
                    .with_origins([f3(o)])
                    .with_labels([label])
                    .with_colors([::rerun::Color::from_rgb(rgb[0], rgb[1], rgb[2])])
                    .with_radii([0.012_f32]),
            )
        }
    };
    for (name, p, f) in &s.contacts {
        let mag = f.norm();
        let rgb = if name == "ring" {
            [20, 70, 200]
        } else {
            [200, 0, 160]
        };
        let label = if mag >= 1.0 {
            format!("{name} {mag:.0} N")
        } else {
            String::new()
        };
        arrow(name, p, &(f / FORCE_N_PER_M), label, rgb)?;
    }
    let o = s.segment_W.translation.vector;
    let (fm, tm) = (s.sensor_force_W.norm(), s.sensor_torque_W.norm());
    arrow(
        "sensor_force",
        &o,
        &(s.sensor_force_W / FORCE_N_PER_M),
        if fm >= 1.0 {
            format!("sensor F {fm:.0} N")
        } else {
            String::new()
        },
        [0, 140, 60],
    )?;
    arrow(
        "sensor_torque",
        &o,
        &(s.sensor_torque_W / TORQUE_NM_PER_M),
        if tm >= 1.0 {
            format!(
                "sensor τ {tm:.0} N m (τx {})",
                super::draw2d::n0(s.sensor_C[3])
            )
        } else {
            String::new()
        },
        [130, 0, 200],
    )?;
    Ok(())
}

/// Writes the recording of `runs` to `out` (through `out`'s `.partial` sibling, renamed when
/// complete). `every`: log the 3D scene at every `every`-th sample (the curves keep all).
/// Returns the recording's size in bytes.
pub fn write(runs: &[Replay], out: &Path, every: usize) -> anyhow::Result<u64> {
    let first = &runs[0].scene;
    let roots: Vec<String> = runs.iter().map(|r| r.scene.label.clone()).collect();
    let id = format!(
        "erector-{}-{}-{}",
        first.scenario.name,
        first.scenario_hash,
        roots.join("-")
    );
    let (rec, storage) = RecordingStreamBuilder::new("erector")
        .recording_id(id)
        .enabled(true)
        .with_blueprint(blueprint(&roots))
        .memory()?;
    rec.set_log_time_enabled(false);
    rec.set_log_tick_enabled(false);
    for r in runs {
        log_run(&rec, r, every)?;
    }
    rec.flush_blocking()?;
    let bytes = storage.drain_as_bytes()?;
    drop(rec);
    crate::output::write_atomic(out, &bytes)?;
    Ok(bytes.len() as u64)
}
