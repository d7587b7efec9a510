//! `erector compare SCENARIO`: the same scenario and seed in engine and analytic contact,
//! time-aligned: DIR/compare.json (both summaries, their differences) and DIR/compare.csv
//! (the two traces side by side).
use super::args::{help_text, OutArgs, ScenarioArgs};
use crate::error::{Error, IoContext};
use crate::output::{partial, write_json, RunDir};
use crate::report::Summary;
use crate::scenario::{self, ContactMode};
use crate::sim;
use crate::trace::reader::TraceReader;
use clap::Args;
use std::io::{BufWriter, Write};
use std::path::{Path, PathBuf};

#[derive(Args, Debug)]
#[command(
    mut_arg(
        "scenario",
        help_text("The scenario file (TOML), run once in each contact mode")
    ),
    mut_arg(
        "out",
        help_text("Output directory (default runs/<scenario name>-compare/)")
    ),
    mut_arg(
        "sets",
        help_text("Override a scenario value: --set ring.rot_x_rad=0.08 (repeatable)")
    )
)]
pub struct CompareArgs {
    #[command(flatten)]
    pub out: OutArgs,
    #[command(flatten)]
    pub input: ScenarioArgs,
    /// Seed of every random draw (model error, sensor noise), the same in both modes.
    #[arg(long)]
    pub seed: Option<u64>,
    /// No human summary.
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
    /// Replace what DIR holds (another scenario's comparison, a run, a batch).
    #[arg(long)]
    pub force: bool,
}

fn run_mode(
    sc: &crate::scenario::Scenario,
    urdf: &Path,
    mode: ContactMode,
    dir: &Path,
    force: bool,
) -> anyhow::Result<Summary> {
    let mut sc = sc.clone();
    sc.contact = mode;
    let b = sim::build(&sc, urdf)?;
    let simulation = crate::control::simulation(b).with_stop(super::signals::stop().clone());
    super::check_trace_size(&simulation)?;
    let d = RunDir::create(dir, &scenario::scenario_hash(&sc), force)?;
    d.write_scenario(&sc, urdf)?;
    let mut w = d.trace_writer(&simulation.trace_schema())?;
    let r = sim::run::run(simulation, &mut w, |_| {})?;
    d.finish(Some(w), &r.summary)?;
    if !r.summary.complete {
        let (name, sig) = super::signals::stop().signal().unwrap_or(("a signal", 2));
        return Err(Error::Interrupted(
            sig,
            format!(
                "interrupted by {name} in the {} run: its trace is kept as {}/trace.csv.unfinished; no comparison written",
                mode.as_str(),
                dir.display()
            ),
        )
        .into());
    }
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

/// `package_dirs`: the command line's `--package-path` roots.
pub fn run(a: CompareArgs, package_dirs: &[PathBuf]) -> anyhow::Result<()> {
    let (sc, urdf) = a.input.load(a.seed, None, package_dirs)?;
    // the projected trace, before the directory is touched (issue 31)
    super::check_trace_size(&crate::control::simulation(sim::build(&sc, &urdf)?))?;
    let out = a.out.dir(&format!("{}-compare", sc.name));
    if a.replay {
        super::replay::require_rerun(&out)?;
    }
    crate::output::make_dir(&out)?;
    // the comparison owns its directory; compare.json (its manifest) goes first and comes last
    let _lock = crate::output::lock_dir(&out)?;
    let manifest = out.join("compare.json");
    if !a.force {
        if let Some(h) = crate::error::input::read_text(&manifest, crate::error::input::TOML_MAX)
            .ok()
            .and_then(|t| serde_json::from_str::<serde_json::Value>(&t).ok())
            .and_then(|v| v["scenario_hash"].as_str().map(String::from))
        {
            let here = scenario::scenario_hash(&sc);
            if h != here {
                return Err(Error::Input(format!(
                    "{}: a comparison of another scenario (scenario_hash {h}, this one {here}): choose another --out, or --force to replace it",
                    manifest.display()
                ))
                .into());
            }
        }
    }
    for f in ["compare.json", "compare.csv"] {
        let p = out.join(f);
        if p.exists() {
            std::fs::remove_file(&p).at(&p, "removing the previous comparison")?;
        }
    }
    super::signals::stop();
    let se = run_mode(
        &sc,
        &urdf,
        ContactMode::Engine,
        &out.join("engine"),
        a.force,
    )?;
    let sa = run_mode(
        &sc,
        &urdf,
        ContactMode::Analytic,
        &out.join("analytic"),
        a.force,
    )?;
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
        "scenario": sc.name, "seed": sc.seed, "scenario_hash": scenario::scenario_hash(&sc),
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
    write_json(&out.join("compare.json"), &j)?;
    if a.plot {
        crate::figures::compare_figures(&out)?;
    }
    if a.replay {
        let quiet = a.quiet || a.json;
        super::replay::write_recording(&out, &out.join("replay.rrd"), 1, quiet, package_dirs)?;
    }
    if a.json {
        outln!("{}", serde_json::to_string_pretty(&j)?);
    } else if !a.quiet {
        outln!(
            "{}: engine {} / analytic {}; ring contact {} vs {}, C.y force RMS difference {:.2} N, ring impulse {:.1} vs {:.1} N s; wrote {}/compare.json",
            sc.name,
            super::verdict_word(se.pass),
            super::verdict_word(sa.pass),
            never(se.t_ring_contact_s),
            never(sa.t_ring_contact_s),
            diff.force_y_rms_diff_n,
            diff.ring_impulse_engine_n_s,
            diff.ring_impulse_analytic_n_s,
            out.display()
        );
    }
    // exit 1 when a mode failed, naming what failed in each
    let failed: Vec<String> = [("engine", &se), ("analytic", &sa)]
        .iter()
        .filter(|(_, s)| !s.pass)
        .map(|(m, s)| {
            format!(
                "{m}: {}",
                crate::report::criteria::failing(&s.criteria).join("; ")
            )
        })
        .collect();
    if !failed.is_empty() {
        return Err(Error::RunFailed(format!("compare: {}", failed.join(" | "))).into());
    }
    Ok(())
}

/// `8.007 s`, or `never` for an event that did not happen.
fn never(t: Option<f64>) -> String {
    t.map_or_else(|| "never".into(), |t| format!("{t:.3} s"))
}

/// Writes the two traces side by side (`compare.csv`: time, then every engine column, then
/// every analytic column) and their differences over the contact phases.
fn side_by_side(
    e: &Path,
    a: &Path,
    out: &Path,
    se: &Summary,
    sa: &Summary,
) -> anyhow::Result<TraceDiff> {
    let mut re = TraceReader::open(e)?;
    let mut ra = TraceReader::open(a)?;
    let tmp = partial(out);
    let mut w = BufWriter::new(std::fs::File::create(&tmp).at(&tmp, "creating")?);
    let mut header = vec!["t_s".to_string()];
    header.extend(re.header[1..].iter().map(|c| format!("engine_{c}")));
    header.extend(ra.header[1..].iter().map(|c| format!("analytic_{c}")));
    writeln!(w, "{}", header.join(",")).at(&tmp, "writing")?;
    let (ce, ca) = (re.cols.clone(), ra.cols.clone());
    let first =
        |x: Option<f64>, y: Option<f64>| x.into_iter().chain(y).fold(f64::INFINITY, f64::min);
    let t_cyl = first(se.t_cylinder_contact_s, sa.t_cylinder_contact_s);
    let t_ring = first(se.t_ring_contact_s, sa.t_ring_contact_s);
    let mut d = TraceDiff::default();
    let (mut sf, mut nf, mut st, mut nt) = (0.0, 0usize, 0.0, 0usize);
    let mut prev_t: Option<f64> = None;
    let (mut ve, mut va) = (Vec::new(), Vec::new());
    let mut line = String::new();
    let mut num = ryu::Buffer::new();
    loop {
        let (Some(me), Some(ma)) = (re.next_row(&mut ve)?, ra.next_row(&mut va)?) else {
            break;
        };
        let t = ve[ce.t];
        if va[ca.t] != t {
            return Err(Error::Input(format!(
                "{} and {}: not time-aligned at t = {} / {}",
                e.display(),
                a.display(),
                t,
                va[ca.t]
            ))
            .into());
        }
        line.clear();
        for (k, (v, m)) in [(&ve, me), (&va, ma)].into_iter().enumerate() {
            let c = if k == 0 { &ce } else { &ca };
            for (i, x) in v.iter().enumerate() {
                if k == 1 && i == c.t {
                    continue;
                }
                if !line.is_empty() {
                    line.push(',');
                }
                if i == c.mode {
                    line.push_str(m.as_str());
                } else {
                    push_num(&mut line, &mut num, *x, i == c.t);
                }
            }
        }
        line.push('\n');
        w.write_all(line.as_bytes()).at(&tmp, "writing")?;
        let dt = prev_t.map(|p| t - p).unwrap_or(0.0);
        prev_t = Some(t);
        if t >= t_cyl {
            let x = ve[ce.sensor_C[1]] - va[ca.sensor_C[1]];
            if x.is_finite() {
                sf += x * x;
                nf += 1;
            }
        }
        if t >= t_ring {
            let x = ve[ce.sensor_C[3]] - va[ca.sensor_C[3]];
            st += x * x;
            nt += 1;
        }
        // the ring's force on the segment along W.y is negative (it pushes back)
        if let Some(tr) = se.t_ring_contact_s {
            if t >= tr && t < tr + 0.1 {
                d.ring_impulse_engine_n_s += -ve[ce.sources[0][1]] * dt;
            }
        }
        if let Some(tr) = sa.t_ring_contact_s {
            if t >= tr && t < tr + 0.1 {
                d.ring_impulse_analytic_n_s += -va[ca.sources[0][1]] * dt;
            }
        }
        d.samples += 1;
    }
    w.flush().at(&tmp, "writing")?;
    drop(w);
    std::fs::rename(&tmp, out).at(out, "renaming into place")?;
    d.force_y_rms_diff_n = (sf / nf.max(1) as f64).sqrt();
    d.torque_x_rms_diff_nm = (st / nt.max(1) as f64).sqrt();
    Ok(d)
}

/// A number as the trace writes it: time by `Display`, the rest in ryu's shortest form.
fn push_num(line: &mut String, num: &mut ryu::Buffer, x: f64, is_time: bool) {
    if is_time || !x.is_finite() {
        line.push_str(&format!("{x}"));
    } else {
        line.push_str(num.format_finite(x));
    }
}
