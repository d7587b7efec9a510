//! No heap allocation per call after setup: a counting global allocator around the model
//! terms the controller calls each step, the controller update, and the loop's own work
//! around the engine step (cylinder commands, joint torques, contact bookkeeping in both
//! contact modes, sensors, trace rows).
use erector::dynamics::{self, crba::crba, jacobian, rnea::rnea, DynData};
use erector::model::RobotModel;
use std::alloc::{GlobalAlloc, Layout, System};

struct Counting;
// per thread: the test harness runs tests (and allocates) on other threads meanwhile
thread_local! {
    static ALLOCS: std::cell::Cell<usize> = const { std::cell::Cell::new(0) };
    /// Whether every allocation since the last [`sizes_reset`] was one of a `Vec` of 4, 8 or
    /// 16 rapier body handles (8 bytes, align 4): see `the_loop_around_the_engine_...`.
    static ONLY_HANDLE_LISTS: std::cell::Cell<bool> = const { std::cell::Cell::new(true) };
}
fn allocs() -> usize {
    ALLOCS.with(|c| c.get())
}
fn sizes_reset() {
    ONLY_HANDLE_LISTS.with(|c| c.set(true));
}
fn only_handle_lists() -> bool {
    ONLY_HANDLE_LISTS.with(|c| c.get())
}
unsafe impl GlobalAlloc for Counting {
    unsafe fn alloc(&self, l: Layout) -> *mut u8 {
        let _ = ALLOCS.try_with(|c| c.set(c.get() + 1));
        let list = l.align() == 4 && [32, 64, 128].contains(&l.size());
        let _ = ONLY_HANDLE_LISTS.try_with(|c| c.set(c.get() && list));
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

/// The controller with q0 locked (six free joints) and with every joint free (seven: the
/// null-space path, `control::redundant`).
#[test]
fn controller_update_does_not_allocate() {
    controller_update_does_not_allocate_with(vec![0]);
    controller_update_does_not_allocate_with(vec![]);
}

fn controller_update_does_not_allocate_with(locked: Vec<usize>) {
    use erector::control::{ControllerSetup, CylinderGeometry, HybridController as Controller};
    use erector::scenario::Scenario;
    use erector::sensor::{FtReading, Measurements};
    use nalgebra::Vector3;
    let m =
        RobotModel::from_file(concat!(env!("CARGO_MANIFEST_DIR"), "/models/erector.urdf")).unwrap();
    let sc = Scenario::default_named("alloc");
    let setup = ControllerSetup {
        segment_frame: m.frame_id("segment").unwrap(),
        sensor_frame: m.frame_id("sensor").unwrap(),
        sector: erector::scene::Sector::from_segment(&sc.segment),
        reach: erector::scene::Sector::from_segment(&sc.segment),
        locked: locked.clone(),
        cylinders: CylinderGeometry {
            p0_W: vec![
                Vector3::new(0.47, -1.05, 2.38),
                Vector3::new(-0.47, -1.05, 2.38),
            ],
            axis_W: Vector3::y(),
        },
        // the flange sensor's compensation and tare run in the update too
        payload: Some(erector::control::PayloadSetup {
            payload: m
                .description
                .payload(
                    m.description
                        .links
                        .iter()
                        .position(|l| l.name == "sensor")
                        .unwrap(),
                )
                .unwrap(),
            gravity_W: m.gravity,
            inertia: true,
            tare: Some((0.0, 0.5)),
            identify_mass: true,
            lowpass_hz: 50.0,
        }),
        // the momentum observer runs in every update too, with a friction model
        coulomb_model: vec![100.0; 7],
        coulomb_velocity: 0.05,
        travel: None,
    };
    let mut ctrl = Controller::new(m, &sc.controller, setup);
    let mut meas = Measurements::new(7, 2);
    meas.ft = FtReading {
        force_S: Vector3::new(0.0, 400.0, 0.0),
        torque_S: Vector3::new(50.0, 0.0, 0.0),
        valid: true,
        saturated: false,
        seq: 1,
    };
    ctrl.update(&meas); // first update sets the desired pose
    let before = allocs();
    let mut acc = 0.0_f64;
    for k in 0..1000 {
        meas.t = k as f64 * 1e-3;
        meas.q[3] = 1e-4 * k as f64;
        meas.strokes[0] += 1e-5;
        meas.strokes[1] += 1e-5;
        meas.ft.seq += 1;
        ctrl.update(&meas);
        acc += ctrl.tau()[3];
    }
    let n = allocs() - before;
    assert!(acc.is_finite());
    assert_eq!(
        n, 0,
        "locked {locked:?}: {n} heap allocations in 1000 controller updates"
    );
}

thread_local! {
    static ENGINE_ALLOCS: std::cell::Cell<usize> = const { std::cell::Cell::new(0) };
    static ENGINE_START: std::cell::Cell<usize> = const { std::cell::Cell::new(0) };
    /// Whether every allocation outside the engine steps so far was a handle list.
    static LISTS_OUTSIDE: std::cell::Cell<bool> = const { std::cell::Cell::new(true) };
}

/// The plant's engine observer: allocations inside `world.step()` are counted apart and
/// left out of the handle-list check.
fn engine_observer(entering: bool) {
    if entering {
        let ok = LISTS_OUTSIDE.with(|c| c.get()) && only_handle_lists();
        LISTS_OUTSIDE.with(|c| c.set(ok));
        ENGINE_START.with(|c| c.set(allocs()));
    } else {
        let n = allocs() - ENGINE_START.with(|c| c.get());
        ENGINE_ALLOCS.with(|c| c.set(c.get() + n));
        sizes_reset();
    }
}

/// The real loop (`sim::Simulation`: sensors, controller, metrics, trace row, plant step)
/// for 300 steps from 9 s, in contact with the ring and both tips, in each contact mode.
/// Rapier's own `world.step()` is not counted (it allocates inside: its solver buffers are
/// rebuilt every step, beyond this crate's reach); every other allocation must be one of
/// rapier's modified-body lists (a `Vec` of 4, 8 or 16 body handles, which its public API
/// grows again after each step's `mem::take`), at most 3 a step.
#[test]
fn the_loop_around_the_engine_does_not_allocate() {
    use erector::scenario::{load_scenario, ContactMode};
    use erector::sim;
    let path = concat!(env!("CARGO_MANIFEST_DIR"), "/scenarios/paper.toml");
    // the third case: two engine steps a controller period, so the F/T's mean is taken
    let halved = vec!["sim.dt_s=0.0005".to_string()];
    for (mode, sets) in [
        (ContactMode::Engine, vec![]),
        (ContactMode::Analytic, vec![]),
        (ContactMode::Engine, halved),
    ] {
        let mut sc = load_scenario(path.as_ref(), &sets).unwrap();
        sc.contact = mode;
        let urdf = sim::setup::resolve_urdf(&sc, path.as_ref());
        let b = sim::build(&sc, &urdf).unwrap();
        let mut r = erector::control::simulation(b);
        let schema = r.trace_schema();
        let dir = std::env::temp_dir().join(format!("erector-alloc-{}", std::process::id()));
        std::fs::create_dir_all(&dir).unwrap();
        let mut tw = erector::trace::TraceWriter::create(&dir.join("t.csv"), &schema).unwrap();
        while r.t() < 9.0 {
            assert!(r.advance(&mut tw).unwrap());
        }
        let truth = r.plant().truth();
        assert!(
            truth.sources().iter().all(|s| s.force_W.norm() > 1.0),
            "{mode:?}: ring and tips must be in contact at 9 s"
        );
        r.plant_mut().set_engine_observer(Some(engine_observer));
        ENGINE_ALLOCS.with(|c| c.set(0));
        LISTS_OUTSIDE.with(|c| c.set(true));
        sizes_reset();
        let before = allocs();
        for _ in 0..300 {
            assert!(r.advance(&mut tw).unwrap());
        }
        let total = allocs() - before;
        let engine = ENGINE_ALLOCS.with(|c| c.get());
        let ours = total - engine;
        let lists_only = LISTS_OUTSIDE.with(|c| c.get()) && only_handle_lists();
        drop(r);
        tw.finish().unwrap();
        let _ = std::fs::remove_dir_all(&dir);
        eprintln!(
            "{mode:?}, 300 steps: {ours} allocations outside world.step() (rapier's \
             modified-body lists), {engine} inside it"
        );
        assert!(
            lists_only,
            "{mode:?}: an allocation outside the engine that is not a rapier handle list"
        );
        assert!(
            ours <= 3 * 300,
            "{mode:?}: {ours} allocations in 300 steps around the engine"
        );
    }
}
