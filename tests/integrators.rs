//! End-to-end validation of the Runge-Kutta integrators (`swarm_core::integrate`) against
//! independent truth:
//! - the exact two-body (Kepler) solution, from Kepler's equation solved by Newton's method in
//!   this file: orders of convergence of RK45 (DOPRI5), DOP853 and RK4 at fixed steps, DOP853's
//!   accuracy over 10 orbits, dense output, event location and impulsive state resets;
//! - Hairer's published DOPRI5 output on the Arenstorf orbit (`dr_dopri5.f`) and the Fortran
//!   `dop853.f` log of Van der Pol (russell_ode's `fortran_dop853_van_der_pol.txt`): step
//!   counts exactly and the final states;
//! - a line-by-line port of `dop853.f` (not a published number) for DOP853 on Arenstorf;
//! - the integrator's own contracts: failures are [`Outcome`] values, never panics, and output
//!   at sample times never changes the step sequence.
//!
//! Units: the Kepler problem is planar and normalised, `mu = 1`, `a = 1` (period `2 pi`), state
//! `[x, y, vx, vy]`, perigee on +x at t = 0.

use std::cell::Cell;
use std::convert::Infallible;
use std::f64::consts::{PI, TAU};

use rand::{Rng, SeedableRng};
use rand_chacha::ChaCha8Rng;
use swarm_core::integrate::{
    Direction, Event, Integrator, IntegratorOptions, Method, OdeSystem, Outcome, Stats,
};

// ---------------------------------------------------------------------------------------------
// Problems and their exact solutions.

/// Planar two-body problem with `mu = 1`.
#[derive(Clone, Copy)]
struct Kepler;

impl OdeSystem for Kepler {
    type Error = Infallible;
    fn dim(&self) -> usize {
        4
    }
    fn rhs(&self, _t: f64, y: &[f64], d: &mut [f64]) -> Result<(), Infallible> {
        let r2 = y[0] * y[0] + y[1] * y[1];
        let k = -1.0 / (r2 * r2.sqrt());
        d[0] = y[2];
        d[1] = y[3];
        d[2] = k * y[0];
        d[3] = k * y[1];
        Ok(())
    }
}

/// Eccentric anomaly from the mean anomaly `m` (Newton's method on `E - e sin E = M`).
fn eccentric_anomaly(m: f64, e: f64) -> f64 {
    let mut ea = if e < 0.8 { m } else { PI.copysign(m) };
    for _ in 0..50 {
        let d = (ea - e * ea.sin() - m) / (1.0 - e * ea.cos());
        ea -= d;
        if d.abs() <= 1e-15 * (1.0 + ea.abs()) {
            break;
        }
    }
    ea
}

/// The exact planar two-body state (`mu = 1`) at `t0 + dt` from the state `s0` at `t0`: elements
/// from the state, Kepler's equation, back to the state.
fn kepler_exact(s0: &[f64; 4], dt: f64) -> [f64; 4] {
    let (rx, ry, vx, vy) = (s0[0], s0[1], s0[2], s0[3]);
    let r = (rx * rx + ry * ry).sqrt();
    let v2 = vx * vx + vy * vy;
    let rv = rx * vx + ry * vy;
    let a = 1.0 / (2.0 / r - v2);
    let ex = (v2 - 1.0 / r) * rx - rv * vx;
    let ey = (v2 - 1.0 / r) * ry - rv * vy;
    let e = (ex * ex + ey * ey).sqrt();
    let w = ey.atan2(ex);
    let sqrt_a = a.sqrt();
    let e0 = (rv / sqrt_a).atan2(1.0 - r / a); // (e sin E0, e cos E0)
    let m0 = e0 - e * e0.sin();
    let n = 1.0 / (a * sqrt_a);
    let ea = eccentric_anomaly(m0 + n * dt, e);
    let (se, ce) = ea.sin_cos();
    let b = (1.0 - e * e).sqrt();
    let rn = a * (1.0 - e * ce);
    let (px, py) = (a * (ce - e), a * b * se);
    let (qx, qy) = (-sqrt_a * se / rn, sqrt_a * b * ce / rn);
    let (sw, cw) = w.sin_cos();
    [
        cw * px - sw * py,
        sw * px + cw * py,
        cw * qx - sw * qy,
        sw * qx + cw * qy,
    ]
}

/// The state at perigee of the orbit with `a = 1` and eccentricity `e`, perigee on +x.
fn perigee_state(e: f64) -> [f64; 4] {
    [1.0 - e, 0.0, 0.0, ((1.0 + e) / (1.0 - e)).sqrt()]
}

/// Arenstorf orbit, exactly as `FAREN` of Hairer's `dr_dopri5.f`.
#[derive(Clone, Copy)]
struct Arenstorf;

const AREN_MU: f64 = 0.012277471;
const AREN_Y0: [f64; 4] = [0.994, 0.0, 0.0, -2.00158510637908252240537862224];
const AREN_XEND: f64 = 17.0652165601579625588917206249;

impl OdeSystem for Arenstorf {
    type Error = Infallible;
    fn dim(&self) -> usize {
        4
    }
    fn rhs(&self, _t: f64, y: &[f64], f: &mut [f64]) -> Result<(), Infallible> {
        let amu = AREN_MU;
        let amup = 1.0 - amu;
        f[0] = y[2];
        f[1] = y[3];
        let mut r1 = (y[0] + amu) * (y[0] + amu) + y[1] * y[1];
        r1 *= r1.sqrt();
        let mut r2 = (y[0] - amup) * (y[0] - amup) + y[1] * y[1];
        r2 *= r2.sqrt();
        f[2] = y[0] + 2.0 * y[3] - amup * (y[0] + amu) / r1 - amu * (y[0] - amup) / r2;
        f[3] = y[1] - 2.0 * y[2] - amup * y[1] / r1 - amu * y[1] / r2;
        Ok(())
    }
}

/// Van der Pol, exactly as `FVPOL` of Hairer's `dr_dop853.f` (`EPS = 1e-3`).
#[derive(Clone, Copy)]
struct VanDerPol;

impl OdeSystem for VanDerPol {
    type Error = Infallible;
    fn dim(&self) -> usize {
        2
    }
    fn rhs(&self, _t: f64, y: &[f64], f: &mut [f64]) -> Result<(), Infallible> {
        f[0] = y[1];
        f[1] = ((1.0 - y[0] * y[0]) * y[1] - y[0]) / 1.0e-3;
        Ok(())
    }
}

// ---------------------------------------------------------------------------------------------
// Helpers.

fn options(method: Method, rtol: f64, atol: f64) -> IntegratorOptions {
    IntegratorOptions::new(method, rtol, atol)
}

/// Integrates `sys` from `(t0, y0)` to `t_end` (steps land on `t_end`) and returns the
/// integrator and the outcome.
fn run_to<S: OdeSystem>(
    sys: S,
    method: Method,
    opts: IntegratorOptions,
    t0: f64,
    y0: &[f64],
    t_end: f64,
) -> (Integrator<S>, Outcome<S::Error>) {
    let mut integ = Integrator::new(sys, method, opts).expect("valid options");
    if let Err(o) = integ.reset(t0, y0) {
        return (integ, o);
    }
    let mut next = 0;
    let o = integ.advance(t_end, t_end, &[], &mut next, &[], &mut |_, _, _| {});
    (integ, o)
}

fn norm2(a: &[f64]) -> f64 {
    a.iter().map(|v| v * v).sum::<f64>().sqrt()
}

/// Position error of the first two components against an exact state.
fn pos_err(y: &[f64], exact: &[f64; 4]) -> f64 {
    ((y[0] - exact[0]).powi(2) + (y[1] - exact[1]).powi(2)).sqrt()
}

/// Least-squares slope of `ln(err)` against `ln(h)`.
fn fitted_order(h: &[f64], err: &[f64]) -> f64 {
    let x: Vec<f64> = h.iter().map(|v| v.ln()).collect();
    let y: Vec<f64> = err.iter().map(|v| v.ln()).collect();
    let n = x.len() as f64;
    let (mx, my) = (x.iter().sum::<f64>() / n, y.iter().sum::<f64>() / n);
    let sxy: f64 = x.iter().zip(&y).map(|(a, b)| (a - mx) * (b - my)).sum();
    let sxx: f64 = x.iter().map(|a| (a - mx).powi(2)).sum();
    sxy / sxx
}

// ---------------------------------------------------------------------------------------------
// Orders of convergence at fixed steps.

/// Eccentricity of the convergence orbit (the perigee passage dominates the error).
const CONV_E: f64 = 0.2;
/// Span of the convergence runs: one period.
const CONV_SPAN: f64 = TAU;
/// Tolerance of the "fixed-step" runs of the adaptive methods: so loose that every error norm
/// is far below 1, so no step is rejected and the controller's growth proposal is always
/// clipped back to `h_max_s = h` (the runs assert 0 rejections and exactly N steps).
const LOOSE_TOL: f64 = 1e6;

/// Step counts per period for DOPRI5: h from 2 pi/100 to 2 pi/560. Measured local slopes
/// between neighbours: 5.08, 5.13, 5.13, 5.11, 5.12 (error 8.9e-8 down to 1.3e-11); at
/// N = 800 and beyond the error (2.4e-12) starts to feel round-off (~1e-13).
const RK45_STEPS: [u64; 6] = [100, 140, 200, 280, 400, 560];
/// Step counts per period for DOP853: measured local slopes 7.40, 7.64, 7.78, 7.86 (error
/// 1.7e-8 down to 4.1e-13); at N = 140 the error is at the round-off floor (~1e-14).
const DOP853_STEPS: [u64; 5] = [25, 35, 50, 70, 100];
/// Step counts per period for RK4: measured local slopes 4.11, 4.06, 4.03.
const RK4_STEPS: [u64; 4] = [200, 400, 800, 1600];

/// Allowed deviation of DOPRI5's fitted order from 5: in the asymptotic range above round-off
/// the local slopes sit at 5.1 (fit 5.12; the 6th-order term of DOPRI5's deliberately small
/// 5th-order error constant is not negligible yet), and coarser steps (N = 50-70) are
/// pre-asymptotic with slopes up to 6.4; 0.3 is twice the observed bias.
const RK45_ORDER_MARGIN: f64 = 0.3;
/// Allowed deviation of DOP853's fitted order from 8: the 9th-order term still lowers the
/// slope (local slopes rise 7.4 -> 7.9 as h shrinks, fit 7.7), and smaller steps hit the
/// round-off floor; 0.5 leaves room for the pre-asymptotic bias and still excludes order 7.
const DOP853_ORDER_MARGIN: f64 = 0.5;
/// Allowed deviation of RK4's fitted order from 4 (measured 4.07).
const RK4_ORDER_MARGIN: f64 = 0.2;

/// Maximum position error over the step points of one period with `steps` fixed steps.
/// Adaptive methods run with [`LOOSE_TOL`] and `h_init_s = h_max_s = h`; the function asserts that
/// the run took exactly `steps` accepted steps and rejected none, i.e. that the step was fixed.
///
/// The maximum over the orbit rather than the error at one instant: the error vector at a
/// fixed time can pass close to zero as h varies (DOPRI5 ending at 1.3 periods gave local
/// slopes from 3.5 to 8.5), while its maximum over the orbit behaves like C h^p.
fn fixed_step_error(method: Method, steps: u64) -> f64 {
    let h = CONV_SPAN / steps as f64;
    let mut opts = options(method, LOOSE_TOL, LOOSE_TOL);
    if method == Method::Rk4 {
        opts = options(method, 0.0, 0.0);
    }
    opts.h_init_s = h;
    opts.h_max_s = h;
    let y0 = perigee_state(CONV_E);
    let mut integ = Integrator::new(Kepler, method, opts).unwrap();
    integ.reset(0.0, &y0).unwrap();
    let mut worst: f64 = 0.0;
    while integ.t() < CONV_SPAN {
        integ.step(CONV_SPAN).unwrap();
        worst = worst.max(pos_err(integ.y(), &kepler_exact(&y0, integ.t())));
    }
    let st = integ.stats();
    assert_eq!(
        st.rejected, 0,
        "{method} N={steps}: a rejected step, {st:?}"
    );
    assert_eq!(
        (st.steps, st.accepted),
        (steps, steps),
        "{method} N={steps}: {st:?}"
    );
    assert_eq!(integ.t(), CONV_SPAN);
    worst
}

fn measured_order(method: Method, steps: &[u64]) -> f64 {
    let h: Vec<f64> = steps.iter().map(|n| CONV_SPAN / *n as f64).collect();
    let err: Vec<f64> = steps.iter().map(|n| fixed_step_error(method, *n)).collect();
    for (hv, e) in h.iter().zip(&err) {
        println!("{method}: h = {hv:.4e}, max position error = {e:.3e}");
    }
    let p = fitted_order(&h, &err);
    println!("{method}: fitted order {p:.3}");
    p
}

#[test]
fn rk45_converges_at_order_5() {
    let p = measured_order(Method::Rk45, &RK45_STEPS);
    assert!((p - 5.0).abs() < RK45_ORDER_MARGIN, "order {p}");
}

#[test]
fn dop853_converges_at_order_8() {
    let p = measured_order(Method::Dop853, &DOP853_STEPS);
    assert!((p - 8.0).abs() < DOP853_ORDER_MARGIN, "order {p}");
}

#[test]
fn rk4_converges_at_order_4_and_lands_on_the_end() {
    let p = measured_order(Method::Rk4, &RK4_STEPS);
    assert!((p - 4.0).abs() < RK4_ORDER_MARGIN, "order {p}");
    // A step that does not divide the span: 100 full steps and a shortened last one that ends
    // exactly on t_end.
    let t_end = CONV_SPAN;
    let h = t_end / 100.37;
    let mut opts = options(Method::Rk4, 0.0, 0.0);
    opts.h_init_s = h;
    let (integ, o) = run_to(
        Kepler,
        Method::Rk4,
        opts,
        0.0,
        &perigee_state(CONV_E),
        t_end,
    );
    assert_eq!(o, Outcome::Finished);
    assert_eq!(integ.t(), t_end);
    let st = integ.stats();
    assert_eq!(
        (st.steps, st.accepted, st.rejected),
        (101, 101, 0),
        "{st:?}"
    );
    let last = integ.t() - integ.t_prev();
    assert!(
        (last - 0.37 * h).abs() < 1e-9 * h,
        "last step {last}, h {h}"
    );
}

// ---------------------------------------------------------------------------------------------
// Hairer's reference runs.

/// Hairer's `dr_dopri5.f` output, final y1, y2 as printed (`E18.10`).
const AREN_DOPRI5_PRINTED: [f64; 2] = [0.9940021016E+00, 0.8911185692E-05];
/// The full final state of the same run by SciPy's C translation of `dopri5.f`, which
/// reproduces its counts (hairer notes, section (e)).
const AREN_DOPRI5_SCIPY: [f64; 4] = [
    0.994002101581378,
    8.911185482955773e-06,
    0.0014382293732743273,
    -2.0012563001066663,
];
/// Agreement of the final state with the references: the printed values carry 10 significant
/// digits (half a unit of the last printed digit: 5e-11 for y1), and the Fortran/C runs differ
/// from ours only by rounding, which the orbit amplifies by ~3e6 (a 1-ulp change of y1(0)
/// moves y3(xend) by 3.3e-10 in the port of dop853.f). Measured against SciPy: 5.4e-13,
/// 1.8e-12, 3.0e-10, 8.5e-11 for y1..y4.
const AREN_STATE_TOL: f64 = 1e-9;

#[test]
fn dopri5_arenstorf_matches_hairer() {
    let mut opts = options(Method::Rk45, 1e-7, 1e-7);
    opts.h_init_s = 0.0; // Hairer's hinit
    opts.h_max_s = AREN_XEND; // Hairer's default HMAX = XEND - X
    let (integ, o) = run_to(Arenstorf, Method::Rk45, opts, 0.0, &AREN_Y0, AREN_XEND);
    assert_eq!(o, Outcome::Finished);
    let st = integ.stats();
    let y = integ.y();
    println!("DOPRI5 Arenstorf: {st:?}, y = {y:?}");
    for k in 0..4 {
        println!("  y{} - scipy = {:.2e}", k + 1, y[k] - AREN_DOPRI5_SCIPY[k]);
    }
    // fcn= 1442 step= 240 accpt= 216 rejct= 22 (Hairer's printed counts).
    assert_eq!(st.rhs_evaluations, 1442);
    assert_eq!(st.steps, 240);
    assert_eq!(st.accepted, 216);
    assert_eq!(st.rejected, 22);
    assert_eq!(st.dense_evaluations, 0);
    assert_eq!(integ.t(), AREN_XEND);
    for k in 0..2 {
        assert!(
            (y[k] - AREN_DOPRI5_PRINTED[k]).abs() < AREN_STATE_TOL,
            "y{}",
            k + 1
        );
    }
    for k in 0..4 {
        assert!(
            (y[k] - AREN_DOPRI5_SCIPY[k]).abs() < AREN_STATE_TOL,
            "y{}",
            k + 1
        );
    }
}

/// `fortran_dop853_van_der_pol.txt`: the final state and the dense output printed at
/// x = 0.1, 0.2, ..., 1.9 (CONTD8).
const VDP_FINAL: [f64; 2] = [1.763234540172087E+00, -8.356886819301910E-01];
#[rustfmt::skip]
const VDP_DENSE: [[f64; 2]; 19] = [
    [1.931611417501184E+00, -7.070951240604973E-01],
    [1.858493744364602E+00, -7.571048730691862E-01],
    [1.779738552663070E+00, -8.207783428730331E-01],
    [1.693630125574239E+00, -9.059325720860119E-01],
    [1.597323684590663E+00, -1.028599021502069E+00],
    [1.485399833444327E+00, -1.229027713191856E+00],
    [1.344513388516560E+00, -1.655964097245392E+00],
    [1.102733648413240E+00, -4.482889108091831E+00],
    [-1.959570969570627E+00, 6.898639929483857E-01],
    [-1.888370653007531E+00, 7.357375003150176E-01],
    [-1.812037940682048E+00, 7.932568811217787E-01],
    [-1.729133704161278E+00, 8.685148673473582E-01],
    [-1.637364675331517E+00, 9.733118754352394E-01],
    [-1.532633806061223E+00, 1.134615914816403E+00],
    [-1.406045188743373E+00, 1.434684142405845E+00],
    [-1.227570508060995E+00, 2.379082947865465E+00],
    [1.986867061114394E+00, -6.739232474182355E-01],
    [1.917429871210668E+00, -7.162099941399320E-01],
    [1.843292936171062E+00, -7.685214701753735E-01],
];
/// Relative agreement of the final state with the Fortran log: same step sequence, same
/// formulas, so only rounding differs (measured 7e-15 and 7e-14; the Python port of dop853.f
/// agrees with the log to 1.5e-13).
const VDP_REL_TOL: f64 = 1e-10;
/// Relative agreement of the dense output of y1 with the log (measured 2e-14).
const VDP_DENSE_Y1_REL_TOL: f64 = 1e-12;
/// Relative agreement of the dense output of the stiff component y2 with the log. Its dense
/// coefficients come from stages whose rounding errors are amplified by the stiffness
/// (|df2/dy2| ~ 3e3, the dense weights reach 5e2): the Python port, which follows dop853.f's
/// operation order, differs from the log by 9.4e-11 at x = 1.0 too (ours: 1.1e-10), so the
/// log's dense y2 is reproducible to ~1e-10 only, not to the 1e-13 of the step values.
const VDP_DENSE_Y2_REL_TOL: f64 = 1e-9;

/// The Fortran run's `NFCN = 21553 = 2 + 11*1469 + 1348 + 3*1348` counts the initial f and a
/// HINIT call that is not made (WORK(7) = 1e-6 is given), and the 3 dense stages of every
/// accepted step (IOUT = 2). We count real calls: f0 once, 11 per attempt, the FSAL stage per
/// accepted step, and the 3 dense stages only in steps where a dense value is asked for:
/// `21553 - 2 + 1 - 3*1348 = 17508` plus 3 per step holding a sample.
const VDP_RHS_WITHOUT_DENSE: u64 = 21553 - 2 + 1 - 3 * 1348;

fn vdp_options() -> IntegratorOptions {
    let mut opts = options(Method::Dop853, 1e-9, 1e-9);
    opts.h_init_s = 1e-6;
    opts.h_max_s = 2.0;
    opts
}

#[test]
fn dop853_van_der_pol_matches_fortran() {
    // Without output: exactly the Fortran step sequence.
    let (integ, o) = run_to(
        VanDerPol,
        Method::Dop853,
        vdp_options(),
        0.0,
        &[2.0, 0.0],
        2.0,
    );
    assert_eq!(o, Outcome::Finished);
    let st = integ.stats();
    let y = integ.y().to_vec();
    println!("DOP853 Van der Pol: {st:?}, y = {y:?}");
    assert_eq!((st.steps, st.accepted, st.rejected), (1469, 1348, 121));
    assert_eq!(st.rhs_evaluations, VDP_RHS_WITHOUT_DENSE);
    assert_eq!(st.rhs_evaluations, 17508);
    assert_eq!(st.dense_evaluations, 0);
    for k in 0..2 {
        let rel = (y[k] - VDP_FINAL[k]).abs() / VDP_FINAL[k].abs();
        println!("  y{} relative difference {rel:.2e}", k + 1);
        assert!(
            rel < VDP_REL_TOL,
            "y{}: {} vs {}",
            k + 1,
            y[k],
            VDP_FINAL[k]
        );
    }

    // With the driver's output points: the same steps and final state, the Fortran's dense
    // values, and 3 extra evaluations in each of the 19 steps that hold an output point.
    let samples: Vec<f64> = (1..=19).map(|k| f64::from(k) * 0.1).collect();
    let mut integ = Integrator::new(VanDerPol, Method::Dop853, vdp_options()).unwrap();
    integ.reset(0.0, &[2.0, 0.0]).unwrap();
    let mut got = vec![[0.0; 2]; samples.len()];
    let mut next = 0;
    let o = integ.advance(2.0, 2.0, &samples, &mut next, &[], &mut |k, _, y| {
        got[k] = [y[0], y[1]];
    });
    assert_eq!(o, Outcome::Finished);
    assert_eq!(next, 19);
    let sd = integ.stats();
    assert_eq!((sd.steps, sd.accepted, sd.rejected), (1469, 1348, 121));
    assert_eq!(sd.dense_evaluations, 3 * 19);
    assert_eq!(sd.rhs_evaluations, VDP_RHS_WITHOUT_DENSE + 3 * 19);
    assert_eq!(integ.y(), &y[..]);
    let mut worst = [0.0f64; 2];
    for (g, r) in got.iter().zip(&VDP_DENSE) {
        for k in 0..2 {
            worst[k] = worst[k].max((g[k] - r[k]).abs() / r[k].abs());
        }
    }
    println!(
        "  dense output vs Fortran: max relative difference y1 {:.2e}, y2 {:.2e}",
        worst[0], worst[1]
    );
    assert!(worst[0] < VDP_DENSE_Y1_REL_TOL, "{got:?}");
    assert!(worst[1] < VDP_DENSE_Y2_REL_TOL, "{got:?}");
}

/// DOP853 on Arenstorf with Hairer's defaults (HINIT, rtol = atol = 1e-7): NOT a published
/// number. The reference is a line-by-line Python port of `dop853.f` (DP86CO + HINIT) that
/// reproduces the Fortran Van der Pol log exactly; this test is a regression guard.
const AREN_DOP853_PORT: [f64; 4] = [
    9.9400161158808065e-01,
    4.0977082647474135e-06,
    6.7144621361409085e-04,
    -2.0013337910540758e+00,
];
/// Agreement with the port: only rounding differs, but the Arenstorf orbit amplifies it: in the
/// port, a 1-ulp change of y1(0) moves y3(xend) by 3.3e-10. Measured: 5.5e-13, 1.8e-12,
/// 3.0e-10, 8.6e-11 for y1..y4.
const AREN_DOP853_TOL: f64 = 1e-9;

#[test]
fn dop853_arenstorf_regression_against_port_of_dop853f() {
    let mut opts = options(Method::Dop853, 1e-7, 1e-7);
    opts.h_max_s = AREN_XEND;
    let (integ, o) = run_to(Arenstorf, Method::Dop853, opts, 0.0, &AREN_Y0, AREN_XEND);
    assert_eq!(o, Outcome::Finished);
    let st = integ.stats();
    let y = integ.y();
    println!("DOP853 Arenstorf: {st:?}, y = {y:?}");
    assert_eq!((st.steps, st.accepted, st.rejected), (116, 83, 32));
    // f0 + HINIT's probe + 11 per attempt + FSAL per accepted step (the port's NFCN, IOUT=0).
    assert_eq!(st.rhs_evaluations, 2 + 11 * 116 + 83);
    assert_eq!(st.rhs_evaluations, 1361);
    for k in 0..4 {
        println!("  y{} - port = {:.2e}", k + 1, y[k] - AREN_DOP853_PORT[k]);
        assert!(
            (y[k] - AREN_DOP853_PORT[k]).abs() < AREN_DOP853_TOL,
            "y{}",
            k + 1
        );
    }
}

// ---------------------------------------------------------------------------------------------
// Accuracy, dense output.

/// Tolerance of the 10-orbit runs (rtol = atol, the state is of order 1). At 1e-13 the error
/// after 10 orbits is 2e-12 (e = 0) to 3e-12 (e = 0.1): DOP853 loses energy systematically
/// (measured dE/E = -4e-15 to -5e-14 per orbit at 1e-13), so the along-track error grows
/// quadratically, and 1e-14 is needed for 1e-12 (measured 3.0e-13, 3.7e-13, 4.7e-13 for
/// e = 0, 0.05, 0.1). More eccentric orbits drift faster (e = 0.3: 1.5e-11 even at 1e-14) and
/// would need tolerances below what double precision supports, so they are not asserted.
const TEN_ORBIT_TOL: f64 = 1e-14;
/// Target: position error relative to |r| at the end of 10 orbits.
const TEN_ORBIT_REL_ERR: f64 = 1e-12;

#[test]
fn dop853_holds_1e_12_over_10_orbits() {
    for e in [0.0, 0.05, 0.1] {
        let y0 = perigee_state(e);
        let t_end = 10.0 * TAU;
        let opts = options(Method::Dop853, TEN_ORBIT_TOL, TEN_ORBIT_TOL);
        let (integ, o) = run_to(Kepler, Method::Dop853, opts, 0.0, &y0, t_end);
        assert_eq!(o, Outcome::Finished);
        let exact = kepler_exact(&y0, t_end);
        let rel = pos_err(integ.y(), &exact) / norm2(&exact[..2]);
        println!(
            "e = {e}: 10 orbits, {:?}, relative position error {rel:.2e}",
            integ.stats()
        );
        assert!(rel < TEN_ORBIT_REL_ERR, "e = {e}: {rel:e}");
    }
}

/// Largest tolerance-scaled difference `|a_i - b_i| / (atol + rtol |b_i|)`.
fn scaled_diff(a: &[f64], b: &[f64], rtol: f64, atol: f64) -> f64 {
    a.iter()
        .zip(b)
        .map(|(x, y)| (x - y).abs() / (atol + rtol * y.abs()))
        .fold(0.0, f64::max)
}

/// `n` irregular sample times in (0, t_end), sorted, from a fixed seed.
fn irregular_times(t_end: f64, n: usize, seed: u64) -> Vec<f64> {
    let mut rng = ChaCha8Rng::seed_from_u64(seed);
    let mut t: Vec<f64> = (0..n).map(|_| rng.gen_range(0.0..t_end)).collect();
    t.sort_by(f64::total_cmp);
    t
}

/// Dense output against landing on each sample. Both runs share every step up to the one
/// holding the sample (the landing run only shortens that one), so their difference is one
/// step's worth of error: the interpolation error of the dense output plus the local error of
/// the shortened step, measured in tolerance units `|a_i - b_i| / (atol + rtol |b_i|)`.
/// Measured (by also comparing with the exact solution from the step's start): the landing
/// steps are within 0.1-0.6 units of the local exact solution, and the interpolation error
/// dominates. DOPRI5 (dense order 4): 2.5 units at tol 1e-9; allowed 10.
const DENSE_VS_LANDING_UNITS_RK45: f64 = 10.0;
/// As above for DOP853. Its estimator behaves like h^9 while the dense output is of order 7
/// (local error h^8), so the interpolation error is not what the controller bounds and its
/// ratio to the tolerance grows slowly as the tolerance shrinks: measured 5, 12 and 34 units at
/// 1e-9, 1e-11 and 1e-13, largest near perigee. At the tolerance used here (1e-11) 12.2 units;
/// allowed 40.
const DENSE_VS_LANDING_UNITS_DOP853: f64 = 40.0;

#[test]
fn dense_output_agrees_with_landing_on_each_sample() {
    let e = 0.3;
    let y0 = perigee_state(e);
    let t_end = 2.0 * TAU;
    let samples = irregular_times(t_end, 50, 11);
    // (method, rtol = atol, allowed units, allowed global error vs the exact solution).
    // Global error bounds: the measured maxima over the samples (RK45 1.6e-7, DOP853 8.3e-10,
    // the same for dense and landing: the error accumulated over the shared steps dominates)
    // times ~3-6.
    let cases = [
        (Method::Rk45, 1e-9, DENSE_VS_LANDING_UNITS_RK45, 5e-7),
        (Method::Dop853, 1e-11, DENSE_VS_LANDING_UNITS_DOP853, 5e-9),
    ];
    for (method, tol, units, global) in cases {
        let mut integ = Integrator::new(Kepler, method, options(method, tol, tol)).unwrap();
        integ.reset(0.0, &y0).unwrap();
        let mut dense = vec![[0.0; 4]; samples.len()];
        let mut next = 0;
        let o = integ.advance(t_end, t_end, &samples, &mut next, &[], &mut |k, _, y| {
            dense[k].copy_from_slice(y);
        });
        assert_eq!(o, Outcome::Finished);
        assert_eq!(next, samples.len());
        let (mut worst_units, mut worst_dense, mut worst_land): (f64, f64, f64) = (0.0, 0.0, 0.0);
        for (k, &ts) in samples.iter().enumerate() {
            let (landed, o) = run_to(Kepler, method, options(method, tol, tol), 0.0, &y0, ts);
            assert_eq!(o, Outcome::Finished);
            assert_eq!(landed.t(), ts, "the last step lands exactly on t_bound");
            let exact = kepler_exact(&y0, ts);
            let u = scaled_diff(&dense[k], landed.y(), tol, tol);
            worst_units = worst_units.max(u);
            worst_dense = worst_dense.max(scaled_diff(&dense[k], &exact, 0.0, 1.0));
            worst_land = worst_land.max(scaled_diff(landed.y(), &exact, 0.0, 1.0));
        }
        println!(
            "{method} tol {tol:e}: dense vs landing {worst_units:.2} tolerance units; \
             vs exact: dense {worst_dense:.2e}, landing {worst_land:.2e}"
        );
        assert!(worst_units < units, "{method}: {worst_units}");
        assert!(
            worst_dense < global,
            "{method}: dense vs exact {worst_dense:e}"
        );
        assert!(
            worst_land < global,
            "{method}: landing vs exact {worst_land:e}"
        );
    }
}

// ---------------------------------------------------------------------------------------------
// Events and impulses.

/// Event location tolerance (half-width of the bracket) [normalised time].
const EVENT_TOL_S: f64 = 1e-10;
/// Integration tolerance of the event runs: the trajectory error (~1e-12 in position) shifts
/// the crossing by ~1e-12 in time, far below the event tolerance.
const EVENT_RUN_TOL: f64 = 1e-13;
/// Allowed |located - exact crossing|: the bracket half-width, plus up to one more for the
/// driver's move to the far side of the crossing, plus the trajectory's timing error.
const EVENT_TIME_TOL: f64 = 2.0 * EVENT_TOL_S + 1e-11;

#[test]
fn events_are_located_and_the_integrator_continues() {
    let e = 0.2;
    let y0 = perigee_state(e);
    let t_end = 2.75 * TAU;
    // g0 = y: zero at perigee (rising, t = 2 pi k) and apogee (falling, t = pi + 2 pi k).
    let g_y = |_t: f64, y: &[f64]| y[1];
    // g1 = x, falling only: at E = acos(e) (M = E - e sin E), once per orbit.
    let g_x = |_t: f64, y: &[f64]| y[0];
    let events = [
        Event {
            g: &g_y,
            direction: Direction::Either,
            tol_s: EVENT_TOL_S,
        },
        Event {
            g: &g_x,
            direction: Direction::Falling,
            tol_s: EVENT_TOL_S,
        },
    ];
    let e_x = e.acos();
    let m_x = e_x - e * e_x.sin();
    let mut expected: Vec<(usize, f64)> = Vec::new();
    for k in 0..3 {
        let base = TAU * f64::from(k);
        expected.extend([(1, base + m_x), (0, base + PI), (0, base + TAU)]);
    }
    expected.retain(|(_, t)| *t < t_end);
    expected.sort_by(|a, b| a.1.total_cmp(&b.1));

    let opts = options(Method::Dop853, EVENT_RUN_TOL, EVENT_RUN_TOL);
    let mut integ = Integrator::new(Kepler, Method::Dop853, opts).unwrap();
    integ.reset(0.0, &y0).unwrap();
    let mut found = Vec::new();
    let mut next = 0;
    loop {
        match integ.advance(t_end, t_end, &[], &mut next, &events, &mut |_, _, _| {}) {
            Outcome::Event { index, t_s } => {
                assert_eq!(integ.t(), t_s, "rolled back to the event");
                found.push((index, t_s));
            }
            Outcome::Finished => break,
            o => panic!("unexpected outcome {o:?}"),
        }
        assert!(found.len() <= expected.len(), "too many events: {found:?}");
    }
    assert_eq!(integ.t(), t_end);
    assert_eq!(found.len(), expected.len(), "{found:?}");
    let mut worst: f64 = 0.0;
    for ((i, t), (ie, te)) in found.iter().zip(&expected) {
        assert_eq!(i, ie, "event order: {found:?}");
        worst = worst.max((t - te).abs());
        assert!(
            (t - te).abs() < EVENT_TIME_TOL,
            "event {i} at {t}, exact {te}"
        );
    }
    println!("{} events, max |t - exact| = {worst:.2e}", found.len());
}

/// Windowed driving (`t_bound` beyond `t_end`, as the swarm propagator does): a crossing that
/// falls after a window's end but inside the step that passed it is reported by the next call,
/// at the right time; none is lost or duplicated whatever the window length.
#[test]
fn events_beyond_a_window_end_are_not_lost() {
    let e = 0.2;
    let y0 = perigee_state(e);
    let t_final = 2.75 * TAU;
    let g_y = |_t: f64, y: &[f64]| y[1];
    let events = [Event {
        g: &g_y,
        direction: Direction::Either,
        tol_s: EVENT_TOL_S,
    }];
    // Perigee and apogee crossings of y = 0 before t_final.
    let mut expected: Vec<f64> = (1..6)
        .map(|k| PI * f64::from(k))
        .filter(|t| *t < t_final)
        .collect();
    expected.sort_by(f64::total_cmp);
    for window in [0.05, 0.3, 1.0] {
        let opts = options(Method::Dop853, EVENT_RUN_TOL, EVENT_RUN_TOL);
        let mut integ = Integrator::new(Kepler, Method::Dop853, opts).unwrap();
        integ.reset(0.0, &y0).unwrap();
        let mut found = Vec::new();
        let mut next = 0;
        let mut t_end = 0.0;
        while t_end < t_final {
            t_end = (t_end + window).min(t_final);
            loop {
                match integ.advance(t_end, t_final, &[], &mut next, &events, &mut |_, _, _| {}) {
                    Outcome::Event { t_s, .. } => found.push(t_s),
                    Outcome::Finished => break,
                    o => panic!("unexpected outcome {o:?}"),
                }
            }
        }
        assert_eq!(found.len(), expected.len(), "window {window}: {found:?}");
        for (t, te) in found.iter().zip(&expected) {
            assert!(
                (t - te).abs() < EVENT_TIME_TOL,
                "window {window}: {t} vs {te}"
            );
        }
    }
}

/// Allowed position error after the impulse, against the two-body solution from the post-burn
/// state over 1.7 periods of the new orbit (the run's tolerance is 1e-13; measured ~1e-12).
const IMPULSE_POS_TOL: f64 = 1e-10;
/// Allowed offset of the next y-falling crossing after the burn from `te + period`: the burn
/// happens within 2e-10 (in time) of the exact apogee, so the new orbit's perigee is off the
/// x axis by that much, plus the location tolerance itself.
const IMPULSE_EVENT_TOL: f64 = 5.0 * EVENT_TIME_TOL;

#[test]
fn reset_state_applies_an_impulse_at_an_event() {
    let e = 0.2;
    let y0 = perigee_state(e);
    let g_y = |_t: f64, y: &[f64]| y[1];
    // Apogee: y falls through 0 at t = pi.
    let events = [Event {
        g: &g_y,
        direction: Direction::Falling,
        tol_s: EVENT_TOL_S,
    }];
    let opts = options(Method::Dop853, EVENT_RUN_TOL, EVENT_RUN_TOL);
    let mut integ = Integrator::new(Kepler, Method::Dop853, opts).unwrap();
    integ.reset(0.0, &y0).unwrap();
    let mut next = 0;
    let o = integ.advance(10.0, 10.0, &[], &mut next, &events, &mut |_, _, _| {});
    let Outcome::Event { index: 0, t_s: te } = o else {
        panic!("{o:?}")
    };
    assert!((te - PI).abs() < EVENT_TIME_TOL, "apogee at {te}");
    // Burn along the velocity so that the apogee becomes the perigee of an e2 = 0.1 orbit:
    // v_p = sqrt((1 + e2) / r).
    let s: [f64; 4] = integ.y().try_into().unwrap();
    let r = norm2(&s[..2]);
    let v = norm2(&s[2..]);
    let e2 = 0.1;
    let dv = ((1.0 + e2) / r).sqrt() - v;
    let post = [s[0], s[1], s[2] + dv * s[2] / v, s[3] + dv * s[3] / v];
    integ.reset_state(&post).unwrap();
    assert_eq!(integ.t(), te);
    assert_eq!(integ.y(), &post[..]);
    let a2 = r / (1.0 - e2);
    let t_end = te + 1.7 * TAU * a2.powf(1.5);
    let samples: Vec<f64> = (1..=40)
        .map(|k| te + (t_end - te) * f64::from(k) / 40.0)
        .collect();
    let mut next = 0;
    let mut worst: f64 = 0.0;
    let mut crossings = Vec::new();
    loop {
        let o = integ.advance(
            t_end,
            t_end,
            &samples,
            &mut next,
            &events,
            &mut |_, t, y| {
                let exact = kepler_exact(&post, t - te);
                worst = worst.max(pos_err(y, &exact));
            },
        );
        match o {
            Outcome::Finished => break,
            // y falling through 0 again: the new orbit's perigee, one period after the burn.
            Outcome::Event { t_s, .. } => crossings.push(t_s),
            o => panic!("{o:?}"),
        }
    }
    assert_eq!(next, samples.len());
    let exact_end = kepler_exact(&post, t_end - te);
    worst = worst.max(pos_err(integ.y(), &exact_end));
    println!("after the impulse: max position error {worst:.2e}, events at {crossings:?}");
    assert!(worst < IMPULSE_POS_TOL, "{worst:e}");
    // The new orbit (perigee at te) crosses y = 0 falling again one full period later; the
    // half-period crossing is rising (its apogee is on the +x side), so exactly one event.
    assert_eq!(crossings.len(), 1, "{crossings:?}");
    let period2 = TAU * a2.powf(1.5);
    let dt = crossings[0] - (te + period2);
    println!("next perigee crossing: {dt:.2e} from te + period");
    assert!(
        dt.abs() < IMPULSE_EVENT_TOL,
        "{crossings:?} vs {}",
        te + period2
    );
}

// ---------------------------------------------------------------------------------------------
// Failures are values.

/// A scalar or small ODE given by a closure, with an error type.
struct Ode<F: Fn(f64, &[f64], &mut [f64]) -> Result<(), String>> {
    dim: usize,
    f: F,
}

impl<F: Fn(f64, &[f64], &mut [f64]) -> Result<(), String>> OdeSystem for Ode<F> {
    type Error = String;
    fn dim(&self) -> usize {
        self.dim
    }
    fn rhs(&self, t: f64, y: &[f64], d: &mut [f64]) -> Result<(), String> {
        (self.f)(t, y, d)
    }
}

#[test]
fn step_limit_is_an_outcome() {
    for method in Method::ALL {
        let mut opts = options(method, 1e-10, 1e-10);
        opts.max_steps = 5;
        if method == Method::Rk4 {
            opts.h_init_s = 0.01;
        }
        let (integ, o) = run_to(Kepler, method, opts, 0.0, &perigee_state(0.1), 100.0);
        let Outcome::StepLimit { t_s } = o else {
            panic!("{method}: {o:?}")
        };
        assert_eq!(t_s, integ.t());
        assert!(t_s > 0.0 && t_s < 100.0);
        assert_eq!(integ.stats().steps, 5, "{method}");
    }
}

#[test]
fn blow_up_is_a_step_underflow() {
    // y' = y^2, y(0) = 1: y = 1/(1 - t) blows up at t = 1.
    for method in [Method::Rk45, Method::Dop853] {
        let sys = Ode {
            dim: 1,
            f: |_t: f64, y: &[f64], d: &mut [f64]| {
                d[0] = y[0] * y[0];
                Ok(())
            },
        };
        let (integ, o) = run_to(sys, method, options(method, 1e-8, 1e-8), 0.0, &[1.0], 2.0);
        let Outcome::StepUnderflow { t_s, h_s } = o else {
            panic!("{method}: {o:?}")
        };
        println!(
            "{method}: underflow at t = {t_s}, h = {h_s:e}, y = {:e}",
            integ.y()[0]
        );
        // The numerical solution blows up within its global error of the true t = 1.
        assert!((1.0 - t_s).abs() < 1e-6, "{t_s}");
        assert!(h_s > 0.0 && h_s < 1e-14, "{h_s}");
        assert!(integ.y()[0].is_finite() && integ.y()[0] > 1e6);
    }
}

#[test]
fn non_finite_states_are_outcomes() {
    for method in Method::ALL {
        let mut opts = options(method, 1e-8, 1e-8);
        if method == Method::Rk4 {
            opts.h_init_s = 0.01;
        }
        // A NaN initial state is refused by reset.
        let mut integ = Integrator::new(Kepler, method, opts.clone()).unwrap();
        let r = integ.reset(0.0, &[f64::NAN, 0.0, 0.0, 1.0]);
        assert_eq!(r, Err(Outcome::NonFinite { t_s: 0.0 }), "{method}");
        // A right-hand side that returns NaN from its 30th call on (a model that breaks). The
        // step is then shrunk after each non-finite error estimate until it underflows; that
        // is reported as NonFinite, not as StepUnderflow (this test found that it was not).
        let calls = Cell::new(0u32);
        let sys = Ode {
            dim: 2,
            f: |_t: f64, y: &[f64], d: &mut [f64]| {
                calls.set(calls.get() + 1);
                if calls.get() >= 30 {
                    d.fill(f64::NAN);
                } else {
                    d[0] = y[1];
                    d[1] = -y[0];
                }
                Ok(())
            },
        };
        let (integ, o) = run_to(sys, method, opts, 0.0, &[1.0, 0.0], 10.0);
        let Outcome::NonFinite { t_s } = o else {
            panic!("{method}: {o:?}")
        };
        assert_eq!(t_s, integ.t(), "{method}");
        assert!(
            integ.y().iter().all(|v| v.is_finite()),
            "{method}: the state is the last good one"
        );
    }
}

#[test]
fn system_errors_are_outcomes() {
    for method in Method::ALL {
        let mut opts = options(method, 1e-8, 1e-8);
        if method == Method::Rk4 {
            opts.h_init_s = 0.01;
        }
        // Failing from t = 0.5 on.
        let sys = Ode {
            dim: 2,
            f: |t: f64, y: &[f64], d: &mut [f64]| {
                if t > 0.5 {
                    return Err(format!("model fails at t = {t}"));
                }
                d[0] = y[1];
                d[1] = -y[0];
                Ok(())
            },
        };
        let (integ, o) = run_to(sys, method, opts.clone(), 0.0, &[1.0, 0.0], 10.0);
        let Outcome::SystemError { t_s, error } = o else {
            panic!("{method}: {o:?}")
        };
        assert!(t_s > 0.5, "{method}: {t_s}");
        assert_eq!(error, format!("model fails at t = {t_s}"));
        assert!(integ.t() <= 0.5, "{method}: the state is the last good one");
        // Failing at the initial state: reset reports it.
        let sys = Ode {
            dim: 2,
            f: |_t: f64, _y: &[f64], _d: &mut [f64]| Err("always".to_string()),
        };
        let mut integ = Integrator::new(sys, method, opts).unwrap();
        let r = integ.reset(0.0, &[1.0, 0.0]);
        assert_eq!(
            r,
            Err(Outcome::SystemError {
                t_s: 0.0,
                error: "always".to_string()
            })
        );
    }
}

// ---------------------------------------------------------------------------------------------
// Output does not change the integration.

/// One run of the sample-independence test: stats, final time and state, and the samples.
fn sampled_run(
    method: Method,
    samples: &[f64],
    windows: &[f64],
) -> (Stats, f64, Vec<f64>, Vec<[f64; 4]>) {
    let t_end = *windows.last().unwrap();
    let mut integ = Integrator::new(Kepler, method, options(method, 1e-10, 1e-10)).unwrap();
    integ.reset(0.0, &perigee_state(0.3)).unwrap();
    let mut out = vec![[f64::NAN; 4]; samples.len()];
    let mut next = 0;
    for &tw in windows {
        let o = integ.advance(tw, t_end, samples, &mut next, &[], &mut |k, _, y| {
            out[k].copy_from_slice(y);
        });
        assert_eq!(o, Outcome::Finished);
        assert!(integ.t() >= tw);
    }
    assert_eq!(next, samples.len());
    (integ.stats(), integ.t(), integ.y().to_vec(), out)
}

#[test]
fn samples_do_not_change_the_step_sequence() {
    let t_end = 3.0 * TAU;
    let regular: Vec<f64> = (0..=37).map(|k| t_end * f64::from(k) / 37.0).collect();
    let irregular = irregular_times(t_end, 500, 5);
    let windows: Vec<f64> = (1..=7).map(|k| t_end * f64::from(k) / 7.0).collect();
    for method in [Method::Rk45, Method::Dop853] {
        let (s0, t0, y0, _) = sampled_run(method, &[], &[t_end]);
        assert_eq!(s0.dense_evaluations, 0);
        let runs = [
            ("regular", sampled_run(method, &regular, &[t_end])),
            ("irregular", sampled_run(method, &irregular, &[t_end])),
            (
                "irregular, 7 windows",
                sampled_run(method, &irregular, &windows),
            ),
            ("no samples, 7 windows", sampled_run(method, &[], &windows)),
        ];
        for (label, (s, t, y, _)) in &runs {
            println!("{method} {label}: {s:?}");
            assert_eq!(
                (
                    s.steps,
                    s.accepted,
                    s.rejected,
                    s.rhs_evaluations - s.dense_evaluations
                ),
                (s0.steps, s0.accepted, s0.rejected, s0.rhs_evaluations),
                "{method} {label}"
            );
            assert_eq!(t.to_bits(), t0.to_bits(), "{method} {label}");
            for (a, b) in y.iter().zip(&y0) {
                assert_eq!(a.to_bits(), b.to_bits(), "{method} {label}");
            }
        }
        // Cutting the run into windows does not change the samples either.
        let (a, b) = (&runs[1].1 .3, &runs[2].1 .3);
        for (p, q) in a.iter().zip(b) {
            for k in 0..4 {
                assert_eq!(p[k].to_bits(), q[k].to_bits(), "{method}");
            }
        }
        if method == Method::Rk45 {
            assert_eq!(
                runs[1].1 .0.dense_evaluations, 0,
                "DOPRI5's dense output is free"
            );
        }
    }
}
