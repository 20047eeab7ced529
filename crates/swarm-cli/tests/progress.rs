//! Progress of `run`, `propagate`, `formation` and `track` (issue 13, item 4): a bar with orbits done,
//! their rate and the time left on a terminal (a pseudo-terminal from util-linux `script`),
//! nothing when standard error is not a terminal or with `--quiet`; and the bar of `sweep`'s
//! grid (issue 12): points done and failed, and the time left.

use std::process::Command;

mod common;
use common::{bin, example};

/// `swarm-cli args...` under a pseudo-terminal; returns what it printed.
fn on_a_terminal(args: &[&str]) -> String {
    let cli = env!("CARGO_BIN_EXE_swarm-cli");
    let line = std::iter::once(cli)
        .chain(args.iter().copied())
        .map(|a| format!("'{a}'"))
        .collect::<Vec<_>>()
        .join(" ");
    let o = Command::new("script")
        .args(["-qec", &line, "/dev/null"])
        .output()
        .expect("util-linux `script` runs the command under a pseudo-terminal");
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    String::from_utf8_lossy(&o.stdout).into_owned()
}

fn commands(dir: &std::path::Path) -> Vec<Vec<String>> {
    let e = |n: &str| example(n).to_str().unwrap().to_string();
    let out = |n: &str| dir.join(n).to_str().unwrap().to_string();
    vec![
        vec!["run".into(), e("nominal.toml"), "--out".into(), out("run")],
        vec![
            "propagate".into(),
            e("propagate_nominal.toml"),
            "--out".into(),
            out("propagate"),
        ],
        vec![
            "formation".into(),
            e("vadali_fig2.toml"),
            "--out".into(),
            out("formation"),
        ],
    ]
}

/// `track`: a bar of flights (cases times deputies) done and the time left on a terminal,
/// none with --quiet or on a pipe.
#[test]
fn track_on_a_terminal_shows_flights_done_and_the_time_left() {
    let dir = tempfile::tempdir().unwrap();
    let spec = example("tracking.toml").to_str().unwrap().to_string();
    let out = |n: &str| dir.path().join(n).to_str().unwrap().to_string();
    let shown = on_a_terminal(&["track", &spec, "--out", &out("t")]);
    assert!(shown.contains("/18 flights"), "{shown}");
    assert!(shown.contains("left"), "{shown}");
    let quiet = on_a_terminal(&["track", &spec, "--out", &out("q"), "--quiet"]);
    assert!(!quiet.contains("flights"), "{quiet}");
    let o = bin()
        .args(["track", &spec, "--out", &out("p")])
        .output()
        .unwrap();
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    let err = String::from_utf8_lossy(&o.stderr);
    assert!(!err.contains('\r') && !err.contains('\u{1b}'), "{err:?}");
}

#[test]
fn a_terminal_shows_orbits_done_their_rate_and_the_time_left() {
    let dir = tempfile::tempdir().unwrap();
    for cmd in commands(dir.path()) {
        let args: Vec<&str> = cmd.iter().map(String::as_str).collect();
        let shown = on_a_terminal(&args);
        assert!(shown.contains(" orbits ("), "{}: {shown}", cmd[0]);
        assert!(shown.contains("orbits/s"), "{}: {shown}", cmd[0]);
        assert!(shown.contains("left"), "{}: {shown}", cmd[0]);
        // --quiet: no bar, on a terminal too.
        let mut quiet = args.clone();
        quiet.extend(["--force", "--quiet"]);
        let shown = on_a_terminal(&quiet);
        assert!(!shown.contains("orbits/s"), "{} --quiet: {shown}", cmd[0]);
    }
}

#[test]
fn no_bar_when_standard_error_is_not_a_terminal() {
    let dir = tempfile::tempdir().unwrap();
    for cmd in commands(dir.path()) {
        let o = bin().args(&cmd).output().unwrap();
        assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
        let err = String::from_utf8_lossy(&o.stderr);
        assert!(!err.contains("orbits/s"), "{}: {err}", cmd[0]);
        assert!(
            !err.contains('\r') && !err.contains('\u{1b}'),
            "{}: {err:?}",
            cmd[0]
        );
        // The final line is still printed.
        assert!(err.contains("->"), "{}: {err}", cmd[0]);
    }
}

#[test]
fn a_sweep_on_a_terminal_shows_points_done_and_failed_and_the_time_left() {
    let dir = tempfile::tempdir().unwrap();
    let text = std::fs::read_to_string(example("nominal.toml"))
        .unwrap()
        .replace("deputies = 500", "deputies = 20")
        .replace("orbits = 500.0", "orbits = 2.0")
        + "[sweep]\n\"swarm.seed\" = [1, 2, 3]\n";
    let spec = dir.path().join("s.toml");
    std::fs::write(&spec, text).unwrap();
    let out = dir.path().join("o");
    let shown = on_a_terminal(&[
        "sweep",
        spec.to_str().unwrap(),
        "--out",
        out.to_str().unwrap(),
    ]);
    assert!(shown.contains("3/3 points (0 failed)"), "{shown}");
    assert!(shown.contains("left"), "{shown}");
    let o = bin()
        .args(["sweep", spec.to_str().unwrap(), "--out"])
        .arg(dir.path().join("piped"))
        .output()
        .unwrap();
    let err = String::from_utf8_lossy(&o.stderr);
    assert!(!err.contains('\r') && !err.contains('\u{1b}'), "{err:?}");
}
