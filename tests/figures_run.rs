//! A run's figures and stills for a user at any slot (the new user's issue): Fig. 10 names
//! and projects on the slot's C axes at q0 = 90°; 2 px lines in the Okabe-Ito palette,
//! quantity-and-unit axis labels, ticks without spurious decimals, no clipped last tick; the
//! stills' headline names the slot without "ring (ring)", and their curves keep a spike.
mod common;
use common::{erector, fresh_tmp, paper_run_9s, s};
use erector::figures::plot::{tick_label, PALETTE};
use erector::replay::{stills, Replay};
use std::path::{Path, PathBuf};
use std::sync::OnceLock;

/// The paper scenario at q0 = 90° (the slot on the +W.x side), 9 s, with its figures.
fn side_run() -> &'static Path {
    static DIR: OnceLock<PathBuf> = OnceLock::new();
    DIR.get_or_init(|| {
        let d = fresh_tmp("figures_run", "q90");
        paper_run_9s(&d, &["--set", "robot.q0_rad=1.5708"]);
        let o = erector(&["plot", s(&d)]);
        assert!(o.status.success(), "{}", common::stderr(&o));
        d
    })
}

fn svg(name: &str) -> String {
    std::fs::read_to_string(side_run().join(name)).unwrap()
}

const FIGS: [&str; 4] = [
    "fig09_position.svg",
    "fig10_orientation.svg",
    "fig11_sensor.svg",
    "fig13_sensing.svg",
];

/// The value of attribute `a` in tag text `t`.
fn attr<'a>(t: &'a str, a: &str) -> Option<&'a str> {
    let i = t.find(&format!(" {a}=\""))? + a.len() + 3;
    t[i..].split('"').next()
}

/// Every `<text ...>content</text>`: (the tag's attributes, the content).
fn texts(svg: &str) -> Vec<(String, String)> {
    svg.split("<text ")
        .skip(1)
        .map(|t| {
            let (tag, rest) = t.split_once('>').unwrap();
            let body = rest.split("</text>").next().unwrap().trim();
            (format!(" {tag}"), body.to_string())
        })
        .collect()
}

#[test]
fn fig10_names_the_slot_and_its_c_axes_at_q0_90() {
    let t = svg("fig10_orientation.svg");
    for want in ["about C.x", "about C.y", "about C.z", "slot at 90°"] {
        assert!(t.contains(want), "'{want}' not in Fig. 10");
    }
    for gone in ["W.x", "W.z", "pitch", "(yaw)"] {
        assert!(!t.contains(gone), "'{gone}' still in Fig. 10");
    }
    // the slot's frame at q0 = 90°: C.x radial along +W.x, C.y the thrust W.y
    let slot = erector::figures::slot::slot_of_run(side_run()).unwrap();
    assert!((slot.R_WC.column(0) - nalgebra::Vector3::x()).norm() < 1e-3);
    assert!((slot.R_WC.column(1) - nalgebra::Vector3::y()).norm() < 1e-9);
    assert!((slot.angle_deg() - 90.0).abs() < 0.01);
    assert!(svg("fig09_position.svg").contains("along C.x (radial)"));
}

#[test]
fn lines_are_2_px_in_the_palette() {
    let hex: Vec<String> = PALETTE
        .iter()
        .map(|c| format!("#{:02X}{:02X}{:02X}", c.0, c.1, c.2))
        .collect();
    for f in FIGS {
        let t = svg(f);
        let mut data = 0;
        for l in t.split("<polyline ").skip(1) {
            let stroke = attr(l, "stroke").unwrap();
            let width: u32 = attr(l, "stroke-width").unwrap().parse().unwrap();
            let points = attr(l, "points").unwrap().split_whitespace().count();
            // black 2-point polylines are the axes and ticks; everything else is data or key
            if stroke == "#000000" && points <= 2 {
                continue;
            }
            data += 1;
            assert!(width >= 2, "{f}: a {width} px line");
            assert!(hex.contains(&stroke.to_string()), "{f}: colour {stroke}");
        }
        assert!(data >= 2, "{f}: {data} data lines");
    }
}

#[test]
fn ticks_have_no_spurious_decimals_and_the_last_is_not_clipped() {
    assert_eq!(tick_label(4500.0, 5000.0), "4500");
    assert_eq!(tick_label(0.05, 0.06), "0.05");
    assert_eq!(tick_label(-0.0, 1.0), "0");
    assert_eq!(tick_label(2.5, 9.0), "2.5");
    for f in FIGS {
        let t = svg(f);
        let width: f64 = attr(&t, "width").unwrap().parse().unwrap();
        for (tag, body) in texts(&t) {
            if body.parse::<f64>().is_ok() {
                assert!(
                    !(body.contains('.') && body.ends_with('0')) && body != "-0",
                    "{f}: tick '{body}'"
                );
                // a centred label's half width (sans-serif: about 0.6 em a digit)
                let x: f64 = attr(&tag, "x").unwrap().parse().unwrap();
                let em: f64 = attr(&tag, "font-size").unwrap().parse().unwrap();
                let half = 0.3 * em * body.len() as f64;
                if attr(&tag, "text-anchor") == Some("middle") {
                    assert!(x + half <= width, "{f}: tick '{body}' cut at x = {x}");
                }
            }
            // a y axis label names its quantity and its unit: "C.y force (N)"
            if tag.contains("rotate(270") {
                let (q, unit) = body.split_once(" (").unwrap_or(("", ""));
                assert!(
                    q.chars().filter(|c| c.is_alphabetic()).count() >= 2 && unit.ends_with(')'),
                    "{f}: axis label '{body}'"
                );
            }
        }
    }
}

#[test]
fn stills_headline_names_the_slot_once_per_word() {
    let r = Replay::load_at_most("engine", side_run(), 20_000).unwrap();
    let mut data = r.scratch();
    let phases = r.phase_rows();
    assert_eq!(phases.len(), 3);
    for (phase, row) in phases {
        let snap = r.snapshot(row, &mut data);
        let h = stills::headline(&r, &snap, phase);
        assert!(
            !h.contains("ring (ring)") && !h.contains("tips (tips)"),
            "{h}"
        );
        assert!(
            h.contains("slot at 90°") && h.contains(&format!("{phase} phase")),
            "{h}"
        );
    }
    let out = side_run().join("stills");
    let o = erector(&["replay", s(side_run()), "--stills", s(&out)]);
    assert!(o.status.success(), "{}", common::stderr(&o));
    assert!(out.join("replay_ring.png").is_file());
}

/// A one-sample spike in the trace (row 4001: not on an every-6th-row grid) is in the
/// stills' curves, at its value.
#[test]
fn stills_curves_keep_a_one_sample_spike() {
    let d = fresh_tmp("figures_run", "spike");
    paper_run_9s(&d, &[]);
    common::set_trace_cell(&d.join("trace.csv"), 4001, "sensor_C_fy_n", "99999");
    let r = Replay::load_at_most("engine", &d, 20_000).unwrap();
    let c = stills::curve_columns(&r).unwrap();
    let peak = c["sensor_C_fy_n"].iter().cloned().fold(f64::MIN, f64::max);
    assert_eq!(peak, 99999.0);
    assert!(c["t_s"].len() <= 1600, "{} points", c["t_s"].len());
    let _ = std::fs::remove_dir_all(&d);
}
