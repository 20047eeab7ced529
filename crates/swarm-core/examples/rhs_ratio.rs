//! The cost of drag in the deputies' block right-hand side (a bench script for
//! docs/BENCHMARKS.md, section 1):
//!
//! ```text
//! cargo run --release -p swarm-core --example rhs_ratio [blocks of 64 deputies]
//! ```
//!
//! Times `RelativeModel::block_derivative` on blocks of 64 deputies of the nominal swarm's
//! spread (500 m, 0.5 m/s), for J2 and for J2 + drag, with the chief frame computed once per
//! block as in the propagator, and prints the time per block and per deputy of each and their
//! ratio. The two models alternate, ten rounds, and each keeps its fastest round, so that a
//! noisy machine's slow moments do not reach the ratio. The frame is built outside the timed
//! loop: the ratio is that of the deputies' own work.

use std::hint::black_box;
use std::time::Instant;
use swarm_core::atmosphere::Atmosphere;
use swarm_core::constants::MU_EARTH_M3_S2;
use swarm_core::dynamics::{
    ChiefDynamics, Drag, DragProperties, DragVelocity, Gravity, GravityField, RelativeDrag,
    RelativeModel,
};
use swarm_core::frames::elements_to_hybrid;
use swarm_core::scenario::ChiefConfig;

const DEPUTIES: usize = 64;

fn main() -> Result<(), Box<dyn std::error::Error>> {
    let reps: usize = std::env::args().nth(1).map_or(Ok(100_000), |s| s.parse())?;
    let x = elements_to_hybrid(&ChiefConfig::default().elements(), MU_EARTH_M3_S2);
    // A fixed, spread set of states (a linear congruential sequence, no RNG dependency).
    let mut u = 12_345u64;
    let mut next = move || {
        u = u.wrapping_mul(6_364_136_223_846_793_005).wrapping_add(1);
        (u >> 11) as f64 / (1u64 << 53) as f64 * 2.0 - 1.0
    };
    let y: Vec<f64> = (0..6 * DEPUTIES)
        .map(|i| if i % 6 < 3 { 500.0 } else { 0.5 } * next())
        .collect();
    let b = DragProperties::MORGAN_FEMTOSAT.half_cd_area_over_mass_m2_kg();
    let half_b = vec![b; DEPUTIES];
    let atmosphere = Atmosphere::default();
    let field = GravityField::earth(Gravity::J2);
    let models = [
        ("j2", None),
        (
            "j2_drag",
            Some(RelativeDrag {
                atmosphere,
                velocity: DragVelocity::Exact,
            }),
        ),
    ];
    let mut best = [f64::INFINITY; 2];
    let mut dydt = vec![0.0; y.len()];
    for _round in 0..10 {
        for (k, (_, drag)) in models.iter().enumerate() {
            let chief = ChiefDynamics {
                field,
                drag: drag.map(|_| Drag::new(&DragProperties::MORGAN_FEMTOSAT, atmosphere)),
            };
            let model = RelativeModel { field, drag: *drag };
            let f = chief.frame(&x)?;
            let start = Instant::now();
            for _ in 0..reps {
                model.block_derivative(black_box(&f), &half_b, black_box(&y), &mut dydt)?;
                black_box(&dydt);
            }
            best[k] = best[k].min(start.elapsed().as_secs_f64() / reps as f64);
        }
    }
    println!("| model | per block of {DEPUTIES} [ns] | per deputy [ns] |");
    println!("|---|---|---|");
    for (k, (name, _)) in models.iter().enumerate() {
        println!(
            "| {name} | {:.0} | {:.2} |",
            best[k] * 1e9,
            best[k] * 1e9 / DEPUTIES as f64
        );
    }
    println!("J2 + drag / J2: {:.2}", best[1] / best[0]);
    Ok(())
}
