//! The PI step-size controller of Hairer's codes (Gustafsson's, with Lund stabilisation).
//!
//! With `err` the scaled error norm of the step just attempted and `err_old` that of the last
//! accepted step, the step factor is `fac = err^alpha / err_old^beta / safety`, limited to
//! `[1/fac_max, 1/fac_min]`, and `h_new = h / fac` (Hairer, Norsett, Wanner 1993, Section II.4,
//! Eq. 4.13 and the `dopri5.f` / `dop853.f` implementations). `beta = 0` is the plain
//! (integral-only) controller.

use super::options::{Method, OptionsError};

/// PI controller parameters.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Controller {
    /// Safety factor (Hairer: 0.9).
    pub safety: f64,
    /// Lower bound of `h_new / h` (Hairer's `fac1`: 0.2 in DOPRI5, 0.333 in DOP853).
    pub fac_min: f64,
    /// Upper bound of `h_new / h` (Hairer's `fac2`: 10 in DOPRI5, 6 in DOP853).
    pub fac_max: f64,
    /// Exponent of the current error (Hairer's `expo1`: 1/5 - 0.75 beta in DOPRI5,
    /// 1/8 - 0.2 beta in DOP853).
    pub alpha: f64,
    /// Exponent of the previous error, the "P" part (Hairer: 0.04 in DOPRI5, 0 in DOP853).
    pub beta: f64,
}

impl Controller {
    /// The defaults of Hairer's Fortran code for `method` (`dopri5.f`, `dop853.f`).
    pub fn hairer(method: Method) -> Self {
        match method {
            Method::Rk45 | Method::Rk4 => Self::with_beta(method, 0.04),
            Method::Dop853 => Self::with_beta(method, 0.0),
        }
    }

    /// Hairer's controller for `method` with a chosen `beta` (the exponent `alpha` follows
    /// Hairer's formula for that method).
    pub fn with_beta(method: Method, beta: f64) -> Self {
        match method {
            Method::Rk45 | Method::Rk4 => Controller {
                safety: 0.9,
                fac_min: 0.2,
                fac_max: 10.0,
                alpha: 0.2 - beta * 0.75,
                beta,
            },
            Method::Dop853 => Controller {
                safety: 0.9,
                fac_min: 0.333,
                fac_max: 6.0,
                alpha: 1.0 / 8.0 - beta * 0.2,
                beta,
            },
        }
    }

    /// Checks the parameter ranges.
    ///
    /// # Errors
    /// The first parameter outside its range.
    pub fn validate(&self) -> Result<(), OptionsError> {
        let checks: [(&'static str, f64, bool, &'static str); 5] = [
            (
                "controller.safety",
                self.safety,
                self.safety > 0.0 && self.safety < 1.0,
                "(0, 1)",
            ),
            (
                "controller.fac_min",
                self.fac_min,
                self.fac_min > 0.0 && self.fac_min <= 1.0,
                "(0, 1]",
            ),
            (
                "controller.fac_max",
                self.fac_max,
                self.fac_max >= 1.0 && self.fac_max.is_finite(),
                ">= 1",
            ),
            (
                "controller.alpha",
                self.alpha,
                self.alpha > 0.0 && self.alpha <= 1.0,
                "(0, 1]",
            ),
            (
                "controller.beta",
                self.beta,
                (0.0..=0.2).contains(&self.beta),
                "[0, 0.2]",
            ),
        ];
        for (name, value, ok, allowed) in checks {
            if !ok {
                return Err(OptionsError::Invalid {
                    name,
                    value,
                    allowed,
                });
            }
        }
        Ok(())
    }

    /// The factor `fac` (with `h_new = h / fac`) after a step with scaled error `err`, given the
    /// error of the last accepted step `err_old`; also returns `err^alpha` for the rejection rule.
    #[inline]
    pub(crate) fn factor(&self, err: f64, err_old: f64) -> (f64, f64) {
        let fac11 = err.powf(self.alpha);
        let fac = fac11 / err_old.powf(self.beta);
        let fac = (fac / self.safety).clamp(1.0 / self.fac_max, 1.0 / self.fac_min);
        (fac, fac11)
    }

    /// The factor after a rejected step: no Lund term, at most a shrink by `fac_min`.
    #[inline]
    pub(crate) fn reject_factor(&self, fac11: f64) -> f64 {
        (fac11 / self.safety).min(1.0 / self.fac_min)
    }
}
