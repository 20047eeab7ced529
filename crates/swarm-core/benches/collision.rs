//! Criterion benchmark of the collision metrics: one window of samples of a swarm on HCW
//! concentric PROs (Morgan Eq. 14, closed form Eq. 4), sigma 500 m, 60 samples per orbit, for
//! n = 500, 5000 and 100000 deputies; sampled check alone and with the continuous check.
//! Throughput is in samples.
//! Run: `cargo bench -p swarm-core --bench collision`.

#![allow(missing_docs)] // criterion_group! generates undocumented items

use criterion::{criterion_group, criterion_main, BenchmarkId, Criterion, Throughput};
use rand::{Rng, SeedableRng};
use rand_chacha::ChaCha8Rng;
use swarm_core::dynamics::hcw_closed_form;
use swarm_core::metrics::CollisionAccumulator;
use swarm_core::samples::Samples;

const N_RAD_S: f64 = 1.1068e-3;

fn window(n: usize, samples: usize) -> (Vec<f64>, Vec<f64>) {
    let mut rng = ChaCha8Rng::seed_from_u64(1);
    let normal = rand_distr::Normal::new(0.0, 500.0).unwrap();
    let s0: Vec<[f64; 6]> = (0..n)
        .map(|_| {
            let (x, y, z): (f64, f64, f64) =
                (rng.sample(normal), rng.sample(normal), rng.sample(normal));
            [x, y, z, 0.5 * N_RAD_S * y, -2.0 * N_RAD_S * x, 0.0]
        })
        .collect();
    let dt = std::f64::consts::TAU / N_RAD_S / 60.0;
    let times: Vec<f64> = (0..samples).map(|k| k as f64 * dt).collect();
    let mut flat = Vec::with_capacity(samples * n * 6);
    for &t in &times {
        for s in &s0 {
            flat.extend_from_slice(&hcw_closed_form(N_RAD_S, s, t));
        }
    }
    (times, flat)
}

fn bench(c: &mut Criterion) {
    let mut g = c.benchmark_group("collision_window");
    g.sample_size(10);
    let sizes: Vec<(usize, usize)> = match std::env::var("COLLISION_BENCH_SIZES") {
        Ok(v) => v
            .split(',')
            .map(|n| {
                let n: usize = n.parse().unwrap();
                (n, if n > 20_000 { 6 } else { 60 })
            })
            .collect(),
        Err(_) => vec![(500, 60), (5000, 60), (100_000, 6)],
    };
    for (n, samples) in sizes {
        let (times, flat) = window(n, samples);
        g.throughput(Throughput::Elements(samples as u64));
        for continuous in [false, true] {
            let name = if continuous { "continuous" } else { "sampled" };
            g.bench_with_input(BenchmarkId::new(name, n), &n, |b, &n| {
                b.iter(|| {
                    let w = Samples::new(0, &times, &flat, n, n);
                    let mut acc = CollisionAccumulator::new(1.0, n, continuous);
                    acc.add_samples(&w);
                    acc.final_fraction(swarm_core::metrics::CollisionCheck::Sampled)
                })
            });
        }
    }
    g.finish();
}

criterion_group!(benches, bench);
criterion_main!(benches);
