//! Benchmark report for docs/BENCHMARKS.md (a bench script, not a test):
//!
//! ```text
//! cargo run --release -p swarm-core --example bench_report
//! ```
//!
//! Prints markdown tables: right-hand-side throughput of each relative model, steps and RHS
//! evaluations per orbit of DOP853 and RK45 with the error they buy (against the inertial
//! truth), and spacecraft-orbits per second of a 500-deputy swarm.

use rand::{Rng, SeedableRng};
use rand_chacha::ChaCha8Rng;
use std::hint::black_box;
use std::time::Instant;
use swarm_core::atmosphere::Atmosphere;
use swarm_core::constants::{MU_EARTH_M3_S2, R_EARTH_M};
use swarm_core::dynamics::{
    ChiefDynamics, Drag, DragProperties, DragVelocity, Gravity, GravityField, Hcw, RelativeDrag,
    RelativeModel,
};
use swarm_core::frames::elements_to_hybrid;
use swarm_core::integrate::{DenseOutput, Method};
use swarm_core::propagation::{
    propagate_inertial, propagate_swarm, sample_times, DeputyDynamics, PropagationSettings,
    SampleSink, SampleWindow, SinkError, SwarmProblem, Trajectory,
};
use swarm_core::scenario::ChiefConfig;

const A_M: f64 = R_EARTH_M + 500e3;

fn period() -> f64 {
    std::f64::consts::TAU * (A_M.powi(3) / MU_EARTH_M3_S2).sqrt()
}

/// The paper's nominal chief (500 km, e = 0, i = 45 deg, theta0 = 45 deg).
fn chief0() -> [f64; 6] {
    elements_to_hybrid(&ChiefConfig::default().elements(), MU_EARTH_M3_S2)
}

fn dynamics(model: &str) -> (ChiefDynamics, DeputyDynamics) {
    let n = std::f64::consts::TAU / period();
    let field = GravityField::earth(if model == "kepler" || model == "hcw" {
        Gravity::Kepler
    } else {
        Gravity::J2
    });
    let drag = model == "j2_drag";
    let atmosphere = Atmosphere::default();
    let chief = ChiefDynamics {
        field,
        drag: drag.then(|| Drag::new(&DragProperties::MORGAN_FEMTOSAT, atmosphere)),
    };
    let deputy = if model == "hcw" {
        DeputyDynamics::Hcw { n_rad_s: n }
    } else {
        DeputyDynamics::Nonlinear(RelativeModel {
            field,
            drag: drag.then_some(RelativeDrag {
                atmosphere,
                velocity: DragVelocity::Exact,
            }),
        })
    };
    (chief, deputy)
}

/// Deputies N(0, sigma) per axis on HCW concentric PROs (Morgan Eq. 14).
fn deputies(count: usize, seed: u64, sigma_m: f64) -> Vec<[f64; 6]> {
    let n = std::f64::consts::TAU / period();
    let mut rng = ChaCha8Rng::seed_from_u64(seed);
    let normal = rand_distr::Normal::new(0.0, sigma_m).unwrap();
    (0..count)
        .map(|_| {
            let (x, y, z): (f64, f64, f64) =
                (rng.sample(normal), rng.sample(normal), rng.sample(normal));
            [x, y, z, 0.5 * n * y, -2.0 * n * x, 0.0]
        })
        .collect()
}

fn problem(model: &str, deps: Vec<[f64; 6]>) -> SwarmProblem {
    let (chief_dynamics, deputy_dynamics) = dynamics(model);
    let b = DragProperties::MORGAN_FEMTOSAT.half_cd_area_over_mass_m2_kg();
    SwarmProblem {
        chief0: chief0(),
        chief_dynamics,
        deputy_dynamics,
        deputy_half_cd_a_over_m_m2_kg: vec![b; deps.len()],
        deputies0: deps,
    }
}

fn settings(method: Method, rtol: f64) -> PropagationSettings {
    PropagationSettings {
        method,
        rtol,
        atol: rtol * 1e3,
        chief_tol: rtol,
        fixed_step_s: period() / 200.0,
        h_max_s: period() / 4.0,
        block_size: 32,
        dense_output: DenseOutput::Method,
        window_samples: 60,
        deputy_stepper: Default::default(),
    }
}

/// A sink that only touches the samples (the cost of streaming them out).
struct Touch(f64);
impl SampleSink for Touch {
    fn on_window(&mut self, w: &SampleWindow<'_>) -> Result<(), SinkError> {
        for k in 0..w.len() {
            for j in 0..w.n_deputies() {
                self.0 += w.deputy(k, j)[1];
            }
        }
        Ok(())
    }
}

fn rhs_throughput() {
    println!("### Right-hand-side throughput (one thread, block of 32 deputies)\n");
    println!("| model | ns per deputy evaluation | deputy evaluations per second |");
    println!("|---|---|---|");
    for model in ["hcw", "kepler", "j2", "j2_drag"] {
        let (chief, deputy) = dynamics(model);
        let f = chief.frame(&chief0()).unwrap();
        let deps = deputies(32, 1, 500.0);
        let b = DragProperties::MORGAN_FEMTOSAT.half_cd_area_over_mass_m2_kg();
        let reps = 200_000;
        let start = Instant::now();
        let mut acc = 0.0;
        for r in 0..reps {
            // The chief frame is computed once per block evaluation, as in the propagator.
            let mut x = chief0();
            x[5] += r as f64 * 1e-9;
            let f = if model == "hcw" {
                f
            } else {
                chief.frame(black_box(&x)).unwrap()
            };
            for s in &deps {
                let a = match &deputy {
                    DeputyDynamics::Hcw { n_rad_s } => Hcw {
                        n_rad_s: *n_rad_s,
                        n_deputies: 1,
                    }
                    .acceleration(s),
                    DeputyDynamics::Nonlinear(m) => m.acceleration(&f, b, black_box(s)).unwrap(),
                };
                acc += a[0];
            }
        }
        black_box(acc);
        let ns = start.elapsed().as_secs_f64() * 1e9 / (reps as f64 * 32.0);
        println!("| {model} | {ns:.1} | {:.2e} |", 1e9 / ns);
    }
    println!();
}

fn max_error(a: &Trajectory, b: &Trajectory) -> f64 {
    let mut e: f64 = 0.0;
    for k in 0..a.t_s.len() {
        for j in 0..a.n_deputies {
            let (p, q) = (a.deputy(k, j), b.deputy(k, j));
            e = e.max(
                ((p[0] - q[0]).powi(2) + (p[1] - q[1]).powi(2) + (p[2] - q[2]).powi(2)).sqrt(),
            );
        }
    }
    e
}

fn method_comparison() {
    println!("### DOP853 vs RK45: work per orbit and the error it buys (J2, 20 deputies, sigma 500 m, 10 orbits)\n");
    println!(
        "Error: max position difference against the inertial truth (DOP853, rtol 1e-14) over all"
    );
    println!("deputies and 60 samples per orbit. atol = 1e3 x rtol [m, m/s]. Chief and deputy block counted");
    println!("separately; per-orbit figures are totals / 10.\n");
    println!("| method | rtol | chief steps/orbit | chief RHS/orbit | block steps/orbit | block RHS/orbit | max error [m] |");
    println!("|---|---|---|---|---|---|---|");
    let orbits = 10.0;
    let times = sample_times(period(), orbits, 60);
    let p = problem("j2", deputies(20, 3, 500.0));
    let mut truth = Trajectory::default();
    propagate_inertial(&p, &settings(Method::Dop853, 1e-14), &times, &mut truth).unwrap();
    for method in [Method::Dop853, Method::Rk45] {
        for rtol in [1e-8, 1e-10, 1e-12] {
            let mut t = Trajectory::default();
            let r = propagate_swarm(&p, &settings(method, rtol), &times, &mut t).unwrap();
            println!(
                "| {method} | {rtol:.0e} | {:.1} | {:.0} | {:.1} | {:.0} | {:.2e} |",
                r.chief.accepted as f64 / orbits,
                r.chief.rhs_evaluations as f64 / orbits,
                r.deputies.accepted as f64 / orbits,
                r.deputies.rhs_evaluations as f64 / orbits,
                max_error(&t, &truth)
            );
        }
    }
    println!();
}

fn swarm_throughput() {
    println!("### Swarm throughput: 500 deputies, 50 orbits, 60 samples per orbit, J2, DOP853 rtol 1e-12\n");
    println!("| threads | wall time [s] (best of 3) | spacecraft-orbits per second |");
    println!("|---|---|---|");
    let p = problem("j2", deputies(500, 1, 500.0));
    let times = sample_times(period(), 50.0, 60);
    let mut s = settings(Method::Dop853, 1e-12);
    s.atol = 1e-9;
    let threads_max = rayon::current_num_threads();
    let mut counts = vec![1];
    if threads_max > 1 {
        counts.push(threads_max);
    }
    for threads in counts {
        let pool = rayon::ThreadPoolBuilder::new()
            .num_threads(threads)
            .build()
            .unwrap();
        let mut best = f64::INFINITY;
        for _ in 0..3 {
            let start = Instant::now();
            let mut sink = Touch(0.0);
            pool.install(|| propagate_swarm(&p, &s, &times, &mut sink).unwrap());
            best = best.min(start.elapsed().as_secs_f64());
            black_box(sink.0);
        }
        println!("| {threads} | {best:.3} | {:.0} |", 500.0 * 50.0 / best);
    }
    println!();
}

fn main() {
    println!(
        "Machine: {} logical CPUs available to rayon.\n",
        rayon::current_num_threads()
    );
    rhs_throughput();
    method_comparison();
    swarm_throughput();
}
