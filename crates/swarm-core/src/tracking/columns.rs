//! The output tables of a tracking run, defined once: the column names (the CLI's cases.csv
//! and history.csv headers, the keys of the Python result) and the derived lookups (each
//! case's free drift, the history rows of every flight). The CLI and the bindings format them.

use super::campaign::TrackingOutput;
use super::flight::HistoryRow;
use super::summary::{CaseSummary, FreeDriftSummary, TrackingSummary};

/// cases.csv: one row per case (reference x drag x free/controlled x errors), the metrics
/// averaged over the deputies whose flight succeeded, and the free drift of the same reference
/// under the same truth model (empty where the free flight was not flown).
pub const CASES_COLUMNS: [&str; 17] = [
    "case",
    "reference",
    "drag",
    "controlled",
    "errors",
    "flights_ok",
    "delta_v_per_orbit_m_s",
    "delta_v_sum_abs_per_orbit_m_s",
    "delta_v_total_m_s",
    "impulses_fired",
    "rms_position_error_m",
    "max_position_error_m",
    "final_position_error_m",
    "deviation_rate_m_per_orbit",
    "eq1_drift_m_per_orbit",
    "free_deviation_rate_m_per_orbit",
    "free_eq1_drift_m_per_orbit",
];

/// history.csv: per flight (case, deputy) and control instant, the reference and true LVLH
/// states before the impulse, the impulse applied there and the running delta-V sum.
pub const HISTORY_COLUMNS: [&str; 21] = [
    "case",
    "deputy",
    "t_s",
    "orbit",
    "argl_rad",
    "xr_m",
    "yr_m",
    "zr_m",
    "vxr_m_s",
    "vyr_m_s",
    "vzr_m_s",
    "x_m",
    "y_m",
    "z_m",
    "vx_m_s",
    "vy_m_s",
    "vz_m_s",
    "dvx_m_s",
    "dvy_m_s",
    "dvz_m_s",
    "cumulative_delta_v_m_s",
];

impl TrackingSummary {
    /// The free drift of `case`'s reference under its truth model, if that free flight was
    /// flown.
    pub fn free_drift_of(&self, case: &CaseSummary) -> Option<&FreeDriftSummary> {
        self.free_drift
            .iter()
            .find(|d| d.reference == case.reference && d.drag == case.drag)
    }
}

impl TrackingOutput {
    /// Every history row of every successful flight, with its case and deputy, in case then
    /// deputy then time order (the rows of history.csv).
    pub fn history_rows(&self) -> impl Iterator<Item = (usize, usize, &HistoryRow)> + '_ {
        self.cases.iter().enumerate().flat_map(|(c, run)| {
            run.flights.iter().enumerate().flat_map(move |(j, flight)| {
                flight
                    .iter()
                    .flat_map(move |f| f.history.iter().map(move |h| (c, j, h)))
            })
        })
    }
}
