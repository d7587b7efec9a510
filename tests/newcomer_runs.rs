//! Issue 21, a newcomer's first hour, one test per numbered item: verdicts that explain
//! themselves (1), scenarios that start from the shipped setup (2), outputs outside the
//! committed results (3), figures that keep the peaks (4), exit codes (6), `check` that
//! builds the scene (7) and sweeps one can learn (8). Item 5 (slot-aware figures) and the
//! figure parts of 9 are in `figures_run.rs` and `figures_sweep.rs`, the rest of 9 in
//! `newcomer_cli.rs`.
mod common;
use common::{erector, fresh_tmp, json, paper_run_9s, read, s, stderr};
use erector::trace::Trace;
use std::path::Path;

/// (1) The README's own example, `p_f = 2e-3`, swings the C.y force by about ±500 N while
/// the cylinders push: it now fails a named force-tracking criterion whose value is the RMS
/// error recomputed here from the trace's true C.y force, and the verdict names it.
#[test]
fn a_swinging_force_fails_a_named_criterion_checked_against_the_trace() {
    let d = fresh_tmp("newcomer_runs", "pf");
    let o = erector(&[
        "run",
        "scenarios/paper.toml",
        "--set",
        "sim.t_end_s=9",
        "--set",
        "controller.force.p_f=2e-3",
        "--force",
        "--out",
        s(&d),
    ]);
    assert_eq!(o.status.code(), Some(1));
    assert!(
        stderr(&o).contains("force_y_push_rms_error_n"),
        "{}",
        stderr(&o)
    );
    let sum = json(&d.join("summary.json"));
    let crit = sum["criteria"].as_array().unwrap();
    let names: Vec<&str> = crit.iter().map(|c| c["name"].as_str().unwrap()).collect();
    assert_eq!(names, erector::report::criteria::NAMES);
    // pass is every criterion's verdict
    let all = crit.iter().all(|c| c["pass"].as_bool().unwrap());
    assert_eq!(sum["pass"].as_bool().unwrap(), all);
    let push = crit
        .iter()
        .find(|c| c["name"] == "force_y_push_rms_error_n")
        .unwrap();
    assert_eq!(push["pass"], false);
    assert_eq!(push["limit"].as_f64().unwrap(), 25.0); // 5% of f_d = 500 N
                                                       // independent: RMS of (true_C_fy - 500) over [t_cyl + 1 s, t_ring) from the trace
    let tr = Trace::read(&d.join("trace.csv")).unwrap();
    let (t, f) = (tr.col("t_s").unwrap(), tr.col("true_C_fy_n").unwrap());
    let tc = sum["t_cylinder_contact_s"].as_f64().unwrap();
    let tring = sum["t_ring_contact_s"].as_f64().unwrap();
    let e: Vec<f64> = tr
        .rows
        .iter()
        .filter(|r| r[t] >= tc + 1.0 && r[t] < tring)
        .map(|r| r[f] - 500.0)
        .collect();
    let rms = (e.iter().map(|x| x * x).sum::<f64>() / e.len() as f64).sqrt();
    let v = push["value"].as_f64().unwrap();
    // the trace prints 17 significant digits: equal to round-off of the sum
    assert!((v - rms).abs() <= 1e-9 * rms, "summary {v}, trace {rms}");
    assert!(v > 300.0, "the swing this test is about is gone: {v} N");
    // the default gains track within the limit over the same window
    let d2 = fresh_tmp("newcomer_runs", "pf_default");
    paper_run_9s(&d2, &[]);
    let p2 = json(&d2.join("summary.json"))["force_y_push_rms_error_n"]
        .as_f64()
        .unwrap();
    assert!(p2 < 25.0, "paper gains: {p2} N");
    let _ = std::fs::remove_dir_all(&d);
    let _ = std::fs::remove_dir_all(&d2);
}

/// (1) A batch lists the failed criteria of each run (`runs.csv`, column `failed`) and
/// counts them per criterion in its summary; the counts are those of the rows.
#[test]
fn a_batch_counts_its_failures_per_criterion() {
    let d = fresh_tmp("newcomer_runs", "mc");
    let o = erector(&[
        "montecarlo",
        "scenarios/paper.toml",
        "--runs",
        "2",
        "--jobs",
        "1",
        "--set",
        "sim.t_end_s=9",
        "--quiet",
        "--out",
        s(&d),
    ]);
    assert_eq!(o.status.code(), Some(1));
    assert!(
        stderr(&o).contains("face_angle_final_rad 2"),
        "{}",
        stderr(&o)
    );
    let csv = String::from_utf8(read(&d.join("runs.csv"))).unwrap();
    let header: Vec<&str> = csv.lines().next().unwrap().split(',').collect();
    let cf = header.iter().position(|h| *h == "failed").unwrap();
    let sum = json(&d.join("summary.json"));
    for name in erector::report::criteria::NAMES {
        let rows = csv
            .lines()
            .skip(1)
            .filter(|l| l.split(',').nth(cf).unwrap().split(' ').any(|x| x == *name))
            .count();
        assert_eq!(
            sum["criteria"][name]["failed"].as_u64(),
            Some(rows as u64),
            "{name}"
        );
    }
    let _ = std::fs::remove_dir_all(&d);
}

/// (2) `base = "paper.toml"` plus one override runs exactly as paper.toml with that `--set`;
/// a scenario written from scratch gets the shipped engine and controller settings.
#[test]
fn a_scenario_inherits_and_defaults_are_the_shipped_setup() {
    let root = Path::new(env!("CARGO_MANIFEST_DIR"));
    let d = fresh_tmp("newcomer_runs", "inherit");
    std::fs::create_dir_all(&d).unwrap();
    let derived = d.join("derived.toml");
    let base = root.join("scenarios/paper.toml");
    std::fs::write(
        &derived,
        format!(
            "base = {:?}\n[ring]\nrot_x_rad = 0.03\n",
            base.display().to_string()
        ),
    )
    .unwrap();
    let o = erector(&[
        "run",
        s(&derived),
        "--set",
        "sim.t_end_s=9",
        "--out",
        s(&d.join("a")),
    ]);
    assert_eq!(o.status.code(), Some(1), "{}", stderr(&o));
    let o = erector(&[
        "run",
        "scenarios/paper.toml",
        "--set",
        "sim.t_end_s=9",
        "--set",
        "ring.rot_x_rad=0.03",
        "--out",
        s(&d.join("b")),
    ]);
    assert_eq!(o.status.code(), Some(1), "{}", stderr(&o));
    assert_eq!(read(&d.join("a/trace.csv")), read(&d.join("b/trace.csv")));
    // from scratch: only a name
    let scratch = d.join("scratch.toml");
    std::fs::write(&scratch, "name = \"scratch\"\n").unwrap();
    let sc = erector::scenario::load_scenario(&scratch, &[]).unwrap();
    let paper = erector::scenario::load_scenario(&base, &[]).unwrap();
    assert_eq!(sc.sim.solver_iterations, paper.sim.solver_iterations);
    assert_eq!(sc.sim.contact_recycling, paper.sim.contact_recycling);
    assert_eq!(
        sc.sim.contact_recycle_distance_m,
        paper.sim.contact_recycle_distance_m
    );
    assert_eq!(sc.segment.pieces, paper.segment.pieces);
    assert_eq!(sc.controller, paper.controller);
    // a typo in the derived file is named with its own line; a loop is refused
    std::fs::write(
        &derived,
        format!("base = {:?}\n[ring]\nrot_xx_rad = 1\n", s(&base)),
    )
    .unwrap();
    let o = erector(&["check", s(&derived)]);
    assert_eq!(o.status.code(), Some(2));
    assert!(
        stderr(&o).contains("line 3") && stderr(&o).contains("rot_xx_rad"),
        "{}",
        stderr(&o)
    );
    std::fs::write(&derived, "base = \"derived.toml\"\n").unwrap();
    let o = erector(&["check", s(&derived)]);
    assert_eq!(o.status.code(), Some(2));
    assert!(stderr(&o).contains("base chain"), "{}", stderr(&o));
    let _ = std::fs::remove_dir_all(&d);
}

/// (3) Without `--out` a run writes under `runs/<name>/` of the working directory, never
/// into `results/`.
#[test]
fn default_outputs_go_under_runs() {
    let root = Path::new(env!("CARGO_MANIFEST_DIR"));
    let d = fresh_tmp("newcomer_runs", "cwd");
    std::fs::create_dir_all(d.join("scenarios")).unwrap();
    std::fs::create_dir_all(d.join("models")).unwrap();
    std::fs::copy(
        root.join("scenarios/paper.toml"),
        d.join("scenarios/paper.toml"),
    )
    .unwrap();
    std::fs::copy(
        root.join("models/erector.urdf"),
        d.join("models/erector.urdf"),
    )
    .unwrap();
    let o = std::process::Command::new(env!("CARGO_BIN_EXE_erector"))
        .args([
            "run",
            "scenarios/paper.toml",
            "--set",
            "sim.t_end_s=0.05",
            "--quiet",
        ])
        .current_dir(&d)
        .output()
        .unwrap();
    assert_eq!(o.status.code(), Some(1));
    assert!(d.join("runs/paper/summary.json").is_file());
    assert!(!d.join("results").exists());
    let _ = std::fs::remove_dir_all(&d);
}

/// (4) The figures' reader keeps a one-sample spike (every-N-th sampling drew the tips'
/// 4.4 kN impact at about 2 kN).
#[test]
fn figure_decimation_keeps_a_one_sample_spike() {
    let d = fresh_tmp("newcomer_runs", "spike");
    paper_run_9s(&d, &[]);
    let p = d.join("trace.csv");
    common::set_trace_cell(&p, 5003, "true_C_fy_n", "-77777");
    let c = erector::figures::plot::read_columns(&p, &["t_s", "true_C_fy_n"], 500, None).unwrap();
    assert!(c["t_s"].len() <= 1000);
    let low = c["true_C_fy_n"].iter().cloned().fold(f64::MAX, f64::min);
    assert_eq!(low, -77777.0);
    let _ = std::fs::remove_dir_all(&d);
}

/// (8) The README's sweep example is a valid sweep (written beside `scenarios/` so that its
/// `base` resolves) with the point count the README states; `sweep --set` and `check
/// SWEEP --set` take overrides and refuse a misspelt one; a typo in a parameter's key is
/// named as the parameter's; a sweep file given to `run` and a scenario given to `sweep` say
/// which command they need.
#[test]
fn sweeps_can_be_learnt_from_the_readme_and_their_errors() {
    let root = Path::new(env!("CARGO_MANIFEST_DIR"));
    let readme = std::fs::read_to_string(root.join("README.md")).unwrap();
    let sec = &readme[readme.find("## Sweeps").unwrap()..];
    let block = &sec[sec.find("```toml").unwrap() + 7..];
    let block = &block[..block.find("```").unwrap()];
    let d = fresh_tmp("newcomer_runs", "readme_sweep");
    std::fs::create_dir_all(&d).unwrap();
    let file = d.join("sweep.toml");
    let base = root.join("scenarios/paper.toml");
    std::fs::write(
        &file,
        block.replace("\"paper.toml\"", &format!("{:?}", s(&base))),
    )
    .unwrap();
    let o = erector(&["check", s(&file)]);
    assert!(o.status.success(), "{}", stderr(&o));
    let out = String::from_utf8_lossy(&o.stdout).to_string();
    assert!(out.contains("60 points x 5 runs"), "{out}");
    assert!(sec.contains("60 points, 300 runs"));
    // --set on check and sweep
    let o = erector(&["check", s(&file), "--set", "sim.t_end_ss=5"]);
    assert_eq!(o.status.code(), Some(2));
    assert!(
        stderr(&o).contains("did you mean `sim.t_end_s`"),
        "{}",
        stderr(&o)
    );
    let small = d.join("small.toml");
    std::fs::write(
        &small,
        format!(
            "name = \"small\"\nbase = {:?}\n[[param]]\nkey = \"ring.rot_x_rad\"\nvalues = [0.02, 0.05]\n",
            s(&base)
        ),
    )
    .unwrap();
    let sw = d.join("out");
    let o = erector(&[
        "sweep",
        s(&small),
        "--set",
        "sim.t_end_s=0.2",
        "--jobs",
        "1",
        "--quiet",
        "--out",
        s(&sw),
    ]);
    // (6) points that fail exit 1, everything written
    assert_eq!(o.status.code(), Some(1), "{}", stderr(&o));
    let steps = json(&sw.join("summary.json"))["metrics"]["steps"]["max"]
        .as_f64()
        .unwrap();
    assert_eq!(steps, 200.0, "--set sim.t_end_s=0.2 reached every point");
    // a parameter typo is the parameter's
    std::fs::write(
        &small,
        std::fs::read_to_string(&small)
            .unwrap()
            .replace("rot_x_rad", "rot_q_rad"),
    )
    .unwrap();
    let o = erector(&["check", s(&small)]);
    assert!(
        stderr(&o).contains("param ring.rot_q_rad"),
        "{}",
        stderr(&o)
    );
    assert!(!stderr(&o).contains("--set"), "{}", stderr(&o));
    let o = erector(&["run", "scenarios/sweep_variants.toml"]);
    assert_eq!(o.status.code(), Some(2));
    assert!(stderr(&o).contains("erector sweep"), "{}", stderr(&o));
    let o = erector(&["sweep", "scenarios/paper.toml"]);
    assert_eq!(o.status.code(), Some(2));
    assert!(stderr(&o).contains("not a sweep file"), "{}", stderr(&o));
    let _ = std::fs::remove_dir_all(&d);
}

/// (8) A shard's summary says it is one shard of its batch.
#[test]
fn a_shard_summary_says_it_is_a_shard() {
    let d = fresh_tmp("newcomer_runs", "shard");
    let o = erector(&[
        "montecarlo",
        "scenarios/paper.toml",
        "--runs",
        "3",
        "--shard",
        "1/2",
        "--set",
        "sim.t_end_s=0.1",
        "--quiet",
        "--out",
        s(&d),
    ]);
    assert_eq!(o.status.code(), Some(1), "{}", stderr(&o));
    let sum = json(&d.join("summary.json"));
    assert_eq!(sum["runs"], 1);
    assert_eq!(sum["shard"]["index"], 1);
    assert_eq!(sum["shard"]["of"], 2);
    assert_eq!(sum["shard"]["batch_runs"], 3);
    let _ = std::fs::remove_dir_all(&d);
}
