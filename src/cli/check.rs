//! `erector check SCENARIO|SWEEPFILE`: validates without running.
use super::args::{help_text, ScenarioArgs};
use crate::batch;
use crate::error::Error;
use crate::sim;
use clap::Args;
use std::path::PathBuf;

#[derive(Args, Debug)]
#[command(
    mut_arg("scenario", help_text("A scenario or a sweep file")),
    mut_arg("sets", help_text("Override a scenario value (as for `run`)"))
)]
pub struct CheckArgs {
    #[command(flatten)]
    pub input: ScenarioArgs,
}

/// `package_dirs`: the command line's `--package-path` roots.
pub fn run(a: CheckArgs, package_dirs: &[PathBuf]) -> anyhow::Result<()> {
    let path = &a.input.scenario;
    let text =
        crate::error::input::read_text(path, crate::error::input::TOML_MAX).map_err(|e| {
            match crate::error::environment_failure(&e) {
                Some(os) => crate::error::read_failed(path, os),
                None => Error::Input(format!("{}: cannot read the file: {e}", path.display())),
            }
        })?;
    // a sweep file: its `param` or a key only sweeps have (a sweep without parameters is
    // then refused as one, not read as a scenario inheriting its base)
    if batch::sweep::is_sweep_text(&text) {
        let (sw, pts, urdf, mut jobs) = batch::sweep::jobs(path, &a.input.set.sets)?;
        super::search_also(&mut jobs, package_dirs);
        for j in &jobs {
            sim::build(&j.scenario, &urdf)
                .map_err(|e| Error::Input(format!("{}: point {}: {e}", path.display(), j.index)))?;
        }
        outln!(
            "{}: ok, sweep '{}', {} points x {} runs over {}",
            path.display(),
            sw.name,
            pts.points.len(),
            sw.runs_per_point,
            pts.keys.join(", ")
        );
        return Ok(());
    }
    let (sc, urdf) = a.input.load(None, None, package_dirs)?;
    let b = sim::build(&sc, &urdf)?;
    let layout = b.plant.truth().layout().clone();
    outln!(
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
