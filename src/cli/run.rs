//! `erector run SCENARIO`: one placement, trace and summary.
use super::args::{help_text, OutArgs, ScenarioArgs};
use super::ContactArg;
use crate::error::Error;
use crate::output::RunDir;
use crate::report::criteria;
use crate::scenario;
use crate::sim;
use clap::Args;
use std::path::{Path, PathBuf};

#[derive(Args, Debug, Clone)]
#[command(
    mut_arg("scenario", help_text("The scenario file (TOML)")),
    mut_arg("out", help_text("Output directory (default runs/<scenario name>/)")),
    mut_arg(
        "sets",
        help_text("Override a scenario value: --set ring.rot_x_rad=0.08 (repeatable)")
    )
)]
pub struct RunArgs {
    #[command(flatten)]
    pub out: OutArgs,
    #[command(flatten)]
    pub input: ScenarioArgs,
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
    /// Replace what DIR holds when it is another scenario's result or a batch.
    #[arg(long)]
    pub force: bool,
}

/// `package_dirs`: the command line's `--package-path` roots.
pub fn run(a: RunArgs, package_dirs: &[PathBuf]) -> anyhow::Result<()> {
    let (sc, urdf) = a
        .input
        .load(a.seed, a.contact.map(Into::into), package_dirs)?;
    super::signals::stop();
    let built = sim::build(&sc, &urdf)?;
    let out = a.out.dir(&sc.name);
    if a.replay {
        super::replay::require_rerun(&out)?;
    }
    let simulation = crate::control::simulation(built).with_stop(super::signals::stop().clone());
    super::check_trace_size(&simulation)?;
    let dir = RunDir::create(&out, &scenario::scenario_hash(&sc), a.force)?;
    dir.write_scenario(&sc, &urdf)?;
    let mut trace = dir.trace_writer(&simulation.trace_schema())?;
    let bar = super::progress_bar(
        a.quiet,
        1000,
        "{msg} {bar} {percent:>3}% {elapsed} elapsed, ETA {eta}",
        sc.name.clone(),
    );
    let result = sim::run::run(simulation, &mut trace, |f| {
        if let Some(b) = &bar {
            b.set_position((f * 1000.0) as u64);
        }
    });
    if let Some(b) = bar {
        b.finish_and_clear();
    }
    let result = result?;
    let s = &result.summary;
    dir.finish(Some(trace), s)?;
    if a.plot {
        crate::figures::run_figures(&out, package_dirs)?;
    }
    if a.replay {
        let quiet = a.quiet || a.json;
        super::replay::write_recording(&out, &out.join("replay.rrd"), 1, quiet, package_dirs)?;
    }
    if a.json {
        outln!("{}", serde_json::to_string_pretty(s)?);
    } else if !a.quiet {
        print_summary(s, &out);
    }
    verdict(s)
}

/// The run's outcome as an error, if it is not a pass.
pub fn verdict(s: &crate::report::Summary) -> anyhow::Result<()> {
    let why = s.stop_reason.clone().unwrap_or_default();
    if !s.complete {
        return Err(Error::Interrupted(
            super::signals::stop().signal().map_or(2, |s| s.1),
            format!(
                "{why}: what ran is kept (trace.csv.unfinished, summary.json with complete: false)"
            ),
        )
        .into());
    }
    if !s.stable {
        return Err(Error::RunFailed(format!("run diverged: {why}")).into());
    }
    if !s.pass {
        let failing = criteria::failing(&s.criteria);
        return Err(Error::RunFailed(format!("run failed: {}", failing.join("; "))).into());
    }
    Ok(())
}

/// `8.007 s`, or `-` for a missing value.
pub fn opt(v: Option<f64>, unit: &str) -> String {
    v.map(|x| format!("{x:.3} {unit}"))
        .unwrap_or_else(|| "-".into())
}

pub fn print_summary(s: &crate::report::Summary, out: &Path) {
    outln!(
        "{} ({} contact, seed {}): {}",
        s.scenario,
        s.contact,
        s.seed,
        super::verdict_word(s.pass)
    );
    outln!(
        "  tips touch at {}, ring contact at {}",
        opt(s.t_cylinder_contact_s, "s"),
        opt(s.t_ring_contact_s, "s")
    );
    outln!(
        "  C.y force: mean {} (std {}), final {}",
        opt(s.force_y_mean_n, "N"),
        opt(s.force_y_std_n, "N"),
        opt(s.force_y_final_n, "N")
    );
    outln!(
        "  torque about C.x: peak {}, mean while turning flush {} (flush at {})",
        opt(s.torque_x_peak_nm, "N m"),
        opt(s.torque_x_align_mean_nm, "N m"),
        opt(s.t_aligned_s, "s")
    );
    outln!(
        "  final face angle {:.5} rad, face gap {:.5} m, in-plane error {:.4} m",
        s.face_angle_final_rad,
        s.face_gap_final_m,
        s.inplane_error_final_m
    );
    outln!(
        "  force tracking: RMS error in the push {}, in the hold {} (largest {})",
        opt(s.force_y_push_rms_error_n, "N"),
        opt(s.force_y_hold_rms_error_n, "N"),
        opt(s.force_y_hold_max_error_n, "N")
    );
    if let Some(r) = &s.stop_reason {
        outln!("  stopped: {r}");
    }
    for f in criteria::failing(&s.criteria) {
        outln!("  failed: {f}");
    }
    outln!(
        "  {} steps in {:.2} s; wrote {}/trace.csv and summary.json",
        s.steps,
        s.wall_s,
        out.display()
    );
}
