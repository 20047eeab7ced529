//! Criterion benchmark of a swarm propagation: 500 deputies, 5 orbits, 60 samples per orbit,
//! J2, DOP853 at rtol 1e-12 (the examples/bench_report script measures the 50-orbit case).
//! Run: `cargo bench -p swarm-core --bench propagate`.

#![allow(missing_docs)] // criterion_group! generates undocumented items

use criterion::{criterion_group, criterion_main, Criterion, Throughput};
use rand::{Rng, SeedableRng};
use rand_chacha::ChaCha8Rng;
use swarm_core::constants::{MU_EARTH_M3_S2, R_EARTH_M};
use swarm_core::dynamics::{ChiefDynamics, Gravity, GravityField, RelativeModel};
use swarm_core::frames::elements_to_hybrid;
use swarm_core::integrate::{DenseOutput, Method};
use swarm_core::propagation::{
    propagate_swarm, sample_times, DeputyDynamics, PropagationSettings, SampleSink, SampleWindow,
    SinkError, SwarmProblem,
};
use swarm_core::scenario::ChiefConfig;

struct Discard;
impl SampleSink for Discard {
    fn on_window(&mut self, _w: &SampleWindow<'_>) -> Result<(), SinkError> {
        Ok(())
    }
}

fn bench(c: &mut Criterion) {
    let a = R_EARTH_M + 500e3;
    let period = std::f64::consts::TAU * (a.powi(3) / MU_EARTH_M3_S2).sqrt();
    let n = std::f64::consts::TAU / period;
    let chief0 = elements_to_hybrid(&ChiefConfig::default().elements(), MU_EARTH_M3_S2);
    let mut rng = ChaCha8Rng::seed_from_u64(1);
    let normal = rand_distr::Normal::new(0.0, 500.0).unwrap();
    let deputies0: Vec<[f64; 6]> = (0..500)
        .map(|_| {
            let (x, y, z): (f64, f64, f64) =
                (rng.sample(normal), rng.sample(normal), rng.sample(normal));
            [x, y, z, 0.5 * n * y, -2.0 * n * x, 0.0]
        })
        .collect();
    let field = GravityField::earth(Gravity::J2);
    let problem = SwarmProblem {
        chief0,
        chief_dynamics: ChiefDynamics { field, drag: None },
        deputy_dynamics: DeputyDynamics::Nonlinear(RelativeModel { field, drag: None }),
        deputy_half_cd_a_over_m_m2_kg: vec![0.0; 500],
        deputies0,
    };
    let settings = PropagationSettings {
        method: Method::Dop853,
        rtol: 1e-12,
        atol: 1e-9,
        chief_tol: 1e-12,
        fixed_step_s: period / 200.0,
        h_max_s: period / 4.0,
        block_size: 32,
        dense_output: DenseOutput::Method,
        window_samples: 60,
        deputy_stepper: Default::default(),
    };
    let times = sample_times(period, 5.0, 60);
    let mut g = c.benchmark_group("swarm");
    g.sample_size(10);
    g.throughput(Throughput::Elements(500 * 5));
    g.bench_function("j2_500_deputies_5_orbits", |b| {
        b.iter(|| propagate_swarm(&problem, &settings, &times, &mut Discard).unwrap())
    });
    g.finish();
}

criterion_group!(benches, bench);
criterion_main!(benches);
