//! The HCW equations integrated numerically against their closed-form solution.
//!
//! Truth: `hcw_closed_form` (Morgan et al. Eq. 4, the classical Clohessy-Wiltshire solution),
//! itself checked against the ODE in `swarm_core::dynamics::hcw`'s unit test. Two paths are
//! validated over 10 orbits of a 500 km circular reference orbit:
//! - the `Hcw` ODE system integrated directly with DOP853, one deputy per run, for hand-picked
//!   bounded (no secular along-track term, `y'0 = -2 n x0`) and drifting initial states and
//!   for a randomized set drawn from a fixed seed;
//! - the swarm propagator (`propagate_swarm`) with `DeputyDynamics::Hcw` and a Keplerian chief,
//!   comparing every deputy's samples (dense output, several blocks and windows).
//!
//! Error measure, per component group (position, velocity) and per deputy:
//! `max_k |s(t_k) - c(t_k)| / max_k |c(t_k)|` over the samples `t_k` (60 per orbit), with
//! `s` the numerical and `c` the closed-form state and `|.|` the Euclidean norm of the
//! 3-vector. Normalising by the largest closed-form magnitude of the run keeps the measure
//! meaningful when a component passes through zero, and for drifting states, whose along-track
//! separation grows linearly.

use rand::{Rng, SeedableRng};
use rand_chacha::ChaCha8Rng;
use swarm_core::constants::{MU_EARTH_M3_S2, R_EARTH_M};
use swarm_core::dynamics::{hcw_closed_form, ChiefDynamics, Gravity, GravityField, Hcw};
use swarm_core::integrate::{Integrator, IntegratorOptions, Method, Outcome};
use swarm_core::propagation::{
    propagate_swarm, sample_times, DeputyDynamics, SwarmProblem, Trajectory,
};
use swarm_tests::{chief_hybrid, random_deputies, settings};

/// Required agreement with the closed form (relative error as defined above).
const REL_TOL: f64 = 1e-9;
/// DOP853 tolerances of the direct runs [m, m/s]: rtol governs (states are 1e1-1e4 m and
/// 1e-2-10 m/s); the atol floor only matters near zero crossings. Measured worst relative errors
/// over 10 orbits: 1.2e-10 (velocity of the small along-track-drift case), 2e-11 for the
/// random states, 1.1e-11 through the swarm propagator: 8x or more below [`REL_TOL`].
const RTOL: f64 = 1e-12;
/// Absolute tolerance of the direct runs [m and m/s].
const ATOL: f64 = 1e-9;
/// Tolerances of the swarm runs (`PropagationSettings::rtol` / `atol`, deputy states only).
const SWARM_RTOL: f64 = 1e-12;
/// Absolute tolerance of the swarm runs [m and m/s].
const SWARM_ATOL: f64 = 1e-9;

/// Orbits propagated.
const ORBITS: f64 = 10.0;
/// Samples per orbit.
const SAMPLES_PER_ORBIT: u32 = 60;
/// Altitude of the circular reference orbit [m].
const ALT_M: f64 = 500e3;

fn mean_motion() -> f64 {
    (MU_EARTH_M3_S2 / (R_EARTH_M + ALT_M).powi(3)).sqrt()
}

fn period() -> f64 {
    std::f64::consts::TAU / mean_motion()
}

/// Running maxima of the error measure of one deputy.
#[derive(Default, Clone, Copy)]
struct ErrorMeasure {
    dp: f64,
    dv: f64,
    p: f64,
    v: f64,
}

impl ErrorMeasure {
    fn add(&mut self, s: &[f64], c: &[f64; 6]) {
        let n3 = |a: f64, b: f64, d: f64| (a * a + b * b + d * d).sqrt();
        self.dp = self.dp.max(n3(s[0] - c[0], s[1] - c[1], s[2] - c[2]));
        self.dv = self.dv.max(n3(s[3] - c[3], s[4] - c[4], s[5] - c[5]));
        self.p = self.p.max(n3(c[0], c[1], c[2]));
        self.v = self.v.max(n3(c[3], c[4], c[5]));
    }

    /// (position, velocity) relative errors.
    fn relative(&self) -> (f64, f64) {
        (self.dp / self.p, self.dv / self.v)
    }
}

/// Integrates one deputy's HCW state with DOP853 over [`ORBITS`] and measures it against the
/// closed form at the samples.
fn direct(s0: &[f64; 6]) -> (f64, f64) {
    let n = mean_motion();
    let times = sample_times(period(), ORBITS, SAMPLES_PER_ORBIT);
    let t_end = *times.last().unwrap();
    let sys = Hcw {
        n_rad_s: n,
        n_deputies: 1,
    };
    let mut integ = Integrator::new(
        sys,
        Method::Dop853,
        IntegratorOptions::new(Method::Dop853, RTOL, ATOL),
    )
    .unwrap();
    integ.reset(0.0, s0).unwrap();
    let mut m = ErrorMeasure::default();
    let mut next = 0;
    let o = integ.advance(t_end, t_end, &times, &mut next, &[], &mut |_, t, y| {
        m.add(y, &hcw_closed_form(n, s0, t));
    });
    assert!(matches!(o, Outcome::Finished), "{o}");
    assert_eq!(next, times.len());
    m.relative()
}

/// A bounded state: `y'0 = -2 n x0` (no secular term), with `x'0 = n y0 / 2` (centred, Morgan
/// Eq. 14) or any other `x'0` (an offset ellipse, still bounded).
fn bounded(x: f64, y: f64, z: f64, xd: Option<f64>, zd: f64) -> [f64; 6] {
    let n = mean_motion();
    [x, y, z, xd.unwrap_or(0.5 * n * y), -2.0 * n * x, zd]
}

/// The secular along-track drift rate of a state [m/s]: `-(6 n x0 + 3 y'0)`.
fn drift_rate(s: &[f64; 6]) -> f64 {
    -(6.0 * mean_motion() * s[0] + 3.0 * s[4])
}

#[test]
fn hcw_ode_matches_closed_form_for_chosen_states() {
    let n = mean_motion();
    let cases: Vec<(&str, [f64; 6], bool)> = vec![
        (
            "bounded PRO",
            bounded(100.0, -250.0, 40.0, None, 0.03),
            false,
        ),
        (
            "bounded, offset ellipse",
            bounded(-300.0, 800.0, 0.0, Some(0.2), -0.1),
            false,
        ),
        (
            "bounded, out of plane only",
            [0.0, 0.0, 500.0, 0.0, 0.0, 0.0],
            false,
        ),
        (
            "drifting, radial offset",
            [200.0, 0.0, 0.0, 0.0, 0.0, 0.0],
            true,
        ),
        (
            "drifting, along-track velocity",
            [0.0, 50.0, 10.0, 0.0, 0.05, 0.0],
            true,
        ),
        (
            "drifting, general",
            [150.0, -400.0, 75.0, 0.12, -0.3, 0.08],
            true,
        ),
        (
            "drifting, km scale",
            [2000.0, 5000.0, -1500.0, 1.1, -4.0, 0.9],
            true,
        ),
    ];
    for (label, s0, drifts) in cases {
        let rate = drift_rate(&s0);
        // The classification of the case is what its label says.
        assert_eq!(rate.abs() > 1e-6, drifts, "{label}: drift rate {rate}");
        let (ep, ev) = direct(&s0);
        println!("{label}: drift {rate:+.3e} m/s, position {ep:.2e}, velocity {ev:.2e}");
        assert!(ep < REL_TOL, "{label}: position {ep:e}");
        assert!(ev < REL_TOL, "{label}: velocity {ev:e}");
    }
    // Sanity of the truth: a bounded state returns to itself after each orbit.
    let s0 = bounded(100.0, -250.0, 40.0, None, 0.03);
    let back = hcw_closed_form(n, &s0, ORBITS * period());
    for k in 0..6 {
        assert!((back[k] - s0[k]).abs() < 1e-9 * (1.0 + s0[k].abs()), "{k}");
    }
}

/// Randomized initial states from a fixed seed: positions up to 5 km per axis, velocities up
/// to 5 m/s per axis (mostly drifting), and as many bounded ones.
fn random_states(count: usize, seed: u64) -> Vec<[f64; 6]> {
    let mut rng = ChaCha8Rng::seed_from_u64(seed);
    let mut out = Vec::with_capacity(2 * count);
    for _ in 0..count {
        let mut s = [0.0; 6];
        for (k, v) in s.iter_mut().enumerate() {
            let scale = if k < 3 { 5000.0 } else { 5.0 };
            *v = rng.gen_range(-scale..scale);
        }
        out.push(s);
        out.push(bounded(s[0], s[1], s[2], Some(s[3] * 1e-3), s[5]));
    }
    out
}

#[test]
fn hcw_ode_matches_closed_form_for_random_states() {
    let states = random_states(50, 20_240_613);
    let (mut wp, mut wv) = (0.0f64, 0.0f64);
    for (j, s0) in states.iter().enumerate() {
        let (ep, ev) = direct(s0);
        assert!(ep < REL_TOL, "state {j} {s0:?}: position {ep:e}");
        assert!(ev < REL_TOL, "state {j} {s0:?}: velocity {ev:e}");
        wp = wp.max(ep);
        wv = wv.max(ev);
    }
    println!(
        "{} random states: worst position {wp:.2e}, velocity {wv:.2e}",
        states.len()
    );
}

#[test]
fn swarm_propagator_with_hcw_deputies_matches_closed_form() {
    let n = mean_motion();
    let chief0 = chief_hybrid(ALT_M * 1e-3, 0.0, 45.0, 20.0, 0.0, 0.0);
    // 40 PRO deputies (Morgan Eq. 14, with +-1 mm/s so some drift) and 30 random drifting ones:
    // three blocks of 32 deputies.
    let mut deputies = random_deputies(40, 3, 2000.0, n, 1e-3);
    deputies.extend(random_states(15, 99));
    let count = deputies.len();
    let problem = SwarmProblem {
        chief0,
        chief_dynamics: ChiefDynamics {
            field: GravityField::earth(Gravity::Kepler),
            drag: None,
        },
        deputy_dynamics: DeputyDynamics::Hcw { n_rad_s: n },
        deputies0: deputies.clone(),
        deputy_half_cd_a_over_m_m2_kg: vec![0.0; count],
    };
    let times = sample_times(period(), ORBITS, SAMPLES_PER_ORBIT);
    let s = settings(Method::Dop853, SWARM_RTOL, SWARM_ATOL, period());
    let mut traj = Trajectory::default();
    let report = propagate_swarm(&problem, &s, &times, &mut traj).unwrap();
    assert_eq!(traj.t_s, times);
    assert_eq!(traj.n_deputies, count);
    let (mut wp, mut wv) = (0.0f64, 0.0f64);
    for (j, s0) in deputies.iter().enumerate() {
        let mut m = ErrorMeasure::default();
        for (k, &t) in times.iter().enumerate() {
            m.add(traj.deputy(k, j), &hcw_closed_form(n, s0, t));
        }
        let (ep, ev) = m.relative();
        assert!(ep < REL_TOL, "deputy {j}: position {ep:e}");
        assert!(ev < REL_TOL, "deputy {j}: velocity {ev:e}");
        wp = wp.max(ep);
        wv = wv.max(ev);
    }
    println!(
        "swarm ({count} deputies, {} blocks): worst position {wp:.2e}, velocity {wv:.2e}; {:?}",
        report.blocks, report.deputies
    );
    assert_eq!(report.blocks, count.div_ceil(s.block_size));
}
