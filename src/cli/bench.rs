//! `erector bench [SCENARIO] [--json]`: medians and spread of the costs that matter, with
//! warm-up and many repetitions (wall clock; no timed assertions anywhere in the tests).
use super::args::{help_text, SetArgs};
use crate::batch;
use crate::control::HybridController;
use crate::dynamics::{self, crba::crba, jacobian, rnea::rnea, DynData};
use crate::error::IoContext;
use crate::scenario::{self, ContactMode};
use crate::sim;
use crate::sim::fixtures::{bench_measurements, bench_states, time_it, Stat, BENCH_Q, BENCH_QD};
use clap::Args;
use serde::Serialize;
use std::path::{Path, PathBuf};
use std::time::Instant;

#[derive(Args, Debug)]
#[command(mut_arg(
    "sets",
    help_text("Scenario overrides, as for `run` (e.g. --set sim.solver_iterations=1)")
))]
pub struct BenchArgs {
    /// The scenario (default scenarios/paper.toml, or the copy of it built into the binary
    /// when run outside the checkout).
    pub scenario: Option<PathBuf>,
    /// Print the figures as JSON.
    #[arg(long)]
    pub json: bool,
    /// Runs per Monte Carlo throughput measurement.
    #[arg(long, default_value_t = 4)]
    pub mc_runs: usize,
    #[command(flatten)]
    pub set: SetArgs,
    /// Only the full loop (the paper run, both contact modes): for configuration tables.
    #[arg(long)]
    pub loop_only: bool,
}

#[derive(Debug, Serialize)]
pub struct Bench {
    pub machine: String,
    pub crba: Stat,
    pub bias_rnea: Stat,
    pub gravity: Stat,
    pub jacobian: Stat,
    pub jdot_qdot: Stat,
    pub all_model_terms: Stat,
    pub controller_update: Stat,
    pub plant_step_engine: Stat,
    pub plant_step_analytic: Stat,
    /// The erector's multibody alone (no segment collider, ring or cylinders), at rest
    /// without gravity: docs/DESIGN.md §9's reference figure is of this kind.
    pub plant_step_arm_only: Stat,
    pub loop_us_per_sim_ms_engine: f64,
    pub loop_us_per_sim_ms_analytic: f64,
    /// Of the loop's time, the part inside the engine's own step (`world.step()`), in the
    /// same run: the loop's overhead is `loop / engine`.
    pub engine_us_per_sim_ms_engine: f64,
    pub engine_us_per_sim_ms_analytic: f64,
    pub loop_over_engine_engine: f64,
    pub loop_over_engine_analytic: f64,
    /// The engine-mode loop with its trace streamed to a file (as `erector run` does).
    pub loop_us_per_sim_ms_engine_with_trace: f64,
    pub paper_wall_s_engine: f64,
    pub paper_realtime_factor_engine: f64,
    pub montecarlo_runs_per_s_jobs1: f64,
    pub montecarlo_runs_per_s_all: f64,
    pub cores: usize,
}

/// The paper scenario and the erector's URDF as built into the binary (the same files).
const PAPER_TOML: &str = include_str!("../../scenarios/paper.toml");
const ERECTOR_URDF: &str = include_str!("../../models/erector.urdf");

/// The scenario to measure: the one given, `scenarios/paper.toml` here, or else the built-in
/// copy written to a temporary directory (removed when the returned guard drops).
fn bench_scenario(given: Option<&Path>) -> anyhow::Result<(PathBuf, Option<TempCopy>)> {
    if let Some(p) = given {
        return Ok((p.into(), None));
    }
    let here = PathBuf::from("scenarios/paper.toml");
    if here.exists() {
        return Ok((here, None));
    }
    let dir = std::env::temp_dir().join(format!("erector-bench-paper-{}", std::process::id()));
    let write = |rel: &str, text: &str| -> anyhow::Result<()> {
        let p = dir.join(rel);
        std::fs::create_dir_all(p.parent().unwrap_or(&dir))
            .and_then(|_| std::fs::write(&p, text))
            .at(&p, "writing the built-in paper scenario")?;
        Ok(())
    };
    write("scenarios/paper.toml", PAPER_TOML)?;
    write("models/erector.urdf", ERECTOR_URDF)?;
    Ok((dir.join("scenarios/paper.toml"), Some(TempCopy(dir))))
}

/// Removes the built-in scenario's temporary copy.
struct TempCopy(PathBuf);
impl Drop for TempCopy {
    fn drop(&mut self) {
        let _ = std::fs::remove_dir_all(&self.0);
    }
}

/// The controller's model kernels and the controller update, each on changing states.
struct Kernels {
    crba: Stat,
    bias: Stat,
    gravity: Stat,
    jacobian: Stat,
    jdot_qdot: Stat,
    all_terms: Stat,
    controller: Stat,
}

fn kernels(b: &sim::Built, sc: &scenario::Scenario) -> Kernels {
    let m = b.controller_model.clone();
    let seg = b.segment_frame;
    let mut d = DynData::new(&m);
    let (qs, qd) = (bench_states(), BENCH_QD);
    let mut out = [0.0; 7];
    let (nb, per) = (200, 200);
    let mut k = 0;
    let mut next = || {
        k = (k + 1) % qs.len();
        &qs[k]
    };
    let crba_t = time_it(nb, per, || {
        std::hint::black_box(crba(&m, &mut d, next())[(0, 0)]);
    });
    let bias_t = time_it(nb, per, || {
        dynamics::bias(&m, &mut d, next(), &qd, &mut out);
        std::hint::black_box(out[1]);
    });
    let grav_t = time_it(nb, per, || {
        dynamics::gravity(&m, &mut d, next(), &mut out);
        std::hint::black_box(out[1]);
    });
    let jac_t = time_it(nb, per, || {
        std::hint::black_box(jacobian::frame_jacobian(&m, &mut d, next(), seg)[(0, 1)]);
    });
    let jd_t = time_it(nb, per, || {
        std::hint::black_box(jacobian::frame_jdot_qdot(&m, &mut d, next(), &qd, seg)[0]);
    });
    let all_t = time_it(nb, per, || {
        std::hint::black_box(jacobian::all_terms(&m, &mut d, next(), &qd, seg)[0]);
    });
    std::hint::black_box(rnea(&m, &mut d, next(), &qd, &qd)[0]);
    let mut ctrl =
        HybridController::new(m.clone(), &sc.controller, crate::control::builtin::setup(b));
    let mut meas = bench_measurements(b, &BENCH_Q, &qd);
    let ctrl_t = time_it(nb, per, || {
        meas.q.copy_from_slice(next());
        meas.ft.seq += 1;
        ctrl.update(&meas);
        std::hint::black_box(ctrl.tau()[1]);
    });
    Kernels {
        crba: crba_t,
        bias: bias_t,
        gravity: grav_t,
        jacobian: jac_t,
        jdot_qdot: jd_t,
        all_terms: all_t,
        controller: ctrl_t,
    }
}

/// The bare engine step of the scenario's world (robot at rest, no contact).
fn engine_step(sc: &scenario::Scenario, urdf: &Path, mode: ContactMode) -> anyhow::Result<Stat> {
    let mut s = sc.clone();
    s.contact = mode;
    let mut bb = sim::build(&s, urdf)?;
    Ok(time_it(50, 40, || bb.plant.engine_step()))
}

/// The erector's multibody alone (no scene), at rest without gravity.
fn arm_alone_step(b: &sim::Built, sc: &scenario::Scenario) -> Stat {
    let q = b.plant.truth().q();
    let held: Vec<(usize, crate::Real)> = b.locked.iter().map(|&k| (k, q[k])).collect();
    let mut p = crate::plant::Multibody::new(&b.nominal, true, &held, sc.sim.dt_s);
    p.configure(&sc.sim);
    p.set_gravity(nalgebra::Vector3::zeros());
    p.set_state(&q, &vec![0.0; q.len()]);
    time_it(50, 40, || p.step())
}

/// The whole run, the best of three (the VM's neighbours only ever add time), with or
/// without its trace: (wall s, inside the engine's step s, steps).
fn whole_run(
    sc: &scenario::Scenario,
    urdf: &Path,
    mode: ContactMode,
    traced: bool,
) -> anyhow::Result<(f64, f64, usize)> {
    let mut best = (f64::INFINITY, 0.0, 0);
    for _ in 0..3 {
        let mut s = sc.clone();
        s.contact = mode;
        let bb = sim::build(&s, urdf)?;
        let simulation = crate::control::simulation(bb);
        let tmp = std::env::temp_dir().join(format!("erector-bench-{}.csv", std::process::id()));
        let mut tw = if traced {
            Some(crate::trace::TraceWriter::create(
                &tmp,
                &simulation.trace_schema(),
            )?)
        } else {
            None
        };
        let t = Instant::now();
        let mut none = crate::trace::NoTrace;
        let sink: &mut dyn crate::trace::Sink = match tw.as_mut() {
            Some(w) => w,
            None => &mut none,
        };
        let mut simulation = simulation;
        while simulation.advance(sink)? {}
        let (r, bb) = simulation.finish();
        if let Some(w) = tw {
            w.finish()?;
        }
        let wall = t.elapsed().as_secs_f64();
        let _ = std::fs::remove_file(&tmp);
        if wall < best.0 {
            best = (wall, bb.plant.engine_time().as_secs_f64(), r.summary.steps);
        }
    }
    Ok(best)
}

/// `package_dirs`: the command line's `--package-path` roots.
pub fn run(a: BenchArgs, package_dirs: &[PathBuf]) -> anyhow::Result<()> {
    let (path, _keep) = bench_scenario(a.scenario.as_deref())?;
    let mut sc = scenario::load(&path, &a.set.sets, None, None)?;
    sc.robot.extra_package_dirs = package_dirs.to_vec();
    let urdf = sim::setup::resolve_urdf(&sc, &path);
    let b = sim::build(&sc, &urdf)?;
    let k = kernels(&b, &sc);
    let pse = engine_step(&sc, &urdf, ContactMode::Engine)?;
    let psa = engine_step(&sc, &urdf, ContactMode::Analytic)?;
    let psr = arm_alone_step(&b, &sc);
    let (we, ee, ne) = whole_run(&sc, &urdf, ContactMode::Engine, false)?;
    let (wa, ea, na) = whole_run(&sc, &urdf, ContactMode::Analytic, false)?;
    let (wt, _, nt) = whole_run(&sc, &urdf, ContactMode::Engine, true)?;
    let sim_ms = |n: usize| n as f64 * sc.sim.dt_s * 1e3;
    if a.loop_only {
        let v = serde_json::json!({
            "loop_us_per_sim_ms_engine": we * 1e6 / sim_ms(ne),
            "engine_us_per_sim_ms_engine": ee * 1e6 / sim_ms(ne),
            "loop_us_per_sim_ms_analytic": wa * 1e6 / sim_ms(na),
            "engine_us_per_sim_ms_analytic": ea * 1e6 / sim_ms(na),
            "loop_us_per_sim_ms_engine_with_trace": wt * 1e6 / sim_ms(nt),
            "paper_wall_s_engine": we,
        });
        outln!("{}", serde_json::to_string_pretty(&v)?);
        return Ok(());
    }
    let cores = std::thread::available_parallelism()
        .map(|n| n.get())
        .unwrap_or(1);
    let mc = |jobs: usize| -> anyhow::Result<f64> {
        let idx: Vec<usize> = (0..a.mc_runs).collect();
        let t = Instant::now();
        batch::run_jobs(
            &batch::montecarlo_jobs(&sc, sc.seed, &idx),
            &urdf,
            jobs,
            None,
            &crate::sim::StopFlag::default(),
            &|_| Ok(()),
        )?;
        Ok(a.mc_runs as f64 / t.elapsed().as_secs_f64())
    };
    let mc1 = mc(1)?;
    let mcn = mc(cores)?;
    let bench = Bench {
        machine: machine(),
        crba: k.crba,
        bias_rnea: k.bias,
        gravity: k.gravity,
        jacobian: k.jacobian,
        jdot_qdot: k.jdot_qdot,
        all_model_terms: k.all_terms,
        controller_update: k.controller,
        plant_step_engine: pse,
        plant_step_analytic: psa,
        plant_step_arm_only: psr,
        loop_us_per_sim_ms_engine: we * 1e6 / sim_ms(ne),
        loop_us_per_sim_ms_analytic: wa * 1e6 / sim_ms(na),
        engine_us_per_sim_ms_engine: ee * 1e6 / sim_ms(ne),
        engine_us_per_sim_ms_analytic: ea * 1e6 / sim_ms(na),
        loop_over_engine_engine: we / ee,
        loop_over_engine_analytic: wa / ea,
        loop_us_per_sim_ms_engine_with_trace: wt * 1e6 / sim_ms(nt),
        paper_wall_s_engine: we,
        paper_realtime_factor_engine: sim_ms(ne) / 1e3 / we,
        montecarlo_runs_per_s_jobs1: mc1,
        montecarlo_runs_per_s_all: mcn,
        cores,
    };
    if a.json {
        outln!("{}", serde_json::to_string_pretty(&bench)?);
    } else {
        let s = |n: &str, x: &Stat| {
            outln!(
                "  {n:28} {:9.3} µs  (p10 {:.3}, p90 {:.3})",
                x.median_us,
                x.p10_us,
                x.p90_us
            )
        };
        outln!("{}", bench.machine);
        s("D(q) (CRBA)", &bench.crba);
        s("C q̇ + φ (RNEA)", &bench.bias_rnea);
        s("φ(q)", &bench.gravity);
        s("J (segment frame)", &bench.jacobian);
        s("J̇ q̇", &bench.jdot_qdot);
        s("all model terms, one pass", &bench.all_model_terms);
        s("controller update", &bench.controller_update);
        s("plant step, engine", &bench.plant_step_engine);
        s("plant step, analytic", &bench.plant_step_analytic);
        s("plant step, arm alone", &bench.plant_step_arm_only);
        outln!(
            "  full loop: {:.1} µs per simulated ms (engine; {:.1} with the trace), {:.1} (analytic)",
            bench.loop_us_per_sim_ms_engine,
            bench.loop_us_per_sim_ms_engine_with_trace,
            bench.loop_us_per_sim_ms_analytic
        );
        outln!(
            "  of which inside world.step(): {:.1} (engine, loop/engine {:.2}x), {:.1} (analytic, {:.2}x)",
            bench.engine_us_per_sim_ms_engine,
            bench.loop_over_engine_engine,
            bench.engine_us_per_sim_ms_analytic,
            bench.loop_over_engine_analytic
        );
        outln!(
            "  paper scenario: {:.2} s wall, real-time factor {:.1}",
            bench.paper_wall_s_engine,
            bench.paper_realtime_factor_engine
        );
        outln!(
            "  Monte Carlo: {:.2} runs/s with 1 job, {:.2} with {} ({:.2}x)",
            mc1,
            mcn,
            cores,
            mcn / mc1
        );
    }
    Ok(())
}

fn machine() -> String {
    let cpu = std::fs::read_to_string("/proc/cpuinfo")
        .ok()
        .and_then(|t| {
            t.lines()
                .find(|l| l.starts_with("model name"))
                .map(|l| l.split(':').nth(1).unwrap_or("").trim().to_string())
        })
        .unwrap_or_else(|| "unknown CPU".into());
    format!(
        "{cpu}, {} cores",
        std::thread::available_parallelism()
            .map(|n| n.get())
            .unwrap_or(1)
    )
}
