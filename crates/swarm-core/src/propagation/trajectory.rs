//! A [`SampleSink`] that keeps every sample in memory (for tests, notebooks and small runs).

use super::failure::SinkError;
use super::impulse::Burn;
use super::window::{SampleSink, SampleWindow};

/// states.csv: one row per sample per deputy, its LVLH state.
pub const STATE_COLUMNS: [&str; 8] = [
    "t_s", "deputy", "x_m", "y_m", "z_m", "vx_m_s", "vy_m_s", "vz_m_s",
];
/// chief.csv: one row per sample, the chief's hybrid elements.
pub const CHIEF_COLUMNS: [&str; 7] = [
    "t_s", "r_m", "vx_m_s", "h_m2_s", "raan_rad", "inc_rad", "argl_rad",
];

/// All samples of a run: times, chief hybrid elements and deputy LVLH states, and the re-burns
/// of a multi-burn run.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct Trajectory {
    /// Sample times [s].
    pub t_s: Vec<f64>,
    /// Chief hybrid elements `[r, v_x, h, Omega, i, theta]` at each sample.
    pub chief: Vec<[f64; 6]>,
    /// Deputy LVLH states, `[sample][deputy][6]` flattened [m, m/s].
    pub deputies: Vec<f64>,
    /// Number of deputies.
    pub n_deputies: usize,
    /// The re-burns, by time then deputy (a sample at a burn time holds the state before it).
    pub burns: Vec<Burn>,
}

impl Trajectory {
    /// State of deputy `j` at sample `k`.
    pub fn deputy(&self, k: usize, j: usize) -> &[f64] {
        let off = (k * self.n_deputies + j) * 6;
        &self.deputies[off..off + 6]
    }
}

impl SampleSink for Trajectory {
    fn on_window(&mut self, w: &SampleWindow<'_>) -> Result<(), SinkError> {
        self.n_deputies = w.n_deputies();
        self.t_s.extend_from_slice(w.t_s);
        self.chief.extend_from_slice(w.chief);
        self.burns.extend_from_slice(w.burns());
        for k in 0..w.len() {
            for j in 0..w.n_deputies() {
                self.deputies.extend_from_slice(w.deputy(k, j));
            }
        }
        Ok(())
    }
}
