//! `erector run SCENARIO`: one placement, trace and summary.
use super::InputError;
use crate::scenario::{self, ContactMode};
use crate::sim::{self, run::trace_header};
use crate::trace::TraceWriter;
use clap::Args;
use std::path::{Path, PathBuf};

#[derive(Args, Debug, Clone)]
pub struct RunArgs {
    /// The scenario file (TOML).
    pub scenario: PathBuf,
    /// Output directory (default results/<scenario name>/).
    #[arg(long)]
    pub out: Option<PathBuf>,
    /// Override a scenario value: --set ring.rot_x_rad=0.08 (repeatable).
    #[arg(long = "set", value_name = "KEY=VALUE")]
    pub sets: Vec<String>,
    /// Seed of every random draw (model error, sensor noise).
    #[arg(long)]
    pub seed: Option<u64>,
    /// Contact model.
    #[arg(long, value_enum)]
    pub contact: Option<ContactArg>,
    /// No progress bar or human summary.
    #[arg(long)]
    pub quiet: bool,
    /// Print the summary as JSON.
    #[arg(long)]
    pub json: bool,
    /// Draw the figures (Fig. 9-11) into DIR when the run ends.
    #[arg(long)]
    pub plot: bool,
    /// Write the Rerun recording DIR/replay.rrd when the run ends (`rerun` feature).
    #[arg(long)]
    pub replay: bool,
}

#[derive(clap::ValueEnum, Debug, Clone, Copy)]
pub enum ContactArg {
    Engine,
    Analytic,
}

/// Loads a scenario with the command line's overrides.
pub fn load(
    path: &Path,
    sets: &[String],
    seed: Option<u64>,
    contact: Option<ContactArg>,
) -> anyhow::Result<scenario::Scenario> {
    let mut sets = sets.to_vec();
    if let Some(s) = seed {
        sets.push(format!("seed={s}"));
    }
    if let Some(c) = contact {
        sets.push(format!(
            "contact=\"{}\"",
            match c {
                ContactArg::Engine => "engine",
                ContactArg::Analytic => "analytic",
            }
        ));
    }
    scenario::load_scenario(path, &sets).map_err(|e| InputError(e.to_string()).into())
}

pub fn run(a: RunArgs) -> anyhow::Result<()> {
    let sc = load(&a.scenario, &a.sets, a.seed, a.contact)?;
    sim::install_interrupt_handler();
    let urdf = sim::setup::resolve_urdf(&sc, &a.scenario);
    let mut built = sim::build(&sc, &urdf).map_err(|e| InputError(e.to_string()))?;
    let out = a
        .out
        .clone()
        .unwrap_or_else(|| PathBuf::from("results").join(&sc.name));
    if a.replay {
        super::replay::require_rerun(&out)?;
    }
    std::fs::create_dir_all(&out)?;
    crate::replay::write_scenario_copy(&sc, &urdf, &out)?;
    let trace_tmp = out.join("trace.csv.partial");
    let mut trace = TraceWriter::create(&trace_tmp, &trace_header(built.env.acting.len()))?;
    let bar = (!a.quiet && std::io::IsTerminal::is_terminal(&std::io::stderr())).then(|| {
        let b = indicatif::ProgressBar::new(1000);
        b.set_style(
            indicatif::ProgressStyle::with_template("{msg} [{bar:40}] {percent}% {elapsed}")
                .unwrap(),
        );
        b.set_message(sc.name.clone());
        b
    });
    let result = sim::run::run(&mut built, Some(&mut trace), |f| {
        if let Some(b) = &bar {
            b.set_position((f * 1000.0) as u64);
        }
    });
    if let Some(b) = bar {
        b.finish_and_clear();
    }
    let result = result?;
    trace.finish()?;
    std::fs::rename(&trace_tmp, out.join("trace.csv"))?;
    let s = &result.summary;
    let tmp = out.join("summary.json.partial");
    std::fs::write(&tmp, serde_json::to_string_pretty(s)? + "\n")?;
    std::fs::rename(&tmp, out.join("summary.json"))?;
    if a.plot {
        crate::report::plot::run_figures(&out)?;
    }
    if a.replay {
        super::replay::write_recording(&out, &out.join("replay.rrd"), 1, a.quiet || a.json)?;
    }
    if a.json {
        println!("{}", serde_json::to_string_pretty(s)?);
    } else if !a.quiet {
        print_summary(s, &out);
    }
    if !s.complete {
        return Err(super::RunFailed(format!(
            "interrupted: {} (trace and summary of what ran are written)",
            s.stop_reason.clone().unwrap_or_default()
        ))
        .into());
    }
    if !s.stable {
        return Err(super::RunFailed(format!(
            "run diverged: {}",
            s.stop_reason.clone().unwrap_or_default()
        ))
        .into());
    }
    if !s.pass {
        return Err(super::RunFailed(
            "run failed its criteria (face angle < 0.005 rad, face gap < 0.01 m)".into(),
        )
        .into());
    }
    let _ = ContactMode::Engine;
    Ok(())
}

fn opt(v: Option<f64>, unit: &str) -> String {
    v.map(|x| format!("{x:.3} {unit}"))
        .unwrap_or_else(|| "-".into())
}

pub fn print_summary(s: &crate::report::Summary, out: &Path) {
    println!(
        "{} ({} contact, seed {}): {}",
        s.scenario,
        s.contact,
        s.seed,
        if s.pass { "PASS" } else { "FAIL" }
    );
    println!(
        "  tips touch at {}, ring contact at {}",
        opt(s.t_cylinder_contact_s, "s"),
        opt(s.t_ring_contact_s, "s")
    );
    println!(
        "  C.y force: mean {} (std {}), final {}",
        opt(s.force_y_mean_n, "N"),
        opt(s.force_y_std_n, "N"),
        opt(s.force_y_final_n, "N")
    );
    println!(
        "  torque about C.x: peak {}, mean while turning flush {} (flush at {})",
        opt(s.torque_x_peak_nm, "N m"),
        opt(s.torque_x_align_mean_nm, "N m"),
        opt(s.t_aligned_s, "s")
    );
    println!(
        "  final face angle {:.5} rad, face gap {:.5} m, in-plane error {:.4} m",
        s.face_angle_final_rad, s.face_gap_final_m, s.inplane_error_final_m
    );
    if let Some(r) = &s.stop_reason {
        println!("  stopped: {r}");
    }
    println!(
        "  {} steps in {:.2} s; wrote {}/trace.csv and summary.json",
        s.steps,
        s.wall_s,
        out.display()
    );
}
