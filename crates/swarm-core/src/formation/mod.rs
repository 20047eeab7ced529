//! Formation design after Vadali, Sengupta, Yan and Alfriend, "Fundamental Frequencies of
//! Satellite Relative Motion and Control of Formations" (equation numbers are theirs):
//! - [`elements`]: classical elements with the mean anomaly, Kepler's equation;
//! - [`brouwer`]: the first-order J2 mean <-> osculating map (Brouwer-Lyddane, Schaub & Junkins
//!   App. F) and its exact iterative inverse;
//! - [`secular`]: secular J2 rates of Omega, omega, M and the constant k (Eqs. 33-35);
//! - [`geometry`]: the unit-sphere relative motion (Eqs. 1-3), small-motion and near-circular
//!   forms (Eqs. 4-13), amplitudes and phases (Eqs. 14-20);
//! - [`frequency`]: fundamental frequencies n_xy, n_z (Eqs. 21-23), frequency mismatch and the
//!   special inclination i* (Eqs. 32-37), phase rates and amplitude growth (Eqs. 38-40);
//! - [`pco`]: projected-circular-orbit initial conditions (Eqs. 24-31) to mean, osculating, ECI
//!   and LVLH states;
//! - [`averaging`]: averaged relative motion and the radial bias (Eqs. 62-64).
//!
//! Everything is SI (m, s, rad) inside; docs/FORMATION.md has the model notes.

pub mod averaging;
pub mod brouwer;
pub mod elements;
pub mod frequency;
pub mod geometry;
pub mod pco;
pub mod secular;

pub use brouwer::{
    mean_to_osculating, osculating_to_mean, osculating_to_mean_first_order,
    osculating_to_mean_from, J2Model,
};
pub use elements::{ElementsError, OrbitElements};
pub use pco::{pco_formation, PcoDesign, PcoError, PcoFormation, RateMatching};
pub use secular::{k_rad_s, secular_rates, SecularRates};
