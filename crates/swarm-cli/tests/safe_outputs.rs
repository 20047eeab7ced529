//! Crash-safe and safe outputs (issue 16, item 4): a second command into a folder in use is
//! refused at once; symlinks planted at output paths are replaced, never followed; a command
//! killed with SIGKILL leaves only complete files, with a manifest saying whether it finished.

use serde_json::Value;
use std::path::Path;
use std::process::{Child, Output};
use std::time::{Duration, Instant};

mod common;
use common::{bin, example, write};

fn nominal(orbits: f64, deputies: u32) -> String {
    std::fs::read_to_string(example("nominal.toml"))
        .unwrap()
        .replace("orbits = 500.0", &format!("orbits = {orbits:?}"))
        .replace("deputies = 500", &format!("deputies = {deputies}"))
}

fn spawn(args: &[&str]) -> Child {
    bin()
        .args(args)
        .stderr(std::process::Stdio::piped())
        .spawn()
        .unwrap()
}

/// Waits until `path` exists (or `child` ends); true if it appeared.
fn wait_for(path: &Path, child: &mut Child) -> bool {
    let deadline = Instant::now() + Duration::from_secs(60);
    while Instant::now() < deadline {
        if path.exists() {
            return true;
        }
        if child.try_wait().unwrap().is_some() {
            return path.exists();
        }
        std::thread::sleep(Duration::from_millis(2));
    }
    false
}

#[test]
fn a_second_command_into_a_folder_in_use_is_refused_at_once() {
    let dir = tempfile::tempdir().unwrap();
    // About a second of work, so the second command starts while the first runs.
    let input = write(dir.path(), "long.toml", &nominal(100.0, 2000));
    let i = input.to_str().unwrap();
    let out = dir.path().join("out");
    let o = out.to_str().unwrap();
    let mut first = spawn(&["run", i, "--out", o, "-q"]);
    assert!(wait_for(&out.join("manifest.json"), &mut first));
    let started = Instant::now();
    let second: Output = bin()
        .args(["run", i, "--out", o, "--force"])
        .output()
        .unwrap();
    let err = String::from_utf8_lossy(&second.stderr);
    assert_eq!(second.status.code(), Some(2), "{err}");
    assert!(err.contains("another swarmrs command is writing"), "{err}");
    assert!(
        started.elapsed() < Duration::from_secs(5),
        "not refused at once"
    );
    let status = first.wait().unwrap();
    assert!(status.success());
    // The first run's folder is whole: its manifest says completed, its outputs are there.
    let m: Value =
        serde_json::from_str(&std::fs::read_to_string(out.join("manifest.json")).unwrap()).unwrap();
    assert_eq!(m["status"], "completed");
    assert!(out.join("summary.json").exists());
    // And once it has ended, the folder can be used again.
    assert!(bin()
        .args(["run", i, "--out", o, "--force", "-q"])
        .status()
        .unwrap()
        .success());
}

/// Plants a symlink at every output name (and its `.partial`) of `out` pointing at a file of
/// `victims`, and at the sweep's point folders pointing at a folder of `victims`.
#[cfg(unix)]
fn plant_symlinks(out: &Path, victims: &Path) {
    use std::os::unix::fs::symlink;
    std::fs::create_dir_all(victims.join("folder")).unwrap();
    std::fs::write(victims.join("folder/point.json"), "victim").unwrap();
    for name in swarm_results::folder::KNOWN_NAMES {
        for n in [name.to_string(), format!("{name}.partial")] {
            let victim = victims.join(format!("{n}.victim"));
            std::fs::write(&victim, "victim").unwrap();
            let link = out.join(&n);
            if std::fs::symlink_metadata(&link).is_ok() {
                std::fs::remove_file(&link).unwrap();
            }
            symlink(&victim, &link).unwrap();
        }
    }
    for n in [".point_0001.tmp", "point_0001"] {
        let link = out.join(n);
        if std::fs::symlink_metadata(&link).is_ok() {
            if std::fs::symlink_metadata(&link).unwrap().is_dir() {
                std::fs::remove_dir_all(&link).unwrap();
            } else {
                std::fs::remove_file(&link).unwrap();
            }
        }
        symlink(victims.join("folder"), &link).unwrap();
    }
}

/// Every file under `victims` still holds "victim", and no other file appeared there.
fn victims_untouched(victims: &Path, count: usize) {
    let mut seen = 0;
    let mut stack = vec![victims.to_path_buf()];
    while let Some(d) = stack.pop() {
        for e in std::fs::read_dir(&d).unwrap() {
            let p = e.unwrap().path();
            if p.is_dir() {
                stack.push(p);
            } else {
                assert_eq!(std::fs::read_to_string(&p).unwrap(), "victim", "{p:?}");
                seen += 1;
            }
        }
    }
    assert_eq!(seen, count, "files appeared outside --out");
}

#[cfg(unix)]
#[test]
fn symlinks_planted_at_every_output_path_are_never_followed() {
    let dir = tempfile::tempdir().unwrap();
    let victims = dir.path().join("victims");
    std::fs::create_dir(&victims).unwrap();
    let n_victims = 2 * swarm_results::folder::KNOWN_NAMES.len() + 1;

    // A run with every output (a folder of symlinks at swarmrs names is cleared by --force,
    // the links themselves removed).
    let input = write(dir.path(), "run.toml", &nominal(2.0, 20));
    let out = dir.path().join("run");
    std::fs::create_dir(&out).unwrap();
    plant_symlinks(&out, &victims);
    let o = bin()
        .args(["run", input.to_str().unwrap(), "--out"])
        .arg(&out)
        .args(["--force", "--keep-trajectories", "-q"])
        .output()
        .unwrap();
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    victims_untouched(&victims, n_victims);
    for name in [
        "summary.json",
        "states.csv",
        "deployment.csv",
        "manifest.json",
    ] {
        assert!(std::fs::symlink_metadata(out.join(name)).unwrap().is_file());
    }

    // A sweep resumed into a folder whose names were replaced by symlinks after its first
    // attempt (a resume clears nothing it did not write).
    let sweep = write(
        dir.path(),
        "sweep.toml",
        &(nominal(1.0, 10) + "[sweep]\n\"swarm.seed\" = [1, 2, 3]\n"),
    );
    let out = dir.path().join("sweep");
    let args = |extra: &str| {
        let mut v = vec![
            "sweep".to_string(),
            sweep.to_str().unwrap().to_string(),
            "--out".into(),
            out.to_str().unwrap().to_string(),
            "-q".into(),
        ];
        if !extra.is_empty() {
            v.push(extra.into());
        }
        v
    };
    assert!(bin().args(args("")).status().unwrap().success());
    // Keep the finished folder's manifest and input (a resume needs them), replace the rest.
    let manifest = std::fs::read(out.join("manifest.json")).unwrap();
    let input_copy = std::fs::read(out.join("input.toml")).unwrap();
    std::fs::remove_dir_all(out.join("point_0001")).unwrap();
    plant_symlinks(&out, &victims);
    for (name, bytes) in [("manifest.json", &manifest), ("input.toml", &input_copy)] {
        std::fs::remove_file(out.join(name)).unwrap();
        std::fs::write(out.join(name), bytes).unwrap();
    }
    let o = bin().args(args("--resume")).output().unwrap();
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    victims_untouched(&victims, n_victims);
    // Point 1, whose name was a symlink, was run again into a real folder; the table is whole.
    assert!(swarm_results::point::is_real_dir(&out.join("point_0001")));
    let table = std::fs::read_to_string(out.join("sweep.csv")).unwrap();
    assert_eq!(table.lines().count(), 4, "{table}");
}

/// The outputs of `out` are complete files or marked unfinished: with no manifest, only the
/// lock and `.partial` files; with a manifest saying `completed`, no `.partial` file and every
/// output it lists complete; else (`running`) the manifest says the command did not finish.
fn complete_or_marked_unfinished(out: &Path, context: &str) -> String {
    if !out.exists() {
        return "none".into();
    }
    let names: Vec<String> = std::fs::read_dir(out)
        .unwrap()
        .map(|e| e.unwrap().file_name().to_string_lossy().into_owned())
        .collect();
    let manifest = out.join("manifest.json");
    if !manifest.exists() {
        for n in &names {
            assert!(
                n == ".swarmrs.lock" || n.ends_with(".partial"),
                "{context}: {n} without a manifest"
            );
        }
        return "no manifest".into();
    }
    let m: Value = serde_json::from_str(&std::fs::read_to_string(&manifest).unwrap())
        .unwrap_or_else(|e| panic!("{context}: manifest.json not whole: {e}"));
    let status = m["status"].as_str().unwrap().to_string();
    if status == "completed" {
        assert!(
            !names.iter().any(|n| n.ends_with(".partial")),
            "{context}: completed with a partial file: {names:?}"
        );
        for (name, state) in m["outputs"].as_object().unwrap() {
            assert_eq!(state, "complete", "{context}: {name}");
            assert!(out.join(name).exists(), "{context}: {name} listed, missing");
        }
    } else {
        assert_eq!(status, "running", "{context}");
    }
    // Every file not named .partial parses as what it claims to be.
    for n in &names {
        let p = out.join(n);
        if n.ends_with(".json") {
            let text = std::fs::read_to_string(&p).unwrap();
            serde_json::from_str::<Value>(&text)
                .unwrap_or_else(|e| panic!("{context}: {n} not whole: {e}"));
        } else if n.ends_with(".csv") {
            let text = std::fs::read_to_string(&p).unwrap();
            assert!(text.ends_with('\n'), "{context}: {n} cut short");
            let width = text.lines().next().unwrap().split(',').count();
            for line in text.lines() {
                assert_eq!(line.split(',').count(), width, "{context}: {n}: {line}");
            }
        }
    }
    status
}

/// Splitmix-style generator for the kill times (seed shown in failures).
struct Rng(u64);

impl Rng {
    fn below(&mut self, n: u64) -> u64 {
        self.0 = self.0.wrapping_add(0x9e37_79b9_7f4a_7c15);
        let mut z = self.0;
        z = (z ^ (z >> 30)).wrapping_mul(0xbf58_476d_1ce4_e5b9);
        z = (z ^ (z >> 27)).wrapping_mul(0x94d0_49bb_1331_11eb);
        (z ^ (z >> 31)) % n.max(1)
    }
}

#[test]
fn run_and_formation_killed_at_random_moments_leave_complete_files_or_say_so() {
    const SEED: u64 = 0x16_5a_fe;
    let dir = tempfile::tempdir().unwrap();
    let run_input = write(dir.path(), "run.toml", &nominal(30.0, 300));
    let formation_text = std::fs::read_to_string(example("vadali_i49_balanced.toml"))
        .unwrap()
        .replace("orbits = 1500.0", "orbits = 100.0");
    assert!(formation_text.contains("orbits = 100.0"));
    let formation_input = write(dir.path(), "formation.toml", &formation_text);
    let mut rng = Rng(SEED);
    for (command, input, extra) in [
        ("run", &run_input, vec!["--keep-trajectories"]),
        ("formation", &formation_input, vec![]),
    ] {
        let out = dir.path().join(format!("{command}_out"));
        let args = |out: &Path| {
            let mut v: Vec<String> = vec![
                command.into(),
                input.to_str().unwrap().into(),
                "--out".into(),
                out.to_str().unwrap().into(),
                "--force".into(),
                "-q".into(),
            ];
            v.extend(extra.iter().map(|s| s.to_string()));
            v
        };
        // The whole command's duration, uninterrupted.
        let t0 = Instant::now();
        assert!(bin().args(args(&out)).status().unwrap().success());
        let whole = t0.elapsed();
        let mut statuses = Vec::new();
        for attempt in 0..8 {
            let mut child = bin().args(args(&out)).spawn().unwrap();
            let wait = Duration::from_micros(rng.below(whole.as_micros() as u64 + 1));
            std::thread::sleep(wait);
            let _ = child.kill(); // SIGKILL; a no-op if it has ended
            let _ = child.wait();
            let context = format!("seed {SEED:#x} {command} attempt {attempt} at {wait:?}");
            statuses.push(complete_or_marked_unfinished(&out, &context));
        }
        // A killed command's folder can be used again at once (the kernel dropped the lock).
        assert!(bin().args(args(&out)).status().unwrap().success());
        assert_eq!(complete_or_marked_unfinished(&out, command), "completed");
        assert!(
            statuses.iter().any(|s| s != "completed"),
            "seed {SEED:#x} {command}: no kill landed before the end: {statuses:?}"
        );
    }
}
