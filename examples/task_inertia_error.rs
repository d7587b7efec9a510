//! The controller model's task-space inertia error at the start pose, per Monte Carlo run:
//! `Λ̂ − Λ` on the axes of W at the segment frame T (the COG; the leading-face control point,
//! 58 mm radially and 0.5 m axially away, changes Λ_yy by a few kg), `Λ = (J D⁻¹ Jᵀ)⁻¹` over
//! the free joints, the controller's perturbed model against the truth's. The observer's estimate is off by `(Λ̂ − Λ) a` in a
//! transient (results/sensorless/README.md).
//!
//! `cargo run --release --example task_inertia_error -- SCENARIO RUNS_CSV > OUT.csv`
use erector::dynamics::{crba::crba, jacobian::frame_jacobian, DynData};
use erector::model::RobotModel;
use nalgebra::DMatrix;
use std::path::Path;

fn task_inertia(m: &RobotModel, q: &[f64], frame: usize, free: &[usize]) -> DMatrix<f64> {
    let mut data = DynData::new(m);
    let d = crba(m, &mut data, q).clone();
    let j = frame_jacobian(m, &mut data, q, frame).clone();
    let n = free.len();
    let jf = DMatrix::from_fn(6, n, |r, k| j[(r, free[k])]);
    let df = DMatrix::from_fn(n, n, |r, k| d[(free[r], free[k])]);
    let inv = df
        .try_inverse()
        .expect("the mass matrix is positive definite");
    (&jf * inv * jf.transpose())
        .try_inverse()
        .expect("six free joints away from a singularity")
}

fn main() -> anyhow::Result<()> {
    let args: Vec<String> = std::env::args().collect();
    anyhow::ensure!(
        args.len() == 3,
        "usage: task_inertia_error SCENARIO RUNS_CSV"
    );
    let path = Path::new(&args[1]);
    let mut runs = csv::Reader::from_path(&args[2])?;
    let seed_col = runs
        .headers()?
        .iter()
        .position(|h| h == "seed")
        .ok_or_else(|| anyhow::anyhow!("{}: no column seed", args[2]))?;
    println!("seed,dL_x_kg,dL_y_kg,dL_z_kg,dL_rx_kgm2,dL_ry_kgm2,dL_rz_kgm2,L_y_kg");
    for row in runs.records() {
        let seed: u64 = row?[seed_col].parse()?;
        let mut sc = erector::scenario::load_scenario(path, &[])?;
        sc.seed = seed;
        let urdf = erector::sim::setup::resolve_urdf(&sc, path);
        let b = erector::sim::setup::try_build(&sc, &urdf)?;
        let q = b.plant.truth().q();
        let free: Vec<usize> = (0..q.len()).filter(|k| !b.locked.contains(k)).collect();
        let l = task_inertia(&b.nominal, &q, b.segment_frame, &free);
        let lh = task_inertia(&b.controller_model, &q, b.segment_frame, &free);
        let d: Vec<String> = (0..6)
            .map(|i| format!("{:.3}", lh[(i, i)] - l[(i, i)]))
            .collect();
        println!("{seed},{},{:.3}", d.join(","), l[(1, 1)]);
    }
    Ok(())
}
