//! Integrator configuration: method, tolerances, controller parameters and limits.

use super::controller::Controller;
use super::tableau::{Tableau, DOP853, DOPRI5, RK4};
use serde::{Deserialize, Serialize};
use std::fmt;
use std::str::FromStr;

/// The integration methods.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, Serialize, Deserialize)]
#[serde(rename_all = "lowercase")]
pub enum Method {
    /// Dormand-Prince 5(4) with PI step control and 4th-order dense output.
    Rk45,
    /// Dormand-Prince 8(5,3) with PI step control and 7th-order dense output.
    Dop853,
    /// Classical RK4 with a fixed step (`h_init_s`), for embedded use.
    Rk4,
}

impl Method {
    /// All methods, in the order of their names.
    pub const ALL: [Method; 3] = [Method::Rk45, Method::Dop853, Method::Rk4];

    /// The method's tableau.
    pub fn tableau(self) -> &'static Tableau {
        match self {
            Method::Rk45 => &DOPRI5,
            Method::Dop853 => &DOP853,
            Method::Rk4 => &RK4,
        }
    }

    /// The name used in scenario files.
    pub fn name(self) -> &'static str {
        match self {
            Method::Rk45 => "rk45",
            Method::Dop853 => "dop853",
            Method::Rk4 => "rk4",
        }
    }
}

impl fmt::Display for Method {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(self.name())
    }
}

impl FromStr for Method {
    type Err = String;
    fn from_str(s: &str) -> Result<Self, String> {
        match s {
            "rk45" | "dopri5" => Ok(Method::Rk45),
            "dop853" | "rk8" => Ok(Method::Dop853),
            "rk4" => Ok(Method::Rk4),
            _ => Err(format!(
                "unknown integrator method '{s}' (allowed: rk45, dop853, rk4)"
            )),
        }
    }
}

/// A tolerance, one value for every component or one per component.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(untagged)]
pub enum Tolerance {
    /// The same value for every component.
    Scalar(f64),
    /// One value per component.
    PerComponent(Vec<f64>),
}

impl Tolerance {
    /// The value for component `i`.
    #[inline]
    pub fn at(&self, i: usize) -> f64 {
        match self {
            Tolerance::Scalar(v) => *v,
            Tolerance::PerComponent(v) => v[i],
        }
    }

    fn check(&self, name: &'static str, dim: usize) -> Result<(), OptionsError> {
        let values: &[f64] = match self {
            Tolerance::Scalar(v) => std::slice::from_ref(v),
            Tolerance::PerComponent(v) => {
                if v.len() != dim {
                    return Err(OptionsError::ToleranceLength {
                        name,
                        len: v.len(),
                        dim,
                    });
                }
                v
            }
        };
        match values.iter().find(|v| !(v.is_finite() && **v >= 0.0)) {
            Some(v) => Err(OptionsError::Invalid {
                name,
                value: *v,
                allowed: "finite and >= 0",
            }),
            None => Ok(()),
        }
    }
}

/// How the scaled local error of a step is reduced to one number.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize, Deserialize)]
pub enum ErrorNorm {
    /// Root mean square over all components (Hairer's norm).
    Rms,
    /// Root mean square within consecutive groups of `group` components, then the maximum over
    /// groups: every group (e.g. every spacecraft of a block) meets the tolerance on its own.
    MaxGroupRms {
        /// Components per group.
        group: usize,
    },
}

/// How the dense output between steps (samples, event location) is formed.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, Hash, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum DenseOutput {
    /// The method's own continuous extension: DOP853's 7th-order polynomial (three extra stages
    /// per step), DOPRI5's 4th-order one, RK4's cubic Hermite.
    #[default]
    Method,
    /// For second-order systems laid out in groups of six `[r (3), v (3)]` with `f = [v, a]`
    /// (the deputies' LVLH states): in position the quintic Hermite polynomial matching `r`, `v`
    /// and `a` at both ends of the step (error O(h^6)); in velocity the quartic matching `v` and
    /// `a` at both ends whose integral over the step is the step's change of position, which is
    /// the derivative of the position quintic (error O(h^5)). It needs no extra stage: DOP853
    /// then costs 12 evaluations per step instead of 15 with samples in every step.
    SecondOrderHermite,
}

impl DenseOutput {
    /// The name used in scenario files.
    pub fn name(self) -> &'static str {
        match self {
            DenseOutput::Method => "method",
            DenseOutput::SecondOrderHermite => "second_order_hermite",
        }
    }
}

/// Options of an integration run. Tolerances act on the scaled error
/// `err_i / (atol_i + rtol_i * max(|y_i|, |y_new,i|))` as in Hairer's codes.
#[derive(Clone, Debug, PartialEq)]
pub struct IntegratorOptions {
    /// Relative tolerance.
    pub rtol: Tolerance,
    /// Absolute tolerance, in the units of each state component.
    pub atol: Tolerance,
    /// Initial step [s of the independent variable]; 0 lets Hairer's `hinit` choose. For RK4
    /// this is the fixed step and must be positive.
    pub h_init_s: f64,
    /// Largest step; infinity for no limit.
    pub h_max_s: f64,
    /// Maximum number of step attempts per driver call (per `step` or `advance`; the swarm
    /// propagator calls `advance` once per output window).
    pub max_steps: u64,
    /// Step-size controller.
    pub controller: Controller,
    /// Error norm.
    pub norm: ErrorNorm,
    /// Dense output.
    pub dense: DenseOutput,
}

impl IntegratorOptions {
    /// Hairer's defaults for `method` with the given scalar tolerances.
    pub fn new(method: Method, rtol: f64, atol: f64) -> Self {
        IntegratorOptions {
            rtol: Tolerance::Scalar(rtol),
            atol: Tolerance::Scalar(atol),
            h_init_s: 0.0,
            h_max_s: f64::INFINITY,
            max_steps: 100_000_000,
            controller: Controller::hairer(method),
            norm: ErrorNorm::Rms,
            dense: DenseOutput::Method,
        }
    }

    /// Checks the options against a system of dimension `dim` and the method's needs.
    ///
    /// # Errors
    /// A value out of its allowed range, naming it.
    pub fn validate(&self, tableau: &Tableau, dim: usize) -> Result<(), OptionsError> {
        self.rtol.check("rtol", dim)?;
        self.atol.check("atol", dim)?;
        if tableau.is_adaptive() {
            let zero_everywhere =
                (0..dim).all(|i| self.rtol.at(i) == 0.0 && self.atol.at(i) == 0.0);
            if zero_everywhere {
                return Err(OptionsError::Invalid {
                    name: "rtol",
                    value: 0.0,
                    allowed: "rtol or atol > 0 for an adaptive method",
                });
            }
        }
        let fixed = !tableau.is_adaptive();
        if !(self.h_init_s.is_finite() && (self.h_init_s > 0.0 || (!fixed && self.h_init_s == 0.0)))
        {
            return Err(OptionsError::Invalid {
                name: "h_init_s",
                value: self.h_init_s,
                allowed: if fixed {
                    "> 0 (the fixed step of rk4)"
                } else {
                    ">= 0 (0 = automatic)"
                },
            });
        }
        if self.h_max_s.is_nan() || self.h_max_s <= 0.0 {
            return Err(OptionsError::Invalid {
                name: "h_max_s",
                value: self.h_max_s,
                allowed: "> 0",
            });
        }
        if fixed && self.h_init_s > self.h_max_s {
            return Err(OptionsError::Invalid {
                name: "h_init_s",
                value: self.h_init_s,
                allowed: "<= h_max_s (the fixed step of rk4 may not exceed the largest step)",
            });
        }
        if self.max_steps == 0 {
            return Err(OptionsError::Invalid {
                name: "max_steps",
                value: 0.0,
                allowed: ">= 1",
            });
        }
        if let ErrorNorm::MaxGroupRms { group } = self.norm {
            if group == 0 || !dim.is_multiple_of(group) {
                return Err(OptionsError::Invalid {
                    name: "norm.group",
                    value: group as f64,
                    allowed: "a divisor of the system dimension",
                });
            }
        }
        if self.dense == DenseOutput::SecondOrderHermite && (dim == 0 || !dim.is_multiple_of(6)) {
            return Err(OptionsError::Invalid {
                name: "dense",
                value: dim as f64,
                allowed: "second_order_hermite needs a state of groups [r (3), v (3)]: a dimension that is a multiple of 6",
            });
        }
        self.controller.validate()
    }
}

/// An invalid integrator option.
#[derive(Clone, Debug, PartialEq, thiserror::Error)]
pub enum OptionsError {
    /// A value outside its range.
    #[error("integrator option '{name}' = {value} is out of range (allowed: {allowed})")]
    Invalid {
        /// Option name.
        name: &'static str,
        /// Offending value.
        value: f64,
        /// Allowed range.
        allowed: &'static str,
    },
    /// A per-component tolerance of the wrong length.
    #[error("integrator option '{name}' has {len} components, the system has {dim}")]
    ToleranceLength {
        /// Option name.
        name: &'static str,
        /// Given length.
        len: usize,
        /// System dimension.
        dim: usize,
    },
    /// The initial state has the wrong length or is not finite.
    #[error("initial state: {0}")]
    InitialState(String),
}
