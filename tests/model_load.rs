//! URDF loading: malformed files give their clear one-line error; perturbation bounds.
use erector::model::perturb::{Distribution, PerturbSpec};
use erector::model::RobotModel;

const DIR: &str = concat!(env!("CARGO_MANIFEST_DIR"), "/tests/urdf");
const ERECTOR: &str = concat!(env!("CARGO_MANIFEST_DIR"), "/models/erector.urdf");

#[test]
fn malformed_urdfs_each_give_their_error_naming_file_and_element() {
    let cases = std::fs::read_to_string(format!("{DIR}/bad_cases.txt")).unwrap();
    let mut n = 0;
    for line in cases.lines().filter(|l| !l.trim().is_empty()) {
        let (file, want) = line.split_once('\t').unwrap();
        let path = format!("{DIR}/{file}");
        let err = RobotModel::from_file(&path).expect_err(file).to_string();
        assert!(
            err.starts_with(&path),
            "{file}: error does not name the file: {err}"
        );
        assert!(err.contains(want), "{file}: got {err:?}, want {want:?}");
        assert!(
            !err.contains('\n'),
            "{file}: error is not one line: {err:?}"
        );
        n += 1;
    }
    assert!(n >= 14, "only {n} cases");
}

#[test]
fn unreadable_file_is_an_error_not_a_panic() {
    let err = RobotModel::from_file("/nonexistent/x.urdf")
        .unwrap_err()
        .to_string();
    assert!(
        err.starts_with("/nonexistent/x.urdf: cannot read the file"),
        "{err}"
    );
}

#[test]
fn inertial_origin_rotation_is_applied() {
    // two_link.urdf gives link2's I = 0.1 about its frame's x, turned by yaw pi/2: about y
    let m = RobotModel::from_file(format!("{DIR}/two_link.urdf")).unwrap();
    let i = m.bodies[2].inertia;
    assert!(
        (i[(1, 1)] - 0.1).abs() < 1e-12 && (i[(0, 0)] - 0.005).abs() < 1e-12,
        "{i}"
    );
}

#[test]
fn perturbation_stays_in_bounds_and_is_reproducible() {
    let m = RobotModel::from_file(ERECTOR).unwrap();
    for dist in [Distribution::Uniform, Distribution::TruncatedNormal] {
        let spec = PerturbSpec {
            distribution: dist,
            ..PerturbSpec::default()
        };
        let mut spread = [f64::INFINITY, f64::NEG_INFINITY];
        for seed in 0..200 {
            let (p, f) = m.perturbed(&spec, seed).unwrap();
            for (k, l) in f.links.iter().enumerate() {
                assert!(
                    (0.9..=1.1).contains(&l[0]) && (0.9..=1.1).contains(&l[1]),
                    "{l:?}"
                );
                assert!(l[2..].iter().all(|x| (0.99..=1.01).contains(x)), "{l:?}");
                let (a, b) = (&m.description.links[k], &p.description.links[k]);
                assert!((b.mass - a.mass * l[0]).abs() <= 1e-12 * a.mass.max(1.0));
                spread = [spread[0].min(l[0]), spread[1].max(l[0])];
            }
            for j in &f.joints {
                assert!(j.iter().all(|x| (0.99..=1.01).contains(x)), "{j:?}");
            }
            // the perturbed tensors are still physical (compile re-validates bodies)
            for l in &p.description.links {
                if l.mass > 0.0 {
                    erector::model::check_inertia(&l.name, &l.inertia).unwrap();
                }
            }
            let (p2, _) = m.perturbed(&spec, seed).unwrap();
            assert_eq!(p, p2, "same seed, same model");
        }
        // the draws really use the range: over 200 x 13 links they reach near both bounds
        assert!(spread[0] < 0.92 && spread[1] > 1.08, "{dist:?}: {spread:?}");
    }
    let (a, _) = m.perturbed(&PerturbSpec::default(), 1).unwrap();
    let (b, _) = m.perturbed(&PerturbSpec::default(), 2).unwrap();
    assert_ne!(a, b, "different seeds, different models");
}

#[test]
fn switching_one_error_source_off_keeps_the_other_factors() {
    let m = RobotModel::from_file(ERECTOR).unwrap();
    let all = PerturbSpec::default();
    let no_len = PerturbSpec { length: 0.0, ..all };
    let (_, a) = m.perturbed(&all, 9).unwrap();
    let (_, b) = m.perturbed(&no_len, 9).unwrap();
    for (x, y) in a.links.iter().zip(&b.links) {
        assert_eq!(
            x[0], y[0],
            "mass factor changed when lengths were switched off"
        );
        assert_eq!(x[1], y[1]);
        assert!(y[2..].iter().all(|f| *f == 1.0));
    }
}

/// Issue 17: links of zero or semidefinite inertia on fixed joints load once merged into a
/// body that moves (as Pinocchio and the URDF tools load them), and the merged body is the
/// parallel-axis sum (closed form); a moving body that is only a thin rod is refused,
/// naming the link.
#[test]
fn semidefinite_links_merge_into_positive_definite_bodies() {
    let m = RobotModel::from_file(format!("{DIR}/fixed_frames.urdf")).unwrap();
    let plain = RobotModel::from_file(format!("{DIR}/two_link.urdf")).unwrap();
    // link1 + rod at its COM (0.4, 0, 0): mass 3.5, COM unchanged, I_yy + 1.2e-4
    let b1 = &m.bodies[1];
    assert!((b1.mass - 3.5).abs() < 1e-12);
    assert!((b1.com - plain.bodies[1].com).norm() < 1e-12);
    let d1 = b1.inertia - plain.bodies[1].inertia;
    assert!((d1[(1, 1)] - 1.2e-4).abs() < 1e-15 && (d1[(2, 2)] - 1.2e-4).abs() < 1e-15);
    assert!(d1[(0, 0)].abs() < 1e-15);
    // link2 (2 kg at x = 0.3) + 0.1 kg point at x = 0.2: COM (0.6 + 0.02) / 2.1 along x,
    // I about the new COM gains m1 d1² + m2 d2² about y and z
    let b2 = &m.bodies[2];
    let c = (2.0 * 0.3 + 0.1 * 0.2) / 2.1;
    assert!((b2.mass - 2.1).abs() < 1e-12 && (b2.com.x - c).abs() < 1e-12);
    let extra = 2.0 * (0.3 - c).powi(2) + 0.1 * (0.2 - c).powi(2);
    let d2 = b2.inertia - plain.bodies[2].inertia;
    assert!((d2[(1, 1)] - extra).abs() < 1e-12, "{d2}");
    assert!(
        (d2[(2, 2)] - extra).abs() < 1e-12 && d2[(0, 0)].abs() < 1e-12,
        "{d2}"
    );
    let e = RobotModel::from_file(format!("{DIR}/bad_rod_moving.urdf")).unwrap_err();
    let msg = e.to_string();
    assert!(
        msg.contains("link2") && msg.contains("not positive definite"),
        "{msg}"
    );
}
