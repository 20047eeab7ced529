//! The sample times of a run: a uniform grid computed on demand ([`SampleGrid`], constant
//! memory whatever the number of samples) or a list given by the caller, both read through
//! [`SampleTimes`].

/// The output grid of `orbits` periods at `samples_per_orbit`: `k dt` for `k = 0..uniform`,
/// then `t_end` itself last. Holds three numbers, not the times: sample `k` is computed when
/// it is asked for, with the same floating-point operations as the list
/// [`SampleGrid::to_vec`] returns.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct SampleGrid {
    dt_s: f64,
    uniform: usize,
    t_end_s: f64,
}

impl SampleGrid {
    /// The grid of `orbits` periods of `period_s` at `samples_per_orbit`.
    pub fn new(period_s: f64, orbits: f64, samples_per_orbit: u32) -> Self {
        let dt_s = period_s / f64::from(samples_per_orbit);
        let t_end_s = orbits * period_s;
        let uniform = (orbits * f64::from(samples_per_orbit) - 1e-9)
            .ceil()
            .max(0.0) as usize;
        SampleGrid {
            dt_s,
            uniform,
            t_end_s,
        }
    }

    /// Number of samples (the uniform ones and the end).
    pub fn len(&self) -> usize {
        self.uniform + 1
    }

    /// Never empty: the end is always a sample.
    pub fn is_empty(&self) -> bool {
        false
    }

    /// Sample `k` [s] (`k < len()`).
    #[inline]
    pub fn at(&self, k: usize) -> f64 {
        if k < self.uniform {
            k as f64 * self.dt_s
        } else {
            self.t_end_s
        }
    }

    /// The last sample: the end of the run [s].
    pub fn end_s(&self) -> f64 {
        self.t_end_s
    }

    /// Every sample, as a list (`len()` values: tests, short runs, callers that want them).
    pub fn to_vec(&self) -> Vec<f64> {
        (0..self.len()).map(|k| self.at(k)).collect()
    }
}

/// Sample times as a propagator reads them: sorted, from t = 0 or later.
#[derive(Clone, Copy, Debug)]
pub enum SampleTimes<'a> {
    /// A uniform grid, computed on demand.
    Grid(SampleGrid),
    /// A list given by the caller.
    List(&'a [f64]),
}

impl SampleTimes<'_> {
    /// Number of samples.
    pub fn len(&self) -> usize {
        match self {
            SampleTimes::Grid(g) => g.len(),
            SampleTimes::List(t) => t.len(),
        }
    }

    /// True without samples (a list can be empty; the propagators refuse it).
    pub fn is_empty(&self) -> bool {
        self.len() == 0
    }

    /// Sample `k` [s] (`k < len()`).
    #[inline]
    pub fn at(&self, k: usize) -> f64 {
        match self {
            SampleTimes::Grid(g) => g.at(k),
            SampleTimes::List(t) => t[k],
        }
    }

    /// The last sample [s], if any.
    pub fn last(&self) -> Option<f64> {
        self.len().checked_sub(1).map(|k| self.at(k))
    }

    /// Replaces the contents of `out` with samples `s0..s1`.
    pub fn fill(&self, s0: usize, s1: usize, out: &mut Vec<f64>) {
        out.clear();
        match self {
            SampleTimes::Grid(g) => out.extend((s0..s1).map(|k| g.at(k))),
            SampleTimes::List(t) => out.extend_from_slice(&t[s0..s1]),
        }
    }
}

impl<'a> From<&'a [f64]> for SampleTimes<'a> {
    fn from(t: &'a [f64]) -> Self {
        SampleTimes::List(t)
    }
}

impl<'a> From<&'a Vec<f64>> for SampleTimes<'a> {
    fn from(t: &'a Vec<f64>) -> Self {
        SampleTimes::List(t)
    }
}

impl<'a, const N: usize> From<&'a [f64; N]> for SampleTimes<'a> {
    fn from(t: &'a [f64; N]) -> Self {
        SampleTimes::List(t)
    }
}

impl From<SampleGrid> for SampleTimes<'_> {
    fn from(g: SampleGrid) -> Self {
        SampleTimes::Grid(g)
    }
}

impl From<&SampleGrid> for SampleTimes<'_> {
    fn from(g: &SampleGrid) -> Self {
        SampleTimes::Grid(*g)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The grid's samples are the list's, bit for bit, for whole and fractional runs.
    #[test]
    fn the_grid_computes_the_samples_of_the_list() {
        for (period, orbits, per_orbit) in [
            (5_640.3, 5.0, 60),
            (5_640.3, 0.37, 60),
            (6_000.0, 2.5, 7),
            (5_400.0, 1e-3, 1),
        ] {
            let g = SampleGrid::new(period, orbits, per_orbit);
            let dt = period / f64::from(per_orbit);
            let n = (orbits * f64::from(per_orbit) - 1e-9).ceil().max(0.0) as usize;
            let mut expected: Vec<f64> = (0..n).map(|k| k as f64 * dt).collect();
            expected.push(orbits * period);
            assert_eq!(g.to_vec(), expected);
            let view = SampleTimes::from(g);
            assert_eq!(view.len(), expected.len());
            assert_eq!(view.last(), expected.last().copied());
            let mut w = Vec::new();
            view.fill(1.min(n), expected.len(), &mut w);
            assert_eq!(w, expected[1.min(n)..]);
        }
    }
}
