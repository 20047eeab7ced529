//! Criterion benchmark of the relative models' right-hand sides: one block of 32 deputies per
//! iteration, the chief frame computed once per block as in the propagator.
//! Run: `cargo bench -p swarm-core --bench rhs`.

#![allow(missing_docs)] // criterion_group! generates undocumented items

use criterion::{criterion_group, criterion_main, BenchmarkId, Criterion, Throughput};
use std::hint::black_box;
use swarm_core::atmosphere::Atmosphere;
use swarm_core::constants::MU_EARTH_M3_S2;
use swarm_core::dynamics::{
    ChiefDynamics, Drag, DragProperties, DragVelocity, Gravity, GravityField, Hcw, RelativeDrag,
    RelativeModel,
};
use swarm_core::frames::elements_to_hybrid;
use swarm_core::scenario::ChiefConfig;

/// The paper's nominal chief (500 km, e = 0, i = 45 deg, theta0 = 45 deg).
fn chief0() -> [f64; 6] {
    elements_to_hybrid(&ChiefConfig::default().elements(), MU_EARTH_M3_S2)
}

fn deputies() -> Vec<[f64; 6]> {
    (0..32)
        .map(|j| {
            let s = j as f64;
            [
                300.0 * (s * 0.7).sin(),
                400.0 * (s * 1.3).cos(),
                200.0 * (s * 0.4).sin(),
                0.1,
                -0.2,
                0.05,
            ]
        })
        .collect()
}

fn bench(c: &mut Criterion) {
    let mut g = c.benchmark_group("deputy_rhs");
    g.throughput(Throughput::Elements(32));
    let x = chief0();
    let deps = deputies();
    let atmosphere = Atmosphere::default();
    let b = DragProperties::MORGAN_FEMTOSAT.half_cd_area_over_mass_m2_kg();
    let hcw = Hcw {
        n_rad_s: 1.1e-3,
        n_deputies: 1,
    };
    g.bench_function("hcw", |bn| {
        bn.iter(|| {
            let mut acc = 0.0;
            for s in &deps {
                acc += hcw.acceleration(black_box(s))[0];
            }
            acc
        })
    });
    for (name, gravity, drag) in [
        ("kepler", Gravity::Kepler, false),
        ("j2", Gravity::J2, false),
        ("j2_drag", Gravity::J2, true),
    ] {
        let field = GravityField::earth(gravity);
        let chief = ChiefDynamics {
            field,
            drag: drag.then(|| Drag::new(&DragProperties::MORGAN_FEMTOSAT, atmosphere)),
        };
        let model = RelativeModel {
            field,
            drag: drag.then_some(RelativeDrag {
                atmosphere,
                velocity: DragVelocity::Exact,
            }),
        };
        g.bench_with_input(BenchmarkId::new("nonlinear", name), &x, |bn, x| {
            bn.iter(|| {
                let f = chief.frame(black_box(x)).unwrap();
                let mut acc = 0.0;
                for s in &deps {
                    // All three components, so that none is optimised away.
                    let a = model.acceleration(&f, b, black_box(s)).unwrap();
                    acc += a[0] + a[1] + a[2];
                }
                acc
            })
        });
        // The propagator's path: the whole block at once (SIMD lanes, AVX2 where available).
        let y: Vec<f64> = deps.iter().flatten().copied().collect();
        let half_b = vec![b; deps.len()];
        let mut dydt = vec![0.0; y.len()];
        g.bench_with_input(BenchmarkId::new("block", name), &x, |bn, x| {
            bn.iter(|| {
                let f = chief.frame(black_box(x)).unwrap();
                model
                    .block_derivative(&f, &half_b, black_box(&y), &mut dydt)
                    .unwrap();
                dydt[3]
            })
        });
    }
    g.finish();
}

/// One density evaluation: the smoothed Vallado table (the default, per deputy and RHS) against
/// NRLMSISE-00 above 300 km (nine expansions) and below (four more for the lower thermosphere's
/// nodes), each from an inertial position as a drag model would call it.
fn atmosphere(c: &mut Criterion) {
    use swarm_core::atmosphere::nrlmsise00::{evaluate, Conditions, SpaceWeather};
    let mut g = c.benchmark_group("atmosphere");
    g.bench_function("exponential_smooth", |bn| {
        bn.iter(|| Atmosphere::default().density(black_box(500e3)).0)
    });
    for alt_km in [500.0, 200.0] {
        let r = [6_378_137.0 + alt_km * 1e3, 1.0e5, 2.0e5];
        g.bench_with_input(
            BenchmarkId::new("nrlmsise00", format!("{alt_km} km")),
            &r,
            |bn, r| {
                bn.iter(|| {
                    let c = Conditions::at_eci(
                        black_box(r),
                        1.0,
                        172.0,
                        3600.0,
                        &SpaceWeather::MODERATE,
                    );
                    evaluate(&c).mass_density_kg_m3
                })
            },
        );
    }
    g.finish();
}

/// NRLMSISE-00 in the dynamics: the chief's local model (15 evaluations, once per Chebyshev
/// point of each chief step), and a block of 32 deputies whose chief frame carries it (each
/// deputy an `exp` of the local model, deputy by deputy), beside `deputy_rhs/block/j2_drag`.
fn nrlmsise00_dynamics(c: &mut Criterion) {
    use swarm_core::atmosphere::nrlmsise00::SpaceWeather;
    use swarm_core::atmosphere::thermosphere::{EarthClock, Thermosphere};
    let mut g = c.benchmark_group("nrlmsise00_dynamics");
    let atmosphere = Atmosphere::Nrlmsise00(Thermosphere {
        weather: SpaceWeather::MODERATE,
        clock: EarthClock {
            earth_rotation_angle0_rad: 2.93,
            day_of_year0: 60.5,
            days_in_year: 365.0,
        },
    });
    let field = GravityField::earth(Gravity::J2);
    let chief = ChiefDynamics {
        field,
        drag: Some(Drag::new(&DragProperties::MORGAN_FEMTOSAT, atmosphere)),
    };
    let model = RelativeModel {
        field,
        drag: Some(RelativeDrag {
            atmosphere,
            velocity: DragVelocity::Exact,
        }),
    };
    let x = chief0();
    g.bench_function("local_density", |bn| {
        bn.iter(|| chief.local_density(1000.0, black_box(&x), true).unwrap())
    });
    let density = chief.local_density(1000.0, &x, true).unwrap();
    let deps = deputies();
    let y: Vec<f64> = deps.iter().flatten().copied().collect();
    let b = DragProperties::MORGAN_FEMTOSAT.half_cd_area_over_mass_m2_kg();
    let half_b = vec![b; deps.len()];
    let mut dydt = vec![0.0; y.len()];
    g.throughput(Throughput::Elements(32));
    g.bench_function("block", |bn| {
        bn.iter(|| {
            let f = chief
                .frame_with_density(black_box(&x), density.as_ref())
                .unwrap();
            model
                .block_derivative(&f, &half_b, black_box(&y), &mut dydt)
                .unwrap();
            dydt[3]
        })
    });
    g.finish();
}

criterion_group!(benches, bench, atmosphere, nrlmsise00_dynamics);
criterion_main!(benches);
