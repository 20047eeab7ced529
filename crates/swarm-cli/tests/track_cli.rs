//! End-to-end tests of `swarm-cli track` (Morgan et al., Section V.C): the files it writes for
//! examples/tracking.toml, their agreement with each other, and one-line errors (exit code 2,
//! nothing written) that name the offending key and its allowed range.

use std::path::Path;

mod common;
use common::{bin, example};

/// A CSV file as its header and its rows of raw fields.
fn read_csv(path: &Path) -> (String, Vec<Vec<String>>) {
    let text = std::fs::read_to_string(path).unwrap();
    let mut lines = text.lines();
    let header = lines.next().unwrap().to_string();
    let rows = lines
        .map(|l| l.split(',').map(str::to_string).collect())
        .collect();
    (header, rows)
}

fn num(s: &str) -> f64 {
    s.parse().unwrap()
}

fn track(scenario: &Path, out: &Path, extra: &[&str]) -> std::process::Output {
    let mut args = vec![
        "track",
        scenario.to_str().unwrap(),
        "--out",
        out.to_str().unwrap(),
    ];
    args.extend(extra);
    bin().args(&args).output().unwrap()
}

/// examples/tracking.toml: 3 references x 2 drag settings x (free, controlled, controlled with
/// errors) = 18 cases; cases.csv has one row per case in summary order, history.csv one row
/// per control instant of every flight (20 orbits x 10 impulses + the end = 201), and the
/// console line reports the delta-V of both references.
#[test]
fn the_example_writes_summary_cases_and_history() {
    let dir = tempfile::tempdir().unwrap();
    let out = dir.path().join("tracking");
    let o = track(&example("tracking.toml"), &out, &[]);
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    let console = String::from_utf8_lossy(&o.stderr);
    assert_eq!(console.trim_end().lines().count(), 1, "{console}");
    for name in ["j2_invariant", "j2_natural", "hcw_pro"] {
        assert!(console.contains(name), "{console}");
    }
    assert!(console.contains("m/s/orbit"), "{console}");

    let summary = std::fs::read_to_string(out.join("summary.json")).unwrap();
    assert!(summary.contains("\"status\": \"ok\""));
    assert!(summary.contains("\"mean_centre_drift_m_per_orbit\""));

    let (h, rows) = read_csv(&out.join("cases.csv"));
    assert_eq!(
        h,
        "case,reference,drag,controlled,errors,flights_ok,delta_v_per_orbit_m_s,\
         delta_v_sum_abs_per_orbit_m_s,delta_v_total_m_s,impulses_fired,rms_position_error_m,\
         max_position_error_m,final_position_error_m,deviation_rate_m_per_orbit,\
         eq1_drift_m_per_orbit,free_deviation_rate_m_per_orbit,free_eq1_drift_m_per_orbit"
    );
    assert_eq!(rows.len(), 18);
    let find = |reference: &str, drag: &str, controlled: &str, errors: &str| {
        rows.iter()
            .find(|r| r[1] == reference && r[2] == drag && r[3] == controlled && r[4] == errors)
            .unwrap_or_else(|| panic!("no row {reference} {drag} {controlled} {errors}"))
    };
    for (i, r) in rows.iter().enumerate() {
        assert_eq!(r[0], i.to_string());
        assert_eq!(r[5], "1");
        // Total = per orbit x 20 orbits; free flights fire nothing.
        assert!((num(&r[8]) - 20.0 * num(&r[6])).abs() <= 1e-12 * num(&r[8]).max(1e-300));
        if r[3] == "false" {
            assert_eq!(num(&r[8]), 0.0);
        }
        // The free-drift columns repeat the free case of the same reference and drag.
        let free = find(&r[1], &r[2], "false", "false");
        assert_eq!(r[15], free[13]);
        assert_eq!(r[16], free[14]);
    }
    for drag in ["true", "false"] {
        let j2 = find("j2_invariant", drag, "true", "false");
        let pro = find("hcw_pro", drag, "true", "false");
        assert!(
            num(&j2[6]) > 0.0 && num(&j2[6]) < num(&pro[6]),
            "{j2:?} {pro:?}"
        );
        // The free HCW PRO leaves its reference at metres per orbit (Eq. 1 drift).
        assert!(num(&pro[16]) > 1.0, "{pro:?}");
    }

    let (hh, history) = read_csv(&out.join("history.csv"));
    assert_eq!(
        hh,
        "case,deputy,t_s,orbit,argl_rad,xr_m,yr_m,zr_m,vxr_m_s,vyr_m_s,vzr_m_s,x_m,y_m,z_m,\
         vx_m_s,vy_m_s,vz_m_s,dvx_m_s,dvy_m_s,dvz_m_s,cumulative_delta_v_m_s"
    );
    assert_eq!(history.len(), 18 * 201);
    // The last row of every flight carries its total delta-V.
    for (c, r) in rows.iter().enumerate() {
        let last = &history[c * 201 + 200];
        assert_eq!(last[0], c.to_string());
        assert!((num(&last[3]) - 20.0).abs() < 1e-9);
        let total = num(&r[8]);
        assert!((num(&last[20]) - total).abs() <= 1e-12 * total.max(1e-300));
    }
    assert!(!out.join("cases.csv.partial").exists());
}

/// `[output] history = false` (the default) writes no history.csv; `--quiet` prints nothing.
#[test]
fn history_only_when_asked() {
    let dir = tempfile::tempdir().unwrap();
    let text = std::fs::read_to_string(example("tracking.toml"))
        .unwrap()
        .replace("history = true", "history = false")
        .replace("orbits = 20.0", "orbits = 2.0");
    let path = dir.path().join("short.toml");
    std::fs::write(&path, text).unwrap();
    let out = dir.path().join("out");
    let o = track(&path, &out, &["--quiet"]);
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    assert!(o.stderr.is_empty());
    assert!(out.join("summary.json").exists() && out.join("cases.csv").exists());
    assert!(!out.join("history.csv").exists());
}

/// Bad values fail before anything runs: one line naming the key and the allowed range, exit
/// code 2, no output directory.
#[test]
fn bad_keys_are_named_with_their_range() {
    let base = std::fs::read_to_string(example("tracking.toml")).unwrap();
    let cases = [
        (
            base.replace("impulses_per_orbit = 10", "impulses_per_orbit = 2"),
            "controller.impulses_per_orbit",
            "3 to 1000",
        ),
        (
            base.replace(
                "actuator_direction_sigma_deg = 1.0",
                "actuator_direction_sigma_deg = 120.0",
            ),
            "errors.actuator_direction_sigma_deg",
            ">= 0 and <= 90",
        ),
        (
            base.replace("harmonics = 8", "harmonics = 0"),
            "reference.harmonics",
            "1 to 64",
        ),
        (
            base.replace("deadband_m_s = 0.0", "dead_band_m_s = 0.0"),
            "dead_band_m_s",
            "unknown field",
        ),
    ];
    for (text, key, allowed) in cases {
        assert_ne!(text, base, "{key}: the replacement did not apply");
        let dir = tempfile::tempdir().unwrap();
        let path = dir.path().join("bad.toml");
        std::fs::write(&path, text).unwrap();
        let out = dir.path().join("out");
        let o = track(&path, &out, &[]);
        assert_eq!(o.status.code(), Some(2), "{key}");
        let err = String::from_utf8_lossy(&o.stderr);
        assert_eq!(err.trim_end().lines().count(), 1, "{key}: {err}");
        assert!(err.contains(key), "expected {key} in: {err}");
        assert!(err.contains(allowed), "expected {allowed} in: {err}");
        assert!(!out.exists(), "{key}: output directory was created");
    }
}
