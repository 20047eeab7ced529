//! Multi-burn guidance (Morgan et al., Section V.B) and heterogeneous drag, end to end:
//! - re-burns happen where the chief's argument of latitude crosses the scheduled values;
//! - without drag, every re-burn of Eq. 41 leaves each deputy with the chief's J2 energy, and the
//!   re-burns cost far less than under drag;
//! - a heterogeneous swarm whose coefficients are all equal gives the homogeneous numbers;
//! - the numbers are identical on any thread count.

use std::f64::consts::PI;
use swarm_core::dynamics::{ChiefDynamics, GravityField};
use swarm_core::experiment::{run_experiment, RunOutput};
use swarm_core::guidance::{chief_energy_m2_s2, deputy_energy_m2_s2};
use swarm_core::propagation::Trajectory;
use swarm_core::scenario::{parse_scenario, Scenario};

/// A small multi-burn run at the paper's nominal chief (theta0 = 45 deg).
fn scenario(model: &str, orbits: f64, extra: &str) -> Scenario {
    let text = format!(
        "[chief]\naltitude_km = 500.0\ninclination_deg = 45.0\ntrue_anomaly_deg = 45.0\n\
         [dynamics]\nmodel = \"{model}\"\n[integrator]\nrtol = 1e-11\natol = 1e-8\n\
         [output]\norbits = {orbits}\nsamples_per_orbit = 30\n\
         [swarm]\ndeputies = 40\nsigma_m = 500.0\nseed = 5\n\
         [guidance]\nlaw = \"j2_energy_matching\"\n{extra}"
    );
    parse_scenario(&text).unwrap()
}

fn run(s: &Scenario) -> (RunOutput, Trajectory) {
    let mut t = Trajectory::default();
    let out = run_experiment(s, Some(&mut t), &mut |_| true).unwrap();
    (out, t)
}

/// Burns at theta = k pi land on the equator: the chief's argument of latitude at each burn is
/// within theta' x `BURN_TIME_TOL_S` (1.1e-3 rad/s x 1e-7 s = 1.1e-10 rad) of k pi, plus the rounding of theta itself
/// (~40 rad after 6 orbits, 1e-14 relative): 1e-9 rad bounds both. Every deputy burns at every
/// crossing, and the crossings are half a nodal period apart.
#[test]
fn burns_happen_where_the_chief_crosses_the_equator() {
    let s = scenario(
        "j2_drag",
        6.0,
        "[maneuvers]\ntheta_deg = [0.0, 180.0]\n[drag]\n",
    );
    let (out, t) = run(&s);
    let m = out.summary.maneuvers.as_ref().unwrap();
    // theta0 = 45 deg: crossings at 180, 360, ..., up to 45 + 6 x 360 deg: 12 of them.
    assert_eq!(m.burn_epochs, 12);
    assert_eq!(m.burns, 12 * 40);
    let mut epochs: Vec<f64> = t.burns.iter().map(|b| b.t_s).collect();
    epochs.dedup();
    assert_eq!(epochs.len(), 12);
    for b in &t.burns {
        let off = (b.chief_theta_rad / PI).round() * PI - b.chief_theta_rad;
        assert!(
            off.abs() < 1e-9,
            "burn at t = {}: theta off by {off} rad",
            b.t_s
        );
    }
    // The first burn: theta from 45 to 180 deg at about 1.1e-3 rad/s.
    let period = out.summary.period_s;
    assert!(
        (epochs[0] / period - 135.0 / 360.0).abs() < 0.01,
        "{}",
        epochs[0]
    );
    for w in epochs.windows(2) {
        assert!(((w[1] - w[0]) / period - 0.5).abs() < 0.01);
    }
}

/// Without drag the J2 energy is conserved between burns, and each re-burn of Eq. 41 restores
/// the chief's energy exactly (to rounding: |E| ~ 2.9e7 m^2/s^2, 1e-6 m^2/s^2 is 3e-14 of it).
/// The sample at a burn time holds the state before the burn; the burn's delta-V gives the
/// state after it.
#[test]
fn without_drag_every_reburn_matches_the_chiefs_energy() {
    let s = scenario("j2", 4.0, "[maneuvers]\n");
    // Samples at the burn times: the burns of a first run.
    let (_, first) = run(&s);
    let mut times: Vec<f64> = first.burns.iter().map(|b| b.t_s).collect();
    times.dedup();
    assert_eq!(times.len(), 4);
    let plan = swarm_core::plan::RunPlan::new(&s).unwrap();
    let common = &plan.shared;
    let initial = swarm_core::experiment::initial_swarm(&plan).unwrap();
    let problem = swarm_core::experiment::swarm_problem(&plan, &initial);
    let mut sample_times = times.clone();
    sample_times.push(common.times.end_s());
    let mut t = Trajectory::default();
    let mut reburns = plan.reburn_hook().unwrap();
    swarm_core::propagation::propagate_swarm_with_impulses(
        &problem,
        Some(&mut reburns),
        &common.settings,
        &sample_times,
        &mut t,
    )
    .unwrap();
    assert_eq!(
        t.burns, first.burns,
        "the burns do not depend on the samples"
    );
    let field = GravityField::earth(swarm_core::dynamics::Gravity::J2);
    let chief = ChiefDynamics { field, drag: None };
    let mut worst: f64 = 0.0;
    for (k, tb) in times.iter().enumerate() {
        let f = chief.frame(&t.chief[k]).unwrap();
        let e_chief = chief_energy_m2_s2(&field, &f);
        for b in t.burns.iter().filter(|b| b.t_s == *tb) {
            let s = t.deputy(k, b.deputy);
            let p = [s[0], s[1], s[2]];
            let before = [s[3], s[4], s[5]];
            let after = [
                s[3] + b.delta_v_m_s[0],
                s[4] + b.delta_v_m_s[1],
                s[5] + b.delta_v_m_s[2],
            ];
            // Energy is conserved since the last burn (J2 only): already nearly matched.
            let drift = deputy_energy_m2_s2(&field, &f, &p, &before) - e_chief;
            assert!(drift.abs() < 1e-3, "deputy {}: {drift} m^2/s^2", b.deputy);
            let d = deputy_energy_m2_s2(&field, &f, &p, &after) - e_chief;
            worst = worst.max(d.abs());
        }
    }
    assert!(
        worst < 1e-6,
        "energy mismatch after a re-burn: {worst} m^2/s^2"
    );
}

/// The re-burns fight drag: without it they only re-aim the velocity of Eq. 34 at the deputy's
/// new position, which costs much less. The first re-burn moves every deputy from the geometry
/// of the burn at theta0 = 45 deg to that of theta = 0 and costs about the same either way; the
/// comparison is of the re-burns after it (docs/REPRODUCTION.md has the nominal swarm over 500
/// orbits).
#[test]
fn reburns_cost_far_less_without_drag() {
    let steady = |model: &str| {
        let (out, t) = run(&scenario(model, 10.0, "[maneuvers]\n"));
        let first = t.burns[0].t_s;
        let later: Vec<f64> = t
            .burns
            .iter()
            .filter(|b| b.t_s > first)
            .map(|b| b.delta_v_m_s.iter().map(|c| c.abs()).sum::<f64>())
            .collect();
        assert_eq!(later.len(), 9 * 40);
        let all = out.summary.maneuvers.unwrap().delta_v_per_burn_mean_m_s;
        (later.iter().sum::<f64>() / later.len() as f64, all)
    };
    let ((j2, j2_all), (drag, drag_all)) = (steady("j2"), steady("j2_drag"));
    eprintln!(
        "mean delta-V per re-burn after the first: J2 {j2:.3e} m/s, J2 + drag {drag:.3e} m/s \
         (all re-burns: {j2_all:.3e}, {drag_all:.3e})"
    );
    assert!(j2 < 0.1 * drag, "J2 {j2:e} vs J2 + drag {drag:e} m/s");
}

/// Drawing the drag properties with zero spread is the homogeneous swarm, number for number.
#[test]
fn heterogeneous_drag_with_equal_coefficients_is_the_homogeneous_swarm() {
    let homogeneous = scenario("j2_drag", 5.0, "[maneuvers]\n[drag]\ncd = 2.0\n");
    let drawn = scenario(
        "j2_drag",
        5.0,
        "[maneuvers]\n[drag]\ncd = 2.0\ncd_sigma = 0.0\narea_sigma_m2 = 0.0\nmass_sigma_kg = 0.0\n",
    );
    let (a, ta) = run(&homogeneous);
    let (b, tb) = run(&drawn);
    assert_eq!(ta, tb);
    let strip = |mut s: swarm_core::experiment::Summary| {
        s.wall_time_s = 0.0;
        s.metrics_time_s = 0.0;
        s
    };
    assert_eq!(strip(a.summary), strip(b.summary));
    assert_eq!(
        a.deputy_half_cd_a_over_m_m2_kg,
        b.deputy_half_cd_a_over_m_m2_kg
    );
    // With a spread, the deputies differ and the chief flies their mean.
    let spread = scenario("j2_drag", 1.0, "[maneuvers]\n[drag]\ncd_sigma = 0.2\n");
    let (c, _) = run(&spread);
    let b = &c.deputy_half_cd_a_over_m_m2_kg;
    let mean = b.iter().sum::<f64>() / b.len() as f64;
    assert!(b.iter().any(|x| (x - mean).abs() > 1e-3));
    let chief = c.summary.chief_half_cd_a_over_m_m2_kg.unwrap();
    assert!((chief - mean).abs() < 1e-15);
}

#[test]
fn multiburn_numbers_are_identical_on_one_and_two_threads() {
    let s = scenario(
        "j2_drag",
        3.0,
        "[maneuvers]\ntheta_deg = [0.0, 180.0]\n[drag]\ncd_sigma = 0.1\n",
    );
    let pool = |n| {
        rayon::ThreadPoolBuilder::new()
            .num_threads(n)
            .build()
            .unwrap()
    };
    let (a, ta) = pool(1).install(|| run(&s));
    let (b, tb) = pool(2).install(|| run(&s));
    assert_eq!(ta, tb);
    assert_eq!(a.reburns, b.reburns);
}
