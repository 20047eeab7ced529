//! Result folders (issue 12): `--out` that holds files is refused unless `--force` or
//! `--resume`; every command writes a valid manifest.json; sweeps keep file order, record a
//! failed point and go on (exit 5), report the re-burns, zip and replicate, run side by side
//! with the same numbers, and resume after SIGKILL without losing or redoing a point.

use serde_json::Value;
use std::path::{Path, PathBuf};
use std::process::Output;
use std::time::{Duration, Instant};

mod common;
use common::{bin, example, write};

fn cli(args: &[&str]) -> Output {
    bin().args(args).output().unwrap()
}

fn stderr(o: &Output) -> String {
    String::from_utf8_lossy(&o.stderr).into_owned()
}

/// A nominal run shortened to `orbits` orbits and `deputies` deputies.
fn nominal(orbits: f64, deputies: u32) -> String {
    std::fs::read_to_string(example("nominal.toml"))
        .unwrap()
        .replace("orbits = 500.0", &format!("orbits = {orbits:?}"))
        .replace("deputies = 500", &format!("deputies = {deputies}"))
}

/// A small multi-burn sweep: base 20 deputies, 3 orbits, drag; keys in a non-alphabetical file
/// order; a list value; one point that re-enters (chief at 90 km).
const SWEEP: &str = r#"
[chief]
altitude_km = 500.0
inclination_deg = 45.0
true_anomaly_deg = 45.0
[dynamics]
model = "j2_drag"
[output]
orbits = 3.0
samples_per_orbit = 20
[swarm]
deputies = 20
seed = 1
[guidance]
law = "j2_energy_matching"
[maneuvers]
theta_deg = [0.0]
[sweep]
"maneuvers.theta_deg" = [[0.0], [0.0, 180.0]]
"chief.altitude_km" = [500.0, 90.0]
"#;

fn csv_rows(path: &Path) -> (Vec<String>, Vec<Vec<String>>) {
    let mut r = csv::Reader::from_path(path).unwrap();
    let header = r.headers().unwrap().iter().map(String::from).collect();
    let rows = r
        .records()
        .map(|x| x.unwrap().iter().map(String::from).collect())
        .collect();
    (header, rows)
}

fn manifest(dir: &Path) -> Value {
    serde_json::from_str(&std::fs::read_to_string(dir.join("manifest.json")).unwrap()).unwrap()
}

/// The checks every command's manifest must pass.
fn check_manifest(dir: &Path, command: &str, input: &Path, status: &str) {
    let m = manifest(dir);
    assert_eq!(m["schema"], 1);
    assert_eq!(m["tool"], "swarmrs");
    assert_eq!(m["version"], env!("CARGO_PKG_VERSION"));
    let commit = m["git_commit"].as_str().unwrap();
    assert!(
        commit == "unknown"
            || (commit.len() == 40 && commit.chars().all(|c| c.is_ascii_hexdigit())),
        "{commit}"
    );
    assert_eq!(m["command"], command);
    let argv: Vec<&str> = m["argv"]
        .as_array()
        .unwrap()
        .iter()
        .map(|a| a.as_str().unwrap())
        .collect();
    assert_eq!(argv[1], command);
    assert!(argv.contains(&input.to_str().unwrap()), "{argv:?}");
    assert_eq!(m["input_path"], input.to_str().unwrap());
    // The input copied byte for byte.
    assert_eq!(
        std::fs::read(dir.join(m["input_copy"].as_str().unwrap())).unwrap(),
        std::fs::read(input).unwrap()
    );
    assert!(m["resolved"].is_object());
    assert!(!m["host"].as_str().unwrap().is_empty());
    assert!(m["threads"].as_u64().unwrap() >= 1);
    assert!(m["jobs"].as_u64().unwrap() >= 1);
    let (t0, t1) = (
        m["started_utc"].as_str().unwrap(),
        m["finished_utc"].as_str().unwrap(),
    );
    // ISO 8601 UTC, so text order is time order.
    assert!(
        t0.ends_with('Z') && t1.ends_with('Z') && t0 <= t1,
        "{t0} {t1}"
    );
    assert_eq!(m["status"], status);
    let outputs = m["outputs"].as_object().unwrap();
    assert!(!outputs.is_empty());
    for (name, s) in outputs {
        assert_eq!(s, "complete", "{name}");
        assert!(dir.join(name).is_file(), "{name} listed but absent");
    }
}

#[test]
fn every_command_writes_a_valid_manifest() {
    let dir = tempfile::tempdir().unwrap();
    let d = dir.path();
    let run_toml = write(d, "run.toml", &nominal(2.0, 20));
    let track_toml = write(
        d,
        "track.toml",
        &std::fs::read_to_string(example("tracking.toml"))
            .unwrap()
            .replace("orbits = 20.0", "orbits = 2.0"),
    );
    let formation_toml = write(
        d,
        "formation.toml",
        &std::fs::read_to_string(example("vadali_fig1.toml"))
            .unwrap()
            .replace("orbits = 15.0", "orbits = 1.0"),
    );
    let sweep_toml = write(
        d,
        "sweep.toml",
        &(nominal(2.0, 20) + "\n[sweep]\n\"swarm.seed\" = [1, 2]\n"),
    );
    let cases: [(&str, PathBuf); 5] = [
        ("run", run_toml),
        ("propagate", example("propagate_nominal.toml")),
        ("track", track_toml),
        ("formation", formation_toml),
        ("sweep", sweep_toml),
    ];
    for (command, input) in &cases {
        let out = d.join(format!("out_{command}"));
        let o = cli(&[
            command,
            input.to_str().unwrap(),
            "--out",
            out.to_str().unwrap(),
            "-q",
        ]);
        assert!(o.status.success(), "{command}: {}", stderr(&o));
        check_manifest(&out, command, input, "completed");
    }
    let m = manifest(&d.join("out_sweep"));
    assert_eq!(m["points"]["total"], 2);
    assert_eq!(m["points"]["completed"], serde_json::json!([0, 1]));
}

#[test]
fn a_used_out_folder_is_refused_and_force_clears_it() {
    let dir = tempfile::tempdir().unwrap();
    let d = dir.path();
    let big = write(d, "big.toml", &nominal(1.0, 100));
    let small = write(d, "small.toml", &nominal(1.0, 20));
    let out = d.join("o");
    let o_str = out.to_str().unwrap();
    let o = cli(&[
        "run",
        big.to_str().unwrap(),
        "--out",
        o_str,
        "--keep-trajectories",
        "-q",
    ]);
    assert!(o.status.success(), "{}", stderr(&o));
    assert!(out.join("states.csv").exists() && out.join("deployment.csv").exists());
    let before = std::fs::read(out.join("summary.json")).unwrap();

    // Reusing it: refused with exit 2, naming --force; nothing touched.
    let o = cli(&["run", small.to_str().unwrap(), "--out", o_str, "-q"]);
    assert_eq!(o.status.code(), Some(2));
    assert!(stderr(&o).contains("--force"), "{}", stderr(&o));
    assert_eq!(std::fs::read(out.join("summary.json")).unwrap(), before);

    // --force clears it first: no file of the 100-deputy run is left beside the new one.
    let o = cli(&[
        "run",
        small.to_str().unwrap(),
        "--out",
        o_str,
        "--force",
        "-q",
    ]);
    assert!(o.status.success(), "{}", stderr(&o));
    assert!(!out.join("states.csv").exists() && !out.join("deployment.csv").exists());
    let s: Value =
        serde_json::from_str(&std::fs::read_to_string(out.join("summary.json")).unwrap()).unwrap();
    assert_eq!(s["n_deputies"], 20);
    check_manifest(&out, "run", &small, "completed");

    // A smaller sweep after a bigger one leaves no old point folder.
    let sweep3 = write(
        d,
        "s3.toml",
        &(nominal(1.0, 10) + "[sweep]\n\"swarm.seed\" = [1, 2, 3]\n"),
    );
    let sweep1 = write(
        d,
        "s1.toml",
        &(nominal(1.0, 10) + "[sweep]\n\"swarm.seed\" = [1]\n"),
    );
    let so = d.join("so");
    let so_str = so.to_str().unwrap();
    assert!(
        cli(&["sweep", sweep3.to_str().unwrap(), "--out", so_str, "-q"])
            .status
            .success()
    );
    assert_eq!(
        cli(&["sweep", sweep1.to_str().unwrap(), "--out", so_str, "-q"])
            .status
            .code(),
        Some(2)
    );
    assert!(cli(&[
        "sweep",
        sweep1.to_str().unwrap(),
        "--out",
        so_str,
        "--force",
        "-q"
    ])
    .status
    .success());
    assert!(so.join("point_0000").exists() && !so.join("point_0001").exists());

    // A folder that is not a swarmrs result folder is never cleared.
    let foreign = d.join("foreign");
    std::fs::create_dir(&foreign).unwrap();
    std::fs::write(foreign.join("thesis.tex"), "keep me").unwrap();
    let o = cli(&[
        "run",
        small.to_str().unwrap(),
        "--out",
        foreign.to_str().unwrap(),
        "--force",
        "-q",
    ]);
    assert_eq!(o.status.code(), Some(2), "{}", stderr(&o));
    assert_eq!(
        std::fs::read_to_string(foreign.join("thesis.tex")).unwrap(),
        "keep me"
    );
}

#[test]
fn a_failing_point_is_recorded_and_the_grid_goes_on() {
    let dir = tempfile::tempdir().unwrap();
    let input = write(dir.path(), "s.toml", SWEEP);
    let out = dir.path().join("o");
    let o = cli(&[
        "sweep",
        input.to_str().unwrap(),
        "--out",
        out.to_str().unwrap(),
        "-q",
    ]);
    // Exit 5: the grid ran, some points failed.
    assert_eq!(o.status.code(), Some(5), "{}", stderr(&o));
    assert!(
        stderr(&o).contains("2 of 4 sweep points failed"),
        "{}",
        stderr(&o)
    );
    let (header, rows) = csv_rows(&out.join("sweep.csv"));
    // Keys in file order (not alphabetical), after point and status.
    assert_eq!(
        header,
        [
            "point",
            "status",
            "maneuvers.theta_deg",
            "chief.altitude_km",
            "drift_rate_m_per_orbit",
            "collision_fraction_final",
            "initial_delta_v_m_s",
            "total_delta_v_m_s",
            "reburns",
            "min_pair_distance_m",
            "wall_time_s",
            "error"
        ]
    );
    let col = |name: &str| header.iter().position(|h| h == name).unwrap();
    assert_eq!(rows.len(), 4);
    // The first key varies slowest; list values are one quoted field.
    assert_eq!(rows[0][col("maneuvers.theta_deg")], "[0.0]");
    assert_eq!(rows[2][col("maneuvers.theta_deg")], "[0.0, 180.0]");
    assert_eq!(rows[1][col("chief.altitude_km")], "90.0");
    for (i, r) in rows.iter().enumerate() {
        assert_eq!(r[col("point")], i.to_string());
        let failing = r[col("chief.altitude_km")] == "90.0";
        if failing {
            assert_eq!(r[col("status")], "failed: below_surface");
            assert!(
                r[col("error")].contains("below the surface"),
                "{}",
                r[col("error")]
            );
            // No NaN: an undefined metric is an empty cell.
            assert_eq!(r[col("drift_rate_m_per_orbit")], "");
        } else {
            assert_eq!(r[col("status")], "completed");
            assert_eq!(r[col("error")], "");
            assert!(out.join(format!("point_{i:04}")).join("burns.csv").exists());
        }
        for cell in r {
            assert!(!cell.contains("NaN"), "row {i}: {r:?}");
        }
    }
    // Re-burns are in the table: two burns per orbit cost more than one and count double.
    let total = |i: usize| rows[i][col("total_delta_v_m_s")].parse::<f64>().unwrap();
    let initial = |i: usize| rows[i][col("initial_delta_v_m_s")].parse::<f64>().unwrap();
    let reburns = |i: usize| rows[i][col("reburns")].parse::<f64>().unwrap();
    assert_eq!(initial(0), initial(2));
    assert!(total(0) > initial(0) && total(2) > total(0), "{rows:?}");
    assert_eq!(reburns(2), 2.0 * reburns(0));
    // 20 deputies, one re-burn at each theta = 0 crossing of 3 orbits from theta = 45 deg.
    assert_eq!(reburns(0), 60.0);
    let m = manifest(&out);
    assert_eq!(m["status"], "completed_with_failures");
    assert_eq!(m["points"]["failed"], serde_json::json!([1, 3]));
    // The per-point record carries the failure too.
    let p: Value = serde_json::from_str(
        &std::fs::read_to_string(out.join("point_0001").join("point.json")).unwrap(),
    )
    .unwrap();
    assert_eq!(p["status"], "failed: below_surface");
}

/// A sweep table without its wall-time column.
fn table_without_wall_time(dir: &Path) -> Vec<Vec<String>> {
    let (header, rows) = csv_rows(&dir.join("sweep.csv"));
    let w = header.iter().position(|h| h == "wall_time_s").unwrap();
    rows.into_iter()
        .map(|mut r| {
            r.remove(w);
            r
        })
        .collect()
}

#[test]
fn zip_replicates_and_jobs_give_the_documented_points_and_the_same_numbers() {
    let dir = tempfile::tempdir().unwrap();
    let text = nominal(2.0, 20)
        + "[sweep]\nmode = \"zip\"\nreplicates = 2\nseed = 7\n\"chief.inclination_deg\" = [30.0, 60.0]\n\"guidance.law\" = [\"energy_concentric_pro\", \"j2_energy_matching\"]\n";
    let input = write(dir.path(), "z.toml", &text);
    let mut tables = Vec::new();
    for (jobs, threads) in [("1", "2"), ("2", "1")] {
        let out = dir.path().join(format!("o{jobs}"));
        let o = cli(&[
            "sweep",
            input.to_str().unwrap(),
            "--out",
            out.to_str().unwrap(),
            "--jobs",
            jobs,
            "--threads",
            threads,
            "-q",
        ]);
        assert!(o.status.success(), "{}", stderr(&o));
        let (header, rows) = csv_rows(&out.join("sweep.csv"));
        assert_eq!(
            &header[..6],
            [
                "point",
                "status",
                "chief.inclination_deg",
                "guidance.law",
                "replicate",
                "seed"
            ]
        );
        // zip: the i-th values together; each grid point twice, the replicate fastest.
        let keyed: Vec<(&str, &str, &str)> = rows
            .iter()
            .map(|r| (r[2].as_str(), r[3].as_str(), r[4].as_str()))
            .collect();
        assert_eq!(
            keyed,
            [
                ("30.0", "energy_concentric_pro", "0"),
                ("30.0", "energy_concentric_pro", "1"),
                ("60.0", "j2_energy_matching", "0"),
                ("60.0", "j2_energy_matching", "1"),
            ]
        );
        // Replicate r has the same derived seed at every grid point, and the seeds differ.
        assert_eq!(rows[0][5], rows[2][5]);
        assert_eq!(rows[1][5], rows[3][5]);
        assert_ne!(rows[0][5], rows[1][5]);
        let expected = swarm_core::scenario::sweep::replicate_seed(7, 1);
        assert_eq!(rows[1][5], expected.to_string());
        let summary: Value = serde_json::from_str(
            &std::fs::read_to_string(out.join("point_0001").join("summary.json")).unwrap(),
        )
        .unwrap();
        assert_eq!(summary["seed"], expected);
        assert_eq!(manifest(&out)["jobs"].as_u64(), Some(jobs.parse().unwrap()));
        tables.push(table_without_wall_time(&out));
    }
    // Side by side or in turn, on 1 or 2 threads: the same numbers, bit for bit.
    assert_eq!(tables[0], tables[1]);
}

#[test]
fn resume_needs_the_same_input_and_skips_the_finished_points() {
    let dir = tempfile::tempdir().unwrap();
    let text = nominal(2.0, 20) + "[sweep]\n\"swarm.seed\" = [1, 2, 3]\n";
    let input = write(dir.path(), "s.toml", &text);
    let out = dir.path().join("o");
    let (i, o_str) = (input.to_str().unwrap(), out.to_str().unwrap());
    assert!(cli(&["sweep", i, "--out", o_str, "-q"]).status.success());
    let reference = table_without_wall_time(&out);
    let kept = std::fs::read(out.join("point_0000").join("point.json")).unwrap();
    // As a kill would leave it: point 1 never committed, a staging folder, no table.
    std::fs::remove_dir_all(out.join("point_0001")).unwrap();
    std::fs::create_dir(out.join(".point_0001.tmp")).unwrap();
    std::fs::remove_file(out.join("sweep.csv")).unwrap();

    // Another input is refused.
    let other = write(
        dir.path(),
        "other.toml",
        &text.replace("[1, 2, 3]", "[1, 2, 4]"),
    );
    let o = cli(&[
        "sweep",
        other.to_str().unwrap(),
        "--out",
        o_str,
        "--resume",
        "-q",
    ]);
    assert_eq!(o.status.code(), Some(2), "{}", stderr(&o));
    // So are other point files: the finished points hold LVLH states in CSV, or none.
    for extra in [
        &["--frame", "eci", "--keep-trajectories"][..],
        &["--keep-trajectories"][..],
        &["--format", "parquet"][..],
    ] {
        let mut args = vec!["sweep", i, "--out", o_str, "--resume", "-q"];
        args.extend_from_slice(extra);
        let o = cli(&args);
        assert_eq!(o.status.code(), Some(2), "{extra:?}: {}", stderr(&o));
        assert!(
            stderr(&o).contains("its points were written with"),
            "{extra:?}: {}",
            stderr(&o)
        );
    }

    let o = cli(&["sweep", i, "--out", o_str, "--resume"]);
    assert!(o.status.success(), "{}", stderr(&o));
    assert!(
        stderr(&o).contains("2 of 3 points already finished"),
        "{}",
        stderr(&o)
    );
    // Point 0 was not run again (its record, wall time included, is the same bytes).
    assert_eq!(
        std::fs::read(out.join("point_0000").join("point.json")).unwrap(),
        kept
    );
    assert!(!out.join(".point_0001.tmp").exists());
    assert_eq!(table_without_wall_time(&out), reference);
    check_manifest(&out, "sweep", &input, "completed");
}

/// A tiny xorshift generator for the kill times (seed shown in failures).
struct Rng(u64);
impl Rng {
    fn below(&mut self, n: u64) -> u64 {
        self.0 ^= self.0 << 13;
        self.0 ^= self.0 >> 7;
        self.0 ^= self.0 << 17;
        self.0 % n
    }
}

#[test]
fn a_sweep_killed_at_random_times_resumes_to_the_uninterrupted_table_running_no_point_twice() {
    const SEED: u64 = 0x5eed_0012;
    let dir = tempfile::tempdir().unwrap();
    // 8 points of about 0.1 s each.
    let text = nominal(10.0, 60) + "[sweep]\n\"swarm.seed\" = [1, 2, 3, 4, 5, 6, 7, 8]\n";
    let input = write(dir.path(), "s.toml", &text);
    let i = input.to_str().unwrap();
    let reference = dir.path().join("reference");
    let t0 = Instant::now();
    assert!(
        cli(&["sweep", i, "--out", reference.to_str().unwrap(), "-q"])
            .status
            .success()
    );
    let whole = t0.elapsed();

    let out = dir.path().join("killed");
    let o_str = out.to_str().unwrap();
    let mut rng = Rng(SEED);
    // point -> point.json bytes when first seen committed: a point run twice would change
    // (its wall time differs run to run).
    let mut seen: std::collections::BTreeMap<String, Vec<u8>> = Default::default();
    let mut kills = 0;
    for attempt in 0..40 {
        // --resume from the first attempt: a folder a kill left before its manifest (or none)
        // starts afresh.
        let mut child = bin()
            .args(["sweep", i, "--out", o_str, "-q", "--resume"])
            .spawn()
            .unwrap();
        // Kill at a random moment within the whole sweep's duration (bounded count).
        let wait = Duration::from_micros(rng.below(whole.as_micros() as u64 + 1));
        let deadline = Instant::now() + wait;
        let mut finished = None;
        while Instant::now() < deadline {
            if let Some(s) = child.try_wait().unwrap() {
                finished = Some(s);
                break;
            }
            std::thread::sleep(Duration::from_millis(2));
        }
        let status = match finished {
            Some(s) => s,
            None if kills < 12 => {
                child.kill().unwrap(); // SIGKILL
                kills += 1;
                child.wait().unwrap()
            }
            None => child.wait().unwrap(),
        };
        for e in std::fs::read_dir(&out).into_iter().flatten() {
            let name = e.unwrap().file_name().to_string_lossy().into_owned();
            if name.starts_with("point_") {
                let bytes = std::fs::read(out.join(&name).join("point.json")).unwrap_or_else(|e| {
                    panic!("seed {SEED:#x}: {name} committed without point.json: {e}")
                });
                let before = seen.entry(name.clone()).or_insert_with(|| bytes.clone());
                assert_eq!(
                    *before, bytes,
                    "seed {SEED:#x} attempt {attempt}: {name} was run again"
                );
            }
        }
        if status.success() && kills == 0 {
            // The sweep outran its random deadline before any kill (the reference, timed while
            // other tests ran, can be slower than this run): start again from an empty folder,
            // or the test would pass without testing a resume.
            std::fs::remove_dir_all(&out).unwrap();
            seen.clear();
            continue;
        }
        if status.success() {
            break;
        }
    }
    assert!(
        kills >= 1,
        "seed {SEED:#x}: no kill happened in 40 attempts"
    );
    assert_eq!(seen.len(), 8);
    assert_eq!(
        table_without_wall_time(&out),
        table_without_wall_time(&reference),
        "seed {SEED:#x}, {kills} kills"
    );
    assert_eq!(manifest(&out)["status"], "completed");
}

#[test]
fn inputs_are_echoed_as_given() {
    let dir = tempfile::tempdir().unwrap();
    // 60 deg through radians and back is 59.99999999999999; 450 km through metres and back
    // can move by an ulp too: the summary and the manifest echo the file's numbers.
    let text = nominal(1.0, 10)
        .replace("inclination_deg = 45.0", "inclination_deg = 60.0")
        .replace("altitude_km = 500.0", "altitude_km = 450.3");
    let input = write(dir.path(), "s.toml", &text);
    let out = dir.path().join("o");
    let o = cli(&[
        "run",
        input.to_str().unwrap(),
        "--out",
        out.to_str().unwrap(),
        "-q",
    ]);
    assert!(o.status.success(), "{}", stderr(&o));
    let summary = std::fs::read_to_string(out.join("summary.json")).unwrap();
    assert!(
        summary.contains("\"chief_inclination_deg\": 60.0,"),
        "{summary}"
    );
    assert!(
        summary.contains("\"chief_altitude_km\": 450.3,"),
        "{summary}"
    );
    let m = manifest(&out);
    assert_eq!(
        m["resolved"]["chief"]["inclination_deg"].as_f64(),
        Some(60.0)
    );
    assert_eq!(m["resolved"]["chief"]["altitude_km"].as_f64(), Some(450.3));
}
