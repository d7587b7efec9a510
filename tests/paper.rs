//! The paper's placement end to end (issues 4, 14): engine and analytic contact, nominal
//! and perturbed controller model, `paper.toml`'s controller and the paper's own. Each
//! criterion states its source.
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
    let b = sim::build(&sc, &urdf).unwrap();
    run(
        erector::control::simulation(b),
        &mut erector::trace::NoTrace,
        |_| {},
    )
    .unwrap()
    .summary
}

/// The paper's controller exactly (§3.7), on `paper.toml`'s scene and engine.
const PAPER_LAWS: [&str; 4] = [
    "controller.dob_hz=0",
    "controller.control_point=\"cog\"",
    "controller.impedance.p_li=500",
    "controller.impedance.d_li=250",
];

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
    // paper §4's precision: 0.005 rad, 0.01 m (face gap and the face centre in its slot),
    // and the ring held to the end of the run (30 s, 22 s after ring contact)
    assert!(
        s.face_angle_final_rad < 0.005
            && s.face_gap_final_m < 0.01
            && s.inplane_error_final_m < 0.01,
        "{label}: face {} rad / {} m, in-plane {} m",
        s.face_angle_final_rad,
        s.face_gap_final_m,
        s.inplane_error_final_m
    );
    assert!(
        s.t_ring_lost_s.is_none(),
        "{label}: ring lost at {:?}",
        s.t_ring_lost_s
    );
    assert!(s.pass, "{label}");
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

/// A 10% mass error leaves the feedback-linearized PD (P = 10) of the paper's controller a
/// gravity-induced static error on the radial (position-held) axis: 53 mm here; integral
/// action on the position axes recovers it. (Its tangential offset, the impedance's
/// compliance to the tips' sideways thrust, stays: see results/paper/README.md.)
#[test]
fn position_integral_recovers_the_radial_precision() {
    let without = run_paper(ContactMode::Engine, true, &PAPER_LAWS);
    let mut sets = PAPER_LAWS.to_vec();
    sets.push("controller.position_ki=2");
    let with = run_paper(ContactMode::Engine, true, &sets);
    assert!(
        without.inplane_radial_final_m.abs() > 0.02,
        "the paper's controller should show the static error: {}",
        without.inplane_radial_final_m
    );
    assert!(
        with.inplane_radial_final_m.abs() < 0.005,
        "with integral action: {}",
        with.inplane_radial_final_m
    );
    assert!(with.stable && with.face_angle_final_rad < 0.005);
}

/// Monte Carlo run 31 of seed 1: with the paper's controller exactly, its 10% mass/inertia
/// error makes the impedance-controlled pitch creep (measured 4.3 mrad at 30 s, against
/// 0.05 mrad with the nominal model; it passed 5 mrad before the engine's convergence study);
/// the 1 Hz disturbance observer (the paper's controller otherwise) holds it under 1 mrad.
#[test]
fn disturbance_observer_holds_the_pitch_of_a_failing_draw() {
    let seed = "seed=5410385231616394461";
    let mut sets = PAPER_LAWS.to_vec();
    sets.push(seed);
    let paper = run_paper(ContactMode::Engine, true, &sets);
    assert!(
        paper.face_angle_final_rad > 0.003 && !paper.pass,
        "this draw should creep with the paper's laws: {} rad",
        paper.face_angle_final_rad
    );
    sets[0] = "controller.dob_hz=1";
    let dob = run_paper(ContactMode::Engine, true, &sets);
    // the criterion is 5 mrad; 1 mrad asks for a real hold, not a borderline pass
    assert!(
        dob.face_angle_final_rad < 0.001,
        "observer: {} rad",
        dob.face_angle_final_rad
    );
}

/// The two contact models on the paper scenario (issue 14): after the convergence study's
/// engine setting, they agree on the outcome, not only on the regime: tips onset within one
/// sample, ring onset within 50 ms, C.y force within 1%, the final offsets within 5 mm (the
/// issue's bound; measured 0.05 mm) and the alignment torque within 10% (measured 1%), both
/// placements passing.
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
    assert!((te - ta).abs() <= 0.10 * te, "alignment torque {te} / {ta}");
    let dt = (e.inplane_tangential_final_m - a.inplane_tangential_final_m).abs();
    let dr = (e.inplane_radial_final_m - a.inplane_radial_final_m).abs();
    assert!(dt < 0.005 && dr < 0.005, "offsets differ by {dt} / {dr} m");
}
