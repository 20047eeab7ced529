//! The first-order J2 map between mean and osculating classical elements: Brouwer's theory
//! (Vadali et al. ref. [38]) with Lyddane's modification for small eccentricities, in the form of
//! Schaub and Junkins, *Analytical Mechanics of Space Systems*, App. F ("First-order mapping
//! between mean and osculating orbit elements").
//!
//! - Short-period and long-period terms are included; the long-period terms carry
//!   `1 / (1 - 5 cos^2 i)`, the singularity at the critical inclination that Vadali et al. point
//!   out under their Fig. 3. Inclinations within [`CRITICAL_MARGIN`] of it are rejected.
//! - Lyddane's form combines `(e + de, e dM)` and `(sin(i/2) + ..., sin(i/2) dOmega)` before
//!   taking angles, so a circular mean orbit (e = 0, the chief of the paper) is regular: its
//!   argument of perigee is arbitrary and only `lambda = M + omega` matters.
//! - Osculating to mean: [`osculating_to_mean_first_order`] is Schaub's inverse (the same map
//!   with `J2 -> -J2` evaluated at the osculating elements, error O(J2^2)); [`osculating_to_mean`]
//!   iterates on the nonsingular set `[a, i, Omega, e cos omega, e sin omega, lambda]` until the
//!   forward map reproduces the osculating elements to round-off, so the round trip is exact.
//!
//! Cross-check (not a test, kept in docs/FORMATION.md): these formulas agree with Gim and
//! Alfriend's near-circular nonsingular form (Vadali et al. ref. [39]) to O(J2^2) for
//! e <= 0.05; the end-to-end test in `tests/formation.rs` checks them against the truth model.

use super::elements::{wrap_pi, ElementsError, OrbitElements, TrueAnomaly};
use crate::constants::{J2_EARTH, MU_EARTH_M3_S2, R_EARTH_M};

/// The gravity model of the J2 theory: mu [m^3/s^2], equatorial radius [m] and J2 [-].
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct J2Model {
    /// Gravitational parameter mu [m^3/s^2].
    pub mu_m3_s2: f64,
    /// Equatorial radius R_e [m].
    pub radius_m: f64,
    /// Second zonal harmonic J2 [-].
    pub j2: f64,
}

impl J2Model {
    /// The Earth of [`crate::constants`] (the same constants as the truth model).
    pub const EARTH: J2Model = J2Model {
        mu_m3_s2: MU_EARTH_M3_S2,
        radius_m: R_EARTH_M,
        j2: J2_EARTH,
    };

    /// Two-body mean motion `sqrt(mu / a^3)` [rad/s].
    pub fn mean_motion_rad_s(&self, a_m: f64) -> f64 {
        (self.mu_m3_s2 / (a_m * a_m * a_m)).sqrt()
    }
}

/// The smallest `|1 - 5 cos^2 i|` accepted (about 0.014 deg from the critical inclination):
/// closer, the long-period terms exceed the short-period ones for e ~ 1e-4.
pub const CRITICAL_MARGIN: f64 = 1e-3;

/// Smallest `|sin i|` accepted: Lyddane's inclination term has `1 / tan i`.
pub const MIN_SIN_INC: f64 = 1e-6;

/// Checks the elements and the two singular inclinations.
///
/// # Errors
/// [`ElementsError`] for invalid elements, an equatorial orbit or the critical inclination.
pub fn check_brouwer_domain(el: &OrbitElements) -> Result<(), ElementsError> {
    el.validate()?;
    let (s, c) = el.inc_rad.sin_cos();
    if s.abs() < MIN_SIN_INC {
        return Err(ElementsError::Equatorial {
            inc_deg: el.inc_rad.to_degrees(),
        });
    }
    let margin = (1.0 - 5.0 * c * c).abs();
    if margin < CRITICAL_MARGIN {
        return Err(ElementsError::CriticalInclination {
            inc_deg: el.inc_rad.to_degrees(),
            margin,
            limit: CRITICAL_MARGIN,
        });
    }
    Ok(())
}

/// Schaub and Junkins' App. F map with `gamma_2 = sign J2/2 (R_e/a)^2`: `sign = +1` maps mean
/// to osculating, `sign = -1` (applied to osculating elements) is the first-order inverse.
fn brouwer_map(el: &OrbitElements, model: &J2Model, sign: f64) -> OrbitElements {
    brouwer_terms(el, model, sign).classical(el)
}

/// The terms of [`brouwer_map`] in Lyddane's form.
fn brouwer_terms(el: &OrbitElements, model: &J2Model, sign: f64) -> Lyddane {
    let (a, e, inc) = (el.a_m, el.e, el.inc_rad);
    let (raan, w, m) = (el.raan_rad, el.argp_rad, el.mean_anomaly_rad);
    let g2 = sign * 0.5 * model.j2 * (model.radius_m / a).powi(2);
    let eta2 = 1.0 - e * e;
    let eta = eta2.sqrt();
    let g2p = g2 / (eta2 * eta2);
    let anomaly = TrueAnomaly::of_mean(m, e);
    let (f, sf, cf) = (anomaly.f_rad, anomaly.sin_f, anomaly.cos_f);
    let ar = (1.0 + e * cf) / eta2; // a / r
    let (sh, ch) = (0.5 * inc).sin_cos();
    let (si, c) = (2.0 * sh * ch, (ch - sh) * (ch + sh));
    let c2 = c * c;
    let s2 = 1.0 - c2;
    let t = 1.0 / (1.0 - 5.0 * c2);
    let eta6 = eta2 * eta2 * eta2;
    // 2w, 2w + f, 2w + 2f and 2w + 3f by the angle-addition formulas (one sin_cos of w).
    let (sw, cw) = w.sin_cos();
    let (s2w, c2w) = (2.0 * sw * cw, (cw - sw) * (cw + sw));
    let add_f = |(s, c): (f64, f64)| (s * cf + c * sf, c * cf - s * sf);
    let (s2wf, c2wf) = add_f((s2w, c2w));
    let (s2w2f, c2w2f) = add_f((s2wf, c2wf));
    let (s2w3f, c2w3f) = add_f((s2w2f, c2w2f));

    // Semi-major axis.
    let ar3 = ar * ar * ar;
    let a_osc =
        a + a * g2 * ((3.0 * c2 - 1.0) * (ar3 - 1.0 / (eta2 * eta)) + 3.0 * s2 * ar3 * c2w2f);

    // Eccentricity: long-period part de1 and the total de.
    let lp = 1.0 - 11.0 * c2 - 40.0 * c2 * c2 * t;
    let de1 = g2p / 8.0 * e * eta2 * lp * c2w;
    let poly = 3.0 * cf + 3.0 * e * cf * cf + e * e * cf * cf * cf;
    let de = de1
        + 0.5
            * eta2
            * (g2
                * ((3.0 * c2 - 1.0) / eta6 * (e * eta + e / (1.0 + eta) + poly)
                    + 3.0 * s2 / eta6 * (e + poly) * c2w2f)
                - g2p * s2 * (3.0 * c2wf + c2w3f));

    // Inclination.
    let di = -e * de1 * c / (eta2 * si)
        + 0.5 * g2p * c * si.abs() * (3.0 * c2w2f + 3.0 * e * c2wf + e * c2w3f);

    // M + omega + Omega, e dM and dOmega.
    let fm = f - m + e * sf;
    let sp = 3.0 * s2w2f + 3.0 * e * s2wf + e * s2w3f;
    let node_lp = 11.0 + 80.0 * c2 * t + 200.0 * c2 * c2 * t * t;
    let d_raan = -g2p / 8.0 * e * e * c * node_lp * s2w - 0.5 * g2p * c * (6.0 * fm - sp);
    let total = m + w + raan + g2p / 8.0 * eta2 * eta * lp * s2w
        - g2p / 16.0
            * (2.0 + e * e
                - 11.0 * (2.0 + 3.0 * e * e) * c2
                - 40.0 * (2.0 + 5.0 * e * e) * c2 * c2 * t
                - 400.0 * e * e * c2 * c2 * c2 * t * t)
            * s2w
        + 0.25 * g2p * (-6.0 * (1.0 - 5.0 * c2) * fm + (3.0 - 5.0 * c2) * sp)
        + d_raan;
    let ar2e2 = ar * ar * eta2;
    let e_dm = g2p / 8.0 * e * eta2 * eta * lp * s2w
        - 0.25
            * g2p
            * eta2
            * eta
            * (2.0 * (3.0 * c2 - 1.0) * (ar2e2 + ar + 1.0) * sf
                + 3.0 * s2 * ((-ar2e2 - ar + 1.0) * s2wf + (ar2e2 + ar + 1.0 / 3.0) * s2w3f));

    // Lyddane's recombination.
    let (sm, cm) = (anomaly.sin_m, anomaly.cos_m);
    let (so, co) = raan.sin_cos();
    Lyddane {
        a_m: a_osc,
        e_sin_m: (e + de) * sm + e_dm * cm,
        e_cos_m: (e + de) * cm - e_dm * sm,
        node_sin: (sh + 0.5 * ch * di) * so + sh * d_raan * co,
        node_cos: (sh + 0.5 * ch * di) * co - sh * d_raan * so,
        total_rad: total,
    }
}

/// The image of Schaub and Junkins' map before angles are taken (Lyddane's form):
/// `e' (sin M', cos M')`, `sin(i'/2) (sin Omega', cos Omega')` and `M' + omega' + Omega'`.
struct Lyddane {
    a_m: f64,
    e_sin_m: f64,
    e_cos_m: f64,
    node_sin: f64,
    node_cos: f64,
    total_rad: f64,
}

impl Lyddane {
    /// The inclination and the node, on the branch of `raan_rad`.
    fn inclination_and_node(&self, raan_rad: f64) -> (f64, f64) {
        let inc = 2.0 * self.node_sin.hypot(self.node_cos).min(1.0).asin();
        let raan = raan_rad + wrap_pi(self.node_sin.atan2(self.node_cos) - raan_rad);
        (inc, raan)
    }

    /// Classical elements, the angles on the branches of `input`'s (continuous along a
    /// trajectory).
    fn classical(&self, input: &OrbitElements) -> OrbitElements {
        let m = input.mean_anomaly_rad;
        let m_osc = m + wrap_pi(self.e_sin_m.atan2(self.e_cos_m) - m);
        let (inc, raan) = self.inclination_and_node(input.raan_rad);
        OrbitElements {
            a_m: self.a_m,
            e: self.e_sin_m.hypot(self.e_cos_m),
            inc_rad: inc,
            raan_rad: raan,
            argp_rad: self.total_rad - m_osc - raan,
            mean_anomaly_rad: m_osc,
        }
    }

    /// The nonsingular set `[a, i, Omega, e cos omega, e sin omega, lambda]` of
    /// [`OrbitElements::to_nonsingular`], without the mean anomaly's angle:
    /// `e cos omega = e cos M cos lambda + e sin M sin lambda`, and so on, with
    /// `lambda = M + omega = total - Omega`.
    fn nonsingular(&self, input: &OrbitElements) -> [f64; 6] {
        let (inc, raan) = self.inclination_and_node(input.raan_rad);
        let lam = self.total_rad - raan;
        let (sl, cl) = lam.sin_cos();
        [
            self.a_m,
            inc,
            raan,
            self.e_cos_m * cl + self.e_sin_m * sl,
            self.e_cos_m * sl - self.e_sin_m * cl,
            lam,
        ]
    }
}

/// Mean to osculating elements, first order in J2 (Brouwer-Lyddane, Schaub & Junkins App. F).
///
/// # Errors
/// Invalid elements, an equatorial orbit or the critical inclination ([`check_brouwer_domain`]),
/// or an osculating eccentricity outside [0, 1).
pub fn mean_to_osculating(
    mean: &OrbitElements,
    model: &J2Model,
) -> Result<OrbitElements, ElementsError> {
    check_brouwer_domain(mean)?;
    let osc = brouwer_map(mean, model, 1.0);
    osc.validate()?;
    Ok(osc)
}

/// [`mean_to_osculating`] as the nonsingular set of [`OrbitElements::to_nonsingular`]
/// (one arctangent fewer).
///
/// # Errors
/// As [`mean_to_osculating`].
fn mean_to_osculating_nonsingular(
    mean: &OrbitElements,
    model: &J2Model,
) -> Result<[f64; 6], ElementsError> {
    check_brouwer_domain(mean)?;
    let x = brouwer_terms(mean, model, 1.0).nonsingular(mean);
    if let Some(v) = x.iter().find(|v| !v.is_finite()) {
        return Err(ElementsError::NonFinite {
            name: "osculating",
            value: *v,
        });
    }
    let e2 = x[3] * x[3] + x[4] * x[4];
    if !(x[0] > 0.0 && e2 < 1.0) {
        return Err(if x[0] > 0.0 {
            ElementsError::Eccentricity { e: e2.sqrt() }
        } else {
            ElementsError::SemiMajorAxis { a_m: x[0] }
        });
    }
    Ok(x)
}

/// Osculating to mean elements by Schaub and Junkins' first-order inverse (the map with
/// `J2 -> -J2` evaluated at the osculating elements). The round trip with
/// [`mean_to_osculating`] is exact to O(J2^2).
///
/// # Errors
/// As [`mean_to_osculating`].
pub fn osculating_to_mean_first_order(
    osc: &OrbitElements,
    model: &J2Model,
) -> Result<OrbitElements, ElementsError> {
    check_brouwer_domain(osc)?;
    let mean = brouwer_map(osc, model, -1.0);
    mean.validate()?;
    Ok(mean)
}

/// Default relative tolerance of [`osculating_to_mean`] on the nonsingular elements (a
/// relative, the others absolute): round-off of a 7000 km orbit.
pub const MEAN_TOLERANCE: f64 = 1e-14;

/// Default iteration limit of [`osculating_to_mean`]; each iteration gains a factor ~J2.
pub const MEAN_MAX_ITERATIONS: usize = 12;

/// Osculating to mean elements: the mean elements whose [`mean_to_osculating`] image is `osc`,
/// found by fixed-point iteration on the nonsingular set from the first-order inverse. Each
/// iteration gains a factor of about `J2 (R_e/a)^2 ~ 1e-3`; it stops when the last correction,
/// or the next one estimated from the contraction (`c_k^2 / c_(k-1)`), is below the tolerance
/// (3-4 forward maps for the paper's orbits).
///
/// # Errors
/// As [`mean_to_osculating`], or [`ElementsError::NotConverged`].
pub fn osculating_to_mean(
    osc: &OrbitElements,
    model: &J2Model,
) -> Result<OrbitElements, ElementsError> {
    osculating_to_mean_with(osc, model, MEAN_TOLERANCE, MEAN_MAX_ITERATIONS)
}

/// [`osculating_to_mean`] with a chosen tolerance and iteration limit.
///
/// # Errors
/// As [`osculating_to_mean`].
pub fn osculating_to_mean_with(
    osc: &OrbitElements,
    model: &J2Model,
    tolerance: f64,
    max_iterations: usize,
) -> Result<OrbitElements, ElementsError> {
    let guess = osculating_to_mean_first_order(osc, model)?;
    osculating_to_mean_from(osc, &guess, model, tolerance, max_iterations)
}

/// [`osculating_to_mean_with`] iterating from `guess` instead of the first-order inverse: for
/// a trajectory sampled densely, mean elements extrapolated from the previous samples are
/// closer to the answer than the first-order inverse (O(J2^2)), which saves iterations. The
/// result is the same fixed point, to the tolerance.
///
/// # Errors
/// As [`osculating_to_mean`] (also for a guess outside the Brouwer-Lyddane domain).
pub fn osculating_to_mean_from(
    osc: &OrbitElements,
    guess: &OrbitElements,
    model: &J2Model,
    tolerance: f64,
    max_iterations: usize,
) -> Result<OrbitElements, ElementsError> {
    let target = osc.to_nonsingular();
    let mut mean = *guess;
    let mut x = mean.to_nonsingular();
    let mut correction = f64::INFINITY;
    let mut previous = f64::INFINITY;
    for _ in 0..max_iterations {
        let image = mean_to_osculating_nonsingular(&mean, model)?;
        let mut d = [0.0; 6];
        for k in 0..6 {
            d[k] = target[k] - image[k];
        }
        for k in [1, 2, 5] {
            d[k] = wrap_pi(d[k]);
        }
        correction = (d[0] / target[0]).abs();
        for v in &d[1..] {
            correction = correction.max(v.abs());
        }
        for k in 0..6 {
            x[k] += d[k];
        }
        mean = OrbitElements::from_nonsingular(&x);
        // The iteration contracts by a factor ~J2 (Re/a)^2 per step, so the error left after
        // this correction is about correction^2 / previous.
        let converged = correction <= tolerance
            || (previous.is_finite()
                && correction < 0.5 * previous
                && correction * correction <= tolerance * previous);
        previous = correction;
        if converged {
            // Keep the mean angles on the branches of the osculating ones.
            mean.raan_rad = osc.raan_rad + wrap_pi(mean.raan_rad - osc.raan_rad);
            let lam = osc.mean_argument_of_latitude_rad()
                + wrap_pi(
                    mean.mean_argument_of_latitude_rad() - osc.mean_argument_of_latitude_rad(),
                );
            mean.mean_anomaly_rad = lam - mean.argp_rad;
            mean.validate()?;
            return Ok(mean);
        }
    }
    Err(ElementsError::NotConverged {
        iterations: max_iterations,
        correction,
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    fn sample(e: f64, inc_deg: f64, m: f64) -> OrbitElements {
        OrbitElements {
            a_m: 7.1e6,
            e,
            inc_rad: inc_deg.to_radians(),
            raan_rad: 0.3,
            argp_rad: 1.1,
            mean_anomaly_rad: m,
        }
    }

    fn ns_diff(a: &OrbitElements, b: &OrbitElements) -> f64 {
        let (x, y) = (a.to_nonsingular(), b.to_nonsingular());
        let mut d: f64 = ((x[0] - y[0]) / x[0]).abs();
        for k in 1..6 {
            let v = if matches!(k, 1 | 2 | 5) {
                wrap_pi(x[k] - y[k])
            } else {
                x[k] - y[k]
            };
            d = d.max(v.abs());
        }
        d
    }

    /// The circular-orbit short-period terms reduce to the textbook (Kozai) forms:
    /// `da = 3/2 J2 Re^2/a sin^2 i cos 2u`, `di = 3/8 J2 (Re/a)^2 sin 2i cos 2u`,
    /// `dOmega = 3/4 J2 (Re/a)^2 cos i sin 2u` for e = 0 (u the mean argument of latitude).
    #[test]
    fn circular_short_period_terms_are_kozais() {
        // The Lyddane recombination is exact for these three at e = 0 up to O(J2^2) in the
        // sin(i/2) form of i and Omega.
        const REL: f64 = 2e-3;
        let m = J2Model::EARTH;
        for u in [0.2, 1.0, 2.5, 4.0] {
            let mean = OrbitElements {
                argp_rad: 0.0,
                mean_anomaly_rad: u,
                ..sample(0.0, 49.11, 0.0)
            };
            let osc = mean_to_osculating(&mean, &m).unwrap();
            let (a, i) = (mean.a_m, mean.inc_rad);
            let q = m.j2 * (m.radius_m / a).powi(2);
            let da = 1.5 * q * a * i.sin().powi(2) * (2.0 * u).cos();
            let di = 0.375 * q * (2.0 * i).sin() * (2.0 * u).cos();
            let dnode = 0.75 * q * i.cos() * (2.0 * u).sin();
            assert!((osc.a_m - a - da).abs() <= REL * da.abs().max(1.0), "da");
            assert!((osc.inc_rad - i - di).abs() <= REL * q, "di");
            assert!(
                (osc.raan_rad - mean.raan_rad - dnode).abs() <= REL * q,
                "dnode"
            );
        }
    }

    /// The iterated inverse reproduces the osculating elements to round-off.
    #[test]
    fn iterated_inverse_is_exact() {
        // Round-off of the nonsingular elements (a relative).
        const ROUND_TRIP: f64 = 1e-13;
        let m = J2Model::EARTH;
        for (e, i) in [(0.0, 49.11), (7e-5, 70.0), (0.01, 98.0), (0.2, 30.0)] {
            for k in 0..7 {
                let mean = sample(e, i, 0.9 * f64::from(k));
                let osc = mean_to_osculating(&mean, &m).unwrap();
                let back = osculating_to_mean(&osc, &m).unwrap();
                let again = mean_to_osculating(&back, &m).unwrap();
                assert!(ns_diff(&again, &osc) < ROUND_TRIP, "{e} {i} {k}");
                assert!(ns_diff(&back, &mean) < ROUND_TRIP, "{e} {i} {k}");
            }
        }
    }

    #[test]
    fn singular_inclinations_are_errors() {
        let m = J2Model::EARTH;
        let crit = (1.0f64 / 5.0).sqrt().acos().to_degrees();
        assert!(matches!(
            mean_to_osculating(&sample(0.0, crit, 0.0), &m),
            Err(ElementsError::CriticalInclination { .. })
        ));
        assert!(matches!(
            mean_to_osculating(&sample(0.0, 0.0, 0.0), &m),
            Err(ElementsError::Equatorial { .. })
        ));
        assert!(matches!(
            osculating_to_mean(&sample(1.5, 50.0, 0.0), &m),
            Err(ElementsError::Eccentricity { .. })
        ));
    }
}
