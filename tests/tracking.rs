//! Tracking control on J2-invariant reference orbits (Morgan et al., Section V.C, Eqs. 43-44),
//! end to end through the `swarm-cli track` scenario and campaign (`swarm_core::tracking`):
//! - (a) the closure of the J2-invariant reference at the nominal chief: what closes at the
//!   paper's "few mm" (the orbit's centre) and what does not (the state, metres, because the
//!   in-plane ellipse turns at the apsidal rate; checked here against the first-order rate
//!   computed from the constants, and against the free flight's departure rate);
//! - (b) the comparison of following the J2 references and the HCW concentric PRO (Eq. 14)
//!   under J2 and J2 + drag: delta-V per orbit and free drift per orbit;
//! - (c) the navigation/actuator errors are seeded: same seed, same numbers; another seed,
//!   other numbers; 1 and 2 rayon threads give the same numbers;
//! - (d) zero error sigmas reproduce the error-free flights bit for bit.
//!
//! Run with `cargo test --release -p swarm-tests --test tracking -- --nocapture` to see the
//! measured numbers (docs/REPRODUCTION.tracking.md tabulates them).

use std::f64::consts::TAU;
use swarm_core::constants::{J2_EARTH, R_EARTH_M};
use swarm_core::tracking::{
    parse_tracking_scenario, run_tracking, J2InvariantReference, PreparedTracking, ReferenceKind,
    TrackingOutput, TrackingSummary,
};

/// The nominal chief of examples/nominal.toml (500 km, e = 0, i = 45 deg, theta0 = 45 deg).
const CHIEF: &str = "[chief]\naltitude_km = 500.0\neccentricity = 0.0\ninclination_deg = 45.0\n\
raan_deg = 0.0\narg_perigee_deg = 0.0\ntrue_anomaly_deg = 45.0\n";

/// Parses, prepares and runs `body` after the nominal chief.
fn run(body: &str) -> (PreparedTracking, TrackingOutput, TrackingSummary) {
    let text = format!("{CHIEF}{body}");
    let s = parse_tracking_scenario(&text).unwrap();
    let p = s.prepare().unwrap();
    let out = run_tracking(&p).unwrap();
    let summary = TrackingSummary::new(&s, &p, &out, "ok".into());
    (p, out, summary)
}

/// The mean metrics of the case (reference, drag, controlled, errors).
fn case(
    s: &TrackingSummary,
    reference: ReferenceKind,
    drag: bool,
    controlled: bool,
    errors: bool,
) -> &swarm_core::tracking::FlightMetrics {
    &s.cases
        .iter()
        .find(|c| {
            c.reference == reference
                && c.drag == drag
                && c.controlled == controlled
                && c.errors == errors
        })
        .unwrap_or_else(|| panic!("no case {reference:?} {drag} {controlled} {errors}"))
        .mean
}

/// (a) The paper says the one-orbit trajectory of Eqs. 43-44 closes to "a few mm". At the
/// nominal chief, for the default deputy 490 m away:
/// - the drift of the orbit's centre (the mean of the fitted change per orbit) is at that
///   level: measured 3.43 mm/orbit, required between 1 and 10 mm/orbit;
/// - the state closes to metres, not mm (measured 2.95 m after one orbit of the argument of
///   latitude, required between 1 and 5 m): the in-plane ellipse advances in phase by the
///   apsidal rotation per orbit, `2 pi 3/4 J2 (R_e/a)^2 (5 cos^2 i - 1)` for a circular chief,
///   computed here from the constants (6.58e-3 rad; the fit must agree within 1 %);
/// - consequently a deputy placed by Eq. 41 and left free under J2 departs from the closed
///   reference at a rate between that phase shift times the smallest and the largest in-plane
///   semi-axis of the ellipse (measured 2.88 m/orbit; bounds 1.86 and 3.72 m/orbit), while its
///   distance from the natural (unclosed) J2 trajectory stays below 1e-6 m: the closed
///   reference's departure is the ellipse's rotation, not an integration artefact.
/// - the closed reference itself is exactly periodic in the argument of latitude.
#[test]
fn closure_of_the_j2_invariant_reference_at_the_nominal_chief() {
    let (p, out, s) = run(
        "[dynamics]\nmodel = \"j2\"\n[cases]\nreferences = [\"j2_invariant\", \"j2_natural\"]\n\
         errors = []\n",
    );
    let r: &J2InvariantReference = out.references[0].closed().unwrap();
    let d = r.diagnostics;
    eprintln!("closure after one orbit of theta: {:?}", r.closure);
    eprintln!("closure after 2 pi / omega_z: {:?}", r.closure_at_period);
    eprintln!("diagnostics: {d:?}");
    assert!(
        d.centre_drift_norm_m > 1e-3 && d.centre_drift_norm_m < 1e-2,
        "centre drift {} m/orbit",
        d.centre_drift_norm_m
    );
    let e = r.closure.position_error_m;
    assert!(e > 1.0 && e < 5.0, "closure {e} m");

    let el = s.chief.inclination_deg.to_radians();
    let a = R_EARTH_M + s.chief.altitude_km * 1e3;
    let apsidal = TAU * 0.75 * J2_EARTH * (R_EARTH_M / a).powi(2) * (5.0 * el.cos().powi(2) - 1.0);
    eprintln!(
        "in-plane phase shift {} rad/orbit, first-order apsidal {apsidal}",
        d.inplane_phase_shift_rad
    );
    assert!(
        (d.inplane_phase_shift_rad - apsidal).abs() < 0.01 * apsidal,
        "{} vs {apsidal}",
        d.inplane_phase_shift_rad
    );

    let h1 = r.series.amplitude(1);
    let (lo, hi) = (apsidal * h1[0].min(h1[1]), apsidal * h1[0].max(h1[1]));
    let free = case(&s, ReferenceKind::J2Invariant, false, false, false);
    eprintln!(
        "free departure from the closed reference {} m/orbit (bounds {lo} .. {hi})",
        free.deviation_rate_m_per_orbit
    );
    assert!(
        free.deviation_rate_m_per_orbit > lo && free.deviation_rate_m_per_orbit < hi,
        "{free:?}"
    );
    let natural = case(&s, ReferenceKind::J2Natural, false, false, false);
    assert!(natural.max_position_error_m < 1e-6, "{natural:?}");

    let theta0 = p.chief0[5];
    let (x0, x1) = (
        r.at_argument_of_latitude(theta0),
        r.at_argument_of_latitude(theta0 + TAU),
    );
    for k in 0..3 {
        for i in 0..3 {
            assert!(
                (x0[k][i] - x1[k][i]).abs() < 1e-9,
                "derivative {k}, axis {i}"
            );
        }
    }
}

/// (b) Following each reference for 20 orbits with the impulsive LQR (10 impulses per orbit,
/// weights 1 m, 1 mm/s, 1 mm/s), without errors, under J2 + drag and J2 alone. Measured:
/// - the closed J2-invariant reference costs 0.548 (J2 + drag) and 0.563 (J2) of the HCW PRO's
///   delta-V per orbit (4.97e-3 vs 9.07e-3 m/s/orbit with drag): less, but not "far less",
///   because holding any closed curve fights the apsidal rotation of (a), metres per orbit;
///   required between 0.4 and 0.7;
/// - the natural J2 trajectory (the J2-invariant orbit not closed) costs 0.0093 of the HCW
///   PRO's with drag (8.44e-5 m/s/orbit, required < 0.02: the controller only fights the drag
///   the reference leaves out) and nothing without drag (2e-11 m/s/orbit, required < 1e-8:
///   the reference is then the truth's own trajectory);
/// - free drift (Eq. 1, max |y| convention) of a deputy placed by Eq. 14: 5.96 m/orbit under
///   J2 (required > 1 m/orbit); placed by Eq. 41: 15.6 mm/orbit (required < 30 mm/orbit), a
///   ratio of 381 (required > 100). The paper's 20 m/orbit and 7.55 mm/orbit are means over
///   its 500-deputy swarm over 500 orbits (docs/REPRODUCTION.tracking.md runs that too);
/// - with drag the tracking error of the closed reference stays below 0.5 m RMS (measured
///   0.17 m), the HCW PRO's below 1 m (0.48 m).
#[test]
fn following_the_j2_references_costs_less_than_the_hcw_pro() {
    let (_, _, s) = run(
        "[dynamics]\nmodel = \"j2_drag\"\n[cases]\nreferences = [\"j2_invariant\", \"j2_natural\", \
         \"hcw_pro\"]\ndrag = [true, false]\nerrors = [false]\n[output]\norbits = 20.0\n",
    );
    for drag in [true, false] {
        let dv = |k| case(&s, k, drag, true, false).delta_v_per_orbit_m_s;
        let (closed, natural, pro) = (
            dv(ReferenceKind::J2Invariant),
            dv(ReferenceKind::J2Natural),
            dv(ReferenceKind::HcwPro),
        );
        eprintln!(
            "drag {drag}: dV/orbit closed J2 {closed:.4e}, natural J2 {natural:.4e}, HCW PRO \
             {pro:.4e} m/s; ratios {:.4} {:.3e}",
            closed / pro,
            natural / pro
        );
        let ratio = closed / pro;
        assert!(ratio > 0.4 && ratio < 0.7, "closed / PRO = {ratio}");
        if drag {
            assert!(natural / pro < 0.02, "natural / PRO = {}", natural / pro);
        } else {
            assert!(natural < 1e-8, "natural {natural}");
        }
        let rms = |k| case(&s, k, drag, true, false).rms_position_error_m;
        assert!(rms(ReferenceKind::J2Invariant) < 0.5);
        assert!(rms(ReferenceKind::HcwPro) < 1.0);
    }
    let pro_free = case(&s, ReferenceKind::HcwPro, false, false, false).eq1_drift_m_per_orbit;
    let j2_free = case(&s, ReferenceKind::J2Invariant, false, false, false).eq1_drift_m_per_orbit;
    eprintln!(
        "free Eq. 1 drift under J2: Eq. 14 {pro_free:.4} m/orbit, Eq. 41 {j2_free:.4e} m/orbit, \
         ratio {:.0}",
        pro_free / j2_free
    );
    assert!(pro_free > 1.0, "{pro_free}");
    assert!(j2_free < 0.03, "{j2_free}");
    assert!(pro_free / j2_free > 100.0);
}

/// (b, swarm) The paper's drift numbers are swarm means (Eq. 1, 500 deputies N(0, 0.5 km)).
/// Here 50 deputies N(0, 500 m), seed 1, fly free under J2 for 20 orbits from Eq. 14 and from
/// Eq. 41. Measured: Eq. 14 drifts 19.27 m/orbit (required 10 to 40, "tens of m"; the paper
/// reports 20.0), Eq. 41 10.97 mm/orbit (required below 20 mm/orbit; the paper's 7.55 is over
/// 500 orbits, and 500 deputies over 500 orbits give 7.81 here, docs/REPRODUCTION.tracking.md:
/// a 20-orbit rate also carries the slow change of max |y| as the ellipses turn, which is not
/// linear in time). The closed references' centres
/// drift 8.68 mm/orbit on average (required 3 to 15 mm/orbit), while their states close to
/// 5.88 m on average (required above 1 m): the "few mm" holds for the centre, not the state.
#[test]
fn free_drift_of_a_swarm_is_tens_of_m_per_orbit_for_eq14_and_mm_for_eq41() {
    let (_, _, s) = run(
        "[dynamics]\nmodel = \"j2\"\n[reference]\nswarm = { deputies = 50, sigma_m = 500.0, \
         seed = 1 }\n[cases]\nreferences = [\"j2_invariant\", \"hcw_pro\"]\nerrors = []\n\
         [output]\norbits = 20.0\n",
    );
    assert_eq!(s.n_deputies, 50);
    let pro = case(&s, ReferenceKind::HcwPro, false, false, false).eq1_drift_m_per_orbit;
    let j2 = case(&s, ReferenceKind::J2Invariant, false, false, false).eq1_drift_m_per_orbit;
    let r = &s.reference;
    eprintln!(
        "swarm free drift: Eq. 14 {pro:.4} m/orbit, Eq. 41 {j2:.4e} m/orbit; closed references: \
         centre drift {:.4e} m/orbit, closure {:.3} m",
        r.mean_centre_drift_m_per_orbit, r.mean_closure_position_error_m
    );
    assert!(pro > 10.0 && pro < 40.0, "{pro}");
    assert!(j2 > 0.0 && j2 < 0.02, "{j2}");
    assert!(
        r.mean_centre_drift_m_per_orbit > 3e-3 && r.mean_centre_drift_m_per_orbit < 1.5e-2,
        "{r:?}"
    );
    assert!(r.mean_closure_position_error_m > 1.0, "{r:?}");
}

/// The flights of a short campaign with errors: three deputies, both references, J2 + drag.
fn with_errors(seed: u64, sigmas: &str) -> String {
    format!(
        "[dynamics]\nmodel = \"j2_drag\"\n[reference]\npositions_m = [[200.0, -400.0, 200.0], \
         [-300.0, 100.0, 250.0], [50.0, 600.0, -100.0]]\n[errors]\nseed = {seed}\n{sigmas}\n\
         [cases]\nreferences = [\"j2_invariant\", \"hcw_pro\"]\ndrag = [true]\n\
         errors = [false, true]\nfree = false\n[output]\norbits = 5.0\nhistory = true\n"
    )
}

/// (c) The errors are a deterministic function of the seed and the deputy: the same seed gives
/// identical flights (metrics and every history row), another seed different ones, and the
/// campaign (flights in parallel) gives identical flights on 1 and 2 rayon threads. The errors
/// also cost: more delta-V and a larger tracking error than the error-free flights.
#[test]
fn errors_are_seeded_and_runs_do_not_depend_on_the_thread_count() {
    let text = with_errors(7, "");
    let (_, a, sa) = run(&text);
    let (_, b, _) = run(&text);
    assert_eq!(a.cases, b.cases);
    let (_, c, _) = run(&with_errors(8, ""));
    let erred = |o: &TrackingOutput| {
        o.cases
            .iter()
            .filter(|c| c.spec.errors)
            .cloned()
            .collect::<Vec<_>>()
    };
    let clean = |o: &TrackingOutput| {
        o.cases
            .iter()
            .filter(|c| !c.spec.errors)
            .cloned()
            .collect::<Vec<_>>()
    };
    assert_ne!(erred(&a), erred(&c));
    assert_eq!(clean(&a), clean(&c));

    let prepared = parse_tracking_scenario(&format!("{CHIEF}{text}"))
        .unwrap()
        .prepare()
        .unwrap();
    let on = |threads| {
        rayon::ThreadPoolBuilder::new()
            .num_threads(threads)
            .build()
            .unwrap()
            .install(|| run_tracking(&prepared).unwrap())
    };
    let (one, two) = (on(1), on(2));
    assert_eq!(one.cases, two.cases);
    assert_eq!(one.cases, a.cases);

    for k in [ReferenceKind::J2Invariant, ReferenceKind::HcwPro] {
        let (e, n) = (
            case(&sa, k, true, true, true),
            case(&sa, k, true, true, false),
        );
        assert!(e.delta_v_per_orbit_m_s > n.delta_v_per_orbit_m_s, "{k:?}");
        assert!(e.rms_position_error_m > n.rms_position_error_m, "{k:?}");
    }
}

/// (d) With every sigma zero the flights "with errors" are the error-free flights, bit for bit
/// (metrics and history): the error model adds exact zeros and scales by exactly 1.
#[test]
fn zero_sigmas_equal_the_error_free_flights() {
    let (p, out, _) = run(&with_errors(
        3,
        "navigation_position_sigma_m = 0.0\nnavigation_velocity_sigma_m_s = 0.0\n\
         actuator_magnitude_sigma = 0.0\nactuator_direction_sigma_deg = 0.0",
    ));
    assert_eq!(p.cases.len(), 4);
    for c in out.cases.iter().filter(|c| c.spec.errors) {
        let twin = out
            .cases
            .iter()
            .find(|d| !d.spec.errors && d.spec.reference == c.spec.reference)
            .unwrap();
        assert_eq!(c.flights, twin.flights, "{:?}", c.spec);
        assert!(c.flights.iter().all(|f| f
            .as_ref()
            .is_some_and(|f| f.metrics.delta_v_total_m_s > 0.0)));
    }
}
