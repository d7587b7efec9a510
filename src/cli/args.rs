//! The argument groups several commands share, each declared once and flattened into the
//! commands' own `Args` (`#[command(flatten)]`). A command words an option's help for itself:
//! `#[command(mut_arg("sets", help_text("...")))]` on its struct replaces the group's
//! default text, so that `--help` reads as it did when every command declared its own.
//!
//! The groups hold only options that sit next to each other in every command using them
//! (`--help` lists options in declaration order): `--force`, for one, is not with `--out`.
use crate::error::Result;
use crate::scenario::{self, ContactMode, Scenario};
use clap::Args;
use std::path::PathBuf;

/// `--set KEY=VALUE`: scenario overrides, applied in order.
#[derive(Args, Debug, Clone, Default)]
pub struct SetArgs {
    /// Override a scenario value: --set ring.rot_x_rad=0.08 (repeatable).
    #[arg(long = "set", value_name = "KEY=VALUE")]
    pub sets: Vec<String>,
}

/// `SCENARIO [--set KEY=VALUE]...`: a scenario file and its overrides.
#[derive(Args, Debug, Clone)]
pub struct ScenarioArgs {
    /// The scenario file (TOML).
    pub scenario: PathBuf,
    #[command(flatten)]
    pub set: SetArgs,
}

/// `--out DIR`: where a command writes (default under `runs/`).
#[derive(Args, Debug, Clone, Default)]
pub struct OutArgs {
    /// Output directory (default runs/<scenario name>/).
    #[arg(long)]
    pub out: Option<PathBuf>,
}

/// A replacement help text for a flattened option: `mut_arg("out", help_text("..."))`.
pub fn help_text(text: &'static str) -> impl FnOnce(clap::Arg) -> clap::Arg {
    move |a| a.help(text)
}

impl ScenarioArgs {
    /// The scenario (its overrides, `seed` and `contact` applied), searching the command
    /// line's `package_dirs` after its own `robot.package_paths`, and its URDF's path.
    pub fn load(
        &self,
        seed: Option<u64>,
        contact: Option<ContactMode>,
        package_dirs: &[PathBuf],
    ) -> Result<(Scenario, PathBuf)> {
        let mut sc = scenario::load(&self.scenario, &self.set.sets, seed, contact)?;
        sc.robot.extra_package_dirs = package_dirs.to_vec();
        let urdf = crate::sim::setup::resolve_urdf(&sc, &self.scenario);
        Ok((sc, urdf))
    }
}

impl OutArgs {
    /// `--out`, else `runs/NAME`.
    pub fn dir(&self, name: &str) -> PathBuf {
        self.out
            .clone()
            .unwrap_or_else(|| PathBuf::from("runs").join(name))
    }
}
