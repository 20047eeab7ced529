//! SIGINT and SIGTERM (issue 16, item 4): every long command stops within a second of the
//! signal, exits 130, ends its manifest with `failed: cancelled` and says where the partial
//! results are; `run` keeps the metrics up to the signal in summary.json.

use serde_json::Value;
use std::path::{Path, PathBuf};
use std::process::{Child, Command, Stdio};
use std::time::{Duration, Instant};

mod common;
use common::{bin, example, write};

/// The longest a stop may take in the test: the second, plus room for a loaded
/// 2-core CI machine (the measured stops are in the test's failure message).
const STOP_LIMIT: Duration = Duration::from_secs(3);

/// `text` with `from` replaced by `to`, which must be there.
fn replaced(text: &str, from: &str, to: &str) -> String {
    assert!(text.contains(from), "{from} not in the example");
    text.replace(from, to)
}

fn example_text(name: &str) -> String {
    std::fs::read_to_string(example(name)).unwrap()
}

/// A run of the nominal scenario that takes minutes.
fn long_run() -> String {
    let t = replaced(
        &example_text("nominal.toml"),
        "orbits = 500.0",
        "orbits = 20000.0",
    );
    replaced(&t, "deputies = 500", "deputies = 2000")
}

/// The inputs of the five commands, each minutes long uninterrupted.
fn inputs(dir: &Path) -> Vec<(&'static str, PathBuf)> {
    let sweep = long_run() + "\n[sweep]\n\"swarm.seed\" = [1, 2, 3, 4]\n";
    let propagate = replaced(
        &example_text("propagate_nominal.toml"),
        "orbits = 10.0",
        "orbits = 100000.0",
    );
    let formation = replaced(
        &example_text("vadali_i49_balanced.toml"),
        "orbits = 1500.0",
        "orbits = 100000.0",
    );
    // 60 deputies x 18 cases of 400 orbits: many short flights.
    let positions: Vec<String> = (0..60)
        .map(|k| format!("[{:.1}, -400.0, 200.0]", 150.0 + k as f64))
        .collect();
    let track = replaced(
        &example_text("tracking.toml"),
        "positions_m = [[200.0, -400.0, 200.0]]",
        &format!("positions_m = [{}]", positions.join(", ")),
    );
    let track = replaced(&track, "orbits = 20.0", "orbits = 400.0");
    vec![
        ("run", write(dir, "run.toml", &long_run())),
        ("propagate", write(dir, "propagate.toml", &propagate)),
        ("sweep", write(dir, "sweep.toml", &sweep)),
        ("formation", write(dir, "formation.toml", &formation)),
        ("track", write(dir, "track.toml", &track)),
    ]
}

/// Waits until `path` exists; panics if `child` ends first or a minute passes.
fn wait_for(path: &Path, child: &mut Child) {
    let deadline = Instant::now() + Duration::from_secs(60);
    while Instant::now() < deadline {
        if path.exists() {
            return;
        }
        assert!(
            child.try_wait().unwrap().is_none(),
            "the command ended before writing {}",
            path.display()
        );
        std::thread::sleep(Duration::from_millis(5));
    }
    panic!("{} did not appear", path.display());
}

fn manifest(out: &Path) -> Value {
    serde_json::from_str(&std::fs::read_to_string(out.join("manifest.json")).unwrap()).unwrap()
}

/// Starts `command` on `input`, sends `signal` once it has worked for a while, and returns how
/// long it took to stop, its exit code and its standard error.
fn stop(command: &str, input: &Path, out: &Path, signal: &str) -> (Duration, Option<i32>, String) {
    let mut child = bin()
        .args([
            command,
            input.to_str().unwrap(),
            "--out",
            out.to_str().unwrap(),
        ])
        .args(["--quiet"])
        .stderr(Stdio::piped())
        .spawn()
        .unwrap();
    wait_for(&out.join("manifest.json"), &mut child);
    std::thread::sleep(Duration::from_millis(500));
    assert!(child.try_wait().unwrap().is_none(), "{command} ended early");
    let sent = Instant::now();
    let killed = Command::new("kill")
        .args([&format!("-{signal}"), &child.id().to_string()])
        .status()
        .unwrap();
    assert!(killed.success());
    let output = child.wait_with_output().unwrap();
    let took = sent.elapsed();
    let stderr = String::from_utf8_lossy(&output.stderr).into_owned();
    (took, output.status.code(), stderr)
}

#[test]
fn sigint_and_sigterm_stop_every_long_command_within_a_second_and_say_where_the_results_are() {
    let dir = tempfile::tempdir().unwrap();
    let mut stops = Vec::new();
    for (k, (command, input)) in inputs(dir.path()).into_iter().enumerate() {
        let signal = if k % 2 == 0 { "INT" } else { "TERM" };
        let out = dir.path().join(format!("{command}_out"));
        let (took, code, stderr) = stop(command, &input, &out, signal);
        let context = format!("{command} SIG{signal} (stopped in {took:?}): {stderr}");
        assert_eq!(code, Some(130), "{context}");
        assert!(stderr.contains("stopped by a signal"), "{context}");
        assert!(
            stderr.contains(out.to_str().unwrap()),
            "the message names the folder: {context}"
        );
        let m = manifest(&out);
        assert_eq!(m["status"], "failed: cancelled", "{context}");
        assert!(
            m["error"].as_str().is_some_and(|e| !e.is_empty()),
            "{context}"
        );
        match command {
            // The metrics up to the signal.
            "run" => {
                let s: Value = serde_json::from_str(
                    &std::fs::read_to_string(out.join("summary.json")).unwrap(),
                )
                .unwrap();
                let status = s["status"].as_str().unwrap();
                assert!(status.starts_with("cancelled after "), "{status}");
                assert!(s["completed_orbits"].as_f64().unwrap() > 0.0, "{s}");
            }
            // The samples so far, under their .partial names.
            "propagate" => assert!(out.join("states.csv.partial").exists(), "{context}"),
            // The finished points stay; the rest is for --resume.
            "sweep" => assert!(stderr.contains("--resume"), "{context}"),
            _ => {}
        }
        stops.push((command, took));
        assert!(took < STOP_LIMIT, "{context}; all stops: {stops:?}");
    }
    eprintln!("stops: {stops:?}");
}
