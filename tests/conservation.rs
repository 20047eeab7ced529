//! Conservation laws over 100 orbits with DOP853 at tight tolerance, as end-to-end checks of the
//! integrator together with the force models. Truth: the invariants themselves.
//! - ECI two-body (`InertialBodies`, one body, point mass): specific energy and the angular
//!   momentum vector;
//! - ECI with J2: the energy `v^2/2 + U_J2` (`InertialBodies::energy`) and the polar component
//!   `h_z` of the angular momentum (J2 is axisymmetric about Z);
//! - the chief in hybrid elements `[r, v_x, h, Omega, i, theta]` (`ChiefDynamics`, J2, no drag):
//!   its J2 energy (`ChiefDynamics::energy`) and `h cos i` (its `h_z`).
//!
//! Orbits: semi-major axis 500 km above the equatorial radius, i = 45 deg, e = 0 and e = 0.1.
//! Each invariant is sampled 10 times per orbit (dense output of `Integrator::advance`), and
//! the largest deviation from its initial value over the run, relative to the initial
//! magnitude, is asserted.

use swarm_core::constants::{MU_EARTH_M3_S2, R_EARTH_M};
use swarm_core::dynamics::{ChiefDynamics, Gravity, GravityField, InertialBodies};
use swarm_core::frames::{elements_to_eci, elements_to_hybrid, ClassicalElements};
use swarm_core::integrate::{
    Integrator, IntegratorOptions, Method, OdeSystem, Outcome, Stats, Tolerance,
};
use swarm_core::propagation::sample_times;
use swarm_tests::period_s;

/// Length of every run [orbits].
const ORBITS: f64 = 100.0;
/// Samples of the invariants per orbit.
const SAMPLES_PER_ORBIT: u32 = 10;

/// Required conservation: largest relative deviation over the run.
const CONSERVATION_TOL: f64 = 1e-11;

/// ECI tolerances: rtol on every component, atol 1e-7 m on position and 1e-10 m/s on velocity
/// (about 1.5e-14 of |r| and |v|, so rtol governs). Measured maxima over 100 orbits: 1.7e-12
/// (two-body energy, e = 0.1) and 2.4e-12 (J2 energy, e = 0.1); DOP853's energy error is a
/// systematic drift, linear in time. With atol = 1e-6 m (and 1e-6 or 1e-9 m/s) the e = 0.1
/// energy reaches 6e-12 to 8e-12, too close to the target.
const ECI_RTOL: f64 = 1e-13;
/// Absolute tolerance of the ECI positions [m].
const ECI_ATOL_M: f64 = 1e-7;
/// Absolute tolerance of the ECI velocities [m/s].
const ECI_ATOL_M_S: f64 = 1e-10;

/// Chief tolerance, in the form of `ChiefPropagator::new`: no relative part, absolute
/// `tol * [r0, v0, h0, 1 rad, 1 rad, 1 rad]` (v0 = h0/r0), so the growing argument of latitude
/// does not loosen the control. Measured maxima over 100 orbits: energy 3.8e-14 (e = 0) and
/// 2.4e-13 (e = 0.1), h cos i 1.0e-14.
const CHIEF_TOL: f64 = 1e-13;

/// J2 must visibly move the orbit plane over 100 orbits (nodal regression of ~5 deg/day),
/// otherwise the J2 cases would not test anything: the in-plane components of h/|h| change by
/// far more than this (measured 0.43; the chief's node moves by 0.62 rad).
const J2_PLANE_MOTION_MIN: f64 = 1e-2;

fn elements(e: f64) -> ClassicalElements {
    ClassicalElements {
        a_m: R_EARTH_M + 500e3,
        e,
        inc_rad: 45f64.to_radians(),
        raan_rad: 30f64.to_radians(),
        argp_rad: 60f64.to_radians(),
        nu_rad: 10f64.to_radians(),
    }
}

/// Integrates `sys` from `y0` over [`ORBITS`] orbits of period `period` with DOP853 and returns
/// the maximum over the samples of each entry of `deviation(y)`.
fn max_over_run<S: OdeSystem>(
    sys: S,
    opts: IntegratorOptions,
    y0: &[f64],
    period: f64,
    deviation: &dyn Fn(&[f64]) -> Vec<f64>,
) -> (Vec<f64>, Stats) {
    let times = sample_times(period, ORBITS, SAMPLES_PER_ORBIT);
    let t_end = *times.last().unwrap();
    let mut integ = Integrator::new(sys, Method::Dop853, opts).unwrap();
    integ.reset(0.0, y0).unwrap();
    let mut worst = vec![0.0f64; deviation(y0).len()];
    let mut next = 0;
    let o = integ.advance(t_end, t_end, &times, &mut next, &[], &mut |_, _, y| {
        for (w, d) in worst.iter_mut().zip(deviation(y)) {
            *w = w.max(d);
        }
    });
    assert!(matches!(o, Outcome::Finished), "{o}");
    assert_eq!(next, times.len());
    (worst, integ.stats())
}

fn eci_options() -> IntegratorOptions {
    let mut o = IntegratorOptions::new(Method::Dop853, ECI_RTOL, ECI_ATOL_M);
    let (p, v) = (ECI_ATOL_M, ECI_ATOL_M_S);
    o.atol = Tolerance::PerComponent(vec![p, p, p, v, v, v]);
    o
}

fn angular_momentum(y: &[f64]) -> [f64; 3] {
    [
        y[1] * y[5] - y[2] * y[4],
        y[2] * y[3] - y[0] * y[5],
        y[0] * y[4] - y[1] * y[3],
    ]
}

fn norm(a: &[f64; 3]) -> f64 {
    (a[0] * a[0] + a[1] * a[1] + a[2] * a[2]).sqrt()
}

/// Runs one ECI case and returns `[energy, |h - h0| / |h0|, h_z, in-plane motion of h/|h|]`.
fn eci_case(gravity: Gravity, e: f64) -> (Vec<f64>, Stats) {
    let el = elements(e);
    let y0 = elements_to_eci(&el, MU_EARTH_M3_S2).to_array();
    let body = InertialBodies {
        field: GravityField::earth(gravity),
        drag: vec![None],
    };
    let (e0, h0) = (body.energy(&y0), angular_momentum(&y0));
    let h0n = norm(&h0);
    let dev = |y: &[f64]| {
        let h = angular_momentum(y);
        let dh = [h[0] - h0[0], h[1] - h0[1], h[2] - h0[2]];
        let plane = ((h[0] / norm(&h) - h0[0] / h0n).powi(2)
            + (h[1] / norm(&h) - h0[1] / h0n).powi(2))
        .sqrt();
        vec![
            (body.energy(&std::array::from_fn(|k| y[k])) - e0).abs() / e0.abs(),
            norm(&dh) / h0n,
            (h[2] - h0[2]).abs() / h0[2].abs(),
            plane,
        ]
    };
    let (w, st) = max_over_run(body.clone(), eci_options(), &y0, period_s(el.a_m), &dev);
    println!(
        "ECI {gravity:?} e = {e}: energy {:.2e}, |h - h0|/|h0| {:.2e}, h_z {:.2e}, \
         plane motion {:.2e}; {} steps",
        w[0], w[1], w[2], w[3], st.steps
    );
    (w, st)
}

#[test]
fn two_body_energy_and_angular_momentum_are_conserved() {
    for e in [0.0, 0.1] {
        let (w, _) = eci_case(Gravity::Kepler, e);
        assert!(w[0] < CONSERVATION_TOL, "e = {e}: energy {:e}", w[0]);
        assert!(
            w[1] < CONSERVATION_TOL,
            "e = {e}: angular momentum {:e}",
            w[1]
        );
    }
}

#[test]
fn j2_energy_and_polar_angular_momentum_are_conserved() {
    for e in [0.0, 0.1] {
        let (w, _) = eci_case(Gravity::J2, e);
        assert!(w[0] < CONSERVATION_TOL, "e = {e}: J2 energy {:e}", w[0]);
        assert!(w[2] < CONSERVATION_TOL, "e = {e}: h_z {:e}", w[2]);
        assert!(
            w[3] > J2_PLANE_MOTION_MIN,
            "e = {e}: J2 does not move the plane ({:e})",
            w[3]
        );
    }
}

#[test]
fn chief_hybrid_elements_conserve_j2_energy() {
    for e in [0.0, 0.1] {
        let el = elements(e);
        let x0 = elements_to_hybrid(&el, MU_EARTH_M3_S2);
        let dynamics = ChiefDynamics {
            field: GravityField::earth(Gravity::J2),
            drag: None,
        };
        // Per-component tolerances as in ChiefPropagator::new.
        let scale = [x0[0], x0[2] / x0[0], x0[2], 1.0, 1.0, 1.0];
        let mut opts = IntegratorOptions::new(Method::Dop853, 0.0, 0.0);
        opts.rtol = Tolerance::PerComponent(vec![0.0; 6]);
        opts.atol = Tolerance::PerComponent(scale.iter().map(|s| CHIEF_TOL * s).collect());
        let (e0, hz0) = (dynamics.energy(&x0), x0[2] * x0[4].cos());
        let dev = |y: &[f64]| {
            let x: [f64; 6] = y.try_into().unwrap();
            vec![
                (dynamics.energy(&x) - e0).abs() / e0.abs(),
                (x[2] * x[4].cos() - hz0).abs() / hz0.abs(),
                (x[3] - x0[3]).abs(),
            ]
        };
        let (w, st) = max_over_run(dynamics, opts, &x0, period_s(el.a_m), &dev);
        println!(
            "chief e = {e}: energy {:.2e}, h cos i {:.2e}, node moved {:.2e} rad; {} steps",
            w[0], w[1], w[2], st.steps
        );
        assert!(w[0] < CONSERVATION_TOL, "e = {e}: chief energy {:e}", w[0]);
        assert!(w[1] < CONSERVATION_TOL, "e = {e}: chief h cos i {:e}", w[1]);
        assert!(
            w[2] > J2_PLANE_MOTION_MIN,
            "e = {e}: J2 does not move the node"
        );
    }
}
