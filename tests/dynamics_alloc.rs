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

/// The loop's work outside `world.step()`, at a state in contact with the ring and both tips
/// (the paper run stopped at 9 s), for 300 steps in each contact mode. Rapier's own step is
/// not counted: it allocates inside (its solver buffers are rebuilt every step), which is
/// beyond this crate's reach.
#[test]
fn the_loop_around_the_engine_does_not_allocate() {
    use erector::scenario::{load_scenario, ContactMode};
    use erector::sensor::{Encoders, FtSensor};
    use erector::sim;
    let path = concat!(env!("CARGO_MANIFEST_DIR"), "/scenarios/paper.toml");
    for mode in [ContactMode::Engine, ContactMode::Analytic] {
        let mut sc = load_scenario(path.as_ref(), &[]).unwrap();
        sc.contact = mode;
        sc.sim.t_end_s = 9.0;
        let urdf = sim::setup::resolve_urdf(&sc, path.as_ref());
        let mut b = sim::build(&sc, &urdf).unwrap();
        sim::run::run(&mut b, None, |_| {}).unwrap();
        assert!(
            b.env.sources.iter().all(|s| s.force_W.norm() > 1.0),
            "{mode:?}: ring and tips must be in contact at 9 s"
        );
        let mut ft = FtSensor::new(&sc.sensor, &sc.faults, sc.seed);
        let mut enc = Encoders::new(&sc.encoder, &sc.faults, sc.seed);
        let dir = std::env::temp_dir().join(format!("erector-alloc-{}", std::process::id()));
        std::fs::create_dir_all(&dir).unwrap();
        let header: Vec<String> = (0..40).map(|k| format!("c{k}")).collect();
        let mut tw = erector::trace::TraceWriter::create(&dir.join("t.csv"), &header).unwrap();
        let (mut q, mut qd) = (vec![0.0; 7], vec![0.0; 7]);
        let (mut qm, mut qdm) = (vec![0.0; 7], vec![0.0; 7]);
        let row = vec![0.25; 38];
        let sensor_link = b.nominal.frames[b.sensor_frame].body_link(&b.nominal);
        let (mut n, mut rapier_list, mut engine) = (0, 0, 0);
        for k in 0..300 {
            let t = 9.0 + k as f64 * sc.sim.dt_s;
            let before = allocs();
            b.env.command_cylinders(&mut b.plant, t);
            n += allocs() - before;
            // the joint torques and the analytic contact forces: rapier records every body
            // its public API lends mutably in a list it takes (`mem::take`) at each step, so
            // that list grows again from empty: to the robot's 7 bodies (capacities 4 and 8)
            // and, in analytic mode, the 2 tips (16). Those are rapier's allocations: the
            // test checks each one is such a list (a Vec of 4, 8 or 16 body handles)
            let before = allocs();
            sizes_reset();
            b.plant.apply_torques();
            if mode == ContactMode::Analytic {
                b.env.apply_analytic(&mut b.plant);
            }
            rapier_list += allocs() - before;
            assert!(
                only_handle_lists(),
                "{mode:?}: an allocation applying the forces"
            );
            let before = allocs();
            b.plant.world.step();
            engine += allocs() - before;
            let before = allocs();
            if mode == ContactMode::Engine {
                b.env.read_engine_contacts(&b.plant);
            }
            b.env.read_cylinders(&b.plant);
            b.plant.q_into(&mut q);
            b.plant.qd_into(&mut qd);
            let x_ws = b.plant.link_pose(sensor_link);
            let (f_w, t_w) = b.env.wrench_about(&x_ws.translation.vector);
            enc.sample(t, &q, &qd, &mut qm, &mut qdm);
            let r = ft.sample(t, &f_w, &t_w, &x_ws.rotation.to_rotation_matrix(), 1e-3);
            assert!(r.force_S.norm() > 0.0);
            std::hint::black_box(b.env.segment_pose(&b.plant));
            for &a in &b.env.acting {
                std::hint::black_box(b.env.tip_position(&b.plant, a));
            }
            tw.row(t, "ring", &row).unwrap();
            n += allocs() - before;
        }
        tw.finish().unwrap();
        let _ = std::fs::remove_dir_all(&dir);
        eprintln!(
            "{mode:?}, 300 steps: {n} allocations in our code, {rapier_list} in rapier's \
             modified-body list, {engine} inside world.step()"
        );
        assert_eq!(
            n, 0,
            "{mode:?}: {n} heap allocations in 300 steps around the engine"
        );
        let lists = if mode == ContactMode::Analytic { 3 } else { 2 };
        assert!(
            rapier_list <= lists * 300,
            "{mode:?}: {rapier_list} allocations applying the forces"
        );
    }
}
