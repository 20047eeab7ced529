//! Morgan et al. Table 3 at i = 90 deg, Eq. 41: our drift, pinned over two seeds (issue 15,
//! item 4; docs/REPRODUCTION.md, "The exception: Table 3, i = 90 deg, Eq. 41").
//!
//! The paper prints 5.81 mm/orbit; we measure 1.98 +- 0.06 over five seeds, and an independent
//! implementation (numpy/scipy, DOP853 at 1e-12, numpy's default generator with seed 0, the
//! drift as max |y|) 2.02. The scenario is `examples/inclination.toml`'s point at 90 deg.

use swarm_core::experiment::run_experiment;
use swarm_core::scenario::parse_scenario;

/// The drift rate [m/orbit] of Table 3's Eq. 41 swarm at i = 90 deg with `seed`.
fn drift_rate(seed: u64) -> f64 {
    let text = format!(
        "[chief]\naltitude_km = 500.0\neccentricity = 0.0\ninclination_deg = 90.0\n\
         true_anomaly_deg = 45.0\n[dynamics]\nmodel = \"j2\"\n\
         [integrator]\nmethod = \"dop853\"\nrtol = 1e-10\natol = 1e-7\n\
         [output]\norbits = 500.0\nsamples_per_orbit = 60\n\
         [swarm]\ndeputies = 500\nsigma_m = 500.0\nseed = {seed}\n\
         [guidance]\nlaw = \"j2_energy_matching\"\n[metrics]\ncollision_distance_m = 1.0\n"
    );
    let s = parse_scenario(&text).unwrap();
    run_experiment(&s, None, &mut |_| true)
        .unwrap()
        .summary
        .drift_rate_m_per_orbit
}

/// Seeds 1 and 2 give the drifts measured when this test was written (1.926 and 1.921
/// mm/orbit, to 1e-9: the same numbers on any thread count and CPU), less than half the
/// paper's 5.81 mm/orbit and within three of our seed-to-seed standard deviations (0.063
/// mm/orbit over five seeds) of the independent implementation's 2.02.
#[test]
fn table3_at_90_deg_drift_is_pinned() {
    for (seed, want) in [(1, 1.925958751625445e-3), (2, 1.9209176798628165e-3)] {
        let got = drift_rate(seed);
        println!("seed {seed}: {got:e} m/orbit");
        assert!(
            (got / want - 1.0).abs() < 1e-9,
            "seed {seed}: {got:e}, pinned {want:e}"
        );
        assert!(got < 0.5 * 5.81e-3, "seed {seed}: {got:e}");
        assert!(
            (got - 2.02e-3).abs() < 3.0 * 0.063e-3,
            "seed {seed}: {got:e}"
        );
    }
}
