//! Delta-V of the re-burns of a multi-burn run (Morgan et al., Section V.B), accumulated per
//! deputy while the burns stream with the samples.

use crate::guidance::DeltaV;
use crate::propagation::Burn;

/// How a burn's delta-V is counted (`metrics.delta_v`).
#[derive(Clone, Copy, Debug, PartialEq, Eq, Default, serde::Serialize, serde::Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum DeltaVConvention {
    /// `|dx'| + |dy'| + |dz'|` (reproduces the paper's 0.9 / 1.1 / 1.55 m/s).
    #[default]
    SumAbs,
    /// The Euclidean norm `|dv|`.
    Euclidean,
}

impl DeltaVConvention {
    /// The name in scenario files and summaries.
    pub fn name(self) -> &'static str {
        match self {
            DeltaVConvention::SumAbs => "sum_abs",
            DeltaVConvention::Euclidean => "euclidean",
        }
    }

    /// The delta-V of one burn in this convention [m/s].
    pub fn of(self, dv: &DeltaV) -> f64 {
        match self {
            DeltaVConvention::SumAbs => dv.sum_abs_m_s,
            DeltaVConvention::Euclidean => dv.euclidean_m_s,
        }
    }
}

/// Per-deputy totals of the re-burns (the initial burn is not included).
#[derive(Clone, Debug, PartialEq)]
pub struct BurnAccumulator {
    sum_abs_m_s: Vec<f64>,
    euclidean_m_s: Vec<f64>,
    count: Vec<u32>,
    epochs: usize,
    last_epoch_s: f64,
}

impl BurnAccumulator {
    /// An empty accumulator for `n` deputies.
    pub fn new(n: usize) -> Self {
        BurnAccumulator {
            sum_abs_m_s: vec![0.0; n],
            euclidean_m_s: vec![0.0; n],
            count: vec![0; n],
            epochs: 0,
            last_epoch_s: f64::NEG_INFINITY,
        }
    }

    /// Adds burns, in time order.
    pub fn add(&mut self, burns: &[Burn]) {
        for b in burns {
            let d = b.delta_v_m_s;
            self.sum_abs_m_s[b.deputy] += d[0].abs() + d[1].abs() + d[2].abs();
            self.euclidean_m_s[b.deputy] += (d[0] * d[0] + d[1] * d[1] + d[2] * d[2]).sqrt();
            self.count[b.deputy] += 1;
            if b.t_s > self.last_epoch_s {
                self.epochs += 1;
                self.last_epoch_s = b.t_s;
            }
        }
    }

    /// Sum over its re-burns of each deputy's `|dx'| + |dy'| + |dz'|` [m/s].
    pub fn sum_abs_m_s(&self) -> &[f64] {
        &self.sum_abs_m_s
    }

    /// Sum over its re-burns of each deputy's `|dv|` [m/s].
    pub fn euclidean_m_s(&self) -> &[f64] {
        &self.euclidean_m_s
    }

    /// Sum over its re-burns of each deputy's delta-V in `convention` [m/s].
    pub fn delta_v_m_s(&self, convention: DeltaVConvention) -> &[f64] {
        match convention {
            DeltaVConvention::SumAbs => &self.sum_abs_m_s,
            DeltaVConvention::Euclidean => &self.euclidean_m_s,
        }
    }

    /// Re-burns of each deputy.
    pub fn count(&self) -> &[u32] {
        &self.count
    }

    /// Distinct burn times so far.
    pub fn epochs(&self) -> usize {
        self.epochs
    }

    /// Re-burns of all deputies together.
    pub fn total_burns(&self) -> u64 {
        self.count.iter().map(|&c| u64::from(c)).sum()
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn totals_per_deputy_and_epochs() {
        let mut a = BurnAccumulator::new(2);
        let b = |t_s, deputy, delta_v_m_s| Burn {
            t_s,
            deputy,
            chief_theta_rad: 0.0,
            delta_v_m_s,
        };
        a.add(&[b(10.0, 0, [3.0, -4.0, 0.0]), b(10.0, 1, [0.0, 0.0, 1.0])]);
        a.add(&[b(20.0, 0, [0.0, 1.0, 0.0])]);
        assert_eq!(a.sum_abs_m_s(), &[8.0, 1.0]);
        assert_eq!(a.euclidean_m_s(), &[6.0, 1.0]);
        assert_eq!(a.count(), &[2, 1]);
        assert_eq!(a.epochs(), 2);
        assert_eq!(a.total_burns(), 3);
    }
}
