//! Averaged relative motion (Vadali et al. Eqs. 62-64, after Sengupta, Vadali and Alfriend,
//! their ref. [34]).
//!
//! A function `f` of the osculating elements is split into `f(mean) + f_sp`; its average is
//! `f_av = f(mean) + 1/(2 pi) int_0^2pi f_sp dM` (Eq. 62). Here `f` is the deputy's LVLH state
//! relative to the chief, and the average of `f_sp` is computed by quadrature over the chief's
//! mean anomaly, the deputy's advancing with it (all other mean elements and the differences
//! held): [`short_period_average`]. Its radial component is the correction of Eq. 63; for a PCO
//! with the rate-matching `da` of Eq. 31 the radial bias is Eq. 64.
//!
//! - "Mean" relative state: both sets of mean elements taken as Keplerian elements, the deputy
//!   expressed in the LVLH frame of the chief's mean Keplerian state (angular velocity
//!   `h / r^2` about z).
//! - "Osculating" relative state: both mapped to osculating elements (first-order
//!   Brouwer-Lyddane), the LVLH frame of the chief's osculating state with the angular
//!   velocity of the J2 chief (Morgan Eq. 61), as the truth propagators report it.

use super::brouwer::{mean_to_osculating, J2Model};
use super::elements::{ElementsError, OrbitElements};
use super::pco::LvlhFrame;
use crate::frames::CartesianState;

/// The LVLH state of `deputy` relative to `chief` (ECI) in the chief's Keplerian frame
/// (angular velocity `h / r^2` about z).
pub fn keplerian_lvlh_state(chief: &CartesianState, deputy: &CartesianState) -> [f64; 6] {
    LvlhFrame::keplerian(chief).relative(deputy)
}

/// The relative state from mean elements taken as Keplerian elements [m, m/s].
pub fn mean_relative_state(
    chief_mean: &OrbitElements,
    deputy_mean: &OrbitElements,
    model: &J2Model,
) -> [f64; 6] {
    let mu = model.mu_m3_s2;
    keplerian_lvlh_state(&chief_mean.to_eci(mu), &deputy_mean.to_eci(mu))
}

/// The osculating relative state of two mean element sets [m, m/s].
///
/// # Errors
/// Elements outside the domain of the mean-to-osculating map.
pub fn osculating_relative_state(
    chief_mean: &OrbitElements,
    deputy_mean: &OrbitElements,
    model: &J2Model,
) -> Result<[f64; 6], ElementsError> {
    let mu = model.mu_m3_s2;
    let c = mean_to_osculating(chief_mean, model)?.to_eci(mu);
    let d = mean_to_osculating(deputy_mean, model)?.to_eci(mu);
    Ok(LvlhFrame::j2(&c, model)
        .map_err(|_| ElementsError::DegenerateState)?
        .relative(&d))
}

/// Default number of quadrature nodes of [`short_period_average`]: the integrand holds
/// harmonics of M up to about 5 (Brouwer's `2 omega + 3 f` with the LVLH rotation), and the
/// trapezoidal rule is exact for harmonics below the node count.
pub const AVERAGE_NODES: usize = 24;

/// The average over one orbit of the short-periodic part of the relative state,
/// `1/(2 pi) int (f(osc) - f(mean)) dM` (Eq. 62), by the trapezoidal rule on `nodes` equally
/// spaced mean anomalies (chief and deputy advanced together) [m, m/s]. For several deputies
/// of one chief, build [`ChiefAverageNodes`] once instead.
///
/// # Errors
/// Elements outside the domain of the mean-to-osculating map.
pub fn short_period_average(
    chief_mean: &OrbitElements,
    deputy_mean: &OrbitElements,
    model: &J2Model,
    nodes: usize,
) -> Result<[f64; 6], ElementsError> {
    ChiefAverageNodes::new(chief_mean, model, nodes)?.deputy_average(deputy_mean, model)
}

/// The chief's half of [`short_period_average`]: at each quadrature node `M0 + 2 pi k / nodes`,
/// the LVLH frame of the chief's osculating state (J2 frame) and of its mean elements taken as
/// Keplerian elements. Computed once per refresh and shared by every deputy.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct ChiefAverageNodes {
    /// Mean-anomaly offsets of the nodes [rad].
    offsets_rad: Vec<f64>,
    /// The chief's osculating J2 frame at each node.
    osculating: Vec<LvlhFrame>,
    /// The chief's mean Keplerian frame at each node.
    mean: Vec<LvlhFrame>,
}

impl ChiefAverageNodes {
    /// The nodes of a chief with mean elements `chief_mean` (at least one node).
    ///
    /// # Errors
    /// Elements outside the domain of the mean-to-osculating map.
    pub fn new(
        chief_mean: &OrbitElements,
        model: &J2Model,
        nodes: usize,
    ) -> Result<Self, ElementsError> {
        let mut s = ChiefAverageNodes::default();
        s.refresh(chief_mean, model, nodes)?;
        Ok(s)
    }

    /// Whether the nodes have been computed.
    pub fn is_empty(&self) -> bool {
        self.offsets_rad.is_empty()
    }

    /// Recomputes the nodes for new mean elements, reusing the storage.
    ///
    /// # Errors
    /// Elements outside the domain of the mean-to-osculating map.
    pub fn refresh(
        &mut self,
        chief_mean: &OrbitElements,
        model: &J2Model,
        nodes: usize,
    ) -> Result<(), ElementsError> {
        let nodes = nodes.max(1);
        let mu = model.mu_m3_s2;
        self.offsets_rad.clear();
        self.osculating.clear();
        self.mean.clear();
        for k in 0..nodes {
            let dm = std::f64::consts::TAU * k as f64 / nodes as f64;
            let c = OrbitElements {
                mean_anomaly_rad: chief_mean.mean_anomaly_rad + dm,
                ..*chief_mean
            };
            let osc = mean_to_osculating(&c, model)?.to_eci(mu);
            self.osculating
                .push(LvlhFrame::j2(&osc, model).map_err(|_| ElementsError::DegenerateState)?);
            self.mean.push(LvlhFrame::keplerian(&c.to_eci(mu)));
            self.offsets_rad.push(dm);
        }
        Ok(())
    }

    /// The orbit average of the short-periodic part of a deputy's relative state (Eq. 62),
    /// the deputy's mean anomaly advancing with the chief's [m, m/s].
    ///
    /// # Errors
    /// Elements outside the domain of the mean-to-osculating map.
    pub fn deputy_average(
        &self,
        deputy_mean: &OrbitElements,
        model: &J2Model,
    ) -> Result<[f64; 6], ElementsError> {
        let mu = model.mu_m3_s2;
        let mut sum = [0.0; 6];
        for ((dm, osc_frame), mean_frame) in self
            .offsets_rad
            .iter()
            .zip(&self.osculating)
            .zip(&self.mean)
        {
            let d = OrbitElements {
                mean_anomaly_rad: deputy_mean.mean_anomaly_rad + dm,
                ..*deputy_mean
            };
            let osc = osc_frame.relative(&mean_to_osculating(&d, model)?.to_eci(mu));
            let mean = mean_frame.relative(&d.to_eci(mu));
            for j in 0..6 {
                sum[j] += osc[j] - mean[j];
            }
        }
        let n = self.offsets_rad.len().max(1) as f64;
        Ok(sum.map(|s| s / n))
    }
}

/// The radial bias of the averaged relative motion of circular orbits (Eq. 63) [m]:
/// `x_bias = da + 9/4 J2 (R_e/a0)^2 a0 sin(2 i0) di`.
pub fn radial_bias_eq63_m(chief: &OrbitElements, da_m: f64, di_rad: f64, model: &J2Model) -> f64 {
    let a0 = chief.a_m;
    da_m + 2.25
        * model.j2
        * (model.radius_m / a0).powi(2)
        * a0
        * (2.0 * chief.inc_rad).sin()
        * di_rad
}

/// Eq. 63 with the PCO's `da` (Eq. 31) and `di` (Eq. 30), for a circular chief (Eq. 64) [m]:
/// `x_bias = -5/4 J2 rho (R_e/a0)^2 sin(2 i0) cos alpha0`.
pub fn radial_bias_eq64_m(
    chief: &OrbitElements,
    rho_m: f64,
    alpha0_rad: f64,
    model: &J2Model,
) -> f64 {
    -1.25
        * model.j2
        * rho_m
        * (model.radius_m / chief.a_m).powi(2)
        * (2.0 * chief.inc_rad).sin()
        * alpha0_rad.cos()
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::formation::pco::{deputy_mean_elements, pco_differences, PcoDesign};

    /// Eq. 64 is Eq. 63 with Eqs. 30-31 for a circular chief.
    #[test]
    fn eq64_is_eq63_with_eqs_30_31() {
        // Round-off of metre-level biases.
        const BIAS_M: f64 = 1e-12;
        let m = J2Model::EARTH;
        for inc in [30.0f64, 49.11, 70.0] {
            let c = OrbitElements::circular(7.1e6, inc.to_radians());
            for alpha in [0.0f64, 0.7, 2.0] {
                let design = PcoDesign {
                    rho_m: 1000.0,
                    alpha0_rad: alpha,
                };
                let d = pco_differences(&c, &design, &m).unwrap();
                // e0 = 0 removes the eccentricity term of Eq. 31.
                let b63 = radial_bias_eq63_m(&c, d.da_m, d.di_rad, &m);
                let b64 = radial_bias_eq64_m(&c, 1000.0, alpha, &m);
                assert!((b63 - b64).abs() < BIAS_M, "{inc} {alpha}: {b63} {b64}");
            }
        }
    }

    /// The quadrature average of the short-periodic radial separation is Eq. 63's correction.
    #[test]
    fn short_period_radial_average_is_eq63() {
        // Eq. 63 is first order in di and neglects e1 ~ rho/(2a): its O(J2 rho e1, J2 rho^2/a)
        // remainders are ~1e-4 m on a ~2 m correction.
        const BIAS_M: f64 = 5e-3;
        let m = J2Model::EARTH;
        for inc in [40.0f64, 49.11, 70.0] {
            let c = OrbitElements {
                raan_rad: 0.3,
                ..OrbitElements::circular(7.1e6, inc.to_radians())
            };
            for alpha in [0.0f64, 1.0, std::f64::consts::FRAC_PI_2] {
                let design = PcoDesign {
                    rho_m: 1000.0,
                    alpha0_rad: alpha,
                };
                let d = pco_differences(&c, &design, &m).unwrap();
                let dep = deputy_mean_elements(&c, &d);
                let avg = short_period_average(&c, &dep, &m, AVERAGE_NODES).unwrap();
                let eq63 = radial_bias_eq63_m(&c, 0.0, d.di_rad, &m);
                assert!(
                    (avg[0] - eq63).abs() < BIAS_M,
                    "i {inc} alpha {alpha}: quadrature {} vs Eq. 63 {}",
                    avg[0],
                    eq63
                );
            }
        }
    }
}
