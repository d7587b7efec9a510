//! The engine's outcome does not move with a discretization choice (issue 14): the segment
//! collider's facet count, the plant step. Runs to 16 s (flush at 10.8 s, settled by then);
//! the tolerances are the (2 mm and 3% / 2 mm and 0.3 mrad); results/convergence/
//! has the full study at 30 s.
use erector::report::Summary;
use erector::scenario::load_scenario;
use erector::sim;

fn run(sets: &[String]) -> Summary {
    let path = concat!(env!("CARGO_MANIFEST_DIR"), "/scenarios/paper.toml");
    let mut all = sets.to_vec();
    all.push("sim.t_end_s=16".into());
    let sc = load_scenario(path.as_ref(), &all).unwrap();
    let urdf = sim::setup::resolve_urdf(&sc, path.as_ref());
    let b = sim::build(&sc, &urdf).unwrap();
    sim::run::run(
        erector::control::simulation(b),
        &mut erector::trace::NoTrace,
        |_| {},
    )
    .unwrap()
    .summary
}

/// 7, 8, 9 and 24 facets (8 and 24 put a facet edge 10 mm from the tips; the former compound
/// collider ended 75.7, 43.5, -17.2 and 43.5 mm off tangentially with these four).
#[test]
fn facet_count_does_not_move_the_outcome() {
    let s: Vec<Summary> = [7, 8, 9, 24]
        .iter()
        .map(|p| run(&[format!("segment.pieces={p}")]))
        .collect();
    let t: Vec<f64> = s.iter().map(|x| x.inplane_tangential_final_m).collect();
    let tx: Vec<f64> = s
        .iter()
        .map(|x| x.torque_x_align_mean_nm.unwrap())
        .collect();
    let spread = |v: &[f64]| {
        v.iter().cloned().fold(f64::MIN, f64::max) - v.iter().cloned().fold(f64::MAX, f64::min)
    };
    assert!(spread(&t) < 0.002, "tangential offsets {t:?}");
    assert!(spread(&tx) < 0.03 * tx[1], "τx plateaus {tx:?}");
    assert!(s.iter().all(|x| x.pass), "all four pass");
}

#[test]
fn plant_step_does_not_move_the_outcome() {
    let a = run(&[]);
    let b = run(&["sim.dt_s=0.0005".into()]);
    let d = (a.inplane_tangential_final_m - b.inplane_tangential_final_m)
        .abs()
        .max((a.inplane_radial_final_m - b.inplane_radial_final_m).abs());
    assert!(d < 0.002, "offsets differ by {d} m");
    let da = (a.face_angle_final_rad - b.face_angle_final_rad).abs();
    assert!(da < 3e-4, "face angles differ by {da} rad");
}
