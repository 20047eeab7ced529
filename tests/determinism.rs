//! The swarm propagator gives bit-identical numbers on any thread count, and its step sequence
//! (hence its numbers) does not depend on how the output is windowed or sampled.

use swarm_core::dynamics::DragVelocity;
use swarm_core::integrate::Method;
use swarm_core::propagation::{propagate_swarm, sample_times, PropagationReport, Trajectory};
use swarm_tests::*;

fn run(
    threads: usize,
    model: &str,
    window: usize,
    refine: usize,
) -> (Trajectory, PropagationReport) {
    let chief = chief_hybrid(500.0, 0.0, 45.0, 0.0, 0.0, 45.0);
    let period = period_s(swarm_core::constants::R_EARTH_M + 500e3);
    let deputies = random_deputies(100, 11, 1500.0, std::f64::consts::TAU / period, 1e-3);
    let p = problem(chief, model, DragVelocity::Exact, deputies, true);
    let mut s = settings(Method::Dop853, 1e-11, 1e-8, period);
    s.window_samples = window;
    // 60 samples per orbit, with `refine - 1` extra samples inserted between neighbours.
    let coarse = sample_times(period, 3.0, 60);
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
