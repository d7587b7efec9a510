//! No heap allocation per call after setup: a counting global allocator around the model
//! terms the controller calls each step.
use erector::dynamics::{self, crba::crba, jacobian, rnea::rnea, DynData};
use erector::model::RobotModel;
use std::alloc::{GlobalAlloc, Layout, System};

struct Counting;
// per thread: the test harness runs tests (and allocates) on other threads meanwhile
thread_local! {
    static ALLOCS: std::cell::Cell<usize> = const { std::cell::Cell::new(0) };
}
fn allocs() -> usize {
    ALLOCS.with(|c| c.get())
}
unsafe impl GlobalAlloc for Counting {
    unsafe fn alloc(&self, l: Layout) -> *mut u8 {
        let _ = ALLOCS.try_with(|c| c.set(c.get() + 1));
        unsafe { System.alloc(l) }
    }
    unsafe fn dealloc(&self, p: *mut u8, l: Layout) {
        unsafe { System.dealloc(p, l) }
    }
}
#[global_allocator]
static A: Counting = Counting;

#[test]
fn model_terms_do_not_allocate() {
    let m =
        RobotModel::from_file(concat!(env!("CARGO_MANIFEST_DIR"), "/models/erector.urdf")).unwrap();
    let seg = m.frame_id("segment").unwrap();
    let mut d = DynData::new(&m);
    let mut q = [0.1; 7];
    let qd = [0.05; 7];
    let mut out = [0.0; 7];
    let before = allocs();
    let mut acc = 0.0;
    for k in 0..1000 {
        q[3] = 0.001 * k as f64;
        acc += crba(&m, &mut d, &q)[(0, 0)];
        acc += rnea(&m, &mut d, &q, &qd, &qd)[0];
        dynamics::coriolis(&m, &mut d, &q, &qd, &mut out);
        dynamics::gravity(&m, &mut d, &q, &mut out);
        m.friction(&qd, &mut out);
        acc += jacobian::frame_jacobian(&m, &mut d, &q, seg)[(0, 1)];
        acc += jacobian::frame_jdot_qdot(&m, &mut d, &q, &qd, seg)[0];
    }
    let n = allocs() - before;
    assert!(acc.is_finite());
    assert_eq!(
        n, 0,
        "{n} heap allocations in 1000 controller-model evaluations"
    );
}

#[test]
fn controller_update_does_not_allocate() {
    use erector::control::Controller;
    use erector::scenario::Scenario;
    use erector::sensor::{FtReading, Measurements};
    use nalgebra::Vector3;
    let m =
        RobotModel::from_file(concat!(env!("CARGO_MANIFEST_DIR"), "/models/erector.urdf")).unwrap();
    let sc = Scenario::default_named("alloc");
    let seg = m.frame_id("segment").unwrap();
    let sensor = m.frame_id("sensor").unwrap();
    let mut ctrl = Controller::new(m, &sc.controller, seg, sensor);
    let mut meas = Measurements {
        t: 0.0,
        q: vec![0.0; 7],
        qd: vec![0.0; 7],
        ft: FtReading {
            force_S: Vector3::new(0.0, 400.0, 0.0),
            torque_S: Vector3::new(50.0, 0.0, 0.0),
            valid: true,
            saturated: false,
        },
        tips_W: vec![
            Vector3::new(0.47, -1.05, 2.38),
            Vector3::new(-0.47, -1.05, 2.38),
        ],
    };
    ctrl.update(&meas); // first update sets the desired pose
    let before = allocs();
    let mut acc = 0.0;
    for k in 0..1000 {
        meas.t = k as f64 * 1e-3;
        meas.q[3] = 1e-4 * k as f64;
        meas.tips_W[0].y += 1e-5;
        meas.tips_W[1].y += 1e-5;
        acc += ctrl.update(&meas).tau[3];
    }
    let n = allocs() - before;
    assert!(acc.is_finite());
    assert_eq!(n, 0, "{n} heap allocations in 1000 controller updates");
}
