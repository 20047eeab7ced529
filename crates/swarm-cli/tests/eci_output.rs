//! `--frame eci` (issue 14, item 2): the chief and the deputies as Earth-centred inertial
//! states, checked against two truths that do not use the conversion being tested:
//! - under Kepler gravity every spacecraft's ECI orbit keeps its energy and angular momentum,
//!   which a wrong frame rate or rotation would break by orders of magnitude (a missing
//!   `omega x l` is about 0.3 m/s at 300 m);
//! - under J2 the relative formulation's ECI output agrees with the inertial formulation's,
//!   which integrates the ECI states themselves (measured: 7.7e-5 m and 8e-8 m/s over 10
//!   orbits, most of it the chief's 7.4e-5 m, integrated as hybrid elements in one and in ECI
//!   in the other).

use std::path::Path;

mod common;
use common::{bin, example, write};

const MU: f64 = 3.986_004_418e14;

/// The header and rows of a CSV file.
fn read(path: &Path) -> (String, Vec<Vec<f64>>) {
    let text = std::fs::read_to_string(path).unwrap();
    let mut lines = text.lines();
    let header = lines.next().unwrap().to_string();
    let rows = lines
        .map(|l| l.split(',').map(|v| v.parse().unwrap()).collect())
        .collect();
    (header, rows)
}

/// Runs `propagate` on examples/propagate_nominal.toml with `[dynamics]` replaced by
/// `dynamics` and the given frame; returns (states.csv, chief.csv).
#[allow(clippy::type_complexity)]
fn propagate(
    dir: &Path,
    dynamics: &str,
    frame: &str,
) -> ((String, Vec<Vec<f64>>), (String, Vec<Vec<f64>>)) {
    let text = std::fs::read_to_string(example("propagate_nominal.toml")).unwrap();
    let old = "[dynamics]\nmodel = \"j2\"";
    assert!(text.contains(old));
    let name = format!("{}-{frame}", dynamics.len());
    let input = write(dir, &format!("{name}.toml"), &text.replace(old, dynamics));
    let out = dir.join(&name);
    let o = bin()
        .args(["propagate", input.to_str().unwrap(), "--out"])
        .args([out.to_str().unwrap(), "--frame", frame, "-q"])
        .output()
        .unwrap();
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    (read(&out.join("states.csv")), read(&out.join("chief.csv")))
}

/// Specific energy [J/kg] and angular momentum [m^2/s] of an ECI state.
fn invariants(s: &[f64]) -> (f64, [f64; 3]) {
    let (r, v) = ([s[0], s[1], s[2]], [s[3], s[4], s[5]]);
    let rn = (r[0] * r[0] + r[1] * r[1] + r[2] * r[2]).sqrt();
    let energy = 0.5 * (v[0] * v[0] + v[1] * v[1] + v[2] * v[2]) - MU / rn;
    let h = [
        r[1] * v[2] - r[2] * v[1],
        r[2] * v[0] - r[0] * v[2],
        r[0] * v[1] - r[1] * v[0],
    ];
    (energy, h)
}

#[test]
fn under_kepler_gravity_every_eci_orbit_keeps_its_energy_and_angular_momentum() {
    let dir = tempfile::tempdir().unwrap();
    let ((sh, states), (ch, chief)) =
        propagate(dir.path(), "[dynamics]\nmodel = \"kepler\"", "eci");
    assert_eq!(
        sh,
        "t_s,deputy,x_eci_m,y_eci_m,z_eci_m,vx_eci_m_s,vy_eci_m_s,vz_eci_m_s"
    );
    assert_eq!(
        ch,
        "t_s,x_eci_m,y_eci_m,z_eci_m,vx_eci_m_s,vy_eci_m_s,vz_eci_m_s"
    );
    let n = states.len() / chief.len();
    assert_eq!(states.len(), n * chief.len());
    assert!(n >= 3, "{n} deputies");
    let mut worst = (0.0f64, 0.0f64);
    // The chief (column 1..7 of chief.csv), then each deputy (columns 2..8 of states.csv).
    let series: Vec<Vec<&[f64]>> = std::iter::once(chief.iter().map(|r| &r[1..7]).collect())
        .chain((0..n).map(|j| states.iter().skip(j).step_by(n).map(|r| &r[2..8]).collect()))
        .collect();
    for rows in series {
        let (e0, h0) = invariants(rows[0]);
        let h0n = (h0[0] * h0[0] + h0[1] * h0[1] + h0[2] * h0[2]).sqrt();
        for s in &rows {
            let (e, h) = invariants(s);
            let dh =
                ((h[0] - h0[0]).powi(2) + (h[1] - h0[1]).powi(2) + (h[2] - h0[2]).powi(2)).sqrt();
            worst.0 = worst.0.max(((e - e0) / e0).abs());
            worst.1 = worst.1.max(dh / h0n);
        }
    }
    // Measured 1e-15 and 5e-16 (rounding); the relative propagation's own error (rtol 1e-12)
    // allows about 1e-13, while a frame error of 1 mm/s would move the energy by about 2e-7.
    assert!(
        worst.0 < 1e-10 && worst.1 < 1e-10,
        "relative drift of energy {:e}, of angular momentum {:e}",
        worst.0,
        worst.1
    );
    eprintln!(
        "Kepler, 10 orbits: energy kept to {:e}, angular momentum to {:e}",
        worst.0, worst.1
    );
}

#[test]
fn the_relative_formulations_eci_states_agree_with_the_inertial_formulations() {
    let dir = tempfile::tempdir().unwrap();
    let (relative, rel_chief) = propagate(dir.path(), "[dynamics]\nmodel = \"j2\"", "eci");
    let (inertial, in_chief) = propagate(
        dir.path(),
        "[dynamics]\nmodel = \"j2\"\nformulation = \"inertial\"",
        "eci",
    );
    assert_eq!(relative.1.len(), inertial.1.len());
    let max_diff = |a: &[Vec<f64>], b: &[Vec<f64>], cols: std::ops::Range<usize>| {
        a.iter()
            .zip(b)
            .map(|(x, y)| {
                assert_eq!(x[0], y[0], "sample times");
                cols.clone()
                    .map(|k| (x[k] - y[k]).abs())
                    .fold(0.0, f64::max)
            })
            .fold(0.0, f64::max)
    };
    // Positions to 1 mm and velocities to 1 mm/s (measured: 7.7e-5 m, 8e-8 m/s).
    let dp = max_diff(&relative.1, &inertial.1, 2..5);
    let dv = max_diff(&relative.1, &inertial.1, 5..8);
    let dc = max_diff(&rel_chief.1, &in_chief.1, 1..4);
    assert!(dp < 1e-3 && dv < 1e-3, "deputies: {dp:e} m, {dv:e} m/s");
    assert!(dc < 1e-3, "chief: {dc:e} m");
    eprintln!("J2, 10 orbits, relative vs inertial in ECI: {dp:e} m, {dv:e} m/s, chief {dc:e} m");
}

#[test]
fn a_run_with_kept_trajectories_writes_eci_states_and_lvlh_by_default() {
    let dir = tempfile::tempdir().unwrap();
    let text = std::fs::read_to_string(example("nominal.toml"))
        .unwrap()
        .replace("orbits = 500.0", "orbits = 1.0")
        .replace("deputies = 500", "deputies = 10");
    let input = write(dir.path(), "short.toml", &text);
    for (frame, header) in [
        (
            "eci",
            "t_s,deputy,x_eci_m,y_eci_m,z_eci_m,vx_eci_m_s,vy_eci_m_s,vz_eci_m_s",
        ),
        ("lvlh", "t_s,deputy,x_m,y_m,z_m,vx_m_s,vy_m_s,vz_m_s"),
    ] {
        let out = dir.path().join(frame);
        let o = bin()
            .args([
                "run",
                input.to_str().unwrap(),
                "--out",
                out.to_str().unwrap(),
            ])
            .args(["--keep-trajectories", "--frame", frame, "-q"])
            .output()
            .unwrap();
        assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
        let (h, rows) = read(&out.join("states.csv"));
        assert_eq!(h, header);
        // ECI positions are about the orbit's radius; LVLH ones within the swarm.
        let r = (rows[0][2].powi(2) + rows[0][3].powi(2) + rows[0][4].powi(2)).sqrt();
        assert_eq!(r > 6.0e6, frame == "eci", "{frame}: |r| = {r}");
    }
    let o = bin()
        .args(["run", input.to_str().unwrap(), "--out"])
        .arg(dir.path().join("bad"))
        .args(["--frame", "gcrf"])
        .output()
        .unwrap();
    assert_eq!(o.status.code(), Some(2));
    let err = String::from_utf8_lossy(&o.stderr);
    assert!(err.contains("--frame") && err.contains("eci"), "{err}");
}
