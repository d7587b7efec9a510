//! Issue 32's core addition: `Simulation::controller_efforts` takes the controller's update
//! of a sample before the sample is stepped, so that stepping with exactly those efforts
//! (`advance_period(Some(..))`, what `erector.Simulation.step(sim.builtin_efforts())` does
//! from Python) runs as the controller alone: the same trace, bit for bit.
mod common;
use common::paper;
use erector::trace::MemoryTrace;

#[test]
fn stepping_with_the_controllers_own_efforts_is_the_controllers_run() {
    // 6 s: the free travel and the tips' touch at 4.8 s
    let sets = ["sim.t_end_s=6.0"];
    let sim = erector::control::simulation(paper(&sets));
    let mut alone = MemoryTrace::new(&sim.trace_schema());
    let a = erector::sim::run::run(sim, &mut alone, |_| {})
        .unwrap()
        .summary;

    let mut sim = erector::control::simulation(paper(&sets));
    let mut stepped = MemoryTrace::new(&sim.trace_schema());
    let mut periods = 0;
    while !sim.done() {
        let tau = sim.controller_efforts().expect("at a sample").to_vec();
        // asked twice at a sample, the controller updates once
        assert_eq!(sim.controller_efforts().unwrap(), &tau[..]);
        sim.advance_period(Some(&tau), &mut stepped).unwrap();
        periods += 1;
    }
    assert_eq!(sim.controller_efforts(), None, "the run has ended");
    let b = sim.summary();
    assert_eq!(stepped.rows(), periods);
    assert_eq!(alone.header(), stepped.header());
    let bits = |t: &MemoryTrace| t.data().iter().map(|x| x.to_bits()).collect::<Vec<_>>();
    assert!(bits(&alone) == bits(&stepped), "the traces differ");
    assert_eq!((a.steps, a.face_gap_final_m), (b.steps, b.face_gap_final_m));
    assert!(a.t_cylinder_contact_s.is_some());
}

/// A phase switch keeps the trace's columns: a controller declaring other telemetry than
/// the first one's is refused (the run goes on with the first), the same declaration is
/// taken; efforts given for one period hold, without a controller, into the next.
#[test]
fn a_controller_swap_keeps_the_trace_columns_and_given_efforts_hold() {
    let mut sim = erector::control::simulation(paper(&["sim.t_end_s=0.02"]));
    let mut sink = MemoryTrace::new(&sim.trace_schema());
    sim.advance_period(None, &mut sink).unwrap();
    let refused = sim
        .set_controller(None)
        .expect_err("no telemetry against the hybrid's 12");
    assert!(refused.is_empty());
    let again = erector::control::builtin(sim.built());
    sim.set_controller(Some(again)).expect("the same columns");
    while sim.advance_period(None, &mut sink).unwrap() {}
    assert!(sim.summary().stable);

    let mut bare = erector::sim::Simulation::new(paper(&["sim.t_end_s=0.01"]), None);
    let tau: Vec<f64> = (0..bare.efforts().len()).map(|k| 10.0 * k as f64).collect();
    let mut none = erector::trace::NoTrace;
    bare.advance_period(Some(&tau), &mut none).unwrap();
    assert_eq!(bare.efforts(), &tau[..]);
    bare.advance_period(None, &mut none).unwrap();
    assert_eq!(
        bare.efforts(),
        &tau[..],
        "a zero-order hold without a controller"
    );
}
