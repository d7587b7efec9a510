//! Issue 17: the replay's link shapes: a link's visual mesh where it has one, its collision
//! shapes where the visual cannot be read (said once), every collision without a visual.
use erector::model::RobotModel;
mod common;
use common::{with_pkg, MY_ERECTOR};

#[test]
fn the_replay_draws_visuals_and_falls_back_to_collisions_saying_so() {
    let m = RobotModel::from_file_with(MY_ERECTOR, &with_pkg()).unwrap();
    let (shapes, notes) = erector::replay::mesh::link_shapes(&m.description);
    let of = |l: &str| {
        let i = m
            .description
            .links
            .iter()
            .position(|k| k.name == l)
            .unwrap();
        shapes.iter().filter(|s| s.link == i).collect::<Vec<_>>()
    };
    let width = |s: &erector::replay::LinkShape| {
        let x = s.mesh.vertices.iter().map(|v| v.x);
        x.clone().fold(f64::MIN, f64::max) - x.fold(f64::MAX, f64::min)
    };
    // upper_arm: its OBJ visual (0.25 m wide), not its collision (0.2 m)
    let arm = of("upper_arm");
    assert_eq!(arm.len(), 1);
    assert!((width(arm[0]) - 0.25).abs() < 1e-12, "{}", width(arm[0]));
    assert_eq!(arm[0].mesh.faces.len(), 12);
    // base_link: a COLLADA visual, drawn by its collision mesh, and said once
    let base = of("base_link");
    assert_eq!(base.len(), 1);
    assert!((width(base[0]) - 1.0).abs() < 1e-12);
    assert_eq!(notes.len(), 1, "{notes:?}");
    assert!(
        notes[0].starts_with("link 'base_link': visual mesh 'package://my_erector/meshes/visual/cube.dae': unsupported mesh format '.dae'")
            && notes[0].ends_with("drawn by its collision shapes"),
        "{}",
        notes[0]
    );
    // forearm: no visual: both collisions
    assert_eq!(of("forearm").len(), 2);
}
