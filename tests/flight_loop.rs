//! The on-board loop of `examples/flight_loop.rs` (swarm-model alone, 1 Hz, the chief from the
//! engine's ephemeris as an ECI feed) makes the engine's re-burns on `examples/multiburn.toml`
//! (J2 + drag, Eq. 41 at theta = 0 every orbit), five orbits, three deputies:
//! - the same number of burns, each within the loop's 1 s resolution of the engine's;
//! - its decision, evaluated at the engine's burn instant with the engine's states, gives the
//!   engine's delta-V: bit for bit from the engine's hybrid elements, and within the rounding of
//!   the chief's 7.6 km/s inertial speed after the feed's ECI round trip (see
//!   [`ROUND_TRIP_ULPS`]);
//! - flown from its own state, its delta-V agrees to [`FLOWN_RTOL`].

#[path = "../examples/flight_loop.rs"]
#[allow(dead_code)]
mod flight_loop;

use flight_loop::{compare, difference, norm, relative, Ground, TICK_S};
use swarm_core::scenario::parse_scenario;

/// The law's post-burn velocity is the difference of two inertial velocities of ~7.6 km/s, so
/// its rounding is an ulp or two of that speed (9.1e-13 m/s): ~1e-7 of a 1e-5 m/s re-burn,
/// whatever the inputs' accuracy. The feed's chief passes through ECI and back, which moves
/// its hybrid elements by an ulp; the re-burn then moves by up to 2 ulps of the speed
/// (measured: 1.8e-12 m/s). 4 ulps bound it; 1e-9 relative covers burns far above the floor.
const ROUND_TRIP_ULPS: f64 = 4.0;

/// The engine places each burn to `BURN_TIME_TOL_S` = 1e-7 s (Brent's method on its chief), the
/// loop to 1e-9 s on its own; the measured times differ by ~2e-8 s. The relative velocity
/// moves by ~1e-3 m/s^2 x 1e-8 s = 1e-11 m/s in that time, which carries into the next
/// re-burns: ~1e-6 of a 1e-5 m/s re-burn (measured: 2.3e-6 at most, the same with 16 RK4
/// substeps per tick or the engine at rtol 1e-13). 1e-5 leaves a factor 4.
const FLOWN_RTOL: f64 = 1e-5;

#[test]
fn the_loop_makes_the_engines_reburns() {
    let root = std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("..");
    let text = std::fs::read_to_string(root.join("examples/multiburn.toml")).unwrap();
    let mut scenario = parse_scenario(&text).unwrap();
    scenario.output.orbits = 5.0;
    let mut ground = Ground::new(&scenario).unwrap();
    let deputies = [0, 7, 123];
    let (rows, mismatched) = compare(&mut ground, &deputies, 4).unwrap();
    assert_eq!(mismatched, 0, "the loop made a different number of burns");
    // theta0 = 45 deg: five crossings of theta = 0 in five orbits.
    assert_eq!(rows.len(), 5 * deputies.len());
    let (mut worst_t, mut worst_feed, mut worst_flown) = (0.0f64, 0.0f64, 0.0f64);
    for r in &rows {
        let e = &r.engine.delta_v_m_s;
        let flown = r.flown.expect("a flown burn");
        let dt = (flown.t_s - r.engine.t_s).abs();
        assert!(dt < TICK_S, "deputy {}: burn {} s apart", r.deputy, dt);
        worst_t = worst_t.max(dt);

        assert_eq!(
            r.at_engine_instant_hybrid_m_s, *e,
            "deputy {}: the loop's decision at the engine's states is not the engine's",
            r.deputy
        );
        let ulp = r.chief_speed_m_s * f64::EPSILON;
        let feed = norm(&difference(&r.at_engine_instant_m_s, e));
        assert!(
            feed <= 1e-9 * norm(e) + ROUND_TRIP_ULPS * ulp,
            "deputy {} at t = {}: {feed:e} m/s off the engine's {:e} m/s",
            r.deputy,
            r.engine.t_s,
            norm(e)
        );
        worst_feed = worst_feed.max(feed / ulp);

        let rel = relative(&flown.delta_v_m_s, e);
        assert!(
            rel <= FLOWN_RTOL,
            "deputy {}: flown burn off by {rel:e}",
            r.deputy
        );
        worst_flown = worst_flown.max(rel);
    }
    eprintln!(
        "burn times within {worst_t:.1e} s; at the engine's instant within {worst_feed:.1} ulp \
         of the chief's speed; flown within {worst_flown:.1e} relative"
    );
}
