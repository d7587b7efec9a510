//! Issue 31, classes 3, 4 and 5 (results/reliability.md §6): a pose solve that ends, readers
//! that refuse what never ends or does not fit (devices, huge files, endless lines), and run
//! and compare directories checked by their content.
mod common;
use common::*;
use std::process::Output;
use std::time::{Duration, Instant};

/// The binary with `args`, killed after `secs` (a hang fails the test instead of holding it).
fn within(secs: u64, args: &[&str]) -> Output {
    let mut c = std::process::Command::new(env!("CARGO_BIN_EXE_erector"))
        .args(args)
        .current_dir(env!("CARGO_MANIFEST_DIR"))
        .stdout(std::process::Stdio::piped())
        .stderr(std::process::Stdio::piped())
        .spawn()
        .unwrap();
    let t0 = Instant::now();
    while c.try_wait().unwrap().is_none() {
        if t0.elapsed() > Duration::from_secs(secs) {
            c.kill().unwrap();
            let o = c.wait_with_output().unwrap();
            panic!("{args:?}: still running after {secs} s: {}", stderr(&o));
        }
        std::thread::sleep(Duration::from_millis(20));
    }
    c.wait_with_output().unwrap()
}

/// Class 3: the Newton solve of the ring's poses on a non-finite target (what
/// `ring_build.key_angle_deg = inf` gave) looped for ever inside nalgebra's SVD; now an
/// error at once (and the SVD's iterations are capped).
#[test]
fn a_pose_solve_on_a_non_finite_target_ends_with_an_error() {
    let b = paper(&[]);
    let (tx, rx) = std::sync::mpsc::channel();
    std::thread::spawn(move || {
        let m = &b.controller_model;
        let q = vec![0.0; m.nq()];
        let target = erector::model::Iso::translation(f64::NAN, 0.0, f64::INFINITY);
        let r = erector::sim::setup::solve_pose(m, b.segment_frame, &q, &b.locked, &target);
        tx.send(r.err()).unwrap();
    });
    let got = rx
        .recv_timeout(Duration::from_secs(20))
        .expect("no answer in 20 s");
    assert_eq!(
        got,
        Some(Some("the pose to reach is not finite".to_string()))
    );
}

/// Class 4: a device where a regular file is expected (`check /dev/zero`, a base, a URDF,
/// a mesh) grew memory for ever; now exit 2 at once naming the file.
#[test]
fn devices_are_refused_where_a_file_is_expected() {
    let d = fresh_tmp("issue31_readers", "dev");
    std::fs::create_dir_all(&d).unwrap();
    let o = within(20, &["check", "/dev/zero"]);
    refused(&o, &["/dev/zero", "not a regular file"]);
    let sc = d.join("based.toml");
    std::fs::write(&sc, "base = \"/dev/zero\"\nname = \"x\"\n").unwrap();
    refused(
        &within(20, &["check", s(&sc)]),
        &["based.toml", "/dev/zero", "not a regular file"],
    );
    let o = within(
        20,
        &[
            "check",
            "scenarios/paper.toml",
            "--set",
            "urdf=\"/dev/zero\"",
        ],
    );
    refused(&o, &["/dev/zero", "not a regular file"]);
    // a mesh that is a link to the device
    let urdf = std::fs::read_to_string("tests/urdf/bad_mesh_missing.urdf").unwrap();
    let urdf = urdf.replace("pkg/my_erector/meshes/collision/missing.stl", "zero.stl");
    std::fs::write(d.join("zero.urdf"), urdf).unwrap();
    std::os::unix::fs::symlink("/dev/zero", d.join("zero.stl")).unwrap();
    let o = within(20, &["model", "check", s(&d.join("zero.urdf"))]);
    refused(&o, &["zero.stl", "not a regular file"]);
}

/// Class 4: a scenario over its cap (16 MiB: a 17 MiB comment) is refused before it is
/// parsed, naming the file and the cap.
#[test]
fn files_over_their_cap_are_refused() {
    let d = fresh_tmp("issue31_readers", "cap");
    std::fs::create_dir_all(&d).unwrap();
    let f = d.join("huge.toml");
    let mut text = std::fs::read_to_string("scenarios/paper.toml").unwrap();
    text.push_str(&format!("# {}\n", "x".repeat(17 << 20)));
    std::fs::write(&f, text).unwrap();
    refused(
        &within(20, &["check", s(&f)]),
        &["huge.toml", "larger than the 16 MiB"],
    );
}

/// Class 4: a trace whose tail is NUL bytes without a newline (what a crash can leave; the
/// issue's was 2 GB, here 8 MiB) was read whole into one line; now the line reader stops at
/// 1 MiB and names the line.
#[test]
fn a_trace_with_a_tail_of_nul_bytes_is_refused_at_its_line() {
    let d = fresh_tmp("issue31_readers", "nul");
    short_run(&d);
    let tp = d.join("trace.csv");
    let rows = read(&tp).iter().filter(|&&b| b == b'\n').count();
    let mut f = std::fs::OpenOptions::new().append(true).open(&tp).unwrap();
    std::io::Write::write_all(&mut f, &vec![0u8; 8 << 20]).unwrap();
    let want = format!("trace.csv: line {}: longer than 1048576 bytes", rows + 1);
    refused(&within(60, &["plot", s(&d)]), &[&want]);
}

/// Class 5: the scenario copy of a run directory is checked by its content: an edited copy
/// (its header untouched) and a deleted one were accepted by `plot`.
#[test]
fn a_run_directory_with_an_edited_or_missing_scenario_copy_is_refused() {
    let d = fresh_tmp("issue31_readers", "copy");
    short_run(&d);
    let cp = d.join("scenario.toml");
    let text = std::fs::read_to_string(&cp).unwrap();
    assert!(text.contains("f_d_n = 500.0"), "{text}");
    std::fs::write(&cp, text.replace("f_d_n = 500.0", "f_d_n = 600.0")).unwrap();
    refused(
        &erector(&["plot", s(&d)]),
        &["scenario.toml", "the copy was edited"],
    );
    std::fs::remove_file(&cp).unwrap();
    refused(
        &erector(&["plot", s(&d)]),
        &["scenario.toml", "holds the copy of its scenario"],
    );
    std::fs::write(&cp, text).unwrap();
    let o = erector(&["plot", s(&d)]);
    assert_eq!(
        o.status.code(),
        Some(0),
        "the untouched copy: {}",
        stderr(&o)
    );
}

/// Class 5: a compare directory with an invalid `compare.json`, its halves swapped or one
/// missing was drawn as valid.
#[test]
fn a_compare_directory_is_checked_half_by_half() {
    let d = fresh_tmp("issue31_readers", "compare");
    let o = erector(&[
        "compare",
        "scenarios/paper.toml",
        "--set",
        "sim.t_end_s=0.05",
        "--quiet",
        "--out",
        s(&d),
    ]);
    assert!(matches!(o.status.code(), Some(0 | 1)), "{}", stderr(&o));
    let ok = erector(&["plot", s(&d)]);
    assert_eq!(ok.status.code(), Some(0), "{}", stderr(&ok));
    let (e, a, m) = (d.join("engine"), d.join("analytic"), d.join("compare.json"));
    let manifest = std::fs::read_to_string(&m).unwrap();
    std::fs::write(&m, "{ not json").unwrap();
    refused(
        &erector(&["plot", s(&d)]),
        &["compare.json", "not a comparison's manifest"],
    );
    std::fs::write(&m, &manifest).unwrap();
    let t = d.join("swap");
    std::fs::rename(&e, &t).unwrap();
    std::fs::rename(&a, &e).unwrap();
    std::fs::rename(&t, &a).unwrap();
    refused(
        &erector(&["plot", s(&d)]),
        &["engine/summary.json", "contact analytic", "halves swapped"],
    );
    std::fs::remove_dir_all(&e).unwrap();
    refused(
        &erector(&["plot", s(&d)]),
        &["engine/summary.json", "not a finished run"],
    );
}

/// Class 4: a batch's journal that is a device (`runs.journal -> /dev/zero`) hung
/// `--resume` (read whole, for ever); now exit 2 naming it, the finished files kept.
#[test]
fn a_journal_that_is_a_device_is_refused_on_resume() {
    let d = fresh_tmp("issue31_readers", "journal");
    let mc = |resume: bool| {
        let mut a = vec!["montecarlo", "scenarios/paper.toml", "--runs", "2"];
        a.extend(["--set", "sim.t_end_s=0.05", "--quiet", "--out", s(&d)]);
        if resume {
            a.push("--resume");
        }
        within(60, &a)
    };
    assert_eq!(
        mc(false).status.code(),
        Some(1),
        "0.05 s fails its criteria"
    );
    std::os::unix::fs::symlink("/dev/zero", d.join("runs.journal")).unwrap();
    refused(&mc(true), &["runs.journal", "not a regular file"]);
    assert!(d.join("summary.json").is_file() && d.join("runs.csv").is_file());
}
