//! Sweep grammar, bad sweep files, compare and plot outputs.
use erector::batch::sweep::{expand, SweepFile};

mod common;
use common::erector;

fn sweep(text: &str) -> Result<erector::batch::sweep::Points, String> {
    let s: SweepFile = toml::from_str(text).map_err(|e| e.to_string())?;
    expand(&s)
}

#[test]
fn sweep_grammar_lists_grids_and_latin_hypercube() {
    let head = "name = \"t\"\nbase = \"paper.toml\"\n";
    // list x range: cartesian product, first parameter slowest
    let p = sweep(&format!("{head}[[param]]\nkey = \"a\"\nvalues = [1, 2]\n[[param]]\nkey = \"b\"\nrange = [0.0, 1.0]\nsteps = 3\n")).unwrap();
    assert_eq!(p.keys, ["a", "b"]);
    assert_eq!(
        p.points,
        vec![
            vec![1.0, 0.0],
            vec![1.0, 0.5],
            vec![1.0, 1.0],
            vec![2.0, 0.0],
            vec![2.0, 0.5],
            vec![2.0, 1.0]
        ]
    );
    // Latin hypercube: one sample per stratum of each parameter, inside the bounds, seeded
    let lhs = format!("{head}seed = 5\nsamples = 10\n[[param]]\nkey = \"x\"\nrandom = [0.0, 1.0]\n[[param]]\nkey = \"y\"\nrandom = [10.0, 20.0]\n");
    let p = sweep(&lhs).unwrap();
    assert_eq!(p.points.len(), 10);
    for (k, lo, hi) in [(0, 0.0, 1.0), (1, 10.0, 20.0)] {
        let mut strata: Vec<usize> = p
            .points
            .iter()
            .map(|v| ((v[k] - lo) / (hi - lo) * 10.0).floor() as usize)
            .collect();
        strata.sort();
        assert_eq!(
            strata,
            (0..10).collect::<Vec<_>>(),
            "parameter {k}: one sample per stratum"
        );
    }
    assert_eq!(sweep(&lhs).unwrap(), p, "same seed, same points");
    assert_ne!(sweep(&lhs.replace("seed = 5", "seed = 6")).unwrap(), p);
    // grid x LHS
    let p = sweep(&format!("{head}samples = 4\n[[param]]\nkey = \"a\"\nvalues = [1, 2, 3]\n[[param]]\nkey = \"x\"\nrandom = [0.0, 1.0]\n")).unwrap();
    assert_eq!(p.points.len(), 12);
}

#[test]
fn bad_sweeps_are_rejected_with_the_key() {
    let head = "name = \"t\"\nbase = \"paper.toml\"\n";
    for (body, want) in [
        ("", "missing field `param`"),
        ("[[param]]\nkey = \"a\"\n", "give exactly one of"),
        (
            "[[param]]\nkey = \"a\"\nvalues = [1]\nrange = [0, 1]\nsteps = 2\n",
            "give exactly one of",
        ),
        (
            "[[param]]\nkey = \"a\"\nrange = [0, 1]\n",
            "range needs steps",
        ),
        ("[[param]]\nkey = \"a\"\nrandom = [1, 0]\n", "lo < hi"),
        ("[[param]]\nkey = \"a\"\nrandom = [0, 1]\n", "samples = 0"),
        (
            "runs_per_point = 0\n[[param]]\nkey = \"a\"\nvalues = [1]\n",
            "runs_per_point = 0",
        ),
        ("[[param]]\nkey = \"a\"\nvalues = []\n", "non-empty"),
        (
            "bogus = 1\n[[param]]\nkey = \"a\"\nvalues = [1]\n",
            "unknown field `bogus`",
        ),
    ] {
        let e = sweep(&format!("{head}{body}")).unwrap_err();
        assert!(e.contains(want), "{body:?}: {e}");
    }
    // a parameter that is not a scenario key: exit 2, one line naming it
    let dir = std::env::temp_dir().join(format!("erector-sweep-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let f = dir.join("bad.toml");
    let paper = concat!(env!("CARGO_MANIFEST_DIR"), "/scenarios/paper.toml");
    std::fs::write(
        &f,
        format!(
            "name = \"bad\"\nbase = {paper:?}\n[[param]]\nkey = \"ring.nonsense\"\nvalues = [1]\n"
        ),
    )
    .unwrap();
    let o = erector(&["check", f.to_str().unwrap()]);
    assert_eq!(o.status.code(), Some(2));
    let err = String::from_utf8_lossy(&o.stderr);
    assert!(
        err.contains("ring.nonsense") && err.trim().lines().count() == 1,
        "{err}"
    );
    std::fs::write(
        &f,
        format!(
            "name = \"bad\"\nbase = {paper:?}\n[[param]]\nkey = \"segment.r1_m\"\nvalues = [2.6]\n"
        ),
    )
    .unwrap();
    let o = erector(&["check", f.to_str().unwrap()]);
    assert_eq!(o.status.code(), Some(2));
    assert!(
        String::from_utf8_lossy(&o.stderr).contains("segment.r2_m"),
        "{}",
        String::from_utf8_lossy(&o.stderr)
    );
    let _ = std::fs::remove_dir_all(&dir);
}

#[test]
fn compare_and_plot_write_their_files() {
    let dir = std::env::temp_dir().join(format!("erector-cmp-{}", std::process::id()));
    let _ = std::fs::remove_dir_all(&dir);
    let d = dir.to_str().unwrap();
    let o = erector(&[
        "compare",
        "scenarios/paper.toml",
        "--quiet",
        "--plot",
        "--set",
        "sim.t_end_s=6",
        "--out",
        d,
    ]);
    // 6 s end before ring contact: both modes fail their criteria, compare exits 1, all
    // written
    assert_eq!(
        o.status.code(),
        Some(1),
        "{}",
        String::from_utf8_lossy(&o.stderr)
    );
    let j: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(dir.join("compare.json")).unwrap()).unwrap();
    // tips touch within one controller sample of each other in the two contact models
    let dt = j["difference_engine_minus_analytic"]["t_cylinder_contact_s"]
        .as_f64()
        .unwrap();
    assert!(dt.abs() <= 0.0015, "onset difference {dt}");
    let csv = std::fs::read_to_string(dir.join("compare.csv")).unwrap();
    let header = csv.lines().next().unwrap();
    assert!(header.contains("engine_sensor_C_fy_n") && header.contains("analytic_sensor_C_fy_n"));
    assert_eq!(
        csv.lines().count(),
        6002,
        "time-aligned rows, 0..6 s at 1 kHz, plus the header"
    );
    for f in ["fig_compare.svg", "fig_compare.png"] {
        assert!(
            std::fs::metadata(dir.join(f)).unwrap().len() > 10_000,
            "{f}"
        );
    }
    let o = erector(&["plot", &format!("{d}/engine")]);
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    for f in [
        "fig09_position.png",
        "fig10_orientation.svg",
        "fig11_sensor.png",
    ] {
        assert!(
            std::fs::metadata(dir.join("engine").join(f)).unwrap().len() > 10_000,
            "{f}"
        );
    }
    let o = erector(&["plot", "/nonexistent"]);
    assert_eq!(o.status.code(), Some(2));
    let _ = std::fs::remove_dir_all(&dir);
}
