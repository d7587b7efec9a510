//! No heap allocation per call after setup: a counting global allocator around the model
//! terms the controller calls each step.
use erector::dynamics::{self, crba::crba, jacobian, rnea::rnea, DynData};
use erector::model::RobotModel;
use std::alloc::{GlobalAlloc, Layout, System};
use std::sync::atomic::{AtomicUsize, Ordering};

struct Counting;
static ALLOCS: AtomicUsize = AtomicUsize::new(0);
unsafe impl GlobalAlloc for Counting {
    unsafe fn alloc(&self, l: Layout) -> *mut u8 {
        ALLOCS.fetch_add(1, Ordering::SeqCst);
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
    let before = ALLOCS.load(Ordering::SeqCst);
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
    let n = ALLOCS.load(Ordering::SeqCst) - before;
    assert!(acc.is_finite());
    assert_eq!(
        n, 0,
        "{n} heap allocations in 1000 controller-model evaluations"
    );
}
