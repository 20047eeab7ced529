//! Drift of each deputy (Morgan et al., Section II, Fig. 2, Eq. 1), accumulated as samples
//! stream.
//!
//! `D_j` is the maximum along-track position over the whole run minus the maximum during the
//! first orbit (`t <= T`). Two conventions for "maximum along-track position": of `|y|` (the
//! one that reproduces the paper's numbers) and of signed `y`.

/// Which along-track maximum the drift uses (`metrics.drift`).
#[derive(Clone, Copy, Debug, PartialEq, Eq, Default, serde::Serialize, serde::Deserialize)]
pub enum DriftConvention {
    /// `max |y|` (the default: it reproduces the paper's drift values).
    #[default]
    #[serde(rename = "abs_y")]
    AbsoluteY,
    /// `max y`.
    #[serde(rename = "signed_y")]
    SignedY,
}

impl DriftConvention {
    /// The name in scenario files and summaries.
    pub fn name(self) -> &'static str {
        match self {
            DriftConvention::AbsoluteY => "abs_y",
            DriftConvention::SignedY => "signed_y",
        }
    }
}

/// Streaming drift accumulator for `n` deputies.
#[derive(Clone, Debug, PartialEq)]
pub struct DriftAccumulator {
    first_orbit_end_s: f64,
    max_abs_first: Vec<f64>,
    max_abs_all: Vec<f64>,
    max_first: Vec<f64>,
    max_all: Vec<f64>,
}

impl DriftAccumulator {
    /// For `n` deputies and a first orbit ending at `period_s`.
    pub fn new(n: usize, period_s: f64) -> Self {
        DriftAccumulator {
            first_orbit_end_s: period_s,
            max_abs_first: vec![f64::NEG_INFINITY; n],
            max_abs_all: vec![f64::NEG_INFINITY; n],
            max_first: vec![f64::NEG_INFINITY; n],
            max_all: vec![f64::NEG_INFINITY; n],
        }
    }

    /// Adds the along-track position `y_m` of deputy `j` at time `t_s`.
    #[inline]
    pub fn add(&mut self, t_s: f64, j: usize, y_m: f64) {
        let a = y_m.abs();
        self.max_abs_all[j] = self.max_abs_all[j].max(a);
        self.max_all[j] = self.max_all[j].max(y_m);
        // The first orbit includes the sample at t = T, whatever the rounding of k T / spo.
        if t_s <= self.first_orbit_end_s * (1.0 + 1e-12) {
            self.max_abs_first[j] = self.max_abs_first[j].max(a);
            self.max_first[j] = self.max_first[j].max(y_m);
        }
    }

    /// Adds one sample of every deputy at time `t_s`: `y_m` yields the along-track positions of
    /// deputies `0, 1, ...` in order. The same result as [`DriftAccumulator::add`] for each.
    pub fn add_sample(&mut self, t_s: f64, y_m: impl Iterator<Item = f64>) {
        let all = self.max_abs_all.iter_mut().zip(self.max_all.iter_mut());
        if t_s <= self.first_orbit_end_s * (1.0 + 1e-12) {
            let first = self.max_abs_first.iter_mut().zip(self.max_first.iter_mut());
            for (((abs_all, all), (abs_first, first)), y) in all.zip(first).zip(y_m) {
                let a = y.abs();
                *abs_all = abs_all.max(a);
                *all = all.max(y);
                *abs_first = abs_first.max(a);
                *first = first.max(y);
            }
        } else {
            for ((abs_all, all), y) in all.zip(y_m) {
                *abs_all = abs_all.max(y.abs());
                *all = all.max(y);
            }
        }
    }

    /// [`DriftAccumulator::add_sample`] from the deputies' LVLH states `[x, y, z, x', y', z']`,
    /// given as consecutive runs (a window's blocks, [`crate::samples::Samples::blocks_at`])
    /// in deputy order: the same result, in loops over contiguous slices.
    pub fn add_sample_states<'s>(&mut self, t_s: f64, runs: impl Iterator<Item = &'s [f64]>) {
        let first_orbit = t_s <= self.first_orbit_end_s * (1.0 + 1e-12);
        let mut j = 0;
        for run in runs {
            let m = run.len() / 6;
            fold_max_y(
                run,
                &mut self.max_abs_all[j..j + m],
                &mut self.max_all[j..j + m],
            );
            if first_orbit {
                fold_max_y(
                    run,
                    &mut self.max_abs_first[j..j + m],
                    &mut self.max_first[j..j + m],
                );
            }
            j += m;
        }
    }

    /// `D_j` of every deputy [m] in `convention`.
    pub fn drifts_m(&self, convention: DriftConvention) -> Vec<f64> {
        let (all, first) = match convention {
            DriftConvention::AbsoluteY => (&self.max_abs_all, &self.max_abs_first),
            DriftConvention::SignedY => (&self.max_all, &self.max_first),
        };
        all.iter().zip(first).map(|(a, f)| a - f).collect()
    }

    /// The mean drift `D-bar` (Eq. 1) [m], over the samples added so far.
    pub fn mean_drift_m(&self, convention: DriftConvention) -> f64 {
        let (all, first) = match convention {
            DriftConvention::AbsoluteY => (&self.max_abs_all, &self.max_abs_first),
            DriftConvention::SignedY => (&self.max_all, &self.max_first),
        };
        // Eight partial sums, added in a fixed order: vectorised, and the same on every machine
        // and thread count.
        const LANES: usize = 8;
        let mut part = [0.0; LANES];
        let (a8, f8) = (all.chunks_exact(LANES), first.chunks_exact(LANES));
        let tail: f64 = a8
            .remainder()
            .iter()
            .zip(f8.remainder())
            .map(|(a, f)| a - f)
            .sum();
        for (a, f) in a8.zip(f8) {
            for l in 0..LANES {
                part[l] += a[l] - f[l];
            }
        }
        (part.iter().sum::<f64>() + tail) / all.len().max(1) as f64
    }
}

/// Running maxima of `|y|` and `y` over the states `[x, y, z, x', y', z']` of `states`, one
/// state per element of `max_abs` and `max`.
fn fold_max_y(states: &[f64], max_abs: &mut [f64], max: &mut [f64]) {
    for ((s, a), b) in states.chunks_exact(6).zip(max_abs).zip(max) {
        *a = a.max(s[1].abs());
        *b = b.max(s[1]);
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn drift_of_a_growing_oscillation() {
        // y = -(100 + 2 t/T) cos(2 pi t/T): |y| grows by 2 m per orbit, max y by as much.
        let period = 100.0;
        let mut acc = DriftAccumulator::new(1, period);
        let orbits = 10.0;
        let samples = 6000;
        for k in 0..=samples {
            let t = orbits * period * k as f64 / samples as f64;
            let y = -(100.0 + 2.0 * t / period) * (std::f64::consts::TAU * t / period).cos();
            acc.add(t, 0, y);
        }
        let d_abs = acc.drifts_m(DriftConvention::AbsoluteY)[0];
        let d_signed = acc.drifts_m(DriftConvention::SignedY)[0];
        // |y| peaks at t = T (102) in the first orbit and at t = 10 T (120) overall.
        assert!((d_abs - 18.0).abs() < 1e-9, "{d_abs}");
        // y peaks at t = T/2 (101) and at t = 9.5 T (119).
        assert!((d_signed - 18.0).abs() < 1e-2, "{d_signed}");
        assert_eq!(acc.mean_drift_m(DriftConvention::AbsoluteY), d_abs);
    }

    /// A whole sample at once gives the per-deputy accumulation exactly, and the mean equals the
    /// plain sum to rounding, for a swarm that is not a multiple of the eight partial sums.
    #[test]
    fn add_sample_matches_add_and_the_mean_the_plain_sum() {
        let (n, period) = (21, 10.0);
        let (mut one, mut all) = (
            DriftAccumulator::new(n, period),
            DriftAccumulator::new(n, period),
        );
        for k in 0..50 {
            let t = f64::from(k) * 0.5;
            let ys: Vec<f64> = (0..n)
                .map(|j| (j as f64 + 1.0) * (0.3 * t + j as f64).sin() * (1.0 + 0.01 * t))
                .collect();
            for (j, y) in ys.iter().enumerate() {
                one.add(t, j, *y);
            }
            all.add_sample(t, ys.iter().copied());
        }
        assert_eq!(one, all);
        // From states in runs of 4, 4, ... deputies.
        let mut runs = DriftAccumulator::new(n, period);
        for k in 0..50 {
            let t = f64::from(k) * 0.5;
            let states: Vec<f64> = (0..n)
                .flat_map(|j| {
                    let y = (j as f64 + 1.0) * (0.3 * t + j as f64).sin() * (1.0 + 0.01 * t);
                    [0.0, y, 0.0, 0.0, 0.0, 0.0]
                })
                .collect();
            runs.add_sample_states(t, states.chunks(24));
        }
        assert_eq!(one, runs);
        for c in [DriftConvention::AbsoluteY, DriftConvention::SignedY] {
            let d = all.drifts_m(c);
            let plain = d.iter().sum::<f64>() / n as f64;
            assert!((all.mean_drift_m(c) - plain).abs() <= 1e-14 * plain.abs().max(1.0));
        }
    }
}
