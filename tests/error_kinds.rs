//! Issue 29: a loader's error reaches the command boundary whole (`Error::Invalid`): its
//! kind, the scenario key where it has one, the typed error by downcast; the message and
//! the exit code those of the string it replaced. And the `--package-path` roots travel in
//! the scenario's load options, not in a process global.
use erector::error::{exit, Error, InputKind};
use erector::model::LoadOptions;
use erector::sim::SetupError;
use std::path::{Path, PathBuf};

const ROOT: &str = env!("CARGO_MANIFEST_DIR");

fn paper() -> PathBuf {
    Path::new(ROOT).join("scenarios/paper.toml")
}

#[test]
fn a_scenario_error_keeps_its_kind_and_message() {
    let e = erector::scenario::load(&paper(), &["nosuch.key=1".into()], None, None).unwrap_err();
    assert_eq!(e.input_kind(), Some(InputKind::Scenario));
    assert!(e.is_input());
    assert_eq!(e.exit_code(), exit::BAD_INPUT);
    let inner = e
        .downcast_ref::<erector::scenario::ScenarioError>()
        .unwrap();
    assert_eq!(e.to_string(), inner.to_string());
    assert!(
        e.to_string()
            .ends_with("--set nosuch.key: no such key in the scenario"),
        "{e}"
    );
    // not a `source`: the chain prints the message once
    let a = anyhow::Error::from(e);
    assert_eq!(format!("{a:#}"), a.to_string());
}

#[test]
fn a_setup_error_names_its_key_and_a_urdf_error_is_of_kind_model() {
    let sets = ["robot.segment_link=\"nope\"".to_string()];
    let sc = erector::scenario::load(&paper(), &sets, None, None).unwrap();
    let urdf = erector::sim::setup::resolve_urdf(&sc, &paper());
    let e = erector::sim::build(&sc, &urdf).err().unwrap();
    assert_eq!(e.input_kind(), Some(InputKind::Setup));
    assert_eq!(e.key(), Some("robot.segment_link"));
    assert_eq!(e.exit_code(), exit::BAD_INPUT);
    assert!(matches!(
        e.downcast_ref::<SetupError>(),
        Some(SetupError::MissingLink { link, .. }) if link == "nope"
    ));
    assert!(e
        .to_string()
        .contains("robot.segment_link: link 'nope' is not in the URDF"));

    let mut sc = erector::scenario::load(&paper(), &[], None, None).unwrap();
    sc.urdf = "no_such.urdf".into();
    let urdf = erector::sim::setup::resolve_urdf(&sc, &paper());
    let e = erector::sim::build(&sc, &urdf).err().unwrap();
    assert_eq!(e.input_kind(), Some(InputKind::Model));
    assert_eq!(e.key(), None);
    assert!(e.downcast_ref::<erector::model::ModelError>().is_some());
    assert!(e.to_string().contains("cannot read the file"), "{e}");
}

#[test]
fn the_other_errors_have_no_kind() {
    let e = Error::input("x");
    assert!(e.is_input() && e.input_kind().is_none() && e.key().is_none());
    let e = Error::RunFailed("y".into());
    assert!(!e.is_input());
    assert_eq!(e.exit_code(), exit::RUN_FAILED);
}

/// The scenario's extra package roots (what the binary's `--package-path` sets) reach the
/// URDF's load options, after the scenario's own, and survive an override.
#[test]
fn extra_package_dirs_are_searched_after_the_scenarios_own() {
    let pkg = Path::new(ROOT).join("tests/urdf/pkg");
    let mut sc = erector::scenario::load(&paper(), &[], None, None).unwrap();
    sc.robot.package_dirs = vec![PathBuf::from("/own")];
    sc.robot.extra_package_dirs = vec![pkg.clone()];
    let sc = erector::scenario::apply_sets(&sc, &["seed=4".into()], &paper()).unwrap();
    assert_eq!(sc.robot.extra_package_dirs, vec![pkg.clone()]);
    let urdf = Path::new("/x/robot.urdf");
    let o = sc.robot.load_options(&paper(), urdf).unwrap();
    assert_eq!(o.package_dirs, vec![PathBuf::from("/own"), pkg.clone()]);
    let want = LoadOptions {
        urdf_dir: Some(PathBuf::from("/x")),
        package_dirs: vec![PathBuf::from("/own"), pkg],
        ignore_collisions: Vec::new(),
    };
    assert_eq!(o, want);
}
