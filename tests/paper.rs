//! The paper's placement end to end (issue 4): engine and analytic contact, nominal and
//! perturbed controller model. Each criterion states its source.
use erector::report::Summary;
use erector::scenario::{load_scenario, ContactMode};
use erector::sim::{self, run::run};

fn run_paper(mode: ContactMode, model_error: bool, sets: &[&str]) -> Summary {
    let path = concat!(env!("CARGO_MANIFEST_DIR"), "/scenarios/paper.toml");
    let mut all: Vec<String> = sets.iter().map(|s| s.to_string()).collect();
    all.push(format!("model_error.enabled={model_error}"));
    let mut sc = load_scenario(path.as_ref(), &all).unwrap();
    sc.contact = mode;
    let urdf = sim::setup::resolve_urdf(&sc, path.as_ref());
    let mut b = sim::build(&sc, &urdf).unwrap();
    run(&mut b, None, |_| {}).unwrap().summary
}

fn check(s: &Summary, label: &str) {
    assert!(s.stable, "{label}: diverged: {:?}", s.stop_reason);
    // issue 4: tips touch at 4.8 ± 0.2 s, ring at 8.0 ± 0.3 s (paper §3.7)
    let tc = s.t_cylinder_contact_s.unwrap();
    let tr = s.t_ring_contact_s.unwrap();
    assert!((tc - 4.8).abs() <= 0.2, "{label}: tips touch at {tc}");
    assert!((tr - 8.0).abs() <= 0.3, "{label}: ring contact at {tr}");
    // f_d = 500 N: mean over the push and over the last second within ±5%
    let fm = s.force_y_mean_n.unwrap();
    let ff = s.force_y_final_n.unwrap();
    assert!(
        (fm - 500.0).abs() <= 25.0 && (ff - 500.0).abs() <= 25.0,
        "{label}: force {fm} / {ff}"
    );
    // smooth selection: no jump of S above 0.1 per sample
    assert!(
        s.selection_max_jump < 0.1,
        "{label}: S jumps by {}",
        s.selection_max_jump
    );
    // paper §4's precision
    assert!(
        s.face_angle_final_rad < 0.005 && s.face_gap_final_m < 0.01,
        "{label}: face {} rad / {} m",
        s.face_angle_final_rad,
        s.face_gap_final_m
    );
    assert!(s.pass);
    // the torque about C.x while the segment turns flush: the paper's regime, 600-1100 N m
    // (paper: about 800; its hand estimate 833)
    let ta = s.torque_x_align_mean_nm.unwrap();
    assert!(
        (600.0..=1100.0).contains(&ta),
        "{label}: alignment torque {ta}"
    );
    // the raw peak adds the ring impact and the flush re-contact (results/paper/README.md:
    // 1.1-1.25 kN m at the default ring stiffness, above the paper's regime): here only a
    // regression bound, far below the 10-30 kN m of the chattering contacts it replaced
    let tp = s.torque_x_peak_nm.unwrap();
    assert!(tp < 1500.0, "{label}: torque peak {tp}");
    // the Jacobian stays well conditioned along the placement path (issue 2 target < 100)
    assert!(
        s.cond_max < 100.0 && s.damped_samples == 0,
        "{label}: cond {}",
        s.cond_max
    );
}

#[test]
fn paper_engine_nominal() {
    check(
        &run_paper(ContactMode::Engine, false, &[]),
        "engine nominal",
    );
}

#[test]
fn paper_analytic_nominal() {
    check(
        &run_paper(ContactMode::Analytic, false, &[]),
        "analytic nominal",
    );
}

/// A 10% mass error leaves the feedback-linearized PD (P = 10) a gravity-induced static
/// error on the radial axis; integral action on the position axes recovers it (here on the
/// paper's controller exactly, without the disturbance observer).
#[test]
fn position_integral_recovers_in_plane_precision() {
    let without = run_paper(ContactMode::Engine, true, &["controller.dob_hz=0"]);
    let with = run_paper(
        ContactMode::Engine,
        true,
        &["controller.dob_hz=0", "controller.position_ki=2"],
    );
    check(&with, "engine perturbed, position_ki = 2");
    assert!(
        without.inplane_error_final_m > 0.02,
        "the paper's controller should show the static error: {}",
        without.inplane_error_final_m
    );
    assert!(
        with.inplane_error_final_m < 0.01,
        "with integral action: {}",
        with.inplane_error_final_m
    );
}

/// Monte Carlo run 31 of seed 1 (results/montecarlo/README.md): with the paper's controller
/// exactly, its 10% mass/inertia error makes the impedance-controlled pitch creep past the
/// 5 mrad criterion; the 1 Hz disturbance observer of `paper.toml` holds it (measured 0.1
/// mrad) and brings the alignment torque back to the nominal model's (~810 N m).
#[test]
fn disturbance_observer_holds_the_pitch_of_a_failing_draw() {
    let seed = "seed=5410385231616394461";
    let paper = run_paper(ContactMode::Engine, true, &[seed, "controller.dob_hz=0"]);
    assert!(
        paper.face_angle_final_rad > 0.005 && !paper.pass,
        "this draw should fail with the paper's laws: {} rad",
        paper.face_angle_final_rad
    );
    let dob = run_paper(ContactMode::Engine, true, &[seed]);
    check(&dob, "run 31 with the observer");
    // the criterion is 5 mrad; 1 mrad asks for a real hold, not a borderline pass
    assert!(
        dob.face_angle_final_rad < 0.001,
        "observer: {} rad",
        dob.face_angle_final_rad
    );
}

/// The two contact models on the paper scenario, within the tolerances that
/// results/compare/README.md states (and explains): tips onset within one sample, ring onset
/// within 50 ms (measured 7 ms: 4 ms from the analytic law's inset sample points), C.y force
/// within 1%, alignment torque within 15% (measured 8%: the centre of pressure moves inwards
/// in analytic mode), both faces flush by the paper's 5 mrad.
/// (These are also the paper's two perturbed runs: each meets every criterion of `check`.)
#[test]
fn contact_modes_agree_within_stated_tolerances() {
    let e = run_paper(ContactMode::Engine, true, &[]);
    let a = run_paper(ContactMode::Analytic, true, &[]);
    check(&e, "engine perturbed");
    check(&a, "analytic perturbed");
    let d = |x: Option<f64>, y: Option<f64>| (x.unwrap() - y.unwrap()).abs();
    assert!(d(e.t_cylinder_contact_s, a.t_cylinder_contact_s) <= 0.0015);
    assert!(d(e.t_ring_contact_s, a.t_ring_contact_s) <= 0.05);
    assert!(d(e.force_y_mean_n, a.force_y_mean_n) <= 0.01 * 500.0);
    let (te, ta) = (
        e.torque_x_align_mean_nm.unwrap(),
        a.torque_x_align_mean_nm.unwrap(),
    );
    assert!((te - ta).abs() <= 0.15 * te, "alignment torque {te} / {ta}");
    assert!(e.face_angle_final_rad < 0.005 && a.face_angle_final_rad < 0.005);
}
