//! `output.trajectory_every = k` (issue 14, item 6): the trajectory files keep every k-th
//! sample from the first and the last, byte for byte the rows of the full files, while the
//! metrics still use every sample; the output estimate shrinks with them; bad values and other
//! commands' scenarios are refused naming the key.

use std::path::Path;
use std::process::Command;

mod common;
use common::{bin, example, write};

/// The scenario `name` from examples/ with `extra` added to its `[output]` table.
fn with_output_keys(dir: &Path, name: &str, extra: &str) -> String {
    let text = std::fs::read_to_string(example(name)).unwrap();
    assert!(text.contains("[output]\n"), "{name} has no [output] table");
    let path = write(
        dir,
        &format!("{}-{name}", extra.len()),
        &text.replace("[output]\n", &format!("[output]\n{extra}\n")),
    );
    path.to_str().unwrap().to_string()
}

fn ok(cmd: &mut Command) {
    let o = cmd.output().unwrap();
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
}

/// The rows of a CSV file after its header, grouped by time (column 0), in file order.
fn rows_by_time(path: &Path) -> Vec<(String, Vec<String>)> {
    let text = std::fs::read_to_string(path).unwrap();
    let mut groups: Vec<(String, Vec<String>)> = Vec::new();
    for line in text.lines().skip(1) {
        let t = line.split(',').next().unwrap().to_string();
        match groups.last_mut() {
            Some((last, rows)) if *last == t => rows.push(line.to_string()),
            _ => groups.push((t, vec![line.to_string()])),
        }
    }
    groups
}

/// The groups of `full` at the samples a stride of `every` keeps: every k-th and the last.
fn strided<T: Clone>(full: &[T], every: usize) -> Vec<T> {
    let last = full.len() - 1;
    (0..full.len())
        .filter(|&k| k % every == 0 || k == last)
        .map(|k| full[k].clone())
        .collect()
}

#[test]
fn propagate_writes_every_kth_sample_and_the_last_byte_for_byte() {
    let dir = tempfile::tempdir().unwrap();
    let full = dir.path().join("full");
    let every7 = dir.path().join("every7");
    let plain = with_output_keys(dir.path(), "propagate_nominal.toml", "");
    let seventh = with_output_keys(dir.path(), "propagate_nominal.toml", "trajectory_every = 7");
    for (input, out) in [(&plain, &full), (&seventh, &every7)] {
        ok(bin().args(["propagate", input, "--out", out.to_str().unwrap(), "-q"]));
    }
    for file in ["states.csv", "chief.csv"] {
        let all = rows_by_time(&full.join(file));
        let kept = rows_by_time(&every7.join(file));
        // 10 orbits x 60 samples and the end: 601 samples, of which 0, 7, ..., 595 and 600.
        assert_eq!(all.len(), 601, "{file}");
        assert_eq!(kept.len(), 87, "{file}");
        assert_eq!(kept, strided(&all, 7), "{file}");
    }
}

#[test]
fn a_strided_run_writes_the_same_metrics_and_fewer_states() {
    let dir = tempfile::tempdir().unwrap();
    let text = std::fs::read_to_string(example("nominal.toml")).unwrap();
    let short = text
        .replace("orbits = 500.0", "orbits = 5.0")
        .replace("deputies = 500", "deputies = 40");
    assert_ne!(short, text);
    let plain = write(dir.path(), "plain.toml", &short);
    let strided_input = write(
        dir.path(),
        "strided.toml",
        &short.replace("[output]\n", "[output]\ntrajectory_every = 4\n"),
    );
    let (a, b) = (dir.path().join("a"), dir.path().join("b"));
    for (input, out) in [(&plain, &a), (&strided_input, &b)] {
        ok(bin().args([
            "run",
            input.to_str().unwrap(),
            "--out",
            out.to_str().unwrap(),
            "--keep-trajectories",
            "-q",
        ]));
    }
    for file in ["collision_fraction.csv", "drift.csv", "deputies.csv"] {
        assert_eq!(
            std::fs::read(a.join(file)).unwrap(),
            std::fs::read(b.join(file)).unwrap(),
            "{file}: the metrics must use every sample"
        );
    }
    let all = rows_by_time(&a.join("states.csv"));
    let kept = rows_by_time(&b.join("states.csv"));
    assert_eq!(all.len(), 301);
    assert_eq!(kept, strided(&all, 4));
}

#[test]
fn the_output_estimate_counts_only_the_kept_samples() {
    // The nominal run keeps 30,001 samples x 500 deputies (about 2.1 GB of states.csv), over
    // --max-output 1G; every 100th sample (301 of them, about 21 MB) fits, so the run starts.
    // Both are refused or accepted before anything runs: --max-output 1k for the second shows
    // the estimate is the strided one without running it.
    let dir = tempfile::tempdir().unwrap();
    let full = with_output_keys(dir.path(), "nominal.toml", "");
    let strided = with_output_keys(dir.path(), "nominal.toml", "trajectory_every = 100");
    let refuse = |input: &str, limit: &str| {
        let out = dir.path().join(format!("out-{limit}-{}", input.len()));
        let o = bin()
            .args(["run", input, "--out", out.to_str().unwrap()])
            .args(["--keep-trajectories", "--max-output", limit, "-q"])
            .output()
            .unwrap();
        assert_eq!(o.status.code(), Some(2), "{input} {limit}");
        assert!(!out.exists());
        String::from_utf8_lossy(&o.stderr).to_string()
    };
    let e = refuse(&full, "1G");
    assert!(
        e.contains("output.samples_per_orbit: makes the output about 2.1 GB"),
        "{e}"
    );
    let e = refuse(&strided, "1M");
    assert!(e.contains("makes the output about 2"), "{e}");
    let shown: f64 = e
        .split("makes the output about ")
        .nth(1)
        .and_then(|s| s.split(" MB").next())
        .and_then(|s| s.parse().ok())
        .unwrap_or_else(|| panic!("no MB estimate in {e}"));
    assert!((15.0..30.0).contains(&shown), "{e}");
}

#[test]
fn bad_strides_and_strides_in_other_commands_are_refused_by_name() {
    let dir = tempfile::tempdir().unwrap();
    for (name, command, extra, expected) in [
        (
            "propagate_nominal.toml",
            "propagate",
            "trajectory_every = 0",
            "output.trajectory_every: = 0 is out of range (allowed: 1 to 100000000)",
        ),
        (
            "nominal.toml",
            "run",
            "trajectory_every = -3",
            "output.trajectory_every",
        ),
        (
            "nominal.toml",
            "run",
            "trajectory_every = 2.5",
            "output.trajectory_every",
        ),
        (
            "tracking.toml",
            "track",
            "trajectory_every = 2",
            "output.trajectory_every",
        ),
        (
            "vadali_fig1.toml",
            "formation",
            "trajectory_every = 2",
            "output.trajectory_every",
        ),
    ] {
        let input = with_output_keys(dir.path(), name, extra);
        let out = dir.path().join(format!("out-{command}-{}", extra.len()));
        let o = bin()
            .args([command, &input, "--out", out.to_str().unwrap()])
            .output()
            .unwrap();
        let err = String::from_utf8_lossy(&o.stderr);
        assert_eq!(o.status.code(), Some(2), "{command} {extra}: {err}");
        assert!(err.contains(expected), "{command} {extra}: {err}");
        assert!(!out.exists(), "{command} {extra}");
    }
}
