//! Criterion benches of the kernels `erector bench` times (issue 6): the controller model's
//! terms, the controller update, the bare engine step and a slice of the full loop.
//! `cargo bench --bench kernels`; the figures in results/bench.md come from `erector bench`.
use criterion::{criterion_group, criterion_main, Criterion};
use erector::control::HybridController as Controller;
use erector::dynamics::{self, crba::crba, jacobian, DynData};
use erector::scenario::load_scenario;
use erector::sim;
use std::hint::black_box;

fn paper() -> (erector::scenario::Scenario, std::path::PathBuf) {
    let path = concat!(env!("CARGO_MANIFEST_DIR"), "/scenarios/paper.toml");
    let sc = load_scenario(path.as_ref(), &[]).expect("paper scenario");
    let urdf = sim::setup::resolve_urdf(&sc, path.as_ref());
    (sc, urdf)
}

fn kernels(c: &mut Criterion) {
    let (sc, urdf) = paper();
    let b = sim::build(&sc, &urdf).expect("build");
    let m = b.controller_model.clone();
    let seg = b.segment_frame;
    let mut d = DynData::new(&m);
    // a new state every call (q0 fixed), as in a run: see `bench_states`
    let (qs, qd) = (
        erector::sim::fixtures::bench_states(),
        erector::sim::fixtures::BENCH_QD,
    );
    let mut k = 0;
    let mut next = move || {
        k = (k + 1) % qs.len();
        qs[k]
    };
    let mut out = [0.0; 7];
    c.bench_function("crba D(q)", |bch| {
        bch.iter(|| black_box(crba(&m, &mut d, &next())[(0, 0)]))
    });
    c.bench_function("rnea C(q,qd)qd + phi(q)", |bch| {
        bch.iter(|| {
            dynamics::bias(&m, &mut d, &next(), &qd, &mut out);
            black_box(out[1])
        })
    });
    c.bench_function("jacobian J(q)", |bch| {
        bch.iter(|| black_box(jacobian::frame_jacobian(&m, &mut d, &next(), seg)[(0, 1)]))
    });
    c.bench_function("jdot_qdot", |bch| {
        bch.iter(|| black_box(jacobian::frame_jdot_qdot(&m, &mut d, &next(), &qd, seg)[0]))
    });
    c.bench_function("all model terms, one pass", |bch| {
        bch.iter(|| black_box(jacobian::all_terms(&m, &mut d, &next(), &qd, seg)[0]))
    });
    let mut ctrl = Controller::new(
        m.clone(),
        &sc.controller,
        erector::control::builtin::setup(&b),
    );
    let mut meas =
        erector::sim::fixtures::bench_measurements(&b, &erector::sim::fixtures::BENCH_Q, &qd);
    c.bench_function("controller update", |bch| {
        bch.iter(|| {
            meas.q.copy_from_slice(&next());
            meas.ft.seq += 1; // a fresh reading each update, as from the sensor
            ctrl.update(&meas);
            black_box(ctrl.tau()[1])
        })
    });
    let mut bb = sim::build(&sc, &urdf).expect("build");
    c.bench_function("bare engine step (rest, no contact)", |bch| {
        bch.iter(|| bb.plant.engine_step())
    });
}

fn full_loop(c: &mut Criterion) {
    let (mut sc, urdf) = paper();
    // the first 0.1 s (free motion) of the paper run: loop + controller + sensor, no trace
    sc.sim.t_end_s = 0.1;
    let mut g = c.benchmark_group("loop");
    g.sample_size(20);
    g.bench_function("paper run, first 100 simulated ms", |bch| {
        bch.iter_batched(
            || sim::build(&sc, &urdf).expect("build"),
            |b| {
                black_box(
                    sim::run::run(
                        erector::control::simulation(b),
                        &mut erector::trace::NoTrace,
                        |_| {},
                    )
                    .expect("run")
                    .summary
                    .steps,
                )
            },
            criterion::BatchSize::LargeInput,
        )
    });
    g.finish();
}

criterion_group!(benches, kernels, full_loop);
criterion_main!(benches);
