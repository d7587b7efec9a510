//! A whole ring (issue 18): three segments of the default ring built in the engine (the
//! invert and its two neighbours, each pressed into the one before), the key inserted
//! alone between its two bolted neighbours, what the build measures checked against the raw
//! traces and poses, the ring without alignment sensing failing its tolerance, the Monte
//! Carlo of rings independent of the thread count, and the refusals.
mod common;
use common::{erector, fresh_tmp, read, refused, s, stderr};
use std::collections::HashMap;
use std::path::Path;

/// A CSV as a header map and rows of cells (no quoted commas in the columns read here).
fn csv(p: &Path) -> (HashMap<String, usize>, Vec<Vec<String>>) {
    let text = String::from_utf8(read(p)).unwrap();
    let mut lines = text.lines();
    let head = lines.next().unwrap().split(',').enumerate();
    let h = head.map(|(i, n)| (n.to_string(), i)).collect();
    (
        h,
        lines
            .map(|l| l.split(',').map(String::from).collect())
            .collect(),
    )
}

fn num(h: &HashMap<String, usize>, row: &[String], col: &str) -> f64 {
    row[h[col]]
        .parse()
        .unwrap_or_else(|_| panic!("{col}: {}", row[h[col]]))
}

fn json(p: &Path) -> serde_json::Value {
    serde_json::from_slice(&read(p)).unwrap()
}

/// The inner surface's radius of a placed segment's side `side` (0: at -φ/2 of T, its
/// higher-angle side) at axial `y` (T), from its `placed.csv` row: the sector point
/// `(r1 cos θ − x_c, y, r1 sin θ)` with the closed-form `x_c`, rotated and moved by the
/// pose (rotation vector by Rodrigues' formula). Untapered sides only.
fn side_radius(h: &HashMap<String, usize>, row: &[String], side: usize, y: f64) -> f64 {
    let (r1, r2) = (2.35, 2.5);
    let phi = num(h, row, "phi_deg").to_radians();
    let xc = 2.0 / 3.0 * (r2 * r2 * r2 - r1 * r1 * r1) / (r2 * r2 - r1 * r1) * (phi / 2.0).sin()
        / (phi / 2.0);
    let th = if side == 0 { -phi / 2.0 } else { phi / 2.0 };
    let p = nalgebra::Vector3::new(r1 * th.cos() - xc, y, r1 * th.sin());
    let rv = nalgebra::Vector3::new(
        num(h, row, "rx_rad"),
        num(h, row, "ry_rad"),
        num(h, row, "rz_rad"),
    );
    let (a, k) = (rv.norm(), rv.normalize());
    let rp = p * a.cos() + k.cross(&p) * a.sin() + k * k.dot(&p) * (1.0 - a.cos());
    let w = rp + nalgebra::Vector3::new(num(h, row, "x_m"), num(h, row, "y_m"), num(h, row, "z_m"));
    w.x.hypot(w.z)
}

/// The largest distance of a bolted segment's leading-face corners (`placed.csv` row `p`)
/// from the unloaded face of `scenarios/ring.toml`'s ring behind, positive past the face.
fn leading_face_from_ring_behind(ph: &HashMap<String, usize>, p: &[String]) -> f64 {
    let path = concat!(env!("CARGO_MANIFEST_DIR"), "/scenarios/ring.toml");
    let sc = erector::scenario::load_scenario(path.as_ref(), &[]).unwrap();
    let mut sector = erector::scene::Sector::from_segment(&sc.segment);
    sector.phi = num(ph, p, "phi_deg").to_radians();
    let k: Vec<f64> = ["x_m", "y_m", "z_m", "rx_rad", "ry_rad", "rz_rad"]
        .iter()
        .map(|c| num(ph, p, c))
        .collect();
    let x = erector::scene::pose6(&[k[0], k[1], k[2], k[3], k[4], k[5]]);
    let n = erector::scene::tunnel_tilt(&sc.ring) * nalgebra::Vector3::y();
    let o = nalgebra::Vector3::new(sc.ring.radial_offset_m, sc.ring.face_y_m, 0.0);
    let mut far = 0.0f64;
    for r in [sector.r1, sector.r2] {
        for t in [-sector.phi / 2.0, sector.phi / 2.0] {
            let c = x.transform_point(&sector.point(r, t, sector.w / 2.0).into());
            let d = n.dot(&(c.coords - o));
            far = if d.abs() > far.abs() { d } else { far };
        }
    }
    far
}

/// Three segments (slots 4, 3, 5 of the default ring): each placed, flush and at 500 N, its
/// joints closed (gap within [−0.5, 1] mm: in contact, the engine's allowed penetration
/// 0.5 mm) with radial steps under the 5 mm tolerance; and the build's own figures agree
/// with the raw data: ring contact in ring.csv is the first `ring` row of the placement's
/// trace (to one sample, 1 ms), the bolted pose is the trace's last row taken back by the
/// ring behind's mount compression (issue 30), and every joint's radial step recomputed from placed.csv by the test's own
/// geometry equals joints.csv's (1e-9 mm: the same arithmetic on the same numbers).
#[test]
fn three_segments_close_their_joints_and_the_figures_are_the_traces() {
    let dir = fresh_tmp("ring", "three");
    let o = erector(&[
        "ring",
        "scenarios/ring.toml",
        "--set",
        "ring_build.build_count=3",
        "--out",
        s(&dir),
        "--quiet",
    ]);
    assert_eq!(o.status.code(), Some(0), "{}", stderr(&o));
    let sum = json(&dir.join("summary.json"));
    assert_eq!(sum["pass"], true, "{sum}");
    assert_eq!(sum["segments_placed"], 3);
    let (h, rows) = csv(&dir.join("ring.csv"));
    let slots: Vec<String> = rows.iter().map(|r| r[h["slot"]].clone()).collect();
    assert_eq!(slots, ["4", "3", "5"], "invert first, then alternating");
    let (ph, placed) = csv(&dir.join("placed.csv"));
    for (i, r) in rows.iter().enumerate() {
        assert!(num(&h, r, "face_gap_mm") < 1.0, "flush: {r:?}");
        assert!(
            (num(&h, r, "force_y_final_n") - 500.0).abs() < 25.0,
            "{r:?}"
        );
        assert_eq!(num(&h, r, "saturated_samples"), 0.0);
        let place = dir.join(format!("seg{:02}_slot{}/place/trace.csv", i + 1, slots[i]));
        let (th, trace) = csv(&place);
        let first_ring = trace.iter().find(|t| t[th["mode"]] == "ring").unwrap();
        let t_ring = num(&th, first_ring, "t_s");
        let t_rec = num(&h, r, "t_contact_s") - num(&h, r, "t_arrival_s");
        assert!(
            (t_rec - t_ring).abs() <= 1e-3 + 1e-9,
            "{t_rec} against the trace's {t_ring}"
        );
        // the bolted pose is the trace's last, taken back by the ring behind's mount
        // compression (a translation along its axis: issue 30), within 1 µm: the mount's
        // impulse joint holds its other five axes to its own tolerance (0.19 µm measured)
        let last = trace.last().unwrap();
        let p = &placed[i];
        let d: f64 = [("seg_x_m", "x_m"), ("seg_y_m", "y_m"), ("seg_z_m", "z_m")]
            .iter()
            .map(|(a, b)| (num(&th, last, a) - num(&ph, p, b)).powi(2))
            .sum::<f64>()
            .sqrt();
        let c = num(&h, r, "mount_compression_mm");
        assert!((d * 1e3 - c.abs()).abs() < 1e-3, "{d} m against {c} mm");
        // against the unloaded ring behind the bolted leading face's corners lie within the
        // gap rule's 0.5 mm of its face (0.91-1.11 mm past it with the compression baked
        // in); the compression under the 900 N push is its own column
        let d = leading_face_from_ring_behind(&ph, p);
        assert!(d.abs() < 0.5e-3, "slot {}: {d} m from the face", slots[i]);
        assert!(c > 0.5, "the mount took the push: {c} mm");
    }
    let (jh, joints) = csv(&dir.join("joints.csv"));
    assert_eq!(joints.len(), 2, "joints 3|4 and 4|5");
    let row_of = |slot: &str| placed.iter().find(|p| p[0] == slot).unwrap();
    for j in &joints {
        let (a, b) = (row_of(&j[0]), row_of(&j[1]));
        let step = [-0.5, 0.0, 0.5]
            .iter()
            .map(|&y| side_radius(&ph, a, 0, y) - side_radius(&ph, b, 1, y))
            .fold(0.0f64, |m, s| if s.abs() > m.abs() { s } else { m });
        assert!(
            (step * 1e3 - num(&jh, j, "radial_step_mm")).abs() < 1e-9,
            "{j:?}: {step}"
        );
        assert!(step.abs() * 1e3 < 5.0);
        assert!(
            num(&jh, j, "gap_min_mm") > -0.5 && num(&jh, j, "gap_max_mm") < 1.0,
            "{j:?}"
        );
    }
}

/// The key alone (ring_build.prebuilt: the seven others bolted at their nominal poses, the
/// ring behind untilted): carried from the feeder, lifted 0.45 m in front of its slot where
/// the taper leaves it room, pushed in axially: it reaches the ring, lies flush, keeps its
/// efforts under the limits (the largest under 60%), and leaves both its joints between
/// contact (−0.5 mm) and the gap tolerance (6 mm) with their sum the design opening
/// (2 × 2 mm at the mean radius, 4 mm ± 0.5: the radial planes open with the radius).
#[test]
fn the_key_goes_in_axially_between_its_neighbours() {
    let dir = fresh_tmp("ring", "key");
    let o = erector(&[
        "ring",
        "scenarios/ring.toml",
        "--set",
        "ring_build.order=[0]",
        "--set",
        "ring_build.prebuilt=true",
        "--set",
        "ring.rot_x_rad=0.0",
        "--set",
        "ring.rot_z_rad=0.0",
        "--out",
        s(&dir),
        "--quiet",
    ]);
    assert_eq!(o.status.code(), Some(0), "{}", stderr(&o));
    let (h, rows) = csv(&dir.join("ring.csv"));
    let k = &rows[0];
    assert_eq!(k[h["key"]], "true");
    assert!(num(&h, k, "t_contact_s") > num(&h, k, "t_arrival_s"));
    assert!(num(&h, k, "face_gap_mm") < 1.0);
    assert!(num(&h, k, "effort_ratio_max") < 0.6, "{k:?}");
    assert_eq!(num(&h, k, "saturated_samples"), 0.0);
    let (jh, joints) = csv(&dir.join("joints.csv"));
    let key_joints: Vec<&Vec<String>> = joints
        .iter()
        .filter(|j| j[0] == "0" || j[1] == "0")
        .collect();
    assert_eq!(key_joints.len(), 2);
    let mut opening = 0.0;
    for j in key_joints {
        let (lo, hi) = (num(&jh, j, "gap_min_mm"), num(&jh, j, "gap_max_mm"));
        assert!(lo > -0.5 && hi < 6.0, "{j:?}");
        opening += (lo + hi) / 2.0;
    }
    assert!(
        (opening - 4.0).abs() < 0.5,
        "the key's opening {opening} mm"
    );
}

/// Without the alignment sensor the segments sit where the model's kinematics put them:
/// the 1% length errors leave the invert segment more than the 6 mm tolerance off the ring
/// behind (11.0 mm at seed 1), and the build says so (exit 1, the quality named).
#[test]
fn without_alignment_sensing_the_ring_fails_its_tolerance() {
    let dir = fresh_tmp("ring", "blind");
    let o = erector(&[
        "ring",
        "scenarios/ring.toml",
        "--set",
        "ring_build.build_count=1",
        "--set",
        "ring_build.alignment_hz=0.0",
        "--out",
        s(&dir),
        "--quiet",
    ]);
    assert_eq!(o.status.code(), Some(1), "{}", stderr(&o));
    assert!(
        stderr(&o).contains("quality outside tolerance"),
        "{}",
        stderr(&o)
    );
    let sum = json(&dir.join("summary.json"));
    let step = sum["quality"]["ring_step_max_mm"].as_f64().unwrap();
    assert!(step > 6.0, "{step}");
}

/// A Monte Carlo of rings gives the same rings.csv on one thread and on two (each ring its
/// own seed, built sequentially).
#[test]
fn ring_monte_carlo_does_not_depend_on_the_threads() {
    let (a, b) = (fresh_tmp("ring", "mc1"), fresh_tmp("ring", "mc2"));
    for (d, jobs) in [(&a, "1"), (&b, "2")] {
        let o = erector(&[
            "ring",
            "scenarios/ring.toml",
            "--set",
            "ring_build.build_count=1",
            "--runs",
            "3",
            "--jobs",
            jobs,
            "--out",
            s(d),
            "--quiet",
        ]);
        assert!(
            o.status.code() == Some(0) || o.status.code() == Some(1),
            "{}",
            stderr(&o)
        );
    }
    let text = read(&a.join("rings.csv"));
    assert_eq!(text, read(&b.join("rings.csv")));
    assert_eq!(String::from_utf8(text).unwrap().lines().count(), 4);
}

/// A scenario without [ring_build], and analytic contact, are refused with one line naming
/// the file.
#[test]
fn what_cannot_build_a_ring_is_refused() {
    let o = erector(&[
        "ring",
        "scenarios/paper.toml",
        "--out",
        "/tmp/erector-ring-refused",
    ]);
    refused(&o, &["scenarios/paper.toml", "[ring_build]"]);
    let o = erector(&[
        "ring",
        "scenarios/ring.toml",
        "--set",
        "contact=analytic",
        "--out",
        "/tmp/erector-ring-refused",
    ]);
    refused(&o, &["scenarios/ring.toml", "engine contact only"]);
    // values the ring cannot be built with: one line naming the key (exit 2, no panic)
    let refuse = |set: &str, key: &str| {
        let o = erector(&[
            "ring",
            "scenarios/ring.toml",
            "--quiet",
            "--set",
            set,
            "--out",
            "/tmp/erector-ring-refused",
        ]);
        refused(&o, &["scenarios/ring.toml", key]);
    };
    for (set, key) in [
        ("ring_build.segments=0", "ring_build.segments"),
        ("ring_build.segments=2", "ring_build.segments"),
        ("ring_build.order=[9]", "ring_build.order"),
        ("ring_build.order=[4,4,0]", "ring_build.order"),
        ("ring_build.key_span_deg=200.0", "ring_build.key_span_deg"),
        ("ring_build.key_span_deg=-10.0", "ring_build.key_span_deg"),
        ("ring_build.joint_gap_m=-0.001", "ring_build.joint_gap_m"),
        ("ring_build.bolting_s=-60.0", "ring_build.bolting_s"),
        (
            "ring_build.advance_rate_m_h=0.0",
            "ring_build.advance_rate_m_h",
        ),
        ("ring_build.hold_s=0.0", "ring_build.hold_s"),
        ("ring_build.build_count=20", "ring_build.build_count"),
        ("travel.speed_fraction=0.0", "travel.speed_fraction"),
        ("travel.task_speed_m_s=0.0", "travel.task_speed_m_s"),
        // a pose out of the erector's reach is bad input too
        ("ring_build.pickup_radial_m=3.0", "cannot reach"),
    ] {
        refuse(set, key);
    }
    let o = erector(&[
        "ring",
        "scenarios/ring.toml",
        "--runs",
        "0",
        "--out",
        "/tmp/erector-ring-refused",
    ]);
    refused(&o, &["--runs 0"]);
    // every ring of a Monte Carlo refused alike: the scenario's refusal, not N failed rings
    let o = erector(&[
        "ring",
        "scenarios/ring.toml",
        "--quiet",
        "--runs",
        "2",
        "--set",
        "ring_build.pickup_radial_m=3.0",
        "--out",
        "/tmp/erector-ring-refused",
    ]);
    refused(&o, &["scenarios/ring.toml", "cannot reach"]);
}
