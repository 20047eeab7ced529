//! A [`SampleSink`] that keeps every sample in memory (for tests, notebooks and small runs).

use super::eci_output::FrameConversion;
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

/// The samples a trajectory output keeps (`output.trajectory_every`): every `every`-th sample
/// from the first, and the last one, so the file ends at the run's end.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct SampleStride {
    every: usize,
    samples: usize,
}

impl Default for SampleStride {
    /// Every sample.
    fn default() -> Self {
        SampleStride {
            every: 1,
            samples: usize::MAX,
        }
    }
}

impl SampleStride {
    /// Every `every`-th of `samples` samples (`every` 0 is taken as 1), and the last.
    pub fn new(every: usize, samples: usize) -> Self {
        SampleStride {
            every: every.max(1),
            samples,
        }
    }

    /// Whether sample `k` (counted from the run's first) is kept.
    pub fn keeps(&self, k: usize) -> bool {
        k.is_multiple_of(self.every) || k + 1 == self.samples
    }

    /// The number of samples kept of the `samples` this stride was made for.
    pub fn kept(&self) -> usize {
        match self.samples {
            0 => 0,
            n => (n - 1) / self.every + 1 + usize::from(!(n - 1).is_multiple_of(self.every)),
        }
    }
}

/// All samples of a run (or those its [`SampleStride`] keeps): times, chief hybrid elements
/// and deputy LVLH states, and the re-burns of a multi-burn run (all of them).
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
    /// The samples kept (default: all).
    pub stride: SampleStride,
    /// The frame of `chief` and `deputies` (default: as propagated, hybrid elements and LVLH;
    /// in ECI both are inertial states).
    pub frame: FrameConversion,
}

impl Trajectory {
    /// An empty trajectory that keeps the samples of `stride`.
    pub fn keeping(stride: SampleStride) -> Self {
        Trajectory {
            stride,
            ..Trajectory::default()
        }
    }

    /// This trajectory, keeping its samples in the frame of `frame`.
    pub fn in_frame(self, frame: FrameConversion) -> Self {
        Trajectory { frame, ..self }
    }

    /// State of deputy `j` at sample `k`.
    pub fn deputy(&self, k: usize, j: usize) -> &[f64] {
        let off = (k * self.n_deputies + j) * 6;
        &self.deputies[off..off + 6]
    }
}

impl SampleSink for Trajectory {
    fn on_window(&mut self, w: &SampleWindow<'_>) -> Result<(), SinkError> {
        self.n_deputies = w.n_deputies();
        self.burns.extend_from_slice(w.burns());
        for k in 0..w.len() {
            if !self.stride.keeps(w.first_sample + k) {
                continue;
            }
            let frame = self.frame.at(w.t_s[k], &w.chief[k])?;
            self.t_s.push(w.t_s[k]);
            self.chief.push(frame.chief_row(&w.chief[k]));
            for j in 0..w.n_deputies() {
                self.deputies
                    .extend_from_slice(&frame.deputy_row(w.deputy(k, j)));
            }
        }
        Ok(())
    }
}

#[cfg(test)]
mod tests {
    use super::SampleStride;

    #[test]
    fn a_stride_keeps_every_kth_sample_and_the_last() {
        for (every, samples) in [(1, 10), (3, 10), (3, 9), (3, 1), (5, 0), (7, 100), (200, 5)] {
            let s = SampleStride::new(every, samples);
            let kept: Vec<usize> = (0..samples).filter(|&k| s.keeps(k)).collect();
            let mut expected: Vec<usize> = (0..samples).step_by(every).collect();
            if samples > 0 && expected.last() != Some(&(samples - 1)) {
                expected.push(samples - 1);
            }
            assert_eq!(kept, expected, "every {every} of {samples}");
            assert_eq!(s.kept(), expected.len(), "every {every} of {samples}");
        }
        assert!((0..1000).all(|k| SampleStride::default().keeps(k)));
    }
}
