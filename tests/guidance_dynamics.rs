//! The guidance laws' defining properties, shown by propagating the swarms they initialise
//! (the algebraic properties are unit tests in `swarm_core::guidance`):
//! - Eqs. 14 and 17 put deputies on PROs centred on the chief (zero x and y offsets of Eq. 4);
//!   Eq. 5 does not;
//! - Eq. 22 removes the secular growth of the cross-track motion that Eq. 14 leaves under J2;
//! - the energy-matched laws remove the drift of their linear laws (Eq. 13 vs Eq. 5 without J2,
//!   Eq. 41 vs Eq. 17 with J2).

use swarm_core::experiment::run_experiment;
use swarm_core::propagation::Trajectory;
use swarm_core::scenario::parse_scenario;

fn scenario(law: &str, model: &str, orbits: f64, samples: u32, deputies: usize) -> String {
    format!(
        "[chief]\naltitude_km = 500.0\ninclination_deg = 45.0\ntrue_anomaly_deg = 45.0\n\
         [dynamics]\nmodel = \"{model}\"\n[integrator]\nrtol = 1e-11\natol = 1e-8\n\
         [output]\norbits = {orbits}\nsamples_per_orbit = {samples}\n\
         [swarm]\ndeputies = {deputies}\nsigma_m = 500.0\nseed = 3\n[guidance]\nlaw = \"{law}\"\n"
    )
}

fn run(law: &str, model: &str, orbits: f64, samples: u32, deputies: usize) -> (Trajectory, f64) {
    let s = parse_scenario(&scenario(law, model, orbits, samples, deputies)).unwrap();
    let mut t = Trajectory::default();
    let out = run_experiment(&s, Some(&mut t), &mut |_| true).unwrap();
    (t, out.summary.drift_rate_m_per_orbit)
}

/// Largest offset of a relative orbit's centre over the first orbit, relative to its size:
/// max over deputies of |mean x| + |mean y| divided by the deputy's along-track half-span.
fn worst_centre_offset(t: &Trajectory, samples_per_orbit: usize) -> f64 {
    let mut worst: f64 = 0.0;
    for j in 0..t.n_deputies {
        let (mut mx, mut my, mut lo, mut hi) = (0.0, 0.0, f64::INFINITY, f64::NEG_INFINITY);
        for k in 0..samples_per_orbit {
            let s = t.deputy(k, j);
            mx += s[0] / samples_per_orbit as f64;
            my += s[1] / samples_per_orbit as f64;
            lo = lo.min(s[1]);
            hi = hi.max(s[1]);
        }
        worst = worst.max((mx.abs() + my.abs()) / (0.5 * (hi - lo)).max(1.0));
    }
    worst
}

#[test]
fn concentric_pro_laws_centre_the_relative_orbits() {
    // Keplerian dynamics, one orbit sampled 600 times: the centre of each PRO is within 0.5 %
    // of its size for Eqs. 14 and 17 (the remainder is Eq. 14's linearisation, O(|l| / r));
    // Eq. 5 leaves the centres where the deputies were deployed (offsets of order 1).
    let (t14, _) = run("hcw_concentric_pro", "kepler", 1.0, 600, 50);
    let (t17, _) = run("energy_concentric_pro", "kepler", 1.0, 600, 50);
    let (t5, _) = run("hcw_period_matching", "kepler", 1.0, 600, 50);
    let (c14, c17, c5) = (
        worst_centre_offset(&t14, 600),
        worst_centre_offset(&t17, 600),
        worst_centre_offset(&t5, 600),
    );
    println!("centre offsets: Eq. 14 {c14:.2e}, Eq. 17 {c17:.2e}, Eq. 5 {c5:.2e}");
    assert!(c14 < 5e-3 && c17 < 5e-3, "{c14} {c17}");
    assert!(c5 > 0.1, "{c5}");
}

/// Mean over deputies of |(max |z| in the last orbit) / (max |z| in the first orbit) - 1|: the
/// secular change of the cross-track amplitude (it can grow or shrink, depending on the phase
/// of the node drift against the initial cross-track motion).
fn crosstrack_growth(t: &Trajectory, spo: usize) -> f64 {
    let last = t.t_s.len() - spo;
    let mut sum = 0.0;
    for j in 0..t.n_deputies {
        let first_max = (0..spo)
            .map(|k| t.deputy(k, j)[2].abs())
            .fold(0.0, f64::max);
        let last_max = (last..t.t_s.len())
            .map(|k| t.deputy(k, j)[2].abs())
            .fold(0.0, f64::max);
        sum += (last_max / first_max.max(1.0) - 1.0).abs();
    }
    sum / t.n_deputies as f64
}

#[test]
fn eq22_removes_the_crosstrack_growth_of_eq14() {
    // 60 orbits under J2: with Eq. 14 the cross-track amplitude grows (the deputies' nodes
    // drift apart, Eqs. 18-19); Eq. 22 phases the cross-track motion as Eq. 20 demands.
    let (t14, _) = run("hcw_concentric_pro", "j2", 60.0, 60, 50);
    let (t22, _) = run("hcw_concentric_pro_crosstrack", "j2", 60.0, 60, 50);
    let (g14, g22) = (crosstrack_growth(&t14, 60), crosstrack_growth(&t22, 60));
    println!("mean cross-track amplitude change after 60 orbits: Eq. 14 {g14:.3}, Eq. 22 {g22:.4}");
    assert!(g14 > 0.05, "Eq. 14 should change the amplitude: {g14}");
    assert!(g22 < 0.1 * g14, "Eq. 14 {g14}, Eq. 22 {g22}");
}

#[test]
fn energy_matching_removes_the_drift_of_the_linear_laws() {
    // Without J2, Eq. 13 (Keplerian energy matching) leaves no drift but the integration's;
    // Eq. 5 drifts through its linearisation.
    let (_, d5) = run("hcw_period_matching", "kepler", 20.0, 60, 50);
    let (_, d13) = run("energy_period_matching", "kepler", 20.0, 60, 50);
    println!("Kepler drift rates: Eq. 5 {d5:.3e}, Eq. 13 {d13:.3e} m/orbit");
    assert!(d13 < 1e-2 * d5, "{d13} vs {d5}");
    // With J2, Eq. 41 (J2 energy matching) drifts 3 orders of magnitude less than Eq. 17.
    let (_, d17) = run("energy_concentric_pro", "j2", 20.0, 60, 50);
    let (_, d41) = run("j2_energy_matching", "j2", 20.0, 60, 50);
    println!("J2 drift rates: Eq. 17 {d17:.3e}, Eq. 41 {d41:.3e} m/orbit");
    assert!(d41 < 1e-2 * d17, "{d41} vs {d17}");
}
