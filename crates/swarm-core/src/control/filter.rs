//! The averaging filter of Vadali et al. (their ref. [34], Eq. 62): the relative state fed back
//! to the LQR with the short-periodic J2 oscillations removed.
//!
//! From the ECI states of the chief and a deputy:
//! 1. both are converted to osculating elements and then to mean elements (the exact inverse of
//!    the first-order Brouwer-Lyddane map, [`crate::formation::osculating_to_mean`]);
//! 2. the mean relative state is the deputy's mean Keplerian state in the chief's mean Keplerian
//!    LVLH frame ([`crate::formation::averaging::mean_relative_state`]);
//! 3. the averaged relative state adds the orbit average of the short-periodic part,
//!    `1/(2 pi) int f_sp dM` (Eq. 62), recomputed from the current mean elements every
//!    `refresh` (it changes on the time scale of the node and perigee drift).
//!
//! The reference's radial offset must match the filter: the averaged state is centred on
//! `x_bias` (Eqs. 63-64), not on the mean `da` (Eq. 31); see [`ReferenceBias`].
//!
//! The correction `<f_sp>` matters for the velocity too: two mean Keplerian orbits whose
//! semi-major axes differ by the rate-matching `da` of Eq. 31 (~3 m) drift apart at
//! `-3/2 n0 da ~ 5 mm/s` as Keplerian orbits, while their J2 motion does not drift; the average
//! of the short-periodic part removes that spurious along-track rate. (Feeding back `f(mean)`
//! alone, tried during development, settled 18 m off the reference and cost 34 % more over 30
//! orbits; docs/FORMATION.md.)

use crate::formation::averaging::{
    mean_relative_state, radial_bias_eq64_m, short_period_average, AVERAGE_NODES,
};
use crate::formation::pco::{lvlh_state, rate_matching_da_eq31_m};
use crate::formation::{osculating_to_mean, ElementsError, J2Model, OrbitElements, PcoDesign};
use crate::frames::CartesianState;
use serde::{Deserialize, Serialize};

/// What the feedback sees.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Default, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum FilterKind {
    /// The averaged relative state, `f(mean) + <f_sp>` (Eq. 62): the paper's filter.
    #[default]
    Averaged,
    /// No filter: the osculating (true) relative state, short-periodic terms included.
    Osculating,
}

impl FilterKind {
    /// The name in scenario files.
    pub fn name(self) -> &'static str {
        match self {
            FilterKind::Averaged => "averaged",
            FilterKind::Osculating => "osculating",
        }
    }
}

/// The radial offset of the reference motion (Eqs. 50 and 61).
#[derive(Clone, Copy, Debug, PartialEq, Eq, Default, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum ReferenceBias {
    /// `x_bias` of Eq. 64, the orbit average of the radial separation: consistent with the
    /// averaged (and the osculating) state. The paper's choice.
    #[default]
    Eq64,
    /// The mean `da` of Eq. 31, as Eq. 50 prints it: inconsistent with the averaged state by the
    /// `9/4 J2 (R_e/a0)^2 a0 sin 2i0 di` of Eq. 63 (~1.9 m), kept to show its cost.
    Eq31,
}

impl ReferenceBias {
    /// The name in scenario files.
    pub fn name(self) -> &'static str {
        match self {
            ReferenceBias::Eq64 => "eq64",
            ReferenceBias::Eq31 => "eq31",
        }
    }

    /// The offset as `(constant, coefficient of cos alpha)` [m] for a deputy of design `design`
    /// with the mean `da_m` of Eq. 31 (the `di` part of both is proportional to
    /// `cos alpha0`; the eccentricity part of Eq. 31, zero for a circular chief, is constant).
    pub fn offset_parts_m(
        self,
        chief_mean: &OrbitElements,
        design: &PcoDesign,
        da_m: f64,
        model: &J2Model,
    ) -> (f64, f64) {
        match self {
            ReferenceBias::Eq31 => {
                let per_cos =
                    rate_matching_da_eq31_m(chief_mean, 0.0, design.rho_m / chief_mean.a_m, model);
                (da_m - per_cos * design.alpha0_rad.cos(), per_cos)
            }
            ReferenceBias::Eq64 => (
                0.0,
                radial_bias_eq64_m(chief_mean, design.rho_m, 0.0, model),
            ),
        }
    }
}

/// The filter with its short-periodic averages.
#[derive(Clone, Debug, PartialEq)]
pub struct AveragingFilter {
    /// Which state is produced.
    pub kind: FilterKind,
    /// The J2 model.
    pub model: J2Model,
    /// Quadrature nodes of the average.
    pub nodes: usize,
    bias: Vec<Option<[f64; 6]>>,
}

/// One filtered estimate: the mean elements and the relative states.
#[derive(Clone, Debug, PartialEq)]
pub struct FilterOutput {
    /// The chief's mean elements.
    pub chief_mean: OrbitElements,
    /// The deputies' mean elements (empty for [`FilterKind::Osculating`]).
    pub deputies_mean: Vec<OrbitElements>,
    /// The filtered relative states `[x, y, z, x', y', z']` [m, m/s].
    pub relative: Vec<[f64; 6]>,
}

impl AveragingFilter {
    /// A filter for `n` deputies.
    pub fn new(kind: FilterKind, model: J2Model, n: usize) -> Self {
        AveragingFilter {
            kind,
            model,
            nodes: AVERAGE_NODES,
            bias: vec![None; n],
        }
    }

    /// The short-periodic averages in use (None before the first estimate).
    pub fn bias(&self) -> &[Option<[f64; 6]>] {
        &self.bias
    }

    /// Filters the ECI states of the chief and the deputies; `refresh` recomputes the
    /// short-periodic averages (always done at the first call).
    ///
    /// # Errors
    /// Elements outside the domain of the Brouwer-Lyddane map.
    pub fn estimate(
        &mut self,
        chief: &CartesianState,
        deputies: &[CartesianState],
        refresh: bool,
    ) -> Result<FilterOutput, ElementsError> {
        let mu = self.model.mu_m3_s2;
        let chief_mean = osculating_to_mean(&OrbitElements::from_eci(chief, mu), &self.model)?;
        if self.kind == FilterKind::Osculating {
            let relative = deputies
                .iter()
                .map(|d| {
                    lvlh_state(chief, d, &self.model).map_err(|_| ElementsError::DegenerateState)
                })
                .collect::<Result<Vec<_>, _>>()?;
            return Ok(FilterOutput {
                chief_mean,
                deputies_mean: Vec::new(),
                relative,
            });
        }
        let mut deputies_mean = Vec::with_capacity(deputies.len());
        let mut relative = Vec::with_capacity(deputies.len());
        for (j, d) in deputies.iter().enumerate() {
            let dm = osculating_to_mean(&OrbitElements::from_eci(d, mu), &self.model)?;
            let mut rel = mean_relative_state(&chief_mean, &dm, &self.model);
            let b = match self.bias[j] {
                Some(b) if !refresh => b,
                _ => {
                    let b = short_period_average(&chief_mean, &dm, &self.model, self.nodes)?;
                    self.bias[j] = Some(b);
                    b
                }
            };
            for k in 0..6 {
                rel[k] += b[k];
            }
            deputies_mean.push(dm);
            relative.push(rel);
        }
        Ok(FilterOutput {
            chief_mean,
            deputies_mean,
            relative,
        })
    }
}
