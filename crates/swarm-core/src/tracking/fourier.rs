//! Truncated Fourier series of a 3-vector in an angle, fitted by least squares: the closed,
//! exactly periodic representation of the J2-invariant reference of Morgan et al. Section V.C
//! (the paper suggests fitting "an ellipse"; a series is the same idea carried to the orders
//! that J2 and the nonlinearity put into the relative orbit).
//!
//! `p(u) = c_0 + sum_{k=1..K} (a_k cos(k u) + b_k sin(k u))`, with `u` in radians. The series is
//! periodic in `u` with period `2 pi` by construction; its derivatives in `u` are exact.

use nalgebra::DMatrix;

/// Why a fit failed.
#[derive(Clone, Debug, PartialEq, thiserror::Error)]
pub enum FitError {
    /// Fewer samples than coefficients, or samples and values of different lengths.
    #[error("a fit with {harmonics} harmonics needs at least {needed} samples (got {got})")]
    TooFewSamples {
        /// Harmonics requested.
        harmonics: usize,
        /// Samples needed (`2 K + 1`).
        needed: usize,
        /// Samples given.
        got: usize,
    },
    /// A sample is NaN or infinite.
    #[error("a fit sample is not finite")]
    NonFinite,
    /// The least-squares problem is rank deficient (the samples do not cover the period).
    #[error("the fit samples do not determine {0} harmonics (rank-deficient least squares)")]
    RankDeficient(usize),
}

/// A truncated Fourier series of a 3-vector in an angle `u` [rad].
#[derive(Clone, Debug, PartialEq)]
pub struct FourierSeries3 {
    /// `c_0`, then `a_1, b_1, a_2, b_2, ...` (cosine, sine), each a 3-vector.
    coefficients: Vec<[f64; 3]>,
}

impl FourierSeries3 {
    /// Least-squares fit of `values[j] ~ p(u_rad[j])` with `harmonics` harmonics, solved by a
    /// QR factorisation of the `n x (2K + 1)` design matrix (well conditioned for samples spread
    /// over a period: the columns are nearly orthogonal).
    ///
    /// # Errors
    /// [`FitError`] for too few, non-finite or degenerate samples.
    pub fn fit(u_rad: &[f64], values: &[[f64; 3]], harmonics: usize) -> Result<Self, FitError> {
        let v = vec![0.0; u_rad.len()];
        let mut s = Self::fit_secular(u_rad, &v, values, harmonics, 0)?;
        Ok(s.remove(0))
    }

    /// Least-squares fit of a slowly changing periodic pattern,
    /// `values[j] ~ sum_{d=0..degree} v[j]^d p_d(u_rad[j])`, each `p_d` with `harmonics`
    /// harmonics: `p_0` is the pattern at `v = 0` and `p_1` its change per unit of `v`. With
    /// samples over more than one period and `v` proportional to the time (the number of
    /// periods), the trend columns are not periodic; the problem is well conditioned with
    /// samples over at least `degree + 1` periods (over fewer, any data is matched by a lower
    /// degree: two periods of anything are `p_0 + v p_1` exactly).
    /// Returns `p_0, ..., p_degree`.
    ///
    /// # Errors
    /// [`FitError`] for too few, non-finite or degenerate samples.
    pub fn fit_secular(
        u_rad: &[f64],
        v: &[f64],
        values: &[[f64; 3]],
        harmonics: usize,
        degree: usize,
    ) -> Result<Vec<Self>, FitError> {
        let m1 = 2 * harmonics + 1;
        let m = m1 * (degree + 1);
        let n = u_rad.len();
        if n != values.len() || n != v.len() || n < m {
            return Err(FitError::TooFewSamples {
                harmonics,
                needed: m,
                got: n.min(values.len()).min(v.len()),
            });
        }
        let finite = u_rad.iter().chain(v).chain(values.iter().flatten());
        if finite.into_iter().any(|x| !x.is_finite()) {
            return Err(FitError::NonFinite);
        }
        let mut a = DMatrix::<f64>::zeros(n, m);
        let mut rhs = DMatrix::<f64>::zeros(n, 3);
        for (j, (&u, val)) in u_rad.iter().zip(values).enumerate() {
            let mut w = 1.0;
            for d in 0..=degree {
                let o = d * m1;
                a[(j, o)] = w;
                for k in 1..=harmonics {
                    let (s, c) = (k as f64 * u).sin_cos();
                    a[(j, o + 2 * k - 1)] = w * c;
                    a[(j, o + 2 * k)] = w * s;
                }
                w *= v[j];
            }
            for i in 0..3 {
                rhs[(j, i)] = val[i];
            }
        }
        let qr = a.qr();
        let r = qr.r();
        let diag_max = (0..m).map(|i| r[(i, i)].abs()).fold(0.0, f64::max);
        if (0..m).any(|i| r[(i, i)].abs() <= 1e-10 * diag_max) {
            return Err(FitError::RankDeficient(harmonics));
        }
        let qt_b = qr.q().transpose() * rhs;
        let x = r
            .solve_upper_triangular(&qt_b)
            .ok_or(FitError::RankDeficient(harmonics))?;
        Ok((0..=degree)
            .map(|d| FourierSeries3 {
                coefficients: (0..m1)
                    .map(|i| {
                        let r = d * m1 + i;
                        [x[(r, 0)], x[(r, 1)], x[(r, 2)]]
                    })
                    .collect(),
            })
            .collect())
    }

    /// A series from its coefficients (`c_0, a_1, b_1, ...`); `None` for an even count.
    pub fn from_coefficients(coefficients: Vec<[f64; 3]>) -> Option<Self> {
        (coefficients.len() % 2 == 1).then_some(FourierSeries3 { coefficients })
    }

    /// The number of harmonics K.
    pub fn harmonics(&self) -> usize {
        self.coefficients.len() / 2
    }

    /// The coefficients `c_0, a_1, b_1, a_2, b_2, ...`.
    pub fn coefficients(&self) -> &[[f64; 3]] {
        &self.coefficients
    }

    /// The amplitude `sqrt(a_k^2 + b_k^2)` of harmonic `k` per component (`k = 0`: `|c_0|`).
    pub fn amplitude(&self, k: usize) -> [f64; 3] {
        if k == 0 {
            return self.coefficients[0].map(f64::abs);
        }
        let (a, b) = (self.coefficients[2 * k - 1], self.coefficients[2 * k]);
        [0, 1, 2].map(|i| a[i].hypot(b[i]))
    }

    /// `[p(u), dp/du, d2p/du2]` at `u_rad` [rad]; `cos(k u)`, `sin(k u)` by the angle-addition
    /// recurrence (no allocation).
    #[inline]
    pub fn eval(&self, u_rad: f64) -> [[f64; 3]; 3] {
        let (s1, c1) = u_rad.sin_cos();
        let mut out = [self.coefficients[0], [0.0; 3], [0.0; 3]];
        let (mut ck, mut sk) = (1.0, 0.0);
        for k in 1..=self.harmonics() {
            // cos(k u), sin(k u) from cos((k-1) u), sin((k-1) u).
            let (c, s) = (ck * c1 - sk * s1, sk * c1 + ck * s1);
            ck = c;
            sk = s;
            let kf = k as f64;
            let (a, b) = (&self.coefficients[2 * k - 1], &self.coefficients[2 * k]);
            for i in 0..3 {
                let cs = a[i] * c + b[i] * s;
                out[0][i] += cs;
                out[1][i] += kf * (b[i] * c - a[i] * s);
                out[2][i] -= kf * kf * cs;
            }
        }
        out
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use std::f64::consts::TAU;

    fn truth(u: f64) -> [f64; 3] {
        [
            1.0 + 2.0 * u.cos() - 0.5 * (3.0 * u).sin(),
            -3.0 * u.sin() + 0.25 * (2.0 * u).cos(),
            0.1 + 0.7 * (4.0 * u).cos(),
        ]
    }

    /// A series recovers its own coefficients from irregular samples, to round-off, and its
    /// derivatives agree with central differences.
    #[test]
    fn fit_recovers_a_series_and_derivatives_are_exact() {
        let u: Vec<f64> = (0..200)
            .map(|j| TAU * (j as f64 + 0.3 * (j as f64).sin()) / 200.0)
            .collect();
        let v: Vec<[f64; 3]> = u.iter().map(|&u| truth(u)).collect();
        let s = FourierSeries3::fit(&u, &v, 6).unwrap();
        for k in 0..200 {
            let uu = 0.0314 * k as f64;
            let [p, d1, d2] = s.eval(uu);
            let want = truth(uu);
            let h = 1e-5;
            let [pp, d1p, _] = s.eval(uu + h);
            let [pm, d1m, _] = s.eval(uu - h);
            for i in 0..3 {
                assert!((p[i] - want[i]).abs() < 1e-12, "{} {}", p[i], want[i]);
                assert!(((pp[i] - pm[i]) / (2.0 * h) - d1[i]).abs() < 1e-7);
                assert!(((d1p[i] - d1m[i]) / (2.0 * h) - d2[i]).abs() < 1e-7);
            }
        }
        // Periodic by construction.
        let (a, b) = (s.eval(0.3), s.eval(0.3 + TAU));
        for i in 0..3 {
            assert!((a[0][i] - b[0][i]).abs() < 1e-12);
        }
        assert!((s.amplitude(1)[0] - 2.0).abs() < 1e-12);
        assert!((s.amplitude(4)[2] - 0.7).abs() < 1e-12);
    }

    /// A pattern with a quadratic trend over three periods is recovered exactly.
    #[test]
    fn secular_fit_separates_pattern_and_trend() {
        let u: Vec<f64> = (0..600).map(|j| 3.0 * TAU * j as f64 / 600.0).collect();
        let v: Vec<f64> = u.iter().map(|u| (u - std::f64::consts::PI) / TAU).collect();
        let vals: Vec<[f64; 3]> = u
            .iter()
            .zip(&v)
            .map(|(&u, &v)| {
                let p = truth(u);
                [
                    p[0] + v * 0.01 * u.sin(),
                    p[1] + v * 0.02,
                    p[2] - v * v * 1e-3 * u.cos(),
                ]
            })
            .collect();
        let s = FourierSeries3::fit_secular(&u, &v, &vals, 5, 2).unwrap();
        for k in 0..50 {
            let uu = 0.1 * k as f64;
            let (p, t, q) = (s[0].eval(uu)[0], s[1].eval(uu)[0], s[2].eval(uu)[0]);
            let want = truth(uu);
            for i in 0..3 {
                assert!((p[i] - want[i]).abs() < 1e-11);
            }
            assert!((t[0] - 0.01 * uu.sin()).abs() < 1e-11);
            assert!((t[1] - 0.02).abs() < 1e-11);
            assert!((q[2] + 1e-3 * uu.cos()).abs() < 1e-11);
        }
    }

    #[test]
    fn bad_fits_are_errors() {
        let u = [0.0, 1.0, 2.0];
        let v = [[0.0; 3]; 3];
        assert!(matches!(
            FourierSeries3::fit(&u, &v, 2),
            Err(FitError::TooFewSamples { .. })
        ));
        // Samples all at the same angle cannot determine any harmonic.
        let u = [0.5; 10];
        let v = [[1.0; 3]; 10];
        assert!(matches!(
            FourierSeries3::fit(&u, &v, 1),
            Err(FitError::RankDeficient(1))
        ));
        let u = [0.0, 1.0, f64::NAN, 3.0];
        let v = [[0.0; 3]; 4];
        assert_eq!(FourierSeries3::fit(&u, &v, 1), Err(FitError::NonFinite));
    }
}
