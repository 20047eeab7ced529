//! The Adams deputy stepper in multi-burn runs (Morgan et al., Section V.B): after each re-burn
//! its history restarts from the Runge-Kutta integrator (propagation/block.rs), and the run
//! agrees with the DOP853 path and with a tight reference.

use swarm_core::propagation::DeputyStepper;
use swarm_tests::{max_position_gap_m, run_with_reburns};

/// examples/multiburn.toml (J2 + drag, Eq. 41 re-burns) cut to 10 orbits, with a re-burn at
/// both equator crossings: 20 restarts of the Adams history per deputy.
const MULTIBURN: &str = r#"
[chief]
altitude_km = 500.0
inclination_deg = 45.0
true_anomaly_deg = 45.0
[dynamics]
model = "j2_drag"
[integrator]
rtol = 1e-10
atol = 1e-7
[output]
orbits = 10.0
samples_per_orbit = 60
[swarm]
deputies = 24
sigma_m = 500.0
seed = 1
[guidance]
law = "j2_energy_matching"
[drag]
cd = 2.2
area_m2 = 0.01
mass_kg = 0.1
[maneuvers]
law = "j2_energy_matching"
schedule = "argument_of_latitude"
theta_deg = [0.0, 180.0]
every_orbits = 1
"#;

/// Adams (order 10, one step per sample, the nominal settings) and DOP853 at the scenario's
/// tolerances against DOP853 at rtol 1e-13: the same burn times (they come from the chief),
/// and positions within 2e-4 m over 10 orbits. That bound is the DOP853 path's own accuracy
/// at these tolerances (docs/BENCHMARKS.md section 6: 1.4e-4 m over 50 orbits with drag and
/// re-burns, measured by `examples/adams_burns_study.rs`), so Adams must be as accurate as
/// the path it replaces; the re-burns' delta-V agree to 1e-8 m/s (a re-burn is ~2e-4 m/s).
#[test]
fn adams_with_reburns_agrees_with_dop853_and_the_reference() {
    let (reference, _) = run_with_reburns(MULTIBURN, 24, |s| {
        s.deputy_stepper = DeputyStepper::Method;
        (s.rtol, s.atol, s.chief_tol) = (1e-13, 1e-10, 1e-13);
    });
    let (dop853, _) = run_with_reburns(MULTIBURN, 24, |s| {
        s.deputy_stepper = DeputyStepper::Method;
    });
    let (adams, _) = run_with_reburns(MULTIBURN, 24, |s| {
        s.deputy_stepper = DeputyStepper::AdamsPece {
            order: 10,
            steps_per_sample: 1,
        };
    });
    assert_eq!(reference.burns.len(), 24 * 20);
    for run in [&dop853, &adams] {
        assert_eq!(run.burns.len(), reference.burns.len());
        for (a, b) in run.burns.iter().zip(&reference.burns) {
            assert_eq!((a.t_s, a.deputy), (b.t_s, b.deputy));
            for k in 0..3 {
                assert!((a.delta_v_m_s[k] - b.delta_v_m_s[k]).abs() < 1e-8);
            }
        }
    }
    let (e_adams, e_dop853) = (
        max_position_gap_m(&adams, &reference),
        max_position_gap_m(&dop853, &reference),
    );
    eprintln!("max position error: adams {e_adams:.3e} m, dop853 {e_dop853:.3e} m");
    assert!(e_adams < 2e-4, "adams {e_adams} m");
    assert!(e_dop853 < 2e-4, "dop853 {e_dop853} m");
    // And so to each other within the sum of the two bounds.
    assert!(max_position_gap_m(&adams, &dop853) < 4e-4);
}
