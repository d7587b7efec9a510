//! `erector compare SCENARIO`: the same scenario and seed in engine and analytic contact,
//! time-aligned: DIR/compare.json (both summaries, their differences) and DIR/compare.csv
//! (the two traces side by side).
use super::run::load;
use super::InputError;
use crate::report::Summary;
use crate::scenario::ContactMode;
use crate::sim::{self, run::trace_header};
use crate::trace::TraceWriter;
use clap::Args;
use std::io::{BufRead, BufReader, BufWriter, Write};
use std::path::{Path, PathBuf};

#[derive(Args, Debug)]
pub struct CompareArgs {
    pub scenario: PathBuf,
    /// Output directory (default results/<scenario name>-compare/).
    #[arg(long)]
    pub out: Option<PathBuf>,
    #[arg(long = "set", value_name = "KEY=VALUE")]
    pub sets: Vec<String>,
    #[arg(long)]
    pub seed: Option<u64>,
    #[arg(long)]
    pub quiet: bool,
    /// Draw the overlays when done.
    #[arg(long)]
    pub plot: bool,
    /// Print compare.json to stdout.
    #[arg(long)]
    pub json: bool,
    /// Write the Rerun recording DIR/replay.rrd of both modes (`rerun` feature).
    #[arg(long)]
    pub replay: bool,
}

fn run_mode(
    sc: &crate::scenario::Scenario,
    urdf: &Path,
    mode: ContactMode,
    dir: &Path,
) -> anyhow::Result<Summary> {
    let mut sc = sc.clone();
    sc.contact = mode;
    let mut b = sim::build(&sc, urdf).map_err(|e| InputError(e.to_string()))?;
    std::fs::create_dir_all(dir)?;
    crate::replay::write_scenario_copy(&sc, urdf, dir)?;
    let tmp = dir.join("trace.csv.partial");
    let mut w = TraceWriter::create(&tmp, &trace_header(b.env.acting.len()))?;
    let r = sim::run::run(&mut b, Some(&mut w), |_| {})?;
    w.finish()?;
    std::fs::rename(&tmp, dir.join("trace.csv"))?;
    std::fs::write(
        dir.join("summary.json"),
        serde_json::to_string_pretty(&r.summary)? + "\n",
    )?;
    Ok(r.summary)
}

/// Differences of two time-aligned traces.
#[derive(Debug, Default, serde::Serialize)]
pub struct TraceDiff {
    /// RMS of (engine - analytic) sensor C.y force over the contact phases (t >= first tip
    /// contact of either run), N; and of the torque about C.x after ring contact, N m.
    pub force_y_rms_diff_n: f64,
    pub torque_x_rms_diff_nm: f64,
    /// Ring impulse over the first 0.1 s of ring contact (N s), each mode.
    pub ring_impulse_engine_n_s: f64,
    pub ring_impulse_analytic_n_s: f64,
    pub samples: usize,
}

pub fn run(a: CompareArgs) -> anyhow::Result<()> {
    let sc = load(&a.scenario, &a.sets, a.seed, None)?;
    let urdf = sim::setup::resolve_urdf(&sc, &a.scenario);
    let out = a
        .out
        .clone()
        .unwrap_or_else(|| PathBuf::from("results").join(format!("{}-compare", sc.name)));
    if a.replay {
        super::replay::require_rerun(&out)?;
    }
    std::fs::create_dir_all(&out)?;
    let se = run_mode(&sc, &urdf, ContactMode::Engine, &out.join("engine"))?;
    let sa = run_mode(&sc, &urdf, ContactMode::Analytic, &out.join("analytic"))?;
    let diff = side_by_side(
        &out.join("engine/trace.csv"),
        &out.join("analytic/trace.csv"),
        &out.join("compare.csv"),
        &se,
        &sa,
    )?;
    let d = |x: Option<f64>, y: Option<f64>| match (x, y) {
        (Some(x), Some(y)) => serde_json::json!(x - y),
        _ => serde_json::Value::Null,
    };
    let j = serde_json::json!({
        "scenario": sc.name, "seed": sc.seed,
        "engine": se, "analytic": sa,
        "difference_engine_minus_analytic": {
            "t_cylinder_contact_s": d(se.t_cylinder_contact_s, sa.t_cylinder_contact_s),
            "t_ring_contact_s": d(se.t_ring_contact_s, sa.t_ring_contact_s),
            "t_aligned_s": d(se.t_aligned_s, sa.t_aligned_s),
            "force_y_mean_n": d(se.force_y_mean_n, sa.force_y_mean_n),
            "torque_x_peak_nm": d(se.torque_x_peak_nm, sa.torque_x_peak_nm),
            "torque_x_align_mean_nm": d(se.torque_x_align_mean_nm, sa.torque_x_align_mean_nm),
            "face_angle_final_rad": se.face_angle_final_rad - sa.face_angle_final_rad,
            "face_gap_final_m": se.face_gap_final_m - sa.face_gap_final_m,
            "inplane_error_final_m": se.inplane_error_final_m - sa.inplane_error_final_m,
        },
        "traces": diff,
    });
    let tmp = out.join("compare.json.partial");
    std::fs::write(&tmp, serde_json::to_string_pretty(&j)? + "\n")?;
    std::fs::rename(&tmp, out.join("compare.json"))?;
    if a.plot {
        crate::report::plot::compare_figures(&out)?;
    }
    if a.replay {
        super::replay::write_recording(&out, &out.join("replay.rrd"), 1, a.quiet || a.json)?;
    }
    if a.json {
        println!("{}", serde_json::to_string_pretty(&j)?);
    } else if !a.quiet {
        println!(
            "{}: engine {} / analytic {}; ring contact {:?} vs {:?} s, C.y force RMS difference {:.2} N, ring impulse {:.1} vs {:.1} N s; wrote {}/compare.json",
            sc.name,
            if se.pass { "PASS" } else { "FAIL" },
            if sa.pass { "PASS" } else { "FAIL" },
            se.t_ring_contact_s,
            sa.t_ring_contact_s,
            diff.force_y_rms_diff_n,
            diff.ring_impulse_engine_n_s,
            diff.ring_impulse_analytic_n_s,
            out.display()
        );
    }
    Ok(())
}

fn side_by_side(
    e: &Path,
    a: &Path,
    out: &Path,
    se: &Summary,
    sa: &Summary,
) -> anyhow::Result<TraceDiff> {
    let mut re = BufReader::new(std::fs::File::open(e)?).lines();
    let mut ra = BufReader::new(std::fs::File::open(a)?).lines();
    let header_of = |l: Option<std::io::Result<String>>| -> anyhow::Result<Vec<String>> {
        Ok(l.transpose()?
            .unwrap_or_default()
            .split(',')
            .map(String::from)
            .collect())
    };
    let he = header_of(re.next())?;
    let ha = header_of(ra.next())?;
    let mut w = BufWriter::new(std::fs::File::create(out.with_extension("csv.partial"))?);
    let mut header = vec!["t_s".to_string()];
    header.extend(he[1..].iter().map(|c| format!("engine_{c}")));
    header.extend(ha[1..].iter().map(|c| format!("analytic_{c}")));
    writeln!(w, "{}", header.join(","))?;
    let col = |h: &[String], name: &str| h.iter().position(|c| c == name);
    let (fe, fa) = (col(&he, "sensor_C_fy_n"), col(&ha, "sensor_C_fy_n"));
    let (te, ta) = (col(&he, "sensor_C_tx_nm"), col(&ha, "sensor_C_tx_nm"));
    let (ge, ga) = (col(&he, "ring_fy_n"), col(&ha, "ring_fy_n"));
    let t_cyl = se
        .t_cylinder_contact_s
        .into_iter()
        .chain(sa.t_cylinder_contact_s)
        .fold(f64::INFINITY, f64::min);
    let t_ring = se
        .t_ring_contact_s
        .into_iter()
        .chain(sa.t_ring_contact_s)
        .fold(f64::INFINITY, f64::min);
    let mut d = TraceDiff::default();
    let (mut sf, mut nf, mut st, mut nt) = (0.0, 0usize, 0.0, 0usize);
    let mut prev_t: Option<f64> = None;
    loop {
        let (le, la) = (re.next().transpose()?, ra.next().transpose()?);
        let (Some(le), Some(la)) = (le, la) else {
            break;
        };
        let ve: Vec<&str> = le.split(',').collect();
        let va: Vec<&str> = la.split(',').collect();
        let t: f64 = ve[0].parse()?;
        if va[0] != ve[0] {
            anyhow::bail!("traces are not time-aligned at t = {} / {}", ve[0], va[0]);
        }
        writeln!(w, "{},{},{}", ve[0], ve[1..].join(","), va[1..].join(","))?;
        let num = |v: &[&str], i: Option<usize>| {
            i.and_then(|i| v.get(i))
                .and_then(|s| s.parse::<f64>().ok())
                .unwrap_or(0.0)
        };
        let dt = prev_t.map(|p| t - p).unwrap_or(0.0);
        prev_t = Some(t);
        if t >= t_cyl {
            let x = num(&ve, fe) - num(&va, fa);
            if x.is_finite() {
                sf += x * x;
                nf += 1;
            }
        }
        if t >= t_ring {
            let x = num(&ve, te) - num(&va, ta);
            st += x * x;
            nt += 1;
        }
        if let Some(tr) = se.t_ring_contact_s {
            if t >= tr && t < tr + 0.1 {
                d.ring_impulse_engine_n_s += -num(&ve, ge) * dt;
            }
        }
        if let Some(tr) = sa.t_ring_contact_s {
            if t >= tr && t < tr + 0.1 {
                d.ring_impulse_analytic_n_s += -num(&va, ga) * dt;
            }
        }
        d.samples += 1;
    }
    w.flush()?;
    drop(w);
    std::fs::rename(out.with_extension("csv.partial"), out)?;
    d.force_y_rms_diff_n = (sf / nf.max(1) as f64).sqrt();
    d.torque_x_rms_diff_nm = (st / nt.max(1) as f64).sqrt();
    Ok(d)
}
