//! Issue 21, the command line as a newcomer meets it: every option explained in `--help`,
//! messages that say what is wrong, `model inspect` with units and the valid frames.
mod common;
use common::erector;

const COMMANDS: &[&[&str]] = &[
    &["run"],
    &["montecarlo"],
    &["sweep"],
    &["merge"],
    &["compare"],
    &["replay"],
    &["plot"],
    &["check"],
    &["bench"],
    &["model", "inspect"],
    &["model", "check"],
];

/// Every argument and option of every command has a description in `--help` (clap prints
/// an argument's name line followed by a blank line when its doc comment is missing).
#[test]
fn every_option_is_explained_in_help() {
    let mut missing = Vec::new();
    for cmd in COMMANDS {
        let mut args = cmd.to_vec();
        args.push("--help");
        let o = erector(&args);
        assert!(o.status.success(), "{cmd:?} --help failed");
        let text = String::from_utf8_lossy(&o.stdout).to_string();
        let lines: Vec<&str> = text.lines().collect();
        for (i, l) in lines.iter().enumerate() {
            let t = l.trim_start();
            let is_item = (t.starts_with('-') || t.starts_with('<')) && l.starts_with("  ");
            if !is_item || t.starts_with("-h, --help") || t.starts_with("-V") {
                continue;
            }
            // the description is on the next line (long help); an empty one is missing
            let next = lines.get(i + 1).map(|n| n.trim()).unwrap_or("");
            if next.is_empty() || next.starts_with("[possible values") {
                missing.push(format!("{} {}", cmd.join(" "), t));
            }
        }
    }
    assert!(
        missing.is_empty(),
        "options without a description: {missing:#?}"
    );
}

/// `--q nan,...` says which value is not finite, not "expected 7, got 7".
#[test]
fn a_non_finite_joint_value_is_named() {
    let o = erector(&[
        "model",
        "inspect",
        "models/erector.urdf",
        "--q",
        "0,nan,0,0,0,0,0",
    ]);
    assert_eq!(o.status.code(), Some(2));
    let e = String::from_utf8_lossy(&o.stderr);
    assert!(
        e.contains("value 2") && e.to_lowercase().contains("nan"),
        "{e}"
    );
    assert!(!e.contains("got 7"), "{e}");
}

/// `--frame nope` lists the links one may ask for.
#[test]
fn an_unknown_frame_lists_the_links() {
    let o = erector(&["model", "inspect", "models/erector.urdf", "--frame", "nope"]);
    assert_eq!(o.status.code(), Some(2));
    let e = String::from_utf8_lossy(&o.stderr);
    assert!(e.contains("segment") && e.contains("sensor"), "{e}");
    assert_eq!(e.lines().count(), 1, "{e}");
}

/// `model inspect` prints units: the mass matrix's and the pose's.
#[test]
fn model_inspect_prints_units() {
    let o = erector(&["model", "inspect", "models/erector.urdf"]);
    assert!(o.status.success());
    let t = String::from_utf8_lossy(&o.stdout);
    assert!(
        t.contains("kg m^2") && t.contains("(m)") && t.contains("N m"),
        "{t}"
    );
}

/// `bench` runs from any directory (its default scenario found beside the binary's
/// sources, or named), not only from the checkout.
#[test]
fn bench_runs_outside_the_checkout() {
    let tmp = common::fresh_tmp("newcomer_cli", "bench");
    std::fs::create_dir_all(&tmp).unwrap();
    let o = std::process::Command::new(env!("CARGO_BIN_EXE_erector"))
        .args(["bench", "--loop-only", "--json", "--set", "sim.t_end_s=0.2"])
        .current_dir(&tmp)
        .output()
        .unwrap();
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
}

/// On a terminal the verdict is coloured, and `NO_COLOR` turns that off (a pseudo-terminal
/// from util-linux `script`; skipped with a message where `script` is missing).
#[test]
fn the_verdict_is_coloured_on_a_terminal_unless_no_color() {
    if std::process::Command::new("script")
        .arg("--version")
        .output()
        .is_err()
    {
        eprintln!("no `script` (util-linux): the terminal case is not tested here");
        return;
    }
    let tmp = common::fresh_tmp("newcomer_cli", "color");
    let bin = env!("CARGO_BIN_EXE_erector");
    let cmd = format!(
        "{bin} run scenarios/paper.toml --set sim.t_end_s=0.05 --force --out {}",
        tmp.display()
    );
    let run = |no_color: bool| {
        let mut c = std::process::Command::new("script");
        c.args(["-qec", &cmd, "/dev/null"])
            .current_dir(env!("CARGO_MANIFEST_DIR"));
        if no_color {
            c.env("NO_COLOR", "1");
        } else {
            c.env_remove("NO_COLOR");
        }
        String::from_utf8_lossy(&c.output().unwrap().stdout).to_string()
    };
    let coloured = run(false);
    assert!(coloured.contains("\x1b[1;31mFAIL"), "{coloured:?}");
    let plain = run(true);
    assert!(
        plain.contains("FAIL") && !plain.contains("\x1b[1;31m"),
        "{plain:?}"
    );
}

/// `compare`'s line prints times as numbers or `never`, not Rust's `Some(8.0)` / `None`, and
/// a failing mode makes it exit 1 naming the mode.
#[test]
fn compare_prints_plain_times_and_exits_1_on_a_failing_mode() {
    let tmp = common::fresh_tmp("newcomer_cli", "compare");
    let o = erector(&[
        "compare",
        "scenarios/paper.toml",
        "--set",
        "sim.t_end_s=0.3",
        "--force",
        "--out",
        tmp.to_str().unwrap(),
    ]);
    assert_eq!(o.status.code(), Some(1));
    let out = String::from_utf8_lossy(&o.stdout);
    assert!(out.contains("ring contact never vs never"), "{out}");
    assert!(!out.contains("Some(") && !out.contains("None"), "{out}");
    let err = String::from_utf8_lossy(&o.stderr);
    assert!(
        err.contains("engine:") && err.contains("analytic:"),
        "{err}"
    );
    let _ = std::fs::remove_dir_all(&tmp);
}
