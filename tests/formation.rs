//! Formation design and control after Vadali et al., end to end against the inertial J2 truth
//! model (`swarm_core::dynamics::InertialBodies`, through `propagate_inertial` and the
//! closed-loop simulation):
//! - the mean elements of a truth trajectory stay constant up to O(J2^2) and drift at the
//!   secular rates; the first-order round trip is O(J2^2);
//! - the unit-sphere relative motion (Eqs. 1-3) is exact;
//! - a 1 km PCO at i* = 49.11 deg stays on its circle (Fig. 1), at 90 deg it precesses (Fig. 2)
//!   at the rate of Eq. 36;
//! - the LQR's Riccati solution matches SciPy (fixture `tests/reference/care_hcw.txt`);
//! - the closed loop tracks its reference and costs what Eq. 66 predicts; fuel balancing
//!   balances; radial thrust and the missing filter cost more.
//!
//! Run with `cargo test --release -p swarm-tests --test formation -- --nocapture` to see the
//! measured numbers.

use std::f64::consts::TAU;
use swarm_core::control::care::{care_residual, solve_care, DMatrix};
use swarm_core::control::filter::{FilterKind, ReferenceBias};
use swarm_core::control::lqr::{hcw_matrices, paper_weights, LqrWeights};
use swarm_core::control::reference::ForcingPhase;
use swarm_core::control::scenario::parse_formation_scenario;
use swarm_core::control::simulation::{
    ControlSettings, FormationSimulation, PhaseRate, SimulationResult,
};
use swarm_core::dynamics::{ChiefDynamics, InertialBodies, RelativeModel};
use swarm_core::formation::averaging::keplerian_lvlh_state;
use swarm_core::formation::brouwer::osculating_to_mean_first_order;
use swarm_core::formation::elements::wrap_pi;
use swarm_core::formation::frequency::{pco_mismatch_rad_s, special_inclinations_rad};
use swarm_core::formation::geometry::{unit_sphere_position_m, SpherePoint};
use swarm_core::formation::pco::{gravity_field, lvlh_state, pco_formation, PcoFormation};
use swarm_core::formation::{
    mean_to_osculating, osculating_to_mean, secular_rates, J2Model, OrbitElements, PcoDesign,
    RateMatching,
};
use swarm_core::frames::{eci_to_hybrid, CartesianState};
use swarm_core::integrate::{DenseOutput, ErrorNorm, Integrator, IntegratorOptions, Method};
use swarm_core::propagation::{
    propagate_inertial, DeputyDynamics, PropagationSettings, SwarmProblem, Trajectory,
};

const DAY_S: f64 = 86400.0;

fn period_s(a_m: f64) -> f64 {
    TAU * (a_m.powi(3) / J2Model::EARTH.mu_m3_s2).sqrt()
}

/// ECI states of several bodies propagated together by the truth model (J2, no drag), sampled at
/// `times`: `[sample][body]`.
fn truth_eci(states: &[CartesianState], times: &[f64]) -> Vec<Vec<CartesianState>> {
    let model = J2Model::EARTH;
    let bodies = InertialBodies {
        field: gravity_field(&model),
        drag: vec![None; states.len()],
    };
    let mut opts = IntegratorOptions::new(Method::Dop853, 1e-13, 1e-7);
    opts.norm = ErrorNorm::MaxGroupRms { group: 6 };
    let mut integ = Integrator::new(bodies, Method::Dop853, opts).unwrap();
    let y0: Vec<f64> = states.iter().flat_map(|s| s.to_array()).collect();
    integ.reset(0.0, &y0).unwrap();
    let mut out = vec![Vec::new(); times.len()];
    let mut next = 0;
    let t_end = times[times.len() - 1];
    let outcome = integ.advance(t_end, t_end, times, &mut next, &[], &mut |k, _, y| {
        out[k] = y
            .as_chunks::<6>()
            .0
            .iter()
            .map(CartesianState::from_array)
            .collect();
    });
    assert!(outcome.is_ok(), "{outcome}");
    out
}

// ---------------------------------------------------------------------------------------------
// Mean elements.

/// Peak-to-peak of a series.
fn ptp(v: &[f64]) -> f64 {
    let (lo, hi) = v
        .iter()
        .fold((f64::INFINITY, f64::NEG_INFINITY), |(a, b), x| {
            (a.min(*x), b.max(*x))
        });
    hi - lo
}

/// Least-squares slope of `y` against `t`.
fn slope(t: &[f64], y: &[f64]) -> f64 {
    let n = t.len() as f64;
    let (mt, my) = (t.iter().sum::<f64>() / n, y.iter().sum::<f64>() / n);
    let num: f64 = t.iter().zip(y).map(|(a, b)| (a - mt) * (b - my)).sum();
    let den: f64 = t.iter().map(|a| (a - mt).powi(2)).sum();
    num / den
}

/// The osculating elements of a truth trajectory, mapped to mean elements, are constant up to
/// O(J2^2) (a, e, i) and drift at the secular rates (Omega, lambda); the osculating ones vary
/// by O(J2). Near-circular and eccentric orbits, prograde and retrograde.
#[test]
fn mean_elements_of_the_truth_are_constant() {
    let model = J2Model::EARTH;
    for (e, inc_deg) in [(0.0, 49.11), (1e-3, 70.0), (0.1, 98.0)] {
        let mean0 = OrbitElements {
            a_m: if e > 0.05 { 8.0e6 } else { 7.1e6 },
            e,
            inc_rad: f64::to_radians(inc_deg),
            raan_rad: 0.4,
            argp_rad: 1.0,
            mean_anomaly_rad: 0.3,
        };
        let osc0 = mean_to_osculating(&mean0, &model).unwrap();
        let period = period_s(mean0.a_m);
        let times: Vec<f64> = (0..=300)
            .map(|k| f64::from(k) * 3.0 * period / 300.0)
            .collect();
        let traj = truth_eci(&[osc0.to_eci(model.mu_m3_s2)], &times);
        let (mut a_osc, mut a_mean, mut i_mean, mut q_mean) = (vec![], vec![], vec![], vec![]);
        let (mut node, mut lam) = (vec![], vec![]);
        let mut lam_prev = mean0.mean_argument_of_latitude_rad();
        for s in &traj {
            let osc = OrbitElements::from_eci(&s[0], model.mu_m3_s2);
            let m = osculating_to_mean(&osc, &model).unwrap();
            a_osc.push(osc.a_m);
            a_mean.push(m.a_m);
            i_mean.push(m.inc_rad);
            q_mean.push(m.e);
            node.push(m.raan_rad);
            let l = lam_prev + wrap_pi(m.mean_argument_of_latitude_rad() - lam_prev);
            lam.push(l);
            lam_prev = l;
        }
        let r = secular_rates(&mean0, &model);
        let node_rate = slope(&times, &node);
        let lam_rate = slope(&times, &lam);
        println!(
            "e {e} i {inc_deg}: osc a ptp {:.1} m, mean a ptp {:.3} m, mean i ptp {:.2e} rad, \
             mean e ptp {:.2e}; node rate {:.6e} vs {:.6e}, lambda rate - n {:.6e} vs {:.6e}",
            ptp(&a_osc),
            ptp(&a_mean),
            ptp(&i_mean),
            ptp(&q_mean),
            node_rate,
            r.raan_rad_s,
            lam_rate - r.n_rad_s,
            r.lambda_rad_s() - r.n_rad_s
        );
        // The first-order theory leaves the second-order short-period terms, O(J2^2) a: J2^2 a
        // = 8 m, measured 3 m at 49 deg and 21-35 m at 70-98 deg (whatever e); the osculating a
        // oscillates by O(J2) a ~ 10-16 km. The chief's and a deputy's residuals are nearly the
        // same function, so the relative state sees O(J2^2 rho) ~ 1 mm of them.
        const MEAN_A_M: f64 = 50.0;
        assert!(ptp(&a_mean) < MEAN_A_M);
        assert!(ptp(&a_osc) > 100.0 * MEAN_A_M);
        // O(J2^2) in angles and e.
        const MEAN_ANGLE_RAD: f64 = 5e-6;
        assert!(ptp(&i_mean) < MEAN_ANGLE_RAD);
        assert!(ptp(&q_mean) < MEAN_ANGLE_RAD);
        // The secular rates are first order: their J2 part is right to O(J2), i.e. 1 %.
        const RATE_REL: f64 = 1e-2;
        assert!((node_rate - r.raan_rad_s).abs() < RATE_REL * r.raan_rad_s.abs());
        let j2_part = r.lambda_rad_s() - r.n_rad_s;
        assert!((lam_rate - r.lambda_rad_s()).abs() < RATE_REL * j2_part.abs());
    }
}

/// Schaub's first-order inverse round-trips mean -> osculating -> mean to O(J2^2): halving J2
/// divides the error by four.
#[test]
fn first_order_round_trip_is_second_order() {
    let error = |j2: f64| {
        let model = J2Model {
            j2,
            ..J2Model::EARTH
        };
        let mut worst: f64 = 0.0;
        for (e, inc) in [(0.0, 49.11), (0.01, 70.0), (0.2, 30.0)] {
            for k in 0..8 {
                let mean = OrbitElements {
                    a_m: 7.1e6,
                    e,
                    inc_rad: f64::to_radians(inc),
                    raan_rad: 0.3,
                    argp_rad: 2.0,
                    mean_anomaly_rad: 0.8 * f64::from(k),
                };
                let osc = mean_to_osculating(&mean, &model).unwrap();
                let back = osculating_to_mean_first_order(&osc, &model).unwrap();
                let (x, y) = (mean.to_nonsingular(), back.to_nonsingular());
                worst = worst.max(((x[0] - y[0]) / x[0]).abs());
                for i in [1, 2, 5] {
                    worst = worst.max(wrap_pi(x[i] - y[i]).abs());
                }
                for i in [3, 4] {
                    worst = worst.max((x[i] - y[i]).abs());
                }
            }
        }
        worst
    };
    let j2 = J2Model::EARTH.j2;
    let (e1, e2) = (error(j2), error(0.5 * j2));
    println!(
        "first-order round trip: {e1:.3e} (J2), {e2:.3e} (J2/2), ratio {:.2}, /J2^2 {:.2}",
        e1 / e2,
        e1 / (j2 * j2)
    );
    // Second order: the ratio is 4 (3 to 5 allows the O(J2^3) part).
    assert!((3.0..5.0).contains(&(e1 / e2)), "ratio {}", e1 / e2);
    // And the constant is of order one.
    assert!(e1 < 10.0 * j2 * j2);
}

// ---------------------------------------------------------------------------------------------
// Geometry.

/// Eqs. 1-3 are the exact LVLH position for large element differences.
#[test]
fn unit_sphere_equations_are_exact() {
    let mu = J2Model::EARTH.mu_m3_s2;
    for (di, dnode, dth) in [(0.1, 0.2, 0.3), (-0.5, 1.0, -2.0), (1e-4, -3e-4, 2e-4)] {
        let c = OrbitElements {
            a_m: 7.1e6,
            e: 0.05,
            inc_rad: 0.9,
            raan_rad: 0.4,
            argp_rad: 1.1,
            mean_anomaly_rad: 2.0,
        };
        let d = OrbitElements {
            a_m: 7.3e6,
            e: 0.01,
            inc_rad: 0.9 + di,
            raan_rad: 0.4 + dnode,
            argp_rad: 1.1 + dth,
            mean_anomaly_rad: 0.5,
        };
        let (sc, sd) = (c.to_eci(mu), d.to_eci(mu));
        let x = eci_to_hybrid(&sc);
        let xd = eci_to_hybrid(&sd);
        let exact = keplerian_lvlh_state(&sc, &sd);
        let p = unit_sphere_position_m(
            &SpherePoint {
                r_m: x[0],
                inc_rad: x[4],
                argl_rad: x[5],
            },
            &SpherePoint {
                r_m: xd[0],
                inc_rad: xd[4],
                argl_rad: xd[5],
            },
            xd[3] - x[3],
        );
        // Round-off of 7e6 m vectors.
        const EXACT_M: f64 = 1e-6;
        for k in 0..3 {
            assert!(
                (p[k] - exact[k]).abs() < EXACT_M,
                "{k}: {} vs {}",
                p[k],
                exact[k]
            );
        }
    }
}

// ---------------------------------------------------------------------------------------------
// Frequency matching: Figs. 1-3.

/// The chief of the paper's simulations: mean a = 7100 km, circular.
fn paper_chief(inc_deg: f64) -> OrbitElements {
    OrbitElements {
        raan_rad: 0.5,
        ..OrbitElements::circular(7.1e6, inc_deg.to_radians())
    }
}

/// Least-squares fit of `a cos(w t) + b sin(w t) + c` to `(t, v)`; returns `(a, b, c)`.
fn fit_harmonic(t: &[f64], v: &[f64], w: f64) -> [f64; 3] {
    let mut m = [[0.0; 3]; 3];
    let mut r = [0.0; 3];
    for (ti, vi) in t.iter().zip(v) {
        let f = [(w * ti).cos(), (w * ti).sin(), 1.0];
        for i in 0..3 {
            r[i] += f[i] * vi;
            for j in 0..3 {
                m[i][j] += f[i] * f[j];
            }
        }
    }
    // Cramer's rule on the 3x3 normal equations.
    let det = |a: &[[f64; 3]; 3]| {
        a[0][0] * (a[1][1] * a[2][2] - a[1][2] * a[2][1])
            - a[0][1] * (a[1][0] * a[2][2] - a[1][2] * a[2][0])
            + a[0][2] * (a[1][0] * a[2][1] - a[1][1] * a[2][0])
    };
    let d = det(&m);
    let mut out = [0.0; 3];
    for k in 0..3 {
        let mut mk = m;
        for i in 0..3 {
            mk[i][k] = r[i];
        }
        out[k] = det(&mk) / d;
    }
    out
}

/// What a free-flying PCO does over `orbits`: per orbit, the along-track and cross-track phases
/// and amplitudes fitted at the in-plane frequency, and the largest distance from the circle.
struct PcoMotion {
    /// Drift of (cross-track phase - along-track phase) [rad/s] (least squares over orbits).
    phase_drift_rad_s: f64,
    /// Largest | sqrt(y^2 + z^2) - rho | [m].
    max_circle_error_m: f64,
    /// Cross-track amplitude of the last orbit over that of the first.
    z_amplitude_ratio: f64,
    /// The along-track drift of the fitted centre of y [m/s].
    y_centre_drift_m_s: f64,
}

fn free_pco_motion(formation: &PcoFormation, rho_m: f64, orbits: usize) -> PcoMotion {
    let model = J2Model::EARTH;
    let period = period_s(formation.chief.mean.a_m);
    let per_orbit = 120;
    let times: Vec<f64> = (0..=orbits * per_orbit)
        .map(|k| k as f64 * period / per_orbit as f64)
        .collect();
    let mut states = vec![formation.chief.eci];
    states.extend(formation.deputies.iter().map(|d| d.eci));
    let traj = truth_eci(&states, &times);
    let rel: Vec<[f64; 6]> = traj
        .iter()
        .map(|s| lvlh_state(&s[0], &s[1], &model).unwrap())
        .collect();
    let w = secular_rates(&formation.chief.mean, &model).mean_anomaly_rad_s;
    let (mut tc, mut dphase, mut amp_z, mut yc) = (vec![], vec![], vec![], vec![]);
    let mut prev = 0.0;
    for o in 0..orbits {
        let sl = o * per_orbit..(o + 1) * per_orbit;
        let t = &times[sl.clone()];
        let y: Vec<f64> = rel[sl.clone()].iter().map(|s| s[1]).collect();
        let z: Vec<f64> = rel[sl].iter().map(|s| s[2]).collect();
        let fy = fit_harmonic(t, &y, w);
        let fz = fit_harmonic(t, &z, w);
        let p_y = (-fy[1]).atan2(fy[0]);
        let p_z = fz[0].atan2(fz[1]);
        let d = prev + wrap_pi(p_z - p_y - prev);
        prev = d;
        tc.push(t[0] + 0.5 * period);
        dphase.push(d);
        amp_z.push(fz[0].hypot(fz[1]));
        yc.push(fy[2]);
    }
    let max_circle_error_m = rel
        .iter()
        .map(|s| (s[1].hypot(s[2]) - rho_m).abs())
        .fold(0.0, f64::max);
    PcoMotion {
        phase_drift_rad_s: slope(&tc, &dphase),
        max_circle_error_m,
        z_amplitude_ratio: amp_z[orbits - 1] / amp_z[0],
        y_centre_drift_m_s: slope(&tc, &yc),
    }
}

/// Fig. 1: a 1 km PCO with alpha0 = 0 at i* = 49.11 deg stays on its circle for 15 orbits;
/// Fig. 2: at i = 90 deg it precesses at the rate of Eq. 36; Fig. 3 (alpha0 = 45 deg at its i*,
/// 54.74 deg): no precession, but the cross-track amplitude follows Eq. 40.
#[test]
fn pco_precession_follows_the_frequency_mismatch() {
    let model = J2Model::EARTH;
    let rho = 1000.0;
    let (i_star_0, _) = special_inclinations_rad(0.0);
    let (i_star_45, _) = special_inclinations_rad(45f64.to_radians());
    for (inc, alpha_deg, matching) in [
        (i_star_0, 0.0f64, RateMatching::Eq31),
        (i_star_0, 0.0, RateMatching::Secular),
        (90f64.to_radians(), 0.0, RateMatching::Eq31),
        (i_star_45, 45.0, RateMatching::Eq31),
    ] {
        let chief = paper_chief(inc.to_degrees());
        let design = PcoDesign {
            rho_m: rho,
            alpha0_rad: alpha_deg.to_radians(),
        };
        let f = pco_formation(&chief, &[design], &model, matching).unwrap();
        let orbits = 15;
        let m = free_pco_motion(&f, rho, orbits);
        let predicted = pco_mismatch_rad_s(chief.a_m, inc, design.alpha0_rad, &model);
        let t_end = orbits as f64 * period_s(chief.a_m);
        let eq40 = swarm_core::formation::frequency::pco_cross_track_amplitude_eq40_m(
            rho,
            chief.a_m,
            inc,
            design.alpha0_rad,
            t_end - 0.5 * period_s(chief.a_m),
            &model,
        ) / swarm_core::formation::frequency::pco_cross_track_amplitude_eq40_m(
            rho,
            chief.a_m,
            inc,
            design.alpha0_rad,
            0.5 * period_s(chief.a_m),
            &model,
        );
        let deg_day = |r: f64| r.to_degrees() * DAY_S;
        println!(
            "i {:.2} deg alpha0 {alpha_deg} {matching:?}: phase drift {:.3} deg/day (Eq. 36: {:.3}), \
             max |rho_yz - rho| {:.2} m, z amplitude ratio {:.4} (Eq. 40: {:.4}), y centre drift {:.3} m/day",
            inc.to_degrees(),
            deg_day(m.phase_drift_rad_s),
            deg_day(predicted),
            m.max_circle_error_m,
            m.z_amplitude_ratio,
            eq40,
            m.y_centre_drift_m_s * DAY_S
        );
        // Eq. 40 is first order in J2 and exact in k t: 1e-3 covers the O(J2 rho) short-period
        // terms in the fitted amplitudes (measured <= 2e-4).
        const EQ40_RATIO: f64 = 1e-3;
        assert!((m.z_amplitude_ratio - eq40).abs() < EQ40_RATIO);
        // Eq. 31's rate matching leaves second-order along-track drift: measured 0.6 m/day.
        const Y_DRIFT_M_DAY: f64 = 2.0;
        assert!(m.y_centre_drift_m_s.abs() * DAY_S < Y_DRIFT_M_DAY);
        if predicted.abs() < 1e-12 {
            // Fig. 1: matched frequencies. The phase stays put to 1 % of the 90-deg precession
            // (measured 0.03-0.09 deg/day, from O(J2^2) rates and the slow decay of psi' of
            // Eq. 21).
            const MATCHED_DEG_DAY: f64 = 0.1;
            assert!(deg_day(m.phase_drift_rad_s).abs() < MATCHED_DEG_DAY);
            if alpha_deg == 0.0 {
                // The circle is kept to O(J2 rho) short-period terms (~1-2 m) plus the Eq. 40
                // growth (2.3 m after 15 orbits); measured 2.3-2.4 m.
                const CIRCLE_M: f64 = 5.0;
                assert!(m.max_circle_error_m < CIRCLE_M);
            }
        } else {
            // Fig. 2: Eq. 36 predicts the precession to first order and neglects the decay of
            // psi' over the day (Eq. 21, 1.4 %); measured within 0.6 %.
            const EQ36_REL: f64 = 2e-2;
            assert!((m.phase_drift_rad_s - predicted).abs() < EQ36_REL * predicted.abs());
            // Visibly precessing: the circle opens into an ellipse of +-rho sin(10.6 deg) / 2.
            const PRECESSING_M: f64 = 50.0;
            assert!(m.max_circle_error_m > PRECESSING_M);
        }
    }
}

/// The LVLH states of a PCO formation are in the convention of the propagators:
/// `propagate_inertial` started from `chief_hybrid` and `lvlh` flies the same trajectory as the
/// ECI states integrated directly.
#[test]
fn pco_states_feed_propagate_inertial() {
    let model = J2Model::EARTH;
    let chief = paper_chief(49.11);
    let designs: Vec<PcoDesign> = [0.0f64, 60.0]
        .iter()
        .map(|a| PcoDesign {
            rho_m: 1000.0,
            alpha0_rad: a.to_radians(),
        })
        .collect();
    let f = pco_formation(&chief, &designs, &model, RateMatching::Eq31).unwrap();
    let field = gravity_field(&model);
    let problem = SwarmProblem {
        chief0: f.chief_hybrid,
        chief_dynamics: ChiefDynamics { field, drag: None },
        deputy_dynamics: DeputyDynamics::Nonlinear(RelativeModel { field, drag: None }),
        deputies0: f.lvlh.clone(),
        deputy_half_cd_a_over_m_m2_kg: vec![0.0; designs.len()],
    };
    let period = period_s(chief.a_m);
    let settings = PropagationSettings {
        method: Method::Dop853,
        rtol: 1e-13,
        atol: 1e-7,
        chief_tol: 1e-13,
        fixed_step_s: period / 200.0,
        h_max_s: period / 4.0,
        block_size: 32,
        dense_output: DenseOutput::Method,
        window_samples: 60,
        deputy_stepper: Default::default(),
    };
    let times: Vec<f64> = (0..=40).map(|k| f64::from(k) * period / 20.0).collect();
    let mut traj = Trajectory::default();
    propagate_inertial(&problem, &settings, &times, &mut traj).unwrap();
    let mut states = vec![f.chief.eci];
    states.extend(f.deputies.iter().map(|d| d.eci));
    let direct = truth_eci(&states, &times);
    let mut worst: f64 = 0.0;
    for (k, s) in direct.iter().enumerate() {
        for j in 0..designs.len() {
            let rel = lvlh_state(&s[0], &s[j + 1], &model).unwrap();
            let p = traj.deputy(k, j);
            for i in 0..3 {
                worst = worst.max((rel[i] - p[i]).abs());
            }
        }
    }
    println!("propagate_inertial vs direct ECI over 2 orbits: {worst:.2e} m");
    // Both integrate the same ECI system at tolerance 1e-13 with different step sequences
    // (one body set each); the difference is integration error, ~1e-6 m.
    const SAME_TRAJECTORY_M: f64 = 1e-4;
    assert!(worst < SAME_TRAJECTORY_M);
}

// ---------------------------------------------------------------------------------------------
// The Riccati solver against SciPy.

/// One case of `tests/reference/care_hcw.txt`.
struct CareCase {
    name: String,
    matrices: Vec<(String, DMatrix<f64>)>,
}

impl CareCase {
    fn get(&self, key: &str) -> &DMatrix<f64> {
        &self.matrices.iter().find(|(k, _)| k == key).unwrap().1
    }
}

fn care_fixture() -> Vec<CareCase> {
    let path = std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("reference/care_hcw.txt");
    let text = std::fs::read_to_string(&path).unwrap();
    let mut cases: Vec<CareCase> = Vec::new();
    for line in text.lines().filter(|l| !l.starts_with('#')) {
        let mut it = line.split_whitespace();
        match it.next() {
            Some("case") => cases.push(CareCase {
                name: it.next().unwrap().to_string(),
                matrices: Vec::new(),
            }),
            Some("end") | None => {}
            Some(key) => {
                let r: usize = it.next().unwrap().parse().unwrap();
                let c: usize = it.next().unwrap().parse().unwrap();
                let v: Vec<f64> = it.map(|x| x.parse().unwrap()).collect();
                assert_eq!(v.len(), r * c, "{key}");
                let m = DMatrix::from_row_slice(r, c, &v);
                cases
                    .last_mut()
                    .unwrap()
                    .matrices
                    .push((key.to_string(), m));
            }
        }
    }
    cases
}

/// The CARE solution matches scipy.linalg.solve_continuous_are on the paper's HCW designs and a
/// random system, and its residual is below 1e-9 relative (the requirement).
#[test]
fn care_matches_scipy() {
    let cases = care_fixture();
    assert_eq!(cases.len(), 3);
    for c in &cases {
        let (a, b, q, r) = (c.get("A"), c.get("B"), c.get("Q"), c.get("R"));
        let p_ref = c.get("P");
        let s = solve_care(a, b, q, r).unwrap();
        let g = b * r.clone().try_inverse().unwrap() * b.transpose();
        let (_, scipy_residual) = care_residual(a, &g, q, p_ref);
        let diff = (&s.p - p_ref).norm() / p_ref.norm();
        println!(
            "{}: |P - P_scipy| / |P| = {diff:.2e}; residual ours {:.2e}, scipy's {scipy_residual:.2e} \
             ({} sign iterations, {} Newton steps)",
            c.name, s.residual_relative, s.sign_iterations, s.newton_steps
        );
        // The bound on the residual.
        const RESIDUAL: f64 = 1e-9;
        assert!(s.residual_relative < RESIDUAL);
        // SciPy's own residual on the HCW cases is ~1e-10 (its Schur method without refinement);
        // P's relative error is about the condition number (~10 for these) times the residual.
        const AGREEMENT: f64 = 1e-8;
        assert!(diff < AGREEMENT, "{}: {diff:e}", c.name);
    }
}

/// The paper's LQR designs are the fixture's HCW cases.
#[test]
fn paper_lqr_is_the_fixtures_hcw_problem() {
    let cases = care_fixture();
    let n = (J2Model::EARTH.mu_m3_s2 / 7.1e6f64.powi(3)).sqrt();
    for (name, radial) in [("hcw_no_radial", false), ("hcw_radial", true)] {
        let c = cases.iter().find(|c| c.name == name).unwrap();
        let (a, b) = hcw_matrices(n, radial);
        let (q, r) = paper_weights(n, radial, &LqrWeights::PAPER);
        for (m, key) in [(&a, "A"), (&b, "B"), (&q, "Q"), (&r, "R")] {
            // The fixture stores repr() of the same doubles up to n0's last bit.
            const SAME_MATRIX: f64 = 1e-14;
            assert!(
                (m - c.get(key)).norm() <= SAME_MATRIX * c.get(key).norm(),
                "{name} {key}"
            );
        }
    }
}

// ---------------------------------------------------------------------------------------------
// The closed loop on the truth model.

fn paper_simulation(inc_deg: f64, phase_rate: PhaseRate, orbits: f64) -> FormationSimulation {
    let chief = paper_chief(inc_deg);
    let period = period_s(chief.a_m);
    FormationSimulation {
        model: J2Model::EARTH,
        chief_mean: chief,
        designs: (0..7)
            .map(|k| PcoDesign {
                rho_m: 1000.0,
                alpha0_rad: f64::from(15 * k).to_radians(),
            })
            .collect(),
        rate_matching: RateMatching::Eq31,
        control: Some(ControlSettings {
            phase_rate,
            radial_thrust: false,
            feedforward: true,
            filter: FilterKind::Averaged,
            reference_bias: ReferenceBias::Eq64,
            forcing_phase: ForcingPhase::Initial,
            weights: LqrWeights::PAPER,
            bias_refresh_s: period,
        }),
        duration_s: orbits * period,
        control_step_s: period / 100.0,
        sample_every: 25,
        history_s: 0.0,
        method: swarm_core::integrate::Method::Dop853,
        rtol: 1e-12,
        atol: 1e-6,
        parallel_min_deputies: swarm_core::control::simulation::DEFAULT_PARALLEL_MIN_DEPUTIES,
    }
}

fn balance_ratio(r: &SimulationResult) -> f64 {
    let c: Vec<f64> = r.deputies.iter().map(|d| d.cost_m2_s3).collect();
    c.iter().cloned().fold(0.0, f64::max) / c.iter().cloned().fold(f64::INFINITY, f64::min)
}

/// Over 20 orbits the seven controlled deputies track their references to about a metre, the
/// formation's cost is Eq. 66's (with the rotating phase), and fuel balancing (Eq. 69) balances
/// the deputies' costs while alpha' = 0 does not (Figs. 5 and 8).
#[test]
fn closed_loop_costs_what_eq66_predicts() {
    let orbits = 20.0;
    for (inc, rate) in [
        (49.11, PhaseRate::FormationOptimum),
        (49.11, PhaseRate::Zero),
        (70.0, PhaseRate::FormationOptimum),
        (70.0, PhaseRate::Zero),
    ] {
        let r = paper_simulation(inc, rate, orbits).run().unwrap();
        let (sim, eq66) = (
            r.formation_cost_per_year_m2_s3(),
            r.predicted_formation_cost_per_year_m2_s3(),
        );
        let worst_rms = r
            .deputies
            .iter()
            .map(|d| d.rms_tracking_m)
            .fold(0.0, f64::max);
        println!(
            "i {inc} {rate:?}: formation cost {sim:.4e} m^2/s^3/yr, Eq. 66 {eq66:.4e} ({:+.1} %), \
             balance ratio {:.2}, worst rms tracking {worst_rms:.2} m, {:.2} s",
            100.0 * (sim / eq66 - 1.0),
            balance_ratio(&r),
            r.wall_time_s
        );
        // Eq. 66 leaves out the twice-per-orbit terms of the differential eccentricity and the
        // feedback's work on the mismatch between the reference and the natural motion (the
        // paper's Figs. 9-11); measured 0 % to +10.4 % over 20 orbits, +1 % to +7 % over 1500.
        const EQ66_REL: f64 = 0.15;
        assert!((sim / eq66 - 1.0).abs() < EQ66_REL);
        // Metre-level tracking: the filtered state follows the reference to the O(rho^2/a) =
        // 0.14 m nonlinearity and O(J2 rho) residuals (measured < 1.7 m rms).
        const TRACKING_M: f64 = 3.0;
        assert!(worst_rms < TRACKING_M);
        if rate == PhaseRate::FormationOptimum {
            // Balanced: measured 1.2 (49.11 deg) and 1.3 (70 deg).
            assert!(balance_ratio(&r) < 1.5);
        } else {
            // alpha' = 0: the deputies' costs differ by an order of magnitude or more.
            assert!(balance_ratio(&r) > 5.0);
        }
    }
}

/// The deputies are filtered and controlled in parallel; every number of the run is the same,
/// to the bit, on one thread and on several (the determinism the CLI and Python rely on).
#[test]
fn formation_run_is_the_same_on_any_thread_count() {
    // Three orbits cross two refreshes of the filter's short-periodic averages; the control
    // history covers the whole run.
    let mut sim = paper_simulation(70.0, PhaseRate::FormationOptimum, 3.0);
    sim.history_s = sim.duration_s;
    // Seven deputies run serially by default; force the parallel path, and compare it with
    // the serial one too.
    let serial = sim.run().unwrap();
    sim.parallel_min_deputies = 0;
    let on = |threads: usize| {
        rayon::ThreadPoolBuilder::new()
            .num_threads(threads)
            .build()
            .unwrap()
            .install(|| sim.run().unwrap())
    };
    let one = on(1);
    assert_eq!(one.history.len(), 7 * 300);
    assert_eq!(one.samples, serial.samples);
    assert_eq!(one.history, serial.history);
    assert_eq!(one.deputies, serial.deputies);
    for threads in [2, 3] {
        let many = on(threads);
        assert_eq!(one.samples, many.samples, "{threads} threads");
        assert_eq!(one.history, many.history, "{threads} threads");
        assert_eq!(one.deputies, many.deputies, "{threads} threads");
        assert_eq!(one.stats, many.stats, "{threads} threads");
    }
}

/// The averaging filter is what makes the loop cheap, the consistent radial bias avoids a
/// start-up transient, and radial thrust costs more (Sections "Radial bias component" and
/// "Formation maintenance without radial thrust").
#[test]
fn filter_bias_and_radial_thrust_cost() {
    let orbits = 20.0;
    let base = paper_simulation(49.11, PhaseRate::FormationOptimum, orbits);
    let cost = |f: &dyn Fn(&mut ControlSettings)| {
        let mut s = base.clone();
        f(s.control.as_mut().unwrap());
        s.run().unwrap().formation_cost_per_year_m2_s3()
    };
    let paper = cost(&|_| {});
    let osculating = cost(&|c| c.filter = FilterKind::Osculating);
    let eq31_bias = cost(&|c| c.reference_bias = ReferenceBias::Eq31);
    let radial = cost(&|c| {
        c.radial_thrust = true;
        c.forcing_phase = ForcingPhase::Rotating;
    });
    let rotating = cost(&|c| c.forcing_phase = ForcingPhase::Rotating);
    println!(
        "49.11 deg, 20 orbits: paper {paper:.4e}, no filter {osculating:.4e}, da as radial bias \
         {eq31_bias:.4e}, radial thrust {radial:.4e}, rotating forcing phase {rotating:.4e} m^2/s^3/yr"
    );
    // Feeding back the short-periodic J2 terms costs an order of magnitude more (measured 33x).
    assert!(osculating > 10.0 * paper);
    // The inconsistent radial bias (Eq. 31's da instead of Eq. 64) puts the reference 1.9 m
    // from where the averaged deputy starts: the transient costs +66 % over 20 orbits (over 1500
    // orbits the loop settles into a free along-track offset and the difference is +1 %).
    assert!(eq31_bias > 1.2 * paper);
    // Radial thrust is less efficient (measured +69 %, with the rotating forcing phase that
    // keeps its radial bias right; with alpha(0) it costs 50x over 1500 orbits).
    assert!(radial > 1.3 * paper);
    // The rotating forcing phase changes the cost little over 20 orbits (the feedback absorbed
    // the difference; measured within 1 %).
    assert!((rotating / paper - 1.0).abs() < 0.05);
}

// ---------------------------------------------------------------------------------------------
// The example scenarios.

fn example(name: &str) -> std::path::PathBuf {
    std::path::Path::new(env!("CARGO_MANIFEST_DIR"))
        .join("../examples")
        .join(name)
}

/// Every `examples/vadali_*.toml` parses and prepares; the paper's cases have seven deputies,
/// 1500 orbits and the paper's weights; Figs. 1-2 fly free and keep (or lose) their circle.
#[test]
fn vadali_examples_are_the_papers_cases() {
    let dir = example("");
    let mut names: Vec<String> = std::fs::read_dir(&dir)
        .unwrap()
        .filter_map(|e| e.ok()?.file_name().into_string().ok())
        .filter(|n| n.starts_with("vadali_") && n.ends_with(".toml"))
        .collect();
    names.sort();
    assert!(names.len() >= 8, "{names:?}");
    for name in &names {
        let text = std::fs::read_to_string(example(name)).unwrap();
        let s = parse_formation_scenario(&text).unwrap_or_else(|e| panic!("{name}: {e}"));
        let sim = s.prepare().unwrap();
        if let Some(c) = sim.control {
            assert_eq!(sim.designs.len(), 7, "{name}");
            assert_eq!(s.output.orbits, 1500.0, "{name}");
            assert_eq!(c.weights, LqrWeights::PAPER, "{name}");
            assert!(!c.radial_thrust, "{name}");
        } else {
            let r = sim.run().unwrap();
            let worst = r
                .samples
                .iter()
                .map(|x| (x.relative[0][1].hypot(x.relative[0][2]) - 1000.0).abs())
                .fold(0.0, f64::max);
            println!("{name}: largest |rho_yz - rho| {worst:.2} m over 15 orbits");
            // As in pco_precession_follows_the_frequency_mismatch.
            if name.contains("fig1") {
                assert!(worst < 5.0);
            } else {
                assert!(worst > 50.0);
            }
        }
    }
}

/// A formation streamed to a sink (as the CLI writes its files) records exactly the samples
/// and control history that a kept run returns, and the same per-deputy results, with the
/// largest (y, z) circle error equal to the one over the kept samples.
#[test]
fn a_streamed_formation_sends_exactly_what_a_kept_run_keeps() {
    use swarm_core::control::simulation::{ControlRecord, FormationSink, Sample};
    use swarm_core::propagation::SinkError;

    #[derive(Default)]
    struct Collect {
        samples: Vec<Sample>,
        history: Vec<ControlRecord>,
    }
    impl FormationSink for Collect {
        fn on_sample(&mut self, s: &Sample) -> Result<(), SinkError> {
            self.samples.push(s.clone());
            Ok(())
        }
        fn on_controls(&mut self, r: &[ControlRecord]) -> Result<(), SinkError> {
            self.history.extend_from_slice(r);
            Ok(())
        }
    }
    for name in ["vadali_i49_balanced.toml", "vadali_fig1.toml"] {
        let text = std::fs::read_to_string(example(name)).unwrap();
        let text = text
            .replace("orbits = 1500.0", "orbits = 6.0")
            .replace("history_orbits = 15.0", "history_orbits = 3.0");
        let sim = parse_formation_scenario(&text).unwrap().prepare().unwrap();
        let kept = sim.run().unwrap();
        let mut sink = Collect::default();
        let streamed = sim.run_streaming(&mut |_| true, &mut sink).unwrap();
        assert!(!kept.samples.is_empty(), "{name}");
        assert_eq!(sink.samples, kept.samples, "{name}");
        assert_eq!(sink.history, kept.history, "{name}");
        assert!(streamed.samples.is_empty() && streamed.history.is_empty());
        assert_eq!(streamed.deputies, kept.deputies, "{name}");
        for (j, (d, design)) in kept.deputies.iter().zip(&sim.designs).enumerate() {
            let worst = kept
                .samples
                .iter()
                .map(|x| (x.relative[j][1].hypot(x.relative[j][2]) - design.rho_m).abs())
                .fold(0.0, f64::max);
            assert_eq!(d.max_yz_circle_error_m, worst, "{name} deputy {j}");
        }
    }
}
