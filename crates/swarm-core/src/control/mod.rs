//! Formation control after Vadali, Sengupta, Yan and Alfriend (equation numbers are theirs):
//! - [`model`]: the chief's rates that every law uses (n0, M0', omega0', k);
//! - [`modified_hcw`]: HCW with the J2 accelerations of a PCO deputy (Eqs. 41-49, 58);
//! - [`reference`](mod@reference): reference motion and feed-forward (Eqs. 50-55, 59-61);
//! - [`fuel`]: fuel minimisation and balancing (Eqs. 56-57, 65-71);
//! - [`care`]: the continuous algebraic Riccati solver;
//! - [`lqr`]: the LQR on the HCW model with the paper's weights (Eq. 72);
//! - [`filter`]: the averaging filter (Eq. 62) that removes short-periodic terms;
//! - [`simulation`]: the closed loop on the inertial J2 truth model;
//! - [`scenario`]: the formation scenario file (TOML);
//! - [`summary`]: the summary of a run (summary.json);
//! - [`columns`]: the output tables' columns.

pub mod care;
pub mod columns;
pub mod filter;
pub mod fuel;
pub mod lqr;
pub mod model;
pub mod modified_hcw;
pub mod reference;
pub mod scenario;
pub mod simulation;
pub mod summary;

pub use care::{solve_care, CareError, CareSolution};
pub use lqr::{design_hcw_lqr, HcwLqr, LqrWeights};
pub use model::ChiefRates;
pub use reference::ReferenceMotion;

/// The rates of a circular test chief (a = 7100 km) at inclination `inc_deg`, mean anomaly
/// `mean_anomaly_rad` at epoch.
#[cfg(test)]
pub(crate) fn test_chief_rates(inc_deg: f64, mean_anomaly_rad: f64) -> ChiefRates {
    use crate::formation::{J2Model, OrbitElements};
    ChiefRates::from_mean(
        &OrbitElements {
            mean_anomaly_rad,
            ..OrbitElements::circular(7.1e6, inc_deg.to_radians())
        },
        &J2Model::EARTH,
    )
}
