//! What the engine reports, read back correctly (issue 14, item 6): the cylinders' own
//! force at any solver iteration count, friction in the contact wrench, the tips that act
//! decided at every sample, and joint speeds judged against the URDF's limits.
use erector::control::simulation;
use erector::scenario::load_scenario;
use erector::sim;
use erector::trace::NoTrace;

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
/// applied by up to 2.5 N in single steps (0.8 N with recycling off). The cylinder force is
/// the tip's momentum balance (its contact force plus its inertia), so this checks the
/// inertia term and the signs; the force itself is checked independently against the
/// relief valve's 700 N in `tests/faults.rs` (`tip_stuck_at_its_force_limit`, within 1 N).
#[test]
fn cylinder_force_equals_the_tip_force_at_any_iteration_count() {
    for it in [1, 2, 4] {
        let b = paper(&[&format!("sim.solver_iterations={it}"), "sim.t_end_s=7"]);
        let mut r = simulation(b);
        let mut worst: f64 = 0.0;
        while r.advance(&mut NoTrace).unwrap() {
            let t = r.t();
            if t > 6.0 {
                let tr = r.plant().truth();
                for a in 0..tr.n_tips() {
                    let (c, f) = (tr.cylinder_force(a), tr.tip(a).force_W.y);
                    // both pushing (a sign error in either fails here, whatever the ratio)
                    assert!(c > 100.0, "{it} iterations: cylinder force {c} at {t}");
                    assert!(f > 100.0, "{it} iterations: tip force {f} at {t}");
                    worst = worst.max((c - f).abs() / f.abs());
                }
            }
        }
        assert!(
            worst < 0.015,
            "{it} iterations: cylinder vs tip force off by {worst:.4} (relative)"
        );
    }
}

/// In analytic contact each tip carries exactly the reaction of its contact force, and
/// nothing once it leaves the segment (a rapier user force persists until reset: the last
/// contact step's reaction kept pushing a tip that had left: 5.4 N after the first bounce at
/// 4.87 s). The paper run with undamped tips and their retreat at 6 s: bounces, contact,
/// its loss and the free tips after.
#[test]
fn a_tip_carries_only_its_contact_reaction() {
    let b = paper(&[
        "contact=\"analytic\"",
        "faults.tip_retreat.enabled=true",
        // undamped tips: the last contact step before the loss carries a force (with the
        // damping the separating tip's force is clipped to zero first)
        "analytic.tips.de_n_s_m=0",
        "sim.t_end_s=6.5",
    ]);
    let mut r = simulation(b);
    let (mut touching, mut free) = (0, 0);
    while r.advance(&mut NoTrace).unwrap() {
        let tr = r.plant().truth();
        for a in 0..tr.n_tips() {
            let (applied, contact) = (tr.tip_applied_force(a), tr.tip(a).force_W);
            // exact: the plant applies -f itself, or nothing
            assert_eq!(applied, -contact, "tip {a} at t = {}", r.t());
            if contact.norm() > 0.0 {
                touching += 1;
            } else if r.t() > 6.0 {
                free += 1;
            }
        }
    }
    assert!(
        touching > 1000 && free > 100,
        "{touching} touching, {free} free samples"
    );
}

/// With Coulomb friction μ = 0.3 on the colliders, the ring's force on the turning segment
/// has a tangential part (it slides at about 0.017 rad/s): it must reach the contact
/// wrench. Read from the normal impulses alone it was zero.
#[test]
fn friction_reaches_the_contact_wrench() {
    let mut out = vec![];
    for mu in [0.0, 0.3] {
        let b = paper(&[&format!("analytic.friction={mu}"), "sim.t_end_s=10"]);
        let n_r = b.plant.truth().layout().ring.face_normal_W();
        let mut r = simulation(b);
        let mut ratio: f64 = 0.0;
        while r.advance(&mut NoTrace).unwrap() {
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
    let b = paper(&["sim.t_end_s=9"]);
    let s = sim::run::run(simulation(b), &mut NoTrace, |_| {})
        .unwrap()
        .summary;
    assert!(
        s.speed_ratio_max > 0.3 && s.speed_ratio_max < 1.0,
        "{}",
        s.speed_ratio_max
    );
    let b = paper(&["controller.force.p_f=20", "sim.t_end_s=7"]);
    let s = sim::run::run(simulation(b), &mut NoTrace, |_| {})
        .unwrap()
        .summary;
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
    let b = paper(&["sim.t_end_s=9"]);
    let setup = erector::control::builtin::setup(&b);
    let mut r = simulation(b);
    let (mut along, mut side): (f64, f64) = (0.0, 0.0);
    let mut n = 0;
    while r.advance(&mut NoTrace).unwrap() {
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

/// Runs `b` to its end; at every controller sample, `f(true strokes, stroke readings)`,
/// the truth read before the sample's step.
fn each_sample_strokes(b: erector::sim::Built, mut f: impl FnMut(&[f64], &[f64])) {
    let mut r = simulation(b);
    loop {
        let tr = r.plant().truth();
        let truth: Vec<f64> = (0..tr.n_tips()).map(|a| tr.stroke(a)).collect();
        let t = r.t();
        // what the sensors deliver at this step (taken now if it is a sample)
        let m = r.measurements();
        if (m.t - t).abs() <= 1e-12 {
            f(&truth, &m.strokes); // else no sample at this step
        }
        if !r.advance(&mut NoTrace).unwrap() {
            break;
        }
    }
}

/// The stroke sensors the controller reads: each reading is the true stroke plus the bias,
/// rounded to the quantization step (so within half a step of stroke + bias), and with
/// noise its scatter about that is the noise's standard deviation. 9 s of the paper run
/// (the tips push from 4.8 s); the truth is read before each sample's step.
#[test]
fn stroke_readings_carry_bias_quantization_and_noise() {
    let (bias, q, noise) = (0.004, 0.001, 0.0005);
    let b = paper(&[
        &format!("stroke.bias_m={bias}"),
        &format!("stroke.quantization_m={q}"),
        "sim.t_end_s=9",
    ]);
    let (mut worst, mut n, mut distinct) = (0.0f64, 0, std::collections::BTreeSet::new());
    each_sample_strokes(b, |truth, read| {
        for (s, &v) in truth.iter().zip(read) {
            // a whole number of steps (to the rounding of the multiplication)
            assert!(
                ((v / q) - (v / q).round()).abs() < 1e-9,
                "{v} is not on the {q} m grid"
            );
            worst = worst.max((v - (s + bias)).abs());
            distinct.insert((v / q).round() as i64);
            n += 1;
        }
    });
    assert!(n > 10_000, "{n} readings");
    assert!(
        worst <= q / 2.0 + 1e-12,
        "reading {worst} m off stroke + bias"
    );
    assert!(
        distinct.len() > 50,
        "the strokes moved over {} steps only",
        distinct.len()
    );
    // noise alone: the scatter about stroke + bias has the configured standard deviation
    let b = paper(&[
        &format!("stroke.bias_m={bias}"),
        &format!("stroke.noise_m={noise}"),
        "sim.t_end_s=6",
    ]);
    let (mut sum, mut sum2, mut n) = (0.0, 0.0, 0usize);
    each_sample_strokes(b, |truth, read| {
        for (s, v) in truth.iter().zip(read) {
            let e = v - s - bias;
            sum += e;
            sum2 += e * e;
            n += 1;
        }
    });
    let mean = sum / n as f64;
    let sd = (sum2 / n as f64 - mean * mean).sqrt();
    // n = 12 000: the mean within 4 standard errors, the deviation within 5% (its standard
    // error is 0.65%)
    assert!(
        mean.abs() < 4.0 * noise / (n as f64).sqrt(),
        "mean error {mean}"
    );
    assert!((sd / noise - 1.0).abs() < 0.05, "scatter {sd} for {noise}");
}
