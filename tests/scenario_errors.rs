//! Bad scenarios: one line naming the file, the key (and the line and column where TOML
//! knows it), what was expected, exit code 2.
use std::process::Command;

fn check(text: &str, sets: &[&str]) -> (Option<i32>, String) {
    let dir = std::env::temp_dir().join(format!(
        "erector-sc-{}-{}",
        std::process::id(),
        text.len() + sets.len()
    ));
    std::fs::create_dir_all(&dir).unwrap();
    let f = dir.join("s.toml");
    let urdf = concat!(env!("CARGO_MANIFEST_DIR"), "/models/erector.urdf");
    std::fs::write(&f, format!("name = \"t\"\nurdf = {urdf:?}\n{text}")).unwrap();
    let mut args = vec!["check".to_string(), f.to_string_lossy().into_owned()];
    for s in sets {
        args.push("--set".into());
        args.push(s.to_string());
    }
    let o = Command::new(env!("CARGO_BIN_EXE_erector"))
        .args(&args)
        .output()
        .unwrap();
    let _ = std::fs::remove_dir_all(&dir);
    (
        o.status.code(),
        String::from_utf8_lossy(&o.stderr).into_owned(),
    )
}

#[test]
fn bad_scenarios_give_one_clear_line_and_exit_2() {
    for (text, sets, want) in [
        (
            "[ring]\nrot_x_ra = 0.1\n",
            vec![],
            "line 4, column 1: unknown key `rot_x_ra`: did you mean `rot_x_rad`?",
        ),
        (
            "[sim]\ndt_s = \"fast\"\n",
            vec![],
            "line 4, column 8: sim.dt_s: invalid type: string \"fast\", expected f64",
        ),
        ("[sim\ndt_s = 1\n", vec![], "line 3"),
        (
            "[segment]\nr1_m = 2.6\n",
            vec![],
            "segment.r2_m = 2.5: must be > segment.r1_m (2.6)",
        ),
        (
            "[segment]\nphi_deg = 400.0\n",
            vec![],
            "segment.phi_deg = 400: must be in (0, 360)",
        ),
        (
            "[sim]\ndt_s = -0.001\n",
            vec![],
            "sim.dt_s = -0.001: must be finite and > 0",
        ),
        (
            "[sim]\nt_end_s = nan\n",
            vec![],
            "sim.t_end_s = NaN: must be finite and > 0",
        ),
        (
            "[controller]\nrate_hz = 300.0\n",
            vec![],
            "controller.rate_hz = 300: the controller period must be a whole multiple of sim.dt_s",
        ),
        (
            "",
            vec!["ring.rot_x_ra=1"],
            "--set ring.rot_x_ra: no such key in the scenario: did you mean `ring.rot_x_rad`?",
        ),
        (
            "",
            vec!["nonsense.key=1"],
            "--set nonsense.key: no such key in the scenario",
        ),
        (
            "",
            vec!["sim.dt_s=abc"],
            "--set sim.dt_s=abc: invalid type: string \"abc\", expected f64",
        ),
        ("", vec!["contact=sideways"], "unknown variant `sideways`"),
    ] {
        let (code, err) = check(text, &sets);
        assert_eq!(code, Some(2), "{text:?} {sets:?}: {err}");
        assert!(
            err.contains(want),
            "{text:?} {sets:?}: got {err:?}, want {want:?}"
        );
        assert_eq!(
            err.trim().lines().count(),
            1,
            "{text:?}: not one line: {err:?}"
        );
        assert!(err.contains("s.toml"), "the error names the file: {err}");
    }
}
