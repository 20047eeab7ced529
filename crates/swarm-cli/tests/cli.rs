//! End-to-end tests of `swarm-cli propagate`: the file contract, agreement with the library,
//! and one-line errors with exit code 2 for bad input, writing nothing.

use std::path::{Path, PathBuf};
use swarm_core::propagation::{propagate_swarm, Trajectory};
use swarm_core::scenario::parse_scenario;

mod common;
use common::{bin, example};

fn read_csv(path: &Path) -> (String, Vec<Vec<f64>>) {
    let text = std::fs::read_to_string(path).unwrap();
    let mut lines = text.lines();
    let header = lines.next().unwrap().to_string();
    let rows = lines
        .map(|l| {
            l.split(',')
                .map(|v| {
                    if v.is_empty() {
                        f64::NAN
                    } else {
                        v.parse::<f64>().unwrap()
                    }
                })
                .collect()
        })
        .collect();
    (header, rows)
}

#[test]
fn propagate_writes_the_contract_files_and_matches_the_library() {
    let dir = tempfile::tempdir().unwrap();
    let out = dir.path().join("run");
    let scenario_path = example("propagate_nominal.toml");
    let status = bin()
        .args([
            "propagate",
            scenario_path.to_str().unwrap(),
            "--out",
            out.to_str().unwrap(),
            "--quiet",
        ])
        .status()
        .unwrap();
    assert!(status.success());

    let (h, states) = read_csv(&out.join("states.csv"));
    assert_eq!(h, "t_s,deputy,x_m,y_m,z_m,vx_m_s,vy_m_s,vz_m_s");
    let (hc, chief) = read_csv(&out.join("chief.csv"));
    assert_eq!(hc, "t_s,r_m,vx_m_s,h_m2_s,raan_rad,inc_rad,argl_rad");
    assert!(out.join("report.json").exists());
    assert!(!out.join("states.csv.partial").exists());

    let scenario = parse_scenario(&std::fs::read_to_string(&scenario_path).unwrap()).unwrap();
    let p = swarm_core::plan::PropagatePlan::new(&scenario).unwrap();
    let n = scenario.deputies.len();
    assert_eq!(states.len(), p.times().len() * n);
    assert_eq!(chief.len(), p.times().len());
    // t_s from 0, both ends included; deputies numbered from 0 in file order.
    assert_eq!(states[0][0], 0.0);
    assert_eq!(states.last().unwrap()[0], p.times().end_s());
    for (j, d) in scenario.deputies.iter().enumerate() {
        assert_eq!(states[j][1], j as f64);
        assert_eq!(&states[j][2..5], &d.position_m[..]);
        assert_eq!(&states[j][5..8], &d.velocity_m_s[..]);
    }
    // The CLI's numbers are the library's, to the last digit.
    let mut traj = Trajectory::default();
    propagate_swarm(&p.problem, p.settings(), p.times(), &mut traj).unwrap();
    for (row_index, row) in states.iter().enumerate() {
        let (k, j) = (row_index / n, row_index % n);
        assert_eq!(row[0], traj.t_s[k]);
        assert_eq!(&row[2..], traj.deputy(k, j));
    }
    for (k, row) in chief.iter().enumerate() {
        assert_eq!(&row[1..], &traj.chief[k][..]);
    }
}

#[test]
fn every_model_and_formulation_runs() {
    let base = std::fs::read_to_string(example("propagate_nominal.toml")).unwrap();
    let variants = [
        ("model = \"j2\" ", "model = \"hcw\" "),
        ("model = \"j2\" ", "model = \"kepler\" "),
        ("model = \"j2\" ", "model = \"j2_drag\" "),
        (
            "model = \"j2\" ",
            "model = \"j2\"\nformulation = \"inertial\" ",
        ),
        ("method = \"dop853\"", "method = \"rk45\""),
        ("method = \"dop853\"", "method = \"rk4\""),
    ];
    for (from, to) in variants {
        let dir = tempfile::tempdir().unwrap();
        let path = dir.path().join("s.toml");
        std::fs::write(
            &path,
            base.replace(from, to)
                .replace("orbits = 10.0", "orbits = 1.0"),
        )
        .unwrap();
        let out = dir.path().join("o");
        let o = bin()
            .args([
                "propagate",
                path.to_str().unwrap(),
                "--out",
                out.to_str().unwrap(),
            ])
            .output()
            .unwrap();
        assert!(
            o.status.success(),
            "{to}: {}",
            String::from_utf8_lossy(&o.stderr)
        );
        let (_, rows) = read_csv(&out.join("states.csv"));
        assert_eq!(rows.len(), 61 * 3, "{to}");
        assert!(rows.iter().flatten().all(|v| v.is_finite()), "{to}");
    }
}

#[test]
fn bad_inputs_fail_with_one_line_naming_the_key_and_write_nothing() {
    let base = std::fs::read_to_string(example("propagate_nominal.toml")).unwrap();
    let no_deputies = base[..base.find("[[deputy]]").unwrap()].to_string();
    let cases: Vec<(String, &str)> = vec![
        (
            base.replace("eccentricity = 0.0", "eccentricity = nan"),
            "chief.eccentricity",
        ),
        (
            base.replace("eccentricity = 0.0", "eccentricity = 1.0"),
            "chief.eccentricity",
        ),
        (
            base.replace("eccentricity = 0.0", "eccentricity = 0.2"),
            "perigee",
        ),
        (
            base.replace("altitude_km = 500.0", "altitude_km = -500.0"),
            "chief.altitude_km",
        ),
        (
            base.replace("altitude_km = 500.0", "altitude_km = 1e9"),
            "chief.altitude_km",
        ),
        (
            base.replace(
                "samples_per_orbit = 60",
                "samples_per_orbit = 99999999999999999999",
            ),
            "output.samples_per_orbit",
        ),
        (
            base.replace("method = \"dop853\"", "method = \"rk4\"\nstep_s = 1e-6"),
            "integrator.step_s",
        ),
        (
            base.replace("rtol = 1e-12", "rtol = -1e-12"),
            "integrator.rtol",
        ),
        (
            base.replace("atol = 1e-9 ", "atol = -1e-9 "),
            "integrator.atol",
        ),
        (
            base.replace(
                "samples_per_orbit = 60",
                "samples_per_orbit = 60\nsamples = 3",
            ),
            "samples",
        ),
        (base.replace("[dynamics]", "[dynamicz]"), "dynamicz"),
        (no_deputies, "deputy"),
        (
            base.replace(
                "position_m = [100.0, -250.0, 40.0]",
                "position_m = [nan, -250.0, 40.0]",
            ),
            "deputy[0].position_m[0]",
        ),
        (
            base.replace("model = \"j2\" ", "model = \"j9\" "),
            "dynamics.model",
        ),
        (
            base.replace("atol = 1e-9 ", "atol = 1e-9\ndense_output = \"cubic\"\n"),
            "integrator.dense_output",
        ),
    ];
    for (text, key) in cases {
        let dir = tempfile::tempdir().unwrap();
        let path = dir.path().join("bad.toml");
        std::fs::write(&path, text).unwrap();
        let out = dir.path().join("out");
        let o = bin()
            .args([
                "propagate",
                path.to_str().unwrap(),
                "--out",
                out.to_str().unwrap(),
            ])
            .output()
            .unwrap();
        assert_eq!(o.status.code(), Some(2), "{key}");
        let err = String::from_utf8_lossy(&o.stderr);
        assert_eq!(err.trim_end().lines().count(), 1, "{key}: {err}");
        assert!(err.contains(key), "expected {key} in: {err}");
        assert!(!out.exists(), "{key}: output directory was created");
    }
}

/// A short version of examples/nominal.toml (100 deputies, 20 orbits).
fn short_nominal(dir: &Path) -> PathBuf {
    let text = std::fs::read_to_string(example("nominal.toml"))
        .unwrap()
        .replace("orbits = 500.0", "orbits = 20.0")
        .replace("deputies = 500", "deputies = 100");
    let path = dir.join("nominal_short.toml");
    std::fs::write(&path, text).unwrap();
    path
}

/// summary.json without the timing keys (`*time_s`), which are the only non-deterministic ones.
fn summary_without_timing(path: &Path) -> String {
    std::fs::read_to_string(path)
        .unwrap()
        .lines()
        .filter(|l| !l.contains("time_s\""))
        .collect::<Vec<_>>()
        .join("\n")
}

#[test]
fn run_is_bit_identical_on_one_and_two_threads() {
    let dir = tempfile::tempdir().unwrap();
    let scenario = short_nominal(dir.path());
    let mut outs = Vec::new();
    for threads in ["1", "2"] {
        let out = dir.path().join(format!("t{threads}"));
        let o = bin()
            .env("RAYON_NUM_THREADS", threads)
            .args([
                "run",
                scenario.to_str().unwrap(),
                "--out",
                out.to_str().unwrap(),
                "--quiet",
            ])
            .output()
            .unwrap();
        assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
        outs.push(out);
    }
    assert_eq!(
        summary_without_timing(&outs[0].join("summary.json")),
        summary_without_timing(&outs[1].join("summary.json"))
    );
    for f in ["collision_fraction.csv", "deputies.csv"] {
        assert_eq!(
            std::fs::read(outs[0].join(f)).unwrap(),
            std::fs::read(outs[1].join(f)).unwrap(),
            "{f}"
        );
    }
}

#[test]
fn run_writes_summary_curve_and_trajectories() {
    let dir = tempfile::tempdir().unwrap();
    let scenario = short_nominal(dir.path());
    let out = dir.path().join("o");
    let o = bin()
        .args([
            "run",
            scenario.to_str().unwrap(),
            "--out",
            out.to_str().unwrap(),
            "--keep-trajectories",
            "--quiet",
        ])
        .output()
        .unwrap();
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    let summary = std::fs::read_to_string(out.join("summary.json")).unwrap();
    for key in [
        "n_deputies",
        "orbits",
        "law",
        "model",
        "seed",
        "drift_rate_m_per_orbit",
        "mean_drift_m",
        "collision_fraction_final",
        "mean_delta_v_m_s",
        "min_pair_distance_m",
        "wall_time_s",
    ] {
        assert!(
            summary.contains(&format!("\"{key}\":")),
            "summary.json lacks {key}"
        );
    }
    let (h, cf) = read_csv(&out.join("collision_fraction.csv"));
    assert_eq!(h, "orbit,t_s,collision_fraction");
    assert_eq!(cf.len(), 20 * 60 + 1);
    assert!(
        cf.windows(2).all(|w| w[1][2] >= w[0][2]),
        "CF must not decrease"
    );
    assert!(cf.iter().all(|r| (0.0..=1.0).contains(&r[2])));
    let (hd, deployment) = read_csv(&out.join("deployment.csv"));
    assert_eq!(hd, "deputy,x_m,y_m,z_m");
    assert_eq!(deployment.len(), 100);
    let (hs, states) = read_csv(&out.join("states.csv"));
    assert_eq!(hs, "t_s,deputy,x_m,y_m,z_m,vx_m_s,vy_m_s,vz_m_s");
    assert_eq!(states.len(), (20 * 60 + 1) * 100);
    // Rows at t = 0: the deployed positions with the velocity just after the burn.
    let (_, deputies) = read_csv(&out.join("deputies.csv"));
    for j in 0..100 {
        assert_eq!(states[j][0], 0.0);
        assert_eq!(&states[j][2..5], &deployment[j][1..4]);
        assert_eq!(
            &states[j][5..8],
            &deputies[j][4..7],
            "post-burn velocity = delta-V from rest"
        );
    }
}

fn expect_input_error(args: &[&str], file_text: &str, key: &str) {
    let dir = tempfile::tempdir().unwrap();
    let path = dir.path().join("bad.toml");
    std::fs::write(&path, file_text).unwrap();
    let out = dir.path().join("out");
    let mut full: Vec<&str> = args.to_vec();
    full.extend([path.to_str().unwrap(), "--out", out.to_str().unwrap()]);
    let o = bin().args(&full).output().unwrap();
    assert_eq!(
        o.status.code(),
        Some(2),
        "{key}: {}",
        String::from_utf8_lossy(&o.stderr)
    );
    let err = String::from_utf8_lossy(&o.stderr);
    assert_eq!(err.trim_end().lines().count(), 1, "{key}: {err}");
    assert!(err.contains(key), "expected {key} in: {err}");
    assert!(!out.exists(), "{key}: output directory was created");
}

#[test]
fn run_and_sweep_errors_name_the_key() {
    let base = std::fs::read_to_string(example("nominal.toml")).unwrap();
    // (text in nominal.toml, its replacement, the key the error must name)
    let cases = [
        (
            "law = \"j2_energy_matching\"",
            "law = \"eq99\"",
            "guidance.law",
        ),
        ("sigma_m = 500.0", "sigma_m = 0.0", "swarm.sigma_m"),
        ("sigma_m = 500.0", "sigma_m = -5.0", "swarm.sigma_m"),
        ("deputies = 500", "deputies = 0", "swarm.deputies"),
        ("[swarm]", "[swarmm]", "swarmm"),
        (
            "adams_order = 10",
            "adams_order = 3",
            "integrator.adams_order",
        ),
        (
            "deputy_stepper = \"adams_pece\"",
            "deputy_stepper = \"adams\"",
            "integrator.deputy_stepper",
        ),
    ];
    for (old, new, key) in cases {
        assert!(base.contains(old), "{old}");
        expect_input_error(&["run"], &base.replace(old, new), key);
    }
    expect_input_error(
        &["run"],
        &base
            .replace(
                "collision_check = \"sampled\"",
                "collision_check = \"continuous\"",
            )
            .replace("samples_per_orbit = 60", "samples_per_orbit = 10"),
        "output.samples_per_orbit",
    );
    let sweep = std::fs::read_to_string(example("inclination.toml")).unwrap();
    let values = "[0.0, 30.0, 45.0, 60.0, 90.0]";
    let cases = [
        (
            "\"chief.inclination_deg\"",
            "\"chief.inclination\"",
            "chief.inclination",
        ),
        (values, "[]", "chief.inclination_deg"),
        (values, "[0.0, 190.0]", "chief.inclination_deg"),
    ];
    for (old, new, key) in cases {
        assert!(sweep.contains(old), "{old}");
        expect_input_error(&["sweep"], &sweep.replace(old, new), key);
    }
}

#[test]
fn sweep_writes_one_row_per_point() {
    let dir = tempfile::tempdir().unwrap();
    let text = std::fs::read_to_string(example("inclination.toml"))
        .unwrap()
        .replace("orbits = 500.0", "orbits = 2.0")
        .replace("deputies = 500", "deputies = 20")
        .replace("[0.0, 30.0, 45.0, 60.0, 90.0]", "[0.0, 90.0]")
        .replace("[1, 2, 3, 4, 5]", "[1]");
    let path = dir.path().join("s.toml");
    std::fs::write(&path, text).unwrap();
    let out = dir.path().join("o");
    let o = bin()
        .args([
            "sweep",
            path.to_str().unwrap(),
            "--out",
            out.to_str().unwrap(),
        ])
        .output()
        .unwrap();
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    let text = std::fs::read_to_string(out.join("sweep.csv")).unwrap();
    let mut lines = text.lines();
    assert_eq!(
        lines.next().unwrap(),
        "point,status,chief.inclination_deg,guidance.law,swarm.seed,drift_rate_m_per_orbit,collision_fraction_final,initial_delta_v_m_s,total_delta_v_m_s,reburns,min_pair_distance_m,wall_time_s,error"
    );
    let rows: Vec<&str> = lines.collect();
    assert_eq!(rows.len(), 4);
    assert!(
        rows[0].starts_with("0,completed,0.0,energy_concentric_pro,1,"),
        "{}",
        rows[0]
    );
    assert!(
        rows[3].starts_with("3,completed,90.0,j2_energy_matching,1,"),
        "{}",
        rows[3]
    );
    for p in 0..4 {
        assert!(out
            .join(format!("point_{p:04}"))
            .join("summary.json")
            .exists());
    }
}

#[test]
fn run_with_drag_uses_the_drag_table() {
    let dir = tempfile::tempdir().unwrap();
    let text = std::fs::read_to_string(short_nominal(dir.path()))
        .unwrap()
        .replace("model = \"j2\"", "model = \"j2_drag\"")
        .replace("orbits = 20.0", "orbits = 3.0");
    let heavy = format!("{text}\n[drag]\nmass_kg = 10.0\n");
    let mut drifts = Vec::new();
    for (name, t) in [("femtosat", text), ("heavy", heavy)] {
        let path = dir.path().join(format!("{name}.toml"));
        std::fs::write(&path, t).unwrap();
        let out = dir.path().join(name);
        let o = bin()
            .args([
                "run",
                path.to_str().unwrap(),
                "--out",
                out.to_str().unwrap(),
                "--quiet",
            ])
            .output()
            .unwrap();
        assert!(
            o.status.success(),
            "{name}: {}",
            String::from_utf8_lossy(&o.stderr)
        );
        let summary = std::fs::read_to_string(out.join("summary.json")).unwrap();
        assert!(summary.contains("\"status\": \"completed\""), "{summary}");
        assert!(!summary.contains("NaN") && !summary.contains("null,\n  \"mean_drift_m\""));
        drifts.push(summary);
    }
    assert_ne!(
        drifts[0], drifts[1],
        "the [drag] table must change the deputies' drag"
    );
}

#[test]
fn a_run_that_fails_part_way_keeps_its_results() {
    // The femtosat chief at 200 km with drag re-enters within a few orbits: the re-entry's exit
    // code, 3 (`swarm_cli::error::exit_code`), and summary.json records the metrics of the
    // completed windows with a failed status.
    let dir = tempfile::tempdir().unwrap();
    let text = std::fs::read_to_string(short_nominal(dir.path()))
        .unwrap()
        .replace("model = \"j2\"", "model = \"j2_drag\"")
        .replace("altitude_km = 500.0", "altitude_km = 200.0")
        .replace("orbits = 20.0", "orbits = 200.0");
    let path = dir.path().join("reentry.toml");
    std::fs::write(&path, text).unwrap();
    let out = dir.path().join("o");
    let o = bin()
        .args([
            "run",
            path.to_str().unwrap(),
            "--out",
            out.to_str().unwrap(),
            "--keep-trajectories",
        ])
        .output()
        .unwrap();
    let stderr = String::from_utf8_lossy(&o.stderr);
    assert_eq!(o.status.code(), Some(3), "{stderr}");
    assert!(stderr.contains("below the surface"), "{stderr}");
    let summary = std::fs::read_to_string(out.join("summary.json")).unwrap();
    assert!(summary.contains("\"status\": \"failed after"), "{summary}");
    assert!(out.join("states.csv.partial").exists());
    let (_, cf) = read_csv(&out.join("collision_fraction.csv"));
    assert!(!cf.is_empty(), "the completed windows' CF curve is kept");
}

#[test]
fn multiburn_run_writes_every_burn_and_rejects_bad_maneuver_tables() {
    let dir = tempfile::tempdir().unwrap();
    let text = std::fs::read_to_string(example("multiburn.toml"))
        .unwrap()
        .replace("orbits = 500.0", "orbits = 3.0")
        .replace("deputies = 500", "deputies = 30");
    let path = dir.path().join("multiburn_short.toml");
    std::fs::write(&path, &text).unwrap();
    let out = dir.path().join("out");
    let o = bin()
        .args([
            "run",
            path.to_str().unwrap(),
            "--out",
            out.to_str().unwrap(),
            "--quiet",
        ])
        .output()
        .unwrap();
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    let (h, burns) = read_csv(&out.join("burns.csv"));
    assert_eq!(h, "t_s,deputy,chief_theta_deg,dvx_m_s,dvy_m_s,dvz_m_s");
    // theta0 = 45 deg, 3 orbits: three crossings of theta = 0, every deputy burns at each.
    assert_eq!(burns.len(), 3 * 30);
    for b in &burns {
        let off = b[2].rem_euclid(360.0);
        assert!(off.min(360.0 - off) < 1e-7, "burn at theta = {} deg", b[2]);
    }
    let summary = std::fs::read_to_string(out.join("summary.json")).unwrap();
    assert!(summary.contains("\"burns\": 90"), "{summary}");
    let (hd, deputies) = read_csv(&out.join("deputies.csv"));
    assert!(hd.ends_with("reburns,reburn_delta_v_m_s,total_delta_v_m_s,half_cd_a_over_m_m2_kg"));
    assert!(deputies.iter().all(|d| d[10] == 3.0));
    // A run without [maneuvers] writes no burns.csv.
    let nominal = short_nominal(dir.path());
    let out2 = dir.path().join("out2");
    let o = bin()
        .args([
            "run",
            nominal.to_str().unwrap(),
            "--out",
            out2.to_str().unwrap(),
            "--quiet",
        ])
        .output()
        .unwrap();
    assert!(o.status.success());
    assert!(!out2.join("burns.csv").exists());

    expect_input_error(
        &["run"],
        &text.replace("every_orbits = 1 ", "every_orbits = -1 "),
        "maneuvers.every_orbits",
    );
    expect_input_error(
        &["run"],
        &text.replace(
            "law = \"j2_energy_matching\"   # Eq. 41, re-applied",
            "law = \"eq77\"   # Eq. 41, re-applied",
        ),
        "maneuvers.law",
    );
    expect_input_error(
        &["run"],
        &text.replace(
            "schedule = \"argument_of_latitude\"",
            "schedule = \"interval\"\ninterval_orbits = -2.0",
        ),
        "maneuvers.theta_deg",
    );
    // A negative period.
    expect_input_error(
        &["run"],
        &text
            .replace(
                "schedule = \"argument_of_latitude\"",
                "schedule = \"interval\"\ninterval_orbits = -2.0",
            )
            .replace("theta_deg = [0.0] ", "# ")
            .replace("every_orbits = 1 ", "# "),
        "maneuvers.interval_orbits",
    );
    expect_input_error(
        &["run"],
        &text
            .replace("model = \"j2_drag\"", "model = \"j2\"")
            .replace("mass_kg = 0.1\n", "mass_kg = 0.1\ncd_sigma = 0.1\n"),
        "drag.cd_sigma",
    );
}
