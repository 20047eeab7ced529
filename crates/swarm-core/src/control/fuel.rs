//! Fuel minimisation and balancing (Vadali et al. Eqs. 56-57, 65-71).
//!
//! Without radial thrust the orbit-averaged mean-square control of one deputy is
//! `J = (rho n0)^2 [alpha'^2/8 + 2 (alpha' - omega0')^2 + 2 k^2 s^4 c - 4 (alpha' - omega0') k s^2 c]`
//! (Eq. 66), `s = sin i0`, `c = cos^2 alpha0`; averaging over the formation's phases gives
//! Eq. 68 (`c -> 1/2`). Their minima over `alpha'` are Eqs. 70 and 69, and the minimum of Eq. 66
//! over `i0` at the optimal `alpha'` is Eq. 71 (`i**`).
//!
//! Over long runs the phase that enters `c` is not `alpha0`: the controlled deputy's geometric
//! phase relative to its node, `alpha(t) = alpha0 + (alpha' - omega0') t`, rotates (the
//! reference advances at `M0' + alpha'`, the argument of latitude at `M0' + omega0'`).
//! [`cost_rate_eq66_m2_s4`] with `alpha(t)` is the instantaneous cost; [`predicted_cost_m2_s3`]
//! integrates it over a run. docs/FORMATION.md compares it with the simulations.

use super::model::ChiefRates;
use super::reference::ReferenceMotion;

/// The orbit-averaged square of the cross-track control of Eq. 55 (Eq. 56) [m^2/s^4].
pub fn mean_square_cross_track_eq56_m2_s4(
    c: &ChiefRates,
    rho_m: f64,
    alpha0_rad: f64,
    alpha_dot_rad_s: f64,
) -> f64 {
    let d = c.argp_dot_rad_s - alpha_dot_rad_s;
    let (sa, ca) = alpha0_rad.sin_cos();
    2.0 * (rho_m * c.n0_rad_s).powi(2)
        * ((d + c.k_sin2_rad_s()).powi(2) * ca * ca + d * d * sa * sa)
}

/// The alpha' minimising Eq. 56, `omega0' + k sin^2 i0 cos^2 alpha0` (Eq. 57) [rad/s].
pub fn alpha_dot_cross_track_optimum_eq57_rad_s(c: &ChiefRates, alpha0_rad: f64) -> f64 {
    c.argp_dot_rad_s + c.k_sin2_rad_s() * alpha0_rad.cos().powi(2)
}

/// Eq. 66: the orbit-averaged `u_y^2 + u_z^2` of one deputy without radial thrust [m^2/s^4].
pub fn cost_rate_eq66_m2_s4(
    c: &ChiefRates,
    rho_m: f64,
    alpha0_rad: f64,
    alpha_dot_rad_s: f64,
) -> f64 {
    let (ad, ks2) = (alpha_dot_rad_s, c.k_sin2_rad_s());
    let d = ad - c.argp_dot_rad_s;
    let cc = alpha0_rad.cos().powi(2);
    (rho_m * c.n0_rad_s).powi(2)
        * (ad * ad / 8.0 + 2.0 * d * d + 2.0 * ks2 * ks2 * cc - 4.0 * d * ks2 * cc)
}

/// Eq. 68: Eq. 66 averaged over the formation's phases [m^2/s^4].
pub fn formation_cost_rate_eq68_m2_s4(c: &ChiefRates, rho_m: f64, alpha_dot_rad_s: f64) -> f64 {
    let (ad, ks2) = (alpha_dot_rad_s, c.k_sin2_rad_s());
    let d = ad - c.argp_dot_rad_s;
    (rho_m * c.n0_rad_s).powi(2) * (ad * ad / 8.0 + 2.0 * d * d + ks2 * ks2 - 2.0 * d * ks2)
}

/// Eq. 69: the formation's optimal `alpha' = 16/17 (omega0' + k sin^2 i0 / 2)` [rad/s].
pub fn alpha_dot_formation_optimum_eq69_rad_s(c: &ChiefRates) -> f64 {
    16.0 / 17.0 * (c.argp_dot_rad_s + 0.5 * c.k_sin2_rad_s())
}

/// Eq. 70: one deputy's optimal `alpha' = 16/17 (omega0' + k sin^2 i0 cos^2 alpha0)` [rad/s].
pub fn alpha_dot_satellite_optimum_eq70_rad_s(c: &ChiefRates, alpha0_rad: f64) -> f64 {
    16.0 / 17.0 * (c.argp_dot_rad_s + c.k_sin2_rad_s() * alpha0_rad.cos().powi(2))
}

/// Eq. 71: the inclination `i**` minimising Eq. 66 at the optimal alpha' [rad] (the prograde
/// one; its supplement is the other), for `cos^2 alpha0 = cos2_alpha0` in [0, 1].
pub fn optimal_inclination_eq71_rad(cos2_alpha0: f64) -> f64 {
    let c = cos2_alpha0;
    ((20.0 + 8.0 * c) / (88.0 * c - 64.0 * c * c + 25.0))
        .sqrt()
        .asin()
}

/// Eq. 71 for a formation (`cos^2 alpha0 -> 1/2`): 42.3 deg [rad].
pub fn optimal_inclination_formation_rad() -> f64 {
    optimal_inclination_eq71_rad(0.5)
}

/// The deputy's geometric phase relative to its node, `alpha(t) = alpha0 + (alpha' - omega0') t`
/// [rad] (module notes).
pub fn geometric_phase_rad(c: &ChiefRates, alpha0_rad: f64, alpha_dot_rad_s: f64, t_s: f64) -> f64 {
    alpha0_rad + (alpha_dot_rad_s - c.argp_dot_rad_s) * t_s
}

/// `int_0^T (u_y^2 + u_z^2) dt` predicted by Eq. 66 with the rotating phase `alpha(t)` [m^2/s^3]
/// (closed form of the integral of `cos^2 alpha(t)`).
pub fn predicted_cost_m2_s3(
    c: &ChiefRates,
    rho_m: f64,
    alpha0_rad: f64,
    alpha_dot_rad_s: f64,
    duration_s: f64,
) -> f64 {
    let (ad, ks2, t) = (alpha_dot_rad_s, c.k_sin2_rad_s(), duration_s);
    let d = ad - c.argp_dot_rad_s;
    let beta = d;
    let int_c = if (beta * t).abs() < 1e-9 {
        alpha0_rad.cos().powi(2) * t
    } else {
        0.5 * t + ((2.0 * (alpha0_rad + beta * t)).sin() - (2.0 * alpha0_rad).sin()) / (4.0 * beta)
    };
    (rho_m * c.n0_rad_s).powi(2)
        * ((ad * ad / 8.0 + 2.0 * d * d) * t + (2.0 * ks2 * ks2 - 4.0 * d * ks2) * int_c)
}

/// Eq. 65 by quadrature: the mean of `u_y^2 + u_z^2` of the feed-forward controls (Eqs. 55, 60)
/// over one chief orbit starting at `t0_s`, on `nodes` points [m^2/s^4].
pub fn cost_rate_eq65_m2_s4(
    reference: &ReferenceMotion,
    c: &ChiefRates,
    t0_s: f64,
    nodes: usize,
) -> f64 {
    let nodes = nodes.max(1);
    let period = std::f64::consts::TAU / c.n0_rad_s;
    (0..nodes)
        .map(|k| {
            let u = reference.feedforward(c, t0_s + period * k as f64 / nodes as f64);
            u[0] * u[0] + u[1] * u[1] + u[2] * u[2]
        })
        .sum::<f64>()
        / nodes as f64
}

#[cfg(test)]
mod tests {
    use super::*;

    fn rates(inc_deg: f64) -> ChiefRates {
        crate::control::test_chief_rates(inc_deg, 0.0)
    }

    /// Eq. 66 is the quadrature of Eq. 65 over the feed-forward of Eqs. 55 and 60 (the orbit
    /// centred on t = 0), and Eq. 56 is its cross-track part.
    #[test]
    fn eq66_is_eq65_of_the_feedforward() {
        // Eq. 66 averages sin^2 over exactly one period; the controls' frequency M0' + alpha'
        // differs from n0 by O(J2, alpha'/n0) ~ 1e-3 relative (centring the orbit on t = 0
        // removes the drift of phi - lambda0 to first order).
        const ONE_ORBIT_DRIFT: f64 = 3e-3;
        for inc in [42.3, 49.11, 70.0] {
            let c = rates(inc);
            for alpha0 in [0.0f64, 0.5, 1.2] {
                for ad_deg_day in [-4.0, 0.0, 1.84] {
                    let ad = f64::to_radians(ad_deg_day) / 86400.0;
                    let r = ReferenceMotion {
                        rho_m: 1000.0,
                        alpha0_rad: alpha0,
                        alpha_dot_rad_s: ad,
                        radial_offset_m: 0.0,
                        radial_offset_per_cos_m: 0.0,
                        radial_thrust: false,
                        forcing_phase: crate::control::reference::ForcingPhase::Initial,
                    };
                    let half = std::f64::consts::PI / c.n0_rad_s;
                    let q = cost_rate_eq65_m2_s4(&r, &c, -half, 64);
                    let j = cost_rate_eq66_m2_s4(&c, 1000.0, alpha0, ad);
                    let scale = (1000.0 * c.n0_rad_s * c.k_rad_s).powi(2);
                    assert!(
                        (q - j).abs() < ONE_ORBIT_DRIFT * scale,
                        "{inc} {alpha0} {ad_deg_day}: {q:e} {j:e}"
                    );
                    let uy2 = 0.125 * (1000.0 * c.n0_rad_s * ad).powi(2);
                    let uz2 = mean_square_cross_track_eq56_m2_s4(&c, 1000.0, alpha0, ad);
                    assert!((uy2 + uz2 - j).abs() < 1e-12 * scale);
                }
            }
        }
    }

    /// Eq. 69 gives the paper's optimal phase rates for the 7100 km chief: 1.84 deg/day at
    /// 49.11 deg, 4.13 at 42.3 deg, -4.1827 at 70 deg.
    #[test]
    fn eq69_gives_the_printed_rates() {
        for (inc, printed, tol) in [
            // Half a unit of the last printed digit.
            (49.11, 1.84, 0.005),
            (42.3, 4.13, 0.005),
            // Printed to 5 digits: ours is -4.1823, 1e-4 relative off, the size of the spread of
            // Earth constants (J2 = 1.0827e-3 instead of our 1.08262668e-3 alone moves it by
            // 7e-5 relative).
            (70.0, -4.1827, 1e-3),
        ] {
            let c = rates(inc);
            let ours = alpha_dot_formation_optimum_eq69_rad_s(&c).to_degrees() * 86400.0;
            assert!((ours - printed).abs() < tol, "{inc}: {ours} vs {printed}");
        }
    }

    /// Eqs. 69 and 70 minimise Eqs. 68 and 66; Eq. 68 is Eq. 66 averaged over alpha0.
    #[test]
    fn eqs_69_70_are_the_minima() {
        for inc in [42.3, 49.11, 70.0] {
            let c = rates(inc);
            let scale = (1000.0 * c.n0_rad_s * c.k_rad_s).powi(2);
            let a69 = alpha_dot_formation_optimum_eq69_rad_s(&c);
            let h = 1e-9;
            let g = |ad: f64| formation_cost_rate_eq68_m2_s4(&c, 1000.0, ad);
            // The derivative vanishes (central difference; the cost is quadratic, so exactly
            // up to round-off of ~1e-16 of the scale / h).
            assert!((g(a69 + h) - g(a69 - h)).abs() / (2.0 * h) < 1e-8 * scale / c.k_rad_s.abs());
            let avg: f64 = (0..360)
                .map(|d| cost_rate_eq66_m2_s4(&c, 1000.0, f64::from(d).to_radians(), a69))
                .sum::<f64>()
                / 360.0;
            assert!((avg - g(a69)).abs() < 1e-12 * scale);
            for alpha0 in [0.0f64, 0.7] {
                let a70 = alpha_dot_satellite_optimum_eq70_rad_s(&c, alpha0);
                let f = |ad: f64| cost_rate_eq66_m2_s4(&c, 1000.0, alpha0, ad);
                assert!(
                    (f(a70 + h) - f(a70 - h)).abs() / (2.0 * h) < 1e-8 * scale / c.k_rad_s.abs()
                );
            }
        }
    }

    /// Eq. 71 is the minimum over i0 of Eq. 66 at Eq. 70's alpha' (golden-section search):
    /// 49.11 deg for alpha0 = 0, the critical inclination for 90 deg, 42.3 deg for a formation.
    #[test]
    fn eq71_minimises_the_cost_over_inclination() {
        // Golden-section search converged to 1e-10 rad; the printed values are to 0.01 deg
        // (49.11, 63.43) or 0.1 deg (42.3): half a unit of the last printed digit.
        const SEARCH_DEG: f64 = 1e-6;
        let cost = |inc_rad: f64, c2: f64| {
            let c = rates(inc_rad.to_degrees());
            let alpha0 = c2.sqrt().acos();
            let ad = alpha_dot_satellite_optimum_eq70_rad_s(&c, alpha0);
            cost_rate_eq66_m2_s4(&c, 1000.0, alpha0, ad)
        };
        for (c2, printed, half_digit) in
            [(1.0, 49.11, 0.005), (0.0, 63.43, 0.005), (0.5, 42.3, 0.05)]
        {
            let (mut lo, mut hi) = (0.3f64, 1.3f64);
            let g = 0.5 * (5f64.sqrt() - 1.0);
            for _ in 0..200 {
                let (x1, x2) = (hi - g * (hi - lo), lo + g * (hi - lo));
                if cost(x1, c2) < cost(x2, c2) {
                    hi = x2;
                } else {
                    lo = x1;
                }
            }
            let searched = (0.5 * (lo + hi)).to_degrees();
            let eq71 = optimal_inclination_eq71_rad(c2).to_degrees();
            assert!(
                (searched - eq71).abs() < SEARCH_DEG,
                "{c2}: {searched} vs {eq71}"
            );
            assert!(
                (eq71 - printed).abs() < half_digit,
                "{c2}: {eq71} vs {printed}"
            );
        }
        let formation = optimal_inclination_formation_rad().to_degrees();
        assert!((formation - 42.3).abs() < 0.05, "{formation}");
    }

    /// The closed-form integral of the rotating-phase cost matches a quadrature.
    #[test]
    fn predicted_cost_is_the_integral_of_eq66() {
        let c = rates(49.11);
        let ad = 1.84f64.to_radians() / 86400.0;
        let t = 100.0 * 86400.0;
        let n = 20000;
        let q: f64 = (0..n)
            .map(|k| {
                let tk = (f64::from(k) + 0.5) * t / f64::from(n);
                cost_rate_eq66_m2_s4(&c, 1000.0, geometric_phase_rad(&c, 0.3, ad, tk), ad)
            })
            .sum::<f64>()
            * t
            / f64::from(n);
        let p = predicted_cost_m2_s3(&c, 1000.0, 0.3, ad, t);
        // Midpoint rule on 20000 points of a function with 2 periods: ~1e-8 relative.
        assert!((q - p).abs() < 1e-7 * p, "{q:e} {p:e}");
    }
}
