//! Resource limits up front (issue 16): a run whose memory estimate does not fit is refused
//! before anything is written, naming the key and the estimate; one that fits runs within it.

use std::path::Path;
use std::process::{Command, Output};

mod common;
use common::example;

/// The nominal scenario with `deputies` deputies at sigma 5 km for `orbits` orbits.
fn swarm(dir: &Path, deputies: usize, orbits: f64) -> std::path::PathBuf {
    let text = std::fs::read_to_string(example("nominal.toml"))
        .unwrap()
        .replace("deputies = 500", &format!("deputies = {deputies}"))
        .replace("sigma_m = 500.0", "sigma_m = 5000.0")
        .replace("orbits = 500.0", &format!("orbits = {orbits}"));
    let path = dir.join(format!("swarm_{deputies}.toml"));
    std::fs::write(&path, text).unwrap();
    path
}

/// `swarm-cli ARGS` under an address-space limit of `limit_kb` (`ulimit -v`), through `sh`.
fn under_ulimit_v(limit_kb: u64, args: &[&str]) -> Output {
    let bin = env!("CARGO_BIN_EXE_swarm-cli");
    Command::new("sh")
        .arg("-c")
        .arg(format!("ulimit -v {limit_kb} && exec \"$0\" \"$@\""))
        .arg(bin)
        .args(args)
        .output()
        .unwrap()
}

fn refused_naming(o: &Output, key: &str, out: &Path) -> String {
    let err = String::from_utf8_lossy(&o.stderr).into_owned();
    assert_eq!(o.status.code(), Some(2), "{err}");
    assert_eq!(err.trim_end().lines().count(), 1, "{err}");
    assert!(err.contains(key) && err.contains("of memory"), "{err}");
    assert!(!out.exists(), "the output folder was created: {err}");
    err
}

#[test]
fn ten_million_deputies_under_an_8_gb_limit_are_refused_not_aborted() {
    // The case of the issue: 10^7 deputies for 0.001 orbits aborted in an allocation under
    // an 8 GB address-space limit. The estimate is about 31 GB.
    let dir = tempfile::tempdir().unwrap();
    let input = swarm(dir.path(), 10_000_000, 0.001);
    let out = dir.path().join("out");
    let o = under_ulimit_v(
        8_000_000,
        &[
            "run",
            input.to_str().unwrap(),
            "--out",
            out.to_str().unwrap(),
        ],
    );
    let err = refused_naming(&o, "swarm.deputies", &out);
    assert!(
        err.contains("10000000 deputies") && err.contains("ulimit -v"),
        "{err}"
    );
}

#[test]
fn a_run_under_an_address_space_limit_it_fits_completes() {
    // 10^5 deputies: estimated 391 MB (measured peak RSS 298 MB over a whole orbit). Under a
    // 1.5 GB address-space limit the check lets it run, and it must complete: the slack the
    // check keeps for thread stacks and allocator arenas is enough.
    let dir = tempfile::tempdir().unwrap();
    let input = swarm(dir.path(), 100_000, 0.05);
    let out = dir.path().join("out");
    let o = under_ulimit_v(
        1_500_000,
        &[
            "run",
            input.to_str().unwrap(),
            "--out",
            out.to_str().unwrap(),
            "-q",
        ],
    );
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    assert!(out.join("summary.json").exists());
    // A million deputies (estimated 3.1 GB, measured 2.45 GB) under 3 GB: refused.
    let input = swarm(dir.path(), 1_000_000, 0.05);
    let out = dir.path().join("out_million");
    let o = under_ulimit_v(
        3_000_000,
        &[
            "run",
            input.to_str().unwrap(),
            "--out",
            out.to_str().unwrap(),
        ],
    );
    refused_naming(&o, "swarm.deputies", &out);
}

#[test]
fn max_memory_overrides_the_machine_for_run_propagate_and_sweep() {
    let dir = tempfile::tempdir().unwrap();
    let input = swarm(dir.path(), 100_000, 0.01);
    let i = input.to_str().unwrap();
    let out = dir.path().join("out");
    let o = out.to_str().unwrap();
    let run = |extra: &[&str]| {
        common::bin()
            .args(["run", i, "--out", o, "-q"])
            .args(extra)
            .output()
            .unwrap()
    };
    let refused = run(&["--max-memory", "200M"]);
    let err = refused_naming(&refused, "swarm.deputies", &out);
    assert!(err.contains("--max-memory"), "{err}");
    assert!(run(&["--max-memory", "1G"]).status.success());
    let bad = run(&["--max-memory", "lots"]);
    assert_eq!(bad.status.code(), Some(2));
    assert!(String::from_utf8_lossy(&bad.stderr).contains("--max-memory"));

    // propagate names its [[deputy]] tables.
    let p = common::bin()
        .args([
            "propagate",
            example("propagate_nominal.toml").to_str().unwrap(),
            "--out",
            dir.path().join("p").to_str().unwrap(),
            "--max-memory",
            "1M",
        ])
        .output()
        .unwrap();
    let err = refused_naming(&p, "deputy", &dir.path().join("p"));
    assert!(err.contains("deputy: with 3 deputies"), "{err}");

    // A sweep counts its largest point once per job.
    let text = std::fs::read_to_string(&input).unwrap() + "[sweep]\n\"swarm.seed\" = [1, 2]\n";
    let sweep = dir.path().join("sweep.toml");
    std::fs::write(&sweep, text).unwrap();
    let s = |jobs: &str| {
        common::bin()
            .args([
                "sweep",
                sweep.to_str().unwrap(),
                "--out",
                dir.path().join("s").to_str().unwrap(),
                "-q",
                "--max-memory",
                "600M",
                "--jobs",
                jobs,
            ])
            .output()
            .unwrap()
    };
    refused_naming(&s("2"), "swarm.deputies", &dir.path().join("s"));
    let one = s("1");
    assert!(
        one.status.success(),
        "{}",
        String::from_utf8_lossy(&one.stderr)
    );
}

/// The peak resident memory [kB] of `swarm-cli ARGS` (VmHWM, read until the process ends).
/// `track` checks its memory (the chief of every truth model over the whole run, the unclosed
/// J2 references and the flights' history) and its output (history.csv) before it writes
/// anything, as the other commands do; it had no check.
#[test]
fn track_refuses_a_run_that_cannot_fit_before_writing_anything() {
    let dir = tempfile::tempdir().unwrap();
    let text = std::fs::read_to_string(example("tracking.toml")).unwrap();
    let long = dir.path().join("long.toml");
    std::fs::write(
        &long,
        text.replacen("orbits = 20.0", "orbits = 100000.0", 1),
    )
    .unwrap();
    let track = |input: &Path, out: &str, extra: &[&str]| {
        common::bin()
            .args(["track", input.to_str().unwrap(), "--out"])
            .arg(dir.path().join(out))
            .args(["-q"])
            .args(extra)
            .output()
            .unwrap()
    };
    // 10^5 orbits: about 4 GB of chiefs, 3 GB of references and 5.4 GB of history.
    let o = track(&long, "m", &["--max-memory", "1G"]);
    let err = refused_naming(&o, "reference.positions_m", &dir.path().join("m"));
    assert!(
        err.contains("--max-memory") && err.contains("chief"),
        "{err}"
    );
    let o = track(&long, "o", &["--max-output", "100M"]);
    let err = String::from_utf8_lossy(&o.stderr);
    assert_eq!(o.status.code(), Some(2), "{err}");
    assert!(
        err.contains("output.orbits") && err.contains("--max-output"),
        "{err}"
    );
    assert!(!dir.path().join("o").exists(), "{err}");
    // The shipped example fits both.
    let ok = track(&example("tracking.toml"), "ok", &["--max-memory", "200M"]);
    assert!(
        ok.status.success(),
        "{}",
        String::from_utf8_lossy(&ok.stderr)
    );
}

fn peak_rss_kb(args: &[&str]) -> u64 {
    let mut child = common::bin().args(args).spawn().unwrap();
    let status = format!("/proc/{}/status", child.id());
    let mut peak = 0;
    while child.try_wait().unwrap().is_none() {
        if let Ok(text) = std::fs::read_to_string(&status) {
            if let Some(kb) = text
                .lines()
                .find_map(|l| l.strip_prefix("VmHWM:"))
                .and_then(|v| v.trim().trim_end_matches("kB").trim().parse::<u64>().ok())
            {
                peak = peak.max(kb);
            }
        }
        std::thread::sleep(std::time::Duration::from_millis(2));
    }
    assert!(child.wait().unwrap().success(), "{args:?}");
    peak
}

/// A formation writes its samples as they are made: ten times the orbits (30,000 against
/// 300,000 samples of states.csv) take the same memory. Measured: 8.0 and 8.2 MB; before,
/// every sample was kept until the end (3.2 GB for one deputy over 10^5 orbits).
#[test]
fn a_formation_runs_in_memory_that_does_not_grow_with_its_length() {
    let dir = tempfile::tempdir().unwrap();
    let text = std::fs::read_to_string(example("vadali_fig1.toml")).unwrap();
    assert!(text.contains("orbits = 15.0") && text.contains("states = true"));
    let mut peaks = Vec::new();
    for orbits in [300.0, 3000.0] {
        let input = dir.path().join(format!("f{orbits}.toml"));
        std::fs::write(
            &input,
            text.replace("orbits = 15.0", &format!("orbits = {orbits:?}")),
        )
        .unwrap();
        let out = dir.path().join(format!("out{orbits}"));
        let (i, o) = (input.to_str().unwrap(), out.to_str().unwrap());
        peaks.push(peak_rss_kb(&["formation", i, "--out", o, "-q"]));
        assert!(out.join("states.csv").exists());
    }
    // Kept samples would add about 90 MB for the 270,000 more (four small vectors each).
    assert!(
        peaks[1] < peaks[0] + 4_000,
        "peak RSS {peaks:?} kB: grows with the run"
    );
    eprintln!("peak RSS of 300 and 3000 orbits: {peaks:?} kB");
}

/// `run` and `propagate` take memory that does not grow with the number of samples: the sample
/// times are computed when asked for (not kept, 8 B a sample before) and `run` writes its
/// curves as it measures them (CF and drift, about 40 B a sample kept until the end before).
/// Ten times the samples (10^5 against 10^6, two deputies, 1000 per orbit) take the same
/// memory. Measured: `run` 21 MB at 10^6 samples, against 97 MB before.
#[test]
fn run_and_propagate_take_memory_that_does_not_grow_with_the_samples() {
    let dir = tempfile::tempdir().unwrap();
    let nominal = std::fs::read_to_string(example("nominal.toml")).unwrap();
    let propagate = std::fs::read_to_string(example("propagate_nominal.toml")).unwrap();
    let mut peaks = Vec::new();
    for orbits in [100.0, 1000.0] {
        let run = nominal
            .replacen("orbits = 500.0", &format!("orbits = {orbits:?}"), 1)
            .replacen("samples_per_orbit = 60", "samples_per_orbit = 1000", 1)
            .replacen("deputies = 500", "deputies = 2", 1);
        // Every 1000th sample kept: the files stay small, the samples are all computed.
        let prop = propagate.replacen(
            "orbits = 10.0\nsamples_per_orbit = 60",
            &format!("orbits = {orbits:?}\nsamples_per_orbit = 1000\ntrajectory_every = 1000"),
            1,
        );
        assert!(run != nominal && prop != propagate);
        for (command, text) in [("run", run), ("propagate", prop)] {
            let input = dir.path().join(format!("{command}{orbits}.toml"));
            std::fs::write(&input, text).unwrap();
            let out = dir.path().join(format!("{command}{orbits}"));
            let (i, o) = (input.to_str().unwrap(), out.to_str().unwrap());
            peaks.push(peak_rss_kb(&[command, i, "--out", o, "-q"]));
            assert!(out.join("summary.json").exists() || out.join("report.json").exists());
        }
    }
    // Kept per sample, the 900,000 more would add about 43 MB to `run`, 7 MB to `propagate`.
    for (k, command) in ["run", "propagate"].iter().enumerate() {
        let (small, large) = (peaks[k], peaks[k + 2]);
        assert!(
            large < small + 4_000,
            "{command}: peak RSS {small} and {large} kB: grows with the samples"
        );
    }
    eprintln!("peak RSS of run, propagate at 10^5 and 10^6 samples: {peaks:?} kB");
}

/// Threads the system will not give are an input error naming RAYON_NUM_THREADS, before
/// anything is written, for every command: not a panic in rayon (it was exit 101). 1000
/// threads need 2 GB of stacks alone, over the 1 GB address-space limit, so they are refused
/// before any starts: starting them raced the C library, which aborts the process when a
/// thread that did start finds no memory for its own bookkeeping (it did so on CI).
#[test]
fn threads_that_cannot_be_started_are_an_error_not_a_panic() {
    let dir = tempfile::tempdir().unwrap();
    for (command, input) in [
        ("run", "nominal.toml"),
        ("propagate", "propagate_nominal.toml"),
        ("sweep", "altitude.toml"),
        ("formation", "vadali_fig1.toml"),
        ("track", "tracking.toml"),
    ] {
        let out = dir.path().join(command);
        let o = Command::new("sh")
            .arg("-c")
            .arg("ulimit -v 1000000 && exec \"$0\" \"$@\"")
            .arg(env!("CARGO_BIN_EXE_swarm-cli"))
            .args([command, example(input).to_str().unwrap()])
            .args(["--out", out.to_str().unwrap()])
            .env("RAYON_NUM_THREADS", "1000")
            .output()
            .unwrap();
        let err = String::from_utf8_lossy(&o.stderr);
        assert_eq!(o.status.code(), Some(2), "{command}: {err}");
        assert!(
            err.contains("cannot start the engine's threads (RAYON_NUM_THREADS = 1000)"),
            "{command}: {err}"
        );
        assert!(
            err.contains("1000 thread stacks need about 2.1 GB"),
            "{command}: {err}"
        );
        assert!(!err.contains("panicked"), "{command}: {err}");
        assert!(!out.exists(), "{command}: wrote {}", out.display());
    }
}

/// Output that cannot fit is refused before anything is written, naming the key and the
/// estimate: against `--max-output` here (the default limit is the disk's free space), for
/// run, propagate and sweep; and the estimate is within 20 % of the files written.
#[test]
fn output_over_max_output_is_refused_up_front_and_the_estimate_is_close() {
    let dir = tempfile::tempdir().unwrap();
    let out = dir.path().join("out");
    let o = out.to_str().unwrap();
    let nominal = example("nominal.toml");
    let n = nominal.to_str().unwrap();
    // 30,001 samples x 500 deputies of states.csv: about 2.1 GB.
    let refused = common::bin()
        .args([
            "run",
            n,
            "--out",
            o,
            "--keep-trajectories",
            "--max-output",
            "1G",
        ])
        .output()
        .unwrap();
    let err = String::from_utf8_lossy(&refused.stderr);
    assert_eq!(refused.status.code(), Some(2), "{err}");
    assert!(
        err.contains("output.samples_per_orbit: makes the output about 2.1 GB"),
        "{err}"
    );
    assert!(err.contains("--max-output"), "{err}");
    assert!(!out.exists());
    let sweep = example("altitude.toml");
    let refused = common::bin()
        .args(["sweep", sweep.to_str().unwrap(), "--out", o])
        .args(["--keep-trajectories", "--max-output", "1G"])
        .output()
        .unwrap();
    assert_eq!(refused.status.code(), Some(2));
    assert!(!out.exists());

    // propagate: refused under 100 kB; written under the default limit, then compared.
    let p = example("propagate_nominal.toml");
    let p = p.to_str().unwrap();
    let refused = common::bin()
        .args(["propagate", p, "--out", o, "--max-output", "100K"])
        .output()
        .unwrap();
    let err = String::from_utf8_lossy(&refused.stderr);
    assert_eq!(refused.status.code(), Some(2), "{err}");
    let kb: f64 = err
        .split("makes the output about ")
        .nth(1)
        .and_then(|s| s.split(" kB").next())
        .and_then(|s| s.parse().ok())
        .unwrap_or_else(|| panic!("{err}"));
    assert!(common::bin()
        .args(["propagate", p, "--out", o, "-q"])
        .status()
        .unwrap()
        .success());
    let written: u64 = ["states.csv", "chief.csv"]
        .iter()
        .map(|f| std::fs::metadata(out.join(f)).unwrap().len())
        .sum();
    let ratio = kb * 1e3 / written as f64;
    assert!(
        (0.8..1.2).contains(&ratio),
        "estimate {kb} kB, written {written} B"
    );
}
