//! The output tables of a formation run, defined once: the column names (the CLI's cost.csv,
//! controls.csv and states.csv headers) and the derived column (a cumulative cost extrapolated
//! to a year). The CLI and the bindings format them.

use super::simulation::YEAR_S;

/// cost.csv (Vadali Figs. 5-8): the cumulative cost of each deputy and its extrapolation to a
/// year.
pub const COST_COLUMNS: [&str; 5] = [
    "orbit",
    "t_s",
    "deputy",
    "cost_m2_s3",
    "cost_per_year_m2_s3",
];
/// controls.csv (Figs. 9-11): total and feed-forward LVLH controls.
pub const CONTROLS_COLUMNS: [&str; 9] = [
    "orbit",
    "t_s",
    "deputy",
    "ux_m_s2",
    "uy_m_s2",
    "uz_m_s2",
    "ux_ff_m_s2",
    "uy_ff_m_s2",
    "uz_ff_m_s2",
];
/// states.csv: the true LVLH state, the filtered and the reference positions.
pub const FORMATION_STATE_COLUMNS: [&str; 15] = [
    "orbit", "t_s", "deputy", "x_m", "y_m", "z_m", "vx_m_s", "vy_m_s", "vz_m_s", "xf_m", "yf_m",
    "zf_m", "xr_m", "yr_m", "zr_m",
];

/// A cumulative cost `cost_m2_s3` at `t_s` [s] extrapolated to a year [m^2/s^3] (0 at
/// `t_s = 0`): cost.csv's last column.
pub fn cost_per_year_m2_s3(cost_m2_s3: f64, t_s: f64) -> f64 {
    if t_s > 0.0 {
        cost_m2_s3 * YEAR_S / t_s
    } else {
        0.0
    }
}
