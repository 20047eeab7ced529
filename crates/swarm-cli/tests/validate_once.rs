//! A CLI `run` validates its scenario once and draws the deputies' drag properties once: the
//! plan is built once and everything after it reads the plan (`swarm_core::instrument` counts).
//! Alone in its test binary, so no other test moves the process-wide counters.

use swarm_core::instrument::{drag_draws, validations};

#[test]
fn a_cli_run_validates_once_and_draws_drag_properties_once() {
    let dir = tempfile::tempdir().unwrap();
    // A heterogeneous swarm with re-burns: drawn drag properties, the chief's mean, a schedule.
    let example = std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("../../examples");
    let text = std::fs::read_to_string(example.join("heterogeneous.toml"))
        .unwrap()
        .replace("orbits = 500.0", "orbits = 1.5")
        .replace("deputies = 500", "deputies = 20");
    let path = dir.path().join("s.toml");
    std::fs::write(&path, text).unwrap();
    let out = dir.path().join("o");
    let (v0, d0) = (validations(), drag_draws());
    let code = swarm_cli::run_cli([
        "swarm-cli",
        "run",
        path.to_str().unwrap(),
        "--out",
        out.to_str().unwrap(),
        "--keep-trajectories",
        "--quiet",
    ]);
    assert_eq!(code, 0);
    assert!(out.join("summary.json").exists() && out.join("burns.csv").exists());
    assert_eq!(validations() - v0, 1, "validations of one CLI run");
    assert_eq!(drag_draws() - d0, 1, "drag draws of one CLI run");
}
