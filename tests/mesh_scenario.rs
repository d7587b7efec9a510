//! Issue 17: a scenario whose URDF has collision meshes. `robot.package_paths` relative to
//! the scenario file (and to a base scenario's file), `robot.ignore_collisions` for a link
//! whose mesh is missing, their errors, and a run and its replay finding the meshes again.
mod common;
use common::erector;
use std::path::{Path, PathBuf};

const ROOT: &str = env!("CARGO_MANIFEST_DIR");

/// A scenario directory: the fixture package copied under `pkgs/`, the shipped erector with
/// head_yaw's box as the STL cube scaled to it and slide's box as a mesh that is not there,
/// and `sc.toml` (the paper's scenario with this URDF and `package_paths = ["pkgs"]`).
fn scenario_dir(tag: &str) -> PathBuf {
    let d = common::fresh_tmp("mesh_scenario", tag);
    let meshes = d.join("pkgs/my_erector/meshes/collision");
    std::fs::create_dir_all(&meshes).unwrap();
    let src = Path::new(ROOT).join("tests/urdf/pkg/my_erector/meshes/collision/cube.stl");
    std::fs::copy(src, meshes.join("cube.stl")).unwrap();
    let urdf = std::fs::read_to_string(Path::new(ROOT).join("models/erector.urdf")).unwrap();
    let (yaw, slide) = (
        r#"<box size="0.6 0.4 0.2"/>"#,
        r#"<box size="0.4 1.2 0.3"/>"#,
    );
    assert_eq!(
        (urdf.matches(yaw).count(), urdf.matches(slide).count()),
        (1, 1)
    );
    let urdf = urdf
        .replace(yaw, r#"<mesh filename="package://my_erector/meshes/collision/cube.stl" scale="0.6 0.4 0.2"/>"#)
        .replace(slide, r#"<mesh filename="package://my_erector/meshes/collision/gone.stl"/>"#);
    std::fs::write(d.join("erector_meshes.urdf"), urdf).unwrap();
    let sc = format!(
        "base = {:?}\nname = \"meshes\"\nurdf = \"erector_meshes.urdf\"\n[robot]\npackage_paths = [\"pkgs\"]\n",
        Path::new(ROOT).join("scenarios/paper.toml")
    );
    std::fs::write(d.join("sc.toml"), sc).unwrap();
    d
}

fn run(args: &[&str]) -> (Option<i32>, String) {
    let o = erector(args);
    let mut text = String::from_utf8_lossy(&o.stderr).into_owned();
    text.push_str(&String::from_utf8_lossy(&o.stdout));
    (o.status.code(), text)
}

#[test]
fn a_missing_mesh_stops_the_check_unless_its_link_is_ignored() {
    let d = scenario_dir("check");
    let sc = d.join("sc.toml");
    let sc = sc.to_str().unwrap();
    let (code, err) = run(&["check", sc]);
    assert_eq!(code, Some(2), "{err}");
    let urdf = d.join("erector_meshes.urdf");
    let gone = d.join("pkgs/my_erector/meshes/collision/gone.stl");
    for want in [
        format!("{}: link 'slide'", urdf.display()),
        "'package://my_erector/meshes/collision/gone.stl'".into(),
        gone.display().to_string(),
    ] {
        assert!(err.contains(&want), "{want:?} not in {err}");
    }
    let ignore = "robot.ignore_collisions=[\"slide\"]";
    let (code, out) = run(&["check", sc, "--set", ignore]);
    assert_eq!(code, Some(0), "{out}");
    // the keys' own errors, naming the scenario and the key
    let (code, err) = run(&["check", sc, "--set", "robot.ignore_collisions=[\"sliide\"]"]);
    assert_eq!(code, Some(2));
    assert!(
        err.contains("robot.ignore_collisions: link 'sliide' is not in the URDF"),
        "{err}"
    );
    let (code, err) = run(&[
        "check",
        sc,
        "--set",
        ignore,
        "--set",
        "robot.package_paths=[\"nowhere\"]",
    ]);
    assert_eq!(code, Some(2));
    assert!(
        err.contains(&format!(
            "{}: robot.package_paths: 'nowhere' ({}) is not a directory",
            d.join("sc.toml").display(),
            d.join("nowhere").display()
        )),
        "{err}"
    );
    // a scenario in another directory on top of this one: the base's package path is
    // rewritten relative to it (else `sub/pkgs` would not be found)
    std::fs::create_dir_all(d.join("sub")).unwrap();
    std::fs::write(
        d.join("sub/on_top.toml"),
        "base = \"../sc.toml\"\nname = \"on_top\"\n",
    )
    .unwrap();
    let (code, out) = run(&[
        "check",
        d.join("sub/on_top.toml").to_str().unwrap(),
        "--set",
        ignore,
    ]);
    assert_eq!(code, Some(0), "{out}");
    let _ = std::fs::remove_dir_all(&d);
}

/// A short run with a mesh collider, then its replay from the run directory alone: the
/// scenario copy names the package path from the run directory.
#[test]
fn a_run_with_meshes_replays_from_its_directory() {
    let d = scenario_dir("run");
    let out = d.join("out");
    let (code, err) = run(&[
        "run",
        d.join("sc.toml").to_str().unwrap(),
        "--set",
        "robot.ignore_collisions=[\"slide\"]",
        "--set",
        "sim.t_end_s=0.3",
        "--out",
        out.to_str().unwrap(),
        "--quiet",
    ]);
    // 0.3 s cannot pass the face criteria: exit 1 is a finished run
    assert!(matches!(code, Some(0) | Some(1)), "{err}");
    let copy = std::fs::read_to_string(out.join("scenario.toml")).unwrap();
    assert!(copy.contains("package_paths = [\"../pkgs\"]"), "{copy}");
    assert!(copy.contains("ignore_collisions = [\"slide\"]"), "{copy}");
    let stills = d.join("stills");
    let (code, err) = run(&[
        "replay",
        out.to_str().unwrap(),
        "--stills",
        stills.to_str().unwrap(),
    ]);
    assert_eq!(code, Some(0), "{err}");
    // 0.3 s is the free phase only: its still
    assert!(stills.join("replay_free.png").is_file());
    let _ = std::fs::remove_dir_all(&d);
}
