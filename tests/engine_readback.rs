//! What the engine reports, read back correctly (issue 14, item 6): the cylinders' own
//! force at any solver iteration count, friction in the contact wrench, the tips that act
//! decided at every sample, and joint speeds judged against the URDF's limits.
use erector::scenario::load_scenario;
use erector::sim::{self, run::Runner};

fn paper(sets: &[&str]) -> erector::sim::Built {
    let path = concat!(env!("CARGO_MANIFEST_DIR"), "/scenarios/paper.toml");
    let sets: Vec<String> = sets.iter().map(|s| s.to_string()).collect();
    let sc = load_scenario(path.as_ref(), &sets).unwrap();
    let urdf = sim::setup::resolve_urdf(&sc, path.as_ref());
    sim::build(&sc, &urdf).unwrap()
}

/// While the tips push the segment alone (6-7 s), each cylinder's force equals its tip's
/// contact force on the segment (a 20 kg tip barely accelerates). The motor-impulse read
/// gave -242.6 N against +248.9 N at 4 iterations; now within 1.5% at 1, 2 and 4: the tip's
/// own inertia at the schedule's speed is below 0.1 N, but with the shipped contact
/// recycling the read-back of a recycled manifold differs from the impulse the solver
/// applied by up to 2.5 N in single steps (0.8 N with recycling off).
#[test]
fn cylinder_force_equals_the_tip_force_at_any_iteration_count() {
    for it in [1, 2, 4] {
        let mut b = paper(&[&format!("sim.solver_iterations={it}"), "sim.t_end_s=7"]);
        let mut r = Runner::new(&mut b);
        let mut worst: f64 = 0.0;
        while r.advance(None, &mut |_| {}).unwrap() {
            let t = r.t();
            if t > 6.0 {
                let tr = r.plant().truth();
                for a in 0..tr.n_tips() {
                    let (c, f) = (tr.cylinder_force(a), tr.tip(a).force_W.y);
                    assert!(c > 100.0, "{it} iterations: cylinder force {c} at {t}");
                    worst = worst.max((c - f).abs() / f);
                }
            }
        }
        assert!(
            worst < 0.015,
            "{it} iterations: cylinder vs tip force off by {worst:.4} (relative)"
        );
    }
}

/// With Coulomb friction μ = 0.3 on the colliders, the ring's force on the turning segment
/// has a tangential part (it slides at about 0.017 rad/s): it must reach the contact
/// wrench. Read from the normal impulses alone it was zero.
#[test]
fn friction_reaches_the_contact_wrench() {
    let mut out = vec![];
    for mu in [0.0, 0.3] {
        let mut b = paper(&[&format!("analytic.friction={mu}"), "sim.t_end_s=10"]);
        let n_r = b.plant.truth().layout().ring.face_normal_W();
        let mut r = Runner::new(&mut b);
        let mut ratio: f64 = 0.0;
        while r.advance(None, &mut |_| {}).unwrap() {
            if (8.5..9.5).contains(&r.t()) {
                let f = r.plant().truth().ring().force_W;
                let normal = f.dot(&n_r);
                let tangential = (f - n_r * normal).norm();
                ratio = ratio.max(tangential / normal.abs().max(1.0));
            }
        }
        out.push(ratio);
    }
    // frictionless: parry's spatial coherence lets a contact normal lag the turning segment
    // by up to 1° (0.0175) before it recomputes the manifold (sim.contact_coherence): that
    // much, and no more, may look tangential
    assert!(out[0] < 0.02, "μ = 0: tangential/normal {}", out[0]);
    // sliding at μ = 0.3: the friction bound, reached while the face turns
    assert!(
        (0.2..=0.31).contains(&out[1]),
        "μ = 0.3: tangential/normal {}",
        out[1]
    );
}

/// The paper run's joint speeds stay below their URDF limits (0.2-0.3 rad/s or m/s; the
/// slide peaks at 0.13 m/s against 0.2 at the tip impact), so `stable` means within what the
/// hydraulics can do; a run past twice a limit stops as diverging, with the limit named.
#[test]
fn joint_speeds_are_judged_against_the_urdf_limits() {
    let mut b = paper(&["sim.t_end_s=9"]);
    let s = sim::run::run(&mut b, None, |_| {}).unwrap().summary;
    assert!(
        s.speed_ratio_max > 0.3 && s.speed_ratio_max < 1.0,
        "{}",
        s.speed_ratio_max
    );
    let mut b = paper(&["controller.force.p_f=20", "sim.t_end_s=7"]);
    let s = sim::run::run(&mut b, None, |_| {}).unwrap().summary;
    assert!(!s.stable);
    let why = s.stop_reason.unwrap();
    assert!(why.contains("URDF limit"), "{why}");
}

/// The stroke sensors (issue 13): at zero noise the tips the controller computes from the
/// strokes and the cylinder geometry are the engine's tip positions, along the axis to the
/// bit and sideways to the impulse joint's drift (a stroke sensor cannot see it; the
/// controller was handed the engine's positions before): measured 2.5e-13 m with contact
/// recycling off, 6.5e-9 m with the shipped 2 mm recycling; 1e-7 m bounds it.
#[test]
fn stroke_sensors_place_the_tips_where_the_engine_has_them() {
    let mut b = paper(&["sim.t_end_s=9"]);
    let setup = b.controller_setup();
    let mut r = Runner::new(&mut b);
    let (mut along, mut side): (f64, f64) = (0.0, 0.0);
    let mut n = 0;
    while r.advance(None, &mut |_| {}).unwrap() {
        let tr = r.plant().truth();
        let strokes: Vec<f64> = (0..tr.n_tips()).map(|a| tr.stroke(a)).collect();
        let mut tips = vec![nalgebra::Vector3::zeros(); strokes.len()];
        setup.cylinders.tips_into(&strokes, &mut tips);
        for (a, p) in tips.iter().enumerate() {
            let d = tr.tip_position(a) - p;
            along = along.max(d.y.abs());
            side = side.max(d.x.hypot(d.z));
            n += 1;
        }
    }
    assert!(n > 10_000);
    assert_eq!(along, 0.0, "along the cylinder axis");
    assert!(side < 1e-7, "sideways {side} m");
}
