//! `erector check SCENARIO|SWEEPFILE`: validates without running.
use crate::batch;
use crate::error::Error;
use crate::scenario;
use crate::sim;
use clap::Args;
use std::path::PathBuf;

#[derive(Args, Debug)]
pub struct CheckArgs {
    /// A scenario or a sweep file.
    pub scenario: PathBuf,
    /// Override a scenario value (as for `run`).
    #[arg(long = "set", value_name = "KEY=VALUE")]
    pub sets: Vec<String>,
}

pub fn run(a: CheckArgs) -> anyhow::Result<()> {
    let path = &a.scenario;
    let text = std::fs::read_to_string(path)
        .map_err(|e| Error::Input(format!("{}: cannot read the file: {e}", path.display())))?;
    // a sweep file: its `param` or a key only sweeps have (a sweep without parameters is
    // then refused as one, not read as a scenario inheriting its base)
    if batch::sweep::is_sweep_text(&text) {
        let (sw, pts, urdf, jobs) = batch::sweep::jobs(path, &a.sets)?;
        for j in &jobs {
            sim::build(&j.scenario, &urdf)
                .map_err(|e| Error::Input(format!("{}: point {}: {e}", path.display(), j.index)))?;
        }
        println!(
            "{}: ok, sweep '{}', {} points x {} runs over {}",
            path.display(),
            sw.name,
            pts.points.len(),
            sw.runs_per_point,
            pts.keys.join(", ")
        );
        return Ok(());
    }
    let sc = scenario::load(path, &a.sets, None, None)?;
    let urdf = sim::setup::resolve_urdf(&sc, path);
    let b = sim::build(&sc, &urdf)?;
    let layout = b.plant.truth().layout().clone();
    println!(
        "{}: ok, scenario '{}', {} contact, {} acting cylinders of {}, URDF {}, locked joints [{}]",
        path.display(),
        sc.name,
        sc.contact.as_str(),
        layout.acting().count(),
        layout.cylinders.len(),
        urdf.display(),
        b.locked
            .iter()
            .map(|&k| b.nominal.joints[k].name.as_str())
            .collect::<Vec<_>>()
            .join(", ")
    );
    Ok(())
}
