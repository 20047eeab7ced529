//! The swarm propagator gives bit-identical numbers on any thread count, and its step sequence
//! (hence its numbers) does not depend on how the output is windowed or sampled.

use swarm_core::dynamics::DragVelocity;
use swarm_core::integrate::Method;
use swarm_core::propagation::{
    propagate_swarm, sample_times, DeputyStepper, PropagationReport, Trajectory,
};
use swarm_tests::*;

fn run(
    threads: usize,
    model: &str,
    window: usize,
    refine: usize,
) -> (Trajectory, PropagationReport) {
    run_with(threads, model, window, refine, DeputyStepper::Method, 3.0)
}

/// The nominal scenario's tolerances, which the Adams runs use.
const NOMINAL_TOL: (f64, f64) = (1e-10, 1e-7);

/// [`run`] with a deputy stepper and a length in orbits; Adams at the nominal tolerances.
fn run_with(
    threads: usize,
    model: &str,
    window: usize,
    refine: usize,
    stepper: DeputyStepper,
    orbits: f64,
) -> (Trajectory, PropagationReport) {
    let chief = chief_hybrid(500.0, 0.0, 45.0, 0.0, 0.0, 45.0);
    let period = period_s(swarm_core::constants::R_EARTH_M + 500e3);
    let deputies = random_deputies(100, 11, 1500.0, std::f64::consts::TAU / period, 1e-3);
    let p = problem(chief, model, DragVelocity::Exact, deputies, true);
    let mut s = settings(Method::Dop853, 1e-11, 1e-8, period);
    s.window_samples = window;
    s.deputy_stepper = stepper;
    if stepper != DeputyStepper::Method {
        (s.rtol, s.atol) = NOMINAL_TOL;
    }
    // 60 samples per orbit, with `refine - 1` extra samples inserted between neighbours.
    let coarse = sample_times(period, orbits, 60);
    let mut times = Vec::new();
    for w in coarse.windows(2) {
        for q in 0..refine {
            times.push(w[0] + (w[1] - w[0]) * q as f64 / refine as f64);
        }
    }
    times.push(*coarse.last().unwrap());
    let pool = rayon::ThreadPoolBuilder::new()
        .num_threads(threads)
        .build()
        .unwrap();
    let mut t = Trajectory::default();
    let report = pool.install(|| propagate_swarm(&p, &s, &times, &mut t).unwrap());
    (t, report)
}

#[test]
fn identical_numbers_on_one_two_and_three_threads() {
    for model in ["j2", "j2_drag"] {
        let (one, r1) = run(1, model, 60, 1);
        for threads in [2, 3] {
            let (other, r) = run(threads, model, 60, 1);
            assert_eq!(one, other, "{model}: {threads} threads differ from 1");
            assert_eq!(r1, r, "{model}: work differs");
        }
    }
}

#[test]
fn windowing_does_not_change_the_numbers() {
    let (a, ra) = run(2, "j2", 60, 1);
    let (b, rb) = run(2, "j2", 7, 1);
    let (c, rc) = run(2, "j2", 1, 1);
    assert_eq!(a, b);
    assert_eq!(a, c);
    assert_eq!(ra.deputies.accepted, rb.deputies.accepted);
    assert_eq!(ra.deputies.accepted, rc.deputies.accepted);
}

#[test]
fn sampling_does_not_change_the_step_sequence() {
    // 60 and 600 samples per orbit, the fine grid containing the coarse one: the shared samples
    // are bit-identical and the integrators take the same accepted steps.
    let (coarse, rc) = run(2, "j2", 60, 1);
    let (fine, rf) = run(2, "j2", 60, 10);
    assert_eq!(rc.deputies.accepted, rf.deputies.accepted);
    assert_eq!(rc.chief.accepted, rf.chief.accepted);
    for k in 0..coarse.t_s.len() {
        let kf = k * 10;
        assert_eq!(coarse.t_s[k], fine.t_s[kf]);
        for j in 0..coarse.n_deputies {
            assert_eq!(
                coarse.deputy(k, j),
                fine.deputy(kf, j),
                "sample {k}, deputy {j}"
            );
        }
    }
}

const ADAMS: DeputyStepper = DeputyStepper::AdamsPece {
    order: 10,
    steps_per_sample: 1,
};

/// The Adams deputy stepper: bit-identical on 1, 2 and 3 threads and whatever the windows, its
/// first sample is the initial state itself, and a run whose last sample interval is shorter
/// (3.005 orbits: the last 0.3 of a sample interval is done by DOP853) ends within 1e-5 m of DOP853 at rtol 1e-11
/// (5.4e-6 m apart at most over the run, measured).
#[test]
fn adams_runs_are_deterministic_and_finish_a_short_last_interval() {
    for model in ["j2", "j2_drag"] {
        let (one, r1) = run_with(1, model, 60, 1, ADAMS, 3.0);
        for (threads, window) in [(2, 60), (3, 60), (2, 7), (2, 1)] {
            let (other, r) = run_with(threads, model, window, 1, ADAMS, 3.0);
            assert_eq!(
                one, other,
                "{model}: {threads} threads, windows of {window}"
            );
            assert_eq!(r1, r, "{model}: work differs");
        }
    }
    let (adams, _) = run_with(2, "j2", 60, 1, ADAMS, 3.005);
    let (rk, _) = run_with(2, "j2", 60, 1, DeputyStepper::Method, 3.005);
    let last = adams.t_s.len() - 1;
    assert_eq!(adams.t_s, rk.t_s);
    assert!(adams.t_s[last] - adams.t_s[last - 1] < 0.5 * (adams.t_s[1] - adams.t_s[0]));
    let mut worst: f64 = 0.0;
    for k in 0..adams.t_s.len() {
        for j in 0..adams.n_deputies {
            let (a, b) = (adams.deputy(k, j), rk.deputy(k, j));
            if k == 0 {
                assert_eq!(a, b, "the first sample is the initial state");
            }
            let d = ((a[0] - b[0]).powi(2) + (a[1] - b[1]).powi(2) + (a[2] - b[2]).powi(2)).sqrt();
            worst = worst.max(d);
        }
    }
    println!("adams vs dop853 over 3.005 orbits: {worst:.2e} m");
    assert!(worst < 1e-5, "{worst}");
}

/// The Adams stepper refuses sample times it cannot step on: not uniform, or not from t = 0.
#[test]
fn adams_refuses_irregular_samples() {
    let chief = chief_hybrid(500.0, 0.0, 45.0, 0.0, 0.0, 45.0);
    let period = period_s(swarm_core::constants::R_EARTH_M + 500e3);
    let deputies = random_deputies(4, 1, 1000.0, std::f64::consts::TAU / period, 1e-3);
    let p = problem(chief, "j2", DragVelocity::Exact, deputies, false);
    let mut s = settings(Method::Dop853, 1e-10, 1e-7, period);
    s.deputy_stepper = ADAMS;
    let uniform = sample_times(period, 1.0, 60);
    let mut uneven = uniform.clone();
    uneven[7] += 1.0;
    let late: Vec<f64> = uniform.iter().map(|t| t + 10.0).collect();
    for times in [uneven, late] {
        let e = propagate_swarm(&p, &s, &times, &mut Trajectory::default()).unwrap_err();
        assert!(e.to_string().contains("uniformly spaced"), "{e}");
    }
}
