//! `erector ring SCENARIO`: a whole ring (issue 18), every segment from the feeder to its
//! slot, the key last: DIR/ring.csv (a row a segment), DIR/joints.csv, DIR/placed.csv (the
//! bolted poses), DIR/summary.json
//! (quality and cycle time), DIR/ring.svg/.png, and each segment's two runs in
//! DIR/segNN_slotK/{travel,place}/. With `--runs N`: N rings over the model error (seeds
//! as `montecarlo`), DIR/rings.csv and DIR/summary.json, no traces.
use super::args::{help_text, OutArgs, ScenarioArgs};
use crate::error::Error;
use crate::ring::report::{joints_csv, placed_csv, ring_csv, summarize, RingSummary};
use crate::ring::{self, report::csv_opt};
use crate::scenario::{self, Scenario};
use crate::Real;
use clap::Args;
use std::path::{Path, PathBuf};

#[derive(Args, Debug, Clone)]
#[command(
    mut_arg(
        "scenario",
        help_text("The scenario file (TOML) with a [ring_build] section")
    ),
    mut_arg("out", help_text("Output directory (default runs/<scenario name>/)")),
    mut_arg(
        "sets",
        help_text("Override a scenario value: --set ring_build.key_taper_deg=7 (repeatable)")
    )
)]
pub struct RingArgs {
    #[command(flatten)]
    pub out: OutArgs,
    #[command(flatten)]
    pub input: ScenarioArgs,
    /// Seed of every random draw (the model error; a Monte Carlo's rings derive theirs).
    #[arg(long)]
    pub seed: Option<u64>,
    /// Monte Carlo: this many rings, each with its own model-error draw.
    #[arg(long)]
    pub runs: Option<usize>,
    /// Worker threads of the Monte Carlo (rings in parallel; each ring is sequential).
    #[arg(long, default_value_t = 1)]
    pub jobs: usize,
    /// No progress lines or human summary.
    #[arg(long)]
    pub quiet: bool,
}

fn load(a: &RingArgs, package_dirs: &[PathBuf]) -> anyhow::Result<(Scenario, PathBuf)> {
    let (sc, urdf) = a.input.load(a.seed, None, package_dirs)?;
    if sc.ring_build.is_none() {
        return Err(Error::Input(format!(
            "{}: no [ring_build] section: `erector ring` builds the ring it describes (see scenarios/ring.toml)",
            a.input.scenario.display()
        ))
        .into());
    }
    if sc.contact != scenario::ContactMode::Engine {
        return Err(Error::Input(format!(
            "{}: contact = \"{}\": a ring is built in engine contact only (the analytic law knows no neighbours)",
            a.input.scenario.display(),
            sc.contact.as_str()
        ))
        .into());
    }
    Ok((sc, urdf))
}

/// `package_dirs`: the command line's `--package-path` roots.
pub fn run(a: RingArgs, package_dirs: &[PathBuf]) -> anyhow::Result<()> {
    // the counts before anything is read, cleared or spawned
    if a.runs == Some(0) {
        return Err(Error::Input("--runs 0: a Monte Carlo needs at least one ring".into()).into());
    }
    super::check_runs(a.runs.unwrap_or(1))?;
    super::check_jobs(Some(a.jobs))?;
    let (sc, urdf) = load(&a, package_dirs)?;
    super::signals::stop();
    let out = a.out.dir(&sc.name);
    crate::output::make_dir(&out)?;
    let _lock = crate::output::lock_dir(&out)?;
    let files = [
        "summary.json",
        "ring.csv",
        "joints.csv",
        "placed.csv",
        "rings.csv",
        "ring.svg",
        "ring.png",
    ];
    for f in files {
        let p = out.join(f);
        if p.exists() {
            std::fs::remove_file(&p)?;
        }
    }
    // a former build's segments (a larger ring, or a single ring where a Monte Carlo goes)
    for e in std::fs::read_dir(&out)?.flatten() {
        let name = e.file_name().to_string_lossy().into_owned();
        if name.starts_with("seg") && name.contains("_slot") && e.path().is_dir() {
            std::fs::remove_dir_all(e.path())?;
        }
    }
    match a.runs {
        Some(n) => montecarlo(&a, &sc, &urdf, &out, n),
        None => single(&a, &sc, &urdf, &out),
    }
}

fn single(a: &RingArgs, sc: &Scenario, urdf: &Path, out: &Path) -> anyhow::Result<()> {
    let quiet = a.quiet;
    let o = ring::build_ring(sc, urdf, Some(out), super::signals::stop(), |i, n| {
        if !quiet && i < n {
            eprintln!("segment {}/{n}", i + 1);
        }
    })?;
    let s = summarize(sc, &o);
    crate::output::write_atomic(&out.join("ring.csv"), ring_csv(&o))?;
    crate::output::write_atomic(&out.join("joints.csv"), joints_csv(&s.quality))?;
    crate::output::write_atomic(&out.join("placed.csv"), placed_csv(&o))?;
    crate::figures::ring::draw(out, &o, &s)?;
    crate::output::write_json(&out.join("summary.json"), &s)?;
    if !quiet {
        print_summary(&s, out);
    }
    verdict(&s)
}

fn verdict(s: &RingSummary) -> anyhow::Result<()> {
    if super::signals::stop().raised() {
        return Err(Error::Interrupted(
            super::signals::stop().signal().map_or(2, |s| s.1),
            "the ring build was interrupted".into(),
        )
        .into());
    }
    if s.pass {
        Ok(())
    } else {
        Err(Error::RunFailed(format!("ring failed: {}", s.failures.join("; "))).into())
    }
}

fn print_summary(s: &RingSummary, out: &Path) {
    let q = &s.quality;
    outln!(
        "{} (seed {}): {} — {} of {} segments placed",
        s.scenario,
        s.seed,
        super::verdict_word(s.pass),
        s.segments_placed,
        s.segments_planned
    );
    outln!(
        "  radial step at the joints max {:.2} mm (tolerance {}), against the ring behind {:.2} mm ({}), joint gaps {} mm, ovality {}",
        q.radial_step_max_mm,
        s.tolerances.radial_step_mm,
        q.ring_step_max_mm,
        s.tolerances.ring_step_mm,
        crate::ring::report::gaps_text(q),
        q.ovality_permille.map_or("-".into(), |v| format!("{v:.2} ‰"))
    );
    if let Some(c) = s.ring_cycle_s {
        outln!(
            "  cycle {:.1} s a segment, {:.1} min the ring against {:.1} min to bore one ring width; longest phase: {}",
            s.cycle_mean_s.unwrap_or(0.0),
            c / 60.0,
            s.bore_time_s / 60.0,
            s.longest_phase
        );
    }
    for f in &s.failures {
        outln!("  failed: {f}");
    }
    outln!(
        "  wrote {}/ring.csv, joints.csv, summary.json, ring.svg",
        out.display()
    );
}

fn montecarlo(
    a: &RingArgs,
    sc: &Scenario,
    urdf: &Path,
    out: &Path,
    n: usize,
) -> anyhow::Result<()> {
    use rayon::prelude::*;
    let pool = rayon::ThreadPoolBuilder::new()
        .num_threads(a.jobs.max(1))
        .build()?;
    let rings: Vec<anyhow::Result<RingSummary>> = pool.install(|| {
        (0..n)
            .into_par_iter()
            .map(|i| {
                let mut s = sc.clone();
                s.seed = crate::batch::run_seed(sc.seed, i);
                let o = ring::build_ring(&s, urdf, None, super::signals::stop(), |_, _| {})?;
                Ok(summarize(&s, &o))
            })
            .collect()
    });
    // a ring its own draw cannot build (a pose its model puts out of reach) is a failed
    // ring; the same refusal for every ring is the scenario's (bad input), any other error
    // stops the batch
    let input = |e: &anyhow::Error| e.downcast_ref::<Error>().is_some_and(Error::is_input);
    if rings.iter().all(|r| r.as_ref().is_err_and(input)) {
        return Err(rings.into_iter().find_map(|r| r.err()).expect("n > 0"));
    }
    let mut kept = Vec::with_capacity(n);
    for (i, r) in rings.into_iter().enumerate() {
        kept.push(match r {
            Ok(s) => s,
            Err(e) if input(&e) => {
                let mut s = sc.clone();
                s.seed = crate::batch::run_seed(sc.seed, i);
                let rb = sc.ring_build.clone().unwrap_or_default();
                let seg = crate::scene::Sector::from_segment(&sc.segment);
                let none = crate::ring::RingOutcome {
                    segments: Vec::new(),
                    placed: Vec::new(),
                    slots: crate::ring::plan::slots(&rb, (seg.r1 + seg.r2) / 2.0),
                    built: false,
                    prebuilt: 0,
                    return_after_s: 0.0,
                };
                let mut f = summarize(&s, &none);
                f.failures.insert(0, format!("{e:#}"));
                f
            }
            Err(e) => return Err(e),
        });
    }
    let rings = kept;
    let mut t = String::from("run,seed,built,pass,segments_placed,radial_step_max_mm,ring_step_max_mm,gap_min_mm,gap_max_mm,ovality_permille,ring_cycle_s,effort_ratio_max,neighbour_force_peak_n,failures\n");
    for (i, r) in rings.iter().enumerate() {
        let q = &r.quality;
        t.push_str(&format!(
            "{i},{},{},{},{},{},{},{},{},{},{},{},{},\"{}\"\n",
            r.seed,
            r.built,
            r.pass,
            r.segments_placed,
            q.radial_step_max_mm,
            q.ring_step_max_mm,
            csv_opt(q.gap_min_mm),
            csv_opt(q.gap_max_mm),
            csv_opt(q.ovality_permille),
            csv_opt(r.ring_cycle_s),
            r.effort_ratio_max,
            r.neighbour_force_peak_n,
            r.failures.join("; ").replace('"', "'")
        ));
    }
    crate::output::write_atomic(&out.join("rings.csv"), t)?;
    let passed = rings.iter().filter(|r| r.pass).count();
    let built = rings.iter().filter(|r| r.built).count();
    let worst = |f: &dyn Fn(&RingSummary) -> Real| rings.iter().map(f).fold(0.0, Real::max);
    let summary = serde_json::json!({
        "scenario": sc.name,
        "seed": sc.seed,
        "runs": n,
        "built": built,
        "passed": passed,
        "radial_step_max_mm": worst(&|r| r.quality.radial_step_max_mm),
        "ring_step_max_mm": worst(&|r| r.quality.ring_step_max_mm),
        "ovality_max_permille": worst(&|r| r.quality.ovality_permille.unwrap_or(0.0)),
        "gap_max_mm": worst(&|r| r.quality.gap_max_mm.unwrap_or(0.0)),
        "effort_ratio_max": worst(&|r| r.effort_ratio_max),
    });
    crate::output::write_json(&out.join("summary.json"), &summary)?;
    if !a.quiet {
        outln!(
            "{}: {passed} of {n} rings pass ({built} built); wrote {}/rings.csv and summary.json",
            sc.name,
            out.display()
        );
    }
    if super::signals::stop().raised() {
        return Err(Error::Interrupted(
            super::signals::stop().signal().map_or(2, |s| s.1),
            "interrupted".into(),
        )
        .into());
    }
    if passed == n {
        Ok(())
    } else {
        Err(Error::RunFailed(format!("{} of {n} rings failed", n - passed)).into())
    }
}
