//! `erector model inspect|check`: shapes of the JSON a user reads, exit codes.

mod common;
use common::erector;

#[test]
fn inspect_json_has_every_term_with_its_shape() {
    let out = erector(&[
        "model",
        "inspect",
        "models/erector.urdf",
        "--q",
        "0,0.1,-0.1,0.1,0,0,0.05",
        "--qd",
        "0,0.1,0,0,0,0,0",
        "--json",
    ]);
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    let v: serde_json::Value = serde_json::from_slice(&out.stdout).unwrap();
    assert_eq!(v["joint_names"].as_array().unwrap().len(), 7);
    let mm = v["mass_matrix"].as_array().unwrap();
    assert!(mm.len() == 7 && mm.iter().all(|r| r.as_array().unwrap().len() == 7));
    for k in ["coriolis", "gravity"] {
        assert_eq!(v[k].as_array().unwrap().len(), 7, "{k}");
    }
    let j = v["jacobian"].as_array().unwrap();
    assert!(j.len() == 6 && j.iter().all(|r| r.as_array().unwrap().len() == 7));
    assert_eq!(v["jdot_qdot"].as_array().unwrap().len(), 6);
    assert_eq!(v["segment_pose"]["position"].as_array().unwrap().len(), 3);
    let c = v["condition_number"].as_f64().unwrap();
    assert!(c > 1.0 && c < 100.0, "{c}");
    // q̇1 = 0.1 makes a nonzero Coriolis term
    assert!(v["coriolis"]
        .as_array()
        .unwrap()
        .iter()
        .any(|x| x.as_f64().unwrap().abs() > 1e-3));
}

#[test]
fn bad_urdf_and_bad_q_exit_2_with_one_line() {
    let out = erector(&["model", "check", "tests/urdf/bad_zero_axis.urdf"]);
    assert_eq!(out.status.code(), Some(2));
    let err = String::from_utf8_lossy(&out.stderr);
    assert_eq!(err.trim().lines().count(), 1, "{err}");
    assert!(
        err.contains("tests/urdf/bad_zero_axis.urdf") && err.contains("joint 'j2'"),
        "{err}"
    );
    let out = erector(&["model", "inspect", "models/erector.urdf", "--q", "1,2"]);
    assert_eq!(out.status.code(), Some(2));
    assert!(String::from_utf8_lossy(&out.stderr).contains("expected 7 values"));
    let out = erector(&["model", "check", "models/erector.urdf"]);
    assert!(out.status.success());
}

/// Issue 17: a robot without a `segment` link is inspected at its last link, said on
/// stderr; the condition number is a number, or the string "inf" for fewer than six joints
/// (it was `null`, which reads as "not computed").
#[test]
fn inspect_without_a_segment_frame_and_condition_number_always() {
    let o = erector(&["model", "inspect", "tests/urdf/two_link.urdf", "--json"]);
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    let err = String::from_utf8_lossy(&o.stderr);
    assert!(
        err.contains("no link 'segment'") && err.contains("'tip'"),
        "{err}"
    );
    let j: serde_json::Value = serde_json::from_slice(&o.stdout).unwrap();
    assert_eq!(j["frame"], "tip");
    assert_eq!(j["condition_number"], "inf");
    let o = erector(&["model", "inspect", "models/erector.urdf", "--json"]);
    let j: serde_json::Value = serde_json::from_slice(&o.stdout).unwrap();
    assert!(j["condition_number"]
        .as_f64()
        .is_some_and(|c| c.is_finite() && c >= 1.0));
    assert!(o.stderr.is_empty());
}
